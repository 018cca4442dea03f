//! Improved noise against Ken Perlin's published Java reference, and the grid kernels against
//! the point sampler.

use landform::noise::{Fbm, FbmGrid, ImprovedNoise, NoiseSettings, RowScratch};
use landform::seed::SplitMix64;
use landform::simd::Kernel;

/// Ken Perlin's `ImprovedNoise.java` (2002), transcribed line for line as an oracle. It is kept
/// deliberately independent of the library: its own table, Java's `(int)` cast, its own `grad`.
mod java {
    const PERMUTATION: [i32; 256] = [
        151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225, 140, 36, 103, 30,
        69, 142, 8, 99, 37, 240, 21, 10, 23, 190, 6, 148, 247, 120, 234, 75, 0, 26, 197, 62, 94,
        252, 219, 203, 117, 35, 11, 32, 57, 177, 33, 88, 237, 149, 56, 87, 174, 20, 125, 136, 171,
        168, 68, 175, 74, 165, 71, 134, 139, 48, 27, 166, 77, 146, 158, 231, 83, 111, 229, 122, 60,
        211, 133, 230, 220, 105, 92, 41, 55, 46, 245, 40, 244, 102, 143, 54, 65, 25, 63, 161, 1,
        216, 80, 73, 209, 76, 132, 187, 208, 89, 18, 169, 200, 196, 135, 130, 116, 188, 159, 86,
        164, 100, 109, 198, 173, 186, 3, 64, 52, 217, 226, 250, 124, 123, 5, 202, 38, 147, 118,
        126, 255, 82, 85, 212, 207, 206, 59, 227, 47, 16, 58, 17, 182, 189, 28, 42, 223, 183, 170,
        213, 119, 248, 152, 2, 44, 154, 163, 70, 221, 153, 101, 155, 167, 43, 172, 9, 129, 22, 39,
        253, 19, 98, 108, 110, 79, 113, 224, 232, 178, 185, 112, 104, 218, 246, 97, 228, 251, 34,
        242, 193, 238, 210, 144, 12, 191, 179, 162, 241, 81, 51, 145, 235, 249, 14, 239, 107, 49,
        192, 214, 31, 181, 199, 106, 157, 184, 84, 204, 176, 115, 121, 50, 45, 127, 4, 150, 254,
        138, 236, 205, 93, 222, 114, 67, 29, 24, 72, 243, 141, 128, 195, 78, 66, 215, 61, 156, 180,
    ];

    fn p(i: i32) -> i32 {
        // static { for (int i=0; i < 256 ; i++) p[256+i] = p[i] = permutation[i]; }
        PERMUTATION[(i % 256) as usize]
    }

    /// Java's `(int)` of a double: truncation toward zero, saturating, NaN to 0.
    fn java_int(d: f64) -> i32 {
        if d.is_nan() {
            0
        } else if d >= 2_147_483_647.0 {
            i32::MAX
        } else if d <= -2_147_483_648.0 {
            i32::MIN
        } else {
            d.trunc() as i32
        }
    }

    fn fade(t: f64) -> f64 {
        t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
    }
    fn lerp(t: f64, a: f64, b: f64) -> f64 {
        a + t * (b - a)
    }
    fn grad(hash: i32, x: f64, y: f64, z: f64) -> f64 {
        let h = hash & 15;
        let u = if h < 8 { x } else { y };
        let v = if h < 4 {
            y
        } else if h == 12 || h == 14 {
            x
        } else {
            z
        };
        (if (h & 1) == 0 { u } else { -u }) + (if (h & 2) == 0 { v } else { -v })
    }

    pub fn noise(mut x: f64, mut y: f64, mut z: f64) -> f64 {
        let xx = java_int(x.floor()) & 255;
        let yy = java_int(y.floor()) & 255;
        let zz = java_int(z.floor()) & 255;
        x -= x.floor();
        y -= y.floor();
        z -= z.floor();
        let u = fade(x);
        let v = fade(y);
        let w = fade(z);
        let a = p(xx) + yy;
        let aa = p(a) + zz;
        let ab = p(a + 1) + zz;
        let b = p(xx + 1) + yy;
        let ba = p(b) + zz;
        let bb = p(b + 1) + zz;
        lerp(
            w,
            lerp(
                v,
                lerp(u, grad(p(aa), x, y, z), grad(p(ba), x - 1.0, y, z)),
                lerp(
                    u,
                    grad(p(ab), x, y - 1.0, z),
                    grad(p(bb), x - 1.0, y - 1.0, z),
                ),
            ),
            lerp(
                v,
                lerp(
                    u,
                    grad(p(aa + 1), x, y, z - 1.0),
                    grad(p(ba + 1), x - 1.0, y, z - 1.0),
                ),
                lerp(
                    u,
                    grad(p(ab + 1), x, y - 1.0, z - 1.0),
                    grad(p(bb + 1), x - 1.0, y - 1.0, z - 1.0),
                ),
            ),
        )
    }
}

