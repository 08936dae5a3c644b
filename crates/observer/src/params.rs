//! Observer parameters: vehicle data (the paper's Table 1, docs/design/observer.md), gains and tuning, with validation.

use std::fmt;

use crate::conditioning::ConditioningParams;
use crate::tire::TireCurve;

/// Which velocity/friction estimator runs on top of the force observer
/// (docs/design/observer.md, "The three defects of eq 30"). The two extended ones share the
/// extended mode's model (the yaw-moment equation, the axle residuals) and its band; both
/// were built and measured on the same truth (docs/observer-core.md), and the EKF is the
/// default because it measured better.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Estimator {
    /// Paper mode: eq 29-31 as published, with the right-turn sign fix (defect 1) applied.
    Paper,
    /// Extended mode's EKF on [vx, vy, mu] with front- and rear-axle residuals from the
    /// lateral-force and yaw-moment balances; fixes the (vy, mu) ambiguity (defect 2)
    /// (`extended/mod.rs`).
    #[default]
    Ekf,
    /// Extended mode's damped Gauss-Newton law on (vy, mu) at rate `gn_rate_1ps`, eq 30's
    /// kinematic prediction and l1 wheel-speed correction for vx (`gauss_newton.rs`).
    GaussNewton,
}

impl Estimator {
    /// The extended mode's estimators: the EKF and the Gauss-Newton law.
    pub fn is_extended(self) -> bool {
        self != Estimator::Paper
    }
}

