//! The renderer: one wgpu device, a sky pass, terrain chunks lit by Blinn-Phong with fog, and a
//! water plane. It draws into any colour target: a window's surface or an offscreen texture for
//! screenshots, so the tests check the very pipeline the window shows.

use bytemuck::{Pod, Zeroable};
use glam::{DVec3, Mat4, Vec3};
use landform::mesh::{Mesh, Vertex};
use wgpu::util::DeviceExt;

use crate::camera::{Camera, Frustum};

/// The colour format of offscreen frames (sRGB, so lighting happens in linear light).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// What a frame looks like, beyond the geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Look {
    /// Fog density per metre (exponential fog: `1 - exp(-d * density)`).
    pub fog_density: f32,
    /// Sun azimuth in degrees (0 = north, 90 = east) and elevation above the horizon.
    pub sun_azimuth: f32,
    /// Sun elevation in degrees.
    pub sun_elevation: f32,
    /// Flat shading (a normal per face).
    pub flat: bool,
    /// Water level in metres; below it the water plane shows.
    pub water_level: f64,
    /// Sky colour overhead (linear RGB).
    pub zenith: [f32; 3],
    /// Sky colour at the horizon, also the fog colour (linear RGB).
    pub horizon: [f32; 3],
    /// Ambient light strength.
    pub ambient: f32,
    /// Far clipping distance in metres.
    pub far: f32,
}

impl Default for Look {
    fn default() -> Self {
        Self {
            fog_density: 0.00035,
            sun_azimuth: 135.0,
            sun_elevation: 35.0,
            flat: false,
            water_level: 6.0,
            zenith: [0.12, 0.30, 0.75],
            horizon: [0.62, 0.72, 0.85],
            ambient: 0.35,
            far: 20_000.0,
        }
    }
}

impl Look {
    /// Unit vector towards the sun.
    #[must_use]
    pub fn sun_direction(&self) -> Vec3 {
        let (az, el) = (
            self.sun_azimuth.to_radians(),
            self.sun_elevation.to_radians(),
        );
        Vec3::new(az.sin() * el.cos(), el.sin(), -az.cos() * el.cos()).normalize()
    }
}

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    inv_view_proj: [[f32; 4]; 4],
    camera: [f32; 4],
    sun: [f32; 4],
    zenith: [f32; 4],
    horizon: [f32; 4],
    params: [f32; 4],
}

/// A chunk mesh on the GPU.
#[derive(Debug)]
pub struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    origin: DVec3,
    offset: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    /// Bounds relative to `origin`.
    bounds: (Vec3, Vec3),
}

impl GpuMesh {
    /// Triangles in the mesh.
    #[must_use]
    pub fn triangles(&self) -> u32 {
        self.index_count / 3
    }
}

/// Counts of the last frame.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FrameStats {
    /// Meshes drawn after frustum culling.
    pub draw_calls: u32,
    /// Triangles drawn.
    pub triangles: u64,
    /// Meshes culled.
    pub culled: u32,
}

/// The device, pipelines and shared buffers.
#[derive(Debug)]
pub struct Renderer {
    adapter: wgpu::Adapter,
    format: wgpu::TextureFormat,
    device: wgpu::Device,
    queue: wgpu::Queue,
    globals: wgpu::Buffer,
    globals_group: wgpu::BindGroup,
    chunk_layout: wgpu::BindGroupLayout,
    sky: wgpu::RenderPipeline,
    terrain: wgpu::RenderPipeline,
    water: wgpu::RenderPipeline,
    /// The cubemap sky, when a skybox is loaded.
    skybox: Option<(wgpu::RenderPipeline, wgpu::BindGroup)>,
    globals_layout: wgpu::BindGroupLayout,
    adapter_info: wgpu::AdapterInfo,
}

/// The six faces of a skybox, in wgpu's cube order: +X, -X, +Y, -Y, +Z, -Z.
pub const SKYBOX_FACES: [&str; 6] = ["px", "nx", "py", "ny", "pz", "nz"];
/// The same faces under the names many published skyboxes use.
const SKYBOX_ALIASES: [&str; 6] = ["right", "left", "top", "bottom", "front", "back"];

/// Why no renderer could be made.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    /// No adapter at all (no GPU and no software Vulkan or GL).
    #[error("no graphics adapter found ({0}); on Linux without a GPU install Mesa's lavapipe (Debian: mesa-vulkan-drivers)")]
    NoAdapter(String),
    /// The adapter refused a device.
    #[error("the graphics device could not be opened: {0}")]
    Device(String),
    /// Reading a frame back failed.
    #[error("reading the frame back failed: {0}")]
    Readback(String),
}

/// A wgpu instance for the backends `WGPU_BACKEND` names (all by default).
#[must_use]
pub fn instance() -> wgpu::Instance {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::all());
    wgpu::Instance::new(desc)
}

