//! The README and the user guide tell the truth about the command: every block marked runnable
//! runs (at small sizes) with the exit code it claims, and the command reference page is the
//! binary's own help.

use std::path::Path;

use crate::doc_blocks::{all_blocks, run_script, script_for, Kind};

/// Runs the `landform` blocks of each page in order in one folder per page, so a block may use
/// what an earlier block of its page wrote (`my.toml`, a folder of tiles).
#[test]
fn runnable_blocks_of_the_readme_and_the_guide_run() {
    let bin = Path::new(env!("CARGO_BIN_EXE_landform"));
    let root = tempfile::tempdir().expect("temp dir");
    let blocks = all_blocks();
    let landform_blocks = blocks
        .iter()
        .filter(|b| matches!(b.kind, Kind::Landform(_)))
        .count();
    assert!(
        landform_blocks >= 10,
        "only {landform_blocks} runnable blocks found: the markers are not being read"
    );
    let mut failures = Vec::new();
    for block in blocks.iter() {
        let Kind::Landform(code) = block.kind else {
            continue;
        };
        let page = block.place.split(':').next().expect("a place has a file");
        let dir = root.path().join(page.replace('/', "_"));
        std::fs::create_dir_all(&dir).expect("a folder for the page");
        let script = script_for(block);
        let out = run_script(&script, &dir, "landform", bin);
        let stderr = String::from_utf8_lossy(&out.stderr);
        let got = out.status.code();
        let missing: Vec<&String> = block
            .expect
            .iter()
            .filter(|line| !stderr.contains(line.as_str()))
            .collect();
        if got != Some(code) || !missing.is_empty() {
            failures.push(format!(
                "{}: expected exit {code}, got {got:?}{}\n--- script\n{script}\n--- stderr\n{stderr}",
                block.place,
                if missing.is_empty() {
                    String::new()
                } else {
                    format!("; stderr lacks {missing:?}")
                }
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// The guide's reference of the command's flags: each subcommand's `--help`, as clap prints it.
fn command_reference() -> String {
    let bin = env!("CARGO_BIN_EXE_landform");
    let mut page = String::from(
        "# Commands\n\n\
         <!-- Made by crates/landform-cli/tests/docs.rs from `landform help`: do not edit by \
         hand. `LANDFORM_BLESS=1 cargo test -p landform-cli docs` writes it anew. -->\n\n\
         Every flag of `landform`, as `landform SUBCOMMAND --help` prints it. Exit codes: 0 when \
         the work is done, 2 when the input is at fault (a flag, a value, a config, an output \
         folder; the message names it), 1 for anything else (a file that cannot be written, \
         memory); see [Troubleshooting](../troubleshooting.md).\n",
    );
    let subcommands: &[&[&str]] = &[
        &[],
        &["generate"],
        &["export"],
        &["tiles"],
        &["tiles", "verify"],
        &["analyze"],
        &["preset", "list"],
        &["preset", "show"],
        &["bench"],
    ];
    for words in subcommands {
        let mut args: Vec<&str> = words.to_vec();
        args.push("--help");
        let out = std::process::Command::new(bin)
            .args(&args)
            .output()
            .expect("run landform --help");
        assert!(out.status.success(), "landform {}", args.join(" "));
        let title = if words.is_empty() {
            "landform".to_string()
        } else {
            format!("landform {}", words.join(" "))
        };
        let help = String::from_utf8(out.stdout).expect("help is UTF-8");
        page.push_str(&format!(
            "\n## `{title}`\n\n```text\n{}\n```\n",
            help.trim_end()
        ));
    }
    page
}

#[test]
fn the_command_reference_is_the_binarys_help() {
    crate::doc_blocks::check_generated_page(
        "docs/guide/src/reference/commands.md",
        &command_reference(),
        "the binary's help any more (a flag added, renamed or re-documented)",
        "cargo test -p landform-cli docs",
    );
}