/// All parameters of the observer. `Default` is the paper's Table 1 (docs/design/observer.md) with the product's
/// corrections (bf = br = 1.5 m, Iz = 2800 kg m^2, B = 0.05 N m s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Paper mode or one of extended mode's two (vy, mu) updates.
    pub estimator: Estimator,
    /// Rate of the Gauss-Newton law (fraction of the GN step taken per second), 1/s.
    pub gn_rate_1ps: f64,
    pub m_kg: f64,
    pub iz_kgm2: f64,
    pub lf_m: f64,
    pub lr_m: f64,
    pub bf_m: f64,
    pub br_m: f64,
    pub reff_m: f64,
    pub iw_kgm2: f64,
    /// Bearing friction B of eq 11, N m s/rad.
    pub b_nms: f64,
    pub h_m: f64,
    pub g_mps2: f64,
    /// Cornering stiffness Cy of eq 3, N/rad, per tire of the front axle ...
    pub cy_front_npr: f64,
    /// ... and of the rear axle: real cars differ front to rear by 1.2-2x.
    pub cy_rear_npr: f64,
    /// Load, as a multiple of the static wheel load, at which a tire's cornering stiffness
    /// peaks (Pacejka p_Ky2, `stiffness.rs`); 0 keeps Cy independent of the load.
    pub cy_peak_load_factor: f64,
    /// Load sensitivity of each tire's peak friction (Pacejka p_Dy2, `grip.rs`): a tire at
    /// load Fz grips mu (1 + p_D (Fz - Fz0) / Fz0); 0 keeps friction proportional to load.
    pub friction_load_sensitivity: f64,
    /// The normalized lateral force curve: eq 4 (default) or a Magic Formula fitted to the
    /// car's tires, like Cy.
    pub tire_curve: TireCurve,
    /// The normalized longitudinal force curve over q = C_kappa kappa / mu: a Magic Formula
    /// (shape C_x, curvature E_x), for the longitudinal saturation bounds.
    pub tire_curve_x: TireCurve,
    /// Super-twisting gains of eq 14 (same for all wheels).
    pub k1: f64,
    pub k2: f64,
    pub k3: f64,
    pub k4: f64,
    /// Eq 30 gains. Paper mode uses them as published: `l1` on the wheel-speed innovation
    /// (1/s), `l2` on the lateral residual (1/(kg s)), `l3` on the friction update, whose
    /// residual is weighted by the normalized sensitivity (see `paper.rs`). Extended mode
    /// does not use `l2`/`l3`; its vx channel has the EKF gain instead of `l1`.
    pub l1: f64,
    pub l2: f64,
    pub l3: f64,
    pub mu_init: f64,
    pub mu_min: f64,
    pub mu_max: f64,
    /// Below this speed the slip angles are meaningless: vy and mu updates freeze.
    pub vx_min_mps: f64,
    pub internal_step_s: f64,
    /// mu is updated only while the excitation measure (0..1, `lateral::excitation`) is at or
    /// above this value.
    pub excitation_threshold: f64,
    /// Cut-off of the second-order filter behind the causal yaw-acceleration derivative; the
    /// lateral-force and Fx-moment channels go through the same filter so they stay aligned.
    pub yaw_accel_cutoff_hz: f64,
    /// Wheels (fl, fr, rl, rr) that feed the wheel-speed vx. Default: the front axle, which
    /// is not driven on this rear-driven car, so drive slip does not bias vx.
    pub velocity_wheels: [bool; 4],
    /// Longitudinal slip stiffness per unit load, dFx/dkappa / Fz at zero slip: the wheel
    /// speeds are corrected by the linear slip Fx / (C_kappa Fz) (`wheel_speed.rs`).
    pub slip_stiffness_per_load: f64,
    /// The tires' longitudinal relaxation length, m: the slip their force follows lags the
    /// wheel's kinematic slip over this rolled distance. Not modelled; while forces change
    /// its lag is a doubt of the wheels' saturation bounds (`bounds::wheels::wheel_reading`).
    pub relaxation_length_x_m: f64,
    /// Drag coefficient times frontal area, m^2: the drag it gives is taken off the measured
    /// acceleration before that bounds mu from below.
    pub drag_area_m2: f64,
    /// Rolling resistance coefficient: an allowance, in g, taken off the measured
    /// acceleration before it bounds mu (rolling resistance decelerates without friction).
    pub rolling_resistance: f64,
    /// Standard deviation of the initial mu guess (extended mode's initial covariance and
    /// the band before any information arrived).
    pub mu_init_std: f64,
    /// EKF process noise density of vx (accelerometer error), (m/s)^2/s.
    pub ekf_q_vx_m2ps3: f64,
    /// EKF process noise density of vy, (m/s)^2/s: how far the kinematic integration
    /// `vy' = ay - r vx` may drift. The default 0.001 (a white ay error of 3 mg/sqrt(Hz))
    /// lets the kinematics hold vy where the tire model alone cannot, e.g. after a road
    /// change; it assumes an ay free of roll, bank and bias (docs/bench-results.md).
    pub ekf_q_vy_m2ps3: f64,
    /// EKF process noise density of mu (how fast the road may change), 1/s.
    pub ekf_q_mu_1ps: f64,
    /// Prior standard deviation of a constant lateral-accelerometer offset (sensor bias, or
    /// the gravity of body roll or road bank). > 0 adds the offset as a fourth EKF state,
    /// learned while driving straight and applied as known in turns; 0 (the default) keeps
    /// the three-state filter (it needs enough straight driving first, docs/bench-results.md).
    pub ekf_ay_bias_init_std_mps2: f64,
    /// Process noise density of that offset (how fast it may drift), (m/s^2)^2/s.
    pub ekf_q_ay_bias_m2ps5: f64,
    /// Prior standard deviation of the longitudinal accelerometer's offset (its bias and a
    /// road's grade), learned while the selected wheels roll without torque and taken off
    /// ax (`extended::ax_offset`), m/s^2; 0 = not learned.
    pub ax_offset_init_std_mps2: f64,
    /// Process noise density of that offset (how fast a road's grade may change),
    /// (m/s^2)^2/s.
    pub ekf_q_ax_offset_m2ps5: f64,
    /// Initial standard deviation of a factor on the cornering stiffness (Cy = factor *
    /// `cy_npr`, factor 1 at the start) that the EKF then estimates (extended mode); 0 keeps
    /// Cy as given (default).
    pub ekf_cy_factor_init_std: f64,
    /// Process noise density of that factor, 1/s.
    pub ekf_q_cy_factor_1ps: f64,
    /// Extra mu process noise density per unit of excess inconsistency (see
    /// `extended::INCONSISTENCY_SIGMAS`), 1/s.
    pub ekf_q_mu_inconsistent_1ps: f64,
    /// EKF measurement noise density of the wheel-speed vx, (m/s)^2 s.
    pub ekf_r_vx_m2s: f64,
    /// EKF measurement noise density floor of an axle lateral force, N^2 s.
    pub ekf_r_fy_n2s: f64,
    /// Relative tire-model error assumed for the axle lateral forces (1 = 100 %); it adds to
    /// the EKF measurement noise.
    pub model_error_rel: f64,
    /// Relative tire-model error behind the width of the band [mu_lower, mu_upper]. Larger
    /// than `model_error_rel`: the EKF is tuned on the observer's own tire model, the band
    /// must stay honest against a real tire. 5 % is what the bench measured against the
    /// Magic Formula plant (docs/bench-results.md): with 2 % the band missed the true mu in
    /// up to 8 % of the samples of scenarios 5.2, 5.4 and 5.5.
    pub band_model_error_rel: f64,
    /// Weight of the combined-slip error of an axle whose tires carry longitudinal force
    /// (`lateral::combined_slip_error_n`, the friction-ellipse gap) in the extended mode's
    /// measurement noise and in the band: 1 takes the gap as one standard deviation of the
    /// EKF's axle force and adds it to the band's model error; 0 ignores combined slip.
    pub combined_slip_error_weight: f64,
    /// Time constant of the low-pass on |a| behind the physical bound mu >= |a|/g.
    pub accel_filter_tau_s: f64,
    /// The inertial sensors as declared: the input low-pass, the body's roll and pitch
    /// gradients (`conditioning.rs`; off by default).
    pub conditioning: ConditioningParams,
    /// How well the car is known: the extended EKF considers these errors (`consider.rs`).
    pub uncertainty: Uncertainty,
}

