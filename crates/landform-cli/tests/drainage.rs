//! `landform analyze` measures drainage and relief: per biome and for the whole map on a world,
//! and the same figures on a height field read back with `--dem`, so a world compares with a
//! real DEM line for line.

use crate::util::{assert_refused, landform, landform_ok, stderr};

fn json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn analyze_measures_drainage_per_biome_and_reads_its_own_heightmap_back_as_a_dem() {
    let dir = tempfile::tempdir().unwrap();
    let an = dir.path().join("an");
    let o = landform(&[
        "analyze",
        "--size",
        "256",
        "--cell",
        "32",
        "--out",
        an.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    for needle in ["Hack h", "concavity θ", "spectrum: P(k) ~ k^-", "desert"] {
        assert!(text.contains(needle), "{needle:?} missing from {text}");
    }
    let world = json(&an.join("analyze.json"));
    let rows = world["drainage"]["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 5, "the map and four biomes");
    assert_eq!(rows[0]["name"], "map");
    assert_eq!(rows[0]["cells"], 256 * 256);
    let hi = rows[0]["hypsometric_integral"].as_f64().unwrap();
    assert!(hi > 0.0 && hi < 1.0, "hypsometric integral {hi}");
    assert!(rows[0]["hack"]["exponent"].as_f64().is_some());
    assert!(world["drainage"]["spectrum"]["exponent"].as_f64().unwrap() > 1.0);

    // The same world's heightmap, read back as a DEM (its world.json beside it gives the
    // metres of the 16-bit values): the same figures but for the quantisation.
    let gen = dir.path().join("gen");
    landform_ok("generate --size 256 --cell 32", &gen);
    let dem = dir.path().join("dem");
    let png = gen.join("heightmap.png");
    let o = landform(&[
        "analyze",
        "--dem",
        png.to_str().unwrap(),
        "--cell",
        "32",
        "--out",
        dem.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let read = json(&dem.join("analyze.json"));
    let map = &read["drainage"]["rows"][0];
    assert_eq!(read["drainage"]["rows"].as_array().unwrap().len(), 1);
    for key in ["hypsometric_integral", "stream_share"] {
        let (a, b) = (map[key].as_f64().unwrap(), rows[0][key].as_f64().unwrap());
        assert!(
            (a - b).abs() < 0.01,
            "{key}: {a} from the file, {b} from the world"
        );
    }
    let (a, b) = (
        map["hack"]["exponent"].as_f64().unwrap(),
        rows[0]["hack"]["exponent"].as_f64().unwrap(),
    );
    assert!(
        (a - b).abs() < 0.05,
        "Hack h {a} from the file, {b} from the world"
    );
    // The RAW twin, with the range given by hand, reads the same.
    let r16 = gen.join("heightmap.r16");
    let range = &json(&gen.join("world.json"))["height_range"];
    let range = format!("{},{}", range["min"], range["max"]);
    let o = landform(&[
        "analyze",
        "--dem",
        r16.to_str().unwrap(),
        "--cell",
        "32",
        "--height-range",
        &range,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let printed = String::from_utf8_lossy(&o.stdout);
    assert!(printed.contains("256x256 samples of 32 m"), "{printed}");
}

/// A GeoTIFF in degrees (3 arc-seconds at 36.6° N, the tags SRTM files carry) needs no
/// `--cell`: its tags give 74.6 m x 92.5 m cells, resampled to squares of 74.6 m; one without
/// a pixel scale is refused naming `--cell`.
#[test]
fn a_geotiff_in_degrees_is_measured_on_square_cells_from_its_tags() {
    use tiff::encoder::{colortype, TiffEncoder};
    use tiff::tags::Tag;
    let dir = tempfile::tempdir().unwrap();
    let (w, h) = (64u32, 80u32);
    // A cone, 600 m high, for channels to drain.
    let values: Vec<f32> = (0..w * h)
        .map(|i| {
            let (c, r) = ((i % w) as f32 - 32.0, (i / w) as f32 - 40.0);
            (600.0 - 12.0 * (c * c + r * r).sqrt()).max(0.0)
        })
        .collect();
    let write = |path: &std::path::Path, tagged: bool| {
        let mut tiff = TiffEncoder::new(std::fs::File::create(path).unwrap()).unwrap();
        let mut image = tiff.new_image::<colortype::Gray32Float>(w, h).unwrap();
        if tagged {
            let arc = 1.0 / 1200.0;
            let e = image.encoder();
            e.write_tag(Tag::ModelPixelScaleTag, &[arc, arc, 0.0][..])
                .unwrap();
            let lat = 36.6 + 39.5 * arc;
            e.write_tag(Tag::ModelTiepointTag, &[0.0, 0.0, 0.0, -84.2, lat, 0.0][..])
                .unwrap();
            // Version 1.1.0, two keys: a geographic model (1024 = 2) in degrees (2054 = 9102).
            e.write_tag(
                Tag::GeoKeyDirectoryTag,
                &[1u16, 1, 0, 2, 1024, 0, 1, 2, 2054, 0, 1, 9102][..],
            )
            .unwrap();
        }
        image.write_data(&values).unwrap();
    };
    let tagged = dir.path().join("srtm.tif");
    write(&tagged, true);
    let out = dir.path().join("an");
    let o = landform(&[
        "analyze",
        "--dem",
        tagged.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let printed = String::from_utf8_lossy(&o.stdout);
    assert!(
        printed.contains("cells from the GeoTIFF's tags: 3\" x 3\" at 36.6° N, 74.6 m x 92.5 m, resampled from 64x80 to square cells of 74.6 m"),
        "{printed}"
    );
    let report = json(&out.join("analyze.json"));
    let cell = report["cell"].as_f64().unwrap();
    assert!((cell - 74.6).abs() < 0.05, "cell {cell}");
    // 79 rows of 92.5 m are 98 of 74.6 m.
    assert_eq!(report["size"], serde_json::json!([64, 99]));
    let bare = dir.path().join("bare.tif");
    write(&bare, false);
    let refused = dir.path().join("refused");
    assert_refused(
        &[
            "analyze",
            "--dem",
            bare.to_str().unwrap(),
            "--out",
            refused.to_str().unwrap(),
        ],
        "--cell: give the DEM's metres between samples",
        &refused,
    );
}

#[test]
fn a_bad_dem_is_refused_naming_what_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let odd = dir.path().join("odd.r16");
    std::fs::write(&odd, [0u8; 6]).unwrap();
    let tif = dir.path().join("dem.tif");
    std::fs::write(&tif, b"II*\0").unwrap();
    let missing = dir.path().join("missing.png");
    let broken = dir.path().join("broken.png");
    std::fs::write(&broken, b"not a png").unwrap();
    let o = out.to_str().unwrap();
    for (args, needle) in [
        (
            vec!["analyze", "--dem", odd.to_str().unwrap(), "--out", o],
            "--cell",
        ),
        (
            vec![
                "analyze",
                "--dem",
                odd.to_str().unwrap(),
                "--cell",
                "30",
                "--out",
                o,
            ],
            "not a square",
        ),
        (
            vec![
                "analyze",
                "--dem",
                odd.to_str().unwrap(),
                "--cell",
                "30",
                "--dem-size",
                "2x2",
                "--out",
                o,
            ],
            "not the 2x2",
        ),
        (
            vec![
                "analyze",
                "--dem",
                tif.to_str().unwrap(),
                "--cell",
                "30",
                "--out",
                o,
            ],
            "not a TIFF",
        ),
        (
            vec![
                "analyze",
                "--dem",
                missing.to_str().unwrap(),
                "--cell",
                "30",
                "--out",
                o,
            ],
            "missing.png",
        ),
        (
            vec![
                "analyze",
                "--dem",
                broken.to_str().unwrap(),
                "--cell",
                "30",
                "--out",
                o,
            ],
            "not a PNG",
        ),
        (
            vec![
                "analyze",
                "--dem",
                odd.to_str().unwrap(),
                "--cell",
                "30",
                "--height-range",
                "5,1",
                "--out",
                o,
            ],
            "--height-range",
        ),
        (
            vec![
                "analyze",
                "--dem",
                odd.to_str().unwrap(),
                "--cell",
                "-3",
                "--out",
                o,
            ],
            "--cell",
        ),
        (
            vec![
                "analyze",
                "--dem",
                odd.to_str().unwrap(),
                "--preset",
                "default",
                "--out",
                o,
            ],
            "--preset",
        ),
    ] {
        assert_refused(&args, needle, &out);
    }
}

/// `generate --erosion` writes the lakes and rivers the drainage implies: `water.png` (depth, a
/// millimetre a step) and the lakes in `world.json`, each lake's level above its deepest ground.
#[test]
fn generate_with_erosion_writes_its_lakes_and_rivers() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("w");
    landform_ok("generate --size 384 --cell 8 --erosion", &out);
    let meta = json(&out.join("world.json"));
    let water = &meta["water"];
    assert_eq!(water["depth_step_m"], 0.001);
    let (w, h, depth) = crate::util::read_png16(&out.join("water.png"));
    assert_eq!((w, h), (384, 384));
    let wet = depth.iter().filter(|&&d| d > 0).count();
    let river_cells = water["river_cells"].as_u64().unwrap() as usize;
    assert!(river_cells > 0, "no river on 3 km of eroded land");
    let lakes = water["lakes"].as_array().unwrap();
    let lake_area: f64 = lakes.iter().map(|l| l["area_m2"].as_f64().unwrap()).sum();
    assert!(
        wet >= river_cells + (lake_area / 64.0).round() as usize,
        "{wet} wet cells, {river_cells} river cells and {lake_area} m² of lakes"
    );
    let (_, relief) = crate::util::decode(&out.join("relief.png"));
    for lake in lakes {
        let deepest = lake["max_depth_m"].as_f64().unwrap();
        assert!(
            deepest >= 0.1 && lake["volume_m3"].as_f64().unwrap() > 0.0,
            "{lake}"
        );
        // The relief draws the lake blue at its deepest point.
        let at = |k: usize| lake["deepest"][k].as_f64().unwrap() / 8.0;
        let i = (at(1) as usize * 384 + at(0) as usize) * 3;
        let (r, b) = (relief[i], relief[i + 2]);
        assert!(b > r, "relief at a lake's deepest point: red {r}, blue {b}");
    }
    // `export --erosion` carries the same water beside its mesh and heightmaps.
    let exported = dir.path().join("e");
    landform_ok(
        "export --size 129 --cell 8 --erosion --format png16",
        &exported,
    );
    let (w, h, _) = crate::util::read_png16(&exported.join("water.png"));
    assert_eq!((w, h), (129, 129));
    let terrain = json(&exported.join("terrain.json"));
    assert!(terrain["water"]["lakes"].is_array(), "{terrain}");
    // Without erosion there is no water file.
    let plain = dir.path().join("p");
    landform_ok("generate --size 64 --cell 8", &plain);
    assert!(!plain.join("water.png").exists());
    assert!(json(&plain.join("world.json")).get("water").is_none());
}
