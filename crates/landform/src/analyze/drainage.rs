//! Drainage measured as geomorphologists measure real land: D8 flow over the Priority-Flood
//! filled surface, then Hack's law, the slope-area law in channels and its χ twin, the share of
//! cells with a square kilometre upstream, drainage density and the hypsometric integral.
//!
//! The same functions run on a world's heights and on a real DEM, so the two compare line for
//! line. Every figure is a pure function of the heights: ties are broken by cell index.

use std::collections::BinaryHeap;

use super::{neighbours_within, NEIGHBOURS};

/// Least upstream area of a channel cell, square metres (a tenth of a square kilometre, the
/// fluvial pass's default `channel_area`).
pub const CHANNEL_AREA: f64 = 1e5;

/// Upstream area that counts as a stream in [`DrainageFigures::stream_share`]: a square
/// kilometre.
pub const STREAM_AREA: f64 = 1e6;

/// Cells downstream over which a channel cell's slope is measured (a reach long enough to read
/// through a DEM's rounding and short flats).
pub const SLOPE_REACH: usize = 5;

/// A channel's slope reach ends before a confluence that grows its area by more than this
/// factor: below a junction the channel is another, flatter one (reaches run through junctions
/// read tributaries as flatter than they are and bias the concavity low).
pub const CONFLUENCE_GROWTH: f64 = 1.5;

/// Smallest channel slope a slope-area fit takes, metres a metre: flatter cells are the
/// filled floors of basins, whose slope is the filling's own gradient, not the land's.
pub const MIN_CHANNEL_SLOPE: f64 = 1e-4;

/// The filling's gradient, metres a cell: small beside any real slope, large beside f64's
/// precision at any height the limits allow.
const FILL_EPSILON: f64 = 1e-6;

/// How water runs over a height field: each cell's receiver (the neighbour it drains to, itself
/// at an outlet), the cells in an order that puts every receiver before its donors, upstream area
/// and longest flow path.
#[derive(Debug, Clone)]
pub struct Drainage {
    w: usize,
    h: usize,
    cell: f64,
    /// The Priority-Flood filled heights, metres.
    filled: Vec<f64>,
    receiver: Vec<u32>,
    /// Cells from the outlets upstream.
    order: Vec<u32>,
    area: Vec<f64>,
    length: Vec<f64>,
}

/// A straight-line fit `y = intercept + slope x` and how well it holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fit {
    /// The fitted slope.
    pub slope: f64,
    /// The fitted intercept.
    pub intercept: f64,
    /// The coefficient of determination, 0 to 1.
    pub r2: f64,
    /// Points fitted.
    pub points: usize,
}

impl Fit {
    /// The least-squares line through `(x, y)` points; `None` for fewer than three points or
    /// no spread in `x`.
    #[must_use]
    pub fn of(points: impl IntoIterator<Item = (f64, f64)>) -> Option<Self> {
        let mut sums = LineSums::default();
        for (x, y) in points {
            sums.add(x, y);
        }
        sums.fit()
    }
}

/// What [`Drainage::figures`] measures over a set of cells.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrainageFigures {
    /// Cells measured.
    pub cells: usize,
    /// Hack's law, `L ~ A^h` over channel cells: `slope` is the Hack exponent `h`.
    pub hack: Option<Fit>,
    /// The slope-area law in channels, `S ~ A^-θ`, fitted to the median slope of each tenth of
    /// a decade of area (as slope-area plots are read), each median weighted by its bin's cells
    /// (`points` counts the channel cells): `-slope` is the concavity `θ`.
    pub slope_area: Option<Fit>,
    /// The concavity `θ` whose χ makes each basin's channel heights the straightest line, and
    /// the basins' pooled R² (see [`Drainage::figures_of`]'s χ analysis).
    pub chi: Option<(f64, f64)>,
    /// Share of cells with at least [`STREAM_AREA`] upstream.
    pub stream_share: f64,
    /// Channel length per area, kilometres a square kilometre.
    pub drainage_density: f64,
    /// `(mean - min) / (max - min)` of the heights.
    pub hypsometric_integral: f64,
}

