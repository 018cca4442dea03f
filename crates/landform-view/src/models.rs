//! Plant and rock models: procedural low-poly defaults built in code (nothing needed on disk),
//! and users' own models from OBJ+MTL (with a `map_Kd` texture) or glTF/GLB files.
//!
//! Every model has one to three levels of detail, sits with its lowest point at y = 0 and its
//! bounding box centred on the origin in x and z. **Units:** a loaded model's units are taken
//! as metres (glTF's own unit; the common one for OBJ), so a 12-unit tree is 12 m tall before
//! the instance's scale (the species' `scale` range) multiplies it. A loaded model has one
//! level of detail and at most one texture (the first material that has one); the other
//! materials' diffuse colours become vertex colours.

use std::path::{Path, PathBuf};

use glam::{Mat4, Vec3};

use crate::geometry::GpuVertex;

/// Most triangles a model may have at each level of detail to keep 100,000 visible instances
/// at 60 fps on an ordinary discrete GPU (see [`crate::vegetation`]).
pub const TRIANGLE_BUDGET: [usize; 3] = [400, 120, 40];

/// Largest side of a model texture, pixels; larger textures are refused before decoding.
pub const MAX_TEXTURE_SIDE: u32 = 8192;

/// Most triangles in one loaded model.
pub const MAX_MODEL_TRIANGLES: usize = 2_000_000;

/// One level of detail: triangles in the vertex layout the renderer reads.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModelMesh {
    /// Vertices in metres from the model's base.
    pub vertices: Vec<GpuVertex>,
    /// Triangle list.
    pub indices: Vec<u32>,
}

impl ModelMesh {
    /// Triangles.
    #[must_use]
    pub fn triangles(&self) -> usize {
        self.indices.len() / 3
    }
}

/// A model: its levels of detail (finest first) and an optional albedo texture (sRGB RGBA8).
#[derive(Debug, Clone)]
pub struct Model {
    /// What it is (the default's kind or the file name).
    pub name: String,
    /// Finest first; at least one.
    pub lods: Vec<ModelMesh>,
    /// Albedo multiplied with the vertex colours; white where none.
    pub texture: Option<image::RgbaImage>,
    /// Height of the bounding box, metres.
    pub height: f32,
}

impl Model {
    /// How far the model reaches across the ground from its origin (where it stands), metres:
    /// its finest level's widest vertex.
    #[must_use]
    pub fn footprint(&self) -> f32 {
        self.lods.first().map_or(0.0, |lod| {
            lod.vertices
                .iter()
                .map(|v| v.position[0].hypot(v.position[2]))
                .fold(0.0, f32::max)
        })
    }
}

/// The kinds of procedural default.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Conifer: a trunk under stacked cones.
    Pine,
    /// Broadleaf tree: a trunk under a round crown.
    Broadleaf,
    /// A round bush.
    Bush,
    /// A low, spiky shrub.
    Shrub,
    /// A tuft of grass blades.
    Grass,
    /// A saguaro-like cactus with two arms.
    Cactus,
    /// A rounded, lumpy rock.
    Rock,
    /// A cluster of hexagonal basalt columns.
    Basalt,
}

impl Kind {
    /// Every kind.
    pub const ALL: [Kind; 8] = [
        Kind::Pine,
        Kind::Broadleaf,
        Kind::Bush,
        Kind::Shrub,
        Kind::Grass,
        Kind::Cactus,
        Kind::Rock,
        Kind::Basalt,
    ];

    /// The default for a species, from the words in its name: `pine`, `fir`, `spruce`,
    /// `conifer` give pines; `oak`, `tree`, `birch`, `beech`, `broadleaf`, `palm` broadleaf
    /// trees; `bush`; `shrub`, `scrub`, `sage`; `grass`, `reed`, `fern`; `cactus`,
    /// `succulent`; `rock`, `boulder`, `stone`; `basalt`, `column`. Anything else is a bush.
    #[must_use]
    pub fn for_species(name: &str) -> Kind {
        let n = name.to_ascii_lowercase();
        let table: [(&[&str], Kind); 8] = [
            (&["basalt", "column"], Kind::Basalt),
            (&["pine", "fir", "spruce", "conifer", "cedar"], Kind::Pine),
            (&["cactus", "succulent", "saguaro"], Kind::Cactus),
            (&["rock", "boulder", "stone"], Kind::Rock),
            (&["grass", "reed", "fern"], Kind::Grass),
            (&["shrub", "scrub", "sage", "heath"], Kind::Shrub),
            (&["bush"], Kind::Bush),
            (
                &[
                    "oak",
                    "tree",
                    "birch",
                    "beech",
                    "broadleaf",
                    "palm",
                    "maple",
                    "elm",
                ],
                Kind::Broadleaf,
            ),
        ];
        table
            .iter()
            .find(|(words, _)| words.iter().any(|w| n.contains(w)))
            .map_or(Kind::Bush, |&(_, k)| k)
    }

