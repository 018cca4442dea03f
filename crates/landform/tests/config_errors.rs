//! Every kind of bad config gets one error naming the field (or line and column).

use landform::{ConfigError, WorldConfig};

fn default_text() -> &'static str {
    WorldConfig::preset_text("default").unwrap()
}

/// The default preset with `from` replaced by `to` (exactly once).
fn edited(from: &str, to: &str) -> String {
    let text = default_text();
    assert_eq!(
        text.matches(from).count(),
        1,
        "`{from}` must occur once in the preset"
    );
    text.replacen(from, to, 1)
}

fn invalid_field(text: &str) -> String {
    match WorldConfig::from_toml_str(text) {
        Err(ConfigError::Invalid { field, message }) => {
            assert!(!message.is_empty());
            field
        }
        other => panic!("expected an Invalid error, got {other:?}"),
    }
}

fn parse_error(text: &str) -> (String, usize, usize) {
    match WorldConfig::from_toml_str(text) {
        Err(ConfigError::Parse {
            message,
            line,
            column,
        }) => (message, line, column),
        other => panic!("expected a Parse error, got {other:?}"),
    }
}

#[test]
fn presets_are_valid() {
    for (name, _) in landform::config::PRESETS {
        WorldConfig::preset(name).unwrap();
    }
    assert!(matches!(
        WorldConfig::preset("nope"),
        Err(ConfigError::UnknownPreset(_))
    ));
}

#[test]
fn a_preset_round_trips_through_toml() {
    let config = WorldConfig::preset("default").unwrap();
    assert_eq!(
        WorldConfig::from_toml_str(&config.to_toml()).unwrap(),
        config
    );
}

#[test]
fn syntax_error_names_line_and_column() {
    let (message, line, column) = parse_error("seed = 1\ncell = = 4\n");
    assert_eq!((line, column), (2, 8), "{message}");
}

#[test]
fn unknown_key_is_an_error_with_its_position() {
    let text = edited("cell = 4.0 ", "cel = 4.0 ");
    let (message, line, _) = parse_error(&text);
    assert!(message.contains("cel"), "{message}");
    assert_eq!(line, 7);
}

#[test]
fn wrong_type_is_an_error() {
    let (message, _, _) = parse_error(&edited("seed = 2026", "seed = \"many\""));
    assert!(
        message.contains("integer") || message.contains("u64"),
        "{message}"
    );
}

#[test]
fn rule_on_unknown_map_is_an_error() {
    let text = edited(
        "{ map = \"temperature\", min = 0.0, max = 0.45, softness = 0.15 },\n]\nspecies = [\n  { name = \"pine\"",
        "{ map = \"rainfall\", min = 0.0, max = 0.45, softness = 0.15 },\n]\nspecies = [\n  { name = \"pine\"",
    );
    let (message, line, _) = parse_error(&text);
    assert!(message.contains("rainfall"), "{message}");
    assert!(line > 1);
}

#[test]
fn values_out_of_range_name_their_field() {
    let cases = [
        ("octaves = 7, persistence = 0.48", "octaves = 0, persistence = 0.48", "biome[0].noise.octaves"),
        ("octaves = 7, persistence = 0.48", "octaves = 17, persistence = 0.48", "biome[0].noise.octaves"),
        ("scale = 900.0", "scale = 0.0", "biome[0].noise.scale"),
        ("scale = 900.0", "scale = -3.0", "biome[0].noise.scale"),
        ("lacunarity = 2.1", "lacunarity = 0.9", "biome[2].noise.lacunarity"),
        ("persistence = 0.35", "persistence = 0.0", "biome[1].noise.persistence"),
        ("persistence = 0.35", "persistence = nan", "biome[1].noise.persistence"),
        ("height_multiplier = 70.0", "height_multiplier = inf", "biome[1].height_multiplier"),
        ("baseline = 4.0", "baseline = -inf", "biome[1].baseline"),
        ("cell = 4.0", "cell = 0.0", "cell"),
        ("elevation_height = 120.0", "elevation_height = nan", "elevation_height"),
        ("factor = 2.0", "factor = 0.0", "blend.factor"),
        ("min_weight = 0.04", "min_weight = 0.25", "blend.min_weight"),
        ("min_weight = 0.04", "min_weight = -0.1", "blend.min_weight"),
        ("name = \"desert\"", "name = \"mountains\"", "biome[1].name"),
        ("name = \"plains\"", "name = \" \"", "biome[3].name"),
        (
            "scale = 2400.0 }",
            "scale = 2400.0, offset = [nan, 0.0] }",
            "layout.elevation.noise.offset.x",
        ),
        (
            "[[0.0, 0.0], [0.42, 0.02], [0.55, 0.18]",
            "[[0.0, 0.0], [0.42, 0.02], [0.42, 0.18]",
            "biome[0].curve",
        ),
        (
            "{ map = \"elevation\", min = 0.0, max = 0.45, softness = 0.15 },\n  { map = \"temperature\", min = 0.55",
            "{ map = \"elevation\", min = 0.5, max = 0.45, softness = 0.15 },\n  { map = \"temperature\", min = 0.55",
            "biome[1].rule[0].min",
        ),
        (
            "{ map = \"elevation\", min = 0.0, max = 0.45, softness = 0.15 },\n  { map = \"temperature\", min = 0.55",
            "{ map = \"elevation\", min = 0.0, max = 0.45, softness = 0.0 },\n  { map = \"temperature\", min = 0.55",
            "biome[1].rule[0].softness",
        ),
    ];
    for (from, to, field) in cases {
        assert_eq!(invalid_field(&edited(from, to)), field, "{from} -> {to}");
    }
}

#[test]
fn layout_curve_outputs_must_stay_in_unit_interval() {
    let text = edited(
        "[layout.humidity]\nnoise = { octaves = 3, persistence = 0.5, lacunarity = 2.0, scale = 2800.0 }\ncurve = [[0.0, 0.0]",
        "[layout.humidity]\nnoise = { octaves = 3, persistence = 0.5, lacunarity = 2.0, scale = 2800.0 }\ncurve = [[0.0, -0.5]",
    );
    assert_eq!(invalid_field(&text), "layout.humidity.curve[0]");
}

#[test]
fn no_biomes_is_an_error() {
    assert_eq!(invalid_field("seed = 3\n"), "biome");
}
