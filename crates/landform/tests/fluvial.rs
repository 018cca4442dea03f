//! The stream-power solver on terrain with known answers: the analytic steady state where
//! uplift balances incision, basins that fill, flat ground that stays, channels that form on
//! a tilted plane, and the pass inside `erode` deterministic across thread counts.

use landform::analyze::{d8, p99};
use landform::config::FluvialConfig;
use landform::erosion::fluvial::{stream_power, FluvialGrid, FluvialInputs};
use landform::erosion::{erode, Climate};
use landform::seed::SplitMix64;
use landform::{ErosionConfig, HeightField, Region};

/// A `w x h` grid of `cell` metres: heights from `f(column, row)`.
fn grid(w: usize, h: usize, cell: f64, mut f: impl FnMut(usize, usize) -> f64) -> FluvialGrid {
    FluvialGrid {
        w,
        h,
        cell,
        heights: (0..w * h).map(|i| f(i % w, i / w)).collect(),
    }
}

/// At steady state every channel obeys S = (U / K)^(1/n) A^(-m/n): the solver's slopes to
/// their receivers, from its own drainage areas, within 2 %.
#[test]
fn steady_state_slopes_follow_the_slope_area_law() {
    for n in [1.0, 2.0] {
        let config = FluvialConfig {
            enabled: true,
            cell: 100.0,
            years: 4e8,
            steps: 4000,
            k: 2e-5,
            m: 0.5,
            n,
            uplift: 5e-4,
            channel_area: 0.0,
            diffusion: 0.0,
        };
        let mut rng = SplitMix64::new(9);
        let mut g = grid(48, 40, 100.0, |_, _| rng.next_f64());
        let drainage = stream_power(&mut g, &config, &FluvialInputs::default());
        let mut worst = 0.0f64;
        let mut checked = 0;
        for i in 0..g.heights.len() {
            let r = drainage.receiver[i];
            if r == i {
                continue;
            }
            let (dc, dr) = ((i % g.w).abs_diff(r % g.w), (i / g.w).abs_diff(r / g.w));
            let distance = g.cell * if dc == 1 && dr == 1 { 2f64.sqrt() } else { 1.0 };
            let slope = (g.heights[i] - g.heights[r]) / distance;
            let law =
                (config.uplift / config.k).powf(1.0 / n) * drainage.area[i].powf(-config.m / n);
            worst = worst.max((slope / law - 1.0).abs());
            checked += 1;
        }
        assert!(checked > 1500, "{checked} cells checked");
        assert!(worst < 0.02, "n = {n}: worst relative error {worst}");
        let relief = g.heights.iter().copied().fold(f64::MIN, f64::max);
        assert!(relief > 10.0, "uplift built relief ({relief} m)");
    }
}

/// A closed basin fills with sediment: its floor rises toward its spill point and nothing
/// digs below where the basin started.
#[test]
fn a_closed_basin_fills_instead_of_deepening() {
    let bowl = |c: usize, r: usize| {
        let (x, z) = (c as f64 - 31.5, r as f64 - 31.5);
        let d2 = x * x + z * z;
        // A plateau at 100 m sloping gently to the edge, a bowl 40 m deep in its middle.
        100.0 + 0.01 * (40.0 - x.abs().max(z.abs())) - 40.0 * (-d2 / 60.0).exp()
    };
    let mut g = grid(64, 64, 30.0, bowl);
    let before = g.clone();
    let config = FluvialConfig {
        uplift: 0.0,
        diffusion: 0.0,
        years: 1e5,
        steps: 20,
        k: 1e-4,
        ..FluvialConfig::default()
    };
    stream_power(&mut g, &config, &FluvialInputs::default());
    let floor = |g: &FluvialGrid| g.heights.iter().copied().fold(f64::MAX, f64::min);
    let centre = 32 * 64 + 32;
    assert!(
        g.heights[centre] > before.heights[centre] + 1.0,
        "the floor rises: {} -> {}",
        before.heights[centre],
        g.heights[centre]
    );
    assert!(
        floor(&g) >= floor(&before),
        "nothing digs below the basin's floor"
    );
}

