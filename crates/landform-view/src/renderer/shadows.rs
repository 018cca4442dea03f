//! Cascaded sun shadows: the view split into [`CASCADES`] slices by distance, each slice's
//! bounding sphere seen from the sun by an orthographic camera whose depth map the terrain and
//! plants are drawn into, and which the lit passes sample with a filtered comparison.
//!
//! Stability: a slice's sphere depends only on the split distances, the field of view and the
//! aspect, so its radius (and the shadow map's texel size in metres) never changes as the
//! camera turns; and its centre is snapped, in the light's plane and in world coordinates
//! (f64), to whole texels, so that as the camera moves the map slides by whole texels and a
//! shadow's edge stays put instead of shimmering.

use glam::{DVec3, Mat4, Vec3};

use super::pipelines::DEPTH_FORMAT;

/// Slices of the view, each with its own depth map.
pub const CASCADES: usize = 4;

/// Side of each cascade's depth map on a GPU, texels.
pub const MAP_SIZE: u32 = 2048;

/// Side of each cascade's depth map on a CPU rasteriser (lavapipe), where clearing and
/// filling four 2048-texel maps costs as much as the frame itself.
pub const CPU_MAP_SIZE: u32 = 1024;

/// How far beyond a slice's sphere, towards the sun, a caster may stand and still shade it
/// (mountains between the sun and the view), metres.
const CASTER_REACH: f64 = 6000.0;

/// How far each slice reaches: the practical split scheme's mix of logarithmic (detail near
/// the eye) and uniform (no slice too deep far away) splits.
const SPLIT_LAMBDA: f32 = 0.8;

/// The nearest distance the view draws, metres (the camera's near plane).
const NEAR: f32 = 0.5;

/// One cascade: its light view-projection (relative to the render origin), the view depth
/// where it ends, and the size of its texels in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cascade {
    /// Light view-projection of the slice, relative to the render origin.
    pub view_proj: Mat4,
    /// View depth (along the camera's forward) where the slice ends, metres.
    pub end: f32,
    /// Side of one texel of its map, metres.
    pub texel: f32,
}

/// The view depths where each slice ends, over `distance` metres.
#[must_use]
pub fn splits(distance: f32) -> [f32; CASCADES] {
    let far = distance.max(NEAR * 2.0);
    std::array::from_fn(|i| {
        let t = (i + 1) as f32 / CASCADES as f32;
        let log = NEAR * (far / NEAR).powf(t);
        let uniform = NEAR + (far - NEAR) * t;
        SPLIT_LAMBDA * log + (1.0 - SPLIT_LAMBDA) * uniform
    })
}

/// The light's basis for a sun towards `sun`: right and up across the map, and the direction
/// the light travels (away from the sun).
fn light_basis(sun: DVec3) -> (DVec3, DVec3, DVec3) {
    let forward = -sun.normalize();
    let hint = if forward.y.abs() > 0.99 {
        DVec3::Z
    } else {
        DVec3::Y
    };
    let right = forward.cross(hint).normalize();
    let up = right.cross(forward);
    (right, up, forward)
}

/// The cascades for a camera at world `eye` looking along `forward` with vertical field of
/// view `fov_y` and `aspect`, shadows out to `distance` metres from a sun towards `sun`, on
/// maps of `size` texels a side; the matrices are relative to the render origin `origin`.
#[must_use]
pub fn cascades(
    (eye, forward): (DVec3, Vec3),
    (fov_y, aspect): (f32, f32),
    origin: DVec3,
    (sun, distance): (Vec3, f32),
    size: u32,
) -> [Cascade; CASCADES] {
    let ends = splits(distance);
    let (right, up, light) = light_basis(sun.as_dvec3());
    let tan_y = f64::from((fov_y * 0.5).tan());
    let tan_x = tan_y * f64::from(aspect);
    // The half-diagonal of the view's cross-section per metre of depth.
    let spread2 = tan_x * tan_x + tan_y * tan_y;
    std::array::from_fn(|i| {
        let near = f64::from(if i == 0 { NEAR } else { ends[i - 1] });
        let far = f64::from(ends[i]);
        // The smallest sphere centred on the view axis holding the slice's eight corners:
        // its centre at depth c, equally far from the near and far corner rings (clamped to
        // the far face where the far ring alone decides).
        let c =
            ((far * far - near * near) * (1.0 + spread2) / (2.0 * (far - near))).clamp(near, far);
        let radius = ((far - c).powi(2) + far * far * spread2).sqrt();
        // A little margin, and a radius in whole centimetres so that float noise in the
        // trigonometry cannot change the texel size between frames.
        let radius = (radius * 1.02 * 100.0).ceil() / 100.0;
        let texel = 2.0 * radius / f64::from(size);
        let centre = eye + forward.as_dvec3() * c;
        // Snap the centre across the light to whole texels, in world coordinates.
        let (u, v) = (centre.dot(right), centre.dot(up));
        let snapped = centre
            + right * ((u / texel).round() * texel - u)
            + up * ((v / texel).round() * texel - v);
        let back = radius + CASTER_REACH;
        let from = (snapped - light * back - origin).as_vec3();
        let view = Mat4::look_to_rh(from, light.as_vec3(), up.as_vec3());
        let r = radius as f32;
        let proj = Mat4::orthographic_rh(-r, r, -r, r, 0.0, (back + radius) as f32);
        Cascade {
            view_proj: proj * view,
            end: ends[i],
            texel: texel as f32,
        }
    })
}

