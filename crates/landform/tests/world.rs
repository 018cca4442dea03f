//! The world's contract: grids equal points bit for bit, any thread count gives the same bytes,
//! weights sum to 1 and are continuous across biome borders, and the default world is stable.

use landform::seed::{fnv1a64, SplitMix64};
use landform::simd::Kernel;
use landform::{Region, World, WorldConfig};

use landform::config::{BlendMethod, Shape};

use crate::util::{default_world, preset_world};

/// Every preset, with each blending method (the contract holds for all of them).
fn presets() -> Vec<World> {
    let mut worlds = Vec::new();
    for (name, _) in landform::config::PRESETS {
        for method in BlendMethod::ALL {
            let mut config = WorldConfig::preset(name).expect("a shipped preset");
            config.blend.method = method;
            worlds.push(World::new(&config).expect("the presets are valid with every method"));
        }
    }
    worlds
}

fn grid_hash(world: &World, region: &Region) -> u64 {
    let grid = world.generate(region);
    let mut bytes = Vec::new();
    for h in grid.heights() {
        bytes.extend_from_slice(&h.to_bits().to_le_bytes());
    }
    for plane in grid.weights().iter().chain(grid.layout().iter()) {
        for v in plane {
            bytes.extend_from_slice(&v.to_bits().to_le_bytes());
        }
    }
    fnv1a64(&bytes)
}

#[test]
fn grid_equals_point_sampling_bit_for_bit() {
    let mut rng = SplitMix64::new(11);
    for world in presets() {
        for _ in 0..6 {
            let region = Region::new(
                [
                    (rng.next_f64() - 0.5) * 40_000.0,
                    (rng.next_f64() - 0.5) * 40_000.0,
                ],
                0.5 + rng.next_f64() * 30.0,
                1 + rng.below(70) as usize,
                1 + rng.below(20) as usize,
            )
            .expect("valid region");
            let grid = world.generate(&region);
            for r in 0..region.height() {
                for c in 0..region.width() {
                    let i = r * region.width() + c;
                    let s = world.sample(region.x_at(c), region.z_at(r));
                    assert_eq!(
                        s.height.to_bits(),
                        grid.heights()[i].to_bits(),
                        "height at ({c}, {r}) of {region:?}: point {} grid {}",
                        s.height,
                        grid.heights()[i]
                    );
                    assert_eq!(
                        s.height.to_bits(),
                        world.height_at(region.x_at(c), region.z_at(r)).to_bits()
                    );
                    for (b, w) in s.weights.iter().enumerate() {
                        assert_eq!(w.to_bits(), grid.weights()[b][i].to_bits(), "weight {b}");
                    }
                    for (m, v) in s.layout.values().iter().enumerate() {
                        assert_eq!(v.to_bits(), grid.layout()[m][i].to_bits(), "layout map {m}");
                    }
                }
            }
        }
    }
}

#[test]
fn overlapping_regions_agree_where_they_share_points() {
    let world = default_world();
    let a = Region::new([-512.0, 96.0], 4.0, 96, 40).expect("valid region");
    let b =
        Region::new([-512.0 + 4.0 * 37.0, 96.0 + 4.0 * 11.0], 4.0, 50, 20).expect("valid region");
    let (ga, gb) = (world.generate(&a), world.generate(&b));
    for r in 0..b.height() {
        for c in 0..50 {
            assert_eq!(
                gb.height(c, r).to_bits(),
                ga.height(c + 37, r + 11).to_bits()
            );
        }
    }
}

#[test]
fn a_grid_cropped_in_place_equals_its_copied_crop() {
    let world = default_world();
    let grid = world.generate(&Region::new([-512.0, 96.0], 4.0, 37, 23).expect("valid region"));
    let planes = |g: &landform::WorldGrid| {
        let mut all = vec![g.heights().to_vec()];
        all.extend(g.weights().iter().cloned());
        all.extend(g.layout().iter().cloned());
        all
    };
    for (c0, r0, w, h) in [
        (0, 0, 37, 23),
        (1, 1, 35, 21),
        (5, 2, 3, 20),
        (36, 22, 1, 1),
    ] {
        let copied = grid.crop(c0, r0, w, h);
        let moved = grid.clone().into_crop(c0, r0, w, h);
        assert_eq!(moved.region(), copied.region());
        assert_eq!(
            planes(&moved),
            planes(&copied),
            "window ({c0}, {r0}) {w}x{h}"
        );
        // And the window is the grid's own samples.
        assert_eq!(
            moved.height(w - 1, h - 1),
            grid.height(c0 + w - 1, r0 + h - 1)
        );
    }
}

#[test]
fn one_and_two_threads_give_the_same_bytes() {
    let world = default_world();
    let region = Region::new([1000.0, -3000.0], 4.0, 300, 200).expect("valid region");
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| grid_hash(&world, &region))
    };
    assert_eq!(run(1), run(2));
    assert_eq!(run(1), run(3));
}

