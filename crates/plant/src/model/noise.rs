//! Seeded sensor noise: xoshiro256** seeded by splitmix64.
//!
//! Written here (no dependency) so the sequence is fixed by this source alone: the same
//! seed gives the same bits on every platform and in every master. The generator's state
//! is part of [`super::state::PlantState`], so a saved and restored plant continues the
//! same sequence. References: S. Vigna, "An experimental exploration of Marsaglia's
//! xorshift generators, scrambled" (splitmix64), and D. Blackman, S. Vigna, "Scrambled
//! linear pseudorandom number generators", ACM TOMS 47 (2021) (xoshiro256**).

/// xoshiro256** state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rng {
    pub s: [u64; 4],
}

fn splitmix64(x: &mut u64) -> u64 {
    *x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Rng {
    /// Expands a 64-bit seed into the 256-bit state; splitmix64 never yields the all-zero
    /// state that xoshiro must avoid.
    pub fn from_seed(seed: u64) -> Rng {
        let mut x = seed;
        Rng {
            s: [
                splitmix64(&mut x),
                splitmix64(&mut x),
                splitmix64(&mut x),
                splitmix64(&mut x),
            ],
        }
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in [-1, 1): the top 53 bits give a uniform double in [0, 1).
    pub fn uniform_pm1(&mut self) -> f64 {
        let u = (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        2.0 * u - 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_reference_splitmix_and_is_reproducible() {
        // splitmix64 from seed 0: first output of the reference implementation.
        let mut x = 0u64;
        assert_eq!(splitmix64(&mut x), 0xE220_A839_7B1D_CDAF);
        let mut a = Rng::from_seed(42);
        let mut b = Rng::from_seed(42);
        let mut c = Rng::from_seed(43);
        let va: Vec<u64> = (0..8).map(|_| a.next_u64()).collect();
        let vb: Vec<u64> = (0..8).map(|_| b.next_u64()).collect();
        let vc: Vec<u64> = (0..8).map(|_| c.next_u64()).collect();
        assert_eq!(va, vb);
        assert_ne!(va, vc);
    }

    #[test]
    fn uniform_is_in_range_with_mean_zero_and_variance_one_third() {
        let mut r = Rng::from_seed(7);
        let n = 200_000;
        let (mut sum, mut sq) = (0.0, 0.0);
        for _ in 0..n {
            let u = r.uniform_pm1();
            assert!((-1.0..1.0).contains(&u));
            sum += u;
            sq += u * u;
        }
        let mean = sum / n as f64;
        let var = sq / n as f64 - mean * mean;
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0 / 3.0).abs() < 0.01, "{var}");
    }
}
