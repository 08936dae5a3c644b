//! How far along its force curve each axle is, as far as the data can tell under the
//! declared car-parameter errors: the band's bounds that do not rest on a linearization.
//!
//! The EKF's band is local: at a wrong mu its Jacobians describe a different tire. With the
//! front and rear Cy 20 % too stiff in a moderate turn (0.4 of the limit), mu = 0.43 with
//! the stiff Cy explains the forces as well as the true 0.85 with the true Cy, and at 0.43
//! the model believes its tires are near saturation, where Cy no longer matters: the
//! linearized band is then narrow and wrong (5 % coverage on the bench). What the data do
//! show, whatever mu is, is the ratio of each axle's measured lateral force Y to the force
//! L = sum Cy tan(alpha) cos(d) a linear tire with the nominal Cy would give at the
//! estimated slip angles. Eq 3 with the true stiffness c Cy gives, per axle treated as one
//! tire of load Fz,
//!     rho = Y / L = c g(q) / q,   q = c Cy tan(alpha) / (mu Fz),   mu = Y / (Fz g(q)).
//! g(q)/q falls from 1 (linear) towards 0 (saturated), so for a stiffness factor c the data
//! fix q, hence mu. Over the plausible factors c in [1 - k s, 1 + k s] (s: the declared
//! relative errors of Cy and mass, which scales the measured force, and the tire model's
//! own error, combined), the softest c gives the largest mu and the stiffest the smallest:
//! that is the band the data allow. Its upper end is finite only once rho < 1 - k s, when
//! the forces fall short of what any plausible linear tire gives: that, and not a
//! derivative at the estimate, is when the data inform mu.
//!
//! An axle's two tires do not sit at one q: in a turn the outer tire carries more load, and
//! a real tire's Cy grows less than its load (`stiffness.rs`), so the inner tire is further
//! along its curve. With g concave the axle then gives less force than one tire at the mean
//! q would (Jensen's inequality): 6 % less at 0.8 of the limit on a dispersed car whose Cy
//! drops fast with load, enough to put the upper end below the true mu. The upper end is
//! therefore solved per tire (`TireSplit`), with the split the softest plausible Cy load law
//! gives; the lower end keeps the one-tire q, which errs on its safe side (the one-tire
//! model's larger force gives the smaller mu).
//!
//! Other approximations, each on the safe side or second order: for the upper end the
//! axle's longitudinal force is added to Y (a tire carrying Fx has less side force left,
//! which would read as saturation); the filtered measurement is compared with an equally
//! filtered L (equal lags, as in `extended/mod.rs`).

use crate::kinematics::magnitude;
use crate::tire::TireCurve;

/// Entries of the inverse table, uniform in s = sqrt(1 - t) for t = g(q)/q in [0, 1]: near
/// the linear end 1 - t grows like q^2 (Magic Formula) or q (eq 4), so q is smooth in s
/// where it is not in t.
const TABLE_N: usize = 1024;
/// The forward samples behind it: q from 1e-3 to 1e3, logarithmically.
const SAMPLES: usize = 8192;
const Q_MIN: f64 = 1e-3;
const Q_MAX: f64 = 1e3;
/// The forward table g(q) of the per-tire solve (`TireSplit`), uniform in q up to
/// `FORWARD_Q_MAX`, linearly interpolated (an error below 1e-5 in g); beyond it the curve
/// is evaluated. A lookup costs a tenth of an evaluation of the Magic Formula.
const FORWARD_N: usize = 1024;
const FORWARD_Q_MAX: f64 = 8.0;

/// y(t) = g(q) at the q where g(q)/q = t, tabulated once per tire curve (over s, see
/// `TABLE_N`), so that the band needs no root search at run time.
#[derive(Clone, Debug)]
pub struct SaturationTable {
    /// the curve itself and g(q) on a uniform grid, for the per-tire solve of the upper
    /// end (`TireSplit`)
    curve: TireCurve,
    forward: Box<[f64; FORWARD_N + 1]>,
    y: Box<[f64; TABLE_N + 1]>,
    /// g/q at the curve's peak, and the peak g: past it (smaller g/q) the force falls
    /// again (the Magic Formula), and a stiffer tire no longer means a smaller mu.
    peak_ratio: f64,
    peak_g: f64,
}

