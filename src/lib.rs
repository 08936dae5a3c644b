//! The VelocityFrictionObserver FMU: maps the variables of
//! `modelDescription/VelocityFrictionObserver.xml` onto the estimator of the `observer`
//! crate. The FMI machinery is the generic `fmi2` layer; nothing here sees C.

pub mod input_guard;

use fmi2::codec::{Reader, Writer};
use fmi2::rejection::{self, Rejected};
use fmi2::{Causality, Model, ModelInfo, StepContext, StepFailure, Values};
use input_guard::{CHANNELS, InputGuard};
use observer::{
    ConditioningParams, Estimate, Estimator, Inputs, Observer, ParamError, Params, State, TireCurve, Uncertainty,
};

/// Generated from the XML by build.rs: store positions (`real::AX`, ...), value
/// references (`vr::AX`, ...), `GUID` and `INFO`.
pub mod md {
    include!(concat!(env!("OUT_DIR"), "/model_description.rs"));
}
use md::{boolean, integer, log_category, real};

/// The inputs' store positions in the order of [`input_guard::flatten`].
const INPUTS: [usize; CHANNELS] = [
    real::AX,
    real::AY,
    real::YAW_RATE,
    real::DELTA_FL,
    real::DELTA_FR,
    real::DELTA_RL,
    real::DELTA_RR,
    real::OMEGA_FL,
    real::OMEGA_FR,
    real::OMEGA_RL,
    real::OMEGA_RR,
    real::TORQUE_FL,
    real::TORQUE_FR,
    real::TORQUE_RL,
    real::TORQUE_RR,
];

const WHEELS: usize = 4;
const FX_EST: [usize; WHEELS] = [real::FX_EST_FL, real::FX_EST_FR, real::FX_EST_RL, real::FX_EST_RR];
const FY_EST: [usize; WHEELS] = [real::FY_EST_FL, real::FY_EST_FR, real::FY_EST_RL, real::FY_EST_RR];
/// Each side's (mu_est, mu_lower, mu_upper), [left, right] as `Estimate::sides`.
const SIDE_OUTPUTS: [[usize; 3]; 2] = [
    [real::MU_EST_LEFT, real::MU_LOWER_LEFT, real::MU_UPPER_LEFT],
    [real::MU_EST_RIGHT, real::MU_LOWER_RIGHT, real::MU_UPPER_RIGHT],
];
const USE_WHEEL: [usize; WHEELS] = [
    boolean::USE_WHEEL_SPEED_FL,
    boolean::USE_WHEEL_SPEED_FR,
    boolean::USE_WHEEL_SPEED_RL,
    boolean::USE_WHEEL_SPEED_RR,
];

