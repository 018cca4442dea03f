//! One droplet at a time on a patch of the height field (Beyer 2015, with the two published
//! traps fixed: downhill speeds a droplet up, and the square root's argument is clamped).

use crate::config::ErosionConfig;
use crate::seed::SplitMix64;
use crate::simd::Kernel;

#[cfg(target_arch = "x86_64")]
mod lockstep;

/// The erosion brush: cells within `radius` of a node, weighted by `radius - distance` and
/// normalised to sum to 1. Stored as one contiguous span per row so that eroding is a few short
/// slice loops the compiler vectorises. Shared by every node away from the patch edge; nodes
/// near the edge clip it and renormalise.
#[derive(Debug, Clone)]
pub(crate) struct Brush {
    radius: i32,
    /// Per row `dz`: the first `dx` and the weights from there on.
    rows: Vec<(i32, i32, Vec<f32>)>,
    /// The same rows padded with zero weights to whole groups of [`LANES`], so that each is a
    /// few full vector operations; a zero weight changes no height and adds nothing to a lane's
    /// sum, so both forms give the same bits (`h + 0` and `h - 0` are `h` to the bit but for a
    /// height of -0, which [`run_droplets`] clears first). One entry a group, in the rows' order:
    /// its `dz`, its first `dx` and its weights, so a brush is one flat loop.
    groups: Vec<Group>,
    /// The largest `dx` a padded row reaches.
    padded_right: i32,
    /// The patch width the groups' offsets are laid out for ([`Brush::laid_out`]; 0: none).
    width: usize,
}

/// Eight cells of a padded brush row: their weights (aligned for one vector load) and where
/// the first lies from the brush's node, as `(dz, dx)` and as an offset in cells on a patch
/// [`Brush::width`] wide.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(32))]
struct Group {
    weights: [f32; LANES],
    offset: isize,
    dz: i32,
    dx: i32,
}

/// Running sums a brush keeps (see [`Patch::through_brush`]).
const LANES: usize = 8;

impl Brush {
    pub(crate) fn new(radius: u32) -> Self {
        let r = radius as i32;
        let mut rows: Vec<(i32, i32, Vec<f64>)> = Vec::new();
        let mut sum = 0.0f64;
        for dz in -r..=r {
            let mut first = None;
            let mut weights = Vec::new();
            for dx in -r..=r {
                let d = f64::from(dx * dx + dz * dz).sqrt();
                if d < f64::from(r) {
                    first.get_or_insert(dx);
                    weights.push(f64::from(r) - d);
                    sum += f64::from(r) - d;
                }
            }
            if let Some(dx0) = first {
                rows.push((dz, dx0, weights));
            }
        }
        let rows = rows
            .into_iter()
            .map(|(dz, dx0, w)| (dz, dx0, w.iter().map(|v| (v / sum) as f32).collect()))
            .collect::<Vec<(i32, i32, Vec<f32>)>>();
        let padded: Vec<(i32, i32, Vec<f32>)> = rows
            .iter()
            .map(|(dz, dx0, w)| {
                let mut w = w.clone();
                w.resize(w.len().next_multiple_of(LANES), 0.0);
                (*dz, *dx0, w)
            })
            .collect();
        let padded_right = padded
            .iter()
            .map(|(_, dx0, w)| dx0 + w.len() as i32 - 1)
            .max()
            .unwrap_or(0);
        let groups = padded
            .iter()
            .flat_map(|(dz, dx0, w)| {
                w.chunks_exact(LANES).enumerate().map(move |(g, ws)| {
                    let mut weights = [0.0; LANES];
                    weights.copy_from_slice(ws);
                    Group {
                        weights,
                        offset: 0,
                        dz: *dz,
                        dx: dx0 + (g * LANES) as i32,
                    }
                })
            })
            .collect();
        Self {
            radius: r,
            rows,
            groups,
            padded_right,
            width: 0,
        }
    }

    /// The brush with its groups' offsets laid out for a patch `width` cells wide, so that
    /// the padded rows take no arithmetic per group.
    pub(crate) fn laid_out(&self, width: usize) -> Self {
        let mut brush = self.clone();
        for g in &mut brush.groups {
            g.offset = g.dz as isize * width as isize + g.dx as isize;
        }
        brush.width = width;
        brush
    }

