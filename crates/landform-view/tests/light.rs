//! Light: sun shadows on a known hill, cascades that do not shimmer as the camera moves, the
//! sky, sunlight and fog following the time of day.

use glam::{DVec3, Vec3};
use landform_view::camera::Camera;
use landform_view::geometry::{Geometry, GpuVertex};
use landform_view::renderer::{project, sun_at, Look, Renderer};

use crate::render::{distance, renderer};

const SIZE: (u32, u32) = (320, 180);

/// Half the side of the test ground, metres.
const HALF: f32 = 1000.0;
/// The cone hill at the origin: its height and the radius of its foot, metres.
const HILL: (f32, f32) = (200.0, 200.0);

fn hill_height(x: f32, z: f32) -> f32 {
    let r = (x * x + z * z).sqrt();
    (HILL.0 * (1.0 - r / HILL.1)).max(0.0)
}

/// Flat grey ground 2 km square with a cone hill in its middle, a vertex every 10 m.
fn hill_scene() -> Geometry {
    let n = 201u32;
    let step = 2.0 * HALF / (n - 1) as f32;
    let mut vertices = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let (x, z) = (i as f32 * step - HALF, j as f32 * step - HALF);
            let d = 1.0;
            let gx = (hill_height(x + d, z) - hill_height(x - d, z)) / (2.0 * d);
            let gz = (hill_height(x, z + d) - hill_height(x, z - d)) / (2.0 * d);
            let normal = Vec3::new(-gx, 1.0, -gz).normalize();
            vertices.push(GpuVertex {
                position: [x, hill_height(x, z), z],
                normal: normal.to_array(),
                uv: [0.0, 0.0],
                color: [160, 160, 160, 255],
                materials: [0; 8],
            });
        }
    }
    let mut indices = Vec::new();
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let a = j * n + i;
            indices.extend([a, a + n, a + 1, a + 1, a + n, a + n + 1]);
        }
    }
    Geometry {
        vertices,
        indices,
        origin: DVec3::ZERO,
        bounds: (Vec3::new(-HALF, 0.0, -HALF), Vec3::new(HALF, HILL.0, HALF)),
    }
}

/// A low sun in the east: the hill's shadow falls west, about 550 m long.
fn low_sun(shadows: bool) -> Look {
    Look {
        sun_azimuth: 90.0,
        sun_elevation: 20.0,
        textured: false,
        fog_density: 0.0,
        shadows,
        ..Look::default()
    }
}

/// From the south, high, looking north and down at the hill.
fn hill_camera() -> Camera {
    Camera::new([0.0, 700.0, 1100.0], 0.0, -30.0)
}

fn render(
    r: &Renderer,
    camera: &Camera,
    look: &Look,
    scene: &landform_view::renderer::GpuMesh,
) -> Vec<[u8; 4]> {
    let (pixels, _) = r
        .render_to_image(SIZE, camera, look, std::iter::once(scene))
        .expect("frame");
    pixels
        .chunks_exact(4)
        .map(|p| [p[0], p[1], p[2], p[3]])
        .collect()
}

fn pixel(img: &[[u8; 4]], camera: &Camera, point: DVec3) -> [u8; 4] {
    let (x, y) = project(camera, SIZE, Look::default().far, point).expect("in view");
    img[(y as u32 * SIZE.0 + x as u32) as usize]
}

fn brightness(p: [u8; 4]) -> f32 {
    (f32::from(p[0]) + f32::from(p[1]) + f32::from(p[2])) / 3.0
}