impl Drainage {
    /// Routes water over the `w x h` row-major `heights` of `cell` metres: Priority-Flood from
    /// the edge (and from cells at or below `sea_level`, where there is a sea) fills every
    /// closed basin to its spill point with a tiny gradient, then each cell drains to its
    /// steepest lower neighbour of eight (D8).
    ///
    /// # Panics
    /// If `heights` does not hold `w * h` values or either side is 0.
    #[must_use]
    pub fn route(heights: &[f32], w: usize, h: usize, cell: f64, sea_level: Option<f32>) -> Self {
        assert!(
            w > 0 && h > 0 && heights.len() == w * h,
            "heights are w x h"
        );
        let (filled, order) = flood(heights, w, h, sea_level);
        let n = w * h;
        let mut receiver: Vec<u32> = (0..n as u32).collect();
        for i in 0..n {
            let (c, r) = (i % w, i / w);
            if c == 0 || r == 0 || c == w - 1 || r == h - 1 || outlet(heights[i], sea_level) {
                continue;
            }
            let mut best = (0.0f64, i);
            for (dc, dr) in NEIGHBOURS {
                let j = (r as isize + dr) as usize * w + (c as isize + dc) as usize;
                let drop = (filled[i] - filled[j]) / step(dc, dr);
                if drop > best.0 {
                    best = (drop, j);
                }
            }
            receiver[i] = best.1 as u32;
        }
        // Receivers are strictly lower (the filling leaves every inland cell a lower
        // neighbour), so the flood's order, lowest first, puts each receiver before its donors.
        let mut area = vec![cell * cell; n];
        let mut length = vec![0.0f64; n];
        for &i in order.iter().rev() {
            let (i, r) = (i as usize, receiver[i as usize] as usize);
            if r != i {
                area[r] += area[i];
                let reach = length[i] + cell * distance(i, r, w);
                length[r] = length[r].max(reach);
            }
        }
        Self {
            w,
            h,
            cell,
            filled,
            receiver,
            order,
            area,
            length,
        }
    }

    /// The heights with every closed basin filled to its spill point, metres (a millionth of
    /// a metre a cell higher towards the spill point).
    #[must_use]
    pub fn filled(&self) -> &[f64] {
        &self.filled
    }

    /// Upstream area of each cell, square metres (its own cell included).
    #[must_use]
    pub fn area(&self) -> &[f64] {
        &self.area
    }

    /// Longest flow path upstream of each cell, metres (0 at a ridge).
    #[must_use]
    pub fn length(&self) -> &[f64] {
        &self.length
    }

    /// The cell each cell drains to (itself at an outlet).
    #[must_use]
    pub fn receivers(&self) -> &[u32] {
        &self.receiver
    }

    /// Channel slope of cell `i`: the drop of the filled surface over [`SLOPE_REACH`] cells
    /// downstream (fewer where an outlet or a confluence comes first, but at least one) over
    /// the path's length.
    fn channel_slope(&self, i: usize) -> Option<f64> {
        let (mut at, mut run) = (i, 0.0);
        for taken in 0..SLOPE_REACH {
            let next = self.receiver[at] as usize;
            if next == at || (taken > 0 && self.area[next] > CONFLUENCE_GROWTH * self.area[at]) {
                break;
            }
            run += self.cell * distance(at, next, self.w);
            at = next;
        }
        (run > 0.0).then(|| (self.filled[i] - self.filled[at]) / run)
    }

    /// The figures over the cells where `mask` holds (every cell for `None`), with `heights`
    /// the field the drainage was routed over.
    ///
    /// # Panics
    /// If `heights` or `mask` is not the field's size.
    #[must_use]
    pub fn figures(&self, heights: &[f32], mask: Option<&[bool]>) -> DrainageFigures {
        self.figures_of(heights, &[mask]).remove(0)
    }

    /// [`Self::figures`] for each of `masks`: χ's increments, which do not depend on the mask,
    /// are worked out once for all of them.
    ///
    /// χ analysis (Perron and Royden 2013, by basins as Mudd et al. 2018 do): a mask's basins
    /// end where its channels leave it (a channel cell draining to itself, or out of the mask),
    /// and each basin's χ and heights count from its own outlet, `χ = Σ (A0 / A)^θ dx` up the
    /// channels. For each `θ` from 0.05 to 1 every basin of at least [`MIN_CHI_BASIN_CELLS`]
    /// channel cells gets its own line of height on χ; the `θ` whose lines leave the least of
    /// the basins' summed variance wins, and that share explained is its R².
    ///
    /// # Panics
    /// If `heights` or a mask is not the field's size.
    #[must_use]
    pub fn figures_of(&self, heights: &[f32], masks: &[Option<&[bool]>]) -> Vec<DrainageFigures> {
        assert_eq!(
            heights.len(),
            self.w * self.h,
            "heights are the routed field's"
        );
        let chi = self.chi_concavities(masks);
        masks
            .iter()
            .zip(chi)
            .map(|(&mask, chi)| self.figures_with(heights, mask, chi))
            .collect()
    }

