//! Mountain ranges raised by tectonic uplift and carved by rivers: the steady state of the
//! stream-power law on a coarse lattice (after Cordonnier et al. 2016, who evolve terrain from
//! an uplift map and fluvial erosion).
//!
//! Under `dh/dt = U - K A^m S^n` a landscape stops changing when every cell's channel slope is
//! `S = (U / (K A^m))^(1/n)`: the height of a cell is its receiver's plus the cell's distance
//! to it times that slope, so once the drainage network is known the steady state is one pass
//! up the network from the outlets, O(n) in the cells. With `n = 1` and `θ = m/n`,
//! `S = c U A^-θ`: `U` here is the relief the caller wants in metres (the biome's
//! multiplier times its uplift pattern) and `c` ([`RELIEF_SCALE`]) the constant that makes a
//! range of a few kilometres about `U` high. Below the channel area `A_c` a cell is hillslope:
//! it takes the slope of the channel head (`A = A_c`), and no slope exceeds `max_slope`.
//! A few passes of hillslope diffusion (`smoothing`) then round the ridges and hillslopes,
//! which the lattice alone leaves as sharp facets; channel cells (from `A_c`) hold still, so
//! the channels keep the concavity the law gives them.
//!
//! The network depends on the heights and the heights on the network, so the solver goes in
//! rounds: route (a Priority-Flood from the outlets, each cell draining to its steepest
//! neighbour already reached, closed basins over their spill point), the steady state over
//! that network, and again on the new heights, until no receiver changes or the rounds run
//! out. The first routing runs on the caller's uplift pattern itself. Every routing adds a
//! small seeded jitter to the surface it routes over (never to the heights), which breaks the
//! lattice's ties: without it the steady state's hillslopes drain in parallel D8 lines and
//! stand as planar facets.
//!
//! One thread, f64, a fixed order: the result depends only on the inputs.

use super::fluvial::{jacobi_diffusion, step_length, FluvialGrid, Solver};
use super::queue::NEIGHBOURS;
use crate::config::UpliftConfig;

/// Metres of relief per metre of `U` and per `m^(2θ - 1)`: with it a range a few kilometres
/// across whose uplift pattern is 1 everywhere rises about `U` metres above its outlets at
/// `θ = 0.45`: a 16 km square of `U = 500` m reached 830 m, an 8 km one 480 m (at 32 m).
/// The relief grows with the range's length `L` as about `L^0.4`, since the slope falls as the
/// area grows; [`crate::config::RELIEF_CAP`] bounds it.
pub const RELIEF_SCALE: f64 = 0.06;

/// The share of the four neighbours' summed difference a smoothing pass moves, within the
/// explicit scheme's stability limit of a quarter.
const SMOOTHING_RATE: f64 = 0.2;

/// A lattice for the solver: `w x h` cells `cell` metres apart, row-major.
#[derive(Debug, Clone, Copy)]
pub struct UpliftGrid<'a> {
    /// Columns.
    pub w: usize,
    /// Rows.
    pub h: usize,
    /// Metres between neighbouring cells.
    pub cell: f64,
    /// The relief wanted per cell, metres (0: no uplift; the cell only passes water on).
    pub uplift: &'a [f64],
    /// Heights the ranges stand on, metres: the outlets keep theirs.
    pub base: &'a [f64],
    /// Cells that are outlets (base level) besides the lattice's edge.
    pub outlet: &'a [bool],
    /// A seeded value in [-1, 1] per cell, the routing's tie-breaker.
    pub jitter: &'a [f64],
}

/// The solver's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpliftParams {
    /// `θ = m / n`, the channels' concavity (real ranges: 0.3 to 0.6, median 0.45).
    pub concavity: f64,
    /// Square metres upstream where channels begin; hillslopes above.
    pub channel_area: f64,
    /// The steepest slope allowed (rise over run).
    pub max_slope: f64,
    /// Metres the jitter moves the routing surface at most.
    pub jitter: f64,
    /// The most rounds of routing and steady state.
    pub rounds: u32,
    /// Passes of hillslope diffusion over the steady state.
    pub smoothing: u32,
}

impl UpliftParams {
    /// The settings of `[uplift]`: its slope limit as rise over run, and a jitter of a
    /// twentieth of its cell.
    #[must_use]
    pub fn new(config: &UpliftConfig) -> Self {
        Self {
            concavity: config.concavity,
            channel_area: config.channel_area,
            max_slope: config.max_slope.to_radians().tan(),
            jitter: 0.05 * config.cell,
            rounds: config.rounds,
            smoothing: config.smoothing,
        }
    }
}

/// The solver's result.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyState {
    /// Heights, metres.
    pub heights: Vec<f64>,
    /// Square metres upstream of each cell over the last network.
    pub area: Vec<f64>,
    /// The cell each cell drains to (itself at an outlet).
    pub receiver: Vec<usize>,
    /// Receivers that changed in each round after the first.
    pub changed: Vec<usize>,
}