#[test]
fn other_seeds_give_other_worlds() {
    let region = Region::new([0.0, 0.0], 8.0, 64, 64).expect("valid region");
    let mut config = WorldConfig::preset("default").unwrap();
    let a = grid_hash(&World::new(&config).unwrap(), &region);
    config.seed += 1;
    let b = grid_hash(&World::new(&config).unwrap(), &region);
    assert_ne!(a, b);
}

/// The default world's bytes. This changes only when the pipeline's definition changes; update
/// it deliberately, with the reason in the commit message.
#[test]
fn default_world_golden_hash() {
    let region = Region::new([0.0, 0.0], 16.0, 128, 128).expect("valid region");
    let got = grid_hash(&default_world(), &region);
    // Changed from 0x75ee_9653_0ee9_a8eb when the preset's blend became `adaptive` (issue 13:
    // blend zones widened where a tall biome meets a low one), and from 0xdc27_ac15_315c_61c5
    // when the preset's mountains became an uplift biome (issue 34: ranges carved by rivers),
    // and from 0x1920_a184_efe0_8ecf when the uplift's smoothing left the channels alone
    // (issue 34: channels keep their concavity).
    let expected = 0x2276_ee06_0acd_091e_u64;
    assert_eq!(got, expected, "expected {expected:#018x}, got {got:#018x}");
}

#[test]
fn weights_sum_to_one_everywhere() {
    let mut rng = SplitMix64::new(3);
    for world in presets() {
        // 100 km squares, or 24 km for worlds with uplift biomes, whose points solve the
        // ranges' windows they fall in (a few dozen rather than seventy of about 0.15 s).
        let uplift = world.biomes().iter().any(|b| b.shape == Shape::Uplift);
        let span = if uplift { 2.4e4 } else { 1e5 };
        for _ in 0..20_000 {
            let s = world.sample((rng.next_f64() - 0.5) * span, (rng.next_f64() - 0.5) * span);
            let sum: f64 = s.weights.iter().map(|&w| f64::from(w)).sum();
            assert!(
                (sum - 1.0).abs() <= 1e-6,
                "weights {:?} sum to {sum}",
                s.weights
            );
            assert!(s.weights.iter().all(|&w| (0.0..=1.0).contains(&w)));
        }
    }
}

/// Points 1 mm apart, chosen where biomes blend (no weight above 0.9), never differ by more than
/// `WEIGHT_STEP` in any weight or `HEIGHT_STEP` metres in height. The bounds follow from the
/// slopes: a rule's smoothstep rises at most 1.5 / softness per map unit, the steepest layout
/// map changes by well under 0.01 per metre, so a weight moves by far less than 1e-4 per mm;
/// heights of a few hundred metres blended by such weights, plus biome slopes below 10 m per m,
/// move by well under 0.02 m per mm.
#[test]
fn weights_and_heights_are_continuous_across_biome_borders() {
    const WEIGHT_STEP: f32 = 1e-4;
    const HEIGHT_STEP: f32 = 0.02;
    let mut rng = SplitMix64::new(8);
    for world in presets() {
        let (mut borders, mut worst_w, mut worst_h) = (0, 0.0f32, 0.0f32);
        while borders < 3_000 {
            let (x, z) = ((rng.next_f64() - 0.5) * 3e4, (rng.next_f64() - 0.5) * 3e4);
            let a = world.sample(x, z);
            if a.weights.iter().any(|&w| w > 0.9) {
                continue;
            }
            borders += 1;
            let angle = rng.next_f64() * std::f64::consts::TAU;
            let b = world.sample(x + 1e-3 * angle.cos(), z + 1e-3 * angle.sin());
            for (wa, wb) in a.weights.iter().zip(&b.weights) {
                worst_w = worst_w.max((wa - wb).abs());
            }
            worst_h = worst_h.max((a.height - b.height).abs());
        }
        eprintln!(
            "{} {}: worst weight step {worst_w:e}, worst height step {worst_h:e} m per mm",
            world.config().seed,
            world.config().blend.method.name()
        );
        assert!(
            worst_w <= WEIGHT_STEP,
            "weight jumped by {worst_w} over 1 mm"
        );
        assert!(
            worst_h <= HEIGHT_STEP,
            "height jumped by {worst_h} m over 1 mm"
        );
    }
}

#[test]
fn regions_out_of_range_are_refused() {
    let bad = [
        (Region::new([0.0, 0.0], 0.0, 4, 4), "cell"),
        (Region::new([0.0, 0.0], f64::NAN, 4, 4), "cell"),
        (Region::new([f64::INFINITY, 0.0], 1.0, 4, 4), "origin.x"),
        (Region::new([0.0, 2e9], 1.0, 4, 4), "origin.z"),
        (Region::new([0.0, 0.0], 1.0, 0, 4), "size"),
        (Region::new([0.0, 0.0], 1e300, 4, 4), "cell"),
        (Region::new([0.0, 0.0], 3.2e7, 40, 4), "cell"),
        (Region::new([0.0, 0.0], 1e-300, 33, 33), "cell"),
        (Region::new([9.9e8, 0.0], 1e5, 1000, 4), "size"),
    ];
    for (region, field) in bad {
        let err = region.expect_err("refused");
        assert_eq!(err.field(), field, "{err}");
    }
}