/// The parameters as the importer set them. Written as one struct literal without `..`,
/// so a parameter added to the core cannot be forgotten here.
pub fn params_from(values: &Values) -> Params {
    let r = |i: usize| values.real[i];
    Params {
        // the XML's two choices (the mode, and extended mode's estimator) are one in the core
        estimator: if values.integer[integer::OBSERVER_MODE] == md::observermode::PAPER {
            Estimator::Paper
        } else if values.integer[integer::EXTENDED_ESTIMATOR] == md::extendedestimator::GAUSS_NEWTON {
            Estimator::GaussNewton
        } else {
            Estimator::Ekf
        },
        gn_rate_1ps: r(real::GN_RATE),
        m_kg: r(real::M),
        iz_kgm2: r(real::IZ),
        lf_m: r(real::LF),
        lr_m: r(real::LR),
        bf_m: r(real::BF),
        br_m: r(real::BR),
        reff_m: r(real::REFF),
        iw_kgm2: r(real::IW),
        b_nms: r(real::B),
        h_m: r(real::H),
        g_mps2: r(real::G),
        // the deprecated single Cy, when set, stands for both axles
        cy_front_npr: if r(real::CY) > 0.0 {
            r(real::CY)
        } else {
            r(real::CY_FRONT)
        },
        cy_rear_npr: if r(real::CY) > 0.0 {
            r(real::CY)
        } else {
            r(real::CY_REAR)
        },
        cy_peak_load_factor: r(real::CY_PEAK_LOAD_FACTOR),
        friction_load_sensitivity: r(real::FRICTION_LOAD_SENSITIVITY),
        tire_curve: if values.integer[integer::TIRE_CURVE] == md::tirecurve::MAGIC_FORMULA {
            TireCurve::MagicFormula {
                shape_c: r(real::MF_SHAPE),
                curvature_e: r(real::MF_CURVATURE),
            }
        } else {
            TireCurve::Paper
        },
        tire_curve_x: TireCurve::MagicFormula {
            shape_c: r(real::MF_SHAPE_X),
            curvature_e: r(real::MF_CURVATURE_X),
        },
        k1: r(real::K1),
        k2: r(real::K2),
        k3: r(real::K3),
        k4: r(real::K4),
        l1: r(real::L1),
        l2: r(real::L2),
        l3: r(real::L3),
        mu_init: r(real::MU_INIT),
        mu_min: r(real::MU_MIN),
        mu_max: r(real::MU_MAX),
        vx_min_mps: r(real::VX_MIN),
        internal_step_s: r(real::INTERNAL_STEP_SIZE),
        excitation_threshold: r(real::EXCITATION_THRESHOLD),
        yaw_accel_cutoff_hz: r(real::YAW_ACCEL_CUTOFF),
        velocity_wheels: USE_WHEEL.map(|i| values.boolean[i]),
        slip_stiffness_per_load: r(real::SLIP_STIFFNESS_PER_LOAD),
        relaxation_length_x_m: r(real::RELAXATION_LENGTH_X),
        drag_area_m2: r(real::DRAG_AREA),
        rolling_resistance: r(real::ROLLING_RESISTANCE),
        mu_init_std: r(real::MU_INIT_STD),
        ekf_q_vx_m2ps3: r(real::EKF_PROCESS_NOISE_VX),
        ekf_q_vy_m2ps3: r(real::EKF_PROCESS_NOISE_VY),
        ekf_q_mu_1ps: r(real::EKF_PROCESS_NOISE_MU),
        ekf_ay_bias_init_std_mps2: r(real::EKF_AY_BIAS_INIT_STD),
        ekf_q_ay_bias_m2ps5: r(real::EKF_PROCESS_NOISE_AY_BIAS),
        ax_offset_init_std_mps2: r(real::AX_OFFSET_INIT_STD),
        ekf_q_ax_offset_m2ps5: r(real::EKF_PROCESS_NOISE_AX_OFFSET),
        ekf_cy_factor_init_std: r(real::EKF_CY_FACTOR_INIT_STD),
        ekf_q_cy_factor_1ps: r(real::EKF_PROCESS_NOISE_CY_FACTOR),
        ekf_q_mu_inconsistent_1ps: r(real::EKF_PROCESS_NOISE_MU_INCONSISTENT),
        ekf_r_vx_m2s: r(real::EKF_MEAS_NOISE_VX),
        ekf_r_fy_n2s: r(real::EKF_MEAS_NOISE_FY),
        model_error_rel: r(real::TIRE_MODEL_ERROR_REL),
        band_model_error_rel: r(real::BAND_TIRE_MODEL_ERROR_REL),
        combined_slip_error_weight: r(real::COMBINED_SLIP_ERROR_WEIGHT),
        accel_filter_tau_s: r(real::ACCEL_FILTER_TAU),
        conditioning: ConditioningParams {
            cutoff_hz: r(real::INPUT_CUTOFF),
            roll_gradient_rad_per_g: r(real::ROLL_GRADIENT),
            pitch_gradient_rad_per_g: r(real::PITCH_GRADIENT),
        },
        uncertainty: Uncertainty {
            cy_front_rel: r(real::UNCERTAINTY_CY_FRONT),
            cy_rear_rel: r(real::UNCERTAINTY_CY_REAR),
            tire_shape_rel: r(real::UNCERTAINTY_TIRE_SHAPE),
            mass_rel: r(real::UNCERTAINTY_MASS),
            yaw_inertia_rel: r(real::UNCERTAINTY_YAW_INERTIA),
            cg_position_m: r(real::UNCERTAINTY_CG_POSITION),
            slip_stiffness_rel: r(real::UNCERTAINTY_SLIP_STIFFNESS),
            friction_load_sensitivity: r(real::UNCERTAINTY_FRICTION_LOAD_SENSITIVITY),
            cy_peak_load_rel: r(real::UNCERTAINTY_CY_PEAK_LOAD_FACTOR),
            accel_x_mps2: r(real::UNCERTAINTY_AX),
            accel_y_mps2: r(real::UNCERTAINTY_AY),
        },
    }
}

