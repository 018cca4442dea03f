//! The droplets in flight stepped in lockstep, one in each lane of AVX2.
//!
//! Stepped in turn, a droplet's step is one long chain of dependent scalar operations (the
//! cell's heights, the gradient, a square root and a division, the next cell's heights, the
//! capacity) before its brush: about 80 ns and 750 instructions a step on the build machine.
//! Here each round works out every droplet's step at once in the lanes (the heights loaded,
//! the same `f32` operations in the same order as [`Droplet::step`], so every lane has the
//! scalar step's bits), and then, in slot order, puts each droplet's sediment through its
//! brush.
//!
//! The order of the scalar steps is kept: a droplet's step reads the heights around two cells,
//! which a brush of an earlier slot in the same round may have changed. Such a droplet, and
//! any whose step is not a plain erode, deposit or last step (one leaving the field or
//! reaching the sea, or one on flat ground that draws a random direction), takes the scalar
//! step instead, at its place in the order, so every slot sees the field and the random
//! numbers it sees stepped in turn.

use std::arch::x86_64::*;

use super::{Bounds, Droplet, Params, Patch, Rain, IN_FLIGHT};

/// Eight `f32`, one a lane, aligned for vector loads and stores.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(32))]
struct F8([f32; IN_FLIGHT]);

/// Eight `i32`, one a lane.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(32))]
struct I8([i32; IN_FLIGHT]);

/// The droplets in flight, a field a lane each; a lane with no droplet stands at `(0, 0)`.
#[derive(Debug, Clone, Copy, Default)]
struct Flight {
    x: F8,
    z: F8,
    dx: F8,
    dz: F8,
    speed: F8,
    water: F8,
    sediment: F8,
    steps: I8,
}

impl Flight {
    fn droplet(&self, k: usize) -> Droplet {
        Droplet {
            x: self.x.0[k],
            z: self.z.0[k],
            dx: self.dx.0[k],
            dz: self.dz.0[k],
            speed: self.speed.0[k],
            water: self.water.0[k],
            sediment: self.sediment.0[k],
            steps: self.steps.0[k] as u32,
        }
    }

    fn set(&mut self, k: usize, d: Option<Droplet>) {
        let d = d.unwrap_or(Droplet {
            x: 0.0,
            z: 0.0,
            dx: 0.0,
            dz: 0.0,
            speed: 0.0,
            water: 0.0,
            sediment: 0.0,
            steps: 0,
        });
        self.x.0[k] = d.x;
        self.z.0[k] = d.z;
        self.dx.0[k] = d.dx;
        self.dz.0[k] = d.dz;
        self.speed.0[k] = d.speed;
        self.water.0[k] = d.water;
        self.sediment.0[k] = d.sediment;
        self.steps.0[k] = d.steps as i32;
    }
}

/// One round's steps as worked out in the lanes, before any brush.
#[derive(Debug, Clone, Copy, Default)]
struct Plan {
    /// The cell each droplet starts the step in.
    cell: (I8, I8),
    /// The start cell's index in the patch.
    index: I8,
    /// What goes through the brush: the amount and the floor (eroding) or level (depositing).
    amount: F8,
    reference: F8,
    /// 1 where the droplet deposits, -1 where it erodes ([`Patch::through_brush`]'s sign).
    sign: F8,
    /// Lanes whose brush takes the padded rows (bit `k`: all on the patch).
    wide: u32,
    /// Lanes that take the scalar step (bit `k`: those whose heights an earlier lane's brush
    /// of the round may change, and those whose step is not a plain erode or deposit), and
    /// lanes whose droplet ends with this step
    /// (out of life: what it carries settles where it stopped, up to its surface).
    scalar: u32,
    last: u32,
}

/// What the plan needs of the brush on a patch.
struct Shape {
    /// The rows above and below a brush's node and the columns left and right of it whose
    /// heights it may change ([`super::Brush::reach`]; its padded rows write further, but
    /// leave those cells' bits as they were).
    reach: (i32, i32, i32),
    /// The nodes whose padded rows lie on the patch, `[lo, hi.0) x [lo, hi.1)`, where the
    /// brush is laid out for the patch ([`super::Brush::laid_out`]); else none.
    wide: Option<(i32, (i32, i32))>,
}