    /// The procedural model of this kind, with its levels of detail.
    #[must_use]
    pub fn model(self) -> Model {
        let lods: Vec<ModelMesh> = (0..3).map(|lod| self.mesh(lod)).collect();
        let height = lods[0]
            .vertices
            .iter()
            .map(|v| v.position[1])
            .fold(0.0, f32::max);
        Model {
            name: format!("{self:?}").to_lowercase(),
            lods,
            texture: None,
            height,
        }
    }

    fn mesh(self, lod: u32) -> ModelMesh {
        let mut b = Builder::default();
        let bark = [92, 64, 44];
        // Sides of round parts: 8, 6, 4 for levels of detail 0, 1, 2.
        let sides = [8, 6, 4][lod as usize];
        match self {
            Kind::Pine => {
                let needles = [38, 78, 44];
                b.cone(Vec3::ZERO, 0.35, 0.2, 4.0, sides.min(6), bark);
                let tiers: &[(f32, f32, f32)] = match lod {
                    0 => &[(2.5, 3.2, 6.0), (5.5, 2.5, 5.0), (8.5, 1.7, 5.5)],
                    1 => &[(2.5, 3.0, 7.0), (6.5, 2.0, 7.5)],
                    _ => &[(2.0, 3.0, 12.0)],
                };
                for (k, &(y, r, h)) in tiers.iter().enumerate() {
                    let shade = 1.0 + 0.08 * k as f32;
                    b.cone(
                        Vec3::new(0.0, y, 0.0),
                        r,
                        0.0,
                        h,
                        sides,
                        tint(needles, shade),
                    );
                }
            }
            Kind::Broadleaf => {
                b.cone(Vec3::ZERO, 0.4, 0.28, 4.5, sides.min(6), bark);
                let leaves = [60, 110, 44];
                let rings = [5, 4, 3][lod as usize];
                b.blob(
                    Vec3::new(0.0, 6.5, 0.0),
                    Vec3::new(3.6, 3.0, 3.6),
                    rings,
                    sides,
                    leaves,
                    0.18,
                    1,
                );
                if lod == 0 {
                    b.blob(
                        Vec3::new(1.6, 5.4, 0.9),
                        Vec3::new(2.0, 1.7, 2.0),
                        4,
                        6,
                        tint(leaves, 0.9),
                        0.15,
                        2,
                    );
                }
            }
            Kind::Bush => {
                let rings = [4, 3, 2][lod as usize];
                b.blob(
                    Vec3::new(0.0, 0.7, 0.0),
                    Vec3::new(1.0, 0.75, 1.0),
                    rings,
                    sides,
                    [70, 112, 50],
                    0.2,
                    3,
                );
            }
            Kind::Shrub => {
                let twigs = [7, 5, 3][lod as usize];
                for k in 0..twigs {
                    let a = k as f32 * 2.4;
                    let lean = Vec3::new(a.cos() * 0.35, 1.0, a.sin() * 0.35);
                    b.spike(Vec3::ZERO, lean.normalize() * 0.8, 0.12, [112, 116, 62]);
                }
            }
            Kind::Grass => {
                // A clump about a metre across, so that a few hundred clumps a hectare read
                // as a meadow.
                let blades = [28, 12, 5][lod as usize];
                for k in 0..blades {
                    let a = k as f32 * 2.39996;
                    let r = 0.55 * ((k as f32 + 0.5) / blades as f32).sqrt();
                    let base = Vec3::new(a.cos() * r, 0.0, a.sin() * r);
                    let lean = 0.1 + 0.08 * hash01(k * 13 + 1);
                    let height = 0.35 + 0.3 * hash01(k * 7 + 2);
                    let tip = base + Vec3::new(a.cos() * lean, height, a.sin() * lean);
                    let root = tint([88, 138, 52], 0.9 + 0.2 * hash01(k * 3 + 5));
                    b.blade(
                        base,
                        tip,
                        0.045 * if lod == 0 { 1.0 } else { 1.6 },
                        root,
                        [156, 186, 88],
                    );
                }
            }
            Kind::Cactus => {
                let green = [66, 118, 62];
                b.cone(Vec3::ZERO, 0.28, 0.24, 3.2, sides, green);
                if lod < 2 {
                    let sides = if lod == 0 { 6 } else { 4 };
                    for (side, y, h) in [(1.0f32, 1.2f32, 1.1f32), (-1.0, 1.7, 0.9)] {
                        b.cone(
                            Vec3::new(0.22 * side, y, 0.0),
                            0.12,
                            0.12,
                            0.12,
                            sides,
                            green,
                        );
                        b.cone(Vec3::new(0.5 * side, y, 0.0), 0.15, 0.12, h, sides, green);
                        b.horizontal(
                            Vec3::new(0.15 * side, y + 0.05, 0.0),
                            0.4 * side,
                            0.13,
                            sides,
                            green,
                        );
                    }
                }
            }
            Kind::Rock => {
                let rings = [4, 3, 2][lod as usize];
                b.blob(
                    Vec3::new(0.0, 0.35, 0.0),
                    Vec3::new(0.8, 0.55, 0.65),
                    rings,
                    sides.max(5),
                    [128, 124, 118],
                    0.3,
                    4,
                );
            }
            Kind::Basalt => {
                let columns: &[(f32, f32, f32)] = match lod {
                    0 => &[
                        (0.0, 0.0, 2.6),
                        (0.55, 0.1, 2.0),
                        (-0.3, 0.5, 1.6),
                        (-0.4, -0.45, 2.2),
                        (0.25, -0.55, 1.3),
                    ],
                    1 => &[(0.0, 0.0, 2.6), (0.55, 0.1, 2.0), (-0.4, -0.2, 1.9)],
                    _ => &[(0.0, 0.0, 2.4)],
                };
                for (k, &(x, z, h)) in columns.iter().enumerate() {
                    let shade = 0.9 + 0.07 * k as f32;
                    b.cone(
                        Vec3::new(x, 0.0, z),
                        0.3,
                        0.3,
                        h,
                        6,
                        tint([58, 56, 60], shade),
                    );
                }
            }
        }
        b.finish()
    }
}

