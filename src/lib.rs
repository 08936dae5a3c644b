//! The VelocityFrictionObserver FMU: maps the variables of
//! `modelDescription/VelocityFrictionObserver.xml` onto the estimator of the `observer`
//! crate. The FMI machinery is the generic `fmi2` layer; nothing here sees C.

use fmi2::{Model, ModelInfo, Values};
use observer::{Estimate, Inputs, Observer, ObserverMode, Params, State};

/// Generated from the XML by build.rs: store positions (`real::AX`, ...), value
/// references (`vr::AX`, ...), `GUID` and `INFO`.
pub mod md {
    include!(concat!(env!("OUT_DIR"), "/model_description.rs"));
}
use md::{boolean, integer, real};

const WHEELS: usize = 4;
const DELTA: [usize; WHEELS] = [real::DELTA_FL, real::DELTA_FR, real::DELTA_RL, real::DELTA_RR];
const OMEGA: [usize; WHEELS] = [real::OMEGA_FL, real::OMEGA_FR, real::OMEGA_RL, real::OMEGA_RR];
const TORQUE: [usize; WHEELS] = [real::TORQUE_FL, real::TORQUE_FR, real::TORQUE_RL, real::TORQUE_RR];
const FX_EST: [usize; WHEELS] = [real::FX_EST_FL, real::FX_EST_FR, real::FX_EST_RL, real::FX_EST_RR];
const FY_EST: [usize; WHEELS] = [real::FY_EST_FL, real::FY_EST_FR, real::FY_EST_RL, real::FY_EST_RR];
const USE_WHEEL: [usize; WHEELS] = [
    boolean::USEWHEELSPEED_FL,
    boolean::USEWHEELSPEED_FR,
    boolean::USEWHEELSPEED_RL,
    boolean::USEWHEELSPEED_RR,
];

/// The parameters as the importer set them. Written as one struct literal without `..`,
/// so a parameter added to the core cannot be forgotten here.
pub fn params_from(values: &Values) -> Params {
    let r = |i: usize| values.real[i];
    Params {
        mode: if values.integer[integer::OBSERVERMODE] == md::observermode::PAPER {
            ObserverMode::Paper
        } else {
            ObserverMode::Extended
        },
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
        cy_npr: r(real::CY),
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
        internal_step_s: r(real::INTERNALSTEPSIZE),
        excitation_threshold: r(real::EXCITATIONTHRESHOLD),
        yaw_accel_cutoff_hz: r(real::YAWACCELCUTOFF),
        velocity_wheels: USE_WHEEL.map(|i| values.boolean[i]),
        mu_init_std: r(real::MUINITSTD),
        ekf_q_vx_m2ps3: r(real::EKFPROCESSNOISE_VX),
        ekf_q_vy_m2ps3: r(real::EKFPROCESSNOISE_VY),
        ekf_q_mu_1ps: r(real::EKFPROCESSNOISE_MU),
        ekf_q_mu_inconsistent_1ps: r(real::EKFPROCESSNOISE_MUINCONSISTENT),
        ekf_r_vx_m2s: r(real::EKFMEASNOISE_VX),
        ekf_r_fy_n2s: r(real::EKFMEASNOISE_FY),
        model_error_rel: r(real::TIREMODELERRORREL),
        accel_filter_tau_s: r(real::ACCELFILTERTAU),
    }
}

pub fn inputs_from(values: &Values) -> Inputs {
    let r = |i: usize| values.real[i];
    Inputs {
        ax_mps2: r(real::AX),
        ay_mps2: r(real::AY),
        yaw_rate_radps: r(real::YAWRATE),
        delta_rad: DELTA.map(r),
        omega_radps: OMEGA.map(r),
        torque_nm: TORQUE.map(r),
    }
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
    values.boolean[boolean::MU_INFORMED] = e.mu_informed;
}

/// The FMU's model: no observer until initialization has read the parameters.
#[derive(Clone, Debug, Default)]
pub struct VelocityFrictionObserver {
    observer: Option<Observer>,
}

impl Model for VelocityFrictionObserver {
    const INFO: &'static ModelInfo = &md::INFO;

    fn instantiate() -> Self {
        Self::default()
    }

    fn exit_initialization(&mut self, values: &mut Values, _start_time_s: f64) -> Result<(), String> {
        let observer = Observer::new(params_from(values)).map_err(|e| e.to_string())?;
        write_outputs(values, &observer.estimate());
        self.observer = Some(observer);
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, h_s: f64) -> Result<(), String> {
        let observer = self.observer.as_mut().ok_or("the observer is not initialized")?;
        observer.step(&inputs_from(values), h_s).map_err(|e| e.to_string())?;
        write_outputs(values, &observer.estimate());
        Ok(())
    }

    fn serialize(&self, out: &mut Vec<u8>) {
        if let Some(observer) = &self.observer {
            out.extend_from_slice(&observer.state().to_bytes());
        }
    }

    fn deserialize(values: &Values, bytes: &[u8]) -> Result<Self, String> {
        if bytes.is_empty() {
            return Ok(Self::default());
        }
        let mut observer = Observer::new(params_from(values)).map_err(|e| e.to_string())?;
        observer.set_state(State::from_bytes(bytes).map_err(|e| e.to_string())?);
        Ok(Self {
            observer: Some(observer),
        })
    }
}

fmi2::export_fmi2!(VelocityFrictionObserver);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xml_start_values_are_the_core_defaults() {
        assert_eq!(params_from(&Values::from_starts(&md::INFO)), Params::default());
    }

    #[test]
    fn xml_inputs_start_at_rest() {
        assert_eq!(inputs_from(&Values::from_starts(&md::INFO)), Inputs::default());
    }
}