impl Shape {
    fn new(brush: &super::Brush, patch: &Patch) -> Self {
        let (w, h) = (patch.width as i32, patch.height as i32);
        let r = brush.radius;
        Self {
            reach: brush.reach(),
            wide: (brush.width == patch.width)
                .then_some((r, (w - r.max(brush.padded_right), h - r))),
        }
    }
}

/// Whether a patch's cells can be indexed with `i32` in the lanes, and its hardness read where
/// its heights are.
pub(super) fn fits(patch: &Patch) -> bool {
    patch.heights.len() < i32::MAX as usize
        && patch.hardness.len() == patch.heights.len()
        && patch.width >= 2
        && patch.height >= 2
}

/// [`super::run_in_turn`]'s droplets, in lockstep: the same bits.
///
/// # Safety
/// The CPU must support AVX2, and the patch must [`fits`].
#[target_feature(enable = "avx2")]
pub(super) unsafe fn run(mut rain: Rain<'_>) {
    // The state now and after the round: two flights whose roles swap each round (swapping
    // the references, not the 256 bytes each holds).
    let (mut first, mut second) = (Flight::default(), Flight::default());
    let (mut now, mut ahead) = (&mut first, &mut second);
    let mut live = 0u32;
    for k in 0..IN_FLIGHT {
        let d = rain.next_droplet();
        live |= u32::from(d.is_some()) << k;
        now.set(k, d);
    }
    let (p, brush, bounds) = (rain.params, rain.brush, rain.bounds);
    let shape = Shape::new(brush, rain.patch);
    let mut plan = Plan::default();
    // The padded brushes' running sums, a row a lane, added up for all lanes at once after
    // the round (`carry`), and the lanes that wrote theirs.
    let mut sums = [F8::default(); IN_FLIGHT];
    while live != 0 {
        // SAFETY: AVX2 (this function's), and the patch fits (the caller's).
        unsafe { plan_round(rain.patch, p, bounds, &shape, live, now, ahead, &mut plan) };
        let mut summed = 0u32;
        for (k, sum) in sums.iter_mut().enumerate() {
            if live & (1 << k) == 0 {
                ahead.set(k, None);
                continue;
            }
            let (c, r) = (plan.cell.0 .0[k], plan.cell.1 .0[k]);
            let alive = if plan.scalar & (1 << k) != 0 {
                let mut d = now.droplet(k);
                let alive = d.step::<true>(rain.patch, p, brush, bounds, rain.rng);
                ahead.set(k, Some(d));
                alive
            } else if plan.last & (1 << k) != 0 {
                let (sediment, level) = (now.sediment.0[k], plan.reference.0[k]);
                let (c, r) = (c as usize, r as usize);
                let laid = rain
                    .patch
                    .deposit_spread::<true>(brush, c, r, sediment, level);
                rain.patch.lost += f64::from(sediment - laid);
                false
            } else {
                let (c, r) = (c as usize, r as usize);
                rain.patch.flow[plan.index.0[k] as usize] += 1;
                // One call either way, the sign as a value: depositing is sign 1 and takes
                // what it laid off the sediment, eroding is sign -1 and adds it (`s - m` is
                // `s + -m` to the bit).
                let sign = plan.sign.0[k];
                let (amount, reference) = (plan.amount.0[k], plan.reference.0[k]);
                if plan.wide & (1 << k) != 0 {
                    // Never against the sign (see `Patch::through_brush`).
                    let amount = amount.max(0.0);
                    let (c, r) = (c as i32, r as i32);
                    // SAFETY: AVX2 (this function's); the plan found the padded rows on the
                    // patch, and `Shape` the brush laid out for it; `F8` is eight aligned f32.
                    unsafe {
                        let lanes = rain
                            .patch
                            .padded_lanes_avx2(brush, c, r, amount, sign, reference);
                        _mm256_store_ps(sum.0.as_mut_ptr(), lanes);
                    }
                    summed |= 1 << k;
                } else {
                    let moved = rain
                        .patch
                        .through_brush::<true>(brush, c, r, amount, sign, reference);
                    ahead.sediment.0[k] = now.sediment.0[k] + -sign * moved;
                }
                true
            };
            if !alive {
                let d = rain.next_droplet();
                live &= !(1 << k);
                live |= u32::from(d.is_some()) << k;
                ahead.set(k, d);
            }
        }
        if summed != 0 {
            // SAFETY: AVX2 (this function's).
            unsafe { carry(&sums, summed, &plan.sign, now, ahead) };
        }
        std::mem::swap(&mut now, &mut ahead);
    }
}

