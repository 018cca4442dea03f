//! Ken Perlin's improved gradient noise (SIGGRAPH 2002), in f64 to the letter of the published
//! Java reference, and a 2D slice of it (z = 0) in f32 for terrain grids.

use crate::seed::SplitMix64;

/// The permutation of the published reference implementation.
const REFERENCE_PERMUTATION: [u8; 256] = [
    151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225, 140, 36, 103, 30, 69,
    142, 8, 99, 37, 240, 21, 10, 23, 190, 6, 148, 247, 120, 234, 75, 0, 26, 197, 62, 94, 252, 219,
    203, 117, 35, 11, 32, 57, 177, 33, 88, 237, 149, 56, 87, 174, 20, 125, 136, 171, 168, 68, 175,
    74, 165, 71, 134, 139, 48, 27, 166, 77, 146, 158, 231, 83, 111, 229, 122, 60, 211, 133, 230,
    220, 105, 92, 41, 55, 46, 245, 40, 244, 102, 143, 54, 65, 25, 63, 161, 1, 216, 80, 73, 209, 76,
    132, 187, 208, 89, 18, 169, 200, 196, 135, 130, 116, 188, 159, 86, 164, 100, 109, 198, 173,
    186, 3, 64, 52, 217, 226, 250, 124, 123, 5, 202, 38, 147, 118, 126, 255, 82, 85, 212, 207, 206,
    59, 227, 47, 16, 58, 17, 182, 189, 28, 42, 223, 183, 170, 213, 119, 248, 152, 2, 44, 154, 163,
    70, 221, 153, 101, 155, 167, 43, 172, 9, 129, 22, 39, 253, 19, 98, 108, 110, 79, 113, 224, 232,
    178, 185, 112, 104, 218, 246, 97, 228, 251, 34, 242, 193, 238, 210, 144, 12, 191, 179, 162,
    241, 81, 51, 145, 235, 249, 14, 239, 107, 49, 192, 214, 31, 181, 199, 106, 157, 184, 84, 204,
    176, 115, 121, 50, 45, 127, 4, 150, 254, 138, 236, 205, 93, 222, 114, 67, 29, 24, 72, 243, 141,
    128, 195, 78, 66, 215, 61, 156, 180,
];

/// The x coefficient of the reference `grad(hash, x, y, 0)` for `hash & 15`: on the plane z = 0
/// each of the twelve edge gradients (and the four repeats) is `ga * x + gb * y`.
pub(crate) const GRAD_X: [f32; 16] = [
    1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0,
];
/// The y coefficient that goes with [`GRAD_X`].
pub(crate) const GRAD_Y: [f32; 16] = [
    1.0, 1.0, -1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0,
];

/// Improved Perlin noise over one permutation of 0..=255.
///
/// [`ImprovedNoise::reference`] is Ken Perlin's own table; [`ImprovedNoise::new`] shuffles the
/// identity with a Fisher-Yates shuffle driven by [`SplitMix64`] seeded with `seed`:
/// for `i` from 255 down to 1, swap entry `i` with entry `rng.below(i + 1)`.
#[derive(Clone)]
pub struct ImprovedNoise {
    perm: [u8; 256],
    /// `GRAD_X` and `GRAD_Y` of the corner hash `P[P[a]]`, for each `a = P[xi] + yi` (mod 256):
    /// the two lookups that end every corner's hash chain, done once for the table.
    corner_x: [f32; 256],
    corner_y: [f32; 256],
}

impl std::fmt::Debug for ImprovedNoise {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ImprovedNoise")
            .field("perm[0..4]", &&self.perm[..4])
            .finish_non_exhaustive()
    }
}

#[inline]
fn fade64(t: f64) -> f64 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

#[inline]
fn lerp64(t: f64, a: f64, b: f64) -> f64 {
    a + t * (b - a)
}

#[inline]
fn grad64(hash: u8, x: f64, y: f64, z: f64) -> f64 {
    let h = hash & 15;
    let u = if h < 8 { x } else { y };
    let v = if h < 4 {
        y
    } else if h == 12 || h == 14 {
        x
    } else {
        z
    };
    (if h & 1 == 0 { u } else { -u }) + (if h & 2 == 0 { v } else { -v })
}

/// Perlin's quintic fade, `6t^5 - 15t^4 + 10t^3`, in the order of operations every f32 path
/// of Landform uses (scalar and SIMD must agree bit for bit).
#[inline]
pub(crate) fn fade32(t: f32) -> f32 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

