//! A test-only FMU on the generic `fmi2` layer: `y_i = gain * u_i` and a step counter. The
//! model does next to nothing, so what a benchmark of it measures is the layer itself:
//! the C boundary, the state machine, value-reference lookup, range checks and the value
//! store. It is not one of the product FMUs and is never packaged.

use fmi2::{Model, ModelInfo, StepContext, StepFailure, Values};

/// Generated from `Trivial.xml` by build.rs.
pub mod md {
    include!(concat!(env!("OUT_DIR"), "/model_description.rs"));
}
use md::{boolean, integer, log_category, real};

const U: [usize; 4] = [real::U0, real::U1, real::U2, real::U3];
const Y: [usize; 4] = [real::Y0, real::Y1, real::Y2, real::Y3];

#[derive(Clone, Debug, Default)]
pub struct Trivial {
    steps: u64,
}

impl Trivial {
    fn write_outputs(&self, values: &mut Values) {
        if values.boolean[boolean::ENABLED] {
            let gain = values.real[real::GAIN];
            for (u, y) in U.into_iter().zip(Y) {
                values.real[y] = gain * values.real[u];
            }
        }
        values.integer[integer::STEPS] = i32::try_from(self.steps).unwrap_or(i32::MAX);
    }
}

impl Model for Trivial {
    const INFO: &'static ModelInfo = &md::INFO;
    const STATE_LAYOUT: u32 = 1;

    fn instantiate() -> Self {
        Self::default()
    }

    fn exit_initialization(&mut self, values: &mut Values, _start_time_s: f64) -> Result<(), String> {
        self.write_outputs(values);
        Ok(())
    }

    fn do_step(&mut self, ctx: &mut StepContext, values: &mut Values, t_s: f64, _h_s: f64) -> Result<(), StepFailure> {
        let limit = u64::try_from(values.integer[integer::STEP_LIMIT]).unwrap_or(0);
        if limit > 0 && self.steps >= limit {
            return Err(StepFailure::Discard {
                reached_s: t_s,
                terminate: true,
                why: format!("stepLimit = {limit} steps reached"),
            });
        }
        self.steps += 1;
        self.write_outputs(values);
        ctx.info(log_category::LOG_STEPS, || format!("step {} done", self.steps));
        Ok(())
    }

    fn serialize(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.steps.to_le_bytes());
    }

    fn deserialize(_values: &Values, bytes: &[u8]) -> Result<Self, String> {
        let steps =
            <[u8; 8]>::try_from(bytes).map_err(|_| format!("a Trivial state is 8 bytes, not {}", bytes.len()))?;
        Ok(Self {
            steps: u64::from_le_bytes(steps),
        })
    }
}

fmi2::export_fmi2!(Trivial);
