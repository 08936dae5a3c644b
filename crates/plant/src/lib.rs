//! The VehiclePlant FMU: maps the variables of `modelDescription/VehiclePlant.xml` onto the
//! two-track vehicle of [`model`]. The FMI machinery is the generic `fmi2` layer, the same
//! one the observer FMU uses; nothing here sees C.

pub mod model;

use fmi2::{Model, ModelInfo, Values};
use model::{Plant, PlantInputs, PlantOutputs, PlantParams, PlantState};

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
        yaw_inertia_kgm2: r(real::YAWINERTIA),
        lf_m: r(real::LF),
        lr_m: r(real::LR),
        track_f_m: r(real::TRACKFRONT),
        track_r_m: r(real::TRACKREAR),
        cg_height_m: r(real::CGHEIGHT),
        gravity_mps2: r(real::G),
        air_density_kgpm3: r(real::AIRDENSITY),
        drag_area_m2: r(real::DRAGAREA),
        wheel_radius_m: r(real::WHEELRADIUS),
        wheel_inertia_kgm2: r(real::WHEELINERTIA),
        bearing_friction_nms_per_rad: r(real::BEARINGFRICTION),
        steering_ratio: r(real::STEERINGRATIO),
        ackermann_fraction: r(real::ACKERMANNFRACTION),
        max_road_wheel_angle_rad: r(real::MAXROADWHEELANGLE),
        cornering_stiffness_f_n_per_rad: r(real::CORNERINGSTIFFNESSFRONT),
        cornering_stiffness_r_n_per_rad: r(real::CORNERINGSTIFFNESSREAR),
        cornering_stiffness_peak_load_factor: r(real::CORNERINGSTIFFNESSPEAKLOADFACTOR),
        slip_stiffness_per_load: r(real::SLIPSTIFFNESSPERLOAD),
        mf_shape_x: r(real::MFSHAPEX),
        mf_curvature_x: r(real::MFCURVATUREX),
        mf_shape_y: r(real::MFSHAPEY),
        mf_curvature_y: r(real::MFCURVATUREY),
        friction_load_sensitivity: r(real::FRICTIONLOADSENSITIVITY),
        relaxation_length_x_m: r(real::RELAXATIONLENGTHX),
        relaxation_length_y_m: r(real::RELAXATIONLENGTHY),
        low_speed_damping_s: r(real::LOWSPEEDDAMPING),
        low_speed_threshold_mps: r(real::LOWSPEEDTHRESHOLD),
        max_drive_torque_nm: r(real::MAXDRIVETORQUE),
        driver_kp_nms_per_m: r(real::DRIVERKP),
        driver_ki_nm_per_m: r(real::DRIVERKI),
        driver_max_brake_torque_nm: r(real::DRIVERMAXBRAKETORQUE),
        differential_lock_ratio: r(real::DIFFERENTIALLOCKRATIO),
        brake_balance_front: r(real::BRAKEBALANCEFRONT),
        brake_smoothing_radps: r(real::BRAKESMOOTHING),
        noise_peak_fraction: r(real::NOISEPEAKFRACTION),
        noise_accel_peak_mps2: r(real::NOISEACCELPEAK),
        noise_yaw_rate_peak_radps: r(real::NOISEYAWRATEPEAK),
        noise_omega_peak_radps: r(real::NOISEOMEGAPEAK),
        sensor_bias_ax_mps2: r(real::SENSORBIASAX),
        sensor_bias_ay_mps2: r(real::SENSORBIASAY),
        sensor_bias_yaw_rate_radps: r(real::SENSORBIASYAWRATE),
        // The XML bounds the seed to min = 0, so the conversion never fails.
        noise_seed: u64::try_from(values.integer[integer::NOISESEED]).unwrap_or(0),
        initial_speed_mps: r(real::INITIALSPEED),
        initial_mu_road: r(real::MU_ROAD),
        internal_step_s: r(real::INTERNALSTEPSIZE),
        load_transfer_time_constant_s: r(real::LOADTRANSFERTIMECONSTANT),
    }
}

pub fn inputs_from(values: &Values) -> PlantInputs {
    PlantInputs {
        steering_wheel_angle_rad: values.real[real::STEERINGWHEELANGLE],
        mu_road: values.real[real::MU_ROAD],
        speed_setpoint_mps: values.real[real::SPEEDSETPOINT],
        brake_torque_command_nm: values.real[real::BRAKETORQUECOMMAND],
    }
}

fn write_outputs(values: &mut Values, o: &PlantOutputs) {
    let v = &mut values.real;
    v[real::AX] = o.ax_mps2;
    v[real::AY] = o.ay_mps2;
    v[real::YAWRATE] = o.yaw_rate_radps;
    v[real::VX] = o.vx_mps;
    v[real::VY] = o.vy_mps;
    v[real::SIDESLIP] = o.sideslip_rad;
    v[real::MU] = o.mu;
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

impl Model for VehiclePlant {
    const INFO: &'static ModelInfo = &md::INFO;

    fn instantiate() -> Self {
        Self::default()
    }

    fn exit_initialization(&mut self, values: &mut Values, _start_time_s: f64) -> Result<(), String> {
        inputs_from(values).validate().map_err(|e| e.to_string())?;
        let plant = Plant::new(params_from(values)).map_err(|e| e.to_string())?;
        write_outputs(values, &plant.outputs());
        self.plant = Some(plant);
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, _t_s: f64, h_s: f64) -> Result<(), String> {
        let plant = self.plant.as_mut().ok_or("the plant is not initialized")?;
        plant.step(&inputs_from(values), h_s).map_err(|e| e.to_string())?;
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
        let mut plant = Plant::new(params_from(values)).map_err(|e| e.to_string())?;
        plant.set_state(PlantState::from_bytes(bytes).map_err(|e| e.to_string())?);
        Ok(Self { plant: Some(plant) })
    }
}

fmi2::export_fmi2!(VehiclePlant);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xml_start_values_are_the_model_defaults() {
        assert_eq!(params_from(&Values::from_starts(&md::INFO)), PlantParams::default());
        assert_eq!(inputs_from(&Values::from_starts(&md::INFO)), PlantInputs::default());
    }
}