/// The sediment after the round of the lanes `summed`, whose padded brushes left their eight
/// running sums in `sums`: each lane's sums added up in lane order (the rows transposed, so
/// the eight additions run for all lanes at once, with the bits of `Patch::padded_avx2`'s sum
/// of its eight), then `s + -sign * moved` as the other lanes take it.
///
/// # Safety
/// The CPU must support AVX2.
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn carry(sums: &[F8; IN_FLIGHT], summed: u32, sign: &F8, now: &Flight, ahead: &mut Flight) {
    // SAFETY: `F8` is eight aligned f32.
    let [r0, r1, r2, r3, r4, r5, r6, r7] =
        std::array::from_fn(|k| unsafe { _mm256_load_ps(sums[k].0.as_ptr()) });
    // Pairs of rows interleaved, then quarters, then halves: column j of the rows.
    let (t0, t1) = (_mm256_unpacklo_ps(r0, r1), _mm256_unpackhi_ps(r0, r1));
    let (t2, t3) = (_mm256_unpacklo_ps(r2, r3), _mm256_unpackhi_ps(r2, r3));
    let (t4, t5) = (_mm256_unpacklo_ps(r4, r5), _mm256_unpackhi_ps(r4, r5));
    let (t6, t7) = (_mm256_unpacklo_ps(r6, r7), _mm256_unpackhi_ps(r6, r7));
    let quarters = |a, b| {
        (
            _mm256_shuffle_ps::<0x44>(a, b),
            _mm256_shuffle_ps::<0xee>(a, b),
        )
    };
    let ((u0, u1), (u2, u3)) = (quarters(t0, t2), quarters(t1, t3));
    let ((u4, u5), (u6, u7)) = (quarters(t4, t6), quarters(t5, t7));
    let columns = [
        _mm256_permute2f128_ps::<0x20>(u0, u4),
        _mm256_permute2f128_ps::<0x20>(u1, u5),
        _mm256_permute2f128_ps::<0x20>(u2, u6),
        _mm256_permute2f128_ps::<0x20>(u3, u7),
        _mm256_permute2f128_ps::<0x31>(u0, u4),
        _mm256_permute2f128_ps::<0x31>(u1, u5),
        _mm256_permute2f128_ps::<0x31>(u2, u6),
        _mm256_permute2f128_ps::<0x31>(u3, u7),
    ];
    // Lane sums are never -0 (they start at +0 and add sizes), so starting from column 0 is
    // the slice sum's start.
    let moved = columns[1..]
        .iter()
        .fold(columns[0], |m, &c| _mm256_add_ps(m, c));
    // SAFETY: `F8` is eight aligned f32.
    let (s, sign) = unsafe {
        (
            _mm256_load_ps(now.sediment.0.as_ptr()),
            _mm256_load_ps(sign.0.as_ptr()),
        )
    };
    let carried = _mm256_add_ps(
        s,
        _mm256_mul_ps(_mm256_xor_ps(sign, _mm256_set1_ps(-0.0)), moved),
    );
    let mask = _mm256_castsi256_ps(lanes_of(summed));
    // SAFETY: as above.
    unsafe {
        let before = _mm256_load_ps(ahead.sediment.0.as_ptr());
        _mm256_store_ps(
            ahead.sediment.0.as_mut_ptr(),
            _mm256_blendv_ps(before, carried, mask),
        );
    }
}