/// The per-cascade uniform the caster passes read with a dynamic offset.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct CasterUniform {
    view_proj: [[f32; 4]; 4],
}

/// The depth maps, their views and the caster passes' bind group.
#[derive(Debug)]
pub(super) struct ShadowMap {
    /// All cascades as one array, for the lit passes.
    pub array_view: wgpu::TextureView,
    /// One view a cascade, for the caster passes.
    pub layer_views: Vec<wgpu::TextureView>,
    /// The comparison sampler (linear: each tap filters 2x2 texels).
    pub sampler: wgpu::Sampler,
    /// The casters' group 0: the globals and the cascade's matrix by dynamic offset.
    pub caster_layout: wgpu::BindGroupLayout,
    pub caster_group: wgpu::BindGroup,
    cascade_buffer: wgpu::Buffer,
    /// Bytes between cascades in `cascade_buffer`.
    pub stride: u32,
    /// Side of each map, texels.
    pub size: u32,
}

impl ShadowMap {
    pub fn new(device: &wgpu::Device, globals: &wgpu::Buffer, size: u32) -> Self {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("shadow maps"),
            size: wgpu::Extent3d {
                width: size,
                height: size,
                depth_or_array_layers: CASCADES as u32,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let array_view = texture.create_view(&wgpu::TextureViewDescriptor {
            label: Some("shadow maps"),
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        let layer_views = (0..CASCADES as u32)
            .map(|layer| {
                texture.create_view(&wgpu::TextureViewDescriptor {
                    label: Some("shadow cascade"),
                    dimension: Some(wgpu::TextureViewDimension::D2),
                    base_array_layer: layer,
                    array_layer_count: Some(1),
                    ..Default::default()
                })
            })
            .collect();
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow comparison"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        let stride = device
            .limits()
            .min_uniform_buffer_offset_alignment
            .max(std::mem::size_of::<CasterUniform>() as u32);
        let cascade_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadow cascades"),
            size: u64::from(stride) * CASCADES as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let uniform = |binding, dynamic| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: dynamic,
                min_binding_size: None,
            },
            count: None,
        };
        let caster_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow casters"),
            entries: &[uniform(0, false), uniform(3, true)],
        });
        let caster_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadow casters"),
            layout: &caster_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: globals.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &cascade_buffer,
                        offset: 0,
                        size: wgpu::BufferSize::new(std::mem::size_of::<CasterUniform>() as u64),
                    }),
                },
            ],
        });
        Self {
            array_view,
            layer_views,
            sampler,
            caster_layout,
            caster_group,
            cascade_buffer,
            stride,
            size,
        }
    }

    /// Writes the cascades' matrices for this frame's caster passes.
    pub fn write(&self, queue: &wgpu::Queue, cascades: &[Cascade; CASCADES]) {
        for (i, c) in cascades.iter().enumerate() {
            let u = CasterUniform {
                view_proj: c.view_proj.to_cols_array_2d(),
            };
            queue.write_buffer(
                &self.cascade_buffer,
                u64::from(self.stride) * i as u64,
                bytemuck::bytes_of(&u),
            );
        }
    }
}

