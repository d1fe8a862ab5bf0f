//! Counter-based random numbers: every value is a pure function of
//! (seed, index, dimension). A sweep's draws are keyed by its seed and run
//! index, so they do not depend on how its runs are split over threads,
//! chunks or machines; a run's faults by the scenario's seed and the sample
//! index, so the same scenario always meets the same faults.
//!
//! The mixing function is SplitMix64's finaliser, a bijection of `u64` with
//! full avalanche; three rounds fold in the seed, the run and the dimension.
//! Latin hypercube sampling takes, per dimension, a keyed pseudo-random
//! permutation of the runs (a 4-round Feistel network with cycle walking),
//! also computed per run in O(1), so a chunk needs nothing but its indices.

/// SplitMix64's finaliser.
#[inline]
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// 64 random bits for (`seed`, `run`, `dim`).
#[inline]
pub fn bits(seed: u64, run: u64, dim: u64) -> u64 {
    let k = mix(seed.wrapping_add(GOLDEN));
    let r = mix(k ^ run.wrapping_mul(0xD1B5_4A32_D192_ED03).wrapping_add(GOLDEN));
    mix(r ^ dim.wrapping_mul(0xA24B_AED4_963E_E407).wrapping_add(GOLDEN))
}

/// Uniform in `[0, 1)` for (`seed`, `run`, `dim`) (53 random bits).
#[inline]
pub fn unit(seed: u64, run: u64, dim: u64) -> f64 {
    (bits(seed, run, dim) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A keyed pseudo-random permutation of `0..n`.
#[derive(Debug, Clone, Copy)]
pub struct Permutation {
    n: u64,
    half_bits: u32,
    key: u64,
}

impl Permutation {
    /// The permutation of `0..n` for (`seed`, `dim`).
    pub fn new(n: u64, seed: u64, dim: u64) -> Self {
        // The smallest even bit width whose domain holds n (at least 2 bits).
        let bits_needed = 64 - n.saturating_sub(1).leading_zeros();
        let half_bits = bits_needed.div_ceil(2).max(1);
        Permutation {
            n,
            half_bits,
            key: bits(seed, u64::MAX, dim),
        }
    }

    fn feistel(&self, x: u64) -> u64 {
        let mask = (1u64 << self.half_bits) - 1;
        let (mut l, mut r) = (x >> self.half_bits, x & mask);
        for round in 0..4u64 {
            let f = mix(self.key ^ (round << 58) ^ r) & mask;
            (l, r) = (r, l ^ f);
        }
        (l << self.half_bits) | r
    }

    /// The image of `i` (< n): walks the Feistel cycle until it lands in `0..n`.
    pub fn apply(&self, i: u64) -> u64 {
        debug_assert!(i < self.n);
        let mut y = self.feistel(i);
        while y >= self.n {
            y = self.feistel(y);
        }
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_depend_on_every_coordinate() {
        let a = unit(7, 3, 0);
        assert_eq!(a, unit(7, 3, 0));
        assert_ne!(a, unit(8, 3, 0));
        assert_ne!(a, unit(7, 4, 0));
        assert_ne!(a, unit(7, 3, 1));
        // Seeds and runs do not trade places (no `seed ^ run` aliasing).
        assert_ne!(bits(1, 2, 0), bits(2, 1, 0));
        assert_ne!(bits(0, 1, 0), bits(1, 0, 0));
    }

    #[test]
    fn uniform_moments() {
        // Mean 1/2 and variance 1/12 within 4σ for 200k values.
        let n = 200_000u64;
        let (mut s, mut s2) = (0.0, 0.0);
        for i in 0..n {
            let u = unit(42, i, 5);
            assert!((0.0..1.0).contains(&u));
            s += u;
            s2 += u * u;
        }
        let mean = s / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!(
            (mean - 0.5).abs() < 4.0 * (1.0 / 12.0 / n as f64).sqrt(),
            "{mean}"
        );
        assert!((var - 1.0 / 12.0).abs() < 1e-3, "{var}");
    }

    #[test]
    fn permutations_are_bijections() {
        for n in [1u64, 2, 3, 5, 16, 17, 100, 1000, 4097] {
            let p = Permutation::new(n, 9, 2);
            let mut seen = vec![false; n as usize];
            for i in 0..n {
                let j = p.apply(i) as usize;
                assert!(!seen[j], "n={n}: {j} twice");
                seen[j] = true;
            }
        }
        // Keyed: another dimension, another order.
        let a: Vec<u64> = (0..50)
            .map(|i| Permutation::new(50, 1, 0).apply(i))
            .collect();
        let b: Vec<u64> = (0..50)
            .map(|i| Permutation::new(50, 1, 1).apply(i))
            .collect();
        assert_ne!(a, b);
    }
}
