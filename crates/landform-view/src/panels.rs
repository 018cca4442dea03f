//! The editor's egui panels: every field of the world config, a curve editor, and the file
//! and history buttons. The panels change [`Editor::draft`]; the app commits it.

use egui::{Color32, DragValue, Pos2, Sense, Stroke, Ui, Vec2};
use landform::config::{BlendMethod, Combine, LayoutMap, LayoutMapConfig, Rule, SpeciesConfig};
use landform::curve::Curve;
use landform::noise::NoiseSettings;

use crate::editor::Editor;

/// What the file and history buttons asked for.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// Nothing.
    None,
    /// Undo one edit.
    Undo,
    /// Redo one edit.
    Redo,
    /// Save to the current file, or to this one.
    Save(Option<String>),
    /// Open this file.
    Open(String),
    /// Reset to this preset.
    Reset(String),
    /// Export the square of this side (metres) around the camera into this folder.
    Export {
        /// Folder.
        dir: String,
        /// Side, metres.
        size: f64,
    },
}

/// Frames the way to a new refusal is held open and scrolled to.
const REVEAL_FRAMES: u32 = 20;

/// Text fields of the panels that are not config fields.
#[derive(Debug, Clone)]
pub struct PanelState {
    /// The Save as / Open path.
    pub path: String,
    /// The export folder.
    pub export_dir: String,
    /// The export square's side, metres.
    pub export_size: f64,
    /// A message from the last file action.
    pub status: String,
    /// The refusal (field, message) drawn last frame: a new one opens the way to its field.
    pub shown_refusal: Option<(String, String)>,
    /// Frames left in which the way to a new refusal is held open and scrolled to (the
    /// sections take a few frames to open).
    pub reveal_frames: u32,
}

impl Default for PanelState {
    fn default() -> Self {
        Self {
            path: "world.toml".into(),
            export_dir: "export".into(),
            export_size: 2048.0,
            status: String::new(),
            shown_refusal: None,
            reveal_frames: 0,
        }
    }
}

/// The field the library refused (its dotted path, as in the config error) and its message,
/// drawn next to that field's widget; `reveal` opens the sections on the way to it (the frame
/// the refusal first shows), so the message is in view.
#[derive(Debug, Clone, Copy)]
struct Refused<'a> {
    field: &'a str,
    message: &'a str,
    reveal: bool,
}

impl Refused<'_> {
    /// Whether the refusal is about `path` or a part of it (`biome[0].curve` for
    /// `biome[0].curve[2]`, `biome[0].noise.offset` for `biome[0].noise.offset.x`).
    fn under(&self, path: &str) -> bool {
        self.field
            .strip_prefix(path)
            .is_some_and(|rest| rest.is_empty() || rest.starts_with(['.', '[']))
    }
}

/// Where in the config the widgets being drawn are, and the refusal, if any.
#[derive(Debug, Clone, Copy)]
struct At<'a> {
    path: &'a str,
    refused: Option<Refused<'a>>,
}

impl<'a> At<'a> {
    fn path(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    fn child(&self, path: &'a str) -> Self {
        Self {
            path,
            refused: self.refused,
        }
    }

    fn refusal(&self, path: &str) -> Option<Refused<'a>> {
        self.refused.filter(|r| r.under(path))
    }

    /// The message in red, scrolled into view the frame it first shows.
    fn message(ui: &mut Ui, r: Refused<'_>) {
        let label = ui.colored_label(Color32::LIGHT_RED, r.message);
        if r.reveal {
            label.scroll_to_me(Some(egui::Align::Center));
        }
    }

    /// The message when the refused field is `path` or inside it.
    fn note(&self, ui: &mut Ui, path: &str) {
        if let Some(r) = self.refusal(path) {
            Self::message(ui, r);
        }
    }

    /// [`At::note`] as a row of its own under a grid row.
    fn grid_note(&self, ui: &mut Ui, path: &str) {
        if let Some(r) = self.refusal(path) {
            ui.label("");
            Self::message(ui, r);
            ui.end_row();
        }
    }