    /// The figures of one mask, its χ concavity given.
    fn figures_with(
        &self,
        heights: &[f32],
        mask: Option<&[bool]>,
        chi: Option<(f64, f64)>,
    ) -> DrainageFigures {
        let n = self.w * self.h;
        let inside = |i: usize| mask.is_none_or(|m| m[i]);
        let cells = (0..n).filter(|&i| inside(i)).count();
        let channel = |i: usize| inside(i) && self.area[i] >= CHANNEL_AREA;
        let hack = Fit::of(
            (0..n)
                .filter(|&i| channel(i) && self.length[i] > 0.0)
                .map(|i| (self.area[i].log10(), self.length[i].log10())),
        );
        let slope_area = binned_fit(
            (0..n)
                .filter(|&i| channel(i))
                .filter_map(|i| {
                    let s = self.channel_slope(i)?;
                    (s >= MIN_CHANNEL_SLOPE).then(|| (self.area[i].log10(), s.log10()))
                })
                .collect(),
        );
        let streams = (0..n)
            .filter(|&i| inside(i) && self.area[i] >= STREAM_AREA)
            .count();
        let channel_length: f64 = (0..n)
            .filter(|&i| channel(i))
            .map(|i| {
                let r = self.receiver[i] as usize;
                self.cell * if r == i { 1.0 } else { distance(i, r, self.w) }
            })
            .sum();
        let measured_area = cells as f64 * self.cell * self.cell;
        let (lo, hi, sum) = (0..n).filter(|&i| inside(i)).fold(
            (f64::INFINITY, f64::NEG_INFINITY, 0.0),
            |(lo, hi, sum), i| {
                let z = f64::from(heights[i]);
                (lo.min(z), hi.max(z), sum + z)
            },
        );
        let hypsometric_integral = if hi > lo {
            (sum / cells as f64 - lo) / (hi - lo)
        } else {
            f64::NAN
        };
        DrainageFigures {
            cells,
            hack,
            slope_area,
            chi,
            stream_share: if cells > 0 {
                streams as f64 / cells as f64
            } else {
                f64::NAN
            },
            drainage_density: if cells > 0 {
                (channel_length / 1e3) / (measured_area / 1e6)
            } else {
                f64::NAN
            },
            hypsometric_integral,
        }
    }

    /// Each mask's χ concavity and pooled R² (see [`Self::figures_of`]): a basin that its
    /// channels leave the mask through ends there, at a range front, not at the map's edge
    /// across the plains beyond; `None` without a basin of [`MIN_CHI_BASIN_CELLS`].
    fn chi_concavities(&self, masks: &[Option<&[bool]>]) -> Vec<Option<(f64, f64)>> {
        const A0: f64 = 1e6;
        let n = self.w * self.h;
        let channel = |i: usize| self.area[i] >= CHANNEL_AREA;
        // Each mask's basins: the outlet of each channel cell it holds (u32::MAX elsewhere),
        // numbered densely, and the outlet's height.
        let basins: Vec<(Vec<u32>, Vec<f64>)> = masks
            .iter()
            .map(|mask| {
                let inside = |i: usize| mask.is_none_or(|m| m[i]);
                let mut basin = vec![u32::MAX; n];
                let mut base = Vec::new();
                for &i in &self.order {
                    let (i, r) = (i as usize, self.receiver[i as usize] as usize);
                    if !inside(i) || !channel(i) {
                        continue;
                    }
                    basin[i] = if r == i || basin[r] == u32::MAX {
                        base.push(self.filled[i]);
                        (base.len() - 1) as u32
                    } else {
                        basin[r]
                    };
                }
                (basin, base)
            })
            .collect();
        let mut step_chi = vec![0.0f64; n];
        let mut chi = vec![0.0f64; n];
        let mut best: Vec<Option<(f64, f64)>> = vec![None; masks.len()];
        for step in 1..=20 {
            let theta = f64::from(step) * 0.05;
            for (i, d) in step_chi.iter_mut().enumerate() {
                let r = self.receiver[i] as usize;
                *d = if channel(i) && r != i {
                    (A0 / self.area[i]).powf(theta) * self.cell * distance(i, r, self.w)
                } else {
                    0.0
                };
            }
            for ((basin, base), best) in basins.iter().zip(&mut best) {
                let mut sums = vec![LineSums::default(); base.len()];
                for &i in &self.order {
                    let (i, r) = (i as usize, self.receiver[i as usize] as usize);
                    let b = basin[i];
                    if b == u32::MAX {
                        continue;
                    }
                    // An outlet's χ is 0; a cell upstream adds its own step to its receiver's.
                    chi[i] = if r == i || basin[r] != b {
                        0.0
                    } else {
                        chi[r] + step_chi[i]
                    };
                    sums[b as usize].add(chi[i], self.filled[i] - base[b as usize]);
                }
                let (mut residual, mut total) = (0.0, 0.0);
                for s in sums.iter().filter(|s| s.points >= MIN_CHI_BASIN_CELLS) {
                    if let Some((res, tot)) = s.residual_and_total() {
                        residual += res;
                        total += tot;
                    }
                }
                if total > 0.0 {
                    let r2 = (1.0 - residual / total).clamp(0.0, 1.0);
                    if best.is_none_or(|(_, b)| r2 > b) {
                        *best = Some((theta, r2));
                    }
                }
            }
        }
        best
    }
}