fn tint(c: [u8; 3], k: f32) -> [u8; 3] {
    c.map(|v| (f32::from(v) * k).round().clamp(0.0, 255.0) as u8)
}

/// Low-poly primitives with per-face normals.
#[derive(Default)]
struct Builder {
    mesh: ModelMesh,
    /// A point inside the primitive being built: face normals point away from it.
    centre: Vec3,
}

impl Builder {
    fn vertex(&mut self, p: Vec3, n: Vec3, colour: [u8; 3]) -> u32 {
        let i = self.mesh.vertices.len() as u32;
        self.mesh.vertices.push(GpuVertex {
            position: p.to_array(),
            normal: n.normalize_or(Vec3::Y).to_array(),
            uv: [0.0, 0.0],
            color: [colour[0], colour[1], colour[2], 255],
            materials: [0; 8],
        });
        i
    }

    /// A flat-shaded triangle, its normal pointing away from the primitive's centre.
    fn triangle(&mut self, a: Vec3, b: Vec3, c: Vec3, colour: [u8; 3]) {
        let mut n = (b - a).cross(c - a);
        if n.dot((a + b + c) / 3.0 - self.centre) < 0.0 {
            n = -n;
        }
        for p in [a, b, c] {
            let i = self.vertex(p, n, colour);
            self.mesh.indices.push(i);
        }
    }

    /// A frustum (a cone when `top` is 0) standing on `base`, `sides` faces, with a top cap.
    fn cone(
        &mut self,
        base: Vec3,
        bottom: f32,
        top: f32,
        height: f32,
        sides: u32,
        colour: [u8; 3],
    ) {
        self.centre = base + Vec3::Y * (height / 2.0);
        let ring = |r: f32, y: f32, k: u32| {
            let a = k as f32 / sides as f32 * std::f32::consts::TAU;
            base + Vec3::new(a.cos() * r, y, a.sin() * r)
        };
        for k in 0..sides {
            let (b0, b1) = (ring(bottom, 0.0, k), ring(bottom, 0.0, k + 1));
            if top > 0.0 {
                let (t0, t1) = (ring(top, height, k), ring(top, height, k + 1));
                self.triangle(b0, t1, b1, colour);
                self.triangle(b0, t0, t1, colour);
                self.triangle(base + Vec3::Y * height, t1, t0, colour);
            } else {
                self.triangle(b0, base + Vec3::Y * height, b1, colour);
            }
            self.triangle(base, b0, b1, colour);
        }
    }

