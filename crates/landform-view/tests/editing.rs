//! The world editor: saved configs reproduce the edited world through `landform generate`,
//! invalid edits keep the world, undo restores its bytes, a burst of edits leaves one
//! generation of jobs, the area export equals the command line's, `--set` reaches the view.

use std::path::Path;
use std::sync::Arc;

use clap::Parser;
use landform::{Region, World, WorldConfig};
use landform_view::camera::Camera;
use landform_view::editor::{export_area, Editor};
use landform_view::ground::GroundLayers;
use landform_view::streaming::{StreamSettings, Streamer};

use crate::render::{renderer, view_bin};

fn run_cli(args: &[&str]) {
    let mut argv = vec!["landform"];
    argv.extend_from_slice(args);
    let cli = landform_cli::args::Cli::try_parse_from(&argv).unwrap();
    let result = match cli.command {
        landform_cli::args::Command::Generate(a) => landform_cli::generate::run(&a),
        landform_cli::args::Command::Export(a) => landform_cli::export::run(&a),
        _ => unreachable!(),
    };
    if let Err(e) = result {
        panic!("{args:?}: {:#}", e.error);
    }
}

fn heights(config: &WorldConfig) -> Vec<u32> {
    let region = Region::new([-500.0, 300.0], 16.0, 48, 32).unwrap();
    World::new(config)
        .unwrap()
        .generate(&region)
        .heights()
        .iter()
        .map(|h| h.to_bits())
        .collect()
}

fn edited() -> Editor {
    let mut e = Editor::new(WorldConfig::preset("default").unwrap(), None);
    e.draft.blend.factor = 3.0;
    e.draft.biomes[1].height_multiplier = 200.0;
    e.draft.biomes[0].rules[0].min = 0.1;
    assert!(e.commit().is_some(), "{:?}", e.error());
    e
}

#[test]
fn a_saved_config_makes_the_edited_world_through_landform_generate() {
    let dir = tempfile::tempdir().unwrap();
    let mut e = edited();
    let saved = e.save(Some(&dir.path().join("edited.toml"))).unwrap();
    let text = std::fs::read_to_string(&saved).unwrap();
    assert_eq!(
        &WorldConfig::from_toml_str(&text).unwrap(),
        e.config(),
        "values exact"
    );
    // The same edits as --set overrides, an independent way to the same world.
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let s = saved.to_str().unwrap();
    run_cli(&[
        "generate",
        "--config",
        s,
        "--size",
        "48x32",
        "--cell",
        "16",
        "--out",
        a.to_str().unwrap(),
    ]);
    run_cli(&[
        "generate",
        "--set",
        "blend.factor=3",
        "--set",
        "biome.desert.height_multiplier=200",
        "--set",
        "biome.mountains.rule.0.min=0.1",
        "--size",
        "48x32",
        "--cell",
        "16",
        "--out",
        b.to_str().unwrap(),
    ]);
    let read = |d: &Path| std::fs::read(d.join("heightmap.r16")).unwrap();
    assert!(read(&a) == read(&b), "the saved world is the edited world");
}

#[test]
fn an_invalid_edit_keeps_the_world_and_names_the_field_and_undo_restores_the_bytes() {
    let original = WorldConfig::preset("default").unwrap();
    let mut e = edited();
    let after = e.config().clone();
    e.draft.blend.factor = -1.0;
    assert!(e.commit().is_none());
    assert!(
        e.error().unwrap().contains("blend.factor"),
        "{:?}",
        e.error()
    );
    assert_eq!(
        e.config(),
        &after,
        "the world on screen is the last valid one"
    );
    e.draft = after.clone();
    assert!(e.commit().is_none() && e.error().is_none());
    let world = e.undo().expect("one edit to undo");
    assert_eq!(e.config(), &original);
    assert_eq!(
        heights(world.config()),
        heights(&original),
        "undo restores the bytes"
    );
    let world = e.redo().expect("one edit to redo");
    assert_eq!(heights(world.config()), heights(&after));
}

