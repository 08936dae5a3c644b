//! Each wheel's slip stiffness as its last brake or drive ramp showed it.
//!
//! A wheel's mu read from its slip and force past the peak (`bounds::wheels::longitudinal_bounds`)
//! rests on the slip stiffness: at the nominal C_kappa a tire softer than declared, held
//! just past its true peak, reads as one far past it, and past the peak a lower g means a
//! higher mu (0.05-0.13 high on the dispersed cars whose slip stiffness is 1.1-2.7 sigma
//! soft). On the way there the ramp of a brake or a throttle crosses the linear range, where
//! Fx = c C_kappa Fz kappa: the chord of the force against the linear force over that range
//! is the stiffness factor c (the Magic Formula's force grows less than linearly with the
//! slip, so a chord is at most c; Gustafsson's slip slope, `wheel_speed.rs`).
//!
//! The tire's force follows its relaxed slip, not the kinematic one: the linear force here
//! is lagged over the relaxation length (`relaxation_length_x_m`) before it is compared
//! with the force observer's Fx, whose own lag (about 1.5 ms, `bounds::wheels::FORCE_OBSERVER_LAG_S`)
//! the default's margin over the bench plant's 0.25 m holds. The chord counts only where
//! its end lies in the linear range for any road the data allow: a force per load at most
//! `LINEAR_USE` of the friction guaranteed later in the same stop. It sets the stiffness
//! the wheel's reading of mu is taken at, never the bounds: those keep the declared doubt,
//! so a chord gone wrong (a relaxation length far off) moves mu_est inside an honest band.

use crate::filters::FirstOrderLowPass;

/// Slip (as linear force per C_kappa Fz) below which a wheel rolls freely: the anchor of
/// the next ramp.
const FREE_SLIP: f64 = 0.003;
/// How long a wheel must have rolled freely for its ramp to count: a brake or throttle
/// applied from driving, not an ABS cycle's reapply, which leaves the wheel for a few
/// milliseconds only and comes back faster than the force observer follows (the chord of
/// the cycling stop's reapply was 0.8-0.9 of the tire's, and four dispersed cars of
/// nominal stiffness read mu 0.06-0.12 high from it).
const FREE_ROLL_S: f64 = 0.05;
/// Slip past the anchor at which the chord is taken: 0.9 % more, enough against the slip
/// resolution (0.5 %, mostly a constant offset the chord's difference takes off).
const CHORD_SLIP: f64 = 0.009;
/// Largest force per load, as a share of the friction the data guarantee, at which the
/// chord's end counts as linear: on the Magic Formula with C = 1.65 the chord to 0.3 of the
/// peak force is 0.97 of the slope at zero.
pub const LINEAR_USE: f64 = 0.3;
/// Largest lateral acceleration, in g, at which a ramp counts: in a turn a tire's side
/// force uses friction its Fx then lacks, and the chord reads the tire softer than it is
/// (taken in the J-turn's drive ramps, it moved 5.2's and 5.4's final mu 0.008 lower).
pub const STRAIGHT_LATERAL_G: f64 = 0.1;
/// The chord's plausible range: beyond 3 declared sigmas the ramp was something else (a
/// bump, a wheel leaving the ground).
const PLAUSIBLE_SIGMAS: f64 = 3.0;

/// Fewest wheel-speed samples a chord must span: the ramp to `CHORD_SLIP` takes about
/// 10 ms of a hard stop, ten samples at 1 kHz, but one or two where the wheel speeds come
/// in 10 ms bus frames, and a chord between two held frames compares a force of now with
/// a slip of up to a frame ago (it read a production car's tires at 0.49-0.68 of their
/// stiffness, and its stops' mu 0.07-0.12 high: docs/design/braking.md).
const CHORD_MIN_SAMPLES: f64 = 5.0;

/// What a wheel's ramp is judged on in one sub-step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RampSample {
    /// C_kappa Fz kappa at the kinematic slip, N
    pub linear_n: f64,
    /// the force observer's Fx, N
    pub fx_n: f64,
    /// the per-load linear force C_kappa Fz, N
    pub c_kappa_fz_n: f64,
    pub fz_n: f64,
    /// the wheel's speed is a new sample (not the last one held)
    pub fresh: bool,
}

/// One wheel's ramp: where it left free rolling, and the chord once taken.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SlipSlope {
    /// the linear force lagged over the relaxation length, N (`step`)
    pub(crate) linear_relaxed: FirstOrderLowPass,
    /// force and relaxed linear force at the last free-rolling step, N; how long the wheel
    /// had rolled freely then, s; `anchored` 1 while a ramp from it is under way (f64 for
    /// the state's encoding)
    pub(crate) anchor_fx_n: f64,
    pub(crate) anchor_linear_n: f64,
    pub(crate) free_s: f64,
    pub(crate) anchored: f64,
    /// fresh wheel-speed samples since the anchor
    pub(crate) samples: f64,
    /// the chord's stiffness factor (0: none) and its end's force per load
    pub(crate) factor: f64,
    pub(crate) end_use: f64,
}

impl SlipSlope {
    /// Starts on a wheel whose linear force is `linear_n`, no chord yet.
    pub fn seeded(linear_n: f64) -> Self {
        SlipSlope {
            linear_relaxed: FirstOrderLowPass { y: linear_n },
            ..Self::default()
        }
    }

