// the standard library's functions check the models here, not run them
#![allow(clippy::disallowed_methods)]
//! Synthetic truth for the observer tests: the paper's vehicle model (eq 1-11) plus a yaw
//! equation with the same Iz, written independently of the observer's own code so that a
//! bug in a shared model function cannot hide itself.
#![allow(dead_code)]

use observer::{Estimate, Estimator, Inputs, Observer, Params};

pub const SPEED_80_KMH_MPS: f64 = 80.0 / 3.6;
pub const SAMPLE_S: f64 = 1e-3;
const TRUTH_SUBSTEPS: usize = 2;
/// Normalized longitudinal slip stiffness of the truth's tires (not observed by the model).
const CX_NORM: f64 = 10.0;

/// Deterministic PRNG (splitmix64) so noisy runs are reproducible.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// uniform in [-1, 1)
    pub fn symmetric(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

fn g_curve(q: f64) -> f64 {
    let a = q.abs().min(3.0);
    (a - a * a / 3.0 + a * a * a / 27.0) * q.signum()
}

/// The truth's lateral tire: eq 3-4 (the observer's default model), or a Magic Formula
/// written in Pacejka's own form in the slip angle itself (the observer's uses tan alpha).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum TruthTire {
    #[default]
    Eq4,
    MagicFormula {
        c: f64,
        e: f64,
    },
}

fn tire_fy(cy_npr: f64, tire: TruthTire, alpha: f64, fz: f64, mu: f64) -> f64 {
    match tire {
        TruthTire::Eq4 => {
            let q = cy_npr * alpha.tan() / (mu * fz);
            if q.abs() > 3.0 {
                mu * fz * alpha.signum()
            } else {
                mu * fz * g_curve(q)
            }
        }
        TruthTire::MagicFormula { c, e } => {
            let d = mu * fz;
            let b = cy_npr / (c * d);
            let bx = b * alpha;
            d * (c * (bx - e * (bx - bx.atan())).atan()).sin()
        }
    }
}

fn loads(p: &Params, ax: f64, ay: f64) -> [f64; 4] {
    let l = p.lf_m + p.lr_m;
    let (g, m, h) = (p.g_mps2, p.m_kg, p.h_m);
    let fzf = m * (p.lr_m * g - h * ax) / l;
    let fzr = m * (p.lf_m * g + h * ax) / l;
    let dfzf = m * h * ay * (p.lr_m * g - h * ax) / (l * g * p.bf_m);
    let dfzr = m * h * ay * (p.lf_m * g + h * ax) / (l * g * p.br_m);
    [fzf / 2.0 - dfzf, fzf / 2.0 + dfzf, fzr / 2.0 - dfzr, fzr / 2.0 + dfzr].map(|f| f.max(10.0))
}

#[derive(Clone, Copy, Debug, Default)]
pub struct TruthState {
    pub vx: f64,
    pub vy: f64,
    pub r: f64,
    pub omega: [f64; 4],
}

#[derive(Clone, Copy, Debug, Default)]
pub struct TruthSample {
    pub t: f64,
    pub state: TruthState,
    pub inputs: Inputs,
    pub fx: [f64; 4],
    pub fy: [f64; 4],
    pub mu: f64,
}

/// Vehicle with a speed controller on the rear (driven) axle and a steering profile.
pub struct Truth {
    pub p: Params,
    pub tire: TruthTire,
    /// combined slip: the side force shrinks with the drive force as on a friction ellipse,
    /// Fy = Fy_pure sqrt(1 - (Fx / mu Fz)^2); off, the tires carry both at full size
    pub friction_ellipse: bool,
    pub mu: f64,
    pub x: TruthState,
    pub t: f64,
    pub speed_set: f64,
    integ: f64,
    last_ax: f64,
    last_ay: f64,
    pub steer: Steer,
}

