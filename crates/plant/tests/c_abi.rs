//! The VehiclePlant FMU through its C functions: linked into this test binary as rlib, and
//! as the binary shipped in fmu/VehiclePlant.fmu for this platform (under Wine: the win64
//! DLL), loaded at run time as an importer loads it. No heap allocation on the step path,
//! 8 concurrent instances bit-identical to sequential ones, importer quirks, arbitrary
//! FMU-state bytes and random call sequences (a bounded, deterministic version of the fuzz
//! targets in fuzz/).

mod linked {
    fmi2_harness::c_abi_suite!(plant, Spec::new(&plant::md::INFO, fmi2_harness::signals::plant), 1000);
}

mod packaged {
    fmi2_harness::c_abi_suite!(packaged plant, "VehiclePlant", Spec::new(&plant::md::INFO, fmi2_harness::signals::plant), 1000);
}

/// The FMI 3.0 interface of the same binary, from fmu/fmi3/VehiclePlant.fmu, through our
/// own FMI 3.0 importer.
mod fmi3 {
    fmi2_harness::fmi3_suite!(
        "VehiclePlant",
        fmi2_harness::Spec::new(&plant::md::INFO, fmi2_harness::signals::plant),
        1000
    );
}

/// An integration that goes non-finite is a step the plant cannot complete, not a broken
/// instance: fmi2Discard, the state and the outputs as at the step's start, not
/// terminated (a shorter step may pass). A wheel of 1e-5 kg m^2 makes the 1 ms RK4 step
/// unstable.
mod discard {
    use fmi2::types::*;
    use fmi2_harness::session;
    use plant::md::vr;

    #[test]
    fn a_diverging_step_is_discarded_with_the_state_at_its_start() {
        let api = fmi2_harness::linked_api!();
        let mut s = session::initialized_as(&api, plant::md::GUID, "diverge", |s| {
            assert_eq!(s.set_real(&[vr::WHEEL_INERTIA], &[1e-5]), Fmi2Status::Ok);
        });
        let h = 1e-3;
        let mut before = [0.0];
        let mut k = 0;
        let status = loop {
            assert_eq!(s.get_real(&[vr::OMEGA_FL], &mut before), Fmi2Status::Ok);
            let status = s.do_step(f64::from(k) * h, h);
            if status != Fmi2Status::Ok || k == 5000 {
                break status;
            }
            k += 1;
        };
        assert_eq!(status, Fmi2Status::Discard, "after {k} steps");
        let said = s.log();
        assert!(
            said.iter()
                .any(|r| r.status == Fmi2Status::Discard as i32 && r.message.contains("non-finite")),
            "{said:?}"
        );
        let (mut t, mut terminated) = (f64::NAN, -1);
        // SAFETY: a live instance and one writable value each.
        unsafe {
            assert_eq!(
                (api.get_real_status)(s.component(), FMI2_LAST_SUCCESSFUL_TIME, &mut t).known(),
                Some(Fmi2Status::Ok)
            );
            assert_eq!(
                (api.get_boolean_status)(s.component(), FMI2_TERMINATED, &mut terminated).known(),
                Some(Fmi2Status::Ok)
            );
        }
        assert_eq!((t, terminated), (f64::from(k) * h, FMI2_FALSE));
        let mut after = [f64::NAN];
        assert_eq!(s.get_real(&[vr::OMEGA_FL], &mut after), Fmi2Status::Ok);
        assert_eq!(after, before, "the outputs stay those of the step's start");
        assert_eq!(
            s.do_step(f64::from(k) * h, h),
            Fmi2Status::Error,
            "stepFailed refuses to step"
        );
        assert_eq!(s.terminate(), Fmi2Status::Ok);
    }
}