pub fn inputs_from(values: &Values) -> Inputs {
    input_guard::unflatten(&INPUTS.map(|i| values.real[i]))
}

/// The inputs' [min, max] from the XML, in the order of [`INPUTS`].
fn input_ranges() -> [(f64, f64); CHANNELS] {
    INPUTS.map(|index| {
        md::INFO
            .variables
            .iter()
            .find(|v| v.causality == Causality::Input && v.index == index && v.base_type == fmi2::BaseType::Real)
            .map_or((f64::NEG_INFINITY, f64::INFINITY), |v| {
                (v.min.unwrap_or(f64::NEG_INFINITY), v.max.unwrap_or(f64::INFINITY))
            })
    })
}

fn hold_mode(values: &Values) -> bool {
    values.integer[integer::INPUT_FAULT_MODE] == md::inputfaultmode::HOLD
}

fn write_outputs(values: &mut Values, e: &Estimate) {
    let v = &mut values.real;
    v[real::VX_EST] = e.vx_mps;
    v[real::VY_EST] = e.vy_mps;
    v[real::MU_EST] = e.mu;
    v[real::SIDESLIP_EST] = e.sideslip_rad;
    for i in 0..WHEELS {
        v[FX_EST[i]] = e.fx_n[i];
        v[FY_EST[i]] = e.fy_n[i];
    }
    v[real::MU_LOWER] = e.mu_lower;
    v[real::MU_UPPER] = e.mu_upper;
    v[real::EXCITATION] = e.excitation;
    v[real::AY_BIAS_EST] = e.ay_bias_mps2;
    v[real::AX_BIAS_EST] = e.ax_bias_mps2;
    v[real::CY_FACTOR_EST] = e.cy_factor;
    for (side, [mu, lower, upper]) in e.sides.iter().zip(SIDE_OUTPUTS) {
        v[mu] = side.mu;
        v[lower] = side.mu_lower;
        v[upper] = side.mu_upper;
    }
    values.boolean[boolean::MU_INFORMED] = e.mu_informed;
    values.integer[integer::VX_WHEELS_USED] = i32::from(e.vx_wheels_used);
}

/// The running estimator and its input conditioning.
#[derive(Clone, Debug)]
struct Running {
    observer: Observer,
    guard: InputGuard,
    hold: bool,
    max_wheel_accel_radps2: f64,
    ranges: [(f64, f64); CHANNELS],
    held_report: HeldReport,
}

/// Simulated seconds between two messages about held inputs while the same channels stay
/// held: a sensor that drops out for minutes must not flood the importer's log.
const HELD_REPORT_INTERVAL_S: f64 = 1.0;

/// What the last message about held inputs said, for the rate limit; part of the log, not
/// of the estimate, so an FMU state does not carry it.
#[derive(Clone, Copy, Debug)]
struct HeldReport {
    channels: u16,
    at_s: f64,
    /// steps with held inputs since that message
    steps_since: u32,
}

impl Default for HeldReport {
    fn default() -> Self {
        HeldReport {
            channels: 0,
            at_s: f64::NEG_INFINITY,
            steps_since: 0,
        }
    }
}

