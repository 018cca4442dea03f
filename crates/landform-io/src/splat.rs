//! Splat maps: biome weights as 8-bit channels that sum to exactly 255 per pixel.

/// Quantises `weights` (one plane per biome, each `len` long) to 8 bits per biome so that each
/// pixel's values sum to exactly 255: largest-remainder rounding, ties to the lower biome index.
/// Returns one plane per biome.
#[must_use]
pub fn splat_weights(weights: &[Vec<f32>], len: usize) -> Vec<Vec<u8>> {
    let n = weights.len();
    let mut out = vec![vec![0u8; len]; n];
    let mut scaled = vec![(0.0f64, 0usize); n];
    for i in 0..len {
        let total: f64 = weights.iter().map(|w| f64::from(w[i].max(0.0))).sum();
        let total = if total > 0.0 { total } else { 1.0 };
        let mut used = 0u32;
        for (b, w) in weights.iter().enumerate() {
            let v = f64::from(w[i].max(0.0)) / total * 255.0;
            let floor = v.floor();
            out[b][i] = floor as u8;
            used += floor as u32;
            scaled[b] = (v - floor, b);
        }
        let mut left = 255u32.saturating_sub(used) as usize;
        if n > 0 && left > 0 {
            scaled.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
            for &(_, b) in scaled.iter().cycle().take(left.min(255)) {
                out[b][i] += 1;
                left -= 1;
                if left == 0 {
                    break;
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channels_sum_to_255() {
        let w = vec![
            vec![0.333, 0.5, 1.0],
            vec![0.333, 0.25, 0.0],
            vec![0.334, 0.25, 0.0],
        ];
        let s = splat_weights(&w, 3);
        for i in 0..3 {
            let sum: u32 = s.iter().map(|p| u32::from(p[i])).sum();
            assert_eq!(sum, 255, "pixel {i}");
        }
        assert_eq!(s[0][2], 255);
    }
}