#[test]
fn a_burst_of_200_edits_leaves_one_generation_of_jobs() {
    let mut e = Editor::new(WorldConfig::preset("default").unwrap(), None);
    let world = Arc::new(World::new(e.config()).unwrap());
    let ground = Arc::new(GroundLayers::new(&world, None).0);
    let mut s = Streamer::with_ground(
        world,
        StreamSettings {
            view_distance: 1500.0,
            ..StreamSettings::default()
        },
        2,
        ground.clone(),
    );
    let cam = Camera::new([0.0, 300.0, 0.0], 0.0, -10.0);
    s.update(&cam);
    for i in 0..200 {
        e.draft.biomes[1].height_multiplier = 71.0 + f64::from(i);
        let world = e.commit().expect("a valid edit");
        s.set_world(world, ground.clone());
        s.update(&cam);
    }
    let (queued, old) = s.pending_generations();
    assert!(queued <= 1, "{queued} generations queued");
    assert!(
        old <= 2,
        "{old} jobs of older worlds still in the workers' hands"
    );
    assert!(!s.queued().is_empty(), "the last edit's chunks are queued");
    assert_eq!(s.world().config(), e.config());
}

#[test]
fn the_area_export_writes_the_files_of_landform_export() {
    let dir = tempfile::tempdir().unwrap();
    let e = edited();
    let mine = dir.path().join("area");
    let progress = landform_view::editor::ExportProgress::default();
    export_area(e.config(), (128.0, -260.0), 256.0, false, &mine, &progress).unwrap();
    assert_eq!(
        progress.lock().unwrap().0,
        "writing",
        "the progress reached the last stage"
    );
    // The command a user would type for the same square: 256 m around (128, -260) on 4 m
    // cells is 65 samples from (0, -388).
    let saved = dir.path().join("area.toml");
    let theirs = dir.path().join("cli");
    run_cli(&[
        "export",
        "--config",
        saved.to_str().unwrap(),
        "--origin",
        "0,-388",
        "--size",
        "65",
        "--out",
        theirs.to_str().unwrap(),
    ]);
    let mut compared = 0;
    for entry in std::fs::read_dir(&theirs).unwrap() {
        let name = entry.unwrap().file_name();
        let n = name.to_string_lossy();
        if n.ends_with(".json") || n.starts_with('.') {
            continue; // timings and paths
        }
        let a = std::fs::read(mine.join(&name)).unwrap();
        let b = std::fs::read(theirs.join(&name)).unwrap();
        assert!(a == b, "{n} differs");
        compared += 1;
    }
    assert!(compared >= 4, "{compared} files compared");
}

#[test]
fn set_in_the_viewer_changes_the_screenshot() {
    if renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let shot = |name: &str, extra: &[&str]| {
        let path = dir.path().join(name);
        let mut args = vec![
            "--screenshot",
            path.to_str().unwrap(),
            "--size",
            "120x68",
            "--view-distance",
            "800",
            "--erosion",
            "off",
            "--camera",
            "0,250,0,0,-20",
        ];
        args.extend_from_slice(extra);
        let o = view_bin(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        image::open(&path).unwrap().to_rgba8().into_raw()
    };
    let plain = shot("plain.png", &[]);
    let high = shot("set.png", &["--set", "elevation_height=400"]);
    let changed = plain
        .chunks(4)
        .zip(high.chunks(4))
        .filter(|(a, b)| a != b)
        .count();
    assert!(changed > 500, "{changed} pixels changed");
}

#[test]
fn the_panels_draw_without_changing_the_config() {
    use landform_view::panels::{curve_ui, world_panel, Action, PanelState};
    let ctx = egui::Context::default();
    let mut e = Editor::new(WorldConfig::preset("default").unwrap(), None);
    let mut state = PanelState::default();
    let mut keys = vec![[0.0, 0.0], [0.4, 0.1], [1.0, 1.0]];
    for _ in 0..3 {
        let mut output = ctx.run_pass(egui::RawInput::default(), |ctx| {
            egui::Window::new("test").show(ctx, |ui| {
                assert_eq!(world_panel(ui, &mut e, &mut state), Action::None);
                curve_ui(ui, &mut keys);
            });
        });
        // Nothing draws these frames: say so (egui checks it when the delta is dropped).
        output.textures_delta.clear();
    }
    assert_eq!(&e.draft, e.config(), "no input, no edit");
    assert_eq!(keys, vec![[0.0, 0.0], [0.4, 0.1], [1.0, 1.0]]);
}
