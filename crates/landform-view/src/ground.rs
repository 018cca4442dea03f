//! Textured ground: the albedo layers the `textured` mode blends, and the per-vertex layer
//! weights that say how much of each a vertex shows.
//!
//! Layer 0 is rock (drawn on cliffs whatever the biome) and layer 1 snow (drawn by altitude);
//! then one layer per distinct biome texture: a user's PNG/JPEG (`texture = "..."` on the
//! biome) or a procedural default chosen by the biome's name (sand, grass, soil, basalt,
//! rock, snow). At most [`MAX_LAYERS`] layers: biomes beyond that share the procedural layer
//! their name picks, with a message. Procedural layers are tileable fractal value noise made
//! at start, [`TEXTURE_SIZE`] pixels a side; every layer is mipmapped on upload.

use std::path::Path;

use image::{Rgba, RgbaImage};
use landform::mesh::Mesh;
use landform::{World, WorldGrid};

use crate::geometry::GpuVertex;
use crate::models;

/// Ground layers at most (the vertex carries eight weights).
pub const MAX_LAYERS: usize = 8;

/// Side of the procedural textures and of every layer (user textures are resized to it).
pub const TEXTURE_SIZE: u32 = 256;

/// The procedural materials.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Material {
    /// Grey, cracked rock.
    Rock,
    /// White snow with blue shadows.
    Snow,
    /// Warm rippled sand.
    Sand,
    /// Green grass with dry patches.
    Grass,
    /// Brown soil with pebbles and moss.
    Soil,
    /// Dark basalt with rust.
    Basalt,
}

impl Material {
    /// The default for a biome, from the words in its name.
    #[must_use]
    pub fn for_biome(name: &str) -> Material {
        let n = name.to_ascii_lowercase();
        let table: [(&[&str], Material); 5] = [
            (
                &["desert", "dune", "sand", "beach", "shore"],
                Material::Sand,
            ),
            (&["volcan", "basalt", "lava", "ash"], Material::Basalt),
            (
                &["snow", "glacier", "ice", "tundra", "arctic"],
                Material::Snow,
            ),
            (
                &[
                    "plain", "grass", "meadow", "prairie", "steppe", "savanna", "field",
                ],
                Material::Grass,
            ),
            (&["cliff", "rock", "crag", "canyon"], Material::Rock),
        ];
        table
            .iter()
            .find(|(words, _)| words.iter().any(|w| n.contains(w)))
            .map_or(Material::Soil, |&(_, m)| m)
    }

    /// The material's tileable texture.
    #[must_use]
    pub fn texture(self) -> RgbaImage {
        let (a, b, c): ([f32; 3], [f32; 3], [f32; 3]) = match self {
            Material::Rock => ([0.20, 0.19, 0.18], [0.32, 0.30, 0.28], [0.12, 0.11, 0.11]),
            Material::Snow => ([0.86, 0.89, 0.95], [0.97, 0.98, 1.0], [0.74, 0.80, 0.90]),
            Material::Sand => ([0.76, 0.60, 0.38], [0.86, 0.72, 0.50], [0.62, 0.46, 0.28]),
            Material::Grass => ([0.30, 0.46, 0.16], [0.44, 0.58, 0.22], [0.50, 0.46, 0.24]),
            Material::Soil => ([0.36, 0.30, 0.20], [0.40, 0.44, 0.22], [0.26, 0.21, 0.15]),
            Material::Basalt => ([0.05, 0.045, 0.05], [0.11, 0.10, 0.10], [0.22, 0.11, 0.06]),
        };
        let salt = self as u32 * 7 + 3;
        let n = TEXTURE_SIZE;
        RgbaImage::from_fn(n, n, |x, y| {
            let (u, v) = (x as f32 / n as f32, y as f32 / n as f32);
            let broad = fbm(u, v, 4, 4, salt);
            let fine = fbm(u, v, 32, 3, salt + 1);
            let detail = match self {
                // Ripples across the sand.
                Material::Sand => {
                    0.5 + 0.5 * ((u * 12.0 + broad * 2.0) * std::f32::consts::TAU).sin()
                }
                // Cracks: where a mid-scale noise is near its middle.
                Material::Rock | Material::Basalt => {
                    let m = fbm(u, v, 8, 3, salt + 2);
                    1.0 - ((m - 0.5).abs() * 12.0).min(1.0)
                }
                _ => fine,
            };
            let mut col = [0.0f32; 3];
            for k in 0..3 {
                let base = a[k] + (b[k] - a[k]) * fine;
                let patch = base + (c[k] - base) * smooth(0.55, 0.75, broad);
                col[k] = match self {
                    Material::Rock | Material::Basalt => patch * (1.0 - 0.45 * detail),
                    Material::Sand => patch * (0.92 + 0.12 * detail),
                    _ => patch * (0.85 + 0.3 * detail),
                };
            }
            let px = col.map(|c| (models::linear_to_srgb(c.clamp(0.0, 1.0)) * 255.0).round() as u8);
            Rgba([px[0], px[1], px[2], 255])
        })
    }
}