/// Channel cells a basin needs before χ's fit counts it (at 32 m, a few kilometres of
/// channel: a trunk with tributaries, whose collinearity is what tells the concavity).
pub const MIN_CHI_BASIN_CELLS: usize = 50;

/// Running sums of `(x, y)` points for a least-squares line.
#[derive(Debug, Clone, Copy, Default)]
struct LineSums {
    /// Points added.
    points: usize,
    /// Their summed weight.
    n: f64,
    sx: f64,
    sy: f64,
    sxx: f64,
    sxy: f64,
    syy: f64,
}

impl LineSums {
    fn add(&mut self, x: f64, y: f64) {
        self.add_weighted(x, y, 1.0);
    }

    fn add_weighted(&mut self, x: f64, y: f64, weight: f64) {
        self.points += 1;
        self.n += weight;
        self.sx += weight * x;
        self.sy += weight * y;
        self.sxx += weight * x * x;
        self.sxy += weight * x * y;
        self.syy += weight * y * y;
    }

    /// `(variance of x, variance of y, covariance)`, each times the points' summed weight.
    fn moments(&self) -> (f64, f64, f64) {
        let n = self.n;
        (
            self.sxx - self.sx * self.sx / n,
            self.syy - self.sy * self.sy / n,
            self.sxy - self.sx * self.sy / n,
        )
    }

    /// [`Self::moments`] where a line can be fitted: three points or more, and spread in `x`.
    fn fittable_moments(&self) -> Option<(f64, f64, f64)> {
        let (vx, vy, cxy) = self.moments();
        (self.points >= 3 && vx > 0.0 && vx.is_finite()).then_some((vx, vy, cxy))
    }

    /// The best line's summed squared residual and the summed squared deviation of `y` from
    /// its mean; `None` for fewer than three points or no spread in `x`.
    fn residual_and_total(&self) -> Option<(f64, f64)> {
        let (vx, vy, cxy) = self.fittable_moments()?;
        Some(((vy - cxy * cxy / vx).max(0.0), vy.max(0.0)))
    }

    fn fit(&self) -> Option<Fit> {
        let (vx, vy, cxy) = self.fittable_moments()?;
        let slope = cxy / vx;
        let r2 = if vy > 0.0 {
            (cxy * cxy) / (vx * vy)
        } else {
            1.0
        };
        Some(Fit {
            slope,
            intercept: (self.sy - slope * self.sx) / self.n,
            r2: r2.clamp(0.0, 1.0),
            points: self.points,
        })
    }
}

/// Channel cells in a bin of area before its median counts.
const MIN_BIN_CELLS: usize = 5;

/// The line through the medians of `(log A, log S)` points binned by a tenth of a decade of
/// `log A`, bins of fewer than [`MIN_BIN_CELLS`] left out, each median weighted by its bin's
/// cells (a median's variance goes as one over its count: the few cells of the largest areas
/// are one or two trunk streams, not many independent channels, and must not pull the line as
/// hard as the thousands near the channel threshold); `points` is the cells fitted.
fn binned_fit(mut points: Vec<(f64, f64)>) -> Option<Fit> {
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut sums = LineSums::default();
    let mut used = 0;
    let mut start = 0;
    while start < points.len() {
        let bin = (points[start].0 * 10.0).floor();
        let end = start + points[start..].partition_point(|p| (p.0 * 10.0).floor() == bin);
        let cells = end - start;
        if cells >= MIN_BIN_CELLS {
            let mut slopes: Vec<f64> = points[start..end].iter().map(|p| p.1).collect();
            let median = *slopes.select_nth_unstable_by(cells / 2, f64::total_cmp).1;
            sums.add_weighted((bin + 0.5) / 10.0, median, cells as f64);
            used += cells;
        }
        start = end;
    }
    sums.fit().map(|f| Fit { points: used, ..f })
}