/// The lanes whose bits are set in `mask` (bit `k`, lane `k`): all ones there, zero elsewhere.
#[target_feature(enable = "avx2")]
#[inline]
fn lanes_of(mask: u32) -> __m256i {
    let bits = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(mask as i32), bits), bits)
}

/// Each lane's two neighbouring cells `heights[i[k]]` and `heights[i[k] + 1]`, as the lanes of
/// the first and of the second: one 64-bit load a lane and four shuffles, where a gather (two
/// of them) costs some twenty cycles on the build machine's Xeon.
///
/// # Safety
/// Every `i[k] + 1` must lie in `heights`.
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn pairs(heights: *const f32, i: &[i32; IN_FLIGHT]) -> (__m256, __m256) {
    // SAFETY: the caller's (unaligned reads of two f32 as one f64).
    let pair = |k: usize| unsafe { heights.add(i[k] as usize).cast::<f64>().read_unaligned() };
    let two = |a: usize, b: usize| _mm_castpd_ps(_mm_set_pd(pair(b), pair(a)));
    let (lo, hi) = (
        _mm256_set_m128(two(4, 5), two(0, 1)),
        _mm256_set_m128(two(6, 7), two(2, 3)),
    );
    // Lanes (0 1 4 5) of `lo` and (2 3 6 7) of `hi` hold pairs: the even floats are the first.
    (
        _mm256_shuffle_ps::<0b10_00_10_00>(lo, hi),
        _mm256_shuffle_ps::<0b11_01_11_01>(lo, hi),
    )
}

/// Bilinear height and gradient at the cells `i` (indices of their north-west corners, on a
/// patch `width` wide) plus offsets `(u, v)`: [`Patch::height_gradient`] in eight lanes.
///
/// # Safety
/// Every index with `i + width + 1` must lie in `heights`.
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn sample(
    heights: *const f32,
    i: __m256i,
    width: __m256i,
    u: __m256,
    v: __m256,
) -> (__m256, __m256, __m256) {
    let one = _mm256_set1_ps(1.0);
    let mut at = I8::default();
    let mut below = I8::default();
    // SAFETY: `I8` is eight aligned i32.
    unsafe {
        _mm256_store_si256(at.0.as_mut_ptr().cast(), i);
        _mm256_store_si256(below.0.as_mut_ptr().cast(), _mm256_add_epi32(i, width));
    }
    // SAFETY: the caller's.
    let ((nw, ne), (sw, se)) = unsafe { (pairs(heights, &at.0), pairs(heights, &below.0)) };
    let (east, west) = (_mm256_sub_ps(ne, nw), _mm256_sub_ps(se, sw));
    let gx = _mm256_add_ps(
        _mm256_mul_ps(east, _mm256_sub_ps(one, v)),
        _mm256_mul_ps(west, v),
    );
    let gz = _mm256_add_ps(
        _mm256_mul_ps(_mm256_sub_ps(sw, nw), _mm256_sub_ps(one, u)),
        _mm256_mul_ps(_mm256_sub_ps(se, ne), u),
    );
    let north = _mm256_add_ps(nw, _mm256_mul_ps(east, u));
    let south = _mm256_add_ps(sw, _mm256_mul_ps(west, u));
    let h = _mm256_add_ps(north, _mm256_mul_ps(_mm256_sub_ps(south, north), v));
    (h, gx, gz)
}

/// The cells holding positions `(x, z)`, their indices on a patch `width` wide, and the
/// offsets in them; indices past `last` (or below 0) are set to 0 and flagged in the mask.
#[target_feature(enable = "avx2")]
#[inline]
fn locate(
    x: __m256,
    z: __m256,
    width: __m256i,
    last: __m256i,
) -> (__m256i, __m256i, __m256i, __m256, __m256, __m256i) {
    // Truncation is the floor: positions are never negative (see `cell_of`).
    let (c, r) = (_mm256_cvttps_epi32(x), _mm256_cvttps_epi32(z));
    let (u, v) = (
        _mm256_sub_ps(x, _mm256_cvtepi32_ps(c)),
        _mm256_sub_ps(z, _mm256_cvtepi32_ps(r)),
    );
    let i = _mm256_add_epi32(_mm256_mullo_epi32(r, width), c);
    let off = _mm256_or_si256(
        _mm256_cmpgt_epi32(i, last),
        _mm256_cmpgt_epi32(_mm256_setzero_si256(), i),
    );
    (c, r, _mm256_andnot_si256(off, i), u, v, off)
}