/// One-sigma uncertainties of the car data that the extended mode's EKF considers without
/// estimating them (a Schmidt-Kalman filter, docs/design/honest-band.md):
/// relative (0.1 = 10 %) unless the unit says otherwise. All 0 gives the plain EKF.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Uncertainty {
    /// Front tires' cornering stiffness. A datasheet Cy holds to 10-20 % on the car:
    /// inflation pressure, temperature, wear and rim width move it by that much.
    pub cy_front_rel: f64,
    /// Rear tires' cornering stiffness, independent of the front's.
    pub cy_rear_rel: f64,
    /// The Magic Formula's shape factor C (the curve's fall beyond the peak); with eq 4,
    /// whose shape is fixed, it has no effect.
    pub tire_shape_rel: f64,
    /// Vehicle mass: a driver and full tank to four passengers and luggage is about +-5 %.
    pub mass_rel: f64,
    /// Yaw inertia: rarely measured, estimated from mass and wheelbase to about 10 %.
    pub yaw_inertia_rel: f64,
    /// Longitudinal position of the centre of gravity, m (loading shifts it by centimetres).
    pub cg_position_m: f64,
    /// Longitudinal slip stiffness per load (`Params::slip_stiffness_per_load`): it varies
    /// with the tire, its pressure and wear and the road's texture, more than Cy does. It
    /// widens the longitudinal saturation bounds (`bounds::wheels::longitudinal_bounds`) and is not
    /// one of the parameters the EKF considers.
    pub slip_stiffness_rel: f64,
    /// `Params::friction_load_sensitivity`, absolute: datasheets rarely give p_Dy2, and
    /// passenger-car tires lie between about -0.05 and -0.2.
    pub friction_load_sensitivity: f64,
    /// `Params::cy_peak_load_factor`, relative: how much an axle's stiffness drops under
    /// load transfer is rarely measured (p_Ky2 of passenger-car tires lies around 1.5-2.5).
    /// It widens the saturation bounds (`bounds::axles::lateral_bounds`) and is not one of the
    /// parameters the EKF considers.
    pub cy_peak_load_rel: f64,
    /// The longitudinal acceleration the observer integrates where no wheel measures vx
    /// (a stop, wheelspin), m/s^2: the accelerometer's offset left after calibration and
    /// learning, its drift, a levelling error of the pitch. vx's doubt grows by it each
    /// second of such dead reckoning (`vx::drift_vx_doubt`); a production MEMS
    /// accelerometer's offset over temperature is +-7 mg (0.07 m/s^2, Murata SCH16T).
    pub accel_x_mps2: f64,
    /// A lateral acceleration the kinematics vy' = ay - r vx integrate that the
    /// accelerometer does not feel, m/s^2: gravity's cross component on a banked road,
    /// g sin(bank) (0.49 m/s^2 on a 5 % bank; road crossfall is 2-2.5 %, superelevation in
    /// bends up to 8 %). Considered as a constant of this 1-sigma size, vy's covariance grows
    /// by its integral (`extended::ekf::Ekf::predict_process`) until the axle forces bound vy, so the
    /// saturation bounds doubt the slip angles as far as it may have moved them. An offset of
    /// the sensor itself is in ay and in the measured lateral force alike: that is the
    /// offset state's (`ekf_ay_bias_init_std_mps2`). With that state on, this is what a turn
    /// adds to the offset learned on the straight (a bend's superelevation), counted from
    /// each turn's start (`extended::Cycle::filter`).
    pub accel_y_mps2: f64,
}

