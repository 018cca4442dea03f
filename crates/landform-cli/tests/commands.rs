//! The `landform` commands end to end at small sizes: what they write.

use crate::util::{
    assert_refused, decode, landform, landform_ok, landform_to, read_png16, read_rgba, stderr,
};

#[test]
fn generate_writes_every_file_consistently() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("world");
    landform_ok(
        "generate --size 48x32 --cell 16 --origin -200,300 --seed 5",
        &out,
    );
    for name in [
        "heightmap.png",
        "heightmap.r16",
        "elevation.png",
        "temperature.png",
        "humidity.png",
        "erosion.png",
        "biome.png",
        "splat.png",
        "relief.png",
        "world.json",
        "weight_mountains.png",
        "weight_desert.png",
        "weight_volcanic.png",
        "weight_plains.png",
    ] {
        assert!(out.join(name).is_file(), "{name} missing");
    }
    let (w, h, png16) = read_png16(&out.join("heightmap.png"));
    assert_eq!((w, h), (48, 32));
    let raw = std::fs::read(out.join("heightmap.r16")).unwrap();
    let r16: Vec<u16> = raw
        .chunks_exact(2)
        .map(|b| u16::from_le_bytes([b[0], b[1]]))
        .collect();
    assert_eq!(png16, r16, "PNG and r16 hold the same heights");
    assert_eq!(*r16.iter().min().unwrap(), 0);
    assert_eq!(*r16.iter().max().unwrap(), 65535);

    let rgba = read_rgba(&out.join("splat.png"));
    for px in rgba.chunks_exact(4) {
        assert_eq!(px.iter().map(|&v| u32::from(v)).sum::<u32>(), 255);
    }

    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("world.json")).unwrap()).unwrap();
    assert_eq!(meta["seed"], 5);
    assert_eq!(meta["size"], serde_json::json!([48, 32]));
    assert_eq!(meta["cell"], 16.0);
    assert_eq!(meta["origin"], serde_json::json!([-200.0, 300.0]));
    assert_eq!(meta["biomes"].as_array().unwrap().len(), 4);
    assert_eq!(meta["biomes"][0]["splat_channel"], "splat.png:R");
    assert_eq!(meta["config_digest"].as_str().unwrap().len(), 64);
    let (lo, hi) = (
        meta["height_range"]["min"].as_f64().unwrap(),
        meta["height_range"]["max"].as_f64().unwrap(),
    );
    assert!(lo < hi);

    // The heights in the files are the library's heights, to within one 16-bit step.
    let config = landform::WorldConfig {
        seed: 5,
        ..landform::WorldConfig::preset("default").unwrap()
    };
    let world = landform::World::new(&config).unwrap();
    let step = (hi - lo) / 65535.0;
    for (i, &q) in r16.iter().enumerate() {
        let (c, r) = (i % 48, i / 48);
        let metres = f64::from(world.height_at(-200.0 + c as f64 * 16.0, 300.0 + r as f64 * 16.0));
        let decoded = lo + f64::from(q) * step;
        assert!((metres - decoded).abs() <= step * 0.51 + 1e-4, "sample {i}");
    }

    // Same command, same bytes.
    let again = dir.path().join("again");
    let o = landform_to(
        "generate --size 48x32 --cell 16 --origin -200,300 --seed 5",
        &again,
    );
    assert!(o.status.success());
    for name in ["heightmap.r16", "splat.png", "relief.png", "biome.png"] {
        assert_eq!(
            std::fs::read(out.join(name)).unwrap(),
            std::fs::read(again.join(name)).unwrap()
        );
    }
    // Nothing but the outputs is left beside them.
    let mut names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, ["again", "world"]);
}