fn smooth(a: f32, b: f32, x: f32) -> f32 {
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

fn lattice(i: u32, j: u32, salt: u32) -> f32 {
    let mut h =
        i.wrapping_mul(0x8DA6_B343) ^ j.wrapping_mul(0xD816_3841) ^ salt.wrapping_mul(0xCB1A_B31F);
    h ^= h >> 13;
    h = h.wrapping_mul(0x5BD1_E995);
    h ^= h >> 15;
    (h >> 8) as f32 / (1u32 << 24) as f32
}

/// Value noise with `period` lattice cells across the unit square, so it tiles.
fn value(u: f32, v: f32, period: u32, salt: u32) -> f32 {
    let (x, y) = (u * period as f32, v * period as f32);
    let (i, j) = (x.floor(), y.floor());
    let (tx, ty) = (x - i, y - y.floor());
    let (tx, ty) = (tx * tx * (3.0 - 2.0 * tx), ty * ty * (3.0 - 2.0 * ty));
    let (i, j) = (i as u32 % period, j as u32 % period);
    let (i1, j1) = ((i + 1) % period, (j + 1) % period);
    let a = lattice(i, j, salt) + (lattice(i1, j, salt) - lattice(i, j, salt)) * tx;
    let b = lattice(i, j1, salt) + (lattice(i1, j1, salt) - lattice(i, j1, salt)) * tx;
    a + (b - a) * ty
}

/// Tileable fractal value noise in [0, 1].
fn fbm(u: f32, v: f32, period: u32, octaves: u32, salt: u32) -> f32 {
    let (mut sum, mut amp, mut norm, mut p) = (0.0, 1.0, 0.0, period);
    for o in 0..octaves {
        sum += amp * value(u, v, p, salt * 31 + o);
        norm += amp;
        amp *= 0.5;
        p *= 2;
    }
    sum / norm
}

/// Where a layer's image comes from.
#[derive(Debug, Clone)]
pub enum LayerSource {
    /// A procedural material, made when the layers are uploaded.
    Procedural(Material),
    /// A user's texture, resized to [`TEXTURE_SIZE`].
    Image(RgbaImage),
}

/// The ground layers of a world and which layer each biome draws.
#[derive(Debug, Clone)]
pub struct GroundLayers {
    /// The layers; 0 rock, 1 snow.
    pub layers: Vec<LayerSource>,
    /// Layer of each biome, in config order.
    pub biome_layer: Vec<usize>,
    /// Snow starts at this height, metres.
    pub snow_line: f32,
}

impl GroundLayers {
    /// The layers for `world`: each biome's `texture` (relative to `config_dir`) when it has one
    /// and it loads, else its name's procedural default. Also returns one message per texture
    /// that failed or did not fit, naming the biome and the file.
    #[must_use]
    pub fn new(world: &World, config_dir: Option<&Path>) -> (Self, Vec<String>) {
        let mut errors = Vec::new();
        let mut keys: Vec<String> = vec!["rock".into(), "snow".into()];
        let mut layers = vec![
            LayerSource::Procedural(Material::Rock),
            LayerSource::Procedural(Material::Snow),
        ];
        let mut biome_layer = Vec::new();
        for biome in world.biomes() {
            let material = Material::for_biome(&biome.name);
            let fallback = |keys: &mut Vec<String>, layers: &mut Vec<LayerSource>| {
                let key = format!("{material:?}").to_lowercase();
                if let Some(k) = keys.iter().position(|k| *k == key) {
                    return k;
                }
                if layers.len() < MAX_LAYERS {
                    keys.push(key);
                    layers.push(LayerSource::Procedural(material));
                    layers.len() - 1
                } else {
                    0
                }
            };
            let layer = match &biome.texture {
                Some(file) => {
                    let path = models::resolve(config_dir, file);
                    let key = format!("file:{}", path.display());
                    if let Some(k) = keys.iter().position(|k| *k == key) {
                        k
                    } else if layers.len() >= MAX_LAYERS {
                        errors.push(format!(
                            "biome {}: texture {}: more than {MAX_LAYERS} ground layers; drawing its default",
                            biome.name,
                            path.display()
                        ));
                        fallback(&mut keys, &mut layers)
                    } else {
                        match models::load_texture(&path) {
                            Ok(img) => {
                                keys.push(key);
                                layers.push(LayerSource::Image(image::imageops::resize(
                                    &img,
                                    TEXTURE_SIZE,
                                    TEXTURE_SIZE,
                                    image::imageops::FilterType::Triangle,
                                )));
                                layers.len() - 1
                            }
                            Err(e) => {
                                errors.push(format!(
                                    "biome {}: {e}; drawing its default",
                                    biome.name
                                ));
                                fallback(&mut keys, &mut layers)
                            }
                        }
                    }
                }
                None => fallback(&mut keys, &mut layers),
            };
            biome_layer.push(layer);
        }
        let (_, top) = world.config().height_bounds();
        let snow_line = (top * 0.75).max(50.0) as f32;
        (
            Self {
                layers,
                biome_layer,
                snow_line,
            },
            errors,
        )
    }

    /// The layers' images, all [`TEXTURE_SIZE`] square.
    #[must_use]
    pub fn images(&self) -> Vec<RgbaImage> {
        self.layers
            .iter()
            .map(|l| match l {
                LayerSource::Procedural(m) => m.texture(),
                LayerSource::Image(img) => img.clone(),
            })
            .collect()
    }

    /// The eight layer weights (0 to 255) of every vertex of `mesh`, from the biome weights of
    /// `grid` (the chunk's samples, whose first sample is lattice sample `first`) at the
    /// sample under each vertex. Layer 1's weight is the snow cover: above the snow line
    /// where the temperature map is low (cold ground), whatever the biome; the shader lays it
    /// only on ground flat enough to hold it.
    pub fn paint(
        &self,
        vertices: &mut [GpuVertex],
        mesh: &Mesh,
        grid: &WorldGrid,
        first: [i64; 2],
        cell: f64,
    ) {
        let (w, h) = (grid.region().width() as i64, grid.region().height() as i64);
        let origin = mesh.origin();
        for v in vertices {
            let i = ((origin[0] + f64::from(v.position[0])) / cell).round() as i64 - first[0];
            let j = ((origin[2] + f64::from(v.position[2])) / cell).round() as i64 - first[1];
            let k = (j.clamp(0, h - 1) * w + i.clamp(0, w - 1)) as usize;
            let mut sums = [0.0f32; MAX_LAYERS];
            for (b, &layer) in self.biome_layer.iter().enumerate() {
                sums[layer] += grid.weight(b)[k];
            }
            let height = grid.heights()[k];
            let temperature = grid.layout()[landform::config::LayoutMap::Temperature.index()][k];
            let snow = smooth(self.snow_line - 30.0, self.snow_line + 60.0, height)
                * smooth(0.6, 0.35, temperature);
            sums[1] = sums[1].max(snow);
            v.materials = sums.map(|s| (s.clamp(0.0, 1.0) * 255.0).round() as u8);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn procedural_textures_tile_and_differ() {
        let all = [
            Material::Rock,
            Material::Snow,
            Material::Sand,
            Material::Grass,
            Material::Soil,
            Material::Basalt,
        ];
        let mut means = Vec::new();
        for m in all {
            let t = m.texture();
            let n = TEXTURE_SIZE - 1;
            // The last column continues into the first: neighbours differ no more than inside.
            let step = |a: &Rgba<u8>, b: &Rgba<u8>| {
                (0..3)
                    .map(|k| i32::from(a[k]).abs_diff(i32::from(b[k])))
                    .max()
                    .unwrap()
            };
            let seam = (0..TEXTURE_SIZE)
                .map(|y| step(t.get_pixel(n, y), t.get_pixel(0, y)))
                .max()
                .unwrap();
            let inside = (0..TEXTURE_SIZE)
                .map(|y| step(t.get_pixel(n / 2, y), t.get_pixel(n / 2 + 1, y)))
                .max()
                .unwrap();
            assert!(
                seam <= inside.max(8) * 2,
                "{m:?}: seam {seam}, inside {inside}"
            );
            let mean: Vec<f64> = (0..3)
                .map(|k| {
                    t.pixels().map(|p| f64::from(p[k])).sum::<f64>()
                        / f64::from(TEXTURE_SIZE * TEXTURE_SIZE)
                })
                .collect();
            means.push(mean);
        }
        for a in 0..means.len() {
            for b in a + 1..means.len() {
                let d: f64 = (0..3).map(|k| (means[a][k] - means[b][k]).abs()).sum();
                assert!(d > 20.0, "{:?} and {:?} look alike", all[a], all[b]);
            }
        }
    }

    #[test]
    fn biome_names_pick_materials() {
        assert_eq!(Material::for_biome("desert"), Material::Sand);
        assert_eq!(Material::for_biome("volcanic"), Material::Basalt);
        assert_eq!(Material::for_biome("plains"), Material::Grass);
        assert_eq!(Material::for_biome("mountains"), Material::Soil);
    }
}