#[test]
#[allow(clippy::approx_constant)] // 3.14 is the reference's own example point, not pi
fn reference_value_published_with_the_java_code() {
    // The value the reference prints for its own example point.
    let got = ImprovedNoise::reference().noise3(3.14, 42.0, 7.0);
    assert!(
        (got - 0.136_919_958_784_000_12).abs() < 1e-15,
        "expected 0.13691995878400012, got {got}"
    );
}

#[test]
fn reference_noise_matches_java_oracle_everywhere() {
    let noise = ImprovedNoise::reference();
    let mut rng = SplitMix64::new(2002);
    let spans = [1.0, 300.0, 1e6, 1e9, 3e9, 1e15, 1e300];
    let mut checked = 0;
    for &span in &spans {
        for _ in 0..5_000 {
            let mut c = || (rng.next_f64() - 0.5) * 2.0 * span;
            let (x, y, z) = (c(), c(), c());
            let expected = java::noise(x, y, z);
            let got = noise.noise3(x, y, z);
            assert!(
                (expected - got).abs() <= 1e-12,
                "at ({x}, {y}, {z}): expected {expected}, got {got}"
            );
            checked += 1;
        }
    }
    // Integer lattice points, negative zero and values just below integers.
    for &(x, y, z) in &[
        (0.0, 0.0, 0.0),
        (-0.0, -1.0, 255.0),
        (256.0, -256.0, 512.5),
        (-1e-300, 0.999_999_999_999_999_9, -0.5),
        (f64::MAX, f64::MIN, 1.5),
    ] {
        assert!((java::noise(x, y, z) - noise.noise3(x, y, z)).abs() <= 1e-12);
        checked += 1;
    }
    assert_eq!(checked, spans.len() * 5_000 + 5);
}

fn random_settings(rng: &mut SplitMix64) -> NoiseSettings {
    NoiseSettings {
        seed: rng.next_u64(),
        octaves: 1 + rng.below(10),
        persistence: 0.2 + rng.next_f64() * 0.6,
        lacunarity: 1.0 + rng.next_f64() * 2.5,
        // From far below one lattice cell per sample to far above it, so the SIMD kernels'
        // fallback for wide windows is exercised too.
        scale: 10f64.powf(rng.next_f64() * 4.0 - 1.0),
        offset: [(rng.next_f64() - 0.5) * 1e4, (rng.next_f64() - 0.5) * 1e4],
    }
}

#[test]
fn every_kernel_matches_point_sampling_bit_for_bit() {
    let mut rng = SplitMix64::new(77);
    let kernels = Kernel::available();
    assert!(kernels.contains(&Kernel::Scalar));
    eprintln!(
        "kernels tested: {:?}",
        kernels.iter().map(|k| k.name()).collect::<Vec<_>>()
    );
    for case in 0..200 {
        let settings = random_settings(&mut rng);
        let fbm = Fbm::new(&settings, rng.next_u64());
        let width = 1 + rng.below(300) as usize;
        let cell = 10f64.powf(rng.next_f64() * 3.0 - 1.0);
        let origin = (rng.next_f64() - 0.5) * 2e5;
        let z = (rng.next_f64() - 0.5) * 2e5;
        let xs: Vec<f64> = (0..width).map(|c| origin + c as f64 * cell).collect();
        let expected: Vec<u32> = xs.iter().map(|&x| fbm.sample(x, z).to_bits()).collect();
        for &kernel in &kernels {
            let mut scratch = RowScratch::new(kernel);
            let mut row = vec![0.0; width];
            fbm.sample_row(&xs, z, &mut row, &mut scratch);
            let got: Vec<u32> = row.iter().map(|v| v.to_bits()).collect();
            assert_eq!(
                expected,
                got,
                "case {case}, kernel {}, settings {settings:?}",
                kernel.name()
            );
        }
    }
}