/// Flat ground without uplift has no slope to cut and no curvature to diffuse: it stays bit
/// for bit, through `erode` as well.
#[test]
fn a_flat_map_stays_bit_identical() {
    let mut g = grid(40, 30, 32.0, |_, _| 250.0);
    stream_power(&mut g, &FluvialConfig::default(), &FluvialInputs::default());
    assert!(g.heights.iter().all(|&h| h.to_bits() == 250f64.to_bits()));

    let region = Region::new([0.0, 0.0], 4.0, 200, 150).unwrap();
    let mut field = HeightField::new(region, vec![250.0; 200 * 150]).unwrap();
    let config = ErosionConfig {
        droplets_per_cell: 0.0,
        thermal_iterations: 0,
        fluvial: FluvialConfig::default(),
        ..ErosionConfig::default()
    };
    erode(&mut field, &config, 1, &Climate::default(), &|_| {}).unwrap();
    assert!(field
        .data()
        .iter()
        .all(|&h| h.to_bits() == 250f32.to_bits()));
}

/// A noisy plane tilted toward one edge (white noise of 2 m on a 5 % slope, full of pits):
/// the pass gathers its drainage into channels that run downhill and are cut into the slope.
/// Pit filling alone also drains it, in parallel rills; the fluvial pass concentrates the flow
/// further (D8 flow accumulation p99 above the filled plane's) and incises valleys (channel
/// cells lower than the ground beside them across the slope).
#[test]
fn a_tilted_noisy_plane_forms_channels_downhill() {
    let (w, h, cell) = (256, 256, 4.0);
    let mut rng = SplitMix64::new(3);
    let heights: Vec<f32> = (0..w * h)
        .map(|i| 0.05 * cell as f32 * (i / w) as f32 + 2.0 * rng.next_f64() as f32)
        .collect();
    let region = Region::new([0.0, 0.0], cell, w, h).unwrap();
    let before = HeightField::new(region, heights).unwrap();
    let config = ErosionConfig {
        droplets_per_cell: 0.0,
        thermal_iterations: 0,
        fluvial: FluvialConfig {
            cell: 16.0,
            // Channels from 0.005 km² on this 1 km² plane.
            channel_area: 5e3,
            ..FluvialConfig::default()
        },
        ..ErosionConfig::default()
    };
    let run = |config: &ErosionConfig| {
        let mut f = before.clone();
        erode(&mut f, config, 1, &Climate::default(), &|_| {}).unwrap();
        f
    };
    let after = run(&config);
    let mut fill_only = ErosionConfig {
        fill_pits: true,
        ..config.clone()
    };
    fill_only.fluvial.enabled = false;
    let filled = run(&fill_only);
    // Flow p99, channel cells (at least 500 cells upstream), and their mean depth below the
    // mean of the ground 8 cells to either side across the slope.
    let channels = |f: &HeightField| {
        let (acc, _) = d8(f);
        let flow = p99(acc.iter().map(|&a| a as f32).collect());
        let d = f.data();
        let depths: Vec<f32> = (0..w * h)
            .filter(|&i| acc[i] >= 500 && (8..w - 8).contains(&(i % w)))
            .map(|i| (d[i - 8] + d[i + 8]) / 2.0 - d[i])
            .collect();
        let depth = depths.iter().sum::<f32>() / depths.len().max(1) as f32;
        (flow, depths.len(), depth)
    };
    let (flow0, ch0, _) = channels(&before);
    let (flow1, ch1, depth1) = channels(&after);
    let (flow_f, _, depth_f) = channels(&filled);
    assert!(
        flow1 >= 100.0 * flow0 && flow1 > 1.2 * flow_f,
        "flow p99 {flow0} -> {flow1} (pit filling alone {flow_f})"
    );
    assert!(ch1 > 1000 && ch0 == 0, "channel cells {ch0} -> {ch1}");
    assert!(
        depth1 > 1.0 && depth1 > 2.0 * depth_f.max(0.0),
        "channels cut {depth1} m below the ground beside them (pit filling alone {depth_f} m)"
    );
    let down = d8(&after).0;
    let last_row: u32 = (0..w).map(|c| down[c]).sum();
    assert!(
        last_row as usize > w * h / 2,
        "the channels run down the slope to its foot ({last_row} cells drain through row 0)"
    );
}

