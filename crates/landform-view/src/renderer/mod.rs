//! The renderer: one wgpu device, a sky pass, terrain chunks lit by Blinn-Phong with fog, and a
//! water plane. It draws into any colour target: a window's surface or an offscreen texture for
//! screenshots, so the tests check the very pipeline the window shows.
//!
//! The parts: `pipelines` (shader modules with the shared `prelude.wgsl`, one pipeline
//! description, the depth target), `gpu_mesh` (vertex layout and upload), `sky` (the
//! cubemap skybox) and `readback` (frames back to the CPU). This file holds the frame.

mod daylight;
mod gpu_mesh;
mod pipelines;
mod plants;
mod readback;
mod shadows;
mod sky;
mod textures;

use std::sync::Mutex;

use bytemuck::{Pod, Zeroable};
use glam::{DVec3, Mat4, Vec3};
use landform::mesh::Mesh;

pub use crate::geometry::{Geometry, GpuVertex};
pub use daylight::{parse_time, sun_at, Daylight, DECLINATION, LATITUDE};
pub use gpu_mesh::GpuMesh;
pub use shadows::{cascades, splits, Cascade, CASCADES};
pub use sky::{SkyboxFaces, SKYBOX_FACES};

use crate::camera::{Camera, Frustum};
use crate::ground::GroundLayers;
use crate::vegetation::{ChunkPlants, SpeciesDraw, VegetationSettings};
use pipelines::{DepthTarget, PipelineSpec};

/// Plants cast shadows into the cascades that begin nearer than this, metres (the first two
/// at a 4 km view, out to about 440 m: beyond, a plant's shadow is a few texels of the map and
/// drawing the plants again would cost more than it shows).
const PLANT_SHADOW_DISTANCE: f32 = 300.0;

/// The colour format of offscreen frames (sRGB, so lighting happens in linear light).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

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
    /// Sea level in metres (the world's `sea_level`): the water plane lies there; `None`
    /// draws no water.
    pub water_level: Option<f64>,
    /// Haze of the air (2 very clear, 3 clear, 6 hazy, 10 thick haze): the sky's colour, the
    /// sunlight's and the fog's follow it and the sun.
    pub turbidity: f32,
    /// Ambient light strength (times the sky's light).
    pub ambient: f32,
    /// Far clipping distance in metres.
    pub far: f32,
    /// Ground from the biomes' textures instead of the vertex colours.
    pub textured: bool,
    /// Wind strength, 0 (still) to 1 (a gale): plants sway by it, more towards their tops.
    pub wind: f32,
    /// Seconds on the wind's clock: the sway's phase (screenshots keep it fixed).
    pub time: f32,
    /// Sun shadows on the terrain and the plants.
    pub shadows: bool,
    /// How far from the eye shadows reach, metres (the explorer's view distance).
    pub shadow_distance: f32,
}

