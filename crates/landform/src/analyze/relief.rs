//! Relief measured as in the terrain literature: the radially averaged power spectrum's exponent
//! (real topography rolls off near `k^-2` with a bend at the hillslope scale, Perron et al.
//! 2008) and the distributions of peak prominence and isolation (Argudo et al. 2019 compare
//! generated and real terrain by them).

use super::drainage::Fit;
use super::neighbours_within;

/// Peaks lower than this above their key col are not counted, metres.
pub const MIN_PROMINENCE: f64 = 10.0;

/// The spectrum of a height field: `P(k) ~ k^-β` fitted over wavelengths from half the
/// analysed square down to four cells.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spectrum {
    /// The exponent `β`.
    pub exponent: f64,
    /// How well the power law holds, 0 to 1.
    pub r2: f64,
    /// Side of the square analysed, cells (the largest power of two that fits, centred).
    pub side: usize,
}

/// The spectrum exponent of the `w x h` row-major `heights`: the centred square of the largest
/// power-of-two side that fits (at least 32), its best-fit plane removed and a Hann window laid
/// on it, its 2D power spectrum averaged over rings of wavenumber in log-spaced bins. `None`
/// for fields smaller than 32 a side or flat ones.
#[must_use]
pub fn spectrum(heights: &[f32], w: usize, h: usize) -> Option<Spectrum> {
    let side = 1usize << (usize::BITS - 1 - w.min(h).leading_zeros());
    if side < 32 {
        return None;
    }
    let (c0, r0) = ((w - side) / 2, (h - side) / 2);
    let mut z: Vec<f64> = (0..side * side)
        .map(|i| f64::from(heights[(r0 + i / side) * w + c0 + i % side]))
        .collect();
    remove_plane(&mut z, side);
    let hann: Vec<f64> = (0..side)
        .map(|i| 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / side as f64).cos())
        .collect();
    let mut re: Vec<f64> = (0..side * side)
        .map(|i| z[i] * hann[i % side] * hann[i / side])
        .collect();
    let mut im = vec![0.0f64; side * side];
    fft_2d(&mut re, &mut im, side);
    // Rings of wavenumber (cycles a side) in bins of a tenth of a decade.
    let bins = 40;
    let (mut power, mut count) = (vec![0.0f64; bins], vec![0usize; bins]);
    let (lo, hi) = (2.0f64, side as f64 / 4.0);
    for r in 0..side {
        for c in 0..side {
            let (kx, ky) = (signed(c, side), signed(r, side));
            let k = (kx * kx + ky * ky).sqrt();
            if k < lo || k > hi {
                continue;
            }
            let bin = ((k / lo).log10() / (hi / lo).log10() * (bins - 1) as f64).round() as usize;
            let i = r * side + c;
            power[bin] += re[i] * re[i] + im[i] * im[i];
            count[bin] += 1;
        }
    }
    let points: Vec<(f64, f64)> = (0..bins)
        .filter(|&b| count[b] > 0 && power[b] > 0.0)
        .map(|b| {
            let k = lo * (hi / lo).powf(b as f64 / (bins - 1) as f64);
            (k.log10(), (power[b] / count[b] as f64).log10())
        })
        .collect();
    let fit = Fit::of(points)?;
    Some(Spectrum {
        exponent: -fit.slope,
        r2: fit.r2,
        side,
    })
}

fn signed(i: usize, n: usize) -> f64 {
    if i <= n / 2 {
        i as f64
    } else {
        i as f64 - n as f64
    }
}

/// Subtracts the least-squares plane `a + b x + c y` from a square of `side` cells.
fn remove_plane(z: &mut [f64], side: usize) {
    let n = (side * side) as f64;
    let mid = (side as f64 - 1.0) / 2.0;
    let (mut sz, mut sxz, mut syz, mut sxx) = (0.0, 0.0, 0.0, 0.0);
    for (i, &v) in z.iter().enumerate() {
        let (x, y) = ((i % side) as f64 - mid, (i / side) as f64 - mid);
        sz += v;
        sxz += x * v;
        syz += y * v;
        sxx += x * x;
    }
    // On a centred square grid x and y are uncorrelated and have equal variance.
    let (a, b, c) = (sz / n, sxz / sxx, syz / sxx);
    for (i, v) in z.iter_mut().enumerate() {
        let (x, y) = ((i % side) as f64 - mid, (i / side) as f64 - mid);
        *v -= a + b * x + c * y;
    }
}