    /// One sub-step of `h_s` on the wheel's `sample`, its linear force relaxed with
    /// `relax_gain`. `plausible` is the declared relative 1-sigma error of C_kappa;
    /// `straight`: the car drives straight enough for a ramp to count
    /// (`STRAIGHT_LATERAL_G`).
    pub fn step(&mut self, sample: &RampSample, relax_gain: f64, plausible: f64, straight: bool, h_s: f64) {
        let RampSample {
            linear_n,
            fx_n,
            c_kappa_fz_n,
            fz_n,
            fresh,
        } = *sample;
        self.linear_relaxed.step_gain(linear_n, relax_gain);
        let lin = self.linear_relaxed.y;
        if c_kappa_fz_n <= 0.0 || fz_n <= 0.0 || !straight {
            (self.anchored, self.free_s) = (0.0, 0.0);
            return;
        }
        if lin.abs() < FREE_SLIP * c_kappa_fz_n {
            self.anchor_fx_n = fx_n;
            self.anchor_linear_n = lin;
            self.samples = 0.0;
            self.free_s += h_s;
            self.anchored = if self.free_s >= FREE_ROLL_S { 1.0 } else { 0.0 };
            return;
        }
        self.free_s = 0.0;
        if self.anchored == 0.0 {
            return;
        }
        if fresh {
            self.samples += 1.0;
        }
        let d_lin = lin - self.anchor_linear_n;
        if d_lin.abs() >= CHORD_SLIP * c_kappa_fz_n {
            self.anchored = 0.0;
            let factor = (fx_n - self.anchor_fx_n) / d_lin;
            let spread = PLAUSIBLE_SIGMAS * plausible;
            let counts = (factor - 1.0).abs() <= spread && self.samples >= CHORD_MIN_SAMPLES;
            (self.factor, self.end_use) = if counts {
                (factor, fx_n.abs() / fz_n)
            } else {
                (0.0, 0.0)
            };
        }
    }

    /// The stiffness factor the wheel's reading is taken at: the chord's where its end lay
    /// in the linear range of a road of at least `mu_floor`, else 1 (the declared C_kappa).
    pub fn reading_factor(&self, mu_floor: f64) -> f64 {
        if self.factor > 0.0 && self.end_use <= LINEAR_USE * mu_floor {
            self.factor
        } else {
            1.0
        }
    }

    /// Forgets the chord (the road may have changed under the wheel).
    pub fn forget(&mut self) {
        self.factor = 0.0;
        self.end_use = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const C_KAPPA: f64 = 18.0;
    const FZ_N: f64 = 4000.0;

    /// A wheel braked from free rolling, its slip growing by 0.05 % a step of `h_s` for 40
    /// steps on a linear tire whose force is `stiffness` times the declared one; the
    /// declared doubt 0.2.
    fn ramp(stiffness: f64, straight: bool, h_s: f64) -> SlipSlope {
        ramp_sampled(stiffness, straight, h_s, 1)
    }

    /// The same ramp with a new wheel-speed sample every `every` steps.
    fn ramp_sampled(stiffness: f64, straight: bool, h_s: f64, every: usize) -> SlipSlope {
        let mut wheel = SlipSlope::seeded(0.0);
        for k in 0..40 {
            let linear_n = C_KAPPA * FZ_N * (-0.0005 * k as f64);
            let sample = RampSample {
                linear_n,
                fx_n: stiffness * linear_n,
                c_kappa_fz_n: C_KAPPA * FZ_N,
                fz_n: FZ_N,
                fresh: k % every == 0,
            };
            wheel.step(&sample, 1.0, 0.2, straight, h_s);
        }
        wheel
    }

    /// A ramp seen in few wheel-speed samples (a bus frame every 10 steps: the chord ends
    /// 19 steps into the ramp, after two) shows nothing: its two sides are not of one time.
    #[test]
    fn a_ramp_in_too_few_wheel_speed_samples_counts_for_nothing() {
        assert_eq!(ramp_sampled(0.7, true, 0.01, 10).factor, 0.0);
        assert!((ramp_sampled(0.7, true, 0.01, 3).factor - 0.7).abs() < 1e-12);
    }

    /// A ramp on a linear tire 30 % softer than declared: the chord is its factor, and it
    /// counts once the road is known to grip enough for the ramp to have been linear.
    #[test]
    fn a_ramp_shows_the_stiffness() {
        let mut wheel = ramp(0.7, true, 0.01);
        assert!((wheel.factor - 0.7).abs() < 1e-12, "{}", wheel.factor);
        // the end at 0.9 % slip: 0.11 of the load, linear on a road of 0.4 or more
        assert_eq!(wheel.reading_factor(0.3), 1.0);
        assert!((wheel.reading_factor(0.85) - 0.7).abs() < 1e-12);
        wheel.forget();
        assert_eq!(wheel.reading_factor(0.85), 1.0);
    }

    /// An ABS cycle's reapply leaves a wheel that touched free rolling for a moment: no
    /// chord from it (free for 0.02 s: slip below 0.3 % while k < 6, at 4 ms a step).
    #[test]
    fn a_moment_of_free_rolling_starts_no_ramp() {
        assert_eq!(ramp(0.7, true, 0.004).factor, 0.0);
    }

    /// A ramp in a turn: the side force takes friction the chord would miss. No chord.
    #[test]
    fn a_ramp_in_a_turn_counts_for_nothing() {
        assert_eq!(ramp(0.7, false, 0.01).factor, 0.0);
    }

    /// A chord beyond the declared 3 sigma is not a tire's.
    #[test]
    fn an_implausible_chord_is_refused() {
        assert_eq!(ramp(0.2, true, 0.01).reading_factor(1.0), 1.0);
    }
}