    /// How far the cells whose heights the brush may change lie from its node: rows above and
    /// below, columns to the left, and columns to the right. The padded rows' zero weights
    /// reach further, but write those cells back to the bit: the heights droplets run on hold
    /// no -0 ([`run_droplets`]).
    pub(crate) fn reach(&self) -> (i32, i32, i32) {
        let rows = self
            .rows
            .iter()
            .map(|(dz, _, _)| dz.abs())
            .max()
            .unwrap_or(0);
        let left = self.rows.iter().map(|(_, dx0, _)| -dx0).max().unwrap_or(0);
        let right = self
            .rows
            .iter()
            .map(|(_, dx0, w)| dx0 + w.len() as i32 - 1)
            .max()
            .unwrap_or(0);
        (rows, left, right)
    }
}

/// Droplet parameters in f32, converted once from the config.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Params {
    inertia: f32,
    capacity: f32,
    min_slope: f32,
    erode_speed: f32,
    deposit_speed: f32,
    evaporation: f32,
    gravity: f32,
    max_lifetime: u32,
    initial_speed: f32,
    /// Metres of one height unit of the droplet physics, and its inverse.
    unit: f32,
    inv_unit: f32,
    /// Sea level in metres (-inf without a sea): a droplet reaching it lays its sediment there.
    sea: f32,
}

impl Params {
    pub(crate) fn new(c: &ErosionConfig, sea_level: Option<f64>) -> Self {
        Self {
            inertia: c.inertia as f32,
            capacity: c.capacity as f32,
            min_slope: c.min_slope as f32,
            erode_speed: c.erode_speed as f32,
            deposit_speed: c.deposit_speed as f32,
            evaporation: c.evaporation as f32,
            gravity: c.gravity as f32,
            max_lifetime: c.max_lifetime,
            initial_speed: c.initial_speed as f32,
            unit: c.height_unit as f32,
            inv_unit: (1.0 / c.height_unit) as f32,
            sea: sea_level.map_or(f32::NEG_INFINITY, |s| s as f32),
        }
    }
}

/// A window of the field that droplets of one tile may touch, with its own masks.
#[derive(Debug)]
pub(crate) struct Patch {
    /// Column and row of the window's first cell in the whole field.
    pub origin: (usize, usize),
    pub width: usize,
    pub height: usize,
    pub heights: Vec<f32>,
    pub hardness: Vec<f32>,
    pub flow: Vec<u32>,
    /// Metres of sediment carried off the field's edge, or still suspended in droplets that
    /// died where it could not settle without rising above the ground around.
    pub lost: f64,
}

impl Patch {
    #[inline]
    fn index(&self, c: usize, r: usize) -> usize {
        r * self.width + c
    }

    /// Bilinear height and gradient (metres per cell) at node `(c, r)` plus offset `(u, v)`.
    #[inline(always)]
    fn height_gradient(&self, c: usize, r: usize, u: f32, v: f32) -> (f32, f32, f32) {
        let i = self.index(c, r);
        let (nw, ne) = (self.heights[i], self.heights[i + 1]);
        let (sw, se) = (
            self.heights[i + self.width],
            self.heights[i + self.width + 1],
        );
        let gx = (ne - nw) * (1.0 - v) + (se - sw) * v;
        let gz = (sw - nw) * (1.0 - u) + (se - ne) * u;
        // Nested lerps: exact on level ground, so a flat map stays flat to the bit.
        let north = nw + (ne - nw) * u;
        let south = sw + (se - sw) * u;
        (north + (south - north) * v, gx, gz)
    }

    /// Removes up to `amount` metres through the brush around node `(c, r)`, lowering no cell
    /// below `floor` (where the droplet goes next): a droplet cannot dig a hole deeper than the
    /// ground it runs on to, so heights stay within the field's range. Returns what was
    /// removed (the droplet's new sediment).
    #[inline(always)]
    fn erode<const WIDE: bool>(
        &mut self,
        brush: &Brush,
        c: usize,
        r: usize,
        amount: f32,
        floor: f32,
    ) -> f32 {
        self.through_brush::<WIDE>(brush, c, r, amount, -1.0, floor)
    }

