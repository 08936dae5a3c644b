//! The VelocityFrictionObserver FMU through its C functions: linked into this test binary
//! as rlib, and as the binary shipped in fmu/VelocityFrictionObserver.fmu for this platform
//! (under Wine: the win64 DLL), loaded at run time as an importer loads it. No heap
//! allocation on the step path, 8 concurrent instances bit-identical to sequential ones,
//! importer quirks, arbitrary FMU-state bytes and random call sequences (a bounded,
//! deterministic version of the fuzz targets in fuzz/).

mod linked {
    fmi2_harness::c_abi_suite!(
        velocity_friction_observer,
        Spec::new(&velocity_friction_observer::md::INFO, fmi2_harness::signals::observer),
        2000
    );
}

mod packaged {
    fmi2_harness::c_abi_suite!(
        packaged velocity_friction_observer,
        "VelocityFrictionObserver",
        Spec::new(&velocity_friction_observer::md::INFO, fmi2_harness::signals::observer),
        2000
    );
}

/// The FMI 3.0 interface of the same binary, from fmu/fmi3/VelocityFrictionObserver.fmu,
/// through our own FMI 3.0 importer.
mod fmi3 {
    fmi2_harness::fmi3_suite!(
        "VelocityFrictionObserver",
        fmi2_harness::Spec::new(&velocity_friction_observer::md::INFO, fmi2_harness::signals::observer),
        2000
    );
}
