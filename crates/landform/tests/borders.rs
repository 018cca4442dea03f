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