fn outlet(height: f32, sea_level: Option<f32>) -> bool {
    sea_level.is_some_and(|sea| height <= sea)
}

/// Length of a step of `(dc, dr)` cells, in cells.
fn step(dc: isize, dr: isize) -> f64 {
    if dc != 0 && dr != 0 {
        std::f64::consts::SQRT_2
    } else {
        1.0
    }
}

/// Distance between neighbouring cells `a` and `b` of a row-major field `w` wide, in cells.
fn distance(a: usize, b: usize, w: usize) -> f64 {
    if a % w != b % w && a / w != b / w {
        std::f64::consts::SQRT_2
    } else {
        1.0
    }
}

/// A cell waiting in the flood, lowest first, then lowest index.
#[derive(PartialEq)]
struct Waiting(f64, usize);

impl Eq for Waiting {}

impl Ord for Waiting {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

impl PartialOrd for Waiting {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

/// The heights with every closed basin filled to its spill point, each filled cell
/// [`FILL_EPSILON`] above the one the flood reached it from (Barnes et al. 2014), and the
/// cells in the order the flood took them: lowest filled height first (every cell is taken
/// at a height no lower than the one before it), so every cell comes after any strictly lower
/// one.
fn flood(heights: &[f32], w: usize, h: usize, sea_level: Option<f32>) -> (Vec<f64>, Vec<u32>) {
    let mut filled: Vec<f64> = heights.iter().map(|&z| f64::from(z)).collect();
    let mut done = vec![false; w * h];
    let mut order = Vec::with_capacity(w * h);
    let mut queue = BinaryHeap::new();
    for i in 0..w * h {
        let (c, r) = (i % w, i / w);
        if c == 0 || r == 0 || c == w - 1 || r == h - 1 || outlet(heights[i], sea_level) {
            done[i] = true;
            queue.push(Waiting(filled[i], i));
        }
    }
    while let Some(Waiting(z, i)) = queue.pop() {
        order.push(i as u32);
        for j in neighbours_within(i, w, h) {
            if !done[j] {
                done[j] = true;
                filled[j] = filled[j].max(z + FILL_EPSILON);
                queue.push(Waiting(filled[j], j));
            }
        }
    }
    (filled, order)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fit_recovers_a_line() {
        let fit = Fit::of((0..10).map(|i| (f64::from(i), 3.0 - 0.5 * f64::from(i)))).unwrap();
        assert!((fit.slope + 0.5).abs() < 1e-12 && (fit.intercept - 3.0).abs() < 1e-12);
        assert!((fit.r2 - 1.0).abs() < 1e-12);
        assert!(Fit::of([(1.0, 1.0), (1.0, 2.0), (1.0, 3.0)]).is_none());
    }

    #[test]
    fn a_basin_drains_over_its_rim() {
        // A bowl 5 cells wide inside a plane tilted east: its floor drains out, every cell
        // reaches an outlet, and the area adds up to the field's.
        let (w, h) = (9, 9);
        let heights: Vec<f32> = (0..w * h)
            .map(|i| {
                let (c, r) = ((i % w) as f32, (i / w) as f32);
                let bowl = if (2.0..=6.0).contains(&c) && (2.0..=6.0).contains(&r) {
                    -5.0
                } else {
                    0.0
                };
                10.0 - c + bowl
            })
            .collect();
        let d = Drainage::route(&heights, w, h, 10.0, None);
        let outlets_area: f64 = (0..w * h)
            .filter(|&i| d.receivers()[i] as usize == i)
            .map(|i| d.area()[i])
            .sum();
        assert!((outlets_area - (w * h) as f64 * 100.0).abs() < 1e-6);
        for i in 0..w * h {
            let mut at = i;
            for _ in 0..w * h {
                at = d.receivers()[at] as usize;
            }
            assert_eq!(d.receivers()[at] as usize, at, "cell {i} reaches an outlet");
        }
    }
}
