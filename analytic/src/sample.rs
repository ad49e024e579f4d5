//! Seeded, reproducible sampling of states and inputs (no global RNG: every caller passes a
//! seed, so the same command gives the same samples).

/// SplitMix64: a small, fast, well-mixed 64-bit generator; enough for sampling test points.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// A point uniform in the box `bounds`.
    pub fn point(&mut self, bounds: &[(f64, f64)]) -> Vec<f64> {
        bounds
            .iter()
            .map(|&(lo, hi)| self.uniform(lo, hi))
            .collect()
    }
}

/// A state and an input for `model` drawn from its sampling box (whole numbers for models of
/// counts), inside the model's domain; `None` after 20 draws outside it.
pub fn draw(
    model: &dyn crate::erased::DynModel,
    bounds: &crate::info::SamplingBox,
    rng: &mut SplitMix64,
) -> Option<(Vec<f64>, Vec<f64>)> {
    for _ in 0..20 {
        let mut x = rng.point(&bounds.states);
        if model.whole_states() {
            x.iter_mut().for_each(|v| *v = v.round());
        }
        let u = rng.point(&bounds.inputs);
        if model.check_state(&x).is_ok() {
            return Some((x, u));
        }
    }
    None
}

/// Derives an independent seed for item `index` of a run seeded by `master` (for sharded or
/// parallel sweeps: the samples of item `index` do not depend on how the work is split).
pub fn derive_seed(master: u64, index: u64) -> u64 {
    SplitMix64::new(master ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03)).next_u64()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_samples_and_range_respected() {
        let mut a = SplitMix64::new(7);
        let mut b = SplitMix64::new(7);
        for _ in 0..1000 {
            let x = a.uniform(-2.0, 3.0);
            assert_eq!(x, b.uniform(-2.0, 3.0));
            assert!((-2.0..3.0).contains(&x));
        }
        assert_ne!(derive_seed(1, 0), derive_seed(1, 1));
    }
}