/// A depth-only caster pipeline: `vs` (and `fs`, which may discard, for cut-out leaves) over
/// `buffers`, with a slope-scaled depth bias against acne on the lit surfaces.
pub(super) fn caster_pipeline(
    device: &wgpu::Device,
    (label, layout, shader): (&str, &wgpu::PipelineLayout, &wgpu::ShaderModule),
    (vs, fs): (&str, Option<&str>),
    buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some(vs),
            compilation_options: Default::default(),
            buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: wgpu::DepthBiasState {
                constant: 0,
                slope_scale: 1.5,
                clamp: 0.0,
            },
        }),
        multisample: Default::default(),
        fragment: fs.map(|fs| wgpu::FragmentState {
            module: shader,
            entry_point: Some(fs),
            compilation_options: Default::default(),
            targets: &[],
        }),
        multiview_mask: None,
        cache: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(eye: DVec3, yaw: f32) -> [Cascade; CASCADES] {
        let forward = Vec3::new(yaw.sin(), -0.2, -yaw.cos()).normalize();
        let origin = (eye / 1000.0).round() * 1000.0;
        let sun = Vec3::new(0.5, 0.4, -0.3).normalize();
        cascades(
            (eye, forward),
            (1.0, 16.0 / 9.0),
            origin,
            (sun, 4000.0),
            MAP_SIZE,
        )
    }

    #[test]
    fn splits_grow_to_the_shadow_distance() {
        let s = splits(4000.0);
        assert!(s.windows(2).all(|w| w[0] < w[1]), "{s:?}");
        assert!((s[CASCADES - 1] - 4000.0).abs() < 1e-2);
        assert!(
            s[0] < 400.0,
            "the first slice keeps detail near the eye: {s:?}"
        );
    }

    /// Every point of a slice projects inside its map, in depth range.
    #[test]
    fn each_slice_lies_inside_its_map() {
        let eye = DVec3::new(1234.5, 300.0, -5678.9);
        let yaw = 0.7f32;
        let forward = Vec3::new(yaw.sin(), -0.2, -yaw.cos()).normalize();
        let origin = (eye / 1000.0).round() * 1000.0;
        let cs = frame(eye, yaw);
        let view = Mat4::look_to_rh((eye - origin).as_vec3(), forward, Vec3::Y);
        let inverse = (Mat4::perspective_rh(1.0, 16.0 / 9.0, NEAR, 4000.0) * view).inverse();
        let ends = splits(4000.0);
        for (i, c) in cs.iter().enumerate() {
            let near = if i == 0 { NEAR } else { ends[i - 1] };
            for corner in 0..8 {
                let x = if corner & 1 == 0 { -1.0 } else { 1.0 };
                let y = if corner & 2 == 0 { -1.0 } else { 1.0 };
                let depth = if corner & 4 == 0 { near } else { c.end };
                // The corner at view depth `depth` along the ray through (x, y).
                let far_point = inverse.project_point3(Vec3::new(x, y, 1.0));
                let eye_rel = (eye - origin).as_vec3();
                let ray = far_point - eye_rel;
                let p = eye_rel + ray * (depth / ray.dot(forward));
                let q = c.view_proj.project_point3(p);
                assert!(
                    q.x.abs() <= 1.0 && q.y.abs() <= 1.0 && (0.0..=1.0).contains(&q.z),
                    "cascade {i} corner {corner}: {q}"
                );
            }
        }
    }

    /// Turning the camera keeps every texel's size; moving it a little moves each map by
    /// whole texels, so a world point keeps its place inside its texel.
    #[test]
    fn cascades_are_stable_as_the_camera_moves_and_turns() {
        let a = frame(DVec3::new(100.0, 200.0, 300.0), 0.3);
        let b = frame(DVec3::new(100.0, 200.0, 300.0), 2.1);
        for (ca, cb) in a.iter().zip(&b) {
            assert_eq!(ca.texel, cb.texel);
        }
        let c = frame(DVec3::new(100.07, 200.0, 300.05), 0.3);
        let origin = DVec3::new(0.0, 0.0, 0.0);
        for (i, (ca, cc)) in a.iter().zip(&c).enumerate() {
            let p = (DVec3::new(140.0, 180.0, 260.0) - origin).as_vec3();
            let texels = |m: &Mat4| {
                let q = m.project_point3(p);
                (q.truncate() * 0.5 * MAP_SIZE as f32).to_array()
            };
            let (ta, tc) = (texels(&ca.view_proj), texels(&cc.view_proj));
            for k in 0..2 {
                let shift = tc[k] - ta[k];
                assert!(
                    (shift - shift.round()).abs() < 0.02,
                    "cascade {i}: moved by {shift} texels, not a whole number"
                );
            }
        }
    }
}