/// Front road-wheel angle: zero until `onset_s`, then a ramp of `ramp_s` to `target_rad`.
#[derive(Clone, Copy, Debug)]
pub struct Steer {
    pub onset_s: f64,
    pub ramp_s: f64,
    pub target_rad: f64,
}

impl Steer {
    pub fn at(&self, t: f64) -> f64 {
        if t <= self.onset_s {
            0.0
        } else {
            self.target_rad * ((t - self.onset_s) / self.ramp_s).min(1.0)
        }
    }
}

struct Eval {
    dx: TruthState,
    ax: f64,
    ay: f64,
    fx: [f64; 4],
    fy: [f64; 4],
}

impl Truth {
    pub fn new(p: Params, mu: f64, speed: f64, steer: Steer) -> Self {
        let omega = speed / p.reff_m;
        Truth {
            p,
            tire: TruthTire::Eq4,
            friction_ellipse: false,
            mu,
            x: TruthState {
                vx: speed,
                vy: 0.0,
                r: 0.0,
                omega: [omega; 4],
            },
            t: 0.0,
            speed_set: speed,
            integ: 0.0,
            last_ax: 0.0,
            last_ay: 0.0,
            steer,
        }
    }

    fn drive_torque(&self, x: &TruthState) -> f64 {
        // PI speed controller, torque per rear wheel
        800.0 * (self.speed_set - x.vx) + self.integ
    }

    fn eval(&self, x: &TruthState, delta_f: f64, t_rear: f64) -> Eval {
        let p = &self.p;
        let xs = [p.lf_m, p.lf_m, -p.lr_m, -p.lr_m];
        let ys = [p.bf_m / 2.0, -p.bf_m / 2.0, p.br_m / 2.0, -p.br_m / 2.0];
        let delta = [delta_f, delta_f, 0.0, 0.0];
        let torque = [0.0, 0.0, t_rear, t_rear];
        let (mut ax, mut ay) = (self.last_ax, self.last_ay);
        let mut fx = [0.0; 4];
        let mut fy = [0.0; 4];
        // the loads depend on the accelerations they produce: fixed-point iteration
        for _ in 0..4 {
            let fz = loads(p, ax, ay);
            let (mut sx, mut sy) = (0.0, 0.0);
            for i in 0..4 {
                let num = x.vy + xs[i] * x.r;
                let den = x.vx - ys[i] * x.r;
                let alpha = delta[i] - (num / den).atan();
                let (s, c) = delta[i].sin_cos();
                let u = den * c + num * s;
                let kappa = (x.omega[i] * p.reff_m - u) / u.abs().max(0.5);
                fx[i] = self.mu * fz[i] * (CX_NORM * kappa / self.mu).tanh();
                let cy_npr = if i < 2 { p.cy_front_npr } else { p.cy_rear_npr };
                fy[i] = tire_fy(cy_npr, self.tire, alpha, fz[i], self.mu);
                if self.friction_ellipse {
                    let use_x = (fx[i] / (self.mu * fz[i])).clamp(-1.0, 1.0);
                    fy[i] *= (1.0 - use_x * use_x).sqrt();
                }
                sx += fx[i] * c - fy[i] * s;
                sy += fx[i] * s + fy[i] * c;
            }
            ax = sx / p.m_kg;
            ay = sy / p.m_kg;
        }
        let mut mz = 0.0;
        let mut domega = [0.0; 4];
        for i in 0..4 {
            let (s, c) = delta[i].sin_cos();
            mz += xs[i] * (fx[i] * s + fy[i] * c) - ys[i] * (fx[i] * c - fy[i] * s);
            domega[i] = (torque[i] - p.reff_m * fx[i] - p.b_nms * x.omega[i]) / p.iw_kgm2;
        }
        Eval {
            dx: TruthState {
                vx: x.r * x.vy + ax,
                vy: -x.r * x.vx + ay,
                r: mz / p.iz_kgm2,
                omega: domega,
            },
            ax,
            ay,
            fx,
            fy,
        }
    }

