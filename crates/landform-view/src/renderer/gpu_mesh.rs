//! Chunk meshes on the GPU: the vertex layout the terrain shader reads, and the upload.

use bytemuck::{Pod, Zeroable};
use glam::{DVec3, Vec3};
use landform::mesh::{Mesh, Vertex};
use wgpu::util::DeviceExt;

/// One vertex as `terrain.wgsl` reads it (locations 0 to 3), separate from the domain
/// [`Vertex`] so that the mesh type never has to match a GPU layout.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct GpuVertex {
    /// Metres from the mesh origin.
    pub position: [f32; 3],
    /// Unit normal.
    pub normal: [f32; 3],
    /// Texture coordinate.
    pub uv: [f32; 2],
    /// sRGB colour and alpha.
    pub color: [u8; 4],
}

impl From<&Vertex> for GpuVertex {
    fn from(v: &Vertex) -> Self {
        Self {
            position: v.position,
            normal: v.normal,
            uv: v.uv,
            color: v.color,
        }
    }
}

impl GpuVertex {
    /// The vertex buffer layout of [`GpuVertex`].
    pub const LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<GpuVertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![
            0 => Float32x3, 1 => Float32x3, 2 => Float32x2, 3 => Unorm8x4
        ],
    };
}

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
    /// Uploads `mesh`, with its own offset uniform bound through `chunk_layout`.
    pub(super) fn upload(
        device: &wgpu::Device,
        chunk_layout: &wgpu::BindGroupLayout,
        mesh: &Mesh,
    ) -> Self {
        let gpu_vertices: Vec<GpuVertex> = mesh.vertices().iter().map(GpuVertex::from).collect();
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("chunk vertices"),
            contents: bytemuck::cast_slice(&gpu_vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("chunk indices"),
            contents: bytemuck::cast_slice(mesh.indices()),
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
        let (lo, hi) = mesh.bounds();
        Self {
            vertices,
            indices,
            index_count: mesh.indices().len() as u32,
            origin: DVec3::from_array(mesh.origin()),
            offset,
            bind_group,
            bounds: (Vec3::from_array(lo), Vec3::from_array(hi)),
        }
    }

    /// Triangles in the mesh.
    #[must_use]
    pub fn triangles(&self) -> u32 {
        self.index_count / 3
    }
}