    /// A collapsing section for the config part at `path`: its title red while a refused field
    /// lies inside, and opened the frame the refusal first shows.
    fn section<R>(
        &self,
        ui: &mut Ui,
        title: impl Into<String>,
        path: &str,
        add: impl FnOnce(&mut Ui) -> R,
    ) -> Option<R> {
        let inside = self.refused.filter(|r| r.under(path));
        let mut text = egui::RichText::new(title.into());
        if inside.is_some() {
            text = text.color(Color32::LIGHT_RED);
        }
        let mut header = egui::CollapsingHeader::new(text).id_salt(path);
        if inside.is_some_and(|r| r.reveal) {
            header = header.open(Some(true));
        }
        header.show(ui, add).body_returned
    }
}

fn noise_ui(ui: &mut Ui, at: At<'_>, n: &mut NoiseSettings) {
    egui::Grid::new(ui.next_auto_id())
        .num_columns(2)
        .show(ui, |ui| {
            ui.label("octaves");
            ui.add(DragValue::new(&mut n.octaves).range(1..=16));
            ui.end_row();
            at.grid_note(ui, &at.path("octaves"));
            ui.label("persistence");
            ui.add(
                DragValue::new(&mut n.persistence)
                    .speed(0.01)
                    .range(0.0..=16.0),
            );
            ui.end_row();
            at.grid_note(ui, &at.path("persistence"));
            ui.label("lacunarity");
            ui.add(
                DragValue::new(&mut n.lacunarity)
                    .speed(0.01)
                    .range(0.0..=16.0),
            );
            ui.end_row();
            at.grid_note(ui, &at.path("lacunarity"));
            ui.label("scale (m)");
            ui.add(DragValue::new(&mut n.scale).speed(5.0).range(0.001..=1e7));
            ui.end_row();
            at.grid_note(ui, &at.path("scale"));
            ui.label("offset (m)");
            ui.horizontal(|ui| {
                ui.add(DragValue::new(&mut n.offset[0]).speed(10.0));
                ui.add(DragValue::new(&mut n.offset[1]).speed(10.0));
            });
            ui.end_row();
            at.grid_note(ui, &at.path("offset"));
            ui.label("seed");
            ui.add(DragValue::new(&mut n.seed));
            ui.end_row();
        });
}

/// A curve editor: drag keys, double-click to add one, right-click a key to delete it (two
/// stay). The monotone curve through the keys is drawn live.
pub fn curve_ui(ui: &mut Ui, keys: &mut Vec<[f64; 2]>) {
    let (rect, response) = ui.allocate_exact_size(Vec2::new(220.0, 130.0), Sense::click());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 2.0, Color32::from_gray(24));
    let to_screen = |k: [f64; 2]| {
        Pos2::new(
            rect.left() + k[0] as f32 * rect.width(),
            rect.bottom() - k[1] as f32 * rect.height(),
        )
    };
    let from_screen = |p: Pos2| {
        [
            f64::from(((p.x - rect.left()) / rect.width()).clamp(0.0, 1.0)),
            f64::from(((rect.bottom() - p.y) / rect.height()).clamp(0.0, 1.0)),
        ]
    };
    match Curve::new(keys) {
        Ok(curve) => {
            let points: Vec<Pos2> = (0..=64)
                .map(|i| {
                    let x = i as f32 / 64.0;
                    to_screen([f64::from(x), f64::from(curve.eval(x))])
                })
                .collect();
            painter.add(egui::Shape::line(
                points,
                Stroke::new(1.5, Color32::LIGHT_GREEN),
            ));
        }
        Err(e) => {
            painter.text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                e.to_string(),
                egui::FontId::proportional(11.0),
                Color32::LIGHT_RED,
            );
        }
    }
    let mut remove = None;
    let n = keys.len();
    for (i, key) in keys.iter_mut().enumerate() {
        let centre = to_screen(*key);
        let id = response.id.with(i);
        let handle = ui.interact(
            egui::Rect::from_center_size(centre, Vec2::splat(12.0)),
            id,
            Sense::click_and_drag(),
        );
        if handle.dragged() {
            if let Some(p) = handle.interact_pointer_pos() {
                *key = from_screen(p);
            }
        }
        if handle.secondary_clicked() && n > 2 {
            remove = Some(i);
        }
        let colour = if handle.hovered() {
            Color32::WHITE
        } else {
            Color32::YELLOW
        };
        painter.circle_filled(centre, 4.0, colour);
    }
    if let Some(i) = remove {
        keys.remove(i);
    }
    if response.double_clicked() {
        if let Some(p) = response.interact_pointer_pos() {
            keys.push(from_screen(p));
        }
    }
    keys.sort_by(|a, b| a[0].total_cmp(&b[0]));
}