/// The 2D discrete Fourier transform of a square of power-of-two `side`, in place: rows, then
/// columns.
fn fft_2d(re: &mut [f64], im: &mut [f64], side: usize) {
    let (mut row_re, mut row_im) = (vec![0.0; side], vec![0.0; side]);
    for pass in 0..2 {
        for line in 0..side {
            let at = |k: usize| {
                if pass == 0 {
                    line * side + k
                } else {
                    k * side + line
                }
            };
            for k in 0..side {
                row_re[k] = re[at(k)];
                row_im[k] = im[at(k)];
            }
            fft(&mut row_re, &mut row_im);
            for k in 0..side {
                re[at(k)] = row_re[k];
                im[at(k)] = row_im[k];
            }
        }
    }
}

/// An iterative radix-2 Cooley-Tukey FFT of a power-of-two length, in place.
fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let angle = -std::f64::consts::TAU / len as f64;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let (s, c) = (angle * k as f64).sin_cos();
                let (a, b) = (start + k, start + k + len / 2);
                let (tr, ti) = (re[b] * c - im[b] * s, re[b] * s + im[b] * c);
                re[b] = re[a] - tr;
                im[b] = im[a] - ti;
                re[a] += tr;
                im[a] += ti;
            }
        }
        len <<= 1;
    }
}

/// One peak: where it is, how high it stands above its key col, and how far the nearest higher
/// ground is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// The peak's cell, `(column, row)`.
    pub cell: (usize, usize),
    /// Metres above the highest col that joins it to higher ground (the highest peak: above the
    /// field's lowest cell).
    pub prominence: f64,
    /// Metres to the nearest higher cell; `None` for the highest peak.
    pub isolation: Option<f64>,
}

/// The peaks of the `w x h` row-major `heights` of `cell` metres with at least
/// [`MIN_PROMINENCE`] metres of prominence, highest first. Prominence by merging the field's
/// cells from the highest down (union-find): where two rising areas meet at a col, the one with
/// the lower summit ends there. Isolation by searching outwards from each peak.
#[must_use]
pub fn peaks(heights: &[f32], w: usize, h: usize, cell: f64) -> Vec<Peak> {
    let n = w * h;
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| heights[b].total_cmp(&heights[a]).then(a.cmp(&b)));
    let mut parent: Vec<u32> = (0..n as u32).collect();
    let summit: Vec<u32> = (0..n as u32).collect(); // a root keeps its own summit
    let mut seen = vec![false; n];
    let mut prominence = vec![f64::NAN; n];
    let root = |parent: &mut Vec<u32>, mut i: usize| {
        while parent[i] as usize != i {
            let up = parent[parent[i] as usize];
            parent[i] = up;
            i = up as usize;
        }
        i
    };
    for &i in &order {
        seen[i] = true;
        let mut mine = i;
        for j in neighbours_within(i, w, h) {
            if !seen[j] {
                continue;
            }
            let (a, b) = (root(&mut parent, mine), root(&mut parent, j));
            if a == b {
                continue;
            }
            let (sa, sb) = (summit[a] as usize, summit[b] as usize);
            // The lower summit (ties: the later cell) ends at this col.
            let a_higher = heights[sa] > heights[sb] || (heights[sa] == heights[sb] && sa < sb);
            let (keep, lose) = if a_higher { (a, b) } else { (b, a) };
            let lost = summit[lose] as usize;
            if lost != i {
                prominence[lost] = f64::from(heights[lost]) - f64::from(heights[i]);
            }
            parent[lose] = keep as u32;
            mine = keep;
        }
    }
    if let Some(&top) = order.first() {
        let low = order.last().map_or(0.0, |&l| f64::from(heights[l]));
        prominence[top] = f64::from(heights[top]) - low;
    }
    let mut found: Vec<Peak> = order
        .iter()
        .filter(|&&i| prominence[i] >= MIN_PROMINENCE)
        .map(|&i| Peak {
            cell: (i % w, i / w),
            prominence: prominence[i],
            isolation: isolation(heights, w, h, i).map(|d| d * cell),
        })
        .collect();
    found.sort_by(|a, b| {
        let (ia, ib) = (a.cell.1 * w + a.cell.0, b.cell.1 * w + b.cell.0);
        heights[ib].total_cmp(&heights[ia]).then(ia.cmp(&ib))
    });
    found
}