/// Every SIMD path the CPU has (noise rows, curves, biome weights, the height blend) gives the
/// portable path's bits, on worlds whose biomes use curves and both rule combinations.
#[test]
fn every_simd_kernel_gives_the_portable_bits() {
    let kernels = Kernel::available();
    assert_eq!(kernels[0], Kernel::Scalar);
    for preset in ["default", "islands"] {
        let world = preset_world(preset);
        let region = Region::new([-1500.5, 733.25], 7.5, 203, 37).expect("valid region");
        let portable = world.generate_with_kernel(&region, Kernel::Scalar);
        for &k in &kernels[1..] {
            let got = world.generate_with_kernel(&region, k);
            let same = portable
                .heights()
                .iter()
                .chain(portable.weights().iter().flatten())
                .zip(got.heights().iter().chain(got.weights().iter().flatten()))
                .all(|(a, b)| a.to_bits() == b.to_bits());
            assert!(
                same,
                "{preset}: {} differs from the portable path",
                k.name()
            );
            assert_eq!(
                got.layout(),
                portable.layout(),
                "{preset}: layout, {}",
                k.name()
            );
        }
    }
    let curve =
        landform::curve::Curve::new(&[[0.0, 0.0], [0.3, 0.05], [0.7, 0.9], [1.0, 1.0]]).unwrap();
    let inputs: Vec<f32> = (0..1003).map(|i| i as f32 / 900.0 - 0.05).collect();
    let mut portable = inputs.clone();
    curve.remap_slice_with(Kernel::Scalar, &mut portable, 0.0, 1.0);
    for &k in &kernels[1..] {
        let mut got = inputs.clone();
        curve.remap_slice_with(k, &mut got, 0.0, 1.0);
        assert_eq!(
            got.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            portable.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            "curve, {}",
            k.name()
        );
    }
}

#[test]
fn kernels_parse_their_names() {
    for k in Kernel::available() {
        assert_eq!(Kernel::from_name(k.name()), Some(k));
    }
    assert_eq!(Kernel::from_name("portable"), Some(Kernel::Scalar));
    assert_eq!(Kernel::from_name("neon"), None);
}

/// A sampler prepared over an area gives [`World::sample`]'s bits, inside the area and outside
/// it, with every method.
#[test]
fn a_sampler_gives_the_worlds_bits_anywhere() {
    let mut rng = SplitMix64::new(21);
    for world in presets() {
        let sampler = world.sampler([-300.0, 700.0], [1200.0, 1900.0]);
        for _ in 0..400 {
            let (x, z) = (
                -600.0 + rng.next_f64() * 1600.0,
                900.0 + rng.next_f64() * 1300.0,
            );
            let (a, b) = (world.sample(x, z), sampler.sample(x, z));
            assert_eq!(a.height.to_bits(), b.height.to_bits(), "at {x},{z}");
            assert_eq!(
                a.weights.iter().map(|w| w.to_bits()).collect::<Vec<_>>(),
                b.weights.iter().map(|w| w.to_bits()).collect::<Vec<_>>()
            );
            assert_eq!(a.height.to_bits(), sampler.height_at(x, z).to_bits());
        }
    }
}

/// An uplift biome may have a multiplier of zero (or below): it then adds no uplift and shows
/// none of the ranges' relief, and its height stays finite where the ranges have relief 0
/// (0 / 0 once reached a height as NaN; the fuzzer found it at this point).
#[test]
fn an_uplift_biome_without_a_multiplier_stays_finite() {
    for multiplier in [0.0, -40.0] {
        let mut config = WorldConfig::preset("ranges").expect("a shipped preset");
        config.uplift.window = 16;
        let foothills = config
            .biomes
            .iter_mut()
            .find(|b| b.name == "foothills")
            .expect("the ranges preset has foothills");
        foothills.height_multiplier = multiplier;
        let world = World::new(&config).expect("a multiplier of zero or below is valid");
        let grid = world.generate(&Region::new([-18729.0, 12561.0], 32.0, 24, 24).unwrap());
        let points = (0..24 * 24).map(|k| {
            let (x, z) = (
                -18729.0 + 32.0 * f64::from(k % 24),
                12561.0 + 32.0 * f64::from(k / 24),
            );
            world.height_at(x, z)
        });
        for (g, p) in grid.heights().iter().zip(points) {
            assert!(
                g.is_finite() && p.is_finite(),
                "multiplier {multiplier}: {g} / {p}"
            );
            assert_eq!(g.to_bits(), p.to_bits());
        }
    }
}