/// An optional number: a checkbox (labelled `check`) that sets it to `default` or clears it,
/// and its value beside it while set.
fn optional_value<T: egui::emath::Numeric>(
    ui: &mut Ui,
    value: &mut Option<T>,
    (default, check): (T, &str),
    speed: f64,
) {
    ui.horizontal(|ui| {
        let mut on = value.is_some();
        ui.checkbox(&mut on, check);
        match (on, value.is_some()) {
            (true, false) => *value = Some(default),
            (false, true) => *value = None,
            _ => {}
        }
        if let Some(v) = value {
            ui.add(DragValue::new(v).speed(speed));
        }
    });
}

fn optional_curve_ui(ui: &mut Ui, at: At<'_>, curve: &mut Option<Vec<[f64; 2]>>) {
    let mut on = curve.is_some();
    ui.checkbox(&mut on, "remap curve");
    match (on, curve.is_some()) {
        (true, false) => *curve = Some(vec![[0.0, 0.0], [1.0, 1.0]]),
        (false, true) => *curve = None,
        _ => {}
    }
    if let Some(keys) = curve {
        curve_ui(ui, keys);
    }
    at.note(ui, &at.path("curve"));
}

fn layout_ui(ui: &mut Ui, at: At<'_>, name: &str, map: &mut LayoutMapConfig) {
    let path = at.path(name);
    at.section(ui, name, &path, |ui| {
        let noise = format!("{path}.noise");
        noise_ui(ui, at.child(&noise), &mut map.noise);
        optional_curve_ui(ui, at.child(&path), &mut map.curve);
    });
}

fn rule_ui(ui: &mut Ui, at: At<'_>, rule: &mut Rule) -> bool {
    let mut keep = true;
    ui.horizontal(|ui| {
        egui::ComboBox::from_id_salt(ui.next_auto_id())
            .selected_text(rule.map.name())
            .show_ui(ui, |ui| {
                for m in LayoutMap::ALL {
                    ui.selectable_value(&mut rule.map, m, m.name());
                }
            });
        ui.add(DragValue::new(&mut rule.min).speed(0.01).prefix("min "));
        ui.add(DragValue::new(&mut rule.max).speed(0.01).prefix("max "));
        ui.add(
            DragValue::new(&mut rule.softness)
                .speed(0.01)
                .prefix("soft "),
        );
        keep = !ui.small_button("x").clicked();
    });
    at.note(ui, at.path);
    keep
}

fn species_ui(ui: &mut Ui, at: At<'_>, s: &mut SpeciesConfig) -> bool {
    let mut keep = true;
    at.section(ui, format!("species {}", s.name), at.path, |ui| {
        egui::Grid::new(ui.next_auto_id())
            .num_columns(2)
            .show(ui, |ui| {
                ui.label("name");
                ui.text_edit_singleline(&mut s.name);
                ui.end_row();
                at.grid_note(ui, &at.path("name"));
                ui.label("density (/ha)");
                ui.add(DragValue::new(&mut s.density).speed(0.5).range(0.0..=1e6));
                ui.end_row();
                at.grid_note(ui, &at.path("density"));
                ui.label("min spacing (m)");
                ui.add(DragValue::new(&mut s.min_spacing).speed(0.1));
                ui.end_row();
                at.grid_note(ui, &at.path("min_spacing"));
                ui.label("max slope (°)");
                ui.add(DragValue::new(&mut s.max_slope).speed(0.5));
                ui.end_row();
                at.grid_note(ui, &at.path("max_slope"));
                ui.label("altitude (m)");
                ui.horizontal(|ui| {
                    ui.add(DragValue::new(&mut s.altitude[0]).speed(5.0));
                    ui.add(DragValue::new(&mut s.altitude[1]).speed(5.0));
                });
                ui.end_row();
                at.grid_note(ui, &at.path("altitude"));
                ui.label("scale");
                ui.horizontal(|ui| {
                    ui.add(DragValue::new(&mut s.scale[0]).speed(0.01));
                    ui.add(DragValue::new(&mut s.scale[1]).speed(0.01));
                });
                ui.end_row();
                at.grid_note(ui, &at.path("scale"));
                ui.label("model file");
                let mut model = s.model.clone().unwrap_or_default();
                if ui.text_edit_singleline(&mut model).changed() {
                    s.model = (!model.is_empty()).then_some(model);
                }
                ui.end_row();
            });
        keep = !ui.button("remove species").clicked();
    });
    keep
}

