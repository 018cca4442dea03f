//! Plants, models and the textured, eroded ground, checked on real frames: a forest at walk
//! height has trees that vanish with vegetation off or density 0; a user's textured OBJ takes
//! a species' place; a missing model is reported and the default drawn; the eroded view
//! differs from the plain one and shows no sky through cracks; bad model files get one
//! message each.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use landform::{World, WorldConfig};
use landform_view::camera::{find_biome, Camera};
use landform_view::models;
use landform_view::renderer::{FrameStats, Look, Renderer};
use landform_view::streaming::{StreamSettings, Streamer};
use landform_view::vegetation::{species_draws, VegetationSettings};

use crate::render::{distance, renderer, view_bin, world};

const SIZE: (u32, u32) = (240, 135);

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("landform-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A walker's camera in `biome`, 1.8 m above the ground, looking north and a little down.
fn walker(world: &World, biome: &str) -> Camera {
    let b = world.biomes().iter().position(|x| x.name == biome).unwrap();
    let (x, z) = find_biome(world, b, (0.0, 0.0)).expect("the biome is near the origin");
    // Facing downhill (of the four quarters, where the ground 40 m ahead is lowest), so that
    // the view goes over the plants on a slope of the mountains' valleys, not into it.
    let yaw = [0.0f32, 90.0, 180.0, 270.0]
        .into_iter()
        .min_by(|&a, &b| {
            let ahead = |yaw: f32| {
                let (s, c) = f64::from(yaw.to_radians()).sin_cos();
                world.height_at(x + 40.0 * s, z - 40.0 * c)
            };
            ahead(a).total_cmp(&ahead(b))
        })
        .expect("four yaws");
    Camera::new([x, f64::from(world.height_at(x, z)) + 1.8, z], yaw, -4.0)
}

/// Loads every chunk `camera` sees and renders it with `vegetation`.
fn shot(
    r: &Renderer,
    world: &Arc<World>,
    settings: StreamSettings,
    camera: &Camera,
    vegetation: VegetationSettings,
) -> (Vec<[u8; 4]>, FrameStats, Streamer) {
    let mut s = Streamer::new(
        world.clone(),
        StreamSettings {
            uploads_per_frame: usize::MAX,
            view_distance: 1500.0,
            ..settings
        },
        2,
    );
    s.update(camera);
    let deadline = Instant::now() + Duration::from_secs(400);
    while !s.settled() {
        if s.receive(r) == 0 {
            std::thread::sleep(Duration::from_millis(2));
        }
        assert!(Instant::now() < deadline, "chunks did not load");
    }
    assert!(s.errors().is_empty(), "{:?}", s.errors());
    let scene = s.scene(vegetation);
    let (pixels, stats) = r
        .scene_to_image(SIZE, camera, &Look::default(), &scene)
        .unwrap();
    drop(scene);
    let img = pixels
        .chunks_exact(4)
        .map(|p| [p[0], p[1], p[2], p[3]])
        .collect();
    (img, stats, s)
}

fn save(img: &[[u8; 4]], name: &str) {
    image::RgbaImage::from_raw(SIZE.0, SIZE.1, img.iter().flatten().copied().collect())
        .unwrap()
        .save(std::env::temp_dir().join(name))
        .unwrap();
}

fn lower_half(img: &[[u8; 4]]) -> &[[u8; 4]] {
    &img[(SIZE.0 * SIZE.1 / 2) as usize..]
}

#[test]
fn a_forest_at_walk_height_has_trees_that_vegetation_off_and_density_zero_remove() {
    let Some(mut r) = renderer() else { return };
    let w = world();
    r.set_species(&species_draws(&w.species(), None).0);
    let cam = walker(&w, "mountains");
    let on = VegetationSettings::default();
    let (trees, stats, _) = shot(&r, &w, StreamSettings::default(), &cam, on);
    save(&trees, "landform-forest.png");
    let off = VegetationSettings {
        enabled: false,
        ..on
    };
    let (bare, bare_stats, _) = shot(&r, &w, StreamSettings::default(), &cam, off);
    assert!(stats.plants > 100, "{stats:?}");
    assert_eq!(bare_stats.plants, 0);
    assert!(
        stats.plant_draw_calls as usize <= 3 * w.species().len(),
        "one draw per species and level of detail: {stats:?}"
    );
    // Tree-coloured pixels (needle green: green above red and blue) where the bare frame has
    // none.
    let (a, b) = (lower_half(&trees), lower_half(&bare));
    let changed = a
        .iter()
        .zip(b)
        .filter(|(p, q)| distance(**p, **q) > 12.0)
        .count();
    let green = a
        .iter()
        .zip(b)
        .filter(|(p, q)| distance(**p, **q) > 12.0 && p[1] > p[0] + 8 && p[1] >= p[2])
        .count();
    let half = a.len();
    assert!(
        changed * 50 > half,
        "plants changed {changed} of {half} pixels"
    );
    assert!(green * 100 > half, "{green} tree-coloured pixels of {half}");
    let none = VegetationSettings { density: 0.0, ..on };
    let (thin, thin_stats, _) = shot(&r, &w, StreamSettings::default(), &cam, none);
    assert_eq!(thin_stats.plants, 0);
    assert!(thin == bare, "density 0 draws no plant");
}

/// Writes a 6 m cube OBJ with an MTL whose `map_Kd` is a red PNG into `dir`.
fn red_cube(dir: &Path) {
    let mut obj = String::from("mtllib cube.mtl\nusemtl red\n");
    for y in [0.0, 6.0] {
        for (x, z) in [(-3.0, -3.0), (3.0, -3.0), (3.0, 3.0), (-3.0, 3.0)] {
            obj += &format!("v {x} {y} {z}\n");
        }
    }
    obj += "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";
    for f in [
        [1, 2, 3, 4],
        [5, 8, 7, 6],
        [1, 5, 6, 2],
        [2, 6, 7, 3],
        [3, 7, 8, 4],
        [4, 8, 5, 1],
    ] {
        obj += &format!("f {}/1 {}/2 {}/3 {}/4\n", f[0], f[1], f[2], f[3]);
    }
    std::fs::write(dir.join("cube.obj"), obj).unwrap();
    std::fs::write(
        dir.join("cube.mtl"),
        "newmtl red\nKd 1 1 1\nmap_Kd red.png\n",
    )
    .unwrap();
    image::RgbaImage::from_pixel(4, 4, image::Rgba([230, 10, 10, 255]))
        .save(dir.join("red.png"))
        .unwrap();
}

fn world_with_pine_model(model: &str) -> Arc<World> {
    let mut config = WorldConfig::preset("default").unwrap();
    let mountains = config
        .biomes
        .iter_mut()
        .find(|b| b.name == "mountains")
        .unwrap();
    mountains.species[0].model = Some(model.to_string());
    Arc::new(World::new(&config).unwrap())
}

#[test]
fn a_users_textured_obj_replaces_a_species_and_a_missing_one_is_reported() {
    let Some(mut r) = renderer() else { return };
    let dir = temp_dir("cube");
    red_cube(&dir);
    let w = world_with_pine_model("cube.obj");
    let (draws, errors) = species_draws(&w.species(), Some(&dir));
    assert!(errors.is_empty(), "{errors:?}");
    assert!(draws[0].model.texture.is_some(), "map_Kd loaded");
    r.set_species(&draws);
    let cam = walker(&w, "mountains");
    let frame = |r: &Renderer, w: &Arc<World>| {
        let (img, stats, _) = shot(
            r,
            w,
            StreamSettings::default(),
            &cam,
            VegetationSettings::default(),
        );
        let red = img
            .iter()
            .filter(|p| p[0] > 120 && p[1] < 60 && p[2] < 60)
            .count();
        (img, stats, red)
    };
    let (img, stats, red) = frame(&r, &w);
    save(&img, "landform-red-cubes.png");
    assert!(stats.plants > 0 && red > 40, "{red} red pixels, {stats:?}");

    // A model that is not there: one message naming the species and the file, the default
    // pine drawn, the frame rendered.
    let w = world_with_pine_model("nowhere/tree.obj");
    let (draws, errors) = species_draws(&w.species(), Some(&dir));
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(
        errors[0].contains("mountains/pine") && errors[0].contains("tree.obj"),
        "{}",
        errors[0]
    );
    assert_eq!(draws[0].model.name, "pine");
    r.set_species(&draws);
    let (_, stats, red) = frame(&r, &w);
    assert!(stats.plants > 0 && red == 0, "{red} red pixels, {stats:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_eroded_view_differs_from_the_plain_one_and_shows_no_sky_through_the_ground() {
    let Some(r) = renderer() else { return };
    let w = world();
    // Looking steeply down from 300 m: every pixel is ground (or water), none is sky.
    let cam = Camera::new(
        [900.0, f64::from(w.height_at(900.0, 0.0)) + 300.0, 0.0],
        30.0,
        -55.0,
    );
    let plain = StreamSettings {
        plants_up_to_lod: None,
        ..StreamSettings::default()
    };
    let none = VegetationSettings {
        enabled: false,
        ..VegetationSettings::default()
    };
    let (a, _, _) = shot(&r, &w, plain, &cam, none);
    let eroded = StreamSettings {
        erosion: true,
        ..plain
    };
    let (b, _, s) = shot(&r, &w, eroded, &cam, none);
    save(&b, "landform-eroded.png");
    let (wanted, done) = s.eroded_counts();
    assert_eq!(wanted, done, "every chunk shows eroded ground");
    let d = crate::render::mean_difference(&a, &b);
    assert!(d > 1.0, "erosion changed the picture by {d}");
    // The sky at the horizon ahead, where it would show through a hole in the ground.
    let ahead = cam.forward();
    let sky = Look::default()
        .daylight()
        .sky(glam::Vec3::new(ahead.x, 0.0, ahead.z))
        .map(|c| (c.powf(1.0 / 2.2) * 255.0) as u8);
    let skyish = b
        .iter()
        .filter(|p| distance(**p, [sky[0], sky[1], sky[2], 255]) < 25.0 && p[2] > p[0] + 20)
        .count();
    assert_eq!(skyish, 0, "sky shows through {skyish} pixels");
}

/// The smallest PNG claiming `w x h` pixels (a header and no image data).
fn png_header(w: u32, h: u32) -> Vec<u8> {
    fn crc(bytes: &[u8]) -> u32 {
        let mut c = 0xFFFF_FFFFu32;
        for &b in bytes {
            c ^= u32::from(b);
            for _ in 0..8 {
                c = if c & 1 == 1 {
                    0xEDB8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
            }
        }
        !c
    }
    let mut out = vec![0x89, b'P', b'N', b'G', 0x0D, 0x0A, 0x1A, 0x0A];
    let mut ihdr = b"IHDR".to_vec();
    ihdr.extend(w.to_be_bytes());
    ihdr.extend(h.to_be_bytes());
    ihdr.extend([8, 6, 0, 0, 0]);
    out.extend(13u32.to_be_bytes());
    out.extend(&ihdr);
    out.extend(crc(&ihdr).to_be_bytes());
    out.extend(0u32.to_be_bytes());
    out.extend(b"IEND");
    out.extend(crc(b"IEND").to_be_bytes());
    out
}

#[test]
fn bad_model_files_get_one_message_each() {
    let dir = temp_dir("bad-models");
    let write = |name: &str, bytes: &[u8]| {
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    };
    std::fs::create_dir_all(dir.join("folder.obj")).unwrap();
    let cases: Vec<(PathBuf, &str)> = vec![
        (dir.join("missing.obj"), "No such file"),
        (dir.join("folder.obj"), "folder"),
        (write("empty.obj", b""), "empty"),
        (
            write("range.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"),
            "index",
        ),
        (
            write(
                "notimage.obj",
                b"mtllib n.mtl\nusemtl m\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
            ),
            "not a readable image",
        ),
        (
            write(
                "huge.obj",
                b"mtllib h.mtl\nusemtl m\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
            ),
            "larger than 8192",
        ),
        (write("model.fbx", b"binary"), "not a model"),
        (write("broken.glb", b"glTF not really"), "broken.glb"),
    ];
    std::fs::write(dir.join("n.mtl"), "newmtl m\nmap_Kd n.png\n").unwrap();
    std::fs::write(dir.join("n.png"), b"this is no picture").unwrap();
    std::fs::write(dir.join("h.mtl"), "newmtl m\nmap_Kd h.png\n").unwrap();
    std::fs::write(dir.join("h.png"), png_header(20_000, 20_000)).unwrap();
    for (path, want) in &cases {
        let err = models::load(path).expect_err("refused").to_string();
        let name = path.file_name().unwrap().to_string_lossy();
        assert!(err.contains(&*name), "{name}: {err}");
        assert!(err.contains(want), "{name}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn walking_into_a_biome_that_does_not_exist_is_refused() {
    let o = view_bin(&["--walk-in", "swamp", "--screenshot", "/dev/null"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("swamp") && err.contains("mountains"), "{err}");
}

#[test]
fn a_glb_model_loads_standing_on_its_base_in_metres() {
    // A GLB written by Landform's own exporter: a small terrain patch, as a rock would be.
    let w = world();
    let grid = w.generate(&landform::Region::new([0.0, 0.0], 1.0, 9, 9).unwrap());
    let mesh = landform::mesh::build_mesh(
        &grid,
        &w.biome_colours(),
        &landform::mesh::MeshOptions::default(),
    )
    .unwrap();
    let dir = temp_dir("glb");
    let path = dir.join("patch.glb");
    landform_io::write_glb(&path, &mesh, "patch").unwrap();
    let model = models::load(&path).unwrap();
    assert_eq!(model.lods.len(), 1);
    assert_eq!(model.lods[0].triangles(), mesh.indices().len() / 3);
    let (lo, hi) =
        model.lods[0]
            .vertices
            .iter()
            .fold(([f32::MAX; 3], [f32::MIN; 3]), |(lo, hi), v| {
                (
                    [0, 1, 2].map(|k| lo[k].min(v.position[k])),
                    [0, 1, 2].map(|k| hi[k].max(v.position[k])),
                )
            });
    assert!(lo[1].abs() < 1e-4, "stands on y = 0: {lo:?}");
    assert!(
        (lo[0] + hi[0]).abs() < 1e-3 && (lo[2] + hi[2]).abs() < 1e-3,
        "centred"
    );
    let (mlo, mhi) = mesh.bounds();
    for k in 0..3 {
        let (want, got) = (mhi[k] - mlo[k], hi[k] - lo[k]);
        assert!(
            (want - got).abs() < 1e-3,
            "metres kept on axis {k}: {want} vs {got}"
        );
    }
    assert!((model.height - (hi[1] - lo[1])).abs() < 1e-4);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_queue_holds_only_what_the_view_wants_now() {
    let w = world();
    let settings = StreamSettings {
        view_distance: 2500.0,
        erosion: true,
        ..StreamSettings::default()
    };
    let mut s = Streamer::new(w.clone(), settings, 1);
    let span = w.chunk_size() as f64 * w.config().cell;
    let near = |cam: &Camera, c: landform::ChunkCoord| {
        let (x, z) = ((f64::from(c.x) + 0.5) * span, (f64::from(c.z) + 0.5) * span);
        ((x - cam.position.x).powi(2) + (z - cam.position.z).powi(2)).sqrt() <= 2500.0
    };
    let a = Camera::new([0.0, 300.0, 0.0], 0.0, 0.0);
    s.update(&a);
    let first = s.queued();
    assert!(first.len() > 50, "{}", first.len());
    // Every plain chunk before any eroded one, each chunk at most once of each kind.
    let split = first.iter().position(|j| j.2).expect("eroded jobs");
    assert!(first[split..].iter().all(|j| j.2));
    let plain: std::collections::HashSet<_> = first[..split].iter().map(|j| j.0).collect();
    assert_eq!(plain.len(), split);
    // Moving 40 km drops every queued job of the old view.
    let b = Camera::new([40_000.0, 300.0, 0.0], 0.0, 0.0);
    s.update(&b);
    let moved = s.queued();
    assert!(!moved.is_empty());
    assert!(
        moved.iter().all(|j| near(&b, j.0)),
        "a job of the old view is still queued"
    );
    // A new colour mode queues one rebuild per chunk, not one behind another.
    s.set_settings(StreamSettings {
        color_mode: landform::mesh::ColorMode::Slope,
        ..settings
    });
    s.update(&b);
    let again = s.queued();
    assert!(
        again.len() <= moved.len() + 1,
        "{} then {}",
        moved.len(),
        again.len()
    );
}

/// A walk in the plains starts clear of the oaks: a plains spot of the default world near the
/// origin that stands inside an oak's crown moves to ground where no plant but grass reaches
/// within [`START_CLEARANCE`] of it, among the instances of the eroded chunks around it (made
/// here as the streamer makes them), still well inside the plains.
#[test]
fn a_walk_starts_clear_of_the_trees() {
    use landform::join::{Chunk, ChunkCoord, ErosionTiles};
    use landform_view::camera::{CLEAR_SEARCH, START_CLEARANCE};
    use landform_view::streaming::clear_of_plants;
    let world = world();
    let b = world
        .biomes()
        .iter()
        .position(|x| x.name == "plains")
        .unwrap();
    let inside = |x: f64, z: f64| world.sample(x, z).weights[b] >= 0.98;
    let draws = species_draws(&world.species(), None).0;
    // The plants within the clearance's reach of a point, as the streamer's chunks hold them.
    let tiles = ErosionTiles::new(&world, landform_view::streaming::EROSION_TILE, 16);
    let (n, cell) = (world.chunk_size(), world.config().cell);
    let species = world.species();
    let near = |(x, z): (f64, f64)| -> Vec<String> {
        let c = ChunkCoord::containing(x, z, n, cell);
        let mut found = Vec::new();
        for dz in -1..=1 {
            for dx in -1..=1 {
                let coord = ChunkCoord::new(c.x + dx, c.z + dz);
                let options = landform::mesh::MeshOptions::default();
                let chunk =
                    Chunk::with_instances(&world, coord, &options, Some(&tiles), &species).unwrap();
                for i in chunk.instances() {
                    let draw = &draws[usize::from(i.species)];
                    let room = f64::from(draw.model.footprint() * i.scale) + START_CLEARANCE;
                    let d = (i.position[0] - x).hypot(i.position[2] - z);
                    if !draw.grass && d <= room {
                        found.push(format!("{} at {d:.1} m", draw.name));
                    }
                }
            }
        }
        found
    };
    // The plains spot nearest the first of these places that stands among trees.
    let start = [
        (0.0, 0.0),
        (600.0, 0.0),
        (0.0, 600.0),
        (-600.0, 0.0),
        (0.0, -600.0),
    ]
    .into_iter()
    .filter_map(|from| find_biome(&world, b, from))
    .find(|&p| !near(p).is_empty())
    .expect("a plains spot among trees near the origin: this test shows the start moving");
    let spot = clear_of_plants(&world, true, &draws, start, inside).expect("chunks");
    assert!(inside(spot.0, spot.1), "{spot:?} is in the plains");
    let moved = (spot.0 - start.0).hypot(spot.1 - start.1);
    assert!(moved <= CLEAR_SEARCH + 1e-9, "moved {moved} m");
    let blocking = near(spot);
    assert!(
        blocking.is_empty(),
        "the start {spot:?} is among {blocking:?}"
    );
}

/// Plants sway with the wind and only with it: at wind 0 the clock changes no pixel; at wind 1
/// two moments differ where plants are, and the bare ground does not move.
#[test]
fn plants_sway_in_the_wind_and_stand_still_without_it() {
    let Some(mut r) = renderer() else { return };
    let w = world();
    r.set_species(&species_draws(&w.species(), None).0);
    let cam = walker(&w, "mountains");
    let on = VegetationSettings::default();
    let (_, _, s) = shot(&r, &w, StreamSettings::default(), &cam, on);
    let frame = |vegetation: VegetationSettings, look: &Look| {
        let scene = s.scene(vegetation);
        r.scene_to_image(SIZE, &cam, look, &scene).unwrap().0
    };
    let still = Look::default();
    assert_eq!(still.wind, 0.0, "no wind unless asked");
    assert!(
        frame(on, &still) == frame(on, &Look { time: 7.3, ..still }),
        "without wind the clock moves nothing"
    );
    let windy = Look { wind: 1.0, ..still };
    let (a, b) = (frame(on, &windy), frame(on, &Look { time: 1.1, ..windy }));
    let moved = a
        .chunks_exact(4)
        .zip(b.chunks_exact(4))
        .filter(|(p, q)| p != q)
        .count();
    let pixels = (SIZE.0 * SIZE.1) as usize;
    assert!(
        moved * 200 > pixels,
        "the wind moved {moved} of {pixels} pixels"
    );
    assert!(a != frame(on, &still), "the wind bends the plants");
    let bare = VegetationSettings {
        enabled: false,
        ..on
    };
    assert!(
        frame(bare, &windy) == frame(bare, &Look { time: 1.1, ..windy }),
        "the ground does not sway"
    );
}

/// Plants cast shadows on the ground: in a forest at walk height with a low sun, ground that
/// the plants do not hide (the same pixel with and without plants, shadows off) is darker with
/// plants than without them where shadows are on, and only there.
#[test]
fn plants_cast_shadows_on_the_ground() {
    let Some(mut r) = renderer() else { return };
    let w = world();
    r.set_species(&species_draws(&w.species(), None).0);
    let cam = walker(&w, "mountains");
    let on = VegetationSettings::default();
    let bare = VegetationSettings {
        enabled: false,
        ..on
    };
    let (_, _, s) = shot(&r, &w, StreamSettings::default(), &cam, on);
    let frame = |vegetation: VegetationSettings, shadows: bool| {
        let look = Look {
            sun_elevation: 20.0,
            shadows,
            ..Look::default()
        };
        let scene = s.scene(vegetation);
        r.scene_to_image(SIZE, &cam, &look, &scene).unwrap().0
    };
    let (a, b) = (frame(on, true), frame(on, false));
    let (c, d) = (frame(bare, true), frame(bare, false));
    let mut ground = 0;
    let mut shaded = 0;
    let mut shaded_without_shadows = 0;
    for i in (0..a.len()).step_by(4) {
        let luma = |img: &[u8]| img[i..i + 3].iter().map(|&v| f32::from(v)).sum::<f32>() / 3.0;
        if b[i..i + 4] != d[i..i + 4] {
            continue; // a plant covers this pixel
        }
        ground += 1;
        if luma(&a) < luma(&c) - 10.0 {
            shaded += 1;
        }
        if luma(&b) < luma(&d) - 10.0 {
            shaded_without_shadows += 1;
        }
    }
    assert!(ground > 1000, "ground in view: {ground} pixels");
    assert!(
        shaded * 100 > ground,
        "plants shade {shaded} of {ground} ground pixels"
    );
    assert_eq!(shaded_without_shadows, 0);
}