/// The ground west of the hill, where its shadow falls, is darker than the same ground east
/// of it by a clear margin; with shadows off the two read the same (flat ground, one normal,
/// as far from the eye).
#[test]
fn a_low_sun_leaves_the_far_side_of_a_hill_in_shadow() {
    let Some(r) = renderer() else { return };
    let scene = r.upload_geometry(&hill_scene());
    let camera = hill_camera();
    let west = DVec3::new(-320.0, 0.0, 0.0);
    let east = DVec3::new(320.0, 0.0, 0.0);
    let on = render(&r, &camera, &low_sun(true), &scene);
    let off = render(&r, &camera, &low_sun(false), &scene);
    let (lit, shaded) = (
        brightness(pixel(&on, &camera, east)),
        brightness(pixel(&on, &camera, west)),
    );
    assert!(
        lit - shaded > 25.0 && shaded < lit * 0.8,
        "with shadows the hill's shadow reads {shaded} against the lit ground's {lit}"
    );
    let (lit_off, shaded_off) = (
        brightness(pixel(&off, &camera, east)),
        brightness(pixel(&off, &camera, west)),
    );
    assert!(
        (lit_off - shaded_off).abs() < 3.0,
        "without shadows both sides read alike: {lit_off} and {shaded_off}"
    );
    // The lit side is as bright as without shadows: no acne on open ground.
    assert!((lit - lit_off).abs() < 3.0, "{lit} against {lit_off}");
    // Beyond the shadow's reach, the ground is lit again.
    let beyond = brightness(pixel(&on, &camera, DVec3::new(-800.0, 0.0, 0.0)));
    assert!((beyond - lit).abs() < 3.0, "{beyond} against {lit}");
}

/// Two frames with the camera a few centimetres apart: at the edges of the shadow (the
/// pixels that change with shadows on and off and have a neighbour that does not), the
/// pictures differ by less than a few levels: the maps slide by whole texels, so an edge
/// stays where it is on the ground.
#[test]
fn shadow_edges_stay_put_as_the_camera_moves() {
    let Some(r) = renderer() else { return };
    let scene = r.upload_geometry(&hill_scene());
    // Near the hill's shadow, so that its edge falls in the first cascade (texels of about
    // 0.25 m): a few centimetres are a good part of a texel.
    let a = Camera::new([-300.0, 30.0, 40.0], 0.0, -30.0);
    let mut b = a;
    b.position += DVec3::new(0.031, 0.0, -0.047);
    let shadow_of = |img: &[[u8; 4]], off: &[[u8; 4]]| -> Vec<bool> {
        img.iter()
            .zip(off)
            .map(|(p, q)| distance(*p, *q) > 20.0)
            .collect()
    };
    let (on_a, off_a) = (
        render(&r, &a, &low_sun(true), &scene),
        render(&r, &a, &low_sun(false), &scene),
    );
    let on_b = render(&r, &b, &low_sun(true), &scene);
    let shadow = shadow_of(&on_a, &off_a);
    let (w, h) = (SIZE.0 as usize, SIZE.1 as usize);
    let mut edges = 0;
    let mut worst = 0.0f32;
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let i = y * w + x;
            let edge = [i - 1, i + 1, i - w, i + w]
                .iter()
                .any(|&k| shadow[k] != shadow[i]);
            if edge {
                edges += 1;
                worst = worst.max(distance(on_a[i], on_b[i]));
            }
        }
    }
    assert!(
        edges > 100,
        "the shadow has an edge in view ({edges} pixels)"
    );
    assert!(
        worst < 12.0,
        "an edge pixel changed by {worst} as the camera moved 5 cm"
    );
}