impl Renderer {
    /// A renderer on the best adapter `instance` offers (a software one where there is no GPU),
    /// able to present to `surface` if given.
    ///
    /// # Errors
    /// If there is no adapter or it gives no device.
    pub fn new(
        instance: &wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Self, GpuError> {
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: surface,
            apply_limit_buckets: false,
        }))
        .or_else(|_| {
            pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::LowPower,
                force_fallback_adapter: true,
                compatible_surface: surface,
                apply_limit_buckets: false,
            }))
        })
        .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
        let adapter_info = adapter.get_info();
        // Draw in the surface's preferred sRGB format when presenting, else in COLOR_FORMAT.
        let format = surface.map_or(COLOR_FORMAT, |s| {
            let formats = s.get_capabilities(&adapter).formats;
            formats
                .iter()
                .copied()
                .find(wgpu::TextureFormat::is_srgb)
                .or_else(|| formats.first().copied())
                .unwrap_or(COLOR_FORMAT)
        });
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("landform-view"),
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|e| GpuError::Device(e.to_string()))?;
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("terrain.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("terrain.wgsl").into()),
        });
        let uniform_entry = |visibility| wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let globals_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[uniform_entry(wgpu::ShaderStages::VERTEX_FRAGMENT)],
        });
        let chunk_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("chunk"),
            entries: &[uniform_entry(wgpu::ShaderStages::VERTEX)],
        });
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let globals_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &globals_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let layout_of = |groups: &[Option<&wgpu::BindGroupLayout>]| {
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: None,
                bind_group_layouts: groups,
                immediate_size: 0,
            })
        };
        let sky_layout = layout_of(&[Some(&globals_layout)]);
        let terrain_layout = layout_of(&[Some(&globals_layout), Some(&chunk_layout)]);
        let vertex_layout = wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![
                0 => Float32x3, 1 => Float32x3, 2 => Float32x2, 3 => Unorm8x4
            ],
        };
        let pipeline = |label: &str,
                        layout: &wgpu::PipelineLayout,
                        vs: &str,
                        fs: &str,
                        buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
                        depth_write: bool,
                        depth_compare: wgpu::CompareFunction,
                        blend: Option<wgpu::BlendState>| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some(vs),
                    compilation_options: Default::default(),
                    buffers,
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    front_face: wgpu::FrontFace::Ccw,
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(depth_write),
                    depth_compare: Some(depth_compare),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some(fs),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let sky = pipeline(
            "sky",
            &sky_layout,
            "vs_sky",
            "fs_sky",
            &[],
            false,
            wgpu::CompareFunction::Always,
            None,
        );
        let terrain = pipeline(
            "terrain",
            &terrain_layout,
            "vs_terrain",
            "fs_terrain",
            &[Some(vertex_layout)],
            true,
            wgpu::CompareFunction::Less,
            None,
        );
        let water = pipeline(
            "water",
            &sky_layout,
            "vs_water",
            "fs_water",
            &[],
            false,
            wgpu::CompareFunction::Less,
            Some(wgpu::BlendState::ALPHA_BLENDING),
        );
        Ok(Self {
            adapter,
            format,
            device,
            queue,
            globals,
            globals_group,
            chunk_layout,
            sky,
            terrain,
            water,
            skybox: None,
            globals_layout,
            adapter_info,
        })
    }

    /// Loads a six-image skybox from `dir`: `px nx py ny pz nz` or `right left top bottom front
    /// back`, each `.png` or `.jpg`, all square and the same size. It replaces the procedural sky.
    ///
    /// # Errors
    /// A message naming the face that is missing, unreadable or of the wrong size.
    pub fn load_skybox(&mut self, dir: &std::path::Path) -> Result<(), String> {
        let mut faces = Vec::with_capacity(6);
        for (name, alias) in SKYBOX_FACES.iter().zip(SKYBOX_ALIASES) {
            let path = ["png", "jpg", "jpeg"]
                .iter()
                .flat_map(|ext| {
                    [
                        dir.join(format!("{name}.{ext}")),
                        dir.join(format!("{alias}.{ext}")),
                    ]
                })
                .find(|p| p.is_file())
                .ok_or_else(|| {
                    format!(
                        "{}: no face `{name}` (or `{alias}`) as .png or .jpg",
                        dir.display()
                    )
                })?;
            let img = image::open(&path)
                .map_err(|e| format!("{}: {e}", path.display()))?
                .to_rgba8();
            faces.push((path, img));
        }
        let side = faces[0].1.width();
        if let Some((p, img)) = faces
            .iter()
            .find(|(_, i)| i.width() != side || i.height() != side)
        {
            return Err(format!(
                "{}: {}x{}, but every face must be {side}x{side}",
                p.display(),
                img.width(),
                img.height()
            ));
        }
        let size = wgpu::Extent3d {
            width: side,
            height: side,
            depth_or_array_layers: 6,
        };
        let texture = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("skybox"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8UnormSrgb,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        for (layer, (_, img)) in faces.iter().enumerate() {
            self.queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &texture,
                    mip_level: 0,
                    origin: wgpu::Origin3d {
                        x: 0,
                        y: 0,
                        z: layer as u32,
                    },
                    aspect: wgpu::TextureAspect::All,
                },
                img.as_raw(),
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(side * 4),
                    rows_per_image: Some(side),
                },
                wgpu::Extent3d {
                    width: side,
                    height: side,
                    depth_or_array_layers: 1,
                },
            );
        }
        let view = texture.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::Cube),
            ..Default::default()
        });
        let sampler = self.device.create_sampler(&wgpu::SamplerDescriptor {
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let layout = self
            .device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("skybox"),
                entries: &[
                    wgpu::BindGroupLayoutEntry {
                        binding: 0,
                        visibility: wgpu::ShaderStages::FRAGMENT,
                        ty: wgpu::BindingType::Texture {
                            sample_type: wgpu::TextureSampleType::Float { filterable: true },
                            view_dimension: wgpu::TextureViewDimension::Cube,
                            multisampled: false,
                        },
                        count: None,
                    },
                    wgpu::BindGroupLayoutEntry {
                        binding: 1,
                        visibility: wgpu::ShaderStages::FRAGMENT,
                        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                        count: None,
                    },
                ],
            });
        let group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("skybox"),
            layout: &layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&sampler),
                },
            ],
        });
        let shader = self
            .device
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("sky_cube.wgsl"),
                source: wgpu::ShaderSource::Wgsl(include_str!("sky_cube.wgsl").into()),
            });
        let pipeline_layout = self
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("skybox"),
                bind_group_layouts: &[Some(&self.globals_layout), Some(&layout)],
                immediate_size: 0,
            });
        let pipeline = self
            .device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("skybox"),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some("vs_sky"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: Default::default(),
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(false),
                    depth_compare: Some(wgpu::CompareFunction::Always),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some("fs_sky"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: self.format,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            });
        self.skybox = Some((pipeline, group));
        Ok(())
    }

    /// The colour format frames are drawn in.
    #[must_use]
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// The surface configuration for a window of `width x height` pixels.
    #[must_use]
    pub fn surface_config(
        &self,
        surface: &wgpu::Surface<'_>,
        width: u32,
        height: u32,
    ) -> Option<wgpu::SurfaceConfiguration> {
        let mut config = surface.get_default_config(&self.adapter, width.max(1), height.max(1))?;
        config.format = self.format;
        config.present_mode = wgpu::PresentMode::AutoVsync;
        Some(config)
    }

    /// The adapter in use.
    #[must_use]
    pub fn adapter_info(&self) -> &wgpu::AdapterInfo {
        &self.adapter_info
    }

    /// The device.
    #[must_use]
    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// The queue.
    #[must_use]
    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// Uploads a mesh.
    #[must_use]
    pub fn upload(&self, mesh: &Mesh) -> GpuMesh {
        let bytes: Vec<u8> = mesh
            .vertices()
            .iter()
            .flat_map(|v| {
                let mut b = [0u8; 36];
                for (k, f) in v.position.iter().chain(&v.normal).chain(&v.uv).enumerate() {
                    b[k * 4..k * 4 + 4].copy_from_slice(&f.to_le_bytes());
                }
                b[32..36].copy_from_slice(&v.color);
                b
            })
            .collect();
        let vertices = self
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("chunk vertices"),
                contents: &bytes,
                usage: wgpu::BufferUsages::VERTEX,
            });
        let indices = self
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("chunk indices"),
                contents: bytemuck::cast_slice(mesh.indices()),
                usage: wgpu::BufferUsages::INDEX,
            });
        let offset = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("chunk offset"),
            size: 16,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("chunk"),
            layout: &self.chunk_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: offset.as_entire_binding(),
            }],
        });
        let (lo, hi) = mesh.bounds();
        GpuMesh {
            vertices,
            indices,
            index_count: mesh.indices().len() as u32,
            origin: DVec3::from_array(mesh.origin()),
            offset,
            bind_group,
            bounds: (Vec3::from_array(lo), Vec3::from_array(hi)),
        }
    }

    /// Draws one frame of `meshes` seen by `camera` into `target` (of `size`, in [`Self::format`]).
    pub fn render<'m>(
        &self,
        target: &wgpu::TextureView,
        size: (u32, u32),
        camera: &Camera,
        look: &Look,
        meshes: impl IntoIterator<Item = &'m GpuMesh>,
    ) -> FrameStats {
        // Render relative to the camera's position rounded to 1 km: f32 stays precise.
        let origin = (camera.position / 1000.0).round() * 1000.0;
        let aspect = size.0 as f32 / size.1.max(1) as f32;
        let view_proj = camera.view_proj(origin, aspect, look.far);
        let sun = look.sun_direction();
        let eye = (camera.position - origin).as_vec3();
        let globals = Globals {
            view_proj: view_proj.to_cols_array_2d(),
            inv_view_proj: view_proj.inverse().to_cols_array_2d(),
            camera: [eye.x, eye.y, eye.z, look.fog_density],
            sun: [sun.x, sun.y, sun.z, 0.25],
            zenith: [look.zenith[0], look.zenith[1], look.zenith[2], 1.0],
            horizon: [look.horizon[0], look.horizon[1], look.horizon[2], 1.0],
            params: [
                if look.flat { 1.0 } else { 0.0 },
                (look.water_level - origin.y) as f32,
                look.ambient,
                0.0,
            ],
        };
        self.queue
            .write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
        let frustum = Frustum::from_matrix(view_proj);
        let mut stats = FrameStats::default();
        let visible: Vec<&GpuMesh> = meshes
            .into_iter()
            .filter(|m| {
                let shift = (m.origin - origin).as_vec3();
                let inside = frustum.intersects(m.bounds.0 + shift, m.bounds.1 + shift);
                if inside {
                    self.queue.write_buffer(
                        &m.offset,
                        0,
                        bytemuck::bytes_of(&[shift.x, shift.y, shift.z, 0.0]),
                    );
                } else {
                    stats.culled += 1;
                }
                inside
            })
            .collect();
        let depth = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("depth"),
            size: wgpu::Extent3d {
                width: size.0,
                height: size.1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        });
        let depth_view = depth.create_view(&Default::default());
        let mut encoder = self.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("frame"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.globals_group, &[]);
            match &self.skybox {
                Some((pipeline, group)) => {
                    pass.set_pipeline(pipeline);
                    pass.set_bind_group(1, group, &[]);
                }
                None => pass.set_pipeline(&self.sky),
            }
            pass.draw(0..3, 0..1);
            pass.set_pipeline(&self.terrain);
            for m in &visible {
                pass.set_bind_group(1, &m.bind_group, &[]);
                pass.set_vertex_buffer(0, m.vertices.slice(..));
                pass.set_index_buffer(m.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..m.index_count, 0, 0..1);
                stats.draw_calls += 1;
                stats.triangles += u64::from(m.triangles());
            }
            pass.set_pipeline(&self.water);
            pass.draw(0..6, 0..1);
        }
        self.queue.submit([encoder.finish()]);
        stats
    }

    /// Renders offscreen and reads the picture back as tightly packed sRGB RGBA8.
    ///
    /// # Errors
    /// If mapping the readback buffer fails.
    pub fn render_to_image<'m>(
        &self,
        size: (u32, u32),
        camera: &Camera,
        look: &Look,
        meshes: impl IntoIterator<Item = &'m GpuMesh>,
    ) -> Result<(Vec<u8>, FrameStats), GpuError> {
        let (w, h) = (size.0.max(1), size.1.max(1));
        let texture = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("screenshot"),
            size: wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: self.format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        let stats = self.render(&view, (w, h), camera, look, meshes);
        let row = (w * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(row * h),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = self.device.create_command_encoder(&Default::default());
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row),
                    rows_per_image: Some(h),
                },
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        self.queue.submit([encoder.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        buffer.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        rx.recv()
            .map_err(|e| GpuError::Readback(e.to_string()))?
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        let data = buffer
            .get_mapped_range(..)
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        let mut pixels = Vec::with_capacity((w * h * 4) as usize);
        for r in 0..h {
            let start = (r * row) as usize;
            pixels.extend_from_slice(&data[start..start + (w * 4) as usize]);
        }
        drop(data);
        buffer.unmap();
        Ok((pixels, stats))
    }
}

/// Projects a world point to pixel coordinates (for tests and the HUD).
#[must_use]
pub fn project(camera: &Camera, size: (u32, u32), far: f32, point: DVec3) -> Option<(f32, f32)> {
    let origin = (camera.position / 1000.0).round() * 1000.0;
    let m: Mat4 = camera.view_proj(origin, size.0 as f32 / size.1 as f32, far);
    let clip = m * (point - origin).as_vec3().extend(1.0);
    (clip.w > 0.0).then(|| {
        let ndc = clip.truncate() / clip.w;
        (
            (ndc.x + 1.0) * 0.5 * size.0 as f32,
            (1.0 - ndc.y) * 0.5 * size.1 as f32,
        )
    })
}