/// A labelled number in a two-column grid, with the refusal of config field `path` under it.
fn grid_value(ui: &mut Ui, at: At<'_>, label: &str, path: &str, value: DragValue<'_>) {
    ui.label(label);
    ui.add(value);
    ui.end_row();
    at.grid_note(ui, path);
}

fn biome_ui(
    ui: &mut Ui,
    at: At<'_>,
    b: &mut landform::config::BiomeConfig,
    (i, count): (usize, usize),
) -> Option<BiomeEdit> {
    let mut edit = None;
    ui.horizontal(|ui| {
        ui.text_edit_singleline(&mut b.name);
        ui.color_edit_button_srgb(&mut b.color);
    });
    at.note(ui, &at.path("name"));
    ui.horizontal(|ui| {
        for (label, e, enabled) in [
            ("up", BiomeEdit::Up, i > 0),
            ("down", BiomeEdit::Down, i + 1 < count),
            ("duplicate", BiomeEdit::Duplicate, true),
            ("remove", BiomeEdit::Remove, count > 1),
        ] {
            if ui.add_enabled(enabled, egui::Button::new(label)).clicked() {
                edit = Some(e);
            }
        }
    });
    egui::Grid::new("biome fields")
        .num_columns(2)
        .show(ui, |ui| {
            grid_value(
                ui,
                at,
                "height multiplier (m)",
                &at.path("height_multiplier"),
                DragValue::new(&mut b.height_multiplier).speed(1.0),
            );
            grid_value(
                ui,
                at,
                "baseline (m)",
                &at.path("baseline"),
                DragValue::new(&mut b.baseline).speed(0.5),
            );
            grid_value(
                ui,
                at,
                "hardness",
                &at.path("hardness"),
                DragValue::new(&mut b.hardness).speed(0.02),
            );
            grid_value(
                ui,
                at,
                "rainfall",
                &at.path("rainfall"),
                DragValue::new(&mut b.rainfall).speed(0.02),
            );
            // Unticked, the biome takes the erosion settings' `soil_depth`.
            ui.label("soil depth (m)");
            optional_value(ui, &mut b.soil_depth, (1.0, "own"), 0.05);
            ui.end_row();
            ui.label("combine");
            ui.horizontal(|ui| {
                ui.radio_value(&mut b.combine, Combine::Multiply, "multiply");
                ui.radio_value(&mut b.combine, Combine::Add, "add");
            });
            ui.end_row();
            ui.label("texture file");
            let mut t = b.texture.clone().unwrap_or_default();
            if ui.text_edit_singleline(&mut t).changed() {
                b.texture = (!t.is_empty()).then_some(t);
            }
            ui.end_row();
        });
    let noise = at.path("noise");
    at.section(ui, "noise", &noise, |ui| {
        noise_ui(ui, at.child(&noise), &mut b.noise);
    });
    optional_curve_ui(ui, at, &mut b.curve);
    ui.label("rules");
    at.note(ui, &at.path("rule"));
    let mut k = 0;
    b.rules.retain_mut(|r| {
        let path = format!("{}.rule[{k}]", at.path);
        k += 1;
        rule_ui(ui, at.child(&path), r)
    });
    if ui.small_button("add rule").clicked() {
        b.rules.push(Rule {
            map: LayoutMap::Elevation,
            min: 0.0,
            max: 1.0,
            softness: 0.1,
        });
    }
    let mut k = 0;
    b.species.retain_mut(|s| {
        let path = format!("{}.species[{k}]", at.path);
        k += 1;
        species_ui(ui, at.child(&path), s)
    });
    if ui.small_button("add species").clicked() {
        let mut s: SpeciesConfig =
            toml::from_str(&format!("name = \"species{}\"", b.species.len() + 1))
                .expect("a species of defaults");
        s.density = 10.0;
        b.species.push(s);
    }
    edit
}