    /// Lays up to `amount` metres through the brush around node `(c, r)`, raising no cell
    /// above `level` (the droplet's surface): spread like erosion, so deposits are smooth
    /// sheets that fill hollows rather than bumps at four corners. Returns what was laid.
    #[inline(always)]
    fn deposit_spread<const WIDE: bool>(
        &mut self,
        brush: &Brush,
        c: usize,
        r: usize,
        amount: f32,
        level: f32,
    ) -> f32 {
        self.through_brush::<WIDE>(brush, c, r, amount, 1.0, level)
    }

    /// Changes each cell of the brush around node `(c, r)` by [`brush_change`] of its height
    /// and its `share` of `amount` (renormalised over the cells on the patch near its edge),
    /// with `sign` and `reference` -1 and the floor to erode, 1 and the level to deposit;
    /// returns the total change's size. `WIDE` takes the padded rows in AVX2 where they fit:
    /// only from [`run_droplets`]' AVX2 body.
    #[inline(always)]
    fn through_brush<const WIDE: bool>(
        &mut self,
        brush: &Brush,
        c: usize,
        r: usize,
        amount: f32,
        sign: f32,
        reference: f32,
    ) -> f32 {
        // Never against the sign: a droplet whose sediment rounded a hair below zero once asked
        // to lay a negative amount, which dug through the brush with no floor, and what it
        // "laid" (the size of the change) drove its sediment further below zero each step, so
        // the hole doubled in depth a step (tens of metres below the field's lowest ground).
        let amount = amount.max(0.0);
        let change = |h: f32, share: f32| brush_change(h, share, sign, reference);
        let (ci, ri) = (c as i32, r as i32);
        let inside = ci >= brush.radius
            && ri >= brush.radius
            && ci + brush.radius < self.width as i32
            && ri + brush.radius < self.height as i32;
        let mut moved = 0.0f32;
        // (A brush not laid out for this patch, which only tests make, takes the plain rows.)
        if WIDE
            && inside
            && ci + brush.padded_right < self.width as i32
            && brush.width == self.width
        {
            #[cfg(target_arch = "x86_64")]
            {
                // SAFETY: `WIDE` is only set in `run_droplets_avx2` and the lockstep droplets,
                // which run only where the CPU reports AVX2; the brush is laid out for the patch.
                moved = unsafe { self.padded_avx2(brush, ci, ri, amount, sign, reference) };
            }
            #[cfg(not(target_arch = "x86_64"))]
            unreachable!("the wide path is x86-64's");
        } else if inside {
            // Eight running sums, one per lane (one chain of additions through the brush bound
            // a step's speed): the portable kernel's rows, and the wide kernel's where a padded
            // row would run past the patch's last column.
            let mut lanes = [0.0f32; LANES];
            for (dz, dx0, weights) in &brush.rows {
                let start = ((ri + dz) as usize) * self.width + (ci + dx0) as usize;
                let heights = &mut self.heights[start..start + weights.len()];
                for (hs, ws) in heights.chunks_mut(LANES).zip(weights.chunks(LANES)) {
                    for ((h, &w), lane) in hs.iter_mut().zip(ws).zip(lanes.iter_mut()) {
                        let d = change(*h, amount * w);
                        *h += d;
                        *lane += d.abs();
                    }
                }
            }
            moved = lanes.iter().sum();
        } else {
            // Near the patch's edge: each row clipped to the patch, its weights renormalised
            // over the cells kept (summed in the rows' order, as the cells are changed).
            let (width, height) = (self.width as i32, self.height as i32);
            let clipped = brush.rows.iter().filter_map(|(dz, dx0, weights)| {
                let z = ri + dz;
                let first = ci + dx0;
                let skip = (-first).max(0);
                let end = (first + weights.len() as i32).min(width);
                ((0..height).contains(&z) && first + skip < end).then(|| {
                    let start = (z * width + first + skip) as usize;
                    let ws = &weights[skip as usize..(end - first) as usize];
                    (start, ws)
                })
            });
            let kept: f32 = clipped
                .clone()
                .fold(0.0, |kept, (_, ws)| ws.iter().fold(kept, |k, &w| k + w));
            for (start, ws) in clipped {
                let heights = &mut self.heights[start..start + ws.len()];
                for (h, &w) in heights.iter_mut().zip(ws) {
                    let d = change(*h, amount * (w / kept));
                    *h += d;
                    moved += d.abs();
                }
            }
        }
        moved
    }
}

