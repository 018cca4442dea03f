//! The README and the user guide tell the truth about the explorer: every block marked
//! `runnable: landform-view` runs (small pictures, a short view distance) and writes its
//! screenshots, and the guide's page of the explorer's flags is the binary's own help.

use std::path::Path;

use crate::doc_blocks::{all_blocks, check_generated_page, run_script, script_for, Kind};
use crate::render::renderer;

/// The explorer's lines of a block with a view distance short enough for a test.
fn with_short_view(script: &str) -> String {
    script
        .lines()
        .map(|l| {
            if l.trim_start().starts_with("landform-view") && !l.contains("--view-distance") {
                format!("{l} --view-distance 800")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn runnable_explorer_blocks_of_the_readme_and_the_guide_run() {
    if renderer().is_none() {
        return;
    }
    let bin = Path::new(env!("CARGO_BIN_EXE_landform-view"));
    let dir = tempfile::tempdir().expect("temp dir");
    let blocks: Vec<_> = all_blocks()
        .into_iter()
        .filter(|b| b.kind == Kind::View)
        .collect();
    assert!(!blocks.is_empty(), "no runnable explorer blocks found");
    for block in &blocks {
        let script = with_short_view(&script_for(block));
        let out = run_script(&script, dir.path(), "landform-view", bin);
        assert!(
            out.status.success(),
            "{}: exit {:?}\n--- script\n{script}\n--- stderr\n{}",
            block.place,
            out.status.code(),
            String::from_utf8_lossy(&out.stderr)
        );
        let words: Vec<&str> = script.split_whitespace().collect();
        for pair in words.windows(2).filter(|w| w[0] == "--screenshot") {
            let img = image::open(dir.path().join(pair[1]))
                .unwrap_or_else(|e| panic!("{}: {}: {e}", block.place, pair[1]));
            assert_eq!((img.width(), img.height()), (160, 90), "{}", block.place);
        }
    }
}

fn flag_reference() -> String {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_landform-view"))
        .arg("--help")
        .output()
        .expect("run landform-view --help");
    assert!(out.status.success());
    format!(
        "# Explorer flags\n\n\
         <!-- Made by crates/landform-view/tests/docs.rs from `landform-view --help`: do not \
         edit by hand. `LANDFORM_BLESS=1 cargo test -p landform-view docs` writes it anew. -->\n\n\
         Every flag of `landform-view`, as `landform-view --help` prints it. The keys and the HUD \
         are in [The explorer](../explorer.md).\n\n```text\n{}\n```\n",
        String::from_utf8(out.stdout)
            .expect("help is UTF-8")
            .trim_end()
    )
}

#[test]
fn the_explorer_flag_reference_is_the_binarys_help() {
    check_generated_page(
        "docs/guide/src/reference/landform-view.md",
        &flag_reference(),
        "the explorer's help any more",
        "cargo test -p landform-view docs",
    );
}
