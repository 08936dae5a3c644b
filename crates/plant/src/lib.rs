//! The VehiclePlant FMU: maps the variables of `modelDescription/VehiclePlant.xml` onto the
//! two-track vehicle of [`model`]. The FMI machinery is the generic `fmi2` layer, the same
//! one the observer FMU uses; nothing here sees C.

pub mod model;

use fmi2::rejection::{self, Rejected};
use fmi2::{Model, ModelInfo, StepContext, StepFailure, Values};
use model::sensors::bus::BusTiming;
use model::sensors::imu::TiltParams;
use model::sensors::{Inertial, TorqueEstimate};
use model::{ParamError, Plant, PlantInputs, PlantOutputs, PlantParams, PlantState, SensorParams, StepError};

/// Generated from the XML by build.rs.
pub mod md {
    include!(concat!(env!("OUT_DIR"), "/model_description.rs"));
}
use md::{integer, real};

const DELTA: [usize; 4] = [real::DELTA_FL, real::DELTA_FR, real::DELTA_RL, real::DELTA_RR];
const OMEGA: [usize; 4] = [real::OMEGA_FL, real::OMEGA_FR, real::OMEGA_RL, real::OMEGA_RR];
const TORQUE: [usize; 4] = [real::TORQUE_FL, real::TORQUE_FR, real::TORQUE_RL, real::TORQUE_RR];
const FX: [usize; 4] = [real::FX_FL, real::FX_FR, real::FX_RL, real::FX_RR];
const FY: [usize; 4] = [real::FY_FL, real::FY_FR, real::FY_RL, real::FY_RR];
const FZ: [usize; 4] = [real::FZ_FL, real::FZ_FR, real::FZ_RL, real::FZ_RR];
const ALPHA: [usize; 4] = [real::ALPHA_FL, real::ALPHA_FR, real::ALPHA_RL, real::ALPHA_RR];
const KAPPA: [usize; 4] = [real::KAPPA_FL, real::KAPPA_FR, real::KAPPA_RL, real::KAPPA_RR];