/// What the brush does to a cell of height `h` given `share` metres: `sign` -1 lowers it by up
/// to `share` but not below `reference` (the floor), `sign` 1 raises it by up to `share` but not
/// above `reference` (the level). Plain comparisons (heights are never NaN), cheaper than `min`
/// and `max`, which also handle NaN, and the very operations of [`Patch::padded_avx2`]'s lanes.
#[inline(always)]
fn brush_change(h: f32, share: f32, sign: f32, reference: f32) -> f32 {
    let room = sign * (reference - h);
    let room = if room > 0.0 { room } else { 0.0 };
    sign * (if share < room { share } else { room })
}

impl Patch {
    /// The padded brush rows around `(ci, ri)` in AVX2, eight cells an operation:
    /// [`brush_change`] with its sign worked in (each step below is exact: a product with 1 or
    /// -1 is a sign flip, `a - b` is `-(b - a)` and `a + -b` is `a - b` to the bit, and `vmaxps`
    /// and `vminps` are its plain comparisons, no fused multiply-add), each cell's size added
    /// to lane `k % 8` as in the plain rows, so both paths give the same bits.
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[inline]
    unsafe fn padded_avx2(
        &mut self,
        brush: &Brush,
        ci: i32,
        ri: i32,
        amount: f32,
        sign: f32,
        reference: f32,
    ) -> f32 {
        use std::arch::x86_64::*;
        // SAFETY: the caller's.
        let lanes = unsafe { self.padded_lanes_avx2(brush, ci, ri, amount, sign, reference) };
        let mut sums = [0.0f32; LANES];
        // SAFETY: eight f32.
        unsafe { _mm256_storeu_ps(sums.as_mut_ptr(), lanes) };
        sums.iter().sum()
    }

    /// [`Self::padded_avx2`]'s eight running sums, before they are added up in lane order.
    ///
    /// # Safety
    /// As [`Self::padded_avx2`]'s.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[inline]
    unsafe fn padded_lanes_avx2(
        &mut self,
        brush: &Brush,
        ci: i32,
        ri: i32,
        amount: f32,
        sign: f32,
        reference: f32,
    ) -> std::arch::x86_64::__m256 {
        use std::arch::x86_64::*;
        debug_assert!(sign == 1.0 || sign == -1.0, "a brush's sign is 1 or -1");
        debug_assert_eq!(brush.width, self.width, "a brush laid out for the patch");
        let amount = _mm256_set1_ps(amount);
        let reference = _mm256_set1_ps(reference);
        let zero = _mm256_setzero_ps();
        let mut lanes = zero;
        let node = self
            .heights
            .as_mut_ptr()
            .wrapping_offset(ri as isize * self.width as isize + ci as isize);
        // One loop for each sign, so a cell takes no sign flips or multiplications: eroding
        // lowers by up to the height above the floor (`h - reference` is `-(reference - h)`
        // to the bit, and `h - size` is `h + -size`), depositing raises by up to the room
        // below the level. The change's size is `size` itself: it is never below zero, and
        // where it is -0 (a share of -0) adding it to a lane that is +0 or above changes
        // nothing.
        let eroding = sign < 0.0;
        for group in &brush.groups {
            // SAFETY: the caller checked that every padded row around the node lies on the
            // patch, so each group's eight cells do (the offsets are this patch width's);
            // `weights` is eight aligned f32.
            unsafe {
                let cells = node.offset(group.offset);
                let h = _mm256_loadu_ps(cells);
                let share = _mm256_mul_ps(amount, _mm256_load_ps(group.weights.as_ptr()));
                if eroding {
                    let size =
                        _mm256_min_ps(share, _mm256_max_ps(_mm256_sub_ps(h, reference), zero));
                    _mm256_storeu_ps(cells, _mm256_sub_ps(h, size));
                    lanes = _mm256_add_ps(lanes, size);
                } else {
                    let size =
                        _mm256_min_ps(share, _mm256_max_ps(_mm256_sub_ps(reference, h), zero));
                    _mm256_storeu_ps(cells, _mm256_add_ps(h, size));
                    lanes = _mm256_add_ps(lanes, size);
                }
            }
        }
        lanes
    }
}