impl Default for Look {
    fn default() -> Self {
        Self {
            fog_density: 0.00025,
            sun_azimuth: 135.0,
            sun_elevation: 35.0,
            flat: false,
            water_level: None,
            turbidity: 2.5,
            ambient: 0.5,
            far: 20_000.0,
            textured: true,
            wind: 0.0,
            time: 0.0,
            shadows: true,
            shadow_distance: 4000.0,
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

    /// The sky, sunlight and sky light of this look's sun and air.
    #[must_use]
    pub fn daylight(&self) -> Daylight {
        Daylight::new(self.sun_direction(), self.turbidity)
    }
}

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    inv_view_proj: [[f32; 4]; 4],
    camera: [f32; 4],
    sun: [f32; 4],
    /// The sky's light on ground facing up and facing the horizon.
    zenith: [f32; 4],
    horizon: [f32; 4],
    params: [f32; 4],
    ground: [f32; 4],
    shadow_matrices: [[[f32; 4]; 4]; CASCADES],
    shadow_ends: [f32; 4],
    shadow_texels: [f32; 4],
    /// xyz: the camera's forward; w: 1 with shadows.
    view_dir: [f32; 4],
    /// The sunlight's colour on the ground.
    sun_colour: [f32; 4],
    /// The sky model: Perez's A..E for (Y, x, y), then the zenith's (Y, x, y) and daylight.
    sky: [[f32; 4]; 6],
}

/// What one frame draws: chunk meshes and, optionally, their plants.
#[derive(Debug, Default)]
pub struct Scene<'a> {
    /// Terrain meshes.
    pub meshes: Vec<&'a GpuMesh>,
    /// Plants of the chunks (any subset; culled per chunk).
    pub plants: Vec<&'a ChunkPlants>,
    /// How plants are drawn.
    pub vegetation: VegetationSettings,
    /// Rivers and lakes: water surfaces over the chunks, drawn at their own level.
    pub water: Vec<&'a GpuMesh>,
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
    /// Plant draws (one per species and level of detail with any instance in view).
    pub plant_draw_calls: u32,
    /// Plant instances drawn.
    pub plants: u64,
    /// Triangles of the plants drawn.
    pub plant_triangles: u64,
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
    /// Rivers' and lakes' surfaces (meshes, over the chunks).
    water_mesh: wgpu::RenderPipeline,
    plant: wgpu::RenderPipeline,
    /// The sun's shadow maps and the depth-only pipelines that draw casters into them.
    shadow: shadows::ShadowMap,
    cast_terrain: wgpu::RenderPipeline,
    cast_plant: wgpu::RenderPipeline,
    texture_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    /// The ground layers of the `textured` mode.
    ground: wgpu::BindGroup,
    /// The species' models, in species order.
    models: Vec<plants::GpuModel>,
    /// The instance buffer of the last frame and its capacity in bytes.
    instances: Mutex<Option<(wgpu::Buffer, u64)>>,
    /// The cubemap sky, when a skybox is loaded.
    skybox: Option<sky::Skybox>,
    /// The depth target of the last frame's size.
    depth: Mutex<Option<DepthTarget>>,
    globals_layout: wgpu::BindGroupLayout,
    adapter_info: wgpu::AdapterInfo,
}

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
    instance_with(wgpu::Backends::from_env().unwrap_or(wgpu::Backends::all()))
}

