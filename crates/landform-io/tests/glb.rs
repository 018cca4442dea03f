//! Every GLB Landform writes passes the Khronos glTF validator with no errors and no warnings,
//! and reads back through the `gltf` crate with the same positions.
//!
//! The validator runs under Node.js from `tools/gltf-validator` (`npm ci` there). Where it is
//! missing the validator test says so and skips, unless `LANDFORM_REQUIRE_VALIDATOR=1` (set by
//! `.ci/run`), which makes a missing validator a failure.

use std::path::{Path, PathBuf};
use std::process::Command;

use landform::mesh::{ColorMode, Mesh, MeshOptions, Shading, Winding};
use landform::{Region, World, WorldConfig};
use landform_io::{write_glb, write_obj};

fn world() -> World {
    World::new(&WorldConfig::preset("default").unwrap()).unwrap()
}

fn validator_script() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tools/gltf-validator");
    let ready = dir.join("node_modules/gltf-validator").is_dir()
        && Command::new("node")
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success());
    if ready {
        Some(dir.join("validate.mjs"))
    } else if std::env::var("LANDFORM_REQUIRE_VALIDATOR").as_deref() == Ok("1") {
        panic!("the glTF validator is required but missing: run `npm ci` in tools/gltf-validator");
    } else {
        eprintln!("SKIPPED: glTF validator not installed (npm ci in tools/gltf-validator)");
        None
    }
}

/// Meshes across sizes, colour modes, levels of detail, windings and shadings.
fn meshes() -> Vec<(String, Mesh)> {
    let w = world();
    let mut out = Vec::new();
    let cases: [(usize, f64, u32, Winding, Shading, bool, ColorMode); 8] = [
        (
            2,
            4.0,
            0,
            Winding::Ccw,
            Shading::Smooth,
            false,
            ColorMode::BiomeBlend,
        ),
        (
            17,
            4.0,
            0,
            Winding::Ccw,
            Shading::Smooth,
            false,
            ColorMode::HeightBands,
        ),
        (
            65,
            8.0,
            1,
            Winding::Ccw,
            Shading::Smooth,
            true,
            ColorMode::DominantBiome,
        ),
        (
            129,
            16.0,
            2,
            Winding::Ccw,
            Shading::Flat,
            true,
            ColorMode::BlendZones,
        ),
        (
            33,
            2.0,
            0,
            Winding::Ccw,
            Shading::Flat,
            false,
            ColorMode::Dominant75,
        ),
        (
            257,
            16.0,
            3,
            Winding::Ccw,
            Shading::Smooth,
            true,
            ColorMode::Purity,
        ),
        (
            100,
            4.0,
            0,
            Winding::Ccw,
            Shading::Smooth,
            false,
            ColorMode::Slope,
        ),
        (
            513,
            8.0,
            0,
            Winding::Ccw,
            Shading::Smooth,
            false,
            ColorMode::BiomeBlend,
        ),
    ];
    for (size, cell, lod, winding, shading, skirts, color_mode) in cases {
        let region = Region::new([-1500.0, 800.0], cell, size, size).expect("valid region");
        let options = MeshOptions {
            lod,
            winding,
            shading,
            skirts,
            color_mode,
            ..Default::default()
        };
        let name = format!(
            "{size}-lod{lod}-{winding:?}-{shading:?}-{}",
            color_mode.name()
        );
        out.push((name, w.mesh(&region, &options).unwrap()));
    }
    out
}

#[test]
fn every_glb_passes_the_khronos_validator() {
    let Some(script) = validator_script() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let mut paths = Vec::new();
    for (name, mesh) in meshes() {
        let path = dir.path().join(format!("{name}.glb"));
        write_glb(&path, &mesh, &name).unwrap();
        paths.push(path);
    }
    let out = Command::new("node")
        .arg(&script)
        .args(&paths)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let reports: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(reports.len(), paths.len());
    for r in &reports {
        assert_eq!(r["errors"], 0, "{r}");
        assert_eq!(r["warnings"], 0, "{r}");
    }
    eprintln!(
        "validated {} GLB files: 0 errors, 0 warnings",
        reports.len()
    );
}

