//! Chunk meshes on the GPU: the upload of prepared [`Geometry`].

use glam::{DVec3, Vec3};
use wgpu::util::DeviceExt;

use crate::geometry::Geometry;

/// A chunk mesh on the GPU.
#[derive(Debug)]
pub struct GpuMesh {
    pub(super) vertices: wgpu::Buffer,
    pub(super) indices: wgpu::Buffer,
    pub(super) index_count: u32,
    pub(super) origin: DVec3,
    pub(super) offset: wgpu::Buffer,
    pub(super) bind_group: wgpu::BindGroup,
    /// Bounds relative to `origin`.
    pub(super) bounds: (Vec3, Vec3),
}

impl GpuMesh {
    /// Uploads `geometry`, with its own offset uniform bound through `chunk_layout`.
    pub(super) fn upload(
        device: &wgpu::Device,
        chunk_layout: &wgpu::BindGroupLayout,
        geometry: &Geometry,
    ) -> Self {
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("chunk vertices"),
            contents: bytemuck::cast_slice(&geometry.vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("chunk indices"),
            contents: bytemuck::cast_slice(&geometry.indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        let offset = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("chunk offset"),
            size: 16,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("chunk"),
            layout: chunk_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: offset.as_entire_binding(),
            }],
        });
        Self {
            vertices,
            indices,
            index_count: geometry.indices.len() as u32,
            origin: geometry.origin,
            offset,
            bind_group,
            bounds: geometry.bounds,
        }
    }

    /// Triangles in the mesh.
    #[must_use]
    pub fn triangles(&self) -> u32 {
        self.index_count / 3
    }
}