/// The lanes whose step reads a cell that the brush of an earlier live lane of the round may
/// change: droplets at cells `(c, r)` moving to `(nc, nr)` read the 2x2 cells from each, and a
/// brush changes `reach` ([`super::Brush::reach`]) around its droplet's cell. Each lane's box
/// is held against the boxes of the lanes 1 to 7 before it, moved into its lane.
#[target_feature(enable = "avx2")]
#[inline]
fn stale(
    c: __m256i,
    r: __m256i,
    nc: __m256i,
    nr: __m256i,
    (rows, left, right): (i32, i32, i32),
    live: u32,
) -> __m256i {
    let one = _mm256_set1_epi32(1);
    let read = (
        _mm256_min_epi32(c, nc),
        _mm256_min_epi32(r, nr),
        _mm256_add_epi32(_mm256_max_epi32(c, nc), one),
        _mm256_add_epi32(_mm256_max_epi32(r, nr), one),
    );
    let write = (
        _mm256_sub_epi32(c, _mm256_set1_epi32(left)),
        _mm256_sub_epi32(r, _mm256_set1_epi32(rows)),
        _mm256_add_epi32(c, _mm256_set1_epi32(right)),
        _mm256_add_epi32(r, _mm256_set1_epi32(rows)),
    );
    let lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    let live = lanes_of(live);
    let mut stale = _mm256_setzero_si256();
    for back in 1..IN_FLIGHT as i32 {
        // Lane k looks at lane k - back (lanes below `back` at none).
        let from = _mm256_and_si256(
            _mm256_sub_epi32(lane, _mm256_set1_epi32(back)),
            _mm256_set1_epi32(7),
        );
        let earlier = _mm256_cmpgt_epi32(lane, _mm256_set1_epi32(back - 1));
        let moved = |v: __m256i| _mm256_permutevar8x32_epi32(v, from);
        let apart = _mm256_or_si256(
            _mm256_or_si256(
                _mm256_cmpgt_epi32(read.0, moved(write.2)),
                _mm256_cmpgt_epi32(moved(write.0), read.2),
            ),
            _mm256_or_si256(
                _mm256_cmpgt_epi32(read.1, moved(write.3)),
                _mm256_cmpgt_epi32(moved(write.1), read.3),
            ),
        );
        let hit = _mm256_andnot_si256(apart, _mm256_and_si256(earlier, moved(live)));
        stale = _mm256_or_si256(stale, hit);
    }
    stale
}