impl HeldReport {
    /// A step that held `channels` (not 0): fmi2Warning, and a message when other
    /// channels are held than in the last one, or the interval has passed.
    fn held(&mut self, ctx: &mut StepContext, channels: u16, t_s: f64) {
        let due = channels != self.channels || t_s - self.at_s >= HELD_REPORT_INTERVAL_S;
        if !due {
            self.steps_since += 1;
            ctx.warn_quietly();
            return;
        }
        let steps = std::mem::take(&mut self.steps_since);
        let since = if self.at_s.is_finite() {
            format!(
                "; {steps} step(s) held inputs since the last message at t = {:.4} s",
                self.at_s
            )
        } else {
            String::new()
        };
        (self.channels, self.at_s) = (channels, t_s);
        ctx.warn(log_category::LOG_HELD_INPUTS, || {
            format!(
                "t = {t_s:.4} s: holding {} at the last valid value (not finite, out of range, or a wheel speed faster than maxWheelAcceleration allows){since}",
                held_names(channels)
            )
        });
    }
}

/// The XML names of the channels whose bits are set (bit k: `INPUTS[k]`).
fn held_names(channels: u16) -> String {
    let name = |k: usize| {
        md::INFO
            .variables
            .iter()
            .find(|v| v.base_type == fmi2::BaseType::Real && v.index == INPUTS[k])
            .map_or("?", |v| v.name)
    };
    let names: Vec<&str> = (0..CHANNELS).filter(|&k| channels & (1 << k) != 0).map(name).collect();
    names.join(", ")
}

/// The FMU's model: no observer until initialization has read the parameters.
#[derive(Clone, Debug, Default)]
pub struct VelocityFrictionObserver {
    running: Option<Running>,
}

fn start(values: &Values) -> Result<Running, String> {
    let max_wheel_accel_radps2 = values.real[real::MAX_WHEEL_ACCELERATION];
    // The layer has already refused non-finite parameter values.
    if max_wheel_accel_radps2 <= 0.0 {
        return Err(format!(
            "parameter maxWheelAcceleration = {max_wheel_accel_radps2} is invalid: must be > 0"
        ));
    }
    Ok(Running {
        observer: Observer::new(params_from(values)).map_err(|e| rejection(values, &e))?,
        guard: InputGuard::new(&inputs_from(&Values::from_starts(&md::INFO))),
        hold: hold_mode(values),
        max_wheel_accel_radps2,
        ranges: input_ranges(),
        held_report: HeldReport::default(),
    })
}

fn rejected(e: &ParamError) -> Rejected {
    Rejected {
        name: e.name,
        value: e.value,
        rule: e.rule,
    }
}

/// The core's verdict on the parameters (`Observer::new` checks them first, and only that
/// can fail), for `fmi2::rejection` to name in the XML's terms.
fn core_rejection(values: &Values) -> Option<Rejected> {
    params_from(values).validate().err().as_ref().map(rejected)
}

fn rejection(values: &Values, e: &ParamError) -> String {
    rejection::explain(&md::INFO, values, rejected(e), core_rejection)
}

/// The core's parameters as the importer set `values`, or the sentence naming the XML
/// parameter that makes them invalid (what initialization checks).
pub fn checked_params(values: &Values) -> Result<Params, String> {
    let params = params_from(values);
    params.validate().map_err(|e| rejection(values, &e))?;
    Ok(params)
}

impl Model for VelocityFrictionObserver {
    /// the core's state bytes (with the core's own codec header), then the input guard's
    const STATE_LAYOUT: u32 = 2;
    const INFO: &'static ModelInfo = &md::INFO;

    fn instantiate() -> Self {
        Self::default()
    }

    fn exit_initialization(&mut self, values: &mut Values, _start_time_s: f64) -> Result<(), String> {
        let mut running = start(values)?;
        // Inputs the importer set in initialization mode seed the estimate, so the outputs
        // at the start time are not vx = 0. An invalid one (possible in hold mode) leaves
        // the seeding to the first step, as does a car at rest.
        running.observer.seed_from(&inputs_from(values)).ok();
        write_outputs(values, &running.observer.estimate());
        values.integer[integer::HELD_INPUTS] = 0;
        self.running = Some(running);
        Ok(())
    }