/// The parameters as the importer set them; one struct literal without `..`, so a
/// parameter added to the model cannot be forgotten here. The road mu before the first
/// step is the `mu_road` input's value at initialization.
pub fn params_from(values: &Values) -> PlantParams {
    let r = |i: usize| values.real[i];
    PlantParams {
        mass_kg: r(real::MASS),
        yaw_inertia_kgm2: r(real::YAW_INERTIA),
        lf_m: r(real::LF),
        lr_m: r(real::LR),
        track_f_m: r(real::TRACK_FRONT),
        track_r_m: r(real::TRACK_REAR),
        cg_height_m: r(real::CG_HEIGHT),
        gravity_mps2: r(real::G),
        air_density_kgpm3: r(real::AIR_DENSITY),
        drag_area_m2: r(real::DRAG_AREA),
        wheel_radius_m: r(real::WHEEL_RADIUS),
        wheel_inertia_kgm2: r(real::WHEEL_INERTIA),
        bearing_friction_nms_per_rad: r(real::BEARING_FRICTION),
        steering_ratio: r(real::STEERING_RATIO),
        ackermann_fraction: r(real::ACKERMANN_FRACTION),
        max_road_wheel_angle_rad: r(real::MAX_ROAD_WHEEL_ANGLE),
        cornering_stiffness_f_n_per_rad: r(real::CORNERING_STIFFNESS_FRONT),
        cornering_stiffness_r_n_per_rad: r(real::CORNERING_STIFFNESS_REAR),
        cornering_stiffness_peak_load_factor: r(real::CORNERING_STIFFNESS_PEAK_LOAD_FACTOR),
        slip_stiffness_per_load: r(real::SLIP_STIFFNESS_PER_LOAD),
        mf_shape_x: r(real::MF_SHAPE_X),
        mf_curvature_x: r(real::MF_CURVATURE_X),
        mf_shape_y: r(real::MF_SHAPE_Y),
        mf_curvature_y: r(real::MF_CURVATURE_Y),
        friction_load_sensitivity: r(real::FRICTION_LOAD_SENSITIVITY),
        relaxation_length_x_m: r(real::RELAXATION_LENGTH_X),
        relaxation_length_y_m: r(real::RELAXATION_LENGTH_Y),
        low_speed_damping_s: r(real::LOW_SPEED_DAMPING),
        low_speed_threshold_mps: r(real::LOW_SPEED_THRESHOLD),
        max_drive_torque_nm: r(real::MAX_DRIVE_TORQUE),
        driver_kp_nms_per_m: r(real::DRIVER_KP),
        driver_ki_nm_per_m: r(real::DRIVER_KI),
        driver_max_brake_torque_nm: r(real::DRIVER_MAX_BRAKE_TORQUE),
        differential_lock_ratio: r(real::DIFFERENTIAL_LOCK_RATIO),
        brake_balance_front: r(real::BRAKE_BALANCE_FRONT),
        brake_smoothing_radps: r(real::BRAKE_SMOOTHING),
        abs_slip_over_peak: r(real::ABS_SLIP_OVER_PEAK),
        abs_min_speed_mps: r(real::ABS_MIN_SPEED),
        traction_slip_over_peak: r(real::TRACTION_SLIP_OVER_PEAK),
        abs_cycle_time_s: r(real::ABS_CYCLE_TIME),
        abs_pi_proportional_nm: r(real::ABS_PI_PROPORTIONAL_GAIN),
        abs_pi_integral_nm_per_s: r(real::ABS_PI_INTEGRAL_GAIN),
        abs_pi_torque_limit_nm: r(real::ABS_PI_TORQUE_LIMIT),
        noise_peak_fraction: r(real::NOISE_PEAK_FRACTION),
        noise_accel_peak_mps2: r(real::NOISE_ACCEL_PEAK),
        noise_yaw_rate_peak_radps: r(real::NOISE_YAW_RATE_PEAK),
        noise_omega_peak_radps: r(real::NOISE_OMEGA_PEAK),
        sensor_bias_ax_mps2: r(real::SENSOR_BIAS_AX),
        sensor_bias_ay_mps2: r(real::SENSOR_BIAS_AY),
        sensor_bias_yaw_rate_radps: r(real::SENSOR_BIAS_YAW_RATE),
        // The XML bounds the seed to min = 0, so the conversion never fails.
        noise_seed: u64::try_from(values.integer[integer::NOISE_SEED]).unwrap_or(0),
        sensors: sensors_from(values),
        initial_speed_mps: r(real::INITIAL_SPEED),
        initial_mu_road: r(real::MU_ROAD),
        initial_mu_road_left: r(real::MU_ROAD_LEFT),
        initial_mu_road_right: r(real::MU_ROAD_RIGHT),
        initial_road_bank_rad: r(real::ROAD_BANK),
        initial_road_grade_rad: r(real::ROAD_GRADE),
        internal_step_s: r(real::INTERNAL_STEP_SIZE),
        load_transfer_time_constant_s: r(real::LOAD_TRANSFER_TIME_CONSTANT),
    }
}

