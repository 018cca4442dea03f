//! Instanced vegetation: each species' model levels of detail on the GPU, and the per-frame
//! gather that culls chunks (frustum and distance), picks each chunk's level of detail,
//! thins by density and packs every visible instance into one buffer, so that a frame draws
//! once per species and level of detail, however many instances and chunks there are.

use std::ops::Range;

use bytemuck::{Pod, Zeroable};
use glam::{DVec3, Vec3};
use wgpu::util::DeviceExt;

use super::textures;
use crate::camera::Frustum;
use crate::vegetation::{ChunkPlants, SpeciesDraw, VegetationSettings};

/// One instance as `vs_plant` reads it: position relative to the render origin and yaw;
/// scale, fade start and end distances, and the thinning draw.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(super) struct GpuPlant {
    position_yaw: [f32; 4],
    params: [f32; 4],
}

impl GpuPlant {
    pub(super) const LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<GpuPlant>() as u64,
        step_mode: wgpu::VertexStepMode::Instance,
        attributes: &wgpu::vertex_attr_array![6 => Float32x4, 7 => Float32x4],
    };
}

/// One level of detail of one model.
#[derive(Debug)]
struct GpuLod {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

/// One species' model on the GPU.
#[derive(Debug)]
pub(super) struct GpuModel {
    draw: SpeciesDraw,
    lods: Vec<GpuLod>,
    texture: wgpu::BindGroup,
}

/// The instances of one draw.
#[derive(Debug, Clone)]
pub(super) struct Batch {
    species: usize,
    lod: usize,
    instances: Range<u32>,
}

/// What one frame's gather found.
#[derive(Debug, Default)]
pub(super) struct Gathered {
    pub plants: Vec<GpuPlant>,
    pub batches: Vec<Batch>,
}

impl Gathered {
    /// Appends `other`'s instances and batches (one buffer for all of a frame's draws); the
    /// range of `self.batches` they now are.
    pub fn append(&mut self, other: Gathered) -> Range<usize> {
        let shift = self.plants.len() as u32;
        let first = self.batches.len();
        self.plants.extend(other.plants);
        self.batches
            .extend(other.batches.into_iter().map(|b| Batch {
                instances: b.instances.start + shift..b.instances.end + shift,
                ..b
            }));
        first..self.batches.len()
    }
}

/// Uploads the models of `draws`, each with its texture (white where it has none).
pub(super) fn upload_models(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    layout: &wgpu::BindGroupLayout,
    sampler: &wgpu::Sampler,
    draws: &[SpeciesDraw],
) -> Vec<GpuModel> {
    let white = image::RgbaImage::from_pixel(1, 1, image::Rgba([255; 4]));
    draws
        .iter()
        .map(|d| {
            let lods = d
                .model
                .lods
                .iter()
                .map(|m| GpuLod {
                    vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some("plant vertices"),
                        contents: bytemuck::cast_slice(&m.vertices),
                        usage: wgpu::BufferUsages::VERTEX,
                    }),
                    indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some("plant indices"),
                        contents: bytemuck::cast_slice(&m.indices),
                        usage: wgpu::BufferUsages::INDEX,
                    }),
                    index_count: m.indices.len() as u32,
                })
                .collect();
            let image = d.model.texture.as_ref().unwrap_or(&white);
            let view = textures::upload_array(device, queue, &d.name, std::slice::from_ref(image));
            GpuModel {
                draw: d.clone(),
                lods,
                texture: textures::group(device, layout, &view, sampler),
            }
        })
        .collect()
}

/// Distance from `p` to the box `[lo, hi]`.
fn box_distance(p: Vec3, lo: Vec3, hi: Vec3) -> f32 {
    (lo - p).max(p - hi).max(Vec3::ZERO).length()
}

/// The visible instances of `chunks` for a camera at `eye` (relative to `origin`, the render
/// origin), grouped into one batch per species and level of detail; for shadow `casters`,
/// without grass (its shadows are a texel or two and its blades the most instances).
pub(super) fn gather(
    models: &[GpuModel],
    chunks: &[&ChunkPlants],
    (settings, casters): (&VegetationSettings, bool),
    origin: DVec3,
    eye: Vec3,
    frustum: &Frustum,
) -> Gathered {
    let mut out = Gathered::default();
    if !settings.enabled || settings.density <= 0.0 {
        return out;
    }
    for (s, model) in models.iter().enumerate() {
        if casters && model.draw.grass {
            continue;
        }
        let far = model.draw.max_distance(settings);
        let near = far * 0.8;
        let reach = model.draw.model.height * 2.5;
        let mut buckets: Vec<Vec<GpuPlant>> = vec![Vec::new(); model.lods.len()];
        for chunk in chunks {
            let Some(list) = chunk.by_species.get(s).filter(|l| !l.is_empty()) else {
                continue;
            };
            let shift = (chunk.origin - origin).as_vec3();
            let lo = Vec3::from_array(chunk.bounds.0) + shift - Vec3::new(reach, 0.0, reach);
            let hi = Vec3::from_array(chunk.bounds.1) + shift + Vec3::splat(reach);
            let distance = box_distance(eye, lo, hi);
            if distance > far || !frustum.intersects(lo, hi) {
                continue;
            }
            let bucket = &mut buckets[model.draw.lod_at(distance)];
            for p in list {
                if p.scale_keep[1] >= settings.density {
                    continue;
                }
                let [x, y, z, yaw] = p.position_yaw;
                bucket.push(GpuPlant {
                    position_yaw: [x + shift.x, y + shift.y, z + shift.z, yaw],
                    params: [p.scale_keep[0], near, far, p.scale_keep[1]],
                });
            }
        }
        for (lod, bucket) in buckets.into_iter().enumerate() {
            if bucket.is_empty() {
                continue;
            }
            let start = out.plants.len() as u32;
            out.plants.extend(bucket);
            out.batches.push(Batch {
                species: s,
                lod,
                instances: start..out.plants.len() as u32,
            });
        }
    }
    out
}

/// Records the draws of `batches` (their instances already in `instances`) into `pass`;
/// returns draw calls, instances and triangles.
pub(super) fn draw(
    pass: &mut wgpu::RenderPass<'_>,
    models: &[GpuModel],
    batches: &[Batch],
    instances: &wgpu::Buffer,
) -> (u32, u64, u64) {
    let (mut calls, mut count, mut triangles) = (0, 0, 0);
    for b in batches {
        let model = &models[b.species];
        let lod = &model.lods[b.lod];
        pass.set_bind_group(2, &model.texture, &[]);
        pass.set_vertex_buffer(0, lod.vertices.slice(..));
        pass.set_vertex_buffer(1, instances.slice(..));
        pass.set_index_buffer(lod.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..lod.index_count, 0, b.instances.clone());
        let n = u64::from(b.instances.end - b.instances.start);
        calls += 1;
        count += n;
        triangles += n * u64::from(lod.index_count / 3);
    }
    (calls, count, triangles)
}
