//! The Trivial FMU through its C functions, linked into this test binary: the only model of
//! the workspace with a String variable and tunable parameters, so the suite's state-machine,
//! bad-argument, FMU-state and random-call checks reach the layer's paths for them too.

mod linked {
    fmi2_harness::c_abi_suite!(
        fmi2_trivial,
        Spec::new(&fmi2_trivial::md::INFO, fmi2_harness::signals::trivial),
        1000
    );
}
