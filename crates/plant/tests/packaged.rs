//! The C-ABI suite on the binary shipped in fmu/VehiclePlant.fmu for this platform (under
//! Wine: the win64 DLL), loaded at run time as an importer loads it.

fmi2_harness::c_abi_suite!(packaged plant, "VehiclePlant", Spec::new(&plant::md::INFO, fmi2_harness::signals::plant), 1000);