    fn do_step(&mut self, ctx: &mut StepContext, values: &mut Values, t_s: f64, h_s: f64) -> Result<(), StepFailure> {
        let run = self.running.as_mut().ok_or("the observer is not initialized")?;
        let raw = inputs_from(values);
        let (inputs, held) = if run.hold {
            run.guard.condition(&raw, &run.ranges, run.max_wheel_accel_radps2, h_s)
        } else {
            (raw, 0)
        };
        run.observer.step(&inputs, h_s).map_err(|e| e.to_string())?;
        write_outputs(values, &run.observer.estimate());
        values.integer[integer::HELD_INPUTS] = held.count_ones() as i32;
        if held != 0 {
            run.held_report.held(ctx, held, t_s);
        }
        Ok(())
    }

    fn max_step_s(&self) -> f64 {
        self.running.as_ref().map_or(f64::INFINITY, |run| {
            run.observer.params().internal_step_s * observer::MAX_SUBSTEPS
        })
    }

    fn accepts_invalid_inputs(values: &Values) -> bool {
        hold_mode(values)
    }

    fn serialize(&self, out: &mut Vec<u8>) {
        if let Some(run) = &self.running {
            let mut w = Writer(out);
            w.bytes(&run.observer.state().to_bytes());
            run.guard.write(&mut w);
        }
    }

    fn deserialize(values: &Values, bytes: &[u8]) -> Result<Self, String> {
        if bytes.is_empty() {
            return Ok(Self::default());
        }
        let mut r = Reader::new(bytes);
        let mut running = start(values)?;
        running
            .observer
            .set_state(State::from_bytes(r.bytes()?).map_err(|e| e.to_string())?);
        running.guard = InputGuard::read(&mut r)?;
        r.finish()?;
        Ok(Self { running: Some(running) })
    }
}

fmi2::export_fmi2!(VelocityFrictionObserver);
fmi3::export_fmi3!(VelocityFrictionObserver);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xml_start_values_are_the_core_defaults() {
        assert_eq!(params_from(&Values::from_starts(&md::INFO)), Params::default());
    }

    #[test]
    fn every_real_parameter_of_the_xml_reaches_the_core() {
        // the Magic Formula's C and E count only with that curve selected
        let mut starts = Values::from_starts(&md::INFO);
        starts.integer[integer::TIRE_CURVE] = md::tirecurve::MAGIC_FORMULA;
        let reference = params_from(&starts);
        for v in md::INFO.variables.iter().filter(|v| {
            v.causality == Causality::Parameter
                && v.base_type == fmi2::BaseType::Real
                // the FMU's input guard reads it, not the core
                && v.index != real::MAX_WHEEL_ACCELERATION
        }) {
            let mut values = starts.clone();
            values.real[v.index] = values.real[v.index] * 1.5 + 0.25;
            assert_ne!(params_from(&values), reference, "{} is not mapped", v.name);
        }
    }

    /// Every value the core rejects is reported under the XML name the user set.
    #[test]
    fn a_rejected_parameter_is_named_as_in_the_xml() {
        let mut base = Values::from_starts(&md::INFO);
        base.integer[integer::TIRE_CURVE] = md::tirecurve::MAGIC_FORMULA;
        let reject =
            |values: &Values| core_rejection(values).map(|e| rejection::explain(&md::INFO, values, e, core_rejection));
        // the input guard reads maxWheelAcceleration, not the core
        let rejected =
            rejection::check_named_as_in_xml(&md::INFO, &base, &[real::MAX_WHEEL_ACCELERATION], core_rejection);
        assert!(rejected.as_ref().is_ok_and(|&n| n > 50), "{rejected:?}");
        let mut values = Values::from_starts(&md::INFO);
        values.real[real::CY_FRONT] = 0.0;
        assert_eq!(
            reject(&values).as_deref(),
            Some("parameter CyFront = 0 N/rad is invalid: must be > 0")
        );
        // a quantity two parameters feed
        let mut values = Values::from_starts(&md::INFO);
        values.real[real::LF] = 0.0;
        values.real[real::LR] = 0.0;
        assert_eq!(
            reject(&values).as_deref(),
            Some("parameter lf = 0 m is invalid: it makes lf_m + lr_m = 0, which must be > 0")
        );
    }

    #[test]
    fn xml_inputs_start_at_rest() {
        assert_eq!(inputs_from(&Values::from_starts(&md::INFO)), Inputs::default());
    }
}
