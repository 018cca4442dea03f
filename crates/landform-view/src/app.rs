//! The window: winit events, the free-fly camera, streaming every frame, and the egui HUD.

use std::collections::HashSet;
use std::sync::Arc;
use std::time::{Duration, Instant};

use landform::mesh::ColorMode;
use landform::World;
use winit::application::ApplicationHandler;
use winit::event::{DeviceEvent, ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::{CursorGrabMode, Window, WindowId};

use crate::camera::Camera;
use crate::editor::Editor;
use crate::ground::GroundLayers;
use crate::panels::{self, Action, PanelState};
use crate::renderer::{instance, Look, Renderer};
use crate::streaming::{StreamSettings, Streamer};
use crate::vegetation::{SpeciesDraw, VegetationSettings};

/// What a world draws with beyond its chunks: ground layers and plant models, read from files
/// beside the config where it names them. A model or texture that fails is replaced by its
/// default and reported in `warnings` (the HUD shows them).
pub struct Assets {
    /// The textured mode's layers (the streamer paints vertices with the same).
    pub ground: Arc<GroundLayers>,
    /// Each species' model, in species order.
    pub species: Vec<SpeciesDraw>,
    /// One message per model or texture that failed, naming it.
    pub warnings: Vec<String>,
}

impl Assets {
    /// The assets of `world`, its files relative to `config_dir`.
    #[must_use]
    pub fn load(world: &World, config_dir: Option<&std::path::Path>) -> Self {
        let (ground, mut warnings) = GroundLayers::new(world, config_dir);
        let (species, more) = crate::vegetation::species_draws(&world.species(), config_dir);
        warnings.extend(more);
        Self {
            ground: Arc::new(ground),
            species,
            warnings,
        }
    }
}

/// Height of the eyes above the ground in walk mode, metres.
const EYE_HEIGHT: f64 = 1.8;

struct Gpu {
    window: Arc<Window>,
    instance: wgpu::Instance,
    surface: wgpu::Surface<'static>,
    config: Option<wgpu::SurfaceConfiguration>,
    renderer: Renderer,
    streamer: Streamer,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
}

/// The explorer's state.
pub struct App {
    world: Arc<World>,
    camera: Camera,
    look: Look,
    settings: StreamSettings,
    gpu: Option<Gpu>,
    egui: egui::Context,
    keys: HashSet<KeyCode>,
    grabbed: bool,
    walk: bool,
    speed: f64,
    last: Instant,
    frame_times: Vec<f32>,
    error: Option<String>,
    device_lost: Arc<std::sync::Mutex<Option<String>>>,
    skybox: Option<crate::renderer::SkyboxFaces>,
    assets: Option<Assets>,
    vegetation: VegetationSettings,
    editor: Editor,
    panel: PanelState,
    config_dir: Option<std::path::PathBuf>,
    export: Option<std::thread::JoinHandle<Result<std::path::PathBuf, String>>>,
    export_progress: Arc<crate::editor::ExportProgress>,
    minimap: crate::minimap::Minimap,
    /// The HUD's time of day, hours: moving it moves the sun.
    hours: f32,
}

impl App {
    /// An explorer of `world` starting at `camera`.
    #[must_use]
    pub fn new(world: Arc<World>, camera: Camera, look: Look, settings: StreamSettings) -> Self {
        let editor = Editor::new(world.config().clone(), None);
        Self {
            world,
            camera,
            look,
            settings,
            gpu: None,
            egui: egui::Context::default(),
            keys: HashSet::new(),
            grabbed: false,
            walk: false,
            speed: 60.0,
            last: Instant::now(),
            frame_times: Vec::new(),
            error: None,
            device_lost: Arc::default(),
            hours: 10.0,
            skybox: None,
            assets: None,
            vegetation: VegetationSettings::default(),
            editor,
            panel: PanelState::default(),
            config_dir: None,
            export: None,
            export_progress: Arc::default(),
            minimap: crate::minimap::Minimap::default(),
        }
    }

    /// The config file the world came from: Save writes it, and models and textures are
    /// found beside it.
    #[must_use]
    pub fn with_config_path(mut self, path: Option<std::path::PathBuf>) -> Self {
        self.config_dir = path
            .as_deref()
            .and_then(std::path::Path::parent)
            .map(std::path::Path::to_path_buf);
        self.editor = Editor::new(self.world.config().clone(), path);
        self
    }

    /// Shows `world` (an edit's): new ground layers and plant models, chunks rebuilt nearest
    /// first while the old ones stay drawn.
    fn apply_world(&mut self, world: Arc<World>) {
        self.world = world.clone();
        self.look.water_level = world.config().sea_level;
        let assets = Assets::load(&world, self.config_dir.as_deref());
        if let Some(gpu) = &mut self.gpu {
            gpu.renderer.set_ground(&assets.ground);
            gpu.renderer.set_species(&assets.species);
            gpu.streamer.set_world(world, assets.ground.clone());
        }
        self.assets = Some(assets);
    }

    /// The editor window: every config field, history, files and export.
    fn editor_ui(&mut self, ctx: &egui::Context) {
        let mut action = Action::None;
        let exporting = self.export.is_some();
        let progress = self
            .export_progress
            .lock()
            .map(|p| p.clone())
            .unwrap_or_default();
        egui::Window::new("world editor")
            .default_open(false)
            .default_width(340.0)
            .show(ctx, |ui| {
                if exporting {
                    let (stage, done, total) = &progress;
                    let share = *done as f32 / (*total).max(1) as f32;
                    ui.add(egui::ProgressBar::new(share).text(format!("export: {stage}")));
                }
                action = panels::world_panel(ui, &mut self.editor, &mut self.panel);
            });
        let world = match action {
            Action::None => self.editor.commit(),
            Action::Undo => self.editor.undo(),
            Action::Redo => self.editor.redo(),
            Action::Save(path) => {
                let path = path.map(std::path::PathBuf::from);
                self.panel.status = match self.editor.save(path.as_deref()) {
                    Ok(p) => format!("saved {}", p.display()),
                    Err(e) => e,
                };
                None
            }
            Action::Open(path) => match self.editor.open(std::path::Path::new(&path)) {
                Ok(w) => Some(w),
                Err(e) => {
                    self.panel.status = e;
                    None
                }
            },
            Action::Reset(name) => self.editor.reset(&name).ok(),
            Action::Export { dir, size } => {
                if self.export.is_none() {
                    let config = self.editor.config().clone();
                    let p = self.camera.position;
                    let eroded = self.settings.erosion;
                    let progress = self.export_progress.clone();
                    self.panel.status =
                        format!("exporting {size:.0} m around the camera to {dir} ...");
                    let job = std::thread::Builder::new()
                        .name("export-area".into())
                        .spawn(move || {
                            crate::editor::export_area(
                                &config,
                                (p.x, p.z),
                                size,
                                eroded,
                                std::path::Path::new(&dir),
                                &progress,
                            )
                        });
                    match job {
                        Ok(job) => self.export = Some(job),
                        Err(e) => self.panel.status = format!("export failed to start: {e}"),
                    }
                }
                None
            }
        };
        if self
            .export
            .as_ref()
            .is_some_and(std::thread::JoinHandle::is_finished)
        {
            if let Some(job) = self.export.take() {
                self.panel.status = match job.join() {
                    Ok(Ok(dir)) => format!("exported to {}", dir.display()),
                    Ok(Err(e)) => format!("export failed: {e}"),
                    Err(_) => "export failed: the exporter panicked".into(),
                };
            }
        }
        if let Some(world) = world {
            self.apply_world(world);
        }
        let p = self.camera.position;
        let mut goto = None;
        egui::Window::new("map")
            .default_open(false)
            .show(ctx, |ui| {
                goto = self
                    .minimap
                    .ui(ui, &self.world, (p.x, p.z), self.camera.yaw);
            });
        if let Some((x, z)) = goto {
            let ground = f64::from(self.world.height_at(x, z));
            self.camera.position = glam::DVec3::new(x, p.y.max(ground + 50.0), z);
        }
    }

    /// Draws with `assets` (loaded already, e.g. for their warnings on stderr); without, the
    /// explorer loads them itself at start.
    #[must_use]
    pub fn with_assets(mut self, assets: Assets) -> Self {
        self.assets = Some(assets);
        self
    }

    /// How plants are drawn at the start.
    #[must_use]
    pub fn with_vegetation(mut self, vegetation: VegetationSettings) -> Self {
        self.vegetation = vegetation;
        self
    }

    /// Draws the six-image skybox `faces` instead of the procedural sky.
    #[must_use]
    pub fn with_skybox(mut self, faces: Option<crate::renderer::SkyboxFaces>) -> Self {
        self.skybox = faces;
        self
    }

    /// Starts the HUD's clock at `hours` (local solar time), where the sun already stands;
    /// without it the clock reads 10:00 until the slider moves the sun.
    #[must_use]
    pub fn with_time_of_day(mut self, hours: Option<f32>) -> Self {
        if let Some(h) = hours {
            self.hours = h;
        }
        self
    }

    /// Opens the window and runs until it closes.
    ///
    /// # Errors
    /// If there is no display or no graphics adapter, or the device is lost.
    pub fn run(mut self) -> anyhow::Result<()> {
        let event_loop =
            EventLoop::new().map_err(|e| anyhow::anyhow!("no display to open a window on: {e}"))?;
        event_loop.set_control_flow(ControlFlow::Poll);
        event_loop.run_app(&mut self)?;
        match self.error {
            Some(e) => Err(anyhow::anyhow!(e)),
            None => Ok(()),
        }
    }

    fn start(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        let window = Arc::new(
            event_loop.create_window(
                Window::default_attributes()
                    .with_title("landform-view")
                    .with_inner_size(winit::dpi::LogicalSize::new(1280.0, 720.0)),
            )?,
        );
        let instance = instance();
        let surface = instance.create_surface(window.clone())?;
        // A validation error must end the explorer with a message, not a panic (wgpu's default
        // handler panics): record it, and the next frame exits.
        let fatal = self.device_lost.clone();
        let mut renderer = Renderer::new(&instance, Some(&surface))?;
        if let Some(faces) = &self.skybox {
            renderer.set_skybox(faces);
        }
        let (world, dir) = (&self.world, self.config_dir.as_deref());
        let assets = self.assets.get_or_insert_with(|| Assets::load(world, dir));
        renderer.set_ground(&assets.ground);
        renderer.set_species(&assets.species);
        let ground = assets.ground.clone();
        let lost = self.device_lost.clone();
        renderer
            .device()
            .set_device_lost_callback(move |reason, message| {
                if let Ok(mut l) = lost.lock() {
                    *l = Some(format!(
                        "the graphics device was lost ({reason:?}): {message}"
                    ));
                }
            });
        renderer
            .device()
            .on_uncaptured_error(Arc::new(move |error: wgpu::Error| {
                if let Ok(mut f) = fatal.lock() {
                    f.get_or_insert_with(|| format!("graphics error: {error}"));
                }
            }));
        let size = window.inner_size();
        let config = renderer.surface_config(&surface, size.width, size.height);
        if let Some(c) = &config {
            configure(&surface, renderer.device(), c).map_err(|e| anyhow::anyhow!(e))?;
        }
        let egui_state = egui_winit::State::new(
            self.egui.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(renderer.device().limits().max_texture_dimension_2d as usize),
        );
        let egui_renderer =
            egui_wgpu::Renderer::new(renderer.device(), renderer.format(), Default::default());
        let threads =
            std::thread::available_parallelism().map_or(2, |n| n.get().saturating_sub(1).max(1));
        let streamer = Streamer::with_ground(self.world.clone(), self.settings, threads, ground);
        self.gpu = Some(Gpu {
            window,
            instance,
            surface,
            config,
            renderer,
            streamer,
            egui_state,
            egui_renderer,
        });
        Ok(())
    }

    fn fly(&mut self, dt: f64) {
        let k = |c: KeyCode| self.keys.contains(&c);
        let boost = if k(KeyCode::ShiftLeft) || k(KeyCode::ShiftRight) {
            5.0
        } else {
            1.0
        };
        let forward = self.camera.forward().as_dvec3();
        let right = self.camera.right().as_dvec3();
        let mut v = glam::DVec3::ZERO;
        let axis = |a: KeyCode, b: KeyCode| f64::from(u8::from(k(a))) - f64::from(u8::from(k(b)));
        v += forward * axis(KeyCode::KeyW, KeyCode::KeyS);
        v += right * axis(KeyCode::KeyD, KeyCode::KeyA);
        let up = f64::from(u8::from(k(KeyCode::Space) || k(KeyCode::KeyE)))
            - f64::from(u8::from(k(KeyCode::ControlLeft) || k(KeyCode::KeyQ)));
        v.y += up;
        if v.length_squared() > 0.0 {
            // Speed in metres per second, whatever the frame rate.
            self.camera.position += v.normalize() * self.speed * boost * dt;
        }
        let p = self.camera.position;
        let ground = self.gpu.as_ref().map_or_else(
            || f64::from(self.world.height_at(p.x, p.z)),
            |g| g.streamer.ground_height(p.x, p.z),
        );
        // The sea, or a lake where one is underfoot (rivers are waded).
        let inland = self
            .gpu
            .as_ref()
            .and_then(|g| g.streamer.lake_level(p.x, p.z));
        let water = match (self.look.water_level, inland) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        };
        let (walk_floor, fly_floor) = crate::camera::eye_floors(ground, water, EYE_HEIGHT);
        if self.walk {
            self.camera.position.y = walk_floor;
        } else if self.camera.position.y < fly_floor {
            self.camera.position.y = fly_floor;
        }
    }

    fn hud(&mut self, ctx: &egui::Context) {
        let Some(gpu) = &mut self.gpu else { return };
        let (loaded, pending) = gpu.streamer.counts();
        let p = self.camera.position;
        let sample = self.world.sample(p.x, p.z);
        let biome = sample
            .weights
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map_or("?", |(b, _)| self.world.biomes()[b].name.as_str());
        let ms = self.frame_times.last().copied().unwrap_or(0.0);
        let (wanted, eroded) = gpu.streamer.eroded_counts();
        let plants = gpu.streamer.plant_count();
        let mut settings = self.settings;
        let mut vegetation_on = settings.plants_up_to_lod.is_some();
        egui::Window::new("landform").default_width(260.0).show(ctx, |ui| {
            ui.label(format!("{ms:.1} ms  ({:.0} fps)", 1000.0 / ms.max(0.01)));
            ui.label(format!("chunks: {loaded} loaded, {pending} pending"));
            if settings.erosion {
                ui.label(format!("eroded: {eroded} of {wanted} chunks"));
            }
            ui.label(format!("plants: {plants} in loaded chunks"));
            ui.label(format!("camera: {:.0}, {:.0}, {:.0} m", p.x, p.y, p.z));
            ui.label(format!("ground: {:.1} m, {biome}", sample.height));
            ui.label(format!("speed: {:.0} m/s (wheel)  walk: {} (G)", self.speed, if self.walk { "on" } else { "off" }));
            ui.separator();
            ui.add(egui::Slider::new(&mut self.look.fog_density, 0.0..=0.003).text("fog"));
            if ui.add(egui::Slider::new(&mut self.hours, 0.0..=24.0).text("time of day")).changed() {
                (self.look.sun_azimuth, self.look.sun_elevation) = crate::renderer::sun_at(self.hours);
            }
            ui.add(egui::Slider::new(&mut self.look.turbidity, 1.7..=10.0).text("haze"));
            ui.add(egui::Slider::new(&mut self.look.sun_azimuth, 0.0..=360.0).text("sun azimuth"));
            ui.add(egui::Slider::new(&mut self.look.sun_elevation, -5.0..=90.0).text("sun elevation"));
            ui.add(egui::Slider::new(&mut self.look.wind, 0.0..=1.0).text("wind"));
            ui.checkbox(&mut self.look.shadows, "sun shadows");
            ui.add(egui::Slider::new(&mut settings.view_distance, 500.0..=8000.0).text("view distance"));
            ui.checkbox(&mut settings.flat, "flat shading");
            self.look.flat = settings.flat;
            ui.checkbox(&mut settings.erosion, "erosion (R)");
            ui.checkbox(&mut vegetation_on, "vegetation (V)");
            ui.add(egui::Slider::new(&mut self.vegetation.density, 0.0..=1.0).text("plant density"));
            ui.add(egui::Slider::new(&mut self.vegetation.grass_distance, 0.0..=400.0).text("grass distance"));
            let name = if self.look.textured { "textured" } else { settings.color_mode.name() };
            egui::ComboBox::from_label("ground")
                .selected_text(name)
                .show_ui(ui, |ui| {
                    for (k, m) in ColorMode::ALL.iter().enumerate() {
                        if ui.selectable_label(!self.look.textured && settings.color_mode == *m, format!("{} {}", k + 1, m.name())).clicked() {
                            settings.color_mode = *m;
                            self.look.textured = false;
                        }
                    }
                    if ui.selectable_label(self.look.textured, "8 textured").clicked() {
                        self.look.textured = true;
                    }
                });
            for e in self.assets.iter().flat_map(|a| &a.warnings).rev().take(3) {
                ui.colored_label(egui::Color32::YELLOW, e);
            }
            for e in gpu.streamer.errors().iter().rev().take(3) {
                ui.colored_label(egui::Color32::LIGHT_RED, e);
            }
            ui.small("WASD move, Space/E up, Ctrl/Q down, Shift fast, click to look, Esc release, G walk, 1-7 vertex colours, 8 textured, R erosion, V plants");
        });
        self.vegetation.enabled = vegetation_on;
        settings.plants_up_to_lod = vegetation_on.then_some(1);
        if settings != self.settings {
            self.settings = settings;
            gpu.streamer.set_settings(settings);
        }
    }

    fn frame(&mut self) -> anyhow::Result<()> {
        let now = Instant::now();
        let dt = (now - self.last).as_secs_f64().min(0.25);
        self.last = now;
        // The wind's clock runs with the frames (a paused window pauses the sway).
        self.look.time = (f64::from(self.look.time) + dt).rem_euclid(3600.0) as f32;
        self.frame_times.push((dt * 1000.0) as f32);
        if self.frame_times.len() > 600 {
            self.frame_times.drain(..300);
        }
        if let Some(e) = self.device_lost.lock().ok().and_then(|mut l| l.take()) {
            return Err(anyhow::anyhow!(e));
        }
        self.fly(dt);
        let Some(gpu) = &mut self.gpu else {
            return Ok(());
        };
        gpu.streamer.update(&self.camera);
        gpu.streamer.receive(&gpu.renderer);
        let Some(config) = gpu.config.clone() else {
            return Ok(());
        };
        let frame = match gpu.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f)
            | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            // Skip this frame; the next redraw tries again.
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(())
            }
            wgpu::CurrentSurfaceTexture::Outdated => {
                configure(&gpu.surface, gpu.renderer.device(), &config)
                    .map_err(|e| anyhow::anyhow!(e))?;
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Lost => {
                // Make the surface again (the window may be gone: then say so and stop).
                gpu.surface = gpu
                    .instance
                    .create_surface(gpu.window.clone())
                    .map_err(|e| anyhow::anyhow!("the window's surface was lost: {e}"))?;
                configure(&gpu.surface, gpu.renderer.device(), &config)
                    .map_err(|e| anyhow::anyhow!(e))?;
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                return Err(anyhow::anyhow!(
                    "the window's surface cannot be drawn to any more"
                ))
            }
        };
        let view = frame.texture.create_view(&Default::default());
        let scene = gpu.streamer.scene(self.vegetation);
        gpu.renderer.render_scene(
            &view,
            (config.width, config.height),
            &self.camera,
            &self.look,
            &scene,
        );
        drop(scene);
        let raw = gpu.egui_state.take_egui_input(&gpu.window);
        let ctx = self.egui.clone();
        let mut output = ctx.run_pass(raw, |ctx| {
            self.hud(ctx);
            self.editor_ui(ctx);
        });
        let Some(gpu) = &mut self.gpu else {
            return Ok(());
        };
        gpu.egui_state
            .handle_platform_output(&gpu.window, output.platform_output);
        let jobs = ctx.tessellate(output.shapes, output.pixels_per_point);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [config.width, config.height],
            pixels_per_point: output.pixels_per_point,
        };
        let (device, queue) = (gpu.renderer.device(), gpu.renderer.queue());
        for (id, deltas) in &output.textures_delta.set {
            for delta in deltas {
                gpu.egui_renderer.update_texture(device, queue, *id, delta);
            }
        }
        let mut encoder = device.create_command_encoder(&Default::default());
        let extra = gpu
            .egui_renderer
            .update_buffers(device, queue, &mut encoder, &jobs, &screen);
        {
            let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("hud"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            let mut pass = pass.forget_lifetime();
            gpu.egui_renderer.render(&mut pass, &jobs, &screen);
        }
        queue.submit(extra.into_iter().chain([encoder.finish()]));
        for id in &output.textures_delta.free {
            gpu.egui_renderer.free_texture(id);
        }
        // Every delta is applied: say so (egui checks it when the delta is dropped).
        output.textures_delta.clear();
        queue.present(frame);
        Ok(())
    }

    fn grab(&mut self, on: bool) {
        let Some(gpu) = &self.gpu else { return };
        if on {
            let grabbed = gpu
                .window
                .set_cursor_grab(CursorGrabMode::Locked)
                .or_else(|_| gpu.window.set_cursor_grab(CursorGrabMode::Confined));
            self.grabbed = grabbed.is_ok();
        } else {
            let _ = gpu.window.set_cursor_grab(CursorGrabMode::None);
            self.grabbed = false;
        }
        gpu.window.set_cursor_visible(!self.grabbed);
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gpu.is_none() {
            if let Err(e) = self.start(event_loop) {
                self.error = Some(format!("{e:#}"));
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        if let Some(gpu) = &mut self.gpu {
            let response = gpu.egui_state.on_window_event(&gpu.window, &event);
            if response.consumed && !self.grabbed {
                return;
            }
        }
        match event {
            WindowEvent::CloseRequested | WindowEvent::Destroyed => event_loop.exit(),
            WindowEvent::Resized(size) => {
                if let Some(gpu) = &mut self.gpu {
                    // A 0x0 window (minimised) draws nothing until it has a size again.
                    gpu.config = if size.width == 0 || size.height == 0 {
                        None
                    } else {
                        gpu.renderer
                            .surface_config(&gpu.surface, size.width, size.height)
                    };
                    if let Some(c) = &gpu.config {
                        if let Err(e) = configure(&gpu.surface, gpu.renderer.device(), c) {
                            self.error = Some(e);
                            event_loop.exit();
                        }
                    }
                }
            }
            WindowEvent::MouseInput {
                state: ElementState::Pressed,
                button: MouseButton::Left,
                ..
            } => self.grab(true),
            WindowEvent::MouseWheel { delta, .. } => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => f64::from(y),
                    MouseScrollDelta::PixelDelta(p) => p.y / 40.0,
                };
                self.speed = (self.speed * 1.2f64.powf(steps)).clamp(1.0, 5000.0);
            }
            WindowEvent::KeyboardInput { event, .. } => {
                let PhysicalKey::Code(code) = event.physical_key else {
                    return;
                };
                if event.state == ElementState::Pressed {
                    self.keys.insert(code);
                    let digit = [
                        KeyCode::Digit1,
                        KeyCode::Digit2,
                        KeyCode::Digit3,
                        KeyCode::Digit4,
                        KeyCode::Digit5,
                        KeyCode::Digit6,
                        KeyCode::Digit7,
                    ]
                    .iter()
                    .position(|&d| d == code);
                    if let Some(k) = digit {
                        self.settings.color_mode = ColorMode::ALL[k];
                        self.look.textured = false;
                    }
                    match code {
                        KeyCode::Escape => self.grab(false),
                        KeyCode::KeyG => self.walk = !self.walk,
                        KeyCode::Digit8 => self.look.textured = true,
                        KeyCode::KeyR => self.settings.erosion = !self.settings.erosion,
                        KeyCode::KeyV => {
                            self.vegetation.enabled = !self.vegetation.enabled;
                            self.settings.plants_up_to_lod = self.vegetation.enabled.then_some(1);
                        }
                        _ => {}
                    }
                    if let Some(gpu) = &mut self.gpu {
                        gpu.streamer.set_settings(self.settings);
                    }
                } else {
                    self.keys.remove(&code);
                }
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.frame() {
                    self.error = Some(format!("{e:#}"));
                    event_loop.exit();
                }
            }
            _ => {}
        }
    }

    fn device_event(&mut self, _: &ActiveEventLoop, _: winit::event::DeviceId, event: DeviceEvent) {
        if let DeviceEvent::MouseMotion { delta } = event {
            if self.grabbed {
                self.camera
                    .turn(delta.0 as f32 * 0.0025, -delta.1 as f32 * 0.0025);
            }
        }
    }

    fn about_to_wait(&mut self, _: &ActiveEventLoop) {
        if let Some(gpu) = &self.gpu {
            gpu.window.request_redraw();
        }
        std::thread::sleep(Duration::from_millis(0));
    }
}

/// Configures `surface`, catching the validation error wgpu raises when the window behind it is
/// gone (destroyed by the window manager, a closed remote session), so that the explorer can
/// stop with a message instead of panicking.
fn configure(
    surface: &wgpu::Surface<'_>,
    device: &wgpu::Device,
    config: &wgpu::SurfaceConfiguration,
) -> Result<(), String> {
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    surface.configure(device, config);
    match pollster::block_on(scope.pop()) {
        None => Ok(()),
        Some(e) => Err(format!(
            "the window's surface can no longer be configured (was the window closed?): {e}"
        )),
    }
}