#[test]
fn glb_reads_back_with_the_same_positions_and_indices() {
    let dir = tempfile::tempdir().unwrap();
    for (name, mesh) in meshes().into_iter().take(6) {
        let path = dir.path().join("t.glb");
        write_glb(&path, &mesh, &name).unwrap();
        let (doc, buffers, _) = gltf::import(&path).unwrap();
        let node = doc.nodes().next().unwrap();
        let t = node.transform().decomposed().0;
        let o = mesh.origin();
        assert_eq!(t, [o[0] as f32, o[1] as f32, o[2] as f32]);
        let prim = doc.meshes().next().unwrap().primitives().next().unwrap();
        let reader = prim.reader(|b| Some(&buffers[b.index()]));
        let positions: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
        let expected: Vec<[f32; 3]> = mesh.vertices().iter().map(|v| v.position).collect();
        assert!(positions == expected, "{name}: positions differ");
        let normals: Vec<[f32; 3]> = reader.read_normals().unwrap().collect();
        assert!(normals
            .iter()
            .zip(mesh.vertices())
            .all(|(n, v)| *n == v.normal));
        let indices: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
        assert!(indices == mesh.indices(), "{name}: indices differ");
        // COLOR_0 is linear (glTF 2.0, 3.7.2.1): the mesh's sRGB bytes decoded, in u16.
        let colours: Vec<[u16; 4]> = reader.read_colors(0).unwrap().into_rgba_u16().collect();
        for (c, v) in colours.iter().zip(mesh.vertices()) {
            for (&got, &srgb) in c.iter().zip(&v.color).take(3) {
                let s = f64::from(srgb) / 255.0;
                let linear = if s <= 0.04045 {
                    s / 12.92
                } else {
                    ((s + 0.055) / 1.055).powf(2.4)
                };
                let got = f64::from(got) / 65535.0;
                assert!((got - linear).abs() < 1e-4, "{name}: {got} for sRGB {srgb}");
            }
            assert_eq!(c[3], 65535);
        }
    }
}

/// Issue 12 (24): glTF's front faces are counter-clockwise; a clockwise mesh is refused rather
/// than written as a GLB that renders inside out.
#[test]
fn a_clockwise_mesh_is_refused_for_glb() {
    let region = Region::new([0.0, 0.0], 4.0, 9, 9).expect("valid region");
    let options = MeshOptions {
        winding: Winding::Cw,
        ..Default::default()
    };
    let mesh = world().mesh(&region, &options).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let err = write_glb(&dir.path().join("cw.glb"), &mesh, "cw").unwrap_err();
    assert!(
        err.is_input() && err.to_string().contains("counter-clockwise"),
        "{err}"
    );
}

#[test]
fn obj_has_every_vertex_and_face() {
    let dir = tempfile::tempdir().unwrap();
    let (_, mesh) = meshes().swap_remove(1);
    write_obj(dir.path(), "terrain", &mesh).unwrap();
    let text = std::fs::read_to_string(dir.path().join("terrain.obj")).unwrap();
    let count = |p: &str| text.lines().filter(|l| l.starts_with(p)).count();
    assert_eq!(count("v "), mesh.vertices().len());
    assert_eq!(count("vt "), mesh.vertices().len());
    assert_eq!(count("vn "), mesh.vertices().len());
    assert_eq!(count("f "), mesh.indices().len() / 3);
    assert!(text.contains("mtllib terrain.mtl"));
    assert!(dir.path().join("terrain.mtl").is_file());
    // Positions are in world metres: the first vertex is the region's first sample.
    let first: Vec<f64> = text.lines().find(|l| l.starts_with("v ")).unwrap()[2..]
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    assert_eq!((first[0], first[2]), (-1500.0, 800.0));
}