    fn add(x: &TruthState, d: &TruthState, h: f64) -> TruthState {
        let mut o = *x;
        o.vx += h * d.vx;
        o.vy += h * d.vy;
        o.r += h * d.r;
        for i in 0..4 {
            o.omega[i] += h * d.omega[i];
        }
        o
    }

    /// Advance one sample (RK4 sub-steps, controls held) and return the clean sensors.
    pub fn advance(&mut self) -> TruthSample {
        let h = SAMPLE_S / TRUTH_SUBSTEPS as f64;
        for _ in 0..TRUTH_SUBSTEPS {
            let delta = self.steer.at(self.t);
            let tq = self.drive_torque(&self.x);
            let k1 = self.eval(&self.x, delta, tq);
            let k2 = self.eval(&Self::add(&self.x, &k1.dx, h / 2.0), delta, tq);
            let k3 = self.eval(&Self::add(&self.x, &k2.dx, h / 2.0), delta, tq);
            let k4 = self.eval(&Self::add(&self.x, &k3.dx, h), delta, tq);
            let mut x = self.x;
            x.vx += h / 6.0 * (k1.dx.vx + 2.0 * k2.dx.vx + 2.0 * k3.dx.vx + k4.dx.vx);
            x.vy += h / 6.0 * (k1.dx.vy + 2.0 * k2.dx.vy + 2.0 * k3.dx.vy + k4.dx.vy);
            x.r += h / 6.0 * (k1.dx.r + 2.0 * k2.dx.r + 2.0 * k3.dx.r + k4.dx.r);
            for i in 0..4 {
                x.omega[i] += h / 6.0 * (k1.dx.omega[i] + 2.0 * k2.dx.omega[i] + 2.0 * k3.dx.omega[i] + k4.dx.omega[i]);
            }
            self.x = x;
            self.integ += h * 2000.0 * (self.speed_set - self.x.vx);
            self.t += h;
        }
        let delta = self.steer.at(self.t);
        let tq = self.drive_torque(&self.x);
        let e = self.eval(&self.x, delta, tq);
        self.last_ax = e.ax;
        self.last_ay = e.ay;
        TruthSample {
            t: self.t,
            state: self.x,
            inputs: Inputs {
                ax_mps2: e.ax,
                ay_mps2: e.ay,
                yaw_rate_radps: self.x.r,
                delta_rad: [delta, delta, 0.0, 0.0],
                omega_radps: self.x.omega,
                torque_nm: [0.0, 0.0, tq, tq],
            },
            fx: e.fx,
            fy: e.fy,
            mu: self.mu,
        }
    }
}

/// Friction use |a|/(mu g) in the steady turn reached with front steering `delta_rad`.
pub fn steady_use(p: &Params, mu: f64, delta_rad: f64) -> f64 {
    steady_use_on(p, TruthTire::Eq4, mu, delta_rad)
}

/// `steady_use` with the truth's tire `tire`.
pub fn steady_use_on(p: &Params, tire: TruthTire, mu: f64, delta_rad: f64) -> f64 {
    let mut tr = Truth::new(
        *p,
        mu,
        SPEED_80_KMH_MPS,
        Steer {
            onset_s: 0.0,
            ramp_s: 0.3,
            target_rad: delta_rad,
        },
    );
    tr.tire = tire;
    let mut s = tr.advance();
    for _ in 0..4000 {
        s = tr.advance();
    }
    s.inputs.ax_mps2.hypot(s.inputs.ay_mps2) / (mu * p.g_mps2)
}

/// Front steering angle (> 0, left turn) giving the friction use `target` in a steady turn at
/// 80 km/h, by bisection on the simulated steady state.
pub fn steer_for_use(p: &Params, mu: f64, target: f64) -> f64 {
    steer_for_use_on(p, TruthTire::Eq4, mu, target)
}