/// `grid`'s row `z` over the columns `columns` holds `fbm`'s points, bit for bit.
fn assert_grid_row_is_points(
    fbm: &Fbm,
    grid: &mut FbmGrid<'_>,
    xs: &[f64],
    columns: std::ops::Range<usize>,
    z: f64,
    context: &str,
) {
    let mut row = vec![0.0; columns.len()];
    grid.sample_row(columns.clone(), z, &mut row);
    for (v, c) in row.iter().zip(columns) {
        assert_eq!(
            v.to_bits(),
            fbm.sample(xs[c], z).to_bits(),
            "{context}, column {c}, z {z}"
        );
    }
}

/// A grid's rows, in any order and over any run of its columns, hold the points' bits: rows
/// walked down in order (each lattice row reused) or jumping about (lattice rows revisited),
/// columns evenly or unevenly spaced, any run of them.
#[test]
fn every_kernel_samples_grids_as_points_bit_for_bit() {
    let mut rng = SplitMix64::new(78);
    for case in 0..150 {
        let settings = random_settings(&mut rng);
        let fbm = Fbm::new(&settings, rng.next_u64());
        let width = 1 + rng.below(200) as usize;
        let cell = 10f64.powf(rng.next_f64() * 3.0 - 1.0);
        let origin = (rng.next_f64() - 0.5) * 2e5;
        let z0 = (rng.next_f64() - 0.5) * 2e5;
        let mut xs: Vec<f64> = (0..width).map(|c| origin + c as f64 * cell).collect();
        if case % 5 == 4 {
            // Columns unevenly spaced, some repeated.
            let mut x = origin;
            for v in &mut xs {
                x += cell * [0.0, 0.3, 1.0, 7.0][rng.below(4) as usize];
                *v = x;
            }
        }
        let zs: Vec<f64> = (0..12)
            .map(|r| {
                if case % 2 == 0 {
                    z0 + r as f64 * cell
                } else {
                    z0 + (rng.next_f64() - 0.5) * 40.0 * cell
                }
            })
            .collect();
        for kernel in Kernel::available() {
            let mut grid = FbmGrid::new(&fbm, &xs, kernel);
            for &z in &zs {
                for _ in 0..3 {
                    let a = rng.below(width as u32) as usize;
                    let b = a + rng.below((width - a) as u32 + 1) as usize;
                    let context = format!(
                        "case {case}, kernel {}, settings {settings:?}",
                        kernel.name()
                    );
                    assert_grid_row_is_points(&fbm, &mut grid, &xs, a..b, z, &context);
                }
            }
        }
    }
}

/// Rows walked down across hundreds of lattice rows (past the permutation's wrap at 256) by
/// steps of one row or a few, with octaves of 64 down to 1 sample a lattice cell (runs, spread
/// rows and the row kernel), over random runs of columns: spread blocks carried from one
/// lattice row to the next, spread afresh, or left from rows long ago all give the points' bits.
#[test]
fn grids_walking_down_many_lattice_rows_match_points() {
    let settings = NoiseSettings {
        seed: 3,
        octaves: 7,
        persistence: 0.6,
        lacunarity: 2.0,
        scale: 64.0,
        offset: [-3.7, 11.2],
    };
    let fbm = Fbm::new(&settings, 9);
    let xs: Vec<f64> = (0..150).map(|c| 1000.0 + c as f64).collect();
    for kernel in Kernel::available() {
        let mut grid = FbmGrid::new(&fbm, &xs, kernel);
        let mut rng = SplitMix64::new(4);
        let mut z = -200.0;
        for _ in 0..500 {
            z += [1.0, 1.0, 1.0, 0.5, 3.0, 9.0][rng.below(6) as usize];
            let a = rng.below(150) as usize;
            let b = a + rng.below((150 - a) as u32 + 1) as usize;
            let context = format!("kernel {}", kernel.name());
            assert_grid_row_is_points(&fbm, &mut grid, &xs, a..b, z, &context);
        }
    }
}

#[test]
fn fbm_stays_in_unit_interval() {
    let mut rng = SplitMix64::new(5);
    for _ in 0..50 {
        let fbm = Fbm::new(&random_settings(&mut rng), rng.next_u64());
        for _ in 0..2_000 {
            let v = fbm.sample(rng.next_f64() * 1e4, rng.next_f64() * 1e4);
            assert!((0.0..=1.0).contains(&v));
        }
    }
}