#[inline]
pub(crate) fn lerp32(t: f32, a: f32, b: f32) -> f32 {
    a + t * (b - a)
}

/// Splits a lattice coordinate into its cell (wrapped to the 256-entry table) and the offset
/// inside the cell. The floor is taken in f64 so that far-away points keep their precision; the
/// offset is rounded to f32 only once it is small.
#[inline]
pub(crate) fn split_coordinate(t: f64) -> (usize, f32) {
    let cell = t.floor();
    (wrap_cell(cell), (t - cell) as f32)
}

/// `cell.rem_euclid(256.0) as usize` for a whole `cell` (a floor), without the library's
/// `fmod` that `rem_euclid` calls (which showed in a chunk's profile): the low byte of the
/// integer, the same value wherever the integer is exact in an `i64`, and the library's
/// beyond (and for NaN or infinities).
#[inline]
pub(crate) fn wrap_cell(cell: f64) -> usize {
    debug_assert!(!cell.is_finite() || cell == cell.floor(), "a whole cell");
    // 2^52: every whole f64 below it converts to i64 exactly.
    if cell.abs() < 4_503_599_627_370_496.0 {
        (cell as i64 & 255) as usize
    } else {
        cell.rem_euclid(256.0) as usize
    }
}

impl ImprovedNoise {
    /// Noise over Ken Perlin's published permutation.
    #[must_use]
    pub fn reference() -> Self {
        Self::from_permutation(REFERENCE_PERMUTATION)
    }

    fn from_permutation(perm: [u8; 256]) -> Self {
        let hash = |a: usize| usize::from(perm[usize::from(perm[a])] & 15);
        Self {
            perm,
            corner_x: std::array::from_fn(|a| GRAD_X[hash(a)]),
            corner_y: std::array::from_fn(|a| GRAD_Y[hash(a)]),
        }
    }

    /// Noise over a permutation shuffled from `seed` (see the type's documentation).
    #[must_use]
    pub fn new(seed: u64) -> Self {
        let mut perm = [0u8; 256];
        for (i, p) in perm.iter_mut().enumerate() {
            *p = i as u8;
        }
        let mut rng = SplitMix64::new(seed);
        for i in (1..256usize).rev() {
            let j = rng.below(i as u32 + 1) as usize;
            perm.swap(i, j);
        }
        Self::from_permutation(perm)
    }

    /// The permutation, entry `i` being `P[i]` of the reference's doubled table `p[i & 255]`.
    #[must_use]
    pub fn permutation(&self) -> &[u8; 256] {
        &self.perm
    }

    #[inline]
    pub(crate) fn p(&self, i: usize) -> usize {
        self.perm[i & 255] as usize
    }

    /// 3D improved noise in f64, the published Java reference transcribed step for step,
    /// including Java's saturating `(int)` conversion of the floor for huge coordinates.
    /// The result lies in [-1, 1].
    #[must_use]
    pub fn noise3(&self, x: f64, y: f64, z: f64) -> f64 {
        // `as i32` saturates like Java's `(int)` cast, so huge inputs wrap as the reference does.
        let xi = (x.floor() as i32 & 255) as usize;
        let yi = (y.floor() as i32 & 255) as usize;
        let zi = (z.floor() as i32 & 255) as usize;
        let x = x - x.floor();
        let y = y - y.floor();
        let z = z - z.floor();
        let u = fade64(x);
        let v = fade64(y);
        let w = fade64(z);
        let a = self.p(xi) + yi;
        let aa = self.p(a) + zi;
        let ab = self.p(a + 1) + zi;
        let b = self.p(xi + 1) + yi;
        let ba = self.p(b) + zi;
        let bb = self.p(b + 1) + zi;
        let h = |i: usize| self.perm[i & 255];
        lerp64(
            w,
            lerp64(
                v,
                lerp64(u, grad64(h(aa), x, y, z), grad64(h(ba), x - 1.0, y, z)),
                lerp64(
                    u,
                    grad64(h(ab), x, y - 1.0, z),
                    grad64(h(bb), x - 1.0, y - 1.0, z),
                ),
            ),
            lerp64(
                v,
                lerp64(
                    u,
                    grad64(h(aa + 1), x, y, z - 1.0),
                    grad64(h(ba + 1), x - 1.0, y, z - 1.0),
                ),
                lerp64(
                    u,
                    grad64(h(ab + 1), x, y - 1.0, z - 1.0),
                    grad64(h(bb + 1), x - 1.0, y - 1.0, z - 1.0),
                ),
            ),
        )
    }