#[test]
fn bad_input_exits_2_with_one_message_and_no_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    let cfg = dir.path().join("bad.toml");
    let c = cfg.to_str().unwrap();
    let default = landform::WorldConfig::preset_text("default").unwrap();

    std::fs::write(&cfg, "seed = 1\ncell = = 4\n").unwrap();
    assert_refused(
        &["generate", "--config", c, "--out", o],
        "line 2, column 8",
        &out,
    );

    std::fs::write(
        &cfg,
        default.replacen(
            "octaves = 7, persistence = 0.48",
            "octaves = 0, persistence = 0.48",
            1,
        ),
    )
    .unwrap();
    assert_refused(
        &["generate", "--config", c, "--out", o],
        "biome[0].noise.octaves",
        &out,
    );

    std::fs::write(&cfg, default.replacen("scale = 900.0", "scale = nan", 1)).unwrap();
    assert_refused(
        &["generate", "--config", c, "--out", o],
        "biome[0].noise.scale",
        &out,
    );

    std::fs::write(
        &cfg,
        default.replacen("seed = 2026", "seed = 2026\nsed = 1", 1),
    )
    .unwrap();
    assert_refused(&["generate", "--config", c, "--out", o], "sed", &out);

    assert_refused(
        &["generate", "--config", "/nonexistent/x.toml", "--out", o],
        "cannot read",
        &out,
    );
    for (args, needle) in [
        (&["generate", "--preset", "nope"][..], "unknown preset"),
        (&["generate", "--size", "0"], "--size"),
        (&["generate", "--cell", "-1", "--size", "8"], "cell"),
        (&["generate", "--origin", "nan,0"], "--origin"),
    ] {
        assert_refused(&[args, &["--out", o]].concat(), needle, &out);
    }
    assert_refused(&["generate", "--size", "100000", "--out", o], "GiB", &out);
}