    /// A horizontal cylinder from `start` reaching `length` along x (negative: towards -x).
    fn horizontal(&mut self, start: Vec3, length: f32, radius: f32, sides: u32, colour: [u8; 3]) {
        self.centre = start + Vec3::X * (length / 2.0);
        let ring = |x: f32, k: u32| {
            let a = k as f32 / sides as f32 * std::f32::consts::TAU;
            start + Vec3::new(x, a.cos() * radius, a.sin() * radius)
        };
        for k in 0..sides {
            let (a0, a1, b0, b1) = (
                ring(0.0, k),
                ring(0.0, k + 1),
                ring(length, k),
                ring(length, k + 1),
            );
            self.triangle(a0, b1, a1, colour);
            self.triangle(a0, b0, b1, colour);
        }
    }

    /// A lumpy ellipsoid: `rings` bands of `sides` faces, each vertex pushed in or out by up to
    /// `lumps` of its radius (a fixed hash of its place and `salt`).
    #[allow(clippy::too_many_arguments)]
    fn blob(
        &mut self,
        centre: Vec3,
        radii: Vec3,
        rings: u32,
        sides: u32,
        colour: [u8; 3],
        lumps: f32,
        salt: u32,
    ) {
        self.centre = centre;
        let point = |r: u32, s: u32| {
            let v = r as f32 / rings as f32 * std::f32::consts::PI;
            let u = (s % sides) as f32 / sides as f32 * std::f32::consts::TAU;
            let dir = Vec3::new(v.sin() * u.cos(), v.cos(), v.sin() * u.sin());
            let poles = r == 0 || r == rings;
            let h = if poles {
                0.5
            } else {
                hash01(r * 131 + (s % sides) * 17 + salt * 7919)
            };
            centre + dir * radii * (1.0 + lumps * (h - 0.5))
        };
        for r in 0..rings {
            for s in 0..sides {
                let (a, b, c, d) = (
                    point(r, s),
                    point(r, s + 1),
                    point(r + 1, s),
                    point(r + 1, s + 1),
                );
                let shade = 0.8 + 0.3 * (1.0 - r as f32 / rings as f32);
                let col = tint(colour, shade);
                if r > 0 {
                    self.triangle(a, b, c, col);
                }
                if r + 1 < rings {
                    self.triangle(b, d, c, col);
                }
            }
        }
    }

    /// A thin three-sided spike from `base` to `base + along`.
    fn spike(&mut self, base: Vec3, along: Vec3, width: f32, colour: [u8; 3]) {
        let side = along.cross(Vec3::Z).normalize_or(Vec3::X) * width;
        let other = along.cross(side).normalize_or(Vec3::Z) * width;
        let tip = base + along;
        self.centre = base + along * 0.4;
        let (a, b, c) = (
            base + side,
            base - side * 0.5 + other,
            base - side * 0.5 - other,
        );
        self.triangle(a, tip, b, colour);
        self.triangle(b, tip, c, colour);
        self.triangle(c, tip, a, colour);
    }

    /// A grass blade: a narrow triangle from `base` to `tip`, normals tilted up so that grass
    /// is lit like the ground it stands on; `root` colour at the base, `tip_colour` at the tip.
    fn blade(&mut self, base: Vec3, tip: Vec3, width: f32, root: [u8; 3], tip_colour: [u8; 3]) {
        let across = (tip - base).cross(Vec3::Y).normalize_or(Vec3::X) * width;
        let n = Vec3::Y;
        let i0 = self.vertex(base - across, n, root);
        let i1 = self.vertex(base + across, n, root);
        let i2 = self.vertex(tip, n, tip_colour);
        self.mesh.indices.extend([i0, i1, i2]);
    }

    fn finish(self) -> ModelMesh {
        self.mesh
    }
}

fn hash01(x: u32) -> f32 {
    let mut h = x.wrapping_mul(0x9E37_79B9) ^ 0x85EB_CA6B;
    h ^= h >> 15;
    h = h.wrapping_mul(0x2C1B_3C6D);
    h ^= h >> 12;
    (h >> 8) as f32 / (1u32 << 24) as f32
}