/// Works out one round's steps of the droplets `now` in the lanes: the plan, and their state
/// after the step in `ahead` (all but the sediment, which the brush decides).
///
/// # Safety
/// The CPU must support AVX2, and the patch must [`fits`].
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
unsafe fn plan_round(
    patch: &Patch,
    p: &Params,
    bounds: Bounds,
    shape: &Shape,
    live: u32,
    now: &Flight,
    ahead: &mut Flight,
    plan: &mut Plan,
) {
    let load = |f: &F8| {
        // SAFETY: `F8` is eight aligned f32.
        unsafe { _mm256_load_ps(f.0.as_ptr()) }
    };
    let store = |f: &mut F8, v: __m256| {
        // SAFETY: as above.
        unsafe { _mm256_store_ps(f.0.as_mut_ptr(), v) }
    };
    let store_i = |f: &mut I8, v: __m256i| {
        // SAFETY: `I8` is eight aligned i32.
        unsafe { _mm256_store_si256(f.0.as_mut_ptr().cast(), v) }
    };
    let splat = _mm256_set1_ps;
    let zero = _mm256_setzero_ps();
    let width = _mm256_set1_epi32(patch.width as i32);
    // The last north-west corner whose 2x2 cells lie in the patch.
    let last = _mm256_set1_epi32((patch.heights.len() - patch.width - 2) as i32);
    let heights = patch.heights.as_ptr();

    let (x, z) = (load(&now.x), load(&now.z));
    let (c, r, i, u, v, off) = locate(x, z, width, last);
    // SAFETY: indices past `last` were set to 0.
    let (h, gx, gz) = unsafe { sample(heights, i, width, u, v) };
    let keep = splat(p.inertia);
    let turn = splat(1.0 - p.inertia);
    let dx = _mm256_sub_ps(_mm256_mul_ps(load(&now.dx), keep), _mm256_mul_ps(gx, turn));
    let dz = _mm256_sub_ps(_mm256_mul_ps(load(&now.dz), keep), _mm256_mul_ps(gz, turn));
    let len = _mm256_sqrt_ps(_mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dz, dz)));
    // Flat ground draws a random direction: the scalar step's.
    let flat = _mm256_cmp_ps::<_CMP_NGT_UQ>(len, splat(1e-20));
    let (dx, dz) = (_mm256_div_ps(dx, len), _mm256_div_ps(dz, len));
    let (nx, nz) = (_mm256_add_ps(x, dx), _mm256_add_ps(z, dz));
    let inside = _mm256_and_ps(
        _mm256_and_ps(
            _mm256_cmp_ps::<_CMP_GE_OQ>(nx, zero),
            _mm256_cmp_ps::<_CMP_GE_OQ>(nz, zero),
        ),
        _mm256_and_ps(
            _mm256_cmp_ps::<_CMP_LT_OQ>(nx, splat(bounds.max_x)),
            _mm256_cmp_ps::<_CMP_LT_OQ>(nz, splat(bounds.max_z)),
        ),
    );
    // Off the field (or flat, whose direction is not known yet): stand the lane at (0, 0).
    let (nx_at, nz_at) = (_mm256_and_ps(nx, inside), _mm256_and_ps(nz, inside));
    let (nc, nr, ni, nu, nv, off_next) = locate(nx_at, nz_at, width, last);
    // SAFETY: as above.
    let (new_h, _, _) = unsafe { sample(heights, ni, width, nu, nv) };
    let sea = _mm256_cmp_ps::<_CMP_LE_OQ>(new_h, splat(p.sea));
    let dh = _mm256_sub_ps(new_h, h);
    let slope = _mm256_mul_ps(_mm256_xor_ps(dh, splat(-0.0)), splat(p.inv_unit));
    let least = _mm256_max_ps(slope, splat(p.min_slope));
    let (speed, water, sediment) = (load(&now.speed), load(&now.water), load(&now.sediment));
    let capacity = _mm256_mul_ps(
        _mm256_mul_ps(
            _mm256_mul_ps(_mm256_mul_ps(least, speed), water),
            splat(p.capacity),
        ),
        splat(p.unit),
    );
    let uphill = _mm256_cmp_ps::<_CMP_GT_OQ>(dh, zero);
    let deposit = _mm256_or_ps(_mm256_cmp_ps::<_CMP_GT_OQ>(sediment, capacity), uphill);
    let laid = _mm256_blendv_ps(
        _mm256_mul_ps(_mm256_sub_ps(sediment, capacity), splat(p.deposit_speed)),
        _mm256_min_ps(dh, sediment),
        uphill,
    );
    store_i(&mut plan.index, i);
    // Eight loads rather than a gather (see `pairs`).
    let hardness = {
        let (h, at) = (patch.hardness.as_ptr(), &plan.index.0);
        // SAFETY: `i` is 0 or at most `last`, and `hardness` is as long as `heights`.
        let a = |k: usize| unsafe { *h.add(at[k] as usize) };
        _mm256_setr_ps(a(0), a(1), a(2), a(3), a(4), a(5), a(6), a(7))
    };
    let taken = _mm256_min_ps(
        _mm256_mul_ps(
            _mm256_mul_ps(_mm256_sub_ps(capacity, sediment), splat(p.erode_speed)),
            hardness,
        ),
        _mm256_xor_ps(dh, splat(-0.0)),
    );
    store(&mut plan.amount, _mm256_blendv_ps(taken, laid, deposit));
    let last_step = _mm256_castsi256_ps(_mm256_cmpeq_epi32(
        // SAFETY: `I8` is eight aligned i32.
        unsafe { _mm256_load_si256(now.steps.0.as_ptr().cast()) },
        _mm256_set1_epi32(p.max_lifetime as i32),
    ));
    // A last step lays the sediment up to the surface where the droplet stands.
    let level = _mm256_blendv_ps(new_h, _mm256_blendv_ps(h, new_h, uphill), deposit);
    store(&mut plan.reference, _mm256_blendv_ps(level, h, last_step));
    store(
        &mut plan.sign,
        _mm256_blendv_ps(splat(-1.0), splat(1.0), deposit),
    );
    // The scalar step takes a step on flat ground, off the field or into the sea, and (never
    // for a droplet in its patch) cells past the patch; a last step needs only its own cell.
    let odd = _mm256_castsi256_ps(off_next);
    let outside = _mm256_xor_ps(inside, _mm256_castsi256_ps(_mm256_set1_epi32(-1)));
    let moving = _mm256_or_ps(_mm256_or_ps(odd, flat), _mm256_or_ps(outside, sea));
    let scalar = _mm256_or_ps(
        _mm256_castsi256_ps(off),
        _mm256_andnot_ps(last_step, moving),
    );
    let scalar = _mm256_or_ps(
        scalar,
        _mm256_castsi256_ps(stale(c, r, nc, nr, shape.reach, live)),
    );
    plan.wide = shape.wide.map_or(0, |(lo, (hc, hr))| {
        let lo = _mm256_set1_epi32(lo - 1);
        let on = _mm256_and_si256(
            _mm256_and_si256(_mm256_cmpgt_epi32(c, lo), _mm256_cmpgt_epi32(r, lo)),
            _mm256_and_si256(
                _mm256_cmpgt_epi32(_mm256_set1_epi32(hc), c),
                _mm256_cmpgt_epi32(_mm256_set1_epi32(hr), r),
            ),
        );
        _mm256_movemask_ps(_mm256_castsi256_ps(on)) as u32
    });
    plan.last = _mm256_movemask_ps(last_step) as u32;
    plan.scalar = _mm256_movemask_ps(scalar) as u32;
    store_i(&mut plan.cell.0, c);
    store_i(&mut plan.cell.1, r);
    store(&mut ahead.x, nx);
    store(&mut ahead.z, nz);
    store(&mut ahead.dx, dx);
    store(&mut ahead.dz, dz);
    let run = _mm256_add_ps(
        _mm256_mul_ps(speed, speed),
        _mm256_mul_ps(slope, splat(p.gravity)),
    );
    store(&mut ahead.speed, _mm256_sqrt_ps(_mm256_max_ps(run, zero)));
    store(
        &mut ahead.water,
        _mm256_mul_ps(water, splat(1.0 - p.evaporation)),
    );
    store_i(
        &mut ahead.steps,
        _mm256_add_epi32(
            // SAFETY: as above.
            unsafe { _mm256_load_si256(now.steps.0.as_ptr().cast()) },
            _mm256_set1_epi32(1),
        ),
    );
}

