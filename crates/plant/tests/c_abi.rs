//! The VehiclePlant FMU through its C functions, linked into this test binary as rlib:
//! no heap allocation on the step path, 8 concurrent instances bit-identical to sequential
//! ones, importer quirks, arbitrary FMU-state bytes and random call sequences (a bounded,
//! deterministic version of the fuzz targets in fuzz/).

fmi2_harness::c_abi_suite!(plant, Spec::new(&plant::md::INFO, fmi2_harness::signals::plant), 1000);