/// What the peaks of a region say, as distributions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakFigures {
    /// Peaks of at least [`MIN_PROMINENCE`].
    pub count: usize,
    /// Of them, a square kilometre.
    pub per_km2: f64,
    /// Median and 90th percentile of their prominence, metres.
    pub prominence: [f64; 2],
    /// Median and 90th percentile of their isolation, metres (the highest peak left out).
    pub isolation: [f64; 2],
}

/// The figures of the `peaks` whose cell `mask` holds (all for `None`), over `cells` cells of
/// `cell` metres.
#[must_use]
pub fn peak_figures(
    peaks: &[Peak],
    mask: Option<&[bool]>,
    w: usize,
    cells: usize,
    cell: f64,
) -> PeakFigures {
    let chosen: Vec<&Peak> = peaks
        .iter()
        .filter(|p| mask.is_none_or(|m| m[p.cell.1 * w + p.cell.0]))
        .collect();
    let quantiles = |mut v: Vec<f64>| {
        if v.is_empty() {
            return [f64::NAN; 2];
        }
        v.sort_by(f64::total_cmp);
        let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
        [at(0.5), at(0.9)]
    };
    PeakFigures {
        count: chosen.len(),
        per_km2: chosen.len() as f64 / (cells as f64 * cell * cell / 1e6),
        prominence: quantiles(chosen.iter().map(|p| p.prominence).collect()),
        isolation: quantiles(chosen.iter().filter_map(|p| p.isolation).collect()),
    }
}

/// Cells from cell `i` to the nearest cell higher than it: rings of growing Chebyshev radius,
/// searched on until no closer cell can be found.
fn isolation(heights: &[f32], w: usize, h: usize, i: usize) -> Option<f64> {
    let (c, r, z) = (i % w, i / w, heights[i]);
    let mut best: Option<f64> = None;
    for radius in 1..w.max(h) {
        if best.is_some_and(|d| d <= radius as f64) {
            break;
        }
        let rad = radius as isize;
        for dr in -rad..=rad {
            let edge = dr.abs() == rad;
            let step = if edge { 1 } else { 2 * rad };
            let mut dc = -rad;
            while dc <= rad {
                let (nc, nr) = (c as isize + dc, r as isize + dr);
                if nc >= 0 && nr >= 0 && nc < w as isize && nr < h as isize {
                    let j = nr as usize * w + nc as usize;
                    if heights[j] > z {
                        let d = ((dc * dc + dr * dr) as f64).sqrt();
                        best = Some(best.map_or(d, |b: f64| b.min(d)));
                    }
                }
                dc += step;
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fft_of_a_cosine_is_two_spikes() {
        let n = 16;
        let mut re: Vec<f64> = (0..n)
            .map(|i| (std::f64::consts::TAU * 3.0 * i as f64 / n as f64).cos())
            .collect();
        let mut im = vec![0.0; n];
        fft(&mut re, &mut im);
        for (k, (&a, &b)) in re.iter().zip(&im).enumerate() {
            let magnitude = (a * a + b * b).sqrt();
            let expected = if k == 3 || k == n - 3 { 8.0 } else { 0.0 };
            assert!((magnitude - expected).abs() < 1e-9, "bin {k}: {magnitude}");
        }
    }

    #[test]
    fn two_hills_have_the_prominences_of_their_col() {
        // Heights along one row: a 100 m hill, a col at 40 m, a 70 m hill, the ends at 0.
        let row = [0.0f32, 50.0, 100.0, 50.0, 40.0, 55.0, 70.0, 30.0, 0.0];
        let found = peaks(&row, row.len(), 1, 10.0);
        assert_eq!(found.len(), 2);
        assert_eq!((found[0].cell, found[0].prominence), ((2, 0), 100.0));
        assert_eq!((found[1].cell, found[1].prominence), ((6, 0), 30.0));
        assert_eq!(found[0].isolation, None);
        assert_eq!(found[1].isolation, Some(40.0)); // the 100 m top, 4 cells west
    }
}