/// Where the whole field ends, in the patch's coordinates: droplets past it leave the map.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bounds {
    pub max_x: f32,
    pub max_z: f32,
}

/// The cell holding a position on the field. Positions are checked to lie in
/// `[0, max_x) x [0, max_z)` before they are stored, so truncation is the floor, and the fast
/// conversion skips the saturating float-to-int fix-ups (which showed in profiles).
#[inline(always)]
fn cell_of(x: f32, z: f32) -> (usize, usize) {
    debug_assert!(x >= 0.0 && z >= 0.0 && x.is_finite() && z.is_finite());
    // SAFETY: x and z are finite, not negative and below the field's size (see above), so they
    // fit a u32.
    unsafe {
        (
            x.to_int_unchecked::<u32>() as usize,
            z.to_int_unchecked::<u32>() as usize,
        )
    }
}

/// One droplet in flight.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Droplet {
    x: f32,
    z: f32,
    dx: f32,
    dz: f32,
    speed: f32,
    water: f32,
    sediment: f32,
    steps: u32,
}

impl Droplet {
    /// A droplet at `(x, z)` (patch coordinates, inside the field) with `water`.
    pub(crate) fn new(p: &Params, (x, z): (f32, f32), water: f32) -> Self {
        Self {
            x,
            z,
            dx: 0.0,
            dz: 0.0,
            speed: p.initial_speed,
            water,
            sediment: 0.0,
            steps: 0,
        }
    }

    /// Advances one step; returns false once the droplet is gone (off the field, or out of
    /// life, when what it carries settles where it stopped).
    #[inline(always)]
    pub(crate) fn step<const WIDE: bool>(
        &mut self,
        patch: &mut Patch,
        p: &Params,
        brush: &Brush,
        bounds: Bounds,
        rng: &mut SplitMix64,
    ) -> bool {
        if self.steps == p.max_lifetime {
            // What it carries settles where it stopped, filling the hollow up to its surface;
            // sediment that would stand above the ground around stays suspended (counted lost).
            let (c, r) = cell_of(self.x, self.z);
            let (u, v) = (self.x - c as f32, self.z - r as f32);
            let (h, _, _) = patch.height_gradient(c, r, u, v);
            let laid = patch.deposit_spread::<WIDE>(brush, c, r, self.sediment, h);
            patch.lost += f64::from(self.sediment - laid);
            return false;
        }
        self.steps += 1;
        let (c, r) = cell_of(self.x, self.z);
        let (u, v) = (self.x - c as f32, self.z - r as f32);
        let (h, gx, gz) = patch.height_gradient(c, r, u, v);
        let mut dx = self.dx * p.inertia - gx * (1.0 - p.inertia);
        let mut dz = self.dz * p.inertia - gz * (1.0 - p.inertia);
        let len = (dx * dx + dz * dz).sqrt();
        if len > 1e-20 {
            dx /= len;
            dz /= len;
        } else {
            // Flat ground and no momentum: Beyer picks a random direction.
            let angle = rng.next_f64() * std::f64::consts::TAU;
            dx = angle.cos() as f32;
            dz = angle.sin() as f32;
        }
        (self.dx, self.dz) = (dx, dz);
        let i = patch.index(c, r);
        patch.flow[i] += 1;
        self.x += dx;
        self.z += dz;
        let (x, z) = (self.x, self.z);
        if !(x >= 0.0 && z >= 0.0 && x < bounds.max_x && z < bounds.max_z) {
            patch.lost += f64::from(self.sediment);
            return false;
        }
        let (nc, nr) = cell_of(x, z);
        let (new_h, _, _) = patch.height_gradient(nc, nr, x - nc as f32, z - nr as f32);
        if new_h <= p.sea {
            // The sea is base level: the sediment settles where the droplet reaches it, up to
            // the sea's surface, and the water joins the sea.
            let laid = patch.deposit_spread::<WIDE>(brush, c, r, self.sediment, p.sea.min(h));
            patch.lost += f64::from(self.sediment - laid);
            return false;
        }
        let dh = new_h - h;
        // The drop of this step in height units: the published algorithm's slope term.
        let slope = -dh * p.inv_unit;
        let least = greater(slope, p.min_slope);
        let capacity = least * self.speed * self.water * p.capacity * p.unit;
        if self.sediment > capacity || dh > 0.0 {
            let amount = if dh > 0.0 {
                less(dh, self.sediment)
            } else {
                (self.sediment - capacity) * p.deposit_speed
            };
            // Uphill, fill the hollow behind up to the ground ahead; otherwise up to here.
            let level = if dh > 0.0 { new_h } else { h };
            self.sediment -= patch.deposit_spread::<WIDE>(brush, c, r, amount, level);
        } else {
            let amount = less(
                (capacity - self.sediment) * p.erode_speed * patch.hardness[i],
                -dh,
            );
            self.sediment += patch.erode::<WIDE>(brush, c, r, amount, new_h);
        }
        // Downhill (slope > 0) speeds the droplet up; the clamp keeps the root real uphill.
        self.speed = greater(self.speed * self.speed + slope * p.gravity, 0.0).sqrt();
        self.water *= 1.0 - p.evaporation;
        true
    }
}