/// A wgpu instance for `backends` (the tests pin Vulkan: Vulkan and GL differ in a few pixels).
#[must_use]
pub fn instance_with(backends: wgpu::Backends) -> wgpu::Instance {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = backends;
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
        let shader = pipelines::shader(&device, "terrain.wgsl", include_str!("terrain.wgsl"));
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
        // The globals, and the sun's shadow maps with their comparison sampler.
        let globals_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[
                uniform_entry(wgpu::ShaderStages::VERTEX_FRAGMENT),
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Depth,
                        view_dimension: wgpu::TextureViewDimension::D2Array,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
                    count: None,
                },
            ],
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
        let cpu = adapter_info.device_type == wgpu::DeviceType::Cpu;
        let shadow_size = if cpu {
            shadows::CPU_MAP_SIZE
        } else {
            shadows::MAP_SIZE
        };
        let shadow = shadows::ShadowMap::new(&device, &globals, shadow_size);
        let globals_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &globals_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: globals.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&shadow.array_view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&shadow.sampler),
                },
            ],
        });
        let texture_layout = textures::layout(
            &device,
            "texture array",
            wgpu::TextureViewDimension::D2Array,
        );
        // 8x anisotropic filtering on a GPU; off on a CPU rasteriser (lavapipe), where each
        // anisotropic tap is a full trilinear sample in software and frames take minutes.
        let anisotropy = if cpu { 1 } else { 8 };
        let sampler = textures::repeating_sampler(&device, anisotropy);
        let sky_layout = pipelines::layout(&device, "sky", &[Some(&globals_layout)]);
        let terrain_layout = pipelines::layout(
            &device,
            "terrain",
            &[
                Some(&globals_layout),
                Some(&chunk_layout),
                Some(&texture_layout),
            ],
        );
        let plant_layout = pipelines::layout(
            &device,
            "plants",
            &[Some(&globals_layout), None, Some(&texture_layout)],
        );
        let spec = |label, layout, vs, fs| PipelineSpec {
            label,
            layout,
            shader: &shader,
            vs,
            fs,
            buffers: &[],
            depth_write: false,
            depth_compare: wgpu::CompareFunction::Always,
            blend: None,
            format,
        };
        let sky = pipelines::pipeline(&device, &spec("sky", &sky_layout, "vs_sky", "fs_sky"));
        let terrain = pipelines::pipeline(
            &device,
            &PipelineSpec {
                buffers: &[Some(GpuVertex::LAYOUT)],
                depth_write: true,
                depth_compare: wgpu::CompareFunction::Less,
                ..spec("terrain", &terrain_layout, "vs_terrain", "fs_terrain")
            },
        );
        let water = pipelines::pipeline(
            &device,
            &PipelineSpec {
                depth_compare: wgpu::CompareFunction::Less,
                blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                ..spec("water", &sky_layout, "vs_water", "fs_water")
            },
        );
        let water_mesh = pipelines::pipeline(
            &device,
            &PipelineSpec {
                buffers: &[Some(GpuVertex::LAYOUT)],
                depth_compare: wgpu::CompareFunction::Less,
                blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                // A chunk's water surface is a chunk mesh (normals up, alpha 255: the whole sky
                // seen), placed as terrain is and shaded as water.
                ..spec("water surfaces", &terrain_layout, "vs_terrain", "fs_water")
            },
        );
        let plant = pipelines::pipeline(
            &device,
            &PipelineSpec {
                buffers: &[Some(GpuVertex::LAYOUT), Some(plants::GpuPlant::LAYOUT)],
                depth_write: true,
                depth_compare: wgpu::CompareFunction::Less,
                ..spec("plants", &plant_layout, "vs_plant", "fs_plant")
            },
        );
        let cast_terrain_layout = pipelines::layout(
            &device,
            "terrain casters",
            &[Some(&shadow.caster_layout), Some(&chunk_layout)],
        );
        let cast_plant_layout = pipelines::layout(
            &device,
            "plant casters",
            &[Some(&shadow.caster_layout), None, Some(&texture_layout)],
        );
        let cast_terrain = shadows::caster_pipeline(
            &device,
            ("terrain casters", &cast_terrain_layout, &shader),
            ("vs_cast_terrain", None),
            &[Some(GpuVertex::LAYOUT)],
        );
        let cast_plant = shadows::caster_pipeline(
            &device,
            ("plant casters", &cast_plant_layout, &shader),
            ("vs_cast_plant", Some("fs_cast_plant")),
            &[Some(GpuVertex::LAYOUT), Some(plants::GpuPlant::LAYOUT)],
        );
        let layers = [
            crate::ground::Material::Rock.texture(),
            crate::ground::Material::Snow.texture(),
        ];
        let view = textures::upload_array(&device, &queue, "ground", &layers);
        let ground = textures::group(&device, &texture_layout, &view, &sampler);
        Ok(Self {
            plant,
            shadow,
            cast_terrain,
            cast_plant,
            texture_layout,
            sampler,
            ground,
            models: Vec::new(),
            instances: Mutex::new(None),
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
            water_mesh,
            skybox: None,
            depth: Mutex::new(None),
            globals_layout,
            adapter_info,
        })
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
        self.upload_geometry(&Geometry::from(mesh))
    }

    /// Uploads geometry prepared on another thread.
    #[must_use]
    pub fn upload_geometry(&self, geometry: &Geometry) -> GpuMesh {
        GpuMesh::upload(&self.device, &self.chunk_layout, geometry)
    }

    /// Uses `ground`'s layers for the `textured` mode (vertices carry their weights).
    pub fn set_ground(&mut self, ground: &GroundLayers) {
        let view = textures::upload_array(&self.device, &self.queue, "ground", &ground.images());
        self.ground = textures::group(&self.device, &self.texture_layout, &view, &self.sampler);
    }

    /// Uses `draws` (in species order) to draw plants.
    pub fn set_species(&mut self, draws: &[SpeciesDraw]) {
        self.models = plants::upload_models(
            &self.device,
            &self.queue,
            &self.texture_layout,
            &self.sampler,
            draws,
        );
    }

    /// Loads a six-image skybox from `dir`: `px nx py ny pz nz` or `right left top bottom front
    /// back`, each `.png` or `.jpg`, all square and the same size. It replaces the procedural sky.
    ///
    /// # Errors
    /// A message naming the face that is missing, unreadable or of the wrong size.
    pub fn load_skybox(&mut self, dir: &std::path::Path) -> Result<(), String> {
        self.set_skybox(&SkyboxFaces::read(dir)?);
        Ok(())
    }

    /// Draws `faces` as the sky instead of the procedural one.
    pub fn set_skybox(&mut self, faces: &SkyboxFaces) {
        self.skybox = Some(sky::load_skybox(
            &self.device,
            &self.queue,
            &self.globals_layout,
            self.format,
            faces,
        ));
    }

    /// Draws one frame of `meshes` (no plants) seen by `camera` into `target`.
    pub fn render<'m>(
        &self,
        target: &wgpu::TextureView,
        size: (u32, u32),
        camera: &Camera,
        look: &Look,
        meshes: impl IntoIterator<Item = &'m GpuMesh>,
    ) -> FrameStats {
        let scene = Scene {
            meshes: meshes.into_iter().collect(),
            ..Scene::default()
        };
        self.render_scene(target, size, camera, look, &scene)
    }

    /// Draws one frame of `scene` seen by `camera` into `target` (of `size`, in
    /// [`Self::format`]).
    pub fn render_scene(
        &self,
        target: &wgpu::TextureView,
        size: (u32, u32),
        camera: &Camera,
        look: &Look,
        scene: &Scene<'_>,
    ) -> FrameStats {
        // Render relative to the camera's position rounded to 1 km: f32 stays precise.
        let origin = (camera.position / 1000.0).round() * 1000.0;
        let aspect = size.0 as f32 / size.1.max(1) as f32;
        let view_proj = camera.view_proj(origin, aspect, look.far);
        let sun = look.sun_direction();
        let light = look.daylight();
        let eye = (camera.position - origin).as_vec3();
        let forward = camera.forward();
        // Shadows while the sun is above the horizon.
        let shadowed = look.shadows && sun.y > 0.01;
        let cascades = shadows::cascades(
            (camera.position, forward),
            (camera.fov_y, aspect),
            origin,
            (sun, look.shadow_distance.min(look.far)),
            self.shadow.size,
        );
        let globals = Globals {
            view_proj: view_proj.to_cols_array_2d(),
            inv_view_proj: view_proj.inverse().to_cols_array_2d(),
            camera: [eye.x, eye.y, eye.z, look.fog_density],
            sun: [sun.x, sun.y, sun.z, 0.25],
            zenith: [
                light.ambient.0[0],
                light.ambient.0[1],
                light.ambient.0[2],
                1.0,
            ],
            horizon: [
                light.ambient.1[0],
                light.ambient.1[1],
                light.ambient.1[2],
                1.0,
            ],
            params: [
                if look.flat { 1.0 } else { 0.0 },
                (look.water_level.unwrap_or(-1e9) - origin.y) as f32,
                look.ambient,
                if look.textured { 1.0 } else { 0.0 },
            ],
            // The wind's clock wraps every hour, so f32 keeps its phase precise.
            ground: [0.0, 4.0, look.wind, look.time.rem_euclid(3600.0)],
            shadow_matrices: cascades.map(|c| c.view_proj.to_cols_array_2d()),
            shadow_ends: cascades.map(|c| c.end),
            shadow_texels: cascades.map(|c| c.texel),
            view_dir: [
                forward.x,
                forward.y,
                forward.z,
                if shadowed { 1.0 } else { 0.0 },
            ],
            sun_colour: [
                light.sun_colour[0],
                light.sun_colour[1],
                light.sun_colour[2],
                0.0,
            ],
            sky: light.uniform(),
        };
        self.queue
            .write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
        let frustum = Frustum::from_matrix(view_proj);
        let mut stats = FrameStats::default();
        // Each mesh's box relative to the render origin; every mesh that the view or a
        // cascade sees gets its offset written.
        let boxes: Vec<(Vec3, Vec3)> = scene
            .meshes
            .iter()
            .map(|m| {
                let shift = (m.origin - origin).as_vec3();
                (m.bounds.0 + shift, m.bounds.1 + shift)
            })
            .collect();
        let in_view: Vec<bool> = boxes
            .iter()
            .map(|&(lo, hi)| frustum.intersects(lo, hi))
            .collect();
        let casters: Vec<Vec<usize>> = if shadowed {
            cascades
                .iter()
                .map(|c| {
                    let f = Frustum::from_matrix(c.view_proj);
                    (0..boxes.len())
                        .filter(|&i| f.intersects(boxes[i].0, boxes[i].1))
                        .collect()
                })
                .collect()
        } else {
            Vec::new()
        };
        let mut used = in_view.clone();
        for &i in casters.iter().flatten() {
            used[i] = true;
        }
        for (m, _) in scene.meshes.iter().zip(&used).filter(|(_, &u)| u) {
            let shift = (m.origin - origin).as_vec3();
            self.queue.write_buffer(
                &m.offset,
                0,
                bytemuck::bytes_of(&[shift.x, shift.y, shift.z, 0.0]),
            );
        }
        let water: Vec<&GpuMesh> = scene
            .water
            .iter()
            .copied()
            .filter(|m| {
                let shift = (m.origin - origin).as_vec3();
                let inside = frustum.intersects(m.bounds.0 + shift, m.bounds.1 + shift);
                if inside {
                    self.queue.write_buffer(
                        &m.offset,
                        0,
                        bytemuck::bytes_of(&[shift.x, shift.y, shift.z, 0.0]),
                    );
                }
                inside
            })
            .collect();
        let visible: Vec<&GpuMesh> = scene
            .meshes
            .iter()
            .zip(&in_view)
            .filter_map(|(m, &inside)| inside.then_some(*m))
            .collect();
        stats.culled = (scene.meshes.len() - visible.len()) as u32;
        let mut depth = self
            .depth
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if depth.as_ref().is_none_or(|d| d.size != size) {
            *depth = Some(DepthTarget::new(&self.device, size));
        }
        let depth_view = &depth.as_ref().expect("made above").view;
        let gather = |f: &Frustum, casters: bool| {
            plants::gather(
                &self.models,
                &scene.plants,
                (&scene.vegetation, casters),
                origin,
                eye,
                f,
            )
        };
        let mut gathered = gather(&frustum, false);
        let in_view = 0..gathered.batches.len();
        // Each near cascade's plant casters: the plants its box holds, in view or not (a tree
        // behind the camera shades the ground ahead of it), grass left out.
        let plant_casters: Vec<std::ops::Range<usize>> = if shadowed && !in_view.is_empty() {
            (0..CASCADES)
                .map(|c| {
                    if c == 0 || cascades[c - 1].end < PLANT_SHADOW_DISTANCE {
                        gathered.append(gather(&Frustum::from_matrix(cascades[c].view_proj), true))
                    } else {
                        0..0
                    }
                })
                .collect()
        } else {
            Vec::new()
        };
        let mut instance_buffer = self
            .instances
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        let bytes: &[u8] = bytemuck::cast_slice(&gathered.plants);
        if instance_buffer
            .as_ref()
            .is_none_or(|(_, cap)| *cap < bytes.len() as u64)
        {
            let cap = (bytes.len() as u64).next_power_of_two().max(1 << 16);
            let buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("plant instances"),
                size: cap,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            *instance_buffer = Some((buffer, cap));
        }
        let (instances, _) = instance_buffer.as_ref().expect("made above");
        if !bytes.is_empty() {
            self.queue.write_buffer(instances, 0, bytes);
        }
        let mut encoder = self.device.create_command_encoder(&Default::default());
        if shadowed {
            self.shadow.write(&self.queue, &cascades);
            for (c, list) in casters.iter().enumerate() {
                let batches = plant_casters
                    .get(c)
                    .map_or(&[][..], |r| &gathered.batches[r.clone()]);
                self.cast_shadows(
                    &mut encoder,
                    c,
                    list.iter().map(|&i| scene.meshes[i]),
                    (batches, instances),
                );
            }
        }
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
                depth_stencil_attachment: Some(pipelines::cleared_depth(depth_view)),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.globals_group, &[]);
            match &self.skybox {
                Some(skybox) => {
                    pass.set_pipeline(&skybox.pipeline);
                    pass.set_bind_group(1, &skybox.group, &[]);
                }
                None => pass.set_pipeline(&self.sky),
            }
            pass.draw(0..3, 0..1);
            pass.set_pipeline(&self.terrain);
            pass.set_bind_group(2, &self.ground, &[]);
            for m in &visible {
                pass.set_bind_group(1, &m.bind_group, &[]);
                pass.set_vertex_buffer(0, m.vertices.slice(..));
                pass.set_index_buffer(m.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..m.index_count, 0, 0..1);
                stats.draw_calls += 1;
                stats.triangles += u64::from(m.triangles());
            }
            if !in_view.is_empty() {
                pass.set_pipeline(&self.plant);
                let (calls, count, triangles) = plants::draw(
                    &mut pass,
                    &self.models,
                    &gathered.batches[in_view],
                    instances,
                );
                stats.plant_draw_calls = calls;
                stats.plants = count;
                stats.plant_triangles = triangles;
            }
            if !water.is_empty() {
                pass.set_pipeline(&self.water_mesh);
                for m in &water {
                    pass.set_bind_group(1, &m.bind_group, &[]);
                    pass.set_vertex_buffer(0, m.vertices.slice(..));
                    pass.set_index_buffer(m.indices.slice(..), wgpu::IndexFormat::Uint32);
                    pass.draw_indexed(0..m.index_count, 0, 0..1);
                }
            }
            if look.water_level.is_some() {
                pass.set_pipeline(&self.water);
                pass.set_bind_group(0, &self.globals_group, &[]);
                pass.draw(0..6, 0..1);
            }
        }
        self.queue.submit([encoder.finish()]);
        stats
    }

    /// Draws the casters of cascade `c` into its depth map: `meshes`, and the plant batches
    /// of `plants` (their instances in its buffer).
    fn cast_shadows<'m>(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        c: usize,
        meshes: impl Iterator<Item = &'m GpuMesh>,
        plants: (&[plants::Batch], &wgpu::Buffer),
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("shadow cascade"),
            color_attachments: &[],
            depth_stencil_attachment: Some(pipelines::cleared_depth(&self.shadow.layer_views[c])),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        let offset = [self.shadow.stride * c as u32];
        pass.set_pipeline(&self.cast_terrain);
        pass.set_bind_group(0, &self.shadow.caster_group, &offset);
        for m in meshes {
            pass.set_bind_group(1, &m.bind_group, &[]);
            pass.set_vertex_buffer(0, m.vertices.slice(..));
            pass.set_index_buffer(m.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..m.index_count, 0, 0..1);
        }
        let (batches, instances) = plants;
        if !batches.is_empty() {
            pass.set_pipeline(&self.cast_plant);
            pass.set_bind_group(0, &self.shadow.caster_group, &offset);
            plants::draw(&mut pass, &self.models, batches, instances);
        }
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
        let scene = Scene {
            meshes: meshes.into_iter().collect(),
            ..Scene::default()
        };
        self.scene_to_image(size, camera, look, &scene)
    }

    /// [`Self::render_scene`] offscreen, read back as tightly packed sRGB RGBA8.
    ///
    /// # Errors
    /// If mapping the readback buffer fails.
    pub fn scene_to_image(
        &self,
        size: (u32, u32),
        camera: &Camera,
        look: &Look,
        scene: &Scene<'_>,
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
        let stats = self.render_scene(&view, (w, h), camera, look, scene);
        let pixels = readback::read_rgba8(&self.device, &self.queue, &texture, (w, h))?;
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
