//! `--set KEY=VALUE`: the same world as editing the TOML, and the same one-line refusals.

use crate::util::{assert_refused, landform_ok};

/// The default preset's text with `from` replaced by `to` (once), written to `dir/name`.
fn edited(dir: &std::path::Path, name: &str, from: &str, to: &str) -> String {
    let text = landform::WorldConfig::preset_text("default").unwrap();
    assert_eq!(text.matches(from).count(), 1, "`{from}` once in the preset");
    let path = dir.join(name);
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn set_on_the_command_line_equals_editing_the_toml() {
    let dir = tempfile::tempdir().unwrap();
    let edits: [(&str, &str, &str); 3] = [
        ("factor = 2.0 ", "factor = 3.0 ", "blend.factor=3"),
        (
            "height_multiplier = 520.0",
            "height_multiplier = 300.0",
            "biome.mountains.height_multiplier=300",
        ),
        (
            "min = 0.55, max = 1.0, softness = 0.15 },\n  { map = \"temperature\", min = 0.0, max = 0.45",
            "min = 0.1, max = 1.0, softness = 0.15 },\n  { map = \"temperature\", min = 0.0, max = 0.45",
            "biome.0.rule.0.min=0.1",
        ),
    ];
    for (k, (from, to, set)) in edits.iter().enumerate() {
        let config = edited(dir.path(), &format!("c{k}.toml"), from, to);
        let (a, b) = (
            dir.path().join(format!("a{k}")),
            dir.path().join(format!("b{k}")),
        );
        landform_ok(
            &format!("generate --size 40x24 --cell 64 --config {config}"),
            &a,
        );
        landform_ok(&format!("generate --size 40x24 --cell 64 --set {set}"), &b);
        let read = |d: &std::path::Path| std::fs::read(d.join("heightmap.r16")).unwrap();
        assert!(
            read(&a) == read(&b),
            "{set}: not the world of the edited TOML"
        );
        let plain = dir.path().join(format!("p{k}"));
        landform_ok("generate --size 40x24 --cell 64", &plain);
        assert!(read(&plain) != read(&b), "{set} changed nothing");
    }
}

#[test]
fn a_bad_set_is_refused_like_a_bad_config() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let out_s = out.to_str().unwrap();
    for (set, needle) in [
        ("blend.factr=3", "factr"),
        ("blend.factor=-1", "blend.factor"),
        ("biome.swamp.height_multiplier=3", "swamp"),
        ("biome.mountains.rule.9.min=0.5", "rule"),
        ("layout.elevation.noise.octaves=99", "octaves"),
        ("seed", "KEY=VALUE"),
        ("blend.factor.deeper=1", "blend.factor"),
    ] {
        assert_refused(
            &["generate", "--size", "16", "--set", set, "--out", out_s],
            needle,
            &out,
        );
    }
}