#[test]
fn preset_list_and_show() {
    let o = landform(&["preset", "list"]);
    assert!(o.status.success());
    let list = String::from_utf8(o.stdout).unwrap();
    assert!(
        list.contains("default") && list.contains("islands"),
        "{list}"
    );
    let o = landform(&["preset", "show", "islands"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    landform::WorldConfig::from_toml_str(&text).unwrap();
    let o = landform(&["preset", "show", "nope"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn generate_with_erosion_writes_masks_and_changes_the_heights() {
    let dir = tempfile::tempdir().unwrap();
    let (plain, eroded) = (dir.path().join("plain"), dir.path().join("eroded"));
    let args = [
        "generate", "--size", "96x80", "--cell", "8", "--origin", "0,2900",
    ];
    let o = landform(&[&args[..], &["--out", plain.to_str().unwrap()]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let o = landform(&[&args[..], &["--erosion", "--out", eroded.to_str().unwrap()]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    for name in [
        "erosion_mask.png",
        "deposition_mask.png",
        "flow_map.png",
        "rivers.png",
    ] {
        let (w, h, values) = read_png16(&eroded.join(name));
        assert_eq!((w, h), (96, 80));
        assert!(values.iter().any(|&v| v > 0), "{name} is empty");
        assert!(!plain.join(name).exists());
    }
    // The river map decodes to upstream areas: every cell at least its own 64 m2, the largest
    // river carrying a good share of the map (every cell drains to the edge after erosion).
    let (_, _, rivers) = read_png16(&eroded.join("rivers.png"));
    let area = |v: u16| 10f64.powf(12.0 * f64::from(v) / 65535.0);
    let least = rivers.iter().copied().min().unwrap();
    let most = rivers.iter().copied().max().unwrap();
    assert!((area(least) / 64.0 - 1.0).abs() < 0.01, "{}", area(least));
    assert!(
        area(most) > 0.05 * 96.0 * 80.0 * 64.0,
        "largest upstream area {} m2",
        area(most)
    );
    let (info, wet) = decode(&eroded.join("wetness.png"));
    assert_eq!(
        (info.width, info.height, info.bit_depth),
        (96, 80, png::BitDepth::Eight)
    );
    assert!(wet.contains(&0) && wet.iter().any(|&v| v > 128));
    assert_ne!(
        std::fs::read(plain.join("heightmap.r16")).unwrap(),
        std::fs::read(eroded.join("heightmap.r16")).unwrap()
    );
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(eroded.join("world.json")).unwrap()).unwrap();
    assert_eq!(meta["erosion"]["droplets"], 96 * 80);
    assert!(meta["erosion"]["eroded_m3"].as_f64().unwrap() > 0.0);
    assert!(meta["erosion"]["droplets_per_second"].as_f64().unwrap() > 0.0);
}

/// The islands' sea: recorded in world.json and terrain.json, and drawn in the relief over
/// the ground below it and nowhere else.
#[test]
fn the_sea_level_is_recorded_and_drawn_in_the_relief() {
    let dir = tempfile::tempdir().unwrap();
    let (sea, dry) = (dir.path().join("sea"), dir.path().join("dry"));
    let args = [
        "generate", "--preset", "islands", "--size", "200", "--cell", "20",
    ];
    let o = landform(&[&args[..], &["--out", sea.to_str().unwrap()]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let o = landform(
        &[
            &args[..],
            &["--set", "sea_level=-10000", "--out", dry.to_str().unwrap()],
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(sea.join("world.json")).unwrap()).unwrap();
    assert_eq!(meta["sea_level"], 0.0);
    let (lo, hi) = (
        meta["height_range"]["min"].as_f64().unwrap(),
        meta["height_range"]["max"].as_f64().unwrap(),
    );
    let (_, _, q) = read_png16(&sea.join("heightmap.png"));
    let height = |v: u16| lo + (hi - lo) * f64::from(v) / 65535.0;
    let rgb = |d: &std::path::Path| decode(&d.join("relief.png")).1;
    let (wet, dry) = (rgb(&sea), rgb(&dry));
    let (mut under, mut blue) = (0, 0);
    for (i, &v) in q.iter().enumerate() {
        let (a, b) = (&wet[3 * i..3 * i + 3], &dry[3 * i..3 * i + 3]);
        let h = height(v);
        if h > 0.5 {
            assert_eq!(a, b, "dry land at {h} m is drawn as without a sea");
        } else if h < -0.5 {
            under += 1;
            blue += usize::from(a[2] > a[0] + 40 && a[2] > a[1]);
        }
    }
    assert!(under > 1000, "{under} samples under the sea");
    assert_eq!(blue, under, "every sample under the sea is blue");
    let o = landform(&[
        "export",
        "--preset",
        "islands",
        "--size",
        "65",
        "--cell",
        "20",
        "--out",
        dir.path().join("ex").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("ex/terrain.json")).unwrap())
            .unwrap();
    assert_eq!(meta["sea_level"], 0.0);
}

#[test]
fn export_writes_every_format_with_metadata() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ex");
    landform_ok(
        "export --size 33 --cell 8 --lod 1 --skirts --color-mode height-bands",
        &out,
    );
    for name in [
        "terrain.glb",
        "terrain.obj",
        "terrain.mtl",
        "heightmap.png",
        "heightmap.r16",
        "splat.png",
        "terrain.json",
    ] {
        assert!(out.join(name).is_file(), "{name} missing");
    }
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("terrain.json")).unwrap()).unwrap();
    assert_eq!(meta["mesh"]["vertices"].as_u64().unwrap(), 17 * 17 + 4 * 17);
    assert_eq!(meta["mesh"]["color_mode"], "height-bands");
    assert!(meta["height_range"]["max"].as_f64() > meta["height_range"]["min"].as_f64());
    let (w, h, _) = read_png16(&out.join("heightmap.png"));
    assert_eq!((w, h), (33, 33));

    let only = dir.path().join("only");
    landform_ok("export --size 9 --format glb,r16", &only);
    assert!(only.join("terrain.glb").is_file() && only.join("heightmap.r16").is_file());
    assert!(!only.join("terrain.obj").exists() && !only.join("splat.png").exists());

    let bad = dir.path().join("bad");
    let b = bad.to_str().unwrap();
    assert_refused(
        &["export", "--size", "32", "--lod", "2", "--out", b],
        "--size 33",
        &bad,
    );
    assert_refused(&["export", "--size", "100000", "--out", b], "GiB", &bad);
    assert_refused(&["export", "--format", "fbx", "--out", b], "fbx", &bad);
    assert_refused(&["export", "--lod", "11", "--out", b], "--lod", &bad);
}

#[test]
fn tiles_reassemble_into_one_world_and_share_one_height_range() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tiles");
    landform_ok("tiles --range -1..1,2..4 --tile-size 16", &out);
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["tile_samples"], 17);
    let range = landform_io::HeightRange {
        min: manifest["height_range"]["min"].as_f64().unwrap() as f32,
        max: manifest["height_range"]["max"].as_f64().unwrap() as f32,
    };
    let config = landform::WorldConfig::preset("default").unwrap();
    let world = landform::World::new(&config).unwrap();
    let cell = config.cell;
    // Tiles x -1..1 and z 2..4 of 16 cells: lattice samples -16..=16 and 32..=64.
    let region =
        landform::Region::new([-16.0 * cell, 32.0 * cell], cell, 33, 33).expect("valid region");
    let whole = landform_io::quantize_heights(world.generate(&region).heights(), range);
    let mut lines_from_tiles = Vec::new();
    for tz in 2..4i64 {
        for tx in -1..1i64 {
            let tile = out.join(format!("tile_{tx}_{tz}"));
            let raw = std::fs::read(tile.join("heightmap.r16")).unwrap();
            let q: Vec<u16> = raw
                .chunks_exact(2)
                .map(|b| u16::from_le_bytes([b[0], b[1]]))
                .collect();
            assert_eq!(q.len(), 17 * 17);
            let (c0, r0) = (((tx + 1) * 16) as usize, ((tz - 2) * 16) as usize);
            for r in 0..17 {
                for c in 0..17 {
                    assert_eq!(
                        q[r * 17 + c],
                        whole[(r0 + r) * 33 + c0 + c],
                        "tile {tx},{tz} sample {c},{r}"
                    );
                }
            }
            let csv = std::fs::read_to_string(tile.join("instances.csv")).unwrap();
            lines_from_tiles.extend(csv.lines().skip(1).map(String::from));
        }
    }
    // The same instances as scattering the whole area at once.
    let species = world.species();
    let mut expected: Vec<String> = world
        .scatter([-16.0 * cell, 16.0 * cell], [32.0 * cell, 64.0 * cell])
        .iter()
        .map(|i| landform_cli::tiles::instance_line(&species, i))
        .collect();
    expected.sort();
    lines_from_tiles.sort();
    assert!(!expected.is_empty());
    assert_eq!(lines_from_tiles, expected);

    let bad = dir.path().join("bad");
    assert_refused(
        &[
            "tiles",
            "--range",
            "3..3,0..1",
            "--out",
            bad.to_str().unwrap(),
        ],
        "empty",
        &bad,
    );
    assert_refused(
        &["tiles", "--range", "0..1", "--out", bad.to_str().unwrap()],
        "X0..X1,Z0..Z1",
        &bad,
    );
}

/// `landform analyze` prints the border table, writes `analyze.json` and `borders.png`, and
/// refuses bad input without writing anything.
#[test]
fn analyze_reports_the_borders_and_draws_them() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("an");
    let o = landform(&[
        "analyze",
        "--size",
        "256",
        "--cell",
        "16",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    for needle in [
        "interior",
        "blend zone",
        "mountains",
        "worst 1:",
        "continuity",
    ] {
        assert!(text.contains(needle), "{needle:?} missing from {text}");
    }
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("analyze.json")).unwrap()).unwrap();
    assert_eq!(meta["interiors"].as_array().unwrap().len(), 4);
    let pairs = meta["pairs"].as_array().unwrap();
    assert!(!pairs.is_empty());
    assert!(pairs
        .iter()
        .all(|p| p["zone"]["cells"].as_u64().unwrap() > 0));
    let jump = meta["largest_change_over_1mm_m"].as_f64().unwrap();
    assert!(jump < 0.02, "a jump of {jump} m over 1 mm");
    let (info, _) = decode(&out.join("borders.png"));
    assert_eq!((info.width, info.height), (256, 256));
    // Without --out only the table; bad input is refused and writes nothing.
    let o = landform(&["analyze", "--size", "64", "--cell", "16"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bad = dir.path().join("bad");
    assert_refused(
        &[
            "analyze",
            "--size",
            "64",
            "--set",
            "blend.factor=-1",
            "--out",
            bad.to_str().unwrap(),
        ],
        "blend.factor",
        &bad,
    );
    // `--method` measures another blending method and says which; an unknown one is refused.
    let smoothed = dir.path().join("smoothed");
    let o = landform(&[
        "analyze",
        "--size",
        "128",
        "--cell",
        "16",
        "--method",
        "smoothed",
        "--out",
        smoothed.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(smoothed.join("analyze.json")).unwrap())
            .unwrap();
    assert_eq!(meta["blend_method"], "smoothed");
    assert!(meta["junction"]["zone"]["cells"].as_u64().is_some());
    assert_refused(
        &[
            "analyze",
            "--size",
            "64",
            "--method",
            "sharpened",
            "--out",
            bad.to_str().unwrap(),
        ],
        "--method",
        &bad,
    );
}