/// The steady-state landscape of `grid` (see the module's description).
///
/// # Panics
/// If a plane's length is not `w * h`.
#[must_use]
pub fn steady_state(grid: &UpliftGrid<'_>, params: &UpliftParams) -> SteadyState {
    let n = grid.w * grid.h;
    for len in [
        grid.uplift.len(),
        grid.base.len(),
        grid.outlet.len(),
        grid.jitter.len(),
    ] {
        assert_eq!(len, n, "a plane does not match the lattice");
    }
    // Round one: a Priority-Flood over the uplift pattern as relief (with the jitter), which
    // has closed basins to drain over their spill points.
    let mut heights: Vec<f64> = (0..n).map(|i| grid.base[i] + grid.uplift[i]).collect();
    let mut network = flood(grid, params, &heights);
    let mut changed = Vec::new();
    let mut donors = Donors::new(n);
    for round in 0..params.rounds.max(1) {
        if round > 0 {
            let moved = descend(&mut network, grid, &heights);
            changed.push(moved);
            if moved == 0 {
                break;
            }
            restack(&mut network, &mut donors);
            network.accumulate(grid.cell, None);
        }
        climb(grid, params, &network, &mut heights);
    }
    // Hillslope diffusion, on hillslopes: channels keep their stream-power slopes. (The
    // solver's outlets hold the lattice's edge.)
    let fixed: Vec<bool> = (0..n)
        .map(|i| network.outlet[i] || network.area[i] >= params.channel_area)
        .collect();
    jacobi_diffusion(
        &mut heights,
        grid.w,
        &fixed,
        SMOOTHING_RATE,
        params.smoothing as usize,
    );
    SteadyState {
        heights,
        area: network.area,
        receiver: network.receiver,
        changed,
    }
}

/// A Priority-Flood over `heights` plus the jitter: the network of a surface that may hold
/// closed basins, each drained over its spill point (receivers, stack, areas, outlets).
fn flood(grid: &UpliftGrid<'_>, params: &UpliftParams, heights: &[f64]) -> Solver {
    let mut solver = Solver::new(grid.w, grid.h);
    let routing = FluvialGrid {
        w: grid.w,
        h: grid.h,
        cell: grid.cell,
        heights: heights
            .iter()
            .zip(grid.jitter)
            .map(|(&h, &j)| h + params.jitter * j)
            .collect(),
    };
    solver.route(&routing, None, Some(grid.outlet));
    solver.accumulate(grid.cell, None);
    solver
}

/// Each cell's donors, as offsets into one list (rebuilt each round in place).
struct Donors {
    start: Vec<usize>,
    fill: Vec<usize>,
    list: Vec<usize>,
}

impl Donors {
    fn new(n: usize) -> Self {
        Self {
            start: vec![0; n + 1],
            fill: vec![0; n + 1],
            list: vec![0; n],
        }
    }
}

/// Each cell but an outlet drains to its steepest lower neighbour of eight over `heights`; a
/// cell with none (ground without uplift, level with its receiver) keeps its receiver. Such
/// kept links join cells of one height and every new link falls, so the network stays free of
/// cycles. Returns how many receivers changed.
fn descend(network: &mut Solver, grid: &UpliftGrid<'_>, heights: &[f64]) -> usize {
    let (w, h) = (grid.w as isize, grid.h as isize);
    let mut moved = 0;
    for i in 0..heights.len() {
        if network.outlet[i] {
            continue;
        }
        let (c, r) = (i as isize % w, i as isize / w);
        let mut best = (0.0, network.receiver[i]);
        for (dc, dr) in NEIGHBOURS {
            let (nc, nr) = (c + dc, r + dr);
            if nc < 0 || nr < 0 || nc >= w || nr >= h {
                continue;
            }
            let j = (nr * w + nc) as usize;
            let run = if dc != 0 && dr != 0 {
                std::f64::consts::SQRT_2
            } else {
                1.0
            };
            let drop = (heights[i] - heights[j]) / run;
            if drop > best.0 {
                best = (drop, j);
            }
        }
        if best.1 != network.receiver[i] {
            network.receiver[i] = best.1;
            moved += 1;
        }
    }
    moved
}

/// The stack from the receivers: outlets first, then each cell's donors after it.
fn restack(network: &mut Solver, donors: &mut Donors) {
    let n = network.receiver.len();
    donors.start.fill(0);
    for (i, &r) in network.receiver.iter().enumerate() {
        if r != i {
            donors.start[r + 1] += 1;
        }
    }
    for k in 0..n {
        donors.start[k + 1] += donors.start[k];
    }
    donors.fill.copy_from_slice(&donors.start);
    for (i, &r) in network.receiver.iter().enumerate() {
        if r != i {
            donors.list[donors.fill[r]] = i;
            donors.fill[r] += 1;
        }
    }
    network.stack.clear();
    network
        .stack
        .extend((0..n).filter(|&i| network.receiver[i] == i));
    let mut k = 0;
    while k < network.stack.len() {
        let i = network.stack[k];
        network
            .stack
            .extend_from_slice(&donors.list[donors.start[i]..donors.start[i + 1]]);
        k += 1;
    }
    debug_assert_eq!(network.stack.len(), n, "the network has a cycle");
}