/// `a` if it is less than `b`, else `b`: a plain comparison, which `f32::min` is not (it also
/// handles NaN, which cannot occur here, at a cost, and may return either zero of `-0` and `+0`),
/// and the very operation of `vminps`, so the lanes of [`lockstep`] give the same bits.
#[inline(always)]
fn less(a: f32, b: f32) -> f32 {
    if a < b {
        a
    } else {
        b
    }
}

/// `a` if it is greater than `b`, else `b` (see [`less`]; `vmaxps`).
#[inline(always)]
fn greater(a: f32, b: f32) -> f32 {
    if a > b {
        a
    } else {
        b
    }
}

/// Droplets a tile keeps in flight at once. They step in turn, so the processor overlaps their
/// independent dependency chains; the order is fixed, so the result does not depend on threads.
pub(crate) const IN_FLIGHT: usize = 8;

/// One tile's rain: its droplets (start and water, in order) and what they run on.
pub(crate) struct Rain<'a> {
    pub patch: &'a mut Patch,
    pub params: &'a Params,
    pub brush: &'a Brush,
    pub bounds: Bounds,
    pub droplets: &'a mut dyn Iterator<Item = ((f32, f32), f32)>,
    pub rng: &'a mut SplitMix64,
}

impl Rain<'_> {
    /// The next droplet of the rain, if any is left.
    fn next_droplet(&mut self) -> Option<Droplet> {
        let p = self.params;
        self.droplets
            .next()
            .map(|(start, water)| Droplet::new(p, start, water))
    }
}

/// Runs `rain`'s droplets on its patch, [`IN_FLIGHT`] at a time: each slot steps its droplet,
/// and a slot whose droplet is gone takes the next one. With `kernel` AVX2 or better the brush
/// changes eight cells an operation; every kernel gives the same bits.
///
/// A height of -0 is made +0 first (the same value): the padded brush rows then leave every
/// cell past the plain rows as it was to the bit (`h + 0` is `h` but for -0, and no sum or
/// difference of heights without a -0 is -0), so a droplet reading such a cell after another
/// droplet's brush reads what it would have read before ([`Brush::reach`]).
pub(crate) fn run_droplets(kernel: Kernel, rain: Rain<'_>) {
    for h in rain.patch.heights.iter_mut() {
        *h += 0.0;
    }
    match kernel.supported() {
        Kernel::Scalar => run_in_turn::<false>(rain),
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `supported` keeps only a kernel the CPU reports; both have AVX2.
        Kernel::Avx2 | Kernel::Avx512 => unsafe {
            if lockstep::fits(rain.patch) {
                lockstep::run(rain)
            } else {
                run_droplets_avx2(rain)
            }
        },
        #[cfg(not(target_arch = "x86_64"))]
        _ => run_in_turn::<false>(rain),
    }
}