impl SaturationTable {
    /// Needs g(q)/q strictly decreasing for q > 0, i.e. g - q g' > 0 (dFy/dmu > 0), which
    /// eq 4 and the Magic Formula with 1 <= C < 2, E < 1 satisfy (`tests`).
    pub fn new(curve: &TireCurve) -> Self {
        let ln_step = elementary::ln(Q_MAX / Q_MIN) / (SAMPLES - 1) as f64;
        let q_at = |j: usize| Q_MIN * elementary::exp(ln_step * j as f64);
        let ratio = |q: f64| curve.eval(q).0 / q;
        let mut y = Box::new([0.0; TABLE_N + 1]);
        // s = 0 (t = 1): linear, q -> 0, g -> 0
        y[0] = 0.0;
        // s = 1 (t = 0): fully sliding, q -> infinity
        y[TABLE_N] = curve.eval(Q_MAX).0;
        // walk q upwards while t decreases, i.e. s increases
        let mut j = 0;
        for k in 1..TABLE_N {
            let s = k as f64 / TABLE_N as f64;
            let t = 1.0 - s * s;
            while j + 1 < SAMPLES && ratio(q_at(j + 1)) > t {
                j += 1;
            }
            let (q0, q1) = (q_at(j), q_at((j + 1).min(SAMPLES - 1)));
            let (t0, t1) = (ratio(q0), ratio(q1));
            let w = if t0 > t1 {
                ((t0 - t) / (t0 - t1)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let q = q0 + w * (q1 - q0);
            y[k] = curve.eval(q).0;
        }
        // the peak of the forward samples (eq 4 is flat at 1 from q = 3: its first sample there)
        let (mut peak_q, mut peak_g) = (Q_MIN, 0.0);
        for j in 0..SAMPLES {
            let g = curve.eval(q_at(j)).0;
            if g > peak_g {
                (peak_q, peak_g) = (q_at(j), g);
            }
        }
        let forward = Box::new(std::array::from_fn(|j| {
            curve.eval(j as f64 * (FORWARD_Q_MAX / FORWARD_N as f64)).0
        }));
        SaturationTable {
            curve: *curve,
            forward,
            y,
            peak_ratio: peak_g / peak_q,
            peak_g,
        }
    }

    /// The range (least, largest) of g over the stiffness factors whose ratio g/q lies in
    /// [t_low, t_high]: g rises to its peak and (Magic Formula) falls beyond it, so the
    /// largest is the peak wherever the range spans it, and the least is at an end.
    fn g_range(&self, t_low: f64, t_high: f64) -> (f64, f64) {
        let (a, b) = (self.g_at_ratio(t_high), self.g_at_ratio(t_low));
        let largest = if t_low <= self.peak_ratio && self.peak_ratio <= t_high {
            self.peak_g
        } else {
            a.max(b)
        };
        (a.min(b), largest)
    }

    /// (g(q), dg/dq) of the forward table's interpolant: concave where g is, so that
    /// Newton's method on it converges as on g.
    fn g_and_slope(&self, q: f64) -> (f64, f64) {
        if q >= FORWARD_Q_MAX {
            return self.curve.eval(q);
        }
        let inv_dq = FORWARD_N as f64 / FORWARD_Q_MAX;
        let pos = q.max(0.0) * inv_dq;
        let k = (pos as usize).min(FORWARD_N - 1);
        let (g0, g1) = (self.forward[k], self.forward[k + 1]);
        (g0 + (pos - k as f64) * (g1 - g0), (g1 - g0) * inv_dq)
    }

    /// g(q) where g(q)/q = t; 0 for t >= 1 (a linear tire), the sliding value for t <= 0.
    pub fn g_at_ratio(&self, t: f64) -> f64 {
        if t >= 1.0 {
            return 0.0;
        }
        let pos = (1.0 - t.max(0.0)).sqrt() * TABLE_N as f64;
        let k = (pos as usize).min(TABLE_N - 1);
        let w = pos - k as f64;
        self.y[k] + w * (self.y[k + 1] - self.y[k])
    }
}

/// The range of the Magic Formula's shape factor the tables are built for: the curve needs
/// 1 <= C < 2 (`SaturationTable::new`).
const SHAPE_RANGE: (f64, f64) = (1.0, 1.99);

/// The saturation tables of the declared curve and, per entry of the band's `sigmas` k, of
/// the curve with its shape factor at C (1 - k s) and C (1 + k s), s the declared shape
/// error: the shape moves g(q)/q, so a tire whose curve falls off less (smaller C) reads as
/// further from its peak. `widened` adds that to the bounds' other errors.
/// A curve without a shape to doubt (eq 4) has the nominal table only.
#[derive(Clone, Debug)]
pub struct ShapeFamily<const K: usize> {
    nominal: SaturationTable,
    /// (softer C, stiffer C) per entry of `sigmas`
    shifted: Option<Box<[[SaturationTable; 2]; K]>>,
}

impl<const K: usize> ShapeFamily<K> {
    pub fn new(curve: &TireCurve, shape_rel: f64, sigmas: [f64; K]) -> Self {
        let nominal = SaturationTable::new(curve);
        let shifted = match *curve {
            TireCurve::MagicFormula { shape_c, curvature_e } if shape_rel > 0.0 => {
                let at = |factor: f64| {
                    SaturationTable::new(&TireCurve::MagicFormula {
                        shape_c: (shape_c * factor).clamp(SHAPE_RANGE.0, SHAPE_RANGE.1),
                        curvature_e,
                    })
                };
                Some(Box::new(
                    sigmas.map(|k| [at(1.0 - k * shape_rel), at(1.0 + k * shape_rel)]),
                ))
            }
            _ => None,
        };
        ShapeFamily { nominal, shifted }
    }

    /// The declared curve's table.
    pub fn nominal(&self) -> &SaturationTable {
        &self.nominal
    }

    /// `bounds`, the bounds on the nominal table at k sigmas of the other errors, widened
    /// by the shape error at entry `j` of the sigmas: the shape's and the other errors'
    /// deviations from the point they spread around (`center`, the bounds at 0 sigma) add
    /// in quadrature, as independent errors do to first order. Stacking both at k sigma
    /// instead would cover a joint error of k sqrt 2 sigma (the mu step's band 0.16 -> 0.20
    /// wide on the bench). The shape's deviation is read from `point(table)`, the one-tire
    /// bounds at no spread (`point_bounds`, a table lookup per end): the lower end as the
    /// difference, the upper end as the ratio (mu = Y / (G g), the shape scales g), to the
    /// nominal curve's.
    pub fn widened(
        &self,
        j: usize,
        (lower, upper): (f64, f64),
        (lower_0, upper_0): (f64, f64),
        point: impl Fn(&SaturationTable) -> (f64, f64),
    ) -> (f64, f64) {
        let Some(shifted) = &self.shifted else {
            return (lower, upper);
        };
        if lower <= 0.0 && upper.is_infinite() {
            // no evidence (a linear tire, too little slip): no shape changes that
            return (lower, upper);
        }
        let (lower_1, upper_1) = point(&self.nominal);
        let (mut lower_s, mut upper_s) = (lower_0, upper_0);
        for table in &shifted[j] {
            let (lo, up) = point(table);
            lower_s = lower_s.min(lower_0 + (lo - lower_1));
            upper_s = upper_s.max(upper_0 * (up / upper_1));
        }
        let lower = if lower_0 > 0.0 {
            lower_0 - magnitude((lower_0 - lower).max(0.0), lower_0 - lower_s)
        } else {
            lower
        };
        let upper = if upper_0.is_finite() && upper.is_finite() && upper_s.is_finite() {
            upper_0 + magnitude((upper - upper_0).max(0.0), upper_s - upper_0)
        } else {
            f64::INFINITY
        };
        (lower.max(0.0), upper)
    }
}

/// Where one tire, or an axle taken as one tire, works on its force curve as the filtered
/// data show it: the force along the curve (an axle's side force, a wheel's Fx) against
/// the force a linear tire at the nominal stiffness gives at the same slip, the grip load
/// it is measured against, and the force across it, which uses friction too (an axle's
/// tires' |Fx|, a wheel's share of its axle's side force). The same rho = force / linear
/// holds for both directions.
#[derive(Clone, Copy, Debug)]
pub struct CurvePoint {
    pub force_n: f64,
    pub linear_n: f64,
    /// the grip load, sum k_i Fz_i (`grip.rs`), N
    pub grip_load_n: f64,
    pub cross_force_n: f64,
    /// combined relative 1-sigma of the stiffness factor c (Cy, mass, model error, ...)
    pub factor_std: f64,
    /// the axle's two tires, for the upper end; None: one tire (a wheel's own bounds)
    pub tires: Option<AxleTires>,
}

/// An axle's two tires as the upper end needs them: each tire's grip load G_i (N) and
/// cornering stiffness Cy_i (N/rad) at its load, and where the Cy load law is on, its
/// argument u_i = Fz_i / (p_Ky2 Fz0) and the law's relative 1-sigma error.
#[derive(Clone, Copy, Debug)]
pub struct AxleTires {
    pub grip_n: [f64; 2],
    pub cy_npr: [f64; 2],
    /// 0 with the law off
    pub peak_load_u: [f64; 2],
    pub peak_load_rel: f64,
}

/// The least p_Ky2, relative to its declared value, that the split is evaluated at: the
/// law's shape needs p_Ky2 > 0, which a declared error of 1/k of the value or more would
/// cross at k sigma.
const MIN_PEAK_LOAD_SCALE: f64 = 0.25;

impl AxleTires {
    /// The split at the softest Cy load law `sigmas` standard deviations allow: a smaller
    /// p_Ky2 takes stiffness from the loaded tire, spreads the tires' q further, and so
    /// lowers the axle's force at a given mean q (g concave), which raises the upper end.
    fn split(&self, sigmas: f64) -> Option<TireSplit> {
        let scale = (1.0 - sigmas * self.peak_load_rel).max(MIN_PEAK_LOAD_SCALE);
        let shape = |u: f64| 2.0 * u / (1.0 + u * u);
        let cy: [f64; 2] = std::array::from_fn(|i| {
            let u = self.peak_load_u[i];
            if u > 0.0 && scale != 1.0 {
                self.cy_npr[i] * shape(u / scale) / shape(u)
            } else {
                self.cy_npr[i]
            }
        });
        TireSplit::new(self.grip_n, cy)
    }
}

/// How an axle's grip load and linear force divide between its two tires: tire i carries
/// the share w_i = G_i / G of the grip load and sits at q_i = s_i Q when the axle as one
/// tire sits at Q = sum Cy tan(alpha) / (mu G), s_i = (Cy_i / G_i) / (sum Cy / G) (the
/// tires of an axle share their slip angle to within the Ackermann difference), so that
/// sum w_i s_i = 1 and the axle's force per mu G is h(Q) = sum w_i g(s_i Q).
#[derive(Clone, Copy, Debug)]
pub struct TireSplit {
    weight: [f64; 2],
    spread: [f64; 2],
}

/// Newton steps of the per-tire solve: from the one-tire q it converges monotonically and
/// quadratically (`three_newton_steps_reach_the_root`).
const SPLIT_NEWTON_STEPS: usize = 3;
const SPLIT_TOLERANCE: f64 = 1e-5;

impl TireSplit {
    fn new(grip_n: [f64; 2], cy_npr: [f64; 2]) -> Option<Self> {
        let (grip, cy) = (grip_n[0] + grip_n[1], cy_npr[0] + cy_npr[1]);
        if grip_n.iter().any(|&g| g <= 0.0) || cy <= 0.0 {
            return None;
        }
        Some(TireSplit {
            weight: grip_n.map(|g| g / grip),
            spread: std::array::from_fn(|i| cy_npr[i] * grip / (grip_n[i] * cy)),
        })
    }

    /// h(Q) and dh/dQ.
    fn axle_curve(&self, table: &SaturationTable, q: f64) -> (f64, f64) {
        let (mut h, mut dh) = (0.0, 0.0);
        for i in 0..2 {
            let (g, dg) = table.g_and_slope(self.spread[i] * q);
            h += self.weight[i] * g;
            dh += self.weight[i] * self.spread[i] * dg;
        }
        (h, dh)
    }

    /// h(Q) at the Q where h(Q)/Q = `ratio`, from the one-tire g at that ratio (`g_one`,
    /// at q0 = g_one / ratio). While g is concave over the tires' q, h <= g (Jensen), so
    /// the root lies at or below q0, and Newton's method on the concave h(Q) - ratio Q
    /// falls to it from above without overshooting: the result is never below `g_one`'s
    /// mu. Far past the peak, where g turns convex, the step is refused and `g_one` kept.
    fn axle_g(&self, table: &SaturationTable, ratio: f64, g_one: f64) -> f64 {
        if ratio <= 0.0 || g_one <= 0.0 {
            return g_one;
        }
        let mut q = g_one / ratio;
        for _ in 0..SPLIT_NEWTON_STEPS {
            let (h, dh) = self.axle_curve(table, q);
            let (excess, slope) = (h - ratio * q, dh - ratio);
            if excess >= 0.0 || slope >= 0.0 {
                break;
            }
            let step = excess / slope;
            q -= step;
            if step <= SPLIT_TOLERANCE * q {
                break;
            }
        }
        ratio * q
    }
}

/// The axle's g at `ratio` for the upper end: per tire where the evidence has two, at the
/// split of the Cy load law `sigmas` deviations soft.
fn upper_g(table: &SaturationTable, e: &CurvePoint, sigmas: f64, ratio: f64) -> f64 {
    let g_one = table.g_at_ratio(ratio);
    // a linear tire (g 0) or a sliding one: no split changes that
    if g_one <= 0.0 || ratio <= 0.0 {
        return g_one;
    }
    match e.tires.and_then(|t| t.split(sigmas)) {
        Some(split) => split.axle_g(table, ratio, g_one),
        None => g_one,
    }
}

/// The softest plausible stiffness factor below which the upper bound is given up.
const MIN_SOFT_FACTOR: f64 = 0.05;

/// Below this linear force per load the slip angles are too small to say anything.
const MIN_LINEAR_PER_LOAD: f64 = 0.05;

/// (lower, upper) bound on mu from one axle at `sigmas` standard deviations of the
/// stiffness factor; (0, infinity) where the axle says nothing.
pub fn axle_bounds(table: &SaturationTable, e: &CurvePoint, sigmas: f64) -> (f64, f64) {
    let Some(rho) = force_ratio(e) else {
        return (0.0, f64::INFINITY);
    };
    // a doubt this large admits a tire as soft as nothing: then any force deficit may be
    // a soft linear tire's, and the data do not bound mu from above
    let c_soft = 1.0 - sigmas * e.factor_std;
    let c_stiff = 1.0 + sigmas * e.factor_std;
    let y_abs = e.force_n.abs();
    let y_total = magnitude(y_abs, e.cross_force_n);
    // mu = Y / (Fz g) for each plausible c; before the peak the softest c gives the least
    // g (the largest mu) and the stiffest the largest, past it the order turns, and a range
    // of c spanning the peak reaches g = 1 (the smallest mu)
    let upper = if c_soft < MIN_SOFT_FACTOR {
        f64::INFINITY
    } else {
        let t = y_total / e.linear_n.abs();
        // the least g over the plausible c is at an end (`g_range`): solved per tire there
        let (soft, stiff) = (t / c_soft, t / c_stiff);
        let ratio = if table.g_at_ratio(stiff) < table.g_at_ratio(soft) {
            stiff
        } else {
            soft
        };
        let g = upper_g(table, e, sigmas, ratio);
        if g > 0.0 {
            y_total / (e.grip_load_n * g)
        } else {
            f64::INFINITY
        }
    };
    let lower = {
        let (_, g) = table.g_range(rho / c_stiff, rho / c_soft.max(MIN_SOFT_FACTOR));
        if g > 0.0 { y_abs / (e.grip_load_n * g) } else { 0.0 }
    };
    (lower, upper)
}

/// `axle_bounds` at no spread of the stiffness factor (c = 1 exactly) and with the axle as
/// one tire, with one table lookup per end: `ShapeFamily::widened` reads the shape's
/// deviation from it.
pub fn point_bounds(table: &SaturationTable, e: &CurvePoint) -> (f64, f64) {
    let Some(rho) = force_ratio(e) else {
        return (0.0, f64::INFINITY);
    };
    let y_abs = e.force_n.abs();
    let y_total = magnitude(y_abs, e.cross_force_n);
    let g_upper = table.g_at_ratio(y_total / e.linear_n.abs());
    let g_lower = table.g_at_ratio(rho);
    (
        if g_lower > 0.0 {
            y_abs / (e.grip_load_n * g_lower)
        } else {
            0.0
        },
        if g_upper > 0.0 {
            y_total / (e.grip_load_n * g_upper)
        } else {
            f64::INFINITY
        },
    )
}

/// mu at the stiffness factor `factor` (1: the nominal stiffness, the point the bounds of
/// `axle_bounds` spread around); None where the evidence says nothing (a linear tire, too
/// little slip).
pub fn nominal_mu(table: &SaturationTable, e: &CurvePoint, factor: f64) -> Option<f64> {
    let g = table.g_at_ratio(force_ratio(e)? / factor);
    (g > 0.0).then(|| e.force_n.abs() / (e.grip_load_n * g))
}

/// rho = Y / L where the evidence can say anything: None for an unloaded axle or wheel, a
/// linear force too small to tell, or force and slip of opposite signs (a transient the
/// filters have not caught up with).
fn force_ratio(e: &CurvePoint) -> Option<f64> {
    if e.grip_load_n <= 0.0 || e.linear_n.abs() < MIN_LINEAR_PER_LOAD * e.grip_load_n {
        return None;
    }
    let rho = e.force_n / e.linear_n;
    (rho > 0.0).then_some(rho)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MF: TireCurve = TireCurve::MagicFormula {
        shape_c: 1.3,
        curvature_e: -1.0,
    };

    #[test]
    fn the_table_inverts_g_over_q() {
        for curve in [TireCurve::Paper, MF] {
            let table = SaturationTable::new(&curve);
            let mut last = f64::INFINITY;
            for &q in &[0.05, 0.2, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 5.0, 10.0] {
                let (g, _) = curve.eval(q);
                let t = g / q;
                assert!(t < last, "{curve:?}: g/q not decreasing at {q}");
                last = t;
                let back = table.g_at_ratio(t);
                assert!((back - g).abs() < 2e-3, "{curve:?} q {q}: {back} vs {g}");
            }
        }
    }

    /// One axle of two tires at load 4000 N each, true stiffness `c_true` times nominal.
    fn evidence(curve: &TireCurve, mu: f64, alpha: f64, c_true: f64, factor_std: f64) -> CurvePoint {
        let (cy, fz) = (19350.0, 8000.0);
        let q = c_true * cy * elementary::tan(alpha) / (mu * fz);
        CurvePoint {
            force_n: mu * fz * curve.eval(q).0,
            linear_n: cy * elementary::tan(alpha),
            grip_load_n: fz,
            cross_force_n: 0.0,
            factor_std,
            tires: None,
        }
    }

    #[test]
    fn the_bounds_hold_the_truth_for_any_stiffness_within_them() {
        for curve in [TireCurve::Paper, MF] {
            let table = SaturationTable::new(&curve);
            for &mu in &[0.3, 0.85] {
                for &alpha in &[0.01, 0.03, 0.06, 0.12] {
                    for &c in &[0.75, 1.0, 1.25] {
                        let (lo, up) = axle_bounds(&table, &evidence(&curve, mu, alpha, c, 0.15), 2.0);
                        assert!(
                            lo <= mu * 1.01 && mu <= up * 1.01,
                            "{curve:?} mu {mu} alpha {alpha} c {c}: [{lo}, {up}]"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn past_the_peak_the_bounds_still_hold_the_truth_for_any_stiffness_within_them() {
        // the Magic Formula falls beyond its peak: there a stiffer tire is further past it,
        // and the soft and stiff ends swap roles
        let table = SaturationTable::new(&MF);
        for &mu in &[0.3, 0.85] {
            for &alpha in &[0.2, 0.35, 0.6, 1.0] {
                for &c in &[0.75, 0.9, 1.0, 1.1, 1.25] {
                    let (lo, up) = axle_bounds(&table, &evidence(&MF, mu, alpha, c, 0.15), 2.0);
                    assert!(
                        lo <= mu * 1.002 && mu <= up * 1.002,
                        "mu {mu} alpha {alpha} c {c}: [{lo}, {up}]"
                    );
                }
            }
        }
    }

    #[test]
    fn the_shape_error_widens_the_bounds_to_hold_a_tire_whose_curve_falls_off_less() {
        // the true curve's C 15 % below the declared 1.3 (1.5 sigma of a 10 % shape error);
        // (stiffness factor, slip angle): near the peak the upper end, far past it the
        // lower end misses the truth without the shape's error (axle_bounds' tests: 0.2 %
        // for the table's interpolation)
        let true_curve = TireCurve::MagicFormula {
            shape_c: 1.3 * 0.85,
            curvature_e: -1.0,
        };
        let mu = 0.85;
        let holds = |(lo, up): (f64, f64)| lo <= mu * 1.002 && mu <= up * 1.002;
        let plain = ShapeFamily::new(&MF, 0.0, [2.0]);
        let with_shape = ShapeFamily::new(&MF, 0.1, [2.0]);
        for (c, alpha) in [(0.9, 0.6), (1.0, 1.0)] {
            let e = evidence(&true_curve, mu, alpha, c, 0.1);
            let widened = |family: &ShapeFamily<1>| {
                let table = family.nominal();
                family.widened(0, axle_bounds(table, &e, 2.0), axle_bounds(table, &e, 0.0), |table| {
                    point_bounds(table, &e)
                })
            };
            let (without, with) = (widened(&plain), widened(&with_shape));
            assert!(!holds(without), "c {c} alpha {alpha}: {without:?} needs no shape error");
            assert!(holds(with), "c {c} alpha {alpha}: {with:?}");
            // the shape only widens
            assert!(with.0 <= without.0 && with.1 >= without.1, "{with:?} vs {without:?}");
        }
        // eq 4 has no shape to doubt: the plain bounds, bit for bit
        let paper = ShapeFamily::new(&TireCurve::Paper, 0.1, [2.0]);
        let e = evidence(&TireCurve::Paper, mu, 0.5, 1.0, 0.1);
        let table = SaturationTable::new(&TireCurve::Paper);
        assert_eq!(
            paper.widened(0, axle_bounds(&table, &e, 2.0), axle_bounds(&table, &e, 0.0), |t| {
                point_bounds(t, &e)
            }),
            axle_bounds(&table, &e, 2.0)
        );
    }

    /// An axle in a turn at 0.7 g: the outer tire carries 2.4 times the inner's load, and the
    /// true tires' Cy grows less with load than declared (p_Ky2 1.2 against 2, -1.6 sigma
    /// of a 25 % error), so the inner tire is much further along its curve than the outer;
    /// and they are 17 % softer than declared (-1.7 sigma of a 10 % error): car 317 of the
    /// 1000-car campaign (docs/design/honest-band.md).
    #[test]
    fn the_upper_end_holds_an_axle_whose_tires_sit_at_different_q() {
        let shape = |u: f64| 2.0 * u / (1.0 + u * u);
        let (cy0, fz0, mu) = (19350.0, 4800.0, 0.85);
        let fz = [2850.0, 6745.0];
        let cy_at = |peak: f64| fz.map(|f| cy0 * shape(f / (peak * fz0)) / shape(1.0 / peak));
        let (declared, truth) = (cy_at(2.0), cy_at(1.2).map(|cy| 0.83 * cy));
        let tires = AxleTires {
            grip_n: fz,
            cy_npr: declared,
            peak_load_u: fz.map(|f| f / (2.0 * fz0)),
            peak_load_rel: 0.25,
        };
        let table = SaturationTable::new(&MF);
        let mut one_tire_missed = false;
        for &alpha in &[0.04, 0.08, 0.12, 0.16, 0.2, 0.25] {
            let t = elementary::tan(alpha);
            let y: f64 = (0..2)
                .map(|i| mu * fz[i] * MF.eval(truth[i] * t / (mu * fz[i])).0)
                .sum();
            let e = CurvePoint {
                force_n: y,
                linear_n: (declared[0] + declared[1]) * t,
                grip_load_n: fz[0] + fz[1],
                cross_force_n: 0.0,
                factor_std: 0.1,
                tires: Some(tires),
            };
            let (lo, up) = axle_bounds(&table, &e, 2.0);
            let (_, up_one) = axle_bounds(&table, &CurvePoint { tires: None, ..e }, 2.0);
            assert!(lo <= mu && mu <= up, "alpha {alpha}: [{lo}, {up}]");
            one_tire_missed |= up_one < mu;
            // per tire the upper end only widens
            assert!(up >= up_one, "alpha {alpha}: {up} < {up_one}");
        }
        assert!(one_tire_missed, "the case needs the per-tire solve");
    }

    /// An imbalance beyond any the bench's cars reach (one tire at 1.6 and one at 0.7 of
    /// the axle's mean q): the steps taken are as good as iterating to the end.
    #[test]
    fn three_newton_steps_reach_the_root() {
        let table = SaturationTable::new(&MF);
        let split = TireSplit::new([2500.0, 6500.0], [15000.0, 20000.0]).unwrap();
        for &ratio in &[0.95, 0.8, 0.6, 0.45, 0.35] {
            let g = table.g_at_ratio(ratio);
            let taken = split.axle_g(&table, ratio, g);
            let mut q = g / ratio;
            for _ in 0..50 {
                let (h, dh) = split.axle_curve(&table, q);
                if dh - ratio >= 0.0 {
                    break;
                }
                q -= (h - ratio * q) / (dh - ratio);
            }
            let exact = ratio * q;
            assert!(taken <= g, "ratio {ratio}: per tire {taken} above one tire {g}");
            assert!(
                (taken - exact).abs() <= 1e-6 * exact,
                "ratio {ratio}: {taken} vs {exact}"
            );
        }
    }

    #[test]
    fn an_even_split_is_one_tire() {
        let table = SaturationTable::new(&MF);
        let split = TireSplit::new([4000.0; 2], [19350.0; 2]).unwrap();
        for &ratio in &[0.9, 0.7, 0.5, 0.3] {
            let g = table.g_at_ratio(ratio);
            // the table's interpolation (`the_table_inverts_g_over_q`) is all that differs
            assert!((split.axle_g(&table, ratio, g) - g).abs() < 2e-3, "ratio {ratio}");
        }
    }

    #[test]
    fn the_point_bounds_are_the_bounds_at_no_spread() {
        for curve in [TireCurve::Paper, MF] {
            let table = SaturationTable::new(&curve);
            for &alpha in &[0.01, 0.05, 0.2, 0.6, 1.0] {
                for &c in &[0.8, 1.0, 1.2] {
                    let e = evidence(&curve, 0.6, alpha, c, 0.15);
                    assert_eq!(
                        point_bounds(&table, &e),
                        axle_bounds(&table, &e, 0.0),
                        "{curve:?} {alpha} {c}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_linear_tire_bounds_mu_only_from_below_and_a_saturated_one_from_both_sides() {
        let table = SaturationTable::new(&MF);
        // 0.85 road, small slip: the tire is linear, and a 15 % Cy doubt leaves mu open above
        let (lo, up) = axle_bounds(&table, &evidence(&MF, 0.85, 0.01, 1.0, 0.15), 2.0);
        assert!(up.is_infinite() && lo < 0.85, "[{lo}, {up}]");
        // 0.3 road, slip past the peak: narrow
        let (lo, up) = axle_bounds(&table, &evidence(&MF, 0.3, 0.3, 1.0, 0.15), 2.0);
        assert!(up - lo < 0.08, "[{lo}, {up}]");
    }
}