/// The sensor model's parameters as the importer set them.
fn sensors_from(values: &Values) -> SensorParams {
    let r = |i: usize| values.real[i];
    let bus = |period: usize, latency: usize| BusTiming {
        period_s: r(period),
        latency_s: r(latency),
    };
    SensorParams {
        tilt: TiltParams {
            roll_gradient_rad_per_g: r(real::ROLL_GRADIENT),
            pitch_gradient_rad_per_g: r(real::PITCH_GRADIENT),
            roll_time_constant_s: r(real::ROLL_TIME_CONSTANT),
            pitch_time_constant_s: r(real::PITCH_TIME_CONSTANT),
        },
        vibration_std: Inertial {
            ax: r(real::VIBRATION_AX),
            ay: r(real::VIBRATION_AY),
            yaw_rate: r(real::VIBRATION_YAW_RATE),
        },
        vibration_band_low_hz: r(real::VIBRATION_BAND_LOW),
        vibration_band_high_hz: r(real::VIBRATION_BAND_HIGH),
        bias_drift_std: Inertial {
            ax: r(real::BIAS_DRIFT_AX),
            ay: r(real::BIAS_DRIFT_AY),
            yaw_rate: r(real::BIAS_DRIFT_YAW_RATE),
        },
        bias_drift_time_constant_s: r(real::BIAS_DRIFT_TIME_CONSTANT),
        drive_torque: TorqueEstimate {
            gain: r(real::DRIVE_TORQUE_GAIN),
            lag_s: r(real::DRIVE_TORQUE_LAG),
        },
        brake_torque: TorqueEstimate {
            gain: r(real::BRAKE_TORQUE_GAIN),
            lag_s: r(real::BRAKE_TORQUE_LAG),
        },
        // The XML bounds the teeth to [0, 1000].
        wheel_teeth: u32::try_from(values.integer[integer::WHEEL_TEETH]).unwrap_or(0),
        wheel_edge_resolution_s: r(real::WHEEL_EDGE_RESOLUTION),
        imu_bus: bus(real::IMU_PERIOD, real::IMU_LATENCY),
        steering_bus: bus(real::STEERING_PERIOD, real::STEERING_LATENCY),
        torque_bus: bus(real::TORQUE_PERIOD, real::TORQUE_LATENCY),
        wheel_speed_bus: bus(real::WHEEL_SPEED_PERIOD, real::WHEEL_SPEED_LATENCY),
    }
}

pub fn inputs_from(values: &Values) -> PlantInputs {
    PlantInputs {
        steering_wheel_angle_rad: values.real[real::STEERING_WHEEL_ANGLE],
        mu_road: values.real[real::MU_ROAD],
        mu_road_left: values.real[real::MU_ROAD_LEFT],
        mu_road_right: values.real[real::MU_ROAD_RIGHT],
        speed_setpoint_mps: values.real[real::SPEED_SETPOINT],
        brake_torque_command_nm: values.real[real::BRAKE_TORQUE_COMMAND],
        road_bank_rad: values.real[real::ROAD_BANK],
        road_grade_rad: values.real[real::ROAD_GRADE],
    }
}

fn write_outputs(values: &mut Values, o: &PlantOutputs) {
    let v = &mut values.real;
    v[real::AX] = o.ax_mps2;
    v[real::AY] = o.ay_mps2;
    v[real::YAW_RATE] = o.yaw_rate_radps;
    v[real::VX] = o.vx_mps;
    v[real::VY] = o.vy_mps;
    v[real::SIDESLIP] = o.sideslip_rad;
    v[real::MU] = o.mu;
    v[real::MU_LEFT] = o.mu_left;
    v[real::MU_RIGHT] = o.mu_right;
    v[real::AX_TRUE] = o.ax_true_mps2;
    v[real::AY_TRUE] = o.ay_true_mps2;
    v[real::ROLL] = o.roll_rad;
    v[real::PITCH] = o.pitch_rad;
    for i in 0..4 {
        v[DELTA[i]] = o.delta_rad[i];
        v[OMEGA[i]] = o.omega_radps[i];
        v[TORQUE[i]] = o.torque_nm[i];
        v[FX[i]] = o.fx_n[i];
        v[FY[i]] = o.fy_n[i];
        v[FZ[i]] = o.fz_n[i];
        v[ALPHA[i]] = o.alpha_rad[i];
        v[KAPPA[i]] = o.kappa[i];
    }
}

/// The FMU's model: no vehicle until initialization has read the parameters.
#[derive(Clone, Debug, Default)]
pub struct VehiclePlant {
    plant: Option<Plant>,
}

fn rejected(e: &ParamError) -> Rejected {
    Rejected {
        name: e.name,
        value: e.value,
        rule: e.rule,
    }
}

