//! The VelocityFrictionObserver FMU through its C functions, linked into this test binary
//! as rlib: no heap allocation on the step path, 8 concurrent instances bit-identical to
//! sequential ones, importer quirks, arbitrary FMU-state bytes and random call sequences
//! (a bounded, deterministic version of the fuzz targets in fuzz/).

fmi2_harness::c_abi_suite!(
    velocity_friction_observer,
    Spec::new(&velocity_friction_observer::md::INFO, fmi2_harness::signals::observer),
    2000
);