/// Why a model file could not be used.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The file could not be read or parsed.
    #[error("{path}: {message}")]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

fn file_error(path: &Path, message: impl std::fmt::Display) -> ModelError {
    ModelError::File {
        path: path.to_path_buf(),
        message: message.to_string(),
    }
}

/// Loads a model file: `.obj` (with its `.mtl` and `map_Kd` texture) or `.gltf`/`.glb`.
///
/// # Errors
/// A message naming the file: missing, a folder, empty, not a model, indices out of range,
/// a texture that is missing, not an image or larger than [`MAX_TEXTURE_SIDE`].
pub fn load(path: &Path) -> Result<Model, ModelError> {
    let meta = std::fs::metadata(path).map_err(|e| file_error(path, e))?;
    if meta.is_dir() {
        return Err(file_error(path, "is a folder, not a model file"));
    }
    if meta.len() == 0 {
        return Err(file_error(path, "is empty"));
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let (mesh, texture) = match ext.as_deref() {
        Some("obj") => load_obj(path)?,
        Some("glb" | "gltf") => load_gltf(path)?,
        _ => return Err(file_error(path, "is not a model: use .obj, .gltf or .glb")),
    };
    if mesh.indices.is_empty() {
        return Err(file_error(path, "has no triangles"));
    }
    Ok(normalise(
        path.file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
        mesh,
        texture,
    ))
}

/// Moves a loaded mesh so that it stands on y = 0, centred in x and z.
fn normalise(name: String, mut mesh: ModelMesh, texture: Option<image::RgbaImage>) -> Model {
    let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for v in &mesh.vertices {
        let p = Vec3::from_array(v.position);
        lo = lo.min(p);
        hi = hi.max(p);
    }
    let shift = Vec3::new(-(lo.x + hi.x) / 2.0, -lo.y, -(lo.z + hi.z) / 2.0);
    for v in &mut mesh.vertices {
        v.position = (Vec3::from_array(v.position) + shift).to_array();
    }
    Model {
        name,
        height: hi.y - lo.y,
        lods: vec![mesh],
        texture,
    }
}

fn check_finite(path: &Path, values: &[f32], what: &str) -> Result<(), ModelError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(file_error(
            path,
            format!("has a {what} that is not a finite number"),
        ))
    }
}

fn load_obj(path: &Path) -> Result<(ModelMesh, Option<image::RgbaImage>), ModelError> {
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    let (models, materials) = tobj::load_obj(path, &options).map_err(|e| file_error(path, e))?;
    // A missing or broken .mtl leaves the model white rather than refusing it.
    let materials = materials.unwrap_or_default();
    let dir = path.parent().unwrap_or(Path::new("."));
    let textured = materials.iter().position(|m| m.diffuse_texture.is_some());
    let texture = match textured.and_then(|k| materials[k].diffuse_texture.as_ref()) {
        Some(file) => Some(
            load_texture(&dir.join(file)).map_err(|e| file_error(path, format!("texture {e}")))?,
        ),
        None => None,
    };
    let mut out = ModelMesh::default();
    for m in &models {
        let mesh = &m.mesh;
        check_finite(path, &mesh.positions, "position")?;
        let count = mesh.positions.len() / 3;
        if mesh.indices.iter().any(|&i| i as usize >= count) {
            return Err(file_error(
                path,
                format!("object {:?} has a vertex index out of range", m.name),
            ));
        }
        let material = mesh.material_id.and_then(|k| materials.get(k));
        let uses_texture = mesh.material_id.is_some() && mesh.material_id == textured;
        let colour = if uses_texture {
            [255; 3]
        } else {
            material.and_then(|m| m.diffuse).map_or([255; 3], |d| {
                d.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8)
            })
        };
        let base = out.vertices.len() as u32;
        for k in 0..count {
            let p = [
                mesh.positions[3 * k],
                mesh.positions[3 * k + 1],
                mesh.positions[3 * k + 2],
            ];
            let n = mesh
                .normals
                .get(3 * k..3 * k + 3)
                .map_or([0.0; 3], |n| [n[0], n[1], n[2]]);
            let uv = mesh
                .texcoords
                .get(2 * k..2 * k + 2)
                .map_or([0.0; 2], |t| [t[0], 1.0 - t[1]]);
            out.vertices.push(GpuVertex {
                position: p,
                normal: n,
                uv,
                color: [colour[0], colour[1], colour[2], 255],
                materials: [0; 8],
            });
        }
        out.indices.extend(mesh.indices.iter().map(|&i| base + i));
        if mesh.normals.is_empty() {
            face_normals(&mut out, base as usize);
        }
        if out.indices.len() / 3 > MAX_MODEL_TRIANGLES {
            return Err(file_error(
                path,
                format!("has more than {MAX_MODEL_TRIANGLES} triangles"),
            ));
        }
    }
    Ok((out, texture))
}