impl Uncertainty {
    /// Nothing considered: the plain EKF.
    pub const NONE: Uncertainty = Uncertainty {
        cy_front_rel: 0.0,
        cy_rear_rel: 0.0,
        tire_shape_rel: 0.0,
        mass_rel: 0.0,
        yaw_inertia_rel: 0.0,
        cg_position_m: 0.0,
        slip_stiffness_rel: 0.0,
        friction_load_sensitivity: 0.0,
        cy_peak_load_rel: 0.0,
        accel_x_mps2: 0.0,
        accel_y_mps2: 0.0,
    };

    /// The standard deviations of the considered parameters that the measurements depend
    /// on, in the order of `considered.rs` (`accel_y_mps2`, which the process model depends
    /// on, is considered apart: `consider.rs`).
    pub fn std_devs(&self) -> [f64; crate::considered::N_PARAMS] {
        [
            self.cy_front_rel,
            self.cy_rear_rel,
            self.tire_shape_rel,
            self.mass_rel,
            self.yaw_inertia_rel,
            self.cg_position_m,
            self.friction_load_sensitivity,
        ]
    }

    pub fn is_none(&self) -> bool {
        self.std_devs().iter().all(|&s| s == 0.0)
            && self.slip_stiffness_rel == 0.0
            && self.cy_peak_load_rel == 0.0
            && self.accel_x_mps2 == 0.0
            && self.accel_y_mps2 == 0.0
    }
}

impl Default for Uncertainty {
    fn default() -> Self {
        Uncertainty {
            cy_front_rel: 0.1,
            cy_rear_rel: 0.1,
            tire_shape_rel: 0.1,
            mass_rel: 0.05,
            yaw_inertia_rel: 0.1,
            cg_position_m: 0.05,
            slip_stiffness_rel: 0.2,
            friction_load_sensitivity: 0.1,
            cy_peak_load_rel: 0.25,
            accel_x_mps2: 0.05,
            accel_y_mps2: 0.0,
        }
    }
}