    /// Where lattice column `xi`'s hash chain on lattice row `yi` goes on from (both wrapped to
    /// 0..256): `a = P[xi] + yi`, whose corners on rows `yi` and `yi + 1` have the hashes
    /// `P[P[a]]` and `P[P[a + 1]]`, the reference's `p[AA]` and `p[AB]` at z = 0.
    #[inline]
    pub(crate) fn column_hash(&self, xi: usize, yi: usize) -> usize {
        self.p(xi) + yi
    }

    /// The gradient `(GRAD_X, GRAD_Y)` of the corner whose hash is `P[P[a]]`; see
    /// [`Self::column_hash`].
    #[inline]
    pub(crate) fn corner(&self, a: usize) -> (f32, f32) {
        (self.corner_x[a & 255], self.corner_y[a & 255])
    }

    /// 2D improved noise: the reference's plane z = 0, computed in f32 from f64 coordinates.
    /// Agrees with `noise3(x, y, 0.0)` to about 1e-6 and with the grid kernels of
    /// [`crate::noise::Fbm::sample_row`] bit for bit. The result lies in [-1, 1].
    #[must_use]
    #[inline]
    pub fn noise2(&self, x: f64, y: f64) -> f32 {
        let (xi, fx) = split_coordinate(x);
        let (yi, fy) = split_coordinate(y);
        let (a0, a1) = (self.column_hash(xi, yi), self.column_hash(xi + 1, yi));
        let corner = |a: usize, dx: f32, dy: f32| {
            let (gx, gy) = self.corner(a);
            gx * dx + gy * dy
        };
        let g00 = corner(a0, fx, fy);
        let g10 = corner(a1, fx - 1.0, fy);
        let g01 = corner(a0 + 1, fx, fy - 1.0);
        let g11 = corner(a1 + 1, fx - 1.0, fy - 1.0);
        let u = fade32(fx);
        let v = fade32(fy);
        lerp32(v, lerp32(u, g00, g10), lerp32(u, g01, g11))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The low byte is `rem_euclid`'s value: around zero, around every power of two up to the
    /// exact integers' end and past it, negative and positive, and at the non-finite values.
    #[test]
    fn a_cell_wraps_as_rem_euclid_does() {
        let mut cells: Vec<f64> = (-1000..=1000).map(f64::from).collect();
        for p in 8..64 {
            let v = 2f64.powi(p);
            for d in [-3.0, -1.0, 0.0, 1.0, 3.0] {
                cells.extend([v + d, -(v + d)].map(f64::floor));
            }
        }
        cells.extend([
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            1e300,
            -1e300,
        ]);
        for c in cells {
            assert_eq!(wrap_cell(c), c.rem_euclid(256.0) as usize, "cell {c}");
        }
    }

    #[test]
    fn seeded_permutations_are_permutations_and_differ() {
        let a = ImprovedNoise::new(1);
        let b = ImprovedNoise::new(2);
        let mut seen = [false; 256];
        for &p in a.permutation() {
            seen[p as usize] = true;
        }
        assert!(seen.iter().all(|&s| s));
        assert_ne!(a.permutation(), b.permutation());
        assert_eq!(
            ImprovedNoise::new(1).permutation(),
            a.permutation(),
            "same seed, same table"
        );
    }

    #[test]
    fn noise2_matches_noise3_on_the_plane_z0() {
        let noise = ImprovedNoise::new(7);
        let mut rng = SplitMix64::new(99);
        for _ in 0..20_000 {
            let x = (rng.next_f64() - 0.5) * 2000.0;
            let y = (rng.next_f64() - 0.5) * 2000.0;
            let expected = noise.noise3(x, y, 0.0);
            let got = f64::from(noise.noise2(x, y));
            assert!(
                (expected - got).abs() < 4e-6,
                "at ({x}, {y}): expected {expected}, got {got}"
            );
        }
    }

    #[test]
    fn noise2_is_zero_on_lattice_points_and_bounded() {
        let noise = ImprovedNoise::new(3);
        assert_eq!(noise.noise2(5.0, -17.0), 0.0);
        let mut rng = SplitMix64::new(5);
        for _ in 0..50_000 {
            let v = noise.noise2(rng.next_f64() * 300.0, rng.next_f64() * 300.0);
            assert!((-1.0..=1.0).contains(&v), "{v} out of [-1, 1]");
        }
    }
}