/// [`run_in_turn`] compiled for AVX2, with the wide brush.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn run_droplets_avx2(rain: Rain<'_>) {
    run_in_turn::<true>(rain);
}

#[inline(always)]
fn run_in_turn<const WIDE: bool>(mut rain: Rain<'_>) {
    let mut slots: [Option<Droplet>; IN_FLIGHT] = [None; IN_FLIGHT];
    for slot in &mut slots {
        *slot = rain.next_droplet();
    }
    loop {
        let mut any = false;
        for slot in &mut slots {
            if let Some(d) = slot {
                any = true;
                if !d.step::<WIDE>(rain.patch, rain.params, rain.brush, rain.bounds, rain.rng) {
                    *slot = rain.next_droplet();
                }
            }
        }
        if !any {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A patch of `n x n` cells, 1 m apart, falling `drop` metres per cell towards +z.
    fn tilted(n: usize, drop: f32) -> Patch {
        let heights = (0..n * n).map(|i| 100.0 - drop * (i / n) as f32).collect();
        Patch {
            origin: (0, 0),
            width: n,
            height: n,
            heights,
            hardness: vec![1.0; n * n],
            flow: vec![0; n * n],
            lost: 0.0,
        }
    }

    #[test]
    fn droplet_on_a_tilted_plane_runs_downhill_and_picks_up_sediment() {
        let config = ErosionConfig::default();
        let p = Params::new(&config, None);
        let brush = Brush::new(config.radius);
        let mut patch = tilted(64, 0.5);
        let bounds = Bounds {
            max_x: 63.0,
            max_z: 63.0,
        };
        let mut rng = SplitMix64::new(1);
        let mut d = Droplet::new(&p, (32.3, 10.2), 1.0);
        let mut last_z = d.z;
        for step in 0..10 {
            assert!(
                d.step::<false>(&mut patch, &p, &brush, bounds, &mut rng),
                "alive at step {step}"
            );
            assert!(d.z > last_z + 0.99, "step {step}: z {} after {last_z}", d.z);
            // The brush digs around the node, so the droplet may lean towards its column.
            assert!(
                (d.x - 32.3).abs() < 0.5,
                "step {step}: drifted sideways to x {}",
                d.x
            );
            assert!(d.sediment > 0.0, "step {step}: carries sediment");
            last_z = d.z;
        }
        assert!(d.speed > p.initial_speed, "downhill speeds the droplet up");
    }

    /// The padded rows in AVX2 (whole groups of eight) and the plain rows change the same
    /// cells by the same bits, through every brush size and near the patch's right edge,
    /// where the padded rows do not fit and the plain ones take over.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn padded_and_plain_brush_rows_agree_bit_for_bit() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        let mut rng = SplitMix64::new(7);
        for radius in [1, 3, 5, 8, 16] {
            let n = 2 * radius as usize + 3;
            let width = 3 * n;
            let brush = Brush::new(radius).laid_out(width);
            let heights: Vec<f32> = (0..n * width)
                .map(|_| 50.0 * rng.next_f64() as f32)
                .collect();
            let patch = || Patch {
                origin: (0, 0),
                width,
                height: n,
                heights: heights.clone(),
                hardness: vec![1.0; width * n],
                flow: vec![0; width * n],
                lost: 0.0,
            };
            let r = radius as usize + 1;
            for c in [radius as usize + 1, width - radius as usize - 1] {
                for (amount, bound) in [(0.7f32, 20.0f32), (3.0, 45.0), (1e-3, 10.0)] {
                    let (mut a, mut b) = (patch(), patch());
                    let eroded = (
                        a.erode::<true>(&brush, c, r, amount, bound),
                        b.erode::<false>(&brush, c, r, amount, bound),
                    );
                    let laid = (
                        a.deposit_spread::<true>(&brush, c, r, amount, bound + 5.0),
                        b.deposit_spread::<false>(&brush, c, r, amount, bound + 5.0),
                    );
                    assert_eq!(eroded.0.to_bits(), eroded.1.to_bits(), "radius {radius}");
                    assert_eq!(laid.0.to_bits(), laid.1.to_bits(), "radius {radius}");
                    assert!(
                        a.heights
                            .iter()
                            .zip(&b.heights)
                            .all(|(x, y)| x.to_bits() == y.to_bits()),
                        "radius {radius}, node {c},{r}"
                    );
                    assert_ne!(a.heights, heights, "the brush changed something");
                }
            }
        }
    }

    /// Near the patch's edge the brush keeps the cells on the patch and renormalises its
    /// weights over them: the clipped rows give the bits of checking every cell on its own,
    /// at every corner and side, eroding and depositing.
    #[test]
    fn a_brush_clipped_at_the_edge_matches_cell_by_cell_clipping() {
        let mut rng = SplitMix64::new(11);
        let mut moving = 0;
        for radius in [1, 2, 5, 8] {
            let brush = Brush::new(radius);
            let (width, height) = (3 * radius as usize + 2, 2 * radius as usize + 3);
            let heights: Vec<f32> = (0..width * height)
                .map(|_| 40.0 * rng.next_f64() as f32)
                .collect();
            let on = |x: i32, z: i32| x >= 0 && z >= 0 && x < width as i32 && z < height as i32;
            let r0 = radius as i32;
            let cases = (0..height as i32)
                .flat_map(|r| (0..width as i32).map(move |c| (c, r)))
                .filter(|&(c, r)| !(on(c - r0, r - r0) && on(c + r0, r + r0)));
            for (ci, ri) in cases {
                for (amount, sign, reference) in [(2.5f32, -1.0f32, 12.0f32), (1.5, 1.0, 30.0)] {
                    let mut patch = Patch {
                        origin: (0, 0),
                        width,
                        height,
                        heights: heights.clone(),
                        hardness: vec![1.0; width * height],
                        flow: vec![0; width * height],
                        lost: 0.0,
                    };
                    let (c, r) = (ci as usize, ri as usize);
                    let moved = patch.through_brush::<false>(&brush, c, r, amount, sign, reference);
                    // Cell by cell: what the edge path did before its rows were clipped.
                    let cells = || {
                        brush.rows.iter().flat_map(|(dz, dx0, weights)| {
                            weights
                                .iter()
                                .enumerate()
                                .map(move |(k, &w)| (ci + dx0 + k as i32, ri + dz, w))
                                .filter(|&(x, z, _)| on(x, z))
                        })
                    };
                    let kept = cells().fold(0.0f32, |kept, (_, _, w)| kept + w);
                    let mut expected = heights.clone();
                    let mut total = 0.0f32;
                    for (x, z, w) in cells() {
                        let h = &mut expected[z as usize * width + x as usize];
                        let d = brush_change(*h, amount * (w / kept), sign, reference);
                        *h += d;
                        total += d.abs();
                    }
                    let case = format!("radius {radius} at {c},{r}, sign {sign}");
                    assert_eq!(moved.to_bits(), total.to_bits(), "{case}");
                    assert!(
                        patch
                            .heights
                            .iter()
                            .zip(&expected)
                            .all(|(a, b)| a.to_bits() == b.to_bits()),
                        "{case}"
                    );
                    moving += usize::from(total > 0.0);
                }
            }
        }
        assert!(moving > 100, "the brushes moved something ({moving} cases)");
    }

    #[test]
    fn brush_weights_sum_to_one() {
        for r in 1..=8 {
            let b = Brush::new(r);
            let total: f32 = b.rows.iter().flat_map(|row| row.2.iter()).sum();
            assert!((total - 1.0).abs() < 1e-5, "radius {r}: {total}");
        }
    }
}