impl Default for Params {
    fn default() -> Self {
        Params {
            estimator: Estimator::Ekf,
            gn_rate_1ps: 3.0,
            m_kg: 1723.0,
            iz_kgm2: 2800.0,
            lf_m: 1.232,
            lr_m: 1.468,
            bf_m: 1.5,
            br_m: 1.5,
            reff_m: 0.353,
            iw_kgm2: 1.5,
            b_nms: 0.05,
            h_m: 0.46,
            g_mps2: 9.81,
            cy_front_npr: 19350.0,
            cy_rear_npr: 19350.0,
            cy_peak_load_factor: 0.0,
            friction_load_sensitivity: 0.0,
            tire_curve: TireCurve::Paper,
            tire_curve_x: TireCurve::MagicFormula {
                shape_c: 1.65,
                curvature_e: 0.0,
            },
            k1: 300.0,
            k2: 30.0,
            k3: 22000.0,
            k4: 300.0,
            l1: 2.0,
            l2: 2.0e-3,
            l3: 1.0e-4,
            mu_init: 0.5,
            mu_min: 0.05,
            mu_max: 1.5,
            vx_min_mps: 3.0,
            internal_step_s: 1.0e-3,
            excitation_threshold: 0.03,
            yaw_accel_cutoff_hz: 5.0,
            velocity_wheels: [true, true, false, false],
            slip_stiffness_per_load: 18.0,
            relaxation_length_x_m: 0.3,
            drag_area_m2: 0.7,
            rolling_resistance: 0.015,
            mu_init_std: 0.5,
            ekf_q_vx_m2ps3: 0.05,
            ekf_q_vy_m2ps3: 0.001,
            ekf_q_mu_1ps: 1.0e-2,
            ekf_ay_bias_init_std_mps2: 0.0,
            ekf_q_ay_bias_m2ps5: 1.0e-4,
            ax_offset_init_std_mps2: 0.5,
            ekf_q_ax_offset_m2ps5: 1.0e-4,
            ekf_cy_factor_init_std: 0.0,
            ekf_q_cy_factor_1ps: 1.0e-4,
            ekf_q_mu_inconsistent_1ps: 0.02,
            ekf_r_vx_m2s: 0.01,
            ekf_r_fy_n2s: 100.0,
            model_error_rel: 0.02,
            band_model_error_rel: 0.05,
            combined_slip_error_weight: 1.0,
            accel_filter_tau_s: 0.2,
            conditioning: ConditioningParams::default(),
            uncertainty: Uncertainty::default(),
        }
    }
}

/// A rejected parameter: its name, value and the rule it breaks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamError {
    pub name: &'static str,
    pub value: f64,
    pub rule: &'static str,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter {} = {} is invalid: {}", self.name, self.value, self.rule)
    }
}

impl std::error::Error for ParamError {}

fn check(name: &'static str, value: f64, ok: bool, rule: &'static str) -> Result<(), ParamError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(ParamError { name, value, rule })
    }
}

fn positive(name: &'static str, value: f64) -> Result<(), ParamError> {
    check(name, value, value > 0.0, "must be > 0")
}

fn non_negative(name: &'static str, value: f64) -> Result<(), ParamError> {
    check(name, value, value >= 0.0, "must be >= 0")
}

/// A doubt of gravity's component along or across the road, m/s^2: >= 0 and at most g
/// (`rule` says which component); a larger one would only overflow the covariance it feeds.
fn gravity_share(name: &'static str, value: f64, g_mps2: f64, rule: &'static str) -> Result<(), ParamError> {
    non_negative(name, value)?;
    check(name, value, value <= g_mps2, rule)
}

impl Params {
    /// The time over which a tire's force follows its slip at `vx_mps` (the relaxation
    /// length rolled, the speed floored at `vx_min_mps`), s: the lag the wheels' bounds
    /// doubt (`bounds::wheels::wheel_reading`) and the ramp's linear force takes (`slip_slope.rs`).
    pub fn relaxation_time_x_s(&self, vx_mps: f64) -> f64 {
        self.relaxation_length_x_m / vx_mps.abs().max(self.vx_min_mps)
    }

