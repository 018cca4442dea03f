//! Issue 12: odd and hostile inputs. Each test is named after the behaviour it guards: no
//! input loses a user's files, runs away, writes non-finite values or panics; every refusal is
//! one line naming the flag or field at fault, with exit code 2 (1 where the machine, not the
//! input, is short).

use std::path::Path;

use crate::util::{assert_refused, landform, landform_ok, landform_to, stderr};

/// The default preset with `from` replaced by `to`, written to `dir/name`.
fn config_file(dir: &Path, name: &str, from: &str, to: &str) -> String {
    let text = landform::WorldConfig::preset_text("default").unwrap();
    assert_eq!(text.matches(from).count(), 1, "`{from}` once in the preset");
    let path = dir.join(name);
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    path.to_str().unwrap().to_string()
}

fn error_lines(o: &std::process::Output) -> usize {
    stderr(o).lines().filter(|l| l.starts_with("error")).count()
}

#[test]
fn an_out_folder_of_the_users_files_is_refused_and_kept() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("D");
    std::fs::create_dir_all(out.join("sub")).unwrap();
    std::fs::write(out.join("keep.txt"), "x").unwrap();
    let o = landform_to("generate --size 16", &out);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--overwrite"), "{}", stderr(&o));
    assert_eq!(error_lines(&o), 1);
    assert!(out.join("keep.txt").is_file() && out.join("sub").is_dir());
    // Asked to, it replaces them.
    landform_ok("generate --size 16 --overwrite", &out);
    assert!(!out.join("keep.txt").exists() && out.join("world.json").is_file());
}

#[test]
fn a_folder_landform_wrote_is_replaced_without_leftovers() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("world");
    for seed in ["1", "2"] {
        let o = landform(&[
            "generate",
            "--size",
            "16",
            "--seed",
            seed,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let json = std::fs::read_to_string(out.join("world.json")).unwrap();
    assert!(json.contains("\"seed\": 2"), "{json}");
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1, "only the output is left: {names:?}");
}

#[test]
fn an_out_name_of_245_bytes_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("n".repeat(245));
    landform_ok("generate --size 8", &out);
    assert!(out.join("heightmap.png").is_file());
}

#[test]
fn a_glb_over_4_gib_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("big");
    let o = out.to_str().unwrap();
    assert_refused(
        &[
            "export", "--size", "9000", "--force", "--format", "glb", "--out", o,
        ],
        "4 GiB",
        &out,
    );
}

#[test]
fn a_clockwise_glb_is_refused_but_a_clockwise_obj_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cw");
    let o = out.to_str().unwrap();
    assert_refused(
        &["export", "--size", "9", "--clockwise", "--out", o],
        "counter-clockwise",
        &out,
    );
    let r = landform(&[
        "export",
        "--size",
        "9",
        "--clockwise",
        "--format",
        "obj",
        "--color-mode",
        "dominant-75",
        "--out",
        o,
    ]);
    assert!(r.status.success(), "{}", stderr(&r));
    assert!(out.join("terrain.obj").is_file());
}

#[test]
fn heavy_rain_on_a_small_world_stays_within_its_heights() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = config_file(
        dir.path(),
        "rain.toml",
        "droplets_per_cell = 1.0",
        "droplets_per_cell = 10000.0",
    );
    let out = dir.path().join("rain");
    landform_ok(
        &format!("generate --config {cfg} --size 32 --erosion"),
        &out,
    );
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("world.json")).unwrap()).unwrap();
    let (lo, hi) = (
        meta["height_range"]["min"].as_f64().unwrap(),
        meta["height_range"]["max"].as_f64().unwrap(),
    );
    let config = landform::WorldConfig::preset("default").unwrap();
    let (blo, bhi) = config.height_bounds();
    assert!(
        lo >= blo - 1.0 && hi <= bhi + 1.0,
        "{lo}..{hi} outside {blo}..{bhi}"
    );
}

#[test]
fn sizes_cells_and_ranges_beyond_the_limits_name_their_flag() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    for (args, flag) in [
        (
            &["export", "--size", "33", "--cell", "1e-300"][..],
            "--cell",
        ),
        (&["generate", "--cell", "3.2e7", "--size", "8"], "--cell"),
        (&["generate", "--size", "4294967296x1"], "--size"),
    ] {
        assert_refused(&[args, &["--out", o]].concat(), flag, &out);
    }
    for range in [
        "0..100000,0..100000",
        "0..1,0..9223372036854775807",
        "-9223372036854775808..9223372036854775807,0..1",
        "9223372036854775806..9223372036854775807,0..1",
    ] {
        assert_refused(&["tiles", "--range", range, "--out", o], "--range", &out);
    }
}

