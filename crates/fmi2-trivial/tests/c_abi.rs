//! The Trivial FMU through its C functions, linked into this test binary: the only model of
//! the workspace with a String variable and tunable parameters, so the suite's state-machine,
//! bad-argument, FMU-state and random-call checks reach the layer's paths for them too.

mod linked {
    fmi2_harness::c_abi_suite!(
        fmi2_trivial,
        Spec::new(&fmi2_trivial::md::INFO, fmi2_harness::signals::trivial),
        1000
    );

    use fmi2::types::*;
    use fmi2_harness::session::{self, Session};
    use fmi2_trivial::md::vr;

    fn status(s: &Session) -> (f64, Fmi2Boolean) {
        let (mut t, mut terminated) = (f64::NAN, -1);
        // SAFETY: a live instance and one writable value each.
        unsafe {
            assert_eq!(
                (s.api().get_real_status)(s.component(), FMI2_LAST_SUCCESSFUL_TIME, &mut t).known(),
                Some(Fmi2Status::Ok)
            );
            assert_eq!(
                (s.api().get_boolean_status)(s.component(), FMI2_TERMINATED, &mut terminated).known(),
                Some(Fmi2Status::Ok)
            );
        }
        (t, terminated)
    }

    /// A step the model cannot complete is fmi2Discard, logged with that status; the
    /// status queries say where it stopped and that it asks to end; the instance then
    /// refuses to step (stepFailed), terminates and resets to a fresh run.
    #[test]
    fn a_discarded_step_reports_where_it_stopped_and_that_the_model_asks_to_end() {
        let api = api();
        let mut s = session::initialized_as(&api, fmi2_trivial::md::GUID, "discard", |s| {
            assert_eq!(s.set_integer(&[vr::STEP_LIMIT], &[3]), Fmi2Status::Ok);
        });
        for k in 0..3 {
            assert_eq!(s.do_step(f64::from(k) * 0.1, 0.1), Fmi2Status::Ok, "step {k}");
        }
        assert_eq!(status(&s), (0.30000000000000004, FMI2_FALSE));
        s.callbacks().clear();
        assert_eq!(s.do_step(0.30000000000000004, 0.1), Fmi2Status::Discard);
        let said = s.log();
        assert!(
            said.iter().any(|r| r.status == Fmi2Status::Discard as i32
                && r.category == "logStatusError"
                && r.message.contains("stepLimit = 3")),
            "{said:?}"
        );
        assert_eq!(status(&s), (0.30000000000000004, FMI2_TRUE));
        let mut steps = [0];
        assert_eq!(s.get_integer(&[vr::STEPS], &mut steps), Fmi2Status::Ok);
        assert_eq!(steps, [3], "the outputs are those of where it stopped");
        assert_eq!(s.do_step(0.30000000000000004, 0.1), Fmi2Status::Error);
        assert_eq!(s.terminate(), Fmi2Status::Ok);
        assert_eq!(s.reset(), Fmi2Status::Ok);
        assert_eq!(s.setup_experiment(0.0, None), Fmi2Status::Ok);
        assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
        assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
        assert_eq!(s.do_step(0.0, 0.1), Fmi2Status::Ok);
        assert_eq!(status(&s), (0.1, FMI2_FALSE));
    }

    /// Messages under a model's own category reach the logger when it is switched on.
    #[test]
    fn a_models_own_log_category_is_switched_by_name() {
        let api = api();
        let mut s = session::initialized(&api, fmi2_trivial::md::GUID, "own");
        assert_eq!(s.set_debug_logging(true, &["logSteps"]), Fmi2Status::Ok);
        assert_eq!(s.do_step(0.0, 0.1), Fmi2Status::Ok);
        let said = s.log();
        assert!(
            said.iter()
                .any(|r| r.category == "logSteps" && r.message == "step 1 done"),
            "{said:?}"
        );
        assert_eq!(s.set_debug_logging(false, &["logSteps"]), Fmi2Status::Ok);
        s.callbacks().clear();
        assert_eq!(s.do_step(0.1, 0.1), Fmi2Status::Ok);
        assert!(s.log().iter().all(|r| r.category != "logSteps"));
    }

    /// A state whose model bytes were written in another layout (`Model::STATE_LAYOUT`) is
    /// refused with a sentence that says so, and the instance goes on as it was.
    #[test]
    fn a_state_of_another_model_layout_is_refused() {
        let api = api();
        let mut s = session::initialized(&api, fmi2_trivial::md::GUID, "layout");
        assert_eq!(s.do_step(0.0, 0.1), Fmi2Status::Ok);
        let bytes = s.serialize_state().expect("serialize");
        // envelope: magic 8, format 4, GUID tag 8, payload length 8, payload, checksum 8;
        // the payload ends with the layout (4), the model bytes' length (8) and the steps (8)
        let payload = &bytes[28..bytes.len() - 8];
        let mut other = payload.to_vec();
        let at = other.len() - 20;
        other[at..at + 4].copy_from_slice(&7u32.to_le_bytes());
        let forged = fmi2_harness::checks::forge_state(fmi2_trivial::md::GUID, &other);
        s.callbacks().clear();
        assert_eq!(s.restore_state(&forged), Fmi2Status::Error);
        let said = s.log();
        assert!(
            said.iter()
                .any(|r| r.message.contains("model state layout 7") && r.message.contains("layout 1")),
            "{said:?}"
        );
        assert_eq!(
            s.restore_state(&fmi2_harness::checks::forge_state(fmi2_trivial::md::GUID, payload)),
            Fmi2Status::Ok
        );
        assert_eq!(s.do_step(0.1, 0.1), Fmi2Status::Ok);
    }
}