/// The steady state over the solver's network: each cell in stack order (its receiver
/// already done) at its receiver's height plus the distance times its slope.
fn climb(grid: &UpliftGrid<'_>, params: &UpliftParams, solver: &Solver, heights: &mut [f64]) {
    let theta = params.concavity;
    for &i in &solver.stack {
        let r = solver.receiver[i];
        if solver.outlet[i] || r == i {
            heights[i] = grid.base[i];
            continue;
        }
        let distance = step_length(i, r, grid.w, grid.cell);
        let area = solver.area[i].max(params.channel_area);
        let slope =
            (RELIEF_SCALE * grid.uplift[i].max(0.0) * area.powf(-theta)).min(params.max_slope);
        heights[i] = heights[r] + distance * slope;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> UpliftParams {
        UpliftParams {
            concavity: 0.45,
            channel_area: 4e3,
            max_slope: 1.0,
            jitter: 1.0,
            rounds: 6,
            smoothing: 0,
        }
    }

    fn square(n: usize, cell: f64, uplift: f64) -> SteadyState {
        square_with(n, cell, uplift, &params())
    }

    fn square_with(n: usize, cell: f64, uplift: f64, params: &UpliftParams) -> SteadyState {
        square_on(n, cell, uplift, 10.0, params)
    }

    fn square_on(
        n: usize,
        cell: f64,
        uplift: f64,
        base: f64,
        params: &UpliftParams,
    ) -> SteadyState {
        let cells = n * n;
        let jitter: Vec<f64> = (0..cells)
            .map(|i| crate::seed::unit_f64(crate::seed::mix64(i as u64)) * 2.0 - 1.0)
            .collect();
        let grid = UpliftGrid {
            w: n,
            h: n,
            cell,
            uplift: &vec![uplift; cells],
            base: &vec![base; cells],
            outlet: &vec![false; cells],
            jitter: &jitter,
        };
        steady_state(&grid, params)
    }

    #[test]
    fn channels_follow_the_stream_power_law_and_every_cell_climbs_from_its_receiver() {
        let s = square(96, 50.0, 500.0);
        for (i, &r) in s.receiver.iter().enumerate() {
            assert!(s.heights[i] >= s.heights[r], "cell {i} below its receiver");
            if r != i && s.area[i] > 1e6 {
                // slope = c U A^-θ exactly, over the step to the receiver
                let (c, rc) = (i % 96, r % 96);
                let d = if c != rc && i / 96 != r / 96 {
                    50.0 * std::f64::consts::SQRT_2
                } else {
                    50.0
                };
                let want = RELIEF_SCALE * 500.0 * s.area[i].powf(-0.45);
                let got = (s.heights[i] - s.heights[r]) / d;
                assert!((got - want).abs() < 1e-9 * want.max(1.0), "{got} vs {want}");
            }
        }
        let top = s.heights.iter().copied().fold(f64::MIN, f64::max);
        // About the relief asked for above the base (10 m).
        assert!(
            (250.0..1000.0).contains(&(top - 10.0)),
            "relief {}",
            top - 10.0
        );
    }

    #[test]
    fn relief_is_linear_in_uplift_without_jitter_and_the_network_settles() {
        let still = UpliftParams {
            jitter: 0.0,
            smoothing: 3,
            ..params()
        };
        // On a base of 0 m doubling the uplift doubles every height exactly, so every
        // comparison of the routing, ties included, comes out the same.
        let a = square_on(64, 40.0, 200.0, 0.0, &still);
        let b = square_on(64, 40.0, 400.0, 0.0, &still);
        assert_eq!(a.receiver, b.receiver);
        for (x, y) in a.heights.iter().zip(&b.heights) {
            assert!((y - 2.0 * x).abs() < 1e-9 * y.abs().max(1.0));
        }
        // Each round moves fewer receivers than the one before.
        let c = square(96, 40.0, 300.0).changed;
        assert!(c.windows(2).all(|p| p[1] <= p[0]), "{c:?}");
    }

    #[test]
    fn smoothing_rounds_the_ridges_and_keeps_the_outlets() {
        let sharp = square(48, 40.0, 300.0);
        let round = square_with(
            48,
            40.0,
            300.0,
            &UpliftParams {
                smoothing: 4,
                ..params()
            },
        );
        let top = |s: &SteadyState| s.heights.iter().copied().fold(f64::MIN, f64::max);
        assert!(top(&round) < top(&sharp));
        for i in 0..48 {
            assert_eq!(round.heights[i], 10.0, "an edge cell moved");
        }
    }

    #[test]
    fn no_uplift_leaves_the_base() {
        let s = square(32, 40.0, 0.0);
        assert!(s.heights.iter().all(|&h| h == 10.0));
    }
}