/// The model's verdict on the parameters (`Plant::new` checks them first, and only that can
/// fail), for `fmi2::rejection` to name in the XML's terms.
fn model_rejection(values: &Values) -> Option<Rejected> {
    params_from(values).validate().err().as_ref().map(rejected)
}

fn rejection(values: &Values, e: &ParamError) -> String {
    rejection::explain(&md::INFO, values, rejected(e), model_rejection)
}

impl Model for VehiclePlant {
    const INFO: &'static ModelInfo = &md::INFO;
    const STATE_LAYOUT: u32 = 1;

    fn instantiate() -> Self {
        Self::default()
    }

    fn exit_initialization(&mut self, values: &mut Values, _start_time_s: f64) -> Result<(), String> {
        inputs_from(values).validate().map_err(|e| e.to_string())?;
        let plant = Plant::new(params_from(values)).map_err(|e| rejection(values, &e))?;
        write_outputs(values, &plant.outputs());
        self.plant = Some(plant);
        Ok(())
    }

    fn do_step(&mut self, _ctx: &mut StepContext, values: &mut Values, t_s: f64, h_s: f64) -> Result<(), StepFailure> {
        let plant = self.plant.as_mut().ok_or("the plant is not initialized")?;
        match plant.step(&inputs_from(values), h_s) {
            Ok(()) => {}
            // the plant rolled its state back: intact at t_s, and a shorter step may pass
            Err(e @ StepError::NonFinite) => {
                return Err(StepFailure::Discard {
                    reached_s: t_s,
                    terminate: false,
                    why: e.to_string(),
                });
            }
            Err(e) => return Err(StepFailure::Error(e.to_string())),
        }
        write_outputs(values, &plant.outputs());
        Ok(())
    }

    fn max_step_s(&self) -> f64 {
        self.plant
            .as_ref()
            .map_or(f64::INFINITY, |p| p.params().internal_step_s * model::MAX_SUBSTEPS)
    }

    fn serialize(&self, out: &mut Vec<u8>) {
        if let Some(plant) = &self.plant {
            out.extend_from_slice(&plant.state().to_bytes());
        }
    }

    fn deserialize(values: &Values, bytes: &[u8]) -> Result<Self, String> {
        if bytes.is_empty() {
            return Ok(Self::default());
        }
        let mut plant = Plant::new(params_from(values)).map_err(|e| rejection(values, &e))?;
        plant.set_state(PlantState::from_bytes(bytes).map_err(|e| e.to_string())?);
        Ok(Self { plant: Some(plant) })
    }
}

fmi2::export_fmi2!(VehiclePlant);
fmi3::export_fmi3!(VehiclePlant);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xml_start_values_are_the_model_defaults() {
        assert_eq!(params_from(&Values::from_starts(&md::INFO)), PlantParams::default());
        assert_eq!(inputs_from(&Values::from_starts(&md::INFO)), PlantInputs::default());
    }

    /// Every value the model rejects is reported under the XML name the user set.
    #[test]
    fn a_rejected_parameter_is_named_as_in_the_xml() {
        let base = Values::from_starts(&md::INFO);
        let rejected = rejection::check_named_as_in_xml(&md::INFO, &base, &[], model_rejection);
        assert!(rejected.as_ref().is_ok_and(|&n| n > 50), "{rejected:?}");
    }

    /// A latency without a period is named, not the other bus's period of the same value
    /// (resetting that one would only trade this rejection for another).
    #[test]
    fn a_latency_without_its_period_is_named_before_another_bus_of_the_same_value() {
        let mut values = Values::from_starts(&md::INFO);
        values.real[real::IMU_PERIOD] = 0.01;
        values.real[real::IMU_LATENCY] = 0.01;
        values.real[real::WHEEL_SPEED_LATENCY] = 0.01;
        let e = params_from(&values).validate().unwrap_err();
        let message = rejection(&values, &e);
        assert!(
            message.starts_with("parameter wheelSpeedLatency = 0.01 s is invalid"),
            "{message}"
        );
    }
}
