//! The minimap: the biome map (the sea blue, where the world has one) or one layout map around
//! the camera, with the camera's
//! marker, a readout of the weights and layout values under the pointer, and a click to move
//! there. The picture is sampled from the world on the render thread at a coarse spacing
//! (96 x 96 points), again only when the camera has moved an eighth of the map or the world
//! changed.

use std::sync::Arc;

use egui::{Color32, ColorImage, Pos2, Sense, Stroke, TextureHandle, Vec2};
use landform::config::LayoutMap;
use landform::World;

/// Samples a side of the map.
const SIDE: usize = 96;

/// The sea on the biome map (ground at or below the world's sea level).
const SEA: Color32 = Color32::from_rgb(38, 92, 170);

/// What the map shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapLayer {
    /// The biome colours blended by weight.
    Biomes,
    /// One layout map, as a grey ramp.
    Layout(LayoutMap),
}

/// The minimap's state.
pub struct Minimap {
    /// Metres across.
    pub span: f64,
    /// What it shows.
    pub layer: MapLayer,
    texture: Option<TextureHandle>,
    made_for: Option<(f64, f64, usize, MapLayer, f64)>,
    rect: Option<egui::Rect>,
}

impl Default for Minimap {
    fn default() -> Self {
        Self {
            span: 6000.0,
            layer: MapLayer::Biomes,
            texture: None,
            made_for: None,
            rect: None,
        }
    }
}

impl Minimap {
    /// Where the map was drawn last frame, in points (the map's centre is the world point it
    /// was made around).
    #[must_use]
    pub fn rect(&self) -> Option<egui::Rect> {
        self.rect
    }

    fn image(&self, world: &World, (cx, cz): (f64, f64)) -> ColorImage {
        let colours: Vec<[u8; 3]> = world.biomes().iter().map(|b| b.color).collect();
        let sea = world.config().sea_level.map(|s| s as f32);
        let step = self.span / SIDE as f64;
        let half = self.span / 2.0;
        let world = world.sampler([cx - half, cx + half], [cz - half, cz + half]);
        let mut pixels = Vec::with_capacity(SIDE * SIDE);
        for r in 0..SIDE {
            for c in 0..SIDE {
                let x = cx - self.span / 2.0 + (c as f64 + 0.5) * step;
                let z = cz - self.span / 2.0 + (r as f64 + 0.5) * step;
                let s = world.sample(x, z);
                pixels.push(match self.layer {
                    MapLayer::Biomes if sea.is_some_and(|sea| s.height <= sea) => SEA,
                    MapLayer::Biomes => {
                        let mut rgb = [0.0f32; 3];
                        for (w, col) in s.weights.iter().zip(&colours) {
                            for k in 0..3 {
                                rgb[k] += w * f32::from(col[k]);
                            }
                        }
                        Color32::from_rgb(rgb[0] as u8, rgb[1] as u8, rgb[2] as u8)
                    }
                    MapLayer::Layout(m) => {
                        let v = (s.layout.get(m) * 255.0) as u8;
                        Color32::from_gray(v)
                    }
                });
            }
        }
        ColorImage::new([SIDE, SIDE], pixels)
    }

    /// Draws the map centred on the camera at `(x, z)` looking along `yaw` (radians, 0 north);
    /// returns a point the user clicked, to move the camera there.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        world: &Arc<World>,
        (x, z): (f64, f64),
        yaw: f32,
    ) -> Option<(f64, f64)> {
        ui.horizontal(|ui| {
            egui::ComboBox::from_id_salt("map layer")
                .selected_text(match self.layer {
                    MapLayer::Biomes => "biomes",
                    MapLayer::Layout(m) => m.name(),
                })
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut self.layer, MapLayer::Biomes, "biomes");
                    for m in LayoutMap::ALL {
                        ui.selectable_value(&mut self.layer, MapLayer::Layout(m), m.name());
                    }
                });
            ui.add(
                egui::Slider::new(&mut self.span, 1000.0..=40_000.0)
                    .text("m")
                    .logarithmic(true),
            );
        });
        let key = Arc::as_ptr(world) as usize;
        let stale = self.made_for.is_none_or(|(mx, mz, w, layer, span)| {
            (mx - x).hypot(mz - z) > self.span / 8.0
                || w != key
                || layer != self.layer
                || span != self.span
        });
        if stale {
            let image = self.image(world, (x, z));
            match &mut self.texture {
                Some(t) => t.set(image, egui::TextureOptions::NEAREST),
                None => {
                    self.texture = Some(ui.ctx().load_texture(
                        "minimap",
                        image,
                        egui::TextureOptions::NEAREST,
                    ));
                }
            }
            self.made_for = Some((x, z, key, self.layer, self.span));
        }
        let (mx, mz, ..) = self.made_for?;
        let texture = self.texture.as_ref()?;
        let size = Vec2::splat(220.0);
        let (rect, response) = ui.allocate_exact_size(size, Sense::click());
        self.rect = Some(rect);
        ui.painter().image(
            texture.id(),
            rect,
            egui::Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0)),
            Color32::WHITE,
        );
        let to_screen = |wx: f64, wz: f64| {
            Pos2::new(
                rect.left() + ((wx - mx) / self.span + 0.5) as f32 * rect.width(),
                rect.top() + ((wz - mz) / self.span + 0.5) as f32 * rect.height(),
            )
        };
        let to_world = |p: Pos2| {
            (
                mx + (f64::from((p.x - rect.left()) / rect.width()) - 0.5) * self.span,
                mz + (f64::from((p.y - rect.top()) / rect.height()) - 0.5) * self.span,
            )
        };
        let me = to_screen(x, z);
        let ahead = me + Vec2::new(yaw.sin(), -yaw.cos()) * 10.0;
        ui.painter()
            .circle_stroke(me, 4.0, Stroke::new(2.0, Color32::WHITE));
        ui.painter()
            .line_segment([me, ahead], Stroke::new(2.0, Color32::WHITE));
        if let Some(p) = response.hover_pos() {
            let (wx, wz) = to_world(p);
            let s = world.sample(wx, wz);
            let weights: Vec<String> = world
                .biomes()
                .iter()
                .zip(&s.weights)
                .filter(|(_, w)| **w > 0.0)
                .map(|(b, w)| format!("{} {:.2}", b.name, w))
                .collect();
            let layout: Vec<String> = LayoutMap::ALL
                .iter()
                .map(|m| format!("{} {:.2}", m.name(), s.layout.get(*m)))
                .collect();
            ui.small(format!("{wx:.0}, {wz:.0}: {:.1} m", s.height));
            ui.small(weights.join("  "));
            ui.small(layout.join("  "));
        }
        if response.clicked() {
            return response.interact_pointer_pos().map(to_world);
        }
        None
    }
}