/// The time of day moves the sun and, with it, the sky, the light and the fog: at noon the sky
/// overhead is blue and the lit ground bright; just before sunset the sky at the horizon
/// towards the sun is warmer (redder against blue) and the ground darker.
#[test]
fn the_sky_and_the_light_follow_the_time_of_day() {
    let Some(r) = renderer() else { return };
    let scene = r.upload_geometry(&hill_scene());
    let at = |hours: f32| {
        let (az, el) = sun_at(hours);
        Look {
            sun_azimuth: az,
            sun_elevation: el,
            textured: false,
            ..Look::default()
        }
    };
    // Looking west, level, from above the ground's east edge: sky above, ground below.
    let camera = Camera::new([900.0, 60.0, 0.0], 270.0, 0.0);
    let noon = render(&r, &camera, &at(12.0), &scene);
    let dusk = render(&r, &camera, &at(18.75), &scene);
    let (w, h) = (SIZE.0, SIZE.1);
    let px = |img: &[[u8; 4]], x: u32, y: u32| img[(y * w + x) as usize];
    let warmth = |p: [u8; 4]| f32::from(p[0]) / f32::from(p[2]).max(1.0);
    let (top_noon, top_dusk) = (px(&noon, w / 2, 2), px(&dusk, w / 2, 2));
    assert!(
        top_noon[2] > top_noon[0] + 60,
        "blue overhead at noon: {top_noon:?}"
    );
    let (sky_noon, sky_dusk) = (px(&noon, w / 2, h / 2 - 6), px(&dusk, w / 2, h / 2 - 6));
    assert!(
        warmth(sky_dusk) > warmth(sky_noon) * 1.15,
        "the low sky towards the setting sun is warmer: {sky_dusk:?} against {sky_noon:?}"
    );
    let (ground_noon, ground_dusk) = (px(&noon, w / 2, h - 4), px(&dusk, w / 2, h - 4));
    assert!(
        brightness(ground_dusk) < brightness(ground_noon) * 0.8,
        "the ground is darker at dusk: {ground_dusk:?} against {ground_noon:?}"
    );
    let _ = top_dusk;
}

/// Ambient occlusion joins across chunk edges: two neighbouring eroded chunks, one at a
/// coarser level of detail, give every vertex of their shared edge the same occlusion; and
/// it varies over the ground (valleys see less sky).
#[test]
fn ambient_occlusion_joins_across_a_chunk_edge() {
    use landform::join::{Chunk, ChunkCoord, ErosionTiles};
    use landform::mesh::MeshOptions;
    use landform_view::occlusion::{bake, world_lattice};
    let world = crate::render::world();
    let tiles = ErosionTiles::new(&world, landform_view::streaming::EROSION_TILE, 16);
    let cell = world.config().cell;
    let baked = |coord: ChunkCoord, lod: u32| {
        let options = MeshOptions {
            lod,
            ..MeshOptions::default()
        };
        let chunk = Chunk::eroded(&world, coord, &options, &tiles).expect("chunk");
        let mut g = Geometry::from(chunk.mesh());
        bake(&mut g, cell, &world_lattice(&world));
        g
    };
    let (west, east) = (
        baked(ChunkCoord::new(0, 0), 0),
        baked(ChunkCoord::new(1, 0), 1),
    );
    let world_xz = |g: &Geometry, v: &GpuVertex| {
        let x = ((g.origin.x + f64::from(v.position[0])) / cell).round() as i64;
        let z = ((g.origin.z + f64::from(v.position[2])) / cell).round() as i64;
        (x, z, v.position[1] + g.origin.y as f32)
    };
    let edge = (world.chunk_size()) as i64;
    let mut shared = 0;
    for v in &east.vertices {
        let (x, z, y) = world_xz(&east, v);
        if x != edge {
            continue;
        }
        if let Some(w) = west.vertices.iter().find(|w| {
            let (wx, wz, wy) = world_xz(&west, w);
            wx == x && wz == z && (wy - y).abs() < 1e-3
        }) {
            assert_eq!(w.color[3], v.color[3], "at sample ({x}, {z})");
            shared += 1;
        }
    }
    assert!(shared > 50, "the chunks share {shared} edge vertices");
    let darkest = west.vertices.iter().map(|v| v.color[3]).min().unwrap();
    let brightest = west.vertices.iter().map(|v| v.color[3]).max().unwrap();
    assert!(
        brightest - darkest > 40,
        "occlusion varies over the ground: {darkest} to {brightest}"
    );
}
