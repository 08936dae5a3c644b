//! The elementary functions of the plant and the observer, none from the system's math
//! library: glibc's `exp` of 2.29 and an older glibc's, msvcrt's and musl's differ in the
//! last bits, and an FMU whose outputs depend on where it runs gives one scenario two
//! digests. `atan`, `sin` and `sin_cos` are this crate's own; the others are the pure-Rust
//! `libm` crate's (a port of musl's, the same code on every target). The models call these
//! instead of `f64`'s methods, which `crates/clippy.toml` forbids.
//!
//! `atan` and `sin` are written out for the tire curves: the Magic Formula costs two
//! arctangents and a sine per tire and force, and the plant
//! evaluates it 32 times per 1 ms step (four tires, two directions, four Runge-Kutta
//! stages): glibc's `atan` and `sin` took 7.3k of the plant's 19k instructions per step
//! (callgrind), 1.2k of it for saving and restoring the rounding mode; the Magic Formula
//! with these costs 5.4k (`docs/performance.md`). These are the Cephes library's
//! double-precision forms (S. L. Moshier, *Methods and Programs for
//! Mathematical Functions*, 1989; `atan.c`, `sin.c`): the same range reductions and
//! rational and polynomial approximations, without that bookkeeping. The tests hold them
//! within 2 ulp of the standard library's over the whole range the models use and beyond.

pub use libm::{atan2, cos, exp, hypot, log as ln, tan};

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

/// tan(3 pi / 8)
const TAN_3PI_8: f64 = 2.414_213_562_373_095;
/// pi/2 less its nearest double, which the reduction adds back
const PI_2_LOW: f64 = 6.123_233_995_736_766e-17;
const ATAN_P: [f64; 5] = [
    -8.750_608_600_031_904e-1,
    -1.615_753_718_733_365e1,
    -7.500_855_792_314_705e1,
    -1.228_866_684_490_136e2,
    -6.485_021_904_942_025e1,
];
/// The denominator's coefficients after its leading 1.
const ATAN_Q: [f64; 5] = [
    2.485_846_490_142_306e1,
    1.650_270_098_316_988e2,
    4.328_810_604_912_903e2,
    4.853_903_996_359_137e2,
    1.945_506_571_482_614e2,
];

/// Horner's rule for c[0] z^(n-1) + ... + c[n-1].
#[inline]
fn poly<const N: usize>(z: f64, c: &[f64; N]) -> f64 {
    c.iter().fold(0.0, |acc, &k| acc * z + k)
}

/// The arctangent, within 2 ulp of `f64::atan`; NaN for NaN, +-pi/2 for +-infinity.
#[inline]
pub fn atan(x: f64) -> f64 {
    let a = x.abs();
    // atan(a) = base + atan(t): t = -1/a above tan(3 pi/8), (a - 1)/(a + 1) above 0.66
    let (base, t, low) = if a > TAN_3PI_8 {
        (FRAC_PI_2, -1.0 / a, PI_2_LOW)
    } else if a <= 0.66 {
        (0.0, a, 0.0)
    } else {
        (FRAC_PI_4, (a - 1.0) / (a + 1.0), 0.5 * PI_2_LOW)
    };
    let z = t * t;
    let ratio = z * poly(z, &ATAN_P) / (z * poly(z, &[1.0, ATAN_Q[0], ATAN_Q[1], ATAN_Q[2], ATAN_Q[3]]) + ATAN_Q[4]);
    let y = base + ((t * ratio + t) + low);
    y.copysign(x)
}

/// pi/4 in three parts, for the reduction x - j pi/4 without cancellation.
const PI_4_PARTS: [f64; 3] = [
    7.853_981_256_484_985e-1,
    3.774_894_707_930_798e-8,
    2.695_151_429_079_06e-15,
];
const SIN_C: [f64; 6] = [
    1.589_623_015_765_465_7e-10,
    -2.505_074_776_285_780_7e-8,
    2.755_731_362_138_572e-6,
    -1.984_126_982_958_954e-4,
    8.333_333_333_322_119e-3,
    -1.666_666_666_666_663e-1,
];
const COS_C: [f64; 6] = [
    -1.135_853_652_138_768_2e-11,
    2.087_570_084_197_473e-9,
    -2.755_731_417_929_674e-7,
    2.480_158_728_885_170_5e-5,
    -1.388_888_888_887_305_6e-3,
    4.166_666_666_666_659e-2,
];
/// Beyond this the three-part reduction loses digits: `f64::sin` takes over.
const SIN_REDUCTION_LIMIT: f64 = 1.0e8;

/// |x| = j pi/4 + r with j even and r in [-pi/4, pi/4]: (r, j mod 8).
#[inline]
fn reduce(a: f64) -> (f64, u64) {
    let mut j = (a * (4.0 / std::f64::consts::PI)) as u64;
    if j & 1 == 1 {
        j += 1;
    }
    let jf = j as f64;
    let r = ((a - jf * PI_4_PARTS[0]) - jf * PI_4_PARTS[1]) - jf * PI_4_PARTS[2];
    (r, j & 7)
}

