//! Sea level: no plants under the sea, droplets and rivers take it as base level.

use landform::config::FluvialConfig;
use landform::erosion::fluvial::{stream_power, FluvialGrid, FluvialInputs};
use landform::erosion::{erode, Climate};
use landform::seed::SplitMix64;
use landform::{ErosionConfig, HeightField, Region, World, WorldConfig};

#[test]
fn no_plant_stands_below_the_sea() {
    let config = WorldConfig::preset("islands").unwrap();
    assert_eq!(config.sea_level, Some(0.0), "the islands have a sea");
    let area = ([0.0, 1500.0], [0.0, 1500.0]);
    let with_sea = World::new(&config).unwrap().scatter(area.0, area.1);
    let dry = WorldConfig {
        sea_level: None,
        ..config.clone()
    };
    let without = World::new(&dry).unwrap().scatter(area.0, area.1);
    let drowned = without.iter().filter(|i| i.position[1] <= 0.0).count();
    assert!(
        drowned > 20,
        "without a sea level, {drowned} plants stand below 0 m here"
    );
    assert!(
        with_sea.len() > 200,
        "{} plants on the land",
        with_sea.len()
    );
    assert!(
        with_sea.iter().all(|i| i.position[1] > 0.0),
        "a plant stands in the sea"
    );
    // The sea removes the plants that stood in it and keeps every one on land (a few more
    // stand there: candidates in the water no longer crowd out their neighbours on the shore).
    let kept = without
        .iter()
        .filter(|i| i.position[1] > 0.0)
        .filter(|i| !with_sea.contains(i))
        .count();
    assert_eq!(kept, 0, "{kept} plants on land lost to the sea");
}

/// A slope running down into the sea: droplets lay their sediment at the shore and die there,
/// so the open sea's floor is never cut and the shore gains ground; volume is still accounted
/// for to 1e-4.
#[test]
fn droplets_lay_their_sediment_where_they_reach_the_sea() {
    let (w, h, cell) = (160, 120, 2.0);
    let mut rng = SplitMix64::new(11);
    // 30 m at the top row falling to -30 m at the bottom, with a little noise.
    let heights: Vec<f32> = (0..w * h)
        .map(|i| 30.0 - 60.0 * (i / w) as f32 / (h - 1) as f32 + rng.next_f64() as f32)
        .collect();
    let region = Region::new([0.0, 0.0], cell, w, h).unwrap();
    let field = HeightField::new(region, heights).unwrap();
    let mut config = ErosionConfig {
        droplets_per_cell: 3.0,
        thermal_iterations: 0,
        fill_after: false,
        ..ErosionConfig::default()
    };
    config.fluvial.enabled = false;
    let climate = Climate {
        sea_level: Some(0.0),
        ..Climate::default()
    };
    let mut eroded = field.clone();
    let maps = erode(&mut eroded, &config, 5, &climate, &|_| {}).unwrap();
    // Rows whose ground lies more than a brush and a step below the sea (-3 m and lower).
    let deep = |i: usize| field.data()[i] < -3.0 - 2.0 * 5.0;
    let cut = (0..w * h)
        .filter(|&i| deep(i) && maps.eroded[i] > 0.0)
        .count();
    assert_eq!(cut, 0, "the open sea's floor is cut in {cut} cells");
    let shore_gain: f32 = (0..w * h)
        .filter(|&i| (-3.0..0.0).contains(&field.data()[i]))
        .map(|i| maps.deposited[i])
        .sum();
    assert!(
        shore_gain > 1.0,
        "sediment settles at the shore: {shore_gain} m"
    );
    let s = maps.stats;
    let removed = field.volume() - eroded.volume();
    assert!(
        (removed - s.lost).abs() <= 1e-4 * s.eroded.max(1.0),
        "removed {removed} m3, lost {} m3",
        s.lost
    );
    // Without the sea the same droplets run on down the slope and cut it.
    let mut open = field.clone();
    let maps = erode(&mut open, &config, 5, &Climate::default(), &|_| {}).unwrap();
    let cut = (0..w * h)
        .filter(|&i| deep(i) && maps.eroded[i] > 0.0)
        .count();
    assert!(
        cut > 100,
        "without a sea the droplets cut {cut} cells down there"
    );
}

/// The fluvial pass keeps the sea's floor and ends its rivers at the coast.
#[test]
fn the_fluvial_pass_ends_rivers_at_the_sea() {
    let (w, h) = (64, 48);
    let mut rng = SplitMix64::new(2);
    let mut g = FluvialGrid {
        w,
        h,
        cell: 50.0,
        heights: (0..w * h)
            .map(|i| 200.0 - 400.0 * (i / w) as f64 / (h - 1) as f64 + 5.0 * rng.next_f64())
            .collect(),
    };
    let before = g.clone();
    let config = FluvialConfig {
        uplift: 1e-3,
        ..FluvialConfig::default()
    };
    let drainage = stream_power(
        &mut g,
        &config,
        &FluvialInputs {
            sea_level: Some(0.0),
            ..FluvialInputs::default()
        },
    );
    for i in 0..w * h {
        if before.heights[i] <= 0.0 {
            assert_eq!(g.heights[i], before.heights[i], "the sea floor stays");
            assert_eq!(drainage.receiver[i], i, "the sea is an outlet");
        }
    }
    let land_changed = (0..w * h)
        .filter(|&i| before.heights[i] > 10.0 && g.heights[i] != before.heights[i])
        .count();
    assert!(
        land_changed > 500,
        "the land is worked ({land_changed} cells)"
    );
}