/// A change to the list of biomes asked for by one biome's buttons.
#[derive(Debug, Clone, Copy)]
enum BiomeEdit {
    Up,
    Down,
    Duplicate,
    Remove,
}

fn erosion_ui(ui: &mut Ui, at: At<'_>, e: &mut landform::config::ErosionConfig) {
    egui::Grid::new("erosion").num_columns(2).show(ui, |ui| {
        let row = |ui: &mut Ui, name: &str, key: &str, v: &mut f64, speed: f64| {
            grid_value(ui, at, name, &at.path(key), DragValue::new(v).speed(speed));
        };
        row(
            ui,
            "droplets per cell",
            "droplets_per_cell",
            &mut e.droplets_per_cell,
            0.01,
        );
        ui.label("droplets in all");
        optional_value(ui, &mut e.droplets, (1_000_000, "fixed"), 1000.0);
        ui.end_row();
        row(
            ui,
            "height unit (m)",
            "height_unit",
            &mut e.height_unit,
            1.0,
        );
        row(ui, "inertia", "inertia", &mut e.inertia, 0.005);
        row(ui, "capacity", "capacity", &mut e.capacity, 0.05);
        row(ui, "min slope", "min_slope", &mut e.min_slope, 0.001);
        row(ui, "erode speed", "erode_speed", &mut e.erode_speed, 0.005);
        row(
            ui,
            "deposit speed",
            "deposit_speed",
            &mut e.deposit_speed,
            0.005,
        );
        row(ui, "evaporation", "evaporation", &mut e.evaporation, 0.002);
        row(ui, "gravity", "gravity", &mut e.gravity, 0.1);
        row(
            ui,
            "initial water",
            "initial_water",
            &mut e.initial_water,
            0.01,
        );
        row(
            ui,
            "initial speed",
            "initial_speed",
            &mut e.initial_speed,
            0.01,
        );
        row(
            ui,
            "humidity rainfall",
            "humidity_rainfall",
            &mut e.humidity_rainfall,
            0.01,
        );
        row(
            ui,
            "talus angle (°)",
            "talus_angle",
            &mut e.talus_angle,
            0.5,
        );
        row(
            ui,
            "thermal rate",
            "thermal_rate",
            &mut e.thermal_rate,
            0.01,
        );
        row(ui, "settle rate", "settle_rate", &mut e.settle_rate, 0.01);
        row(ui, "soil depth (m)", "soil_depth", &mut e.soil_depth, 0.05);
        grid_value(
            ui,
            at,
            "max lifetime (steps)",
            &at.path("max_lifetime"),
            DragValue::new(&mut e.max_lifetime).range(1..=10_000),
        );
        grid_value(
            ui,
            at,
            "brush radius (cells)",
            &at.path("radius"),
            DragValue::new(&mut e.radius).range(1..=64),
        );
        // Lengths in metres, replacing the two above where ticked.
        for (label, field, value, default) in [
            ("brush radius (m)", "radius_m", &mut e.radius_m, 20.0),
            ("lifetime (m)", "lifetime_m", &mut e.lifetime_m, 120.0),
        ] {
            ui.label(label);
            optional_value(ui, value, (default, ""), 0.5);
            ui.end_row();
            at.grid_note(ui, &at.path(field));
        }
        ui.label("fill pits first");
        ui.checkbox(&mut e.fill_pits, "");
        ui.end_row();
        grid_value(
            ui,
            at,
            "thermal iterations",
            &at.path("thermal_iterations"),
            DragValue::new(&mut e.thermal_iterations).range(0..=10_000),
        );
        grid_value(
            ui,
            at,
            "settle iterations",
            &at.path("settle_iterations"),
            DragValue::new(&mut e.settle_iterations).range(0..=10_000),
        );
        ui.label("fill pits last");
        ui.checkbox(&mut e.fill_after, "");
        ui.end_row();
        grid_value(
            ui,
            at,
            "deepest filled (m)",
            &at.path("fill_depth"),
            DragValue::new(&mut e.fill_depth).speed(0.1),
        );
        let f = &mut e.fluvial;
        ui.label("fluvial pass");
        ui.checkbox(&mut f.enabled, "(finite exports only)");
        ui.end_row();
        let fluvial = |ui: &mut Ui, name: &str, key: &str, v: &mut f64, speed: f64| {
            grid_value(
                ui,
                at,
                name,
                &at.path(&format!("fluvial.{key}")),
                DragValue::new(v).speed(speed),
            );
        };
        fluvial(ui, "fluvial cell (m)", "cell", &mut f.cell, 1.0);
        fluvial(ui, "fluvial years", "years", &mut f.years, 1000.0);
        grid_value(
            ui,
            at,
            "fluvial steps",
            &at.path("fluvial.steps"),
            DragValue::new(&mut f.steps).range(1..=10_000),
        );
        fluvial(ui, "erodibility K", "k", &mut f.k, 1e-6);
        fluvial(ui, "area exponent m", "m", &mut f.m, 0.01);
        fluvial(ui, "slope exponent n", "n", &mut f.n, 0.01);
        fluvial(ui, "uplift (m/yr)", "uplift", &mut f.uplift, 1e-5);
        fluvial(
            ui,
            "channel area (m2)",
            "channel_area",
            &mut f.channel_area,
            1000.0,
        );
        fluvial(
            ui,
            "diffusion (m2/yr)",
            "diffusion",
            &mut f.diffusion,
            0.001,
        );
    });
}