#[inline]
fn sin_poly(r: f64, z: f64) -> f64 {
    r + r * z * poly(z, &SIN_C)
}

#[inline]
fn cos_poly(z: f64) -> f64 {
    1.0 - 0.5 * z + z * z * poly(z, &COS_C)
}

/// The sine, within 2 ulp of `f64::sin` (for |x| above 1e8, `libm::sin`).
#[inline]
pub fn sin(x: f64) -> f64 {
    let a = x.abs();
    if a.is_nan() || a > SIN_REDUCTION_LIMIT {
        return libm::sin(x);
    }
    let (r, octant) = reduce(a);
    let z = r * r;
    let value = if octant == 2 || octant == 6 {
        cos_poly(z)
    } else {
        sin_poly(r, z)
    };
    let negative = (octant >= 4) != (x < 0.0);
    if negative { -value } else { value }
}

/// (sin x, cos x), each within 2 ulp of the standard library's (for |x| above 1e8,
/// `libm::sincos`).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let a = x.abs();
    if a.is_nan() || a > SIN_REDUCTION_LIMIT {
        return libm::sincos(x);
    }
    let (r, octant) = reduce(a);
    let z = r * r;
    let (s, c) = (sin_poly(r, z), cos_poly(z));
    // a = j pi/4 + r: j = 0 (sin r, cos r), 2 (cos r, -sin r), 4 (-sin r, -cos r), 6 (-cos r, sin r)
    let (sin_a, cos_a) = match octant {
        0 => (s, c),
        2 => (c, -s),
        4 => (-s, -c),
        _ => (-c, s),
    };
    (if x < 0.0 { -sin_a } else { sin_a }, cos_a)
}

#[cfg(test)]
// the standard library's functions are what these are measured against
#[allow(clippy::disallowed_methods)]
mod tests {
    use super::*;

    /// Distance in units in the last place, 0 for equal values.
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        let key = |v: f64| {
            let bits = v.to_bits() as i64;
            if bits < 0 { i64::MIN - bits } else { bits }
        };
        key(a).abs_diff(key(b))
    }

    /// Logarithmically spaced magnitudes from 1e-300 to 1e300 and a dense linear grid where
    /// the models live, both signs.
    fn samples(linear_to: f64) -> Vec<f64> {
        let mut xs: Vec<f64> = (0..200_000)
            .map(|k| 10f64.powf(-300.0 + 600.0 * k as f64 / 200_000.0))
            .collect();
        xs.extend((0..400_000).map(|k| linear_to * k as f64 / 400_000.0));
        let negatives: Vec<f64> = xs.iter().map(|x| -x).collect();
        xs.extend(negatives);
        xs
    }

    #[test]
    fn atan_is_within_2_ulp_of_the_standard_library() {
        let worst = samples(50.0)
            .into_iter()
            .map(|x| (ulps(atan(x), x.atan()), x))
            .max_by_key(|w| w.0)
            .unwrap();
        assert!(worst.0 <= 2, "{} ulp at x = {:e}", worst.0, worst.1);
        assert_eq!(atan(f64::INFINITY), FRAC_PI_2);
        assert_eq!(atan(f64::NEG_INFINITY), -FRAC_PI_2);
        assert!(atan(f64::NAN).is_nan());
        assert_eq!(atan(-0.0).to_bits(), (-0.0f64).to_bits());
    }

    #[test]
    fn sin_is_within_2_ulp_of_the_standard_library() {
        let worst = samples(20.0)
            .into_iter()
            .filter(|x| x.abs() <= 1.0e6)
            .map(|x| (ulps(sin(x), x.sin()), x))
            .max_by_key(|w| w.0)
            .unwrap();
        assert!(worst.0 <= 2, "{} ulp at x = {:e}", worst.0, worst.1);
        assert!(sin(f64::NAN).is_nan() && sin(f64::INFINITY).is_nan());
        assert_eq!(sin(1.0e20), 1.0e20f64.sin());
    }

    #[test]
    fn sin_cos_is_within_2_ulp_of_the_standard_library() {
        let worst = samples(20.0)
            .into_iter()
            .filter(|x| x.abs() <= 1.0e6)
            .map(|x| {
                let ((s, c), (s_std, c_std)) = (sin_cos(x), x.sin_cos());
                assert_eq!(s, sin(x), "sin_cos and sin agree at {x:e}");
                (ulps(s, s_std).max(ulps(c, c_std)), x)
            })
            .max_by_key(|w| w.0)
            .unwrap();
        assert!(worst.0 <= 2, "{} ulp at x = {:e}", worst.0, worst.1);
    }
}
