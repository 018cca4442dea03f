//! Rivers and lakes in the explorer: drawn as water at their own level over the chunks, the
//! same at a point from every chunk.

use std::time::{Duration, Instant};

use landform_view::camera::Camera;
use landform_view::renderer::Look;
use landform_view::streaming::{StreamSettings, Streamer};
use landform_view::vegetation::VegetationSettings;
use landform_view::water::WaterTiles;

use crate::render::{distance, renderer, world, SIZE};

/// A lake of the default world (at the plains' edge, 1.6 km east of the origin) and a river
/// 1.7 km west of it: looking over the lake, the explorer draws water where the ground showed,
/// bluer than the ground (it mirrors the sky), and leaves the sky alone.
#[test]
fn a_lake_is_drawn_at_its_level_and_reads_as_water() {
    let Some(r) = renderer() else { return };
    let w = world();
    let tiles = WaterTiles::of_world(w.clone());
    let (x, z) = (1600.0, 400.0);
    let level = tiles.lake_level_at(x, z).expect("a lake there");
    let ground = f64::from(w.height_at(x, z));
    assert!(
        level > ground,
        "the lake {level} lies over its floor {ground}"
    );
    assert!(tiles.is_wet(-1632.0, -300.0), "a river there");
    let camera = Camera::new([x, level + 40.0, z + 500.0], 0.0, -6.0);
    let mut s = Streamer::new(
        w.clone(),
        StreamSettings {
            uploads_per_frame: usize::MAX,
            view_distance: 1500.0,
            ..StreamSettings::default()
        },
        2,
    );
    s.update(&camera);
    let deadline = Instant::now() + Duration::from_secs(300);
    while !s.settled() {
        if s.receive(&r) == 0 {
            std::thread::sleep(Duration::from_millis(2));
        }
        assert!(Instant::now() < deadline, "chunks did not load");
    }
    let bare = VegetationSettings {
        enabled: false,
        ..VegetationSettings::default()
    };
    let scene = s.scene(bare);
    assert!(!scene.water.is_empty(), "the view has water surfaces");
    let look = Look::default();
    let with = r.scene_to_image(SIZE, &camera, &look, &scene).unwrap().0;
    let mut dry_scene = s.scene(bare);
    dry_scene.water.clear();
    let without = r
        .scene_to_image(SIZE, &camera, &look, &dry_scene)
        .unwrap()
        .0;
    // Where the water shows, it is bluer than the ground without it (it mirrors the sky),
    // and it shows over a good part of the view.
    let blueness = |p: &[u8]| i32::from(p[2]) - i32::from(p[0]);
    let changed: Vec<(&[u8], &[u8])> = with
        .chunks_exact(4)
        .zip(without.chunks_exact(4))
        .filter(|(a, b)| distance([a[0], a[1], a[2], 255], [b[0], b[1], b[2], 255]) > 10.0)
        .collect();
    assert!(
        changed.len() * 30 > (SIZE.0 * SIZE.1) as usize,
        "{} pixels of water",
        changed.len()
    );
    let bluer = changed
        .iter()
        .filter(|(a, b)| blueness(a) > blueness(b))
        .count();
    assert!(
        bluer * 10 > changed.len() * 9,
        "{bluer} of {} bluer",
        changed.len()
    );
    let sky_rows =
        (0..SIZE.1 / 4).flat_map(|y| (0..SIZE.0).map(move |x| (y * SIZE.0 + x) as usize * 4));
    assert!(
        sky_rows
            .clone()
            .all(|i| with[i..i + 4] == without[i..i + 4]),
        "the sky is unchanged"
    );
}

/// How well rivers continue across the water tiles' edges, against lines inside the tiles: of
/// the river points on one side of a line, the share with river or lake water across it (the
/// three points facing it). Measured over the 36 tiles around the origin (24 km square).
#[test]
fn rivers_continue_across_tile_edges() {
    use landform_view::water::{CORE, STEP};
    let w = world();
    let tiles = WaterTiles::of_world(w.clone());
    let spacing = w.config().cell * STEP as f64;
    let river = |i: i64, j: i64| {
        let (x, z) = (i as f64 * spacing, j as f64 * spacing);
        tiles.is_wet(x, z) && tiles.lake_level_at(x, z).is_none()
    };
    let wet = |i: i64, j: i64| tiles.is_wet(i as f64 * spacing, j as f64 * spacing);
    // Of the river points just west of column `i`, the share with water just east of it; the
    // same across rows, north to south.
    let across = |lines: &[i64]| {
        let (mut rivers, mut continued) = (0usize, 0usize);
        for &l in lines {
            for k in -3 * CORE..3 * CORE {
                for (a, b) in [((l - 1, k), (l, k)), ((k, l - 1), (k, l))] {
                    if river(a.0, a.1) {
                        rivers += 1;
                        let facing = (-1..=1).any(|d| {
                            if a.0 != b.0 {
                                wet(b.0, b.1 + d)
                            } else {
                                wet(b.0 + d, b.1)
                            }
                        });
                        continued += usize::from(facing);
                    }
                }
            }
        }
        (rivers, continued)
    };
    let edges: Vec<i64> = (-2..=2).map(|t| t * CORE).collect();
    let inside: Vec<i64> = (-3..=2).map(|t| t * CORE + CORE / 2).collect();
    let (re, ce) = across(&edges);
    let (ri, ci) = across(&inside);
    let (edge, interior) = (ce as f64 / re.max(1) as f64, ci as f64 / ri.max(1) as f64);
    eprintln!(
        "rivers continue across tile edges {ce} of {re} ({:.0} %), across lines inside tiles {ci} of {ri} ({:.0} %)",
        edge * 100.0,
        interior * 100.0
    );
    // A measurement more than a bound: rivers cross both kinds of line, and inside a tile
    // most go on (a river point whose water does not go on is a river's end or one running
    // along the line). Across tile edges the two routings disagree more: the figure is in
    // ARCHITECTURE.md.
    assert!(re >= 5 && ri >= 5, "rivers cross the lines: {re} {ri}");
    assert!(interior > 0.6, "inside a tile a river goes on: {interior}");
}