#[cfg(test)]
mod tests {
    use super::super::{run_in_turn, Brush, Params, Patch, Rain};
    use super::*;
    use crate::config::ErosionConfig;
    use crate::seed::SplitMix64;

    /// A rough `width x height` patch with a flat plateau (where droplets draw random
    /// directions), a flat-floored basin below the sea, and hardness varying by cell.
    fn rough(width: usize, height: usize, seed: u64) -> Patch {
        let mut rng = SplitMix64::new(seed);
        let mut heights = Vec::with_capacity(width * height);
        for r in 0..height {
            for c in 0..width {
                let (x, z) = (c as f32 / width as f32, r as f32 / height as f32);
                let h = if (0.2..0.45).contains(&x) && (0.2..0.45).contains(&z) {
                    30.0
                } else if x > 0.7 && z > 0.6 {
                    -5.0
                } else {
                    20.0 * (6.0 * x).sin() * (4.0 * z).cos() + 8.0 * rng.next_f64() as f32
                };
                heights.push(h);
            }
        }
        Patch {
            origin: (0, 0),
            width,
            height,
            heights,
            hardness: (0..width * height)
                .map(|_| 0.3 + 0.7 * rng.next_f64() as f32)
                .collect(),
            flow: vec![0; width * height],
            lost: 0.0,
        }
    }