    /// Rejects non-physical values; the error names the first offending parameter.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("m_kg", self.m_kg)?;
        positive("iz_kgm2", self.iz_kgm2)?;
        non_negative("lf_m", self.lf_m)?;
        non_negative("lr_m", self.lr_m)?;
        let wheelbase_m = self.lf_m + self.lr_m;
        check("lf_m + lr_m", wheelbase_m, wheelbase_m > 0.0, "must be > 0")?;
        positive("bf_m", self.bf_m)?;
        positive("br_m", self.br_m)?;
        positive("reff_m", self.reff_m)?;
        positive("iw_kgm2", self.iw_kgm2)?;
        non_negative("b_nms", self.b_nms)?;
        non_negative("h_m", self.h_m)?;
        non_negative("drag_area_m2", self.drag_area_m2)?;
        non_negative("rolling_resistance", self.rolling_resistance)?;
        // 1/g scales every acceleration into friction: a vanishing g makes 0 * inf of a car
        // at rest (a fuzzer's 5e-324); any planet a car drives on lies well inside
        check(
            "g_mps2",
            self.g_mps2,
            (1.0..=100.0).contains(&self.g_mps2),
            "must be in [1, 100] m/s^2",
        )?;
        positive("cy_front_npr", self.cy_front_npr)?;
        positive("cy_rear_npr", self.cy_rear_npr)?;
        check(
            "cy_peak_load_factor",
            self.cy_peak_load_factor,
            self.cy_peak_load_factor == 0.0 || self.cy_peak_load_factor >= 0.5,
            "must be 0 (off) or >= 0.5",
        )?;
        check(
            "friction_load_sensitivity",
            self.friction_load_sensitivity,
            self.friction_load_sensitivity.abs() < 1.0,
            "must lie in (-1, 1)",
        )?;
        if let TireCurve::MagicFormula { shape_c, curvature_e } = self.tire_curve {
            check(
                "tire_shape_c",
                shape_c,
                (1.0..2.0).contains(&shape_c),
                "must lie in [1, 2)",
            )?;
            check("tire_curvature_e", curvature_e, curvature_e < 1.0, "must be < 1")?;
        }
        if let TireCurve::MagicFormula { shape_c, curvature_e } = self.tire_curve_x {
            check(
                "tire_shape_x",
                shape_c,
                (1.0..2.0).contains(&shape_c),
                "must lie in [1, 2)",
            )?;
            check("tire_curvature_x", curvature_e, curvature_e < 1.0, "must be < 1")?;
        }
        // Theorem 1 needs every force-observer gain strictly positive.
        positive("k1", self.k1)?;
        positive("k2", self.k2)?;
        positive("k3", self.k3)?;
        positive("k4", self.k4)?;
        positive("l1", self.l1)?;
        non_negative("l2", self.l2)?;
        non_negative("l3", self.l3)?;
        positive("mu_min", self.mu_min)?;
        check("mu_max", self.mu_max, self.mu_max > self.mu_min, "must be > mu_min")?;
        check(
            "mu_init",
            self.mu_init,
            self.mu_init >= self.mu_min && self.mu_init <= self.mu_max,
            "must lie in [mu_min, mu_max]",
        )?;
        positive("vx_min_mps", self.vx_min_mps)?;
        positive("slip_stiffness_per_load", self.slip_stiffness_per_load)?;
        positive("internal_step_s", self.internal_step_s)?;
        // The implicit force observer stays exact for any step, but the vehicle channels are
        // explicit: 10 ms is far beyond any sensible internal step.
        check(
            "internal_step_s",
            self.internal_step_s,
            self.internal_step_s <= 0.01,
            "must be <= 0.01 s",
        )?;
        check(
            "excitation_threshold",
            self.excitation_threshold,
            (0.0..=1.0).contains(&self.excitation_threshold),
            "must lie in [0, 1]",
        )?;
        positive("yaw_accel_cutoff_hz", self.yaw_accel_cutoff_hz)?;
        let selected = self.velocity_wheels.iter().filter(|&&w| w).count();
        if selected == 0 {
            return Err(ParamError {
                name: "velocity_wheels",
                value: 0.0,
                rule: "at least one wheel must feed the wheel-speed vx",
            });
        }
        positive("mu_init_std", self.mu_init_std)?;
        positive("gn_rate_1ps", self.gn_rate_1ps)?;
        non_negative("ekf_q_vx_m2ps3", self.ekf_q_vx_m2ps3)?;
        non_negative("ekf_q_vy_m2ps3", self.ekf_q_vy_m2ps3)?;
        non_negative("ekf_q_mu_1ps", self.ekf_q_mu_1ps)?;
        non_negative("ekf_q_mu_inconsistent_1ps", self.ekf_q_mu_inconsistent_1ps)?;
        non_negative("ekf_ay_bias_init_std_mps2", self.ekf_ay_bias_init_std_mps2)?;
        non_negative("ekf_q_ay_bias_m2ps5", self.ekf_q_ay_bias_m2ps5)?;
        gravity_share(
            "ax_offset_init_std_mps2",
            self.ax_offset_init_std_mps2,
            self.g_mps2,
            "must be <= g (gravity's along component on a grade)",
        )?;
        non_negative("ekf_q_ax_offset_m2ps5", self.ekf_q_ax_offset_m2ps5)?;
        non_negative("relaxation_length_x_m", self.relaxation_length_x_m)?;
        non_negative("ekf_cy_factor_init_std", self.ekf_cy_factor_init_std)?;
        non_negative("ekf_q_cy_factor_1ps", self.ekf_q_cy_factor_1ps)?;
        positive("ekf_r_vx_m2s", self.ekf_r_vx_m2s)?;
        positive("ekf_r_fy_n2s", self.ekf_r_fy_n2s)?;
        non_negative("model_error_rel", self.model_error_rel)?;
        non_negative("band_model_error_rel", self.band_model_error_rel)?;
        non_negative("combined_slip_error_weight", self.combined_slip_error_weight)?;
        positive("accel_filter_tau_s", self.accel_filter_tau_s)?;
        let c = &self.conditioning;
        non_negative("conditioning.cutoff_hz", c.cutoff_hz)?;
        for (name, v) in [
            ("conditioning.roll_gradient_rad_per_g", c.roll_gradient_rad_per_g),
            ("conditioning.pitch_gradient_rad_per_g", c.pitch_gradient_rad_per_g),
        ] {
            check(name, v, v.abs() <= 0.5, "must be in [-0.5, 0.5] rad per g")?;
        }
        let u = &self.uncertainty;
        non_negative("uncertainty.cy_front_rel", u.cy_front_rel)?;
        non_negative("uncertainty.cy_rear_rel", u.cy_rear_rel)?;
        non_negative("uncertainty.tire_shape_rel", u.tire_shape_rel)?;
        non_negative("uncertainty.mass_rel", u.mass_rel)?;
        non_negative("uncertainty.yaw_inertia_rel", u.yaw_inertia_rel)?;
        non_negative("uncertainty.cg_position_m", u.cg_position_m)?;
        non_negative("uncertainty.slip_stiffness_rel", u.slip_stiffness_rel)?;
        non_negative("uncertainty.friction_load_sensitivity", u.friction_load_sensitivity)?;
        non_negative("uncertainty.cy_peak_load_rel", u.cy_peak_load_rel)?;
        non_negative("uncertainty.accel_x_mps2", u.accel_x_mps2)?;
        gravity_share(
            "uncertainty.accel_y_mps2",
            u.accel_y_mps2,
            self.g_mps2,
            "must be <= g (gravity's cross component on a bank)",
        )?;
        Ok(())
    }

    pub(crate) fn wheelbase_m(&self) -> f64 {
        self.lf_m + self.lr_m
    }
}