/// Every field of the draft config, the history and file buttons. Returns what a button
/// asked for. A field the library refused shows its message under it, and the sections on
/// the way to it open the frame the refusal first shows.
pub fn world_panel(ui: &mut Ui, editor: &mut Editor, state: &mut PanelState) -> Action {
    let mut action = Action::None;
    let (can_undo, can_redo) = editor.can_undo_redo();
    ui.horizontal(|ui| {
        if ui
            .add_enabled(can_undo, egui::Button::new("Undo"))
            .clicked()
        {
            action = Action::Undo;
        }
        if ui
            .add_enabled(can_redo, egui::Button::new("Redo"))
            .clicked()
        {
            action = Action::Redo;
        }
        if ui.button("Save").clicked() {
            action = Action::Save(None);
        }
        if ui.button("Reset").clicked() {
            action = Action::Reset("default".into());
        }
    });
    ui.horizontal(|ui| {
        ui.text_edit_singleline(&mut state.path);
        if ui.button("Save as").clicked() {
            action = Action::Save(Some(state.path.clone()));
        }
        if ui.button("Open").clicked() {
            action = Action::Open(state.path.clone());
        }
    });
    ui.horizontal(|ui| {
        ui.label("export");
        ui.add(
            DragValue::new(&mut state.export_size)
                .range(64.0..=16384.0)
                .suffix(" m"),
        );
        ui.text_edit_singleline(&mut state.export_dir);
        if ui.button("Export area").clicked() {
            action = Action::Export {
                dir: state.export_dir.clone(),
                size: state.export_size,
            };
        }
    });
    if !state.status.is_empty() {
        ui.small(&state.status);
    }
    let refused = editor
        .refused_field()
        .map(|(f, m)| (f.to_string(), m.to_string()));
    if let Some((field, _)) = &refused {
        ui.colored_label(
            Color32::LIGHT_RED,
            format!("not applied: {field} (its message is beside it)"),
        );
    }
    if refused != state.shown_refusal {
        state.reveal_frames = REVEAL_FRAMES;
    }
    let reveal = state.reveal_frames > 0;
    state.reveal_frames = state.reveal_frames.saturating_sub(1);
    state.shown_refusal.clone_from(&refused);
    let at = At {
        path: "",
        refused: refused.as_ref().map(|(field, message)| Refused {
            field,
            message,
            reveal,
        }),
    };
    ui.separator();
    let c = &mut editor.draft;
    egui::ScrollArea::vertical()
        .max_height(520.0)
        .show(ui, |ui| {
            egui::Grid::new("world").num_columns(2).show(ui, |ui| {
                ui.label("seed");
                ui.add(DragValue::new(&mut c.seed));
                ui.end_row();
                grid_value(
                    ui,
                    at,
                    "cell (m)",
                    "cell",
                    DragValue::new(&mut c.cell).speed(0.05).range(0.001..=1e5),
                );
                ui.label("chunk size");
                egui::ComboBox::from_id_salt("chunk")
                    .selected_text(c.chunk_size.to_string())
                    .show_ui(ui, |ui| {
                        for s in [32, 64, 128, 256, 512] {
                            ui.selectable_value(&mut c.chunk_size, s, s.to_string());
                        }
                    });
                ui.end_row();
                grid_value(
                    ui,
                    at,
                    "elevation base (m)",
                    "elevation_base",
                    DragValue::new(&mut c.elevation_base).speed(1.0),
                );
                grid_value(
                    ui,
                    at,
                    "elevation height (m)",
                    "elevation_height",
                    DragValue::new(&mut c.elevation_height).speed(1.0),
                );
                ui.label("sea level (m)");
                optional_value(ui, &mut c.sea_level, (0.0, ""), 0.5);
                ui.end_row();
                at.grid_note(ui, "sea_level");
                grid_value(
                    ui,
                    at,
                    "blend factor",
                    "blend.factor",
                    DragValue::new(&mut c.blend.factor).speed(0.02),
                );
                grid_value(
                    ui,
                    at,
                    "blend min weight",
                    "blend.min_weight",
                    DragValue::new(&mut c.blend.min_weight)
                        .speed(0.002)
                        .range(0.0..=0.99),
                );
                ui.label("blend method");
                egui::ComboBox::from_id_salt("blend method")
                    .selected_text(c.blend.method.name())
                    .show_ui(ui, |ui| {
                        for m in BlendMethod::ALL {
                            ui.selectable_value(&mut c.blend.method, m, m.name());
                        }
                    });
                ui.end_row();
                grid_value(
                    ui,
                    at,
                    "blend radius (m)",
                    "blend.radius",
                    DragValue::new(&mut c.blend.radius).speed(2.0),
                );
                grid_value(
                    ui,
                    at,
                    "blend relief (m)",
                    "blend.relief",
                    DragValue::new(&mut c.blend.relief).speed(0.5),
                );
            });
            at.section(ui, "layout maps", "layout", |ui| {
                let layout = at.child("layout");
                layout_ui(ui, layout, "elevation", &mut c.layout.elevation);
                layout_ui(ui, layout, "temperature", &mut c.layout.temperature);
                layout_ui(ui, layout, "humidity", &mut c.layout.humidity);
                layout_ui(ui, layout, "erosion", &mut c.layout.erosion);
            });
            let mut edit = None;
            let count = c.biomes.len();
            for (i, b) in c.biomes.iter_mut().enumerate() {
                let path = format!("biome[{i}]");
                ui.push_id(("biome", i), |ui| {
                    at.section(ui, format!("biome {}", b.name), &path, |ui| {
                        if let Some(e) = biome_ui(ui, at.child(&path), b, (i, count)) {
                            edit = Some((i, e));
                        }
                    });
                });
            }
            match edit {
                Some((i, BiomeEdit::Up)) if i > 0 => c.biomes.swap(i - 1, i),
                Some((i, BiomeEdit::Down)) if i + 1 < count => c.biomes.swap(i, i + 1),
                Some((i, BiomeEdit::Duplicate)) => {
                    let mut copy = c.biomes[i].clone();
                    copy.name = format!("{} copy", copy.name);
                    c.biomes.insert(i + 1, copy);
                }
                Some((i, BiomeEdit::Remove)) if count > 1 => {
                    c.biomes.remove(i);
                }
                _ => {}
            }
            if ui.button("add biome").clicked() {
                let mut b = c.biomes.last().cloned().expect("a world has a biome");
                b.name = format!("biome{}", c.biomes.len() + 1);
                c.biomes.push(b);
            }
            if let Some(r) = at.refused.filter(|r| r.field == "biome") {
                At::message(ui, r);
            }
            at.section(ui, "erosion", "erosion", |ui| {
                erosion_ui(ui, at.child("erosion"), &mut c.erosion);
            });
        });
    action
}