    /// Runs `count` droplets (starts crowded into the patch's top-left `spread` of it, so
    /// that brushes of one round often meet) with `run`, and returns the patch.
    fn rain(
        run: impl FnOnce(Rain<'_>),
        radius: u32,
        (width, height): (usize, usize),
        spread: f32,
        count: usize,
        seed: u64,
    ) -> Patch {
        let config = ErosionConfig {
            radius,
            ..ErosionConfig::default()
        };
        let params = Params::new(&config, Some(0.0));
        let brush = Brush::new(radius).laid_out(width);
        let mut patch = rough(width, height, seed);
        let bounds = Bounds {
            max_x: (width - 1) as f32,
            max_z: (height - 1) as f32,
        };
        let mut placed = SplitMix64::new(seed ^ 0x5eed);
        let starts: Vec<((f32, f32), f32)> = (0..count)
            .map(|_| {
                let x = (placed.next_f64() as f32 * spread * bounds.max_x)
                    .min(bounds.max_x.next_down());
                let z = (placed.next_f64() as f32 * spread * bounds.max_z)
                    .min(bounds.max_z.next_down());
                ((x, z), 0.5 + placed.next_f64() as f32)
            })
            .collect();
        let mut droplets = starts.into_iter();
        run(Rain {
            patch: &mut patch,
            params: &params,
            brush: &brush,
            bounds,
            droplets: &mut droplets,
            rng: &mut SplitMix64::new(seed ^ 0xd1ce),
        });
        patch
    }

    /// Lockstep gives the bits of droplets stepped in turn (portable and padded brushes): the
    /// heights, the flow and the sediment lost, through brushes of several sizes, crowded
    /// starts (many steps redone after an earlier brush), flat ground, the sea, the patch's
    /// edges and droplets running off it, and counts that leave lanes empty.
    #[test]
    fn lockstep_droplets_match_droplets_in_turn_bit_for_bit() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        for (radius, size, spread, count, seed) in [
            (5, (96, 80), 1.0, 3000, 1),
            (5, (64, 64), 0.15, 2000, 2),
            (3, (50, 90), 1.0, 1501, 3),
            (1, (40, 40), 0.5, 997, 4),
            (8, (120, 70), 1.0, 2500, 5),
            (2, (3, 3), 1.0, 13, 6),
            (5, (70, 70), 0.5, 5, 7),
        ] {
            let reference = rain(run_in_turn::<false>, radius, size, spread, count, seed);
            let wide = rain(
                // SAFETY: AVX2 is checked above.
                |r| unsafe { super::super::run_droplets_avx2(r) },
                radius,
                size,
                spread,
                count,
                seed,
            );
            // SAFETY: as above, and the patches are small enough to fit.
            let lanes = rain(|r| unsafe { run(r) }, radius, size, spread, count, seed);
            let case = format!("radius {radius}, {size:?}, spread {spread}, {count} droplets");
            for other in [&wide, &lanes] {
                assert!(
                    reference
                        .heights
                        .iter()
                        .zip(&other.heights)
                        .all(|(a, b)| a.to_bits() == b.to_bits()),
                    "{case}: heights differ"
                );
                assert_eq!(reference.flow, other.flow, "{case}: flow differs");
                assert_eq!(
                    reference.lost.to_bits(),
                    other.lost.to_bits(),
                    "{case}: lost"
                );
            }
            assert!(
                reference.flow.iter().any(|&f| f > 0),
                "{case}: droplets ran"
            );
            if size.0 > 3 {
                let before = rough(size.0, size.1, seed).heights;
                assert!(
                    reference.heights != before,
                    "{case}: the droplets changed the ground"
                );
            }
        }
    }
}