#[test]
fn the_fluvial_pass_is_the_same_on_any_thread_count() {
    let (w, h) = (160, 120);
    let mut rng = SplitMix64::new(5);
    let heights: Vec<f32> = (0..w * h)
        .map(|i| (i % w) as f32 * 0.3 + 20.0 * rng.next_f64() as f32)
        .collect();
    let region = Region::new([0.0, 0.0], 4.0, w, h).unwrap();
    let config = ErosionConfig {
        fluvial: FluvialConfig::default(),
        ..ErosionConfig::default()
    };
    let run = |threads: usize| {
        let mut f = HeightField::new(region, heights.clone()).unwrap();
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| erode(&mut f, &config, 42, &Climate::default(), &|_| {}).unwrap());
        f.into_data()
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
    assert_ne!(one, heights, "erosion changed the field");
}

/// A tiled range's valleys: the fluvial pass over the range plus a margin cuts valleys into
/// the default world, reads the coarse change at its nodes as the B-spline of their neighbourhood, gives the same bytes on
/// any thread count, and erosion tiles that carry it still join without seams: two overlapping
/// grids eroded apart agree bit for bit where they overlap.
#[test]
fn a_ranges_valleys_cut_the_ground_and_join_the_tiles() {
    use landform::join::{ErosionTiles, Valleys};
    use landform::{World, WorldConfig};
    use std::sync::Arc;
    let mut config = WorldConfig::preset("default").unwrap();
    config.erosion.droplets_per_cell = 0.2;
    config.erosion.thermal_iterations = 2;
    let world = World::new(&config).unwrap();
    let (first, cells) = ([-256, 128], [768, 640]);
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| Valleys::new(&world, first, cells).unwrap())
    };
    let valleys = run(2);
    assert_eq!(valleys, run(1), "the same valleys on 1 and 2 threads");
    let step = valleys.step();
    assert_eq!(step, 8, "32 m coarse cells over 4 m ones");
    let [w, h] = valleys.nodes();
    let [k0, l0] = valleys.first_node();
    // The margin: the coarse grid reaches 16 nodes beyond the range on every side.
    assert!(k0 * step <= first[0] - 16 * step && l0 * step <= first[1] - 16 * step);
    assert!((k0 + w as i64 - 1) * step >= first[0] + cells[0] as i64 + 16 * step);
    // At a node the cubic B-spline reads the [1 4 1] / 6 average of its 3x3 neighbourhood.
    for (c, r) in [(20usize, 20usize), (40, 33), (w / 2, h / 2)] {
        let at = valleys.at((k0 + c as i64) * step, (l0 + r as i64) * step);
        let weight = |o: usize| if o == 1 { 4.0 / 6.0 } else { 1.0 / 6.0 };
        let mut expected = 0.0;
        for dr in 0..3 {
            for dc in 0..3 {
                let node = (r + dr - 1) * w + (c + dc - 1);
                expected += weight(dr) * weight(dc) * valleys.delta()[node];
            }
        }
        assert!((at - expected).abs() < 1e-9, "{at} against {expected}");
    }
    // Valleys cut: tens of metres somewhere, and more ground lowered than raised.
    let deepest = valleys.delta().iter().copied().fold(0.0, f64::min);
    let mean = valleys.delta().iter().sum::<f64>() / valleys.delta().len() as f64;
    assert!(
        deepest < -10.0 && mean < 0.0,
        "deepest {deepest} m, mean {mean} m"
    );
    // Seamless: two overlapping grids eroded apart agree where they overlap.
    let tiles = ErosionTiles::new(&world, 64, 16).with_valleys(Arc::new(valleys));
    let erode = |at: [i64; 2], n: usize| {
        let mut g = world.generate_lattice(at, config.cell, n, n).unwrap();
        tiles.erode_grid(&mut g, at).unwrap();
        g
    };
    let (a, b) = (erode([-100, 200], 150), erode([-30, 260], 150));
    for r in 0..90 {
        for c in 0..80 {
            assert_eq!(
                a.height(c + 70, r + 60).to_bits(),
                b.height(c, r).to_bits(),
                "at ({c}, {r}) of the second grid"
            );
        }
    }
    // And the valleys are in them: the same grid without them differs.
    let plain = ErosionTiles::new(&world, 64, 16);
    let mut g = world
        .generate_lattice([-100, 200], config.cell, 150, 150)
        .unwrap();
    plain.erode_grid(&mut g, [-100, 200]).unwrap();
    assert_ne!(g.heights(), a.heights());
}
