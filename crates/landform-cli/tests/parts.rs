//! `tiles --part I/N` on the batch engines people run: four shares made concurrently (with
//! GNU parallel where it is installed, as `.ci/run` does) merge into exactly one run's folder,
//! which `tiles verify` accepts; a missing tile or a broken edge is named.

use std::path::Path;
use std::process::Command;

use crate::util::{landform, landform_ok, stderr};

const RANGE: &str = "tiles --range -1..3,0..2 --tile-size 32";

/// Every file under `dir`, relative path to bytes (the output marker excepted).
fn files(dir: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    let mut out = std::collections::BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.file_name().unwrap() != landform_io::MARKER {
                let rel = p.strip_prefix(dir).unwrap().display().to_string();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

fn copy_into(from: &Path, to: &Path) {
    for (rel, bytes) in files(from) {
        let p = to.join(rel);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, bytes).unwrap();
    }
}

#[test]
fn four_shares_made_concurrently_merge_into_one_run_that_verifies() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole");
    landform_ok(RANGE, &whole);
    let bin = env!("CARGO_BIN_EXE_landform");
    let part = |i: usize| dir.path().join(format!("part{i}"));
    let have_parallel = Command::new("parallel").arg("--version").output().is_ok();
    if have_parallel {
        // What a user types: one job per share, four at once.
        let cmd = format!(
            "{bin} {RANGE} --part {{}}/4 --out {}/part{{}}",
            dir.path().display()
        );
        let o = Command::new("parallel")
            .args([
                "--will-cite",
                "--halt",
                "now,fail=1",
                "-j",
                "4",
                &cmd,
                ":::",
                "0",
                "1",
                "2",
                "3",
            ])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
    } else {
        assert!(
            std::env::var("LANDFORM_REQUIRE_PARALLEL").as_deref() != Ok("1"),
            "GNU parallel is required"
        );
        eprintln!("GNU parallel is missing: the four shares run as concurrent processes");
        let children: Vec<_> = (0..4)
            .map(|i| {
                let mut args: Vec<String> = RANGE.split_whitespace().map(String::from).collect();
                args.extend([
                    "--part".into(),
                    format!("{i}/4"),
                    "--out".into(),
                    part(i).display().to_string(),
                ]);
                Command::new(bin).args(&args).spawn().unwrap()
            })
            .collect();
        for mut c in children {
            assert!(c.wait().unwrap().success());
        }
    }
    let merged = dir.path().join("merged");
    let mut tiles = 0;
    for i in 0..4 {
        let share = files(&part(i));
        tiles += share.keys().filter(|k| k.ends_with("tile.json")).count();
        assert_eq!(
            share["manifest.json"],
            files(&whole)["manifest.json"],
            "share {i}'s manifest"
        );
        copy_into(&part(i), &merged);
    }
    assert_eq!(tiles, 8, "the shares hold each tile once");
    assert!(
        files(&merged) == files(&whole),
        "the union of the shares is one run, byte for byte"
    );
    let o = landform(&["tiles", "verify", merged.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));

    // A tile missing: named, exit 2.
    std::fs::remove_dir_all(merged.join("tile_1_1")).unwrap();
    let o = landform(&["tiles", "verify", merged.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("tile 1,1: missing"), "{}", stderr(&o));
    copy_into(&whole.join("tile_1_1"), &merged.join("tile_1_1"));
    // An edge that does not match its neighbour's: named, exit 2.
    let r16 = merged.join("tile_0_0/heightmap.r16");
    let mut bytes = std::fs::read(&r16).unwrap();
    let last = 32 * 2; // the first row's last sample, shared with tile 1,0
    bytes[last] ^= 0xFF;
    std::fs::write(&r16, bytes).unwrap();
    let o = landform(&["tiles", "verify", merged.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("tile 0,0: its east edge differs"),
        "{}",
        stderr(&o)
    );
    // A bad share is refused like any bad flag.
    for bad in ["4/4", "1/0", "x/2"] {
        let o = landform(&[
            "tiles",
            "--range",
            "0..2,0..2",
            "--part",
            bad,
            "--out",
            dir.path().join("bad").to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
    }
}

/// Eroded tiles carry the range's valleys (the fluvial pass over the range plus a margin):
/// the manifest says so, two shares made apart still merge into one run byte for byte and
/// verify, and the valleys are in the heights (the same run without the pass differs).
#[test]
fn eroded_shares_cut_the_same_valleys() {
    let dir = tempfile::tempdir().unwrap();
    let range = format!("{RANGE} --erosion --set erosion.droplets_per_cell=0.3");
    let whole = dir.path().join("whole");
    landform_ok(&range, &whole);
    let manifest: serde_json::Value =
        serde_json::from_slice(&files(&whole)["manifest.json"]).unwrap();
    assert_eq!(manifest["valleys"]["coarse_cell_m"], 32.0);
    assert_eq!(manifest["valleys"]["margin_nodes"], 16);
    let merged = dir.path().join("merged");
    for i in 0..2 {
        let part = dir.path().join(format!("part{i}"));
        landform_ok(&format!("{range} --part {i}/2"), &part);
        copy_into(&part, &merged);
    }
    assert!(
        files(&merged) == files(&whole),
        "the union of the shares is one run, byte for byte"
    );
    let o = landform(&["tiles", "verify", merged.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let flat = dir.path().join("without");
    landform_ok(
        &format!("{range} --set erosion.fluvial.enabled=false"),
        &flat,
    );
    let without: serde_json::Value =
        serde_json::from_slice(&files(&flat)["manifest.json"]).unwrap();
    assert!(without["valleys"].is_null());
    assert_ne!(
        files(&flat)["tile_0_0/heightmap.r16"],
        files(&whole)["tile_0_0/heightmap.r16"]
    );
}
