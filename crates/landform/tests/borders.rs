//! Border metrics on fields with known answers: one biome has no blend zone; two biomes with a
//! cliff planted in their blend zone are found there, to the cell, and scored as a wall.

use landform::analyze::{border_class, borders, BorderClass};

#[test]
fn a_single_biome_has_no_blend_zone() {
    let (w, h) = (64, 48);
    let heights: Vec<f32> = (0..w * h).map(|i| (i % w) as f32 * 0.3).collect();
    let r = borders(&heights, &[vec![1.0; w * h]], w, h, 4.0);
    assert!(r.pairs.is_empty() && r.worst.is_empty());
    assert!(r.classes.iter().all(|c| *c == BorderClass::Interior(0)));
    let slope = 0.3f32.atan2(4.0).to_degrees();
    assert!((r.interiors[0].slope_p99 - slope).abs() < 1e-3);
    assert!(r.interiors[0].laplacian_p99 < 1e-4);
}

#[test]
fn a_cliff_planted_in_the_blend_zone_is_found_within_a_cell() {
    let (w, h, cell) = (200, 120, 4.0);
    // Biome 0 left of column 60, biome 1 right of column 140, a linear blend between; ground
    // rising gently everywhere, with a 20 m cliff between columns 101 and 102.
    let weight0 = |c: usize| ((140.0 - c as f32) / 80.0).clamp(0.0, 1.0);
    let weights = vec![
        (0..w * h).map(|i| weight0(i % w)).collect::<Vec<f32>>(),
        (0..w * h).map(|i| 1.0 - weight0(i % w)).collect(),
    ];
    let heights: Vec<f32> = (0..w * h)
        .map(|i| {
            let (c, r) = (i % w, i / w);
            let cliff = if c >= 102 { 20.0 } else { 0.0 };
            0.05 * c as f32 + 0.02 * r as f32 + cliff
        })
        .collect();
    assert_eq!(border_class(&weights, 100), BorderClass::Zone(0, 1));
    assert_eq!(border_class(&weights, 10), BorderClass::Interior(0));
    let r = borders(&heights, &weights, w, h, cell);
    assert_eq!(r.pairs.len(), 1);
    let pair = r.pairs[0];
    assert_eq!((pair.a, pair.b), (0, 1));
    assert!(pair.slope_score > 1.0 && !pair.meets_goal(), "{pair:?}");
    let worst = r.worst[0];
    assert_eq!(worst.pair, (0, 1));
    assert!(
        worst.cell.0.abs_diff(101) <= 1,
        "the worst place {:?} is on the cliff",
        worst.cell
    );
    // Interiors are gentle: the cliff is what the zone is scored on.
    assert!(r.interiors.iter().all(|i| i.slope_p99 < 2.0));
}

/// The default preset meets issue 13's goal on the world (1024x1024 samples of 4 m):
/// every blend zone with enough cells, and the junctions, no steeper and no rougher than the
/// rougher interior they join, slope p99 and |Laplacian| p99; and the biomes keep their looks:
/// each interior's slope p99 within 10 % of what the first document's blend (`heights`) gives,
/// and no interior rougher than it by more than 10 % (the interiors are smoother: the heights
/// blend's interiors reach into the foot of its walls). A change that brings the walls back
/// fails here.
#[test]
fn the_default_preset_meets_the_border_goal() {
    use landform::config::BlendMethod;
    use landform::{Region, World, WorldConfig};
    let region = Region::new([0.0, 0.0], 4.0, 1024, 1024).expect("valid region");
    let report = |config: &WorldConfig| {
        let grid = World::new(config).expect("valid").generate(&region);
        borders(grid.heights(), grid.weights(), 1024, 1024, 4.0)
    };
    let config = WorldConfig::preset("default").unwrap();
    assert_eq!(config.blend.method, BlendMethod::Adaptive);
    let r = report(&config);
    let counted: Vec<_> = r.pairs.iter().filter(|p| p.zone.counts()).collect();
    assert!(
        counted.len() >= 4,
        "the default world's four pairs: {counted:?}"
    );
    for p in &counted {
        assert!(
            p.meets_goal(),
            "zone {}-{}: slope {:.2}x, |Laplacian| {:.2}x its rougher interior",
            p.a,
            p.b,
            p.slope_score,
            p.laplacian_score
        );
    }
    let junction = r.junction.expect("the default world has junctions");
    assert!(
        junction.zone.counts() && junction.meets_goal(),
        "{junction:?}"
    );
    let mut heights = config.clone();
    heights.blend.method = BlendMethod::Heights;
    let before = report(&heights);
    // The first document's blend fails the goal on this world (the table): the test
    // would hold nothing if it passed.
    assert!(before
        .pairs
        .iter()
        .any(|p| p.zone.counts() && !p.meets_goal()));
    for (b, (now, then)) in r.interiors.iter().zip(&before.interiors).enumerate() {
        assert!(now.counts() && then.counts(), "biome {b} keeps an interior");
        let slope = now.slope_p99 / then.slope_p99;
        assert!(
            (0.9..=1.1).contains(&slope),
            "biome {b}: interior slope p99 {} against {} with heights",
            now.slope_p99,
            then.slope_p99
        );
        assert!(
            now.laplacian_p99 <= 1.1 * then.laplacian_p99,
            "biome {b}: interior |Laplacian| p99 {} against {} with heights",
            now.laplacian_p99,
            then.laplacian_p99
        );
    }
}

/// A cell where a third biome has weight is a junction, scored against the rougher interior of
/// every biome present there.
#[test]
fn a_third_biome_makes_a_junction() {
    let weights = vec![vec![0.5f32], vec![0.45], vec![0.05]];
    assert_eq!(border_class(&weights, 0), BorderClass::Junction);
    let weights = vec![vec![0.5f32], vec![0.5], vec![0.0]];
    assert_eq!(border_class(&weights, 0), BorderClass::Zone(0, 1));
}
