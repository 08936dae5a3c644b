//! The C-ABI suite on the binary shipped in fmu/VelocityFrictionObserver.fmu for this
//! platform (under Wine: the win64 DLL), loaded at run time as an importer loads it.

fmi2_harness::c_abi_suite!(
    packaged velocity_friction_observer,
    "VelocityFrictionObserver",
    Spec::new(&velocity_friction_observer::md::INFO, fmi2_harness::signals::observer),
    2000
);