/// `steer_for_use` with the truth's tire `tire`.
pub fn steer_for_use_on(p: &Params, tire: TruthTire, mu: f64, target: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 0.15);
    for _ in 0..18 {
        let mid = 0.5 * (lo + hi);
        if steady_use_on(p, tire, mu, mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// 3 % peak uniform white noise on ax, ay, yaw rate and wheel speeds.
pub fn add_noise(inp: &Inputs, rng: &mut Rng, peak: f64) -> Inputs {
    add_noise_on(inp, rng, peak, NOISE_ALL)
}

pub const NOISE_AX: u32 = 1;
pub const NOISE_AY: u32 = 2;
pub const NOISE_YAW: u32 = 4;
pub const NOISE_OMEGA: u32 = 8;
pub const NOISE_ALL: u32 = 15;

/// Noise on the channels selected by `mask` only (the others still draw, so the sequences
/// stay comparable).
pub fn add_noise_on(inp: &Inputs, rng: &mut Rng, peak: f64, mask: u32) -> Inputs {
    let on = |bit: u32| if mask & bit != 0 { peak } else { 0.0 };
    let mut o = *inp;
    o.ax_mps2 += on(NOISE_AX) * inp.ax_mps2.abs() * rng.symmetric();
    o.ay_mps2 += on(NOISE_AY) * inp.ay_mps2.abs() * rng.symmetric();
    o.yaw_rate_radps += on(NOISE_YAW) * inp.yaw_rate_radps.abs() * rng.symmetric();
    for i in 0..4 {
        o.omega_radps[i] += on(NOISE_OMEGA) * inp.omega_radps[i].abs() * rng.symmetric();
    }
    o
}

pub struct Record {
    pub t: f64,
    pub vx: f64,
    pub vy: f64,
    pub mu: f64,
    pub use_: f64,
    pub est: Estimate,
}

pub struct Scenario {
    pub mode: Estimator,
    pub mu: f64,
    pub steer_rad: f64,
    pub mu_init: f64,
    pub noise_peak: f64,
    pub seed: u64,
    pub noise_mask: u32,
    pub onset_s: f64,
    pub duration_s: f64,
    /// constant offset added to the ay signal the observer sees (a biased sensor)
    pub ay_offset_mps2: f64,
    /// the same on the ax signal
    pub ax_offset_mps2: f64,
    pub truth_tire: TruthTire,
    /// see `Truth::friction_ellipse`
    pub friction_ellipse: bool,
    /// (time s, new set speed m/s): the driver's speed setpoint steps, e.g. throttle in a turn
    pub speed_step: Option<(f64, f64)>,
    /// duration of the steering ramp from 0 to `steer_rad`
    pub steer_ramp_s: f64,
    /// the observer's cornering stiffness over the truth's (a Cy error)
    pub observer_cy_scale: f64,
}

impl Scenario {
    pub fn new(mode: Estimator, mu: f64, steer_rad: f64, mu_init: f64) -> Self {
        Scenario {
            mode,
            mu,
            steer_rad,
            mu_init,
            noise_peak: 0.0,
            seed: 1,
            noise_mask: NOISE_ALL,
            onset_s: 0.5,
            duration_s: 8.5,
            ay_offset_mps2: 0.0,
            ax_offset_mps2: 0.0,
            truth_tire: TruthTire::Eq4,
            friction_ellipse: false,
            speed_step: None,
            steer_ramp_s: 0.3,
            observer_cy_scale: 1.0,
        }
    }
}

pub fn run(sc: &Scenario, params: Params) -> Vec<Record> {
    let p = Params {
        // the scenario picks paper or extended mode, `params` which extended estimator
        estimator: if sc.mode.is_extended() && params.estimator.is_extended() {
            params.estimator
        } else {
            sc.mode
        },
        mu_init: sc.mu_init,
        ..params
    };
    let mut obs = Observer::new(Params {
        cy_front_npr: p.cy_front_npr * sc.observer_cy_scale,
        cy_rear_npr: p.cy_rear_npr * sc.observer_cy_scale,
        ..p
    })
    .expect("valid params");
    let mut tr = Truth::new(
        p,
        sc.mu,
        SPEED_80_KMH_MPS,
        Steer {
            onset_s: sc.onset_s,
            ramp_s: sc.steer_ramp_s,
            target_rad: sc.steer_rad,
        },
    );
    tr.tire = sc.truth_tire;
    tr.friction_ellipse = sc.friction_ellipse;
    let mut rng = Rng::new(sc.seed);
    let n = (sc.duration_s / SAMPLE_S).round() as usize;
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        if let Some((t_s, speed_mps)) = sc.speed_step
            && tr.t >= t_s
        {
            tr.speed_set = speed_mps;
        }
        let s = tr.advance();
        let mut inp = if sc.noise_peak > 0.0 {
            add_noise_on(&s.inputs, &mut rng, sc.noise_peak, sc.noise_mask)
        } else {
            s.inputs
        };
        inp.ay_mps2 += sc.ay_offset_mps2;
        inp.ax_mps2 += sc.ax_offset_mps2;
        obs.step(&inp, SAMPLE_S).expect("finite inputs");
        out.push(Record {
            t: s.t,
            vx: s.state.vx,
            vy: s.state.vy,
            mu: s.mu,
            use_: s.inputs.ax_mps2.hypot(s.inputs.ay_mps2) / (s.mu * p.g_mps2),
            est: obs.estimate(),
        });
    }
    out
}

/// Summary figures of one run, measured from the steering onset.
#[derive(Clone, Copy, Debug)]
pub struct Metrics {
    /// last time (from onset) at which |mu_hat - mu| exceeded `tol`, i.e. the settling time
    pub settle_01_s: f64,
    pub settle_005_s: f64,
    pub err_end: f64,
    pub max_err_after_5s: f64,
    pub vx_rmse: f64,
    pub vy_rmse: f64,
    pub band_coverage: f64,
    pub band_width_end: f64,
    pub band_width_max_after_2s: f64,
    pub steady_use: f64,
}

pub fn metrics(rec: &[Record], onset_s: f64) -> Metrics {
    let after: Vec<&Record> = rec.iter().filter(|r| r.t > onset_s).collect();
    let settle = |tol: f64| {
        after
            .iter()
            .filter(|r| (r.est.mu - r.mu).abs() > tol)
            .map(|r| r.t - onset_s)
            .fold(0.0, f64::max)
    };
    let late: Vec<&&Record> = after.iter().filter(|r| r.t - onset_s >= 5.0).collect();
    let rm: Vec<&Record> = rec.iter().filter(|r| r.t >= 1.0).collect();
    let n = rm.len() as f64;
    let vx_rmse = (rm.iter().map(|r| (r.est.vx_mps - r.vx).powi(2)).sum::<f64>() / n).sqrt();
    let vy_rmse = (rm.iter().map(|r| (r.est.vy_mps - r.vy).powi(2)).sum::<f64>() / n).sqrt();
    let inside = after
        .iter()
        .filter(|r| r.est.mu_lower <= r.mu && r.mu <= r.est.mu_upper)
        .count();
    let last = rec.last().unwrap();
    Metrics {
        settle_01_s: settle(0.1),
        settle_005_s: settle(0.05),
        err_end: (last.est.mu - last.mu).abs(),
        max_err_after_5s: late.iter().map(|r| (r.est.mu - r.mu).abs()).fold(0.0, f64::max),
        vx_rmse,
        vy_rmse,
        band_coverage: inside as f64 / after.len() as f64,
        band_width_end: last.est.mu_upper - last.est.mu_lower,
        band_width_max_after_2s: after
            .iter()
            .filter(|r| r.t - onset_s >= 2.0)
            .map(|r| r.est.mu_upper - r.est.mu_lower)
            .fold(0.0, f64::max),
        steady_use: last.use_,
    }
}
