//! Geometry in the layout the shaders read, made on any thread (the chunk workers, the model
//! loaders) and uploaded by the renderer.

use bytemuck::{Pod, Zeroable};
use glam::{DVec3, Vec3};
use landform::mesh::{Mesh, Vertex};

/// One vertex as `terrain.wgsl` reads it (locations 0 to 5), separate from the domain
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
    /// sRGB colour; alpha: the share of the sky the vertex sees (terrain's ambient
    /// occlusion, 255 for plants and models).
    pub color: [u8; 4],
    /// Weights (0 to 255) of the eight ground layers of the `textured` mode.
    pub materials: [u8; 8],
}

impl From<&Vertex> for GpuVertex {
    fn from(v: &Vertex) -> Self {
        Self {
            position: v.position,
            normal: v.normal,
            uv: v.uv,
            color: v.color,
            materials: [0; 8],
        }
    }
}

impl GpuVertex {
    /// The vertex buffer layout of [`GpuVertex`].
    pub const LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<GpuVertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![
            0 => Float32x3, 1 => Float32x3, 2 => Float32x2, 3 => Unorm8x4,
            4 => Unorm8x4, 5 => Unorm8x4
        ],
    };
}

/// A mesh prepared for upload on any thread: vertices in the GPU layout, indices, its origin
/// and bounds. Uploading it is then only buffer creation.
#[derive(Debug, Clone, Default)]
pub struct Geometry {
    /// Vertices, metres from `origin`.
    pub vertices: Vec<GpuVertex>,
    /// Triangle list.
    pub indices: Vec<u32>,
    /// World position of the vertices' origin.
    pub origin: DVec3,
    /// Bounds relative to `origin`.
    pub bounds: (Vec3, Vec3),
}

impl From<&Mesh> for Geometry {
    fn from(mesh: &Mesh) -> Self {
        let (lo, hi) = mesh.bounds();
        Self {
            vertices: mesh.vertices().iter().map(GpuVertex::from).collect(),
            indices: mesh.indices().to_vec(),
            origin: DVec3::from_array(mesh.origin()),
            bounds: (Vec3::from_array(lo), Vec3::from_array(hi)),
        }
    }
}