/// Normals from the faces for vertices from `from` on (files without normals).
fn face_normals(mesh: &mut ModelMesh, from: usize) {
    let mut sums = vec![Vec3::ZERO; mesh.vertices.len() - from];
    for t in mesh.indices.chunks_exact(3) {
        if (t[0] as usize) < from {
            continue;
        }
        let p = t
            .iter()
            .map(|&i| Vec3::from_array(mesh.vertices[i as usize].position))
            .collect::<Vec<_>>();
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        for &i in t {
            sums[i as usize - from] += n;
        }
    }
    for (v, n) in mesh.vertices[from..].iter_mut().zip(sums) {
        v.normal = n.normalize_or(Vec3::Y).to_array();
    }
}

fn load_gltf(path: &Path) -> Result<(ModelMesh, Option<image::RgbaImage>), ModelError> {
    let (doc, buffers, images) = gltf::import(path).map_err(|e| file_error(path, e))?;
    let mut out = ModelMesh::default();
    let mut texture = None;
    let scene = doc.default_scene().or_else(|| doc.scenes().next());
    let Some(scene) = scene else {
        return Ok((out, None));
    };
    let mut stack: Vec<(gltf::Node<'_>, Mat4)> =
        scene.nodes().map(|n| (n, Mat4::IDENTITY)).collect();
    while let Some((node, parent)) = stack.pop() {
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        stack.extend(node.children().map(|c| (c, world)));
        let Some(mesh) = node.mesh() else { continue };
        let normal_matrix = world.inverse().transpose();
        for prim in mesh.primitives() {
            if prim.mode() != gltf::mesh::Mode::Triangles {
                continue;
            }
            let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
            let Some(positions) = reader.read_positions() else {
                continue;
            };
            let positions: Vec<[f32; 3]> = positions.collect();
            let normals: Vec<[f32; 3]> = reader
                .read_normals()
                .map(Iterator::collect)
                .unwrap_or_default();
            let uvs: Vec<[f32; 2]> = reader
                .read_tex_coords(0)
                .map(|t| t.into_f32().collect())
                .unwrap_or_default();
            let indices: Vec<u32> = reader.read_indices().map_or_else(
                || (0..positions.len() as u32).collect(),
                |i| i.into_u32().collect(),
            );
            if indices.iter().any(|&i| i as usize >= positions.len()) {
                return Err(file_error(
                    path,
                    "a primitive has a vertex index out of range",
                ));
            }
            let pbr = prim.material().pbr_metallic_roughness();
            let factor = pbr.base_color_factor();
            let mut colour = factor;
            if let Some(info) = pbr.base_color_texture() {
                if texture.is_none() {
                    let data = images
                        .get(info.texture().source().index())
                        .ok_or_else(|| file_error(path, "a texture's image is missing"))?;
                    texture = Some(gltf_image(path, data)?);
                    colour = factor;
                }
            }
            let base = out.vertices.len() as u32;
            for (k, p) in positions.iter().enumerate() {
                let p = world.transform_point3(Vec3::from_array(*p));
                let n = normals.get(k).map_or(Vec3::ZERO, |n| {
                    normal_matrix.transform_vector3(Vec3::from_array(*n))
                });
                out.vertices.push(GpuVertex {
                    position: p.to_array(),
                    normal: n.normalize_or_zero().to_array(),
                    uv: uvs.get(k).copied().unwrap_or([0.0; 2]),
                    color: colour
                        .map(|c| (linear_to_srgb(c.clamp(0.0, 1.0)) * 255.0).round() as u8),
                    materials: [0; 8],
                });
            }
            out.indices.extend(indices.iter().map(|&i| base + i));
            if normals.is_empty() {
                face_normals(&mut out, base as usize);
            }
            if out.indices.len() / 3 > MAX_MODEL_TRIANGLES {
                return Err(file_error(
                    path,
                    format!("has more than {MAX_MODEL_TRIANGLES} triangles"),
                ));
            }
        }
    }
    check_finite(
        path,
        &out.vertices
            .iter()
            .flat_map(|v| v.position)
            .collect::<Vec<_>>(),
        "position",
    )?;
    Ok((out, texture))
}

/// A linear colour channel in [0, 1] as sRGB (the inverse of the shaders' `srgb_to_linear`).
#[must_use]
pub fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// Where a config's `file` (a model or texture) lies: relative to the config's folder, or to
/// the working folder where the world came from no file.
#[must_use]
pub fn resolve(config_dir: Option<&Path>, file: &str) -> PathBuf {
    config_dir.map_or_else(|| Path::new(file).to_path_buf(), |d| d.join(file))
}

fn gltf_image(path: &Path, data: &gltf::image::Data) -> Result<image::RgbaImage, ModelError> {
    use gltf::image::Format;
    let (w, h) = (data.width, data.height);
    if w > MAX_TEXTURE_SIDE || h > MAX_TEXTURE_SIDE {
        return Err(file_error(
            path,
            format!("its texture is {w}x{h}, larger than {MAX_TEXTURE_SIDE} a side"),
        ));
    }
    let px = data.pixels.as_slice();
    let rgba: Vec<u8> = match data.format {
        Format::R8G8B8A8 => px.to_vec(),
        Format::R8G8B8 => px
            .chunks_exact(3)
            .flat_map(|c| [c[0], c[1], c[2], 255])
            .collect(),
        Format::R8 => px.iter().flat_map(|&c| [c, c, c, 255]).collect(),
        Format::R8G8 => px
            .chunks_exact(2)
            .flat_map(|c| [c[0], c[0], c[0], c[1]])
            .collect(),
        other => {
            return Err(file_error(
                path,
                format!("its texture format {other:?} is not supported"),
            ))
        }
    };
    image::RgbaImage::from_raw(w, h, rgba)
        .ok_or_else(|| file_error(path, "its texture is truncated"))
}

/// Loads a texture (PNG or JPEG), refusing images over [`MAX_TEXTURE_SIDE`] a side before
/// decoding them.
///
/// # Errors
/// A message naming the file.
pub fn load_texture(path: &Path) -> Result<image::RgbaImage, ModelError> {
    let reader = image::ImageReader::open(path)
        .and_then(image::ImageReader::with_guessed_format)
        .map_err(|e| file_error(path, format!("cannot be opened: {e}")))?;
    let mut reader = reader;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_TEXTURE_SIDE);
    limits.max_image_height = Some(MAX_TEXTURE_SIDE);
    reader.limits(limits);
    let img = reader.decode().map_err(|e| match e {
        image::ImageError::Limits(_) => file_error(
            path,
            format!("is larger than {MAX_TEXTURE_SIDE} pixels a side"),
        ),
        e => file_error(path, format!("is not a readable image: {e}")),
    })?;
    Ok(img.to_rgba8())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_default_has_three_levels_of_detail_within_the_triangle_budget() {
        for kind in Kind::ALL {
            let m = kind.model();
            assert_eq!(m.lods.len(), 3, "{kind:?}");
            let tris: Vec<usize> = m.lods.iter().map(ModelMesh::triangles).collect();
            assert!(tris[0] <= TRIANGLE_BUDGET[0], "{kind:?} {tris:?}");
            assert!(tris[1] <= TRIANGLE_BUDGET[1], "{kind:?} {tris:?}");
            assert!(tris[2] <= TRIANGLE_BUDGET[2], "{kind:?} {tris:?}");
            assert!(
                tris[0] >= tris[1] && tris[1] >= tris[2] && tris[2] > 0,
                "{kind:?} {tris:?}"
            );
            assert!(m.height > 0.2 && m.height < 20.0, "{kind:?} {}", m.height);
        }
    }

    #[test]
    fn species_names_pick_their_kind() {
        assert_eq!(Kind::for_species("pine"), Kind::Pine);
        assert_eq!(Kind::for_species("Old Oak"), Kind::Broadleaf);
        assert_eq!(Kind::for_species("boulder"), Kind::Rock);
        assert_eq!(Kind::for_species("basalt"), Kind::Basalt);
        assert_eq!(Kind::for_species("grass"), Kind::Grass);
        assert_eq!(Kind::for_species("cactus"), Kind::Cactus);
        assert_eq!(Kind::for_species("something"), Kind::Bush);
    }
}
