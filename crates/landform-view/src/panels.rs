//! The editor's egui panels: every field of the world config, a curve editor, and the file
//! and history buttons. The panels change [`Editor::draft`]; the app commits it.

use egui::{Color32, DragValue, Pos2, Sense, Stroke, Ui, Vec2};
use landform::config::{Combine, LayoutMap, LayoutMapConfig, Rule, SpeciesConfig};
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
}

impl Default for PanelState {
    fn default() -> Self {
        Self {
            path: "world.toml".into(),
            export_dir: "export".into(),
            export_size: 2048.0,
            status: String::new(),
        }
    }
}

fn noise_ui(ui: &mut Ui, n: &mut NoiseSettings) {
    egui::Grid::new(ui.next_auto_id())
        .num_columns(2)
        .show(ui, |ui| {
            ui.label("octaves");
            ui.add(DragValue::new(&mut n.octaves).range(1..=16));
            ui.end_row();
            ui.label("persistence");
            ui.add(
                DragValue::new(&mut n.persistence)
                    .speed(0.01)
                    .range(0.0..=16.0),
            );
            ui.end_row();
            ui.label("lacunarity");
            ui.add(
                DragValue::new(&mut n.lacunarity)
                    .speed(0.01)
                    .range(0.0..=16.0),
            );
            ui.end_row();
            ui.label("scale (m)");
            ui.add(DragValue::new(&mut n.scale).speed(5.0).range(0.001..=1e7));
            ui.end_row();
            ui.label("offset (m)");
            ui.horizontal(|ui| {
                ui.add(DragValue::new(&mut n.offset[0]).speed(10.0));
                ui.add(DragValue::new(&mut n.offset[1]).speed(10.0));
            });
            ui.end_row();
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

fn optional_curve_ui(ui: &mut Ui, curve: &mut Option<Vec<[f64; 2]>>) {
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
}

fn layout_ui(ui: &mut Ui, name: &str, map: &mut LayoutMapConfig) {
    ui.collapsing(name, |ui| {
        noise_ui(ui, &mut map.noise);
        optional_curve_ui(ui, &mut map.curve);
    });
}

fn rule_ui(ui: &mut Ui, rule: &mut Rule) -> bool {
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
    keep
}

fn species_ui(ui: &mut Ui, s: &mut SpeciesConfig) -> bool {
    let mut keep = true;
    ui.collapsing(format!("species {}", s.name), |ui| {
        egui::Grid::new(ui.next_auto_id())
            .num_columns(2)
            .show(ui, |ui| {
                ui.label("name");
                ui.text_edit_singleline(&mut s.name);
                ui.end_row();
                ui.label("density (/ha)");
                ui.add(DragValue::new(&mut s.density).speed(0.5).range(0.0..=1e6));
                ui.end_row();
                ui.label("min spacing (m)");
                ui.add(DragValue::new(&mut s.min_spacing).speed(0.1));
                ui.end_row();
                ui.label("max slope (°)");
                ui.add(DragValue::new(&mut s.max_slope).speed(0.5));
                ui.end_row();
                ui.label("altitude (m)");
                ui.horizontal(|ui| {
                    ui.add(DragValue::new(&mut s.altitude[0]).speed(5.0));
                    ui.add(DragValue::new(&mut s.altitude[1]).speed(5.0));
                });
                ui.end_row();
                ui.label("scale");
                ui.horizontal(|ui| {
                    ui.add(DragValue::new(&mut s.scale[0]).speed(0.01));
                    ui.add(DragValue::new(&mut s.scale[1]).speed(0.01));
                });
                ui.end_row();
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

/// Every field of the draft config, the history and file buttons. Returns what a button
/// asked for.
#[allow(clippy::too_many_lines)]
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
    if let Some(e) = editor.error() {
        ui.colored_label(Color32::LIGHT_RED, format!("not applied: {e}"));
    }
    ui.separator();
    let c = &mut editor.draft;
    egui::ScrollArea::vertical()
        .max_height(520.0)
        .show(ui, |ui| {
            egui::Grid::new("world").num_columns(2).show(ui, |ui| {
                ui.label("seed");
                ui.add(DragValue::new(&mut c.seed));
                ui.end_row();
                ui.label("cell (m)");
                ui.add(DragValue::new(&mut c.cell).speed(0.05).range(0.001..=1e5));
                ui.end_row();
                ui.label("chunk size");
                egui::ComboBox::from_id_salt("chunk")
                    .selected_text(c.chunk_size.to_string())
                    .show_ui(ui, |ui| {
                        for s in [32, 64, 128, 256, 512] {
                            ui.selectable_value(&mut c.chunk_size, s, s.to_string());
                        }
                    });
                ui.end_row();
                ui.label("elevation base (m)");
                ui.add(DragValue::new(&mut c.elevation_base).speed(1.0));
                ui.end_row();
                ui.label("elevation height (m)");
                ui.add(DragValue::new(&mut c.elevation_height).speed(1.0));
                ui.end_row();
                ui.label("blend factor");
                ui.add(DragValue::new(&mut c.blend.factor).speed(0.02));
                ui.end_row();
                ui.label("blend min weight");
                ui.add(
                    DragValue::new(&mut c.blend.min_weight)
                        .speed(0.002)
                        .range(0.0..=0.99),
                );
                ui.end_row();
            });
            ui.collapsing("layout maps", |ui| {
                layout_ui(ui, "elevation", &mut c.layout.elevation);
                layout_ui(ui, "temperature", &mut c.layout.temperature);
                layout_ui(ui, "humidity", &mut c.layout.humidity);
                layout_ui(ui, "erosion", &mut c.layout.erosion);
            });
            let mut remove = None;
            let mut duplicate = None;
            let mut swap = None;
            let count = c.biomes.len();
            for (i, b) in c.biomes.iter_mut().enumerate() {
                ui.push_id(("biome", i), |ui| {
                    ui.collapsing(format!("biome {}", b.name), |ui| {
                        ui.horizontal(|ui| {
                            ui.text_edit_singleline(&mut b.name);
                            ui.color_edit_button_srgb(&mut b.color);
                        });
                        ui.horizontal(|ui| {
                            if ui.add_enabled(i > 0, egui::Button::new("up")).clicked() {
                                swap = Some((i - 1, i));
                            }
                            if ui
                                .add_enabled(i + 1 < count, egui::Button::new("down"))
                                .clicked()
                            {
                                swap = Some((i, i + 1));
                            }
                            if ui.button("duplicate").clicked() {
                                duplicate = Some(i);
                            }
                            if ui
                                .add_enabled(count > 1, egui::Button::new("remove"))
                                .clicked()
                            {
                                remove = Some(i);
                            }
                        });
                        egui::Grid::new("biome fields")
                            .num_columns(2)
                            .show(ui, |ui| {
                                ui.label("height multiplier (m)");
                                ui.add(DragValue::new(&mut b.height_multiplier).speed(1.0));
                                ui.end_row();
                                ui.label("baseline (m)");
                                ui.add(DragValue::new(&mut b.baseline).speed(0.5));
                                ui.end_row();
                                ui.label("hardness");
                                ui.add(DragValue::new(&mut b.hardness).speed(0.02));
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
                        ui.collapsing("noise", |ui| noise_ui(ui, &mut b.noise));
                        optional_curve_ui(ui, &mut b.curve);
                        ui.label("rules");
                        b.rules.retain_mut(|r| rule_ui(ui, r));
                        if ui.small_button("add rule").clicked() {
                            b.rules.push(Rule {
                                map: LayoutMap::Elevation,
                                min: 0.0,
                                max: 1.0,
                                softness: 0.1,
                            });
                        }
                        b.species.retain_mut(|s| species_ui(ui, s));
                        if ui.small_button("add species").clicked() {
                            let mut s: SpeciesConfig = toml::from_str(&format!(
                                "name = \"species{}\"",
                                b.species.len() + 1
                            ))
                            .expect("a species of defaults");
                            s.density = 10.0;
                            b.species.push(s);
                        }
                    });
                });
            }
            if let Some((a, b)) = swap {
                c.biomes.swap(a, b);
            }
            if let Some(i) = duplicate {
                let mut copy = c.biomes[i].clone();
                copy.name = format!("{} copy", copy.name);
                c.biomes.insert(i + 1, copy);
            }
            if let Some(i) = remove {
                c.biomes.remove(i);
            }
            if ui.button("add biome").clicked() {
                let mut b = c.biomes.last().cloned().expect("a world has a biome");
                b.name = format!("biome{}", c.biomes.len() + 1);
                c.biomes.push(b);
            }
            ui.collapsing("erosion", |ui| {
                let e = &mut c.erosion;
                egui::Grid::new("erosion").num_columns(2).show(ui, |ui| {
                    let row = |ui: &mut Ui, name: &str, v: &mut f64, speed: f64| {
                        ui.label(name);
                        ui.add(DragValue::new(v).speed(speed));
                        ui.end_row();
                    };
                    row(ui, "droplets per cell", &mut e.droplets_per_cell, 0.01);
                    ui.label("droplets in all");
                    ui.horizontal(|ui| {
                        let mut fixed = e.droplets.is_some();
                        ui.checkbox(&mut fixed, "fixed");
                        match (fixed, e.droplets) {
                            (true, None) => e.droplets = Some(1_000_000),
                            (false, Some(_)) => e.droplets = None,
                            _ => {}
                        }
                        if let Some(n) = &mut e.droplets {
                            ui.add(DragValue::new(n).speed(1000.0));
                        }
                    });
                    ui.end_row();
                    row(ui, "height unit (m)", &mut e.height_unit, 1.0);
                    row(ui, "inertia", &mut e.inertia, 0.005);
                    row(ui, "capacity", &mut e.capacity, 0.05);
                    row(ui, "min slope", &mut e.min_slope, 0.001);
                    row(ui, "erode speed", &mut e.erode_speed, 0.005);
                    row(ui, "deposit speed", &mut e.deposit_speed, 0.005);
                    row(ui, "evaporation", &mut e.evaporation, 0.002);
                    row(ui, "gravity", &mut e.gravity, 0.1);
                    row(ui, "initial water", &mut e.initial_water, 0.01);
                    row(ui, "initial speed", &mut e.initial_speed, 0.01);
                    row(ui, "humidity rainfall", &mut e.humidity_rainfall, 0.01);
                    row(ui, "talus angle (°)", &mut e.talus_angle, 0.5);
                    row(ui, "thermal rate", &mut e.thermal_rate, 0.01);
                    ui.label("max lifetime (steps)");
                    ui.add(DragValue::new(&mut e.max_lifetime).range(1..=10_000));
                    ui.end_row();
                    ui.label("brush radius (cells)");
                    ui.add(DragValue::new(&mut e.radius).range(1..=64));
                    ui.end_row();
                    ui.label("fill pits first");
                    ui.checkbox(&mut e.fill_pits, "");
                    ui.end_row();
                    ui.label("thermal iterations");
                    ui.add(DragValue::new(&mut e.thermal_iterations).range(0..=10_000));
                    ui.end_row();
                });
            });
        });
    action
}