#[test]
fn machine_memory_is_checked_even_with_force() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("huge");
    let r = landform_to("generate --size 100000 --force", &out);
    assert_eq!(r.status.code(), Some(1), "{}", stderr(&r));
    assert!(stderr(&r).contains("available"), "{}", stderr(&r));
    assert_eq!(error_lines(&r), 1);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn configs_that_cost_too_much_are_refused_by_field() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    let spacing = config_file(
        dir.path(),
        "s.toml",
        "density = 45.0, min_spacing = 5.0",
        "density = 45.0, min_spacing = 0.01",
    );
    assert_refused(
        &[
            "tiles",
            "--config",
            &spacing,
            "--range",
            "0..1,0..1",
            "--tile-size",
            "16",
            "--out",
            o,
        ],
        "min_spacing",
        &out,
    );
    let cell = config_file(dir.path(), "c.toml", "cell = 4.0", "cell = 10000.0");
    assert_refused(
        &[
            "tiles",
            "--config",
            &cell,
            "--range",
            "0..1,0..1",
            "--out",
            o,
        ],
        "GiB",
        &out,
    );
    let life = config_file(
        dir.path(),
        "l.toml",
        "lifetime_m = 120.0",
        "max_lifetime = 1024",
    );
    assert_refused(
        &[
            "tiles",
            "--config",
            &life,
            "--erosion",
            "--range",
            "0..1,0..1",
            "--tile-size",
            "16",
            "--out",
            o,
        ],
        "erosion.max_lifetime",
        &out,
    );
    // A fluvial pass on the field's own 4 m cells for 10,000 steps: 10^10 cell steps.
    for command in ["generate", "export"] {
        assert_refused(
            &[
                command,
                "--size",
                "1025",
                "--erosion",
                "--set",
                "erosion.fluvial.cell=4",
                "--set",
                "erosion.fluvial.steps=10000",
                "--out",
                o,
            ],
            "erosion.fluvial.steps",
            &out,
        );
    }
    let huge = dir.path().join("huge.toml");
    std::fs::write(&huge, "[[biome]]\nname = \"b\"\n".repeat(2_200_000)).unwrap();
    assert_refused(
        &["generate", "--config", huge.to_str().unwrap(), "--out", o],
        "bytes",
        &out,
    );
}

#[test]
fn messages_name_the_field_once_on_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    let cell = config_file(dir.path(), "cell.toml", "cell = 4.0", "cell = 1e300");
    assert_refused(
        &["generate", "--config", &cell, "--out", o],
        "cell.toml: cell",
        &out,
    );
    let typed = config_file(
        dir.path(),
        "typed.toml",
        "octaves = 7, persistence = 0.48",
        "octaves = \"many\", persistence = 0.48",
    );
    assert_refused(
        &["generate", "--config", &typed, "--out", o],
        "biome[0].noise.octaves",
        &out,
    );
    let r = landform(&["generate", "--config", "/nonexistent/x.toml", "--out", o]);
    assert_eq!(r.status.code(), Some(2));
    assert_eq!(
        stderr(&r).matches("No such file").count(),
        1,
        "{}",
        stderr(&r)
    );
    for args in [
        vec!["generate", "--preset", "a\nb", "--out", o],
        vec!["generate", "--size", "1\n2", "--out", o],
        vec!["generate", "--size", "1\n\nUsage: landform b", "--out", o],
        vec!["export", "--color-mode", "x\ny", "--out", o],
    ] {
        let r = landform(&args);
        assert_eq!(r.status.code(), Some(2), "{args:?}");
        let err = stderr(&r);
        let first = err.lines().next().unwrap_or("");
        assert!(
            first.starts_with("error") && first.contains("\\n"),
            "{args:?}: {err}"
        );
        assert_eq!(
            err.lines()
                .filter(|l| l.contains('b') && !l.contains("error"))
                .count(),
            0,
            "{err}"
        );
    }
    // A plain bad value: the message on one line, clap's hint on its own, no escapes.
    for args in [
        vec!["generate", "--size", "0", "--out", o],
        vec!["generate", "--bogus", "--out", o],
    ] {
        let r = landform(&args);
        assert_eq!(r.status.code(), Some(2), "{args:?}");
        let err = stderr(&r);
        assert!(!err.contains("\\n"), "{args:?}: {err}");
        let first = err.lines().next().unwrap_or("");
        assert!(first.starts_with("error: "), "{args:?}: {err}");
        assert!(!first.contains("--help'"), "{args:?}: {err}");
        assert!(
            err.lines().any(|l| l.starts_with("For more information")),
            "{args:?}: {err}"
        );
    }
    let long = config_file(
        dir.path(),
        "long.toml",
        "name = \"desert\"",
        &format!("name = \"{}\"", "d".repeat(300)),
    );
    assert_refused(
        &["generate", "--config", &long, "--out", o],
        "biome[1].name",
        &out,
    );
}

#[test]
fn biomes_whose_names_collide_as_files_get_their_own_weight_maps() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = config_file(
        dir.path(),
        "names.toml",
        "name = \"desert\"",
        "name = \"Mountains\"",
    );
    let out = dir.path().join("names");
    landform_ok(&format!("generate --config {cfg} --size 16"), &out);
    let weights = std::fs::read_dir(&out)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .starts_with("weight_")
        })
        .count();
    assert_eq!(weights, 4, "one weight map per biome");
}

#[test]
fn generate_reports_the_extent_the_samples_span() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("e");
    let r = landform_to("generate --size 17 --cell 2", &out);
    assert!(r.status.success());
    assert!(stderr(&r).contains("(32 m x 32 m"), "{}", stderr(&r));
}
