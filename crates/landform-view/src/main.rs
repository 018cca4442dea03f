//! `landform-view`: explore a Landform world, or render a screenshot headless.

#![forbid(unsafe_code)]

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{anyhow, Context};
use clap::Parser;
use landform::mesh::ColorMode;
use landform::World;
use landform_io::options::{self, WorldSource};
use landform_view::app::Assets;
use landform_view::camera::Camera;
use landform_view::renderer::{instance, parse_time, sun_at, Look, Renderer, SkyboxFaces};
use landform_view::streaming::{StreamSettings, Streamer};
use landform_view::vegetation::VegetationSettings;

/// mimalloc rather than the system's allocator: a chunk, a mesh or a tile allocates planes of
/// a few hundred kilobytes and frees them, which glibc's allocator hands back to the kernel and
/// faults in afresh each time (page faults and their zeroing were 40 % of a chunk's time).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Realtime explorer for Landform worlds.
#[derive(Debug, Parser)]
#[command(name = "landform-view", version, about)]
struct Args {
    /// World config file (TOML).
    #[arg(long, value_name = "FILE", conflicts_with = "preset")]
    config: Option<PathBuf>,
    /// Embedded preset. By default `default`.
    #[arg(long, value_name = "NAME")]
    preset: Option<String>,
    /// Override the world seed.
    #[arg(long)]
    seed: Option<u64>,
    /// Override one config field, `KEY=VALUE` with a dotted key (`blend.factor=3`,
    /// `biome.desert.height_multiplier=200`, `biome.mountains.rule.0.min=0.5`); repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Render one frame offscreen to this PNG once every chunk in view is loaded, and exit.
    #[arg(long, value_name = "PNG")]
    screenshot: Option<PathBuf>,
    /// Image size `WxH`.
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    size: (u32, u32),
    /// Camera `x,y,z,yaw,pitch` (metres, degrees). By default above the origin, looking north.
    #[arg(long, value_parser = parse_camera, allow_hyphen_values = true)]
    camera: Option<[f64; 5]>,
    /// Start in the biome of this name: at eye height on the nearest ground (searched outwards
    /// from the origin, or from `--camera`'s x and z, up to 20 km) where its weight is at
    /// least 0.98 there and 200 m around, looking the way `--camera` looks (north by default).
    #[arg(long, value_name = "BIOME")]
    walk_in: Option<String>,
    /// Ground colours: `textured` (the biomes' textures) or a vertex colour mode (`biome-blend`,
    /// `dominant`, `dominant-75`, `height-bands`, `weights`, `slope`, `elevation`, ...).
    #[arg(long, default_value = "textured", value_parser = parse_ground)]
    color_mode: Ground,
    /// Show the eroded world: `on`, `off`, or `auto` (on when the config has an `[erosion]`
    /// table). Chunks show plain first and eroded once their erosion tiles are done.
    #[arg(long, default_value = "auto", value_parser = ["on", "off", "auto"])]
    erosion: String,
    /// Draw plants and rocks: `on` or `off`.
    #[arg(long, default_value = "on", value_parser = ["on", "off"])]
    vegetation: String,
    /// Share of the world's plants drawn, 0 to 1.
    #[arg(long, default_value_t = 1.0, value_parser = parse_unit)]
    density: f32,
    /// Fog density per metre.
    #[arg(long, default_value_t = 0.00025)]
    fog: f32,
    /// Sun `azimuth,elevation` in degrees.
    #[arg(long, default_value = "135,35", value_parser = parse_pair, allow_hyphen_values = true)]
    sun: (f32, f32),
    /// Time of day `HH:MM` (local solar time, 45° north, a day in early May): it places the
    /// sun, and the sky, the sunlight and the fog follow. Instead of `--sun`.
    #[arg(long, value_name = "HH:MM", value_parser = parse_time, conflicts_with = "sun")]
    time: Option<f32>,
    /// Haze of the air, 1.7 (very clear) to 10 (thick haze): the sky's colour, the sunlight's
    /// and the fog's.
    #[arg(long, default_value_t = 2.5, value_parser = parse_turbidity)]
    turbidity: f32,
    /// Wind strength, 0 (still) to 1 (a gale): plants sway. By default 0.3 in the window and 0
    /// in `--screenshot` and the benchmarks, so their pictures stay the same; a screenshot with
    /// `--wind` freezes the sway at one moment.
    #[arg(long, value_name = "S", value_parser = parse_unit)]
    wind: Option<f32>,
    /// Sun shadows on the terrain and the plants (cascaded shadow maps out to the view
    /// distance): `on` or `off`.
    #[arg(long, default_value = "on", value_parser = ["on", "off"])]
    shadows: String,
    /// View distance in metres.
    #[arg(long, default_value_t = 4000.0)]
    view_distance: f64,
    /// Flat shading.
    #[arg(long)]
    flat: bool,
    /// A six-image skybox folder (`px nx py ny pz nz` or `right left top bottom front back`,
    /// `.png` or `.jpg`) instead of the procedural sky.
    #[arg(long, value_name = "DIR")]
    skybox: Option<PathBuf>,
    /// Fly a fixed path for N frames offscreen (80 m/s north, 60 simulated frames a second),
    /// with plants and without (and, with shadows on, with plants and no shadows), printing
    /// frame-time percentiles, triangles, draw calls and plants drawn; then time a cold view
    /// until it is fully eroded.
    #[arg(long, value_name = "N")]
    bench_frames: Option<u32>,
    /// Make N edits of the world (a biome's height multiplier) in a loaded view, with erosion
    /// off and on, and print edit-to-first-new-chunk and edit-to-complete-view latencies.
    #[arg(long, value_name = "N", conflicts_with = "bench_frames")]
    bench_edit: Option<u32>,
}

/// Ground colours: the textured mode or one of the library's vertex colour modes.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Ground {
    Textured,
    Vertex(ColorMode),
}

fn parse_ground(s: &str) -> Result<Ground, String> {
    if s == "textured" {
        Ok(Ground::Textured)
    } else {
        options::parse_color_mode(s)
            .map(Ground::Vertex)
            .map_err(|e| format!("{e}, or textured"))
    }
}

/// A number from `lo` to `hi`.
fn parse_within(s: &str, (lo, hi): (f32, f32)) -> Result<f32, String> {
    let v: f32 = s.parse().map_err(|_| format!("`{s}` is not a number"))?;
    if (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{v} is not between {lo} and {hi}"))
    }
}

fn parse_turbidity(s: &str) -> Result<f32, String> {
    parse_within(s, (1.7, 10.0))
}

fn parse_unit(s: &str) -> Result<f32, String> {
    parse_within(s, (0.0, 1.0))
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = options::parse_size(s, 16384)?;
    Ok((w as u32, h as u32))
}

fn parse_camera(s: &str) -> Result<[f64; 5], String> {
    options::parse_numbers::<5>(s, "x,y,z,yaw,pitch")
}

fn parse_pair(s: &str) -> Result<(f32, f32), String> {
    let [a, b] = options::parse_numbers::<2>(s, "A,B")?;
    Ok((a as f32, b as f32))
}

/// The world, and whether its config has an `[erosion]` table.
fn load_world(args: &Args) -> anyhow::Result<(World, bool)> {
    let source = WorldSource {
        config: args.config.clone(),
        preset: args.preset.clone(),
        seed: args.seed,
        sets: args.sets.clone(),
    };
    let config = source.load()?;
    let world = World::new(&config).map_err(|e| anyhow!("config: {e}"))?;
    Ok((world, source.declares_erosion()))
}

/// The world's assets (ground layers, plant models), with each failure on stderr.
fn assets(args: &Args, world: &World) -> Assets {
    let dir = args.config.as_deref().and_then(std::path::Path::parent);
    let assets = Assets::load(world, dir);
    for w in &assets.warnings {
        eprintln!("warning: {w}");
    }
    assets
}

/// The `--skybox` folder's faces, read and checked before any window or device: a missing or
/// broken face is the user's input.
fn skybox(args: &Args) -> anyhow::Result<Option<SkyboxFaces>> {
    args.skybox
        .as_deref()
        .map(SkyboxFaces::read)
        .transpose()
        .map_err(|e| anyhow!("--skybox {e}"))
}

fn renderer_with(assets: &Assets, sky: Option<&SkyboxFaces>) -> anyhow::Result<Renderer> {
    let mut renderer = Renderer::new(&instance(), None)?;
    if let Some(faces) = sky {
        renderer.set_skybox(faces);
    }
    renderer.set_ground(&assets.ground);
    renderer.set_species(&assets.species);
    Ok(renderer)
}

fn vegetation(args: &Args) -> VegetationSettings {
    VegetationSettings {
        enabled: args.vegetation == "on",
        density: args.density,
        ..VegetationSettings::default()
    }
}

/// Turns `--walk-in` into the camera it asks for: well inside the biome, and with plants on,
/// clear of the plants the view will show there ([`landform_view::streaming::clear_of_plants`]).
///
/// # Errors
/// If the world has no biome of that name, or none of its ground within 20 km.
fn resolve_walk_in(
    args: &mut Args,
    world: &World,
    declared: bool,
    assets: &Assets,
) -> anyhow::Result<()> {
    let Some(biome) = &args.walk_in else {
        return Ok(());
    };
    let names: Vec<&str> = world.biomes().iter().map(|b| b.name.as_str()).collect();
    let b = names.iter().position(|n| n == biome).ok_or_else(|| {
        anyhow!(
            "--walk-in {biome}: the world has no such biome (it has {})",
            names.join(", ")
        )
    })?;
    let [x, _, z, yaw, pitch] = args.camera.unwrap_or([0.0; 5]);
    let (x, z) = landform_view::camera::find_biome(world, b, (x, z))
        .ok_or_else(|| anyhow!("--walk-in {biome}: none of its ground within 20 km"))?;
    let (x, z) = if args.vegetation == "on" {
        let eroded = stream_settings(args, declared).erosion;
        landform_view::streaming::clear_of_plants(world, eroded, &assets.species, (x, z), |x, z| {
            world.sample(x, z).weights[b] >= 0.98
        })
        .map_err(|e| anyhow!("--walk-in {biome}: {e}"))?
    } else {
        (x, z)
    };
    let y = f64::from(world.height_at(x, z)) + 1.8;
    args.camera = Some([x, y, z, yaw, pitch]);
    Ok(())
}

/// The camera `--camera` asks for, or 150 m above the ground at the origin looking north.
fn start_camera(args: &Args, world: &World, pitch: f32) -> Camera {
    match args.camera {
        Some([x, y, z, yaw, pitch]) => Camera::new([x, y, z], yaw as f32, pitch as f32),
        None => Camera::new(
            [0.0, f64::from(world.height_at(0.0, 0.0)) + 150.0, 0.0],
            0.0,
            pitch,
        ),
    }
}

/// Fog, sun and shading from the flags; the water plane at `world`'s sea level.
fn look(args: &Args, world: &World) -> Look {
    let sun = args.time.map_or(args.sun, sun_at);
    Look {
        water_level: world.config().sea_level,
        fog_density: args.fog,
        sun_azimuth: sun.0,
        sun_elevation: sun.1,
        turbidity: args.turbidity,
        flat: args.flat,
        textured: args.color_mode == Ground::Textured,
        wind: args.wind.unwrap_or(
            if args.screenshot.is_some() || args.bench_frames.is_some() || args.bench_edit.is_some()
            {
                0.0
            } else {
                DEFAULT_WIND
            },
        ),
        shadows: args.shadows == "on",
        shadow_distance: args.view_distance as f32,
        ..Look::default()
    }
}

/// The window's wind when `--wind` is not given.
const DEFAULT_WIND: f32 = 0.3;

/// Streaming from the flags; `declared` says whether the config has an `[erosion]` table.
fn stream_settings(args: &Args, declared: bool) -> StreamSettings {
    StreamSettings {
        view_distance: args.view_distance,
        color_mode: match args.color_mode {
            Ground::Vertex(m) => m,
            Ground::Textured => ColorMode::BiomeBlend,
        },
        flat: args.flat,
        erosion: match args.erosion.as_str() {
            "on" => true,
            "off" => false,
            _ => declared,
        },
        plants_up_to_lod: (args.vegetation == "on").then_some(1),
        ..StreamSettings::default()
    }
}

fn screenshot(
    args: &Args,
    world: World,
    (assets, sky): (Assets, Option<&SkyboxFaces>),
    declared: bool,
    path: &std::path::Path,
) -> anyhow::Result<()> {
    let world = Arc::new(world);
    let mut camera = start_camera(args, &world, -12.0);
    let look = look(args, &world);
    let renderer = renderer_with(&assets, sky)?;
    let settings = StreamSettings {
        uploads_per_frame: usize::MAX,
        ..stream_settings(args, declared)
    };
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let mut streamer = Streamer::with_ground(world, settings, threads, assets.ground.clone());
    let deadline = Instant::now() + Duration::from_secs(600);
    streamer.update(&camera);
    let mut report = Instant::now() + Duration::from_secs(10);
    while !streamer.settled() {
        if streamer.receive(&renderer) == 0 {
            std::thread::sleep(Duration::from_millis(2));
        }
        if Instant::now() > report {
            let (wanted, eroded) = streamer.eroded_counts();
            let (loaded, pending) = streamer.counts();
            eprintln!("loading: {loaded} of {wanted} chunks shown, {eroded} eroded, {pending} jobs pending");
            report += Duration::from_secs(10);
        }
        if Instant::now() > deadline {
            return Err(anyhow!("chunks did not finish loading within 10 minutes"));
        }
    }
    if let Some(e) = streamer.errors().first() {
        return Err(anyhow!("{e}"));
    }
    if args.walk_in.is_some() {
        // Eye height above the ground as drawn (eroded or not).
        let p = camera.position;
        camera.position.y = streamer.ground_height(p.x, p.z) + 1.8;
    }
    let scene = streamer.scene(vegetation(args));
    let (pixels, stats) = renderer.scene_to_image(args.size, &camera, &look, &scene)?;
    let img = image::RgbaImage::from_raw(args.size.0, args.size.1, pixels).expect("sized buffer");
    img.save(path)
        .with_context(|| format!("{}: cannot write", path.display()))?;
    eprintln!(
        "{}: {}x{}, {} chunks ({} eroded), {} draw calls, {} triangles, {} culled, {} plants in \
         {} draws ({} triangles), adapter {} ({:?})",
        path.display(),
        args.size.0,
        args.size.1,
        streamer.counts().0,
        streamer.eroded_counts().1,
        stats.draw_calls,
        stats.triangles,
        stats.culled,
        stats.plants,
        stats.plant_draw_calls,
        stats.plant_triangles,
        renderer.adapter_info().name,
        renderer.adapter_info().backend
    );
    Ok(())
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

fn sorted_ms(d: impl Iterator<Item = Duration>) -> Vec<f64> {
    let mut v: Vec<f64> = d.map(|d| d.as_secs_f64() * 1e3).collect();
    v.sort_by(f64::total_cmp);
    v
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    sum / n.max(1) as f64
}

/// One bench flight: frame times and counts.
struct Flight {
    times: Vec<f64>,
    stats: Vec<landform_view::renderer::FrameStats>,
}

impl Flight {
    fn print(&self, label: &str) {
        let mut sorted = self.times.clone();
        sorted.sort_by(f64::total_cmp);
        let plants = mean(self.stats.iter().map(|s| s.plants as f64));
        let plant_tris = mean(self.stats.iter().map(|s| s.plant_triangles as f64));
        println!(
            "{label}: frame ms p50 {:.2} p99 {:.2} max {:.2}; terrain {:.0} triangles in {:.1} draws; \
             plants {plants:.0} (max {}) in {:.1} draws, {plant_tris:.0} triangles ({:.1} a plant)",
            percentile(&sorted, 0.5),
            percentile(&sorted, 0.99),
            sorted.last().copied().unwrap_or(0.0),
            mean(self.stats.iter().map(|s| s.triangles as f64)),
            mean(self.stats.iter().map(|s| f64::from(s.draw_calls))),
            self.stats.iter().map(|s| s.plants).max().unwrap_or(0),
            mean(self.stats.iter().map(|s| f64::from(s.plant_draw_calls))),
            plant_tris / plants.max(1.0),
        );
    }
}

/// Flies the bench path (80 m/s north, 60 simulated frames a second) for `frames` frames.
fn fly(
    args: &Args,
    world: &World,
    renderer: &Renderer,
    streamer: &mut Streamer,
    (vegetation, shadows): (VegetationSettings, bool),
    frames: u32,
) -> anyhow::Result<Flight> {
    let start = start_camera(args, world, -8.0);
    let look = Look {
        shadows,
        ..look(args, world)
    };
    let target = renderer.device().create_texture(&wgpu::TextureDescriptor {
        label: Some("bench"),
        size: wgpu::Extent3d {
            width: args.size.0,
            height: args.size.1,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: renderer.format(),
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    });
    let view = target.create_view(&Default::default());
    let mut flight = Flight {
        times: Vec::new(),
        stats: Vec::new(),
    };
    let mut camera = start;
    for f in 0..frames {
        let t0 = Instant::now();
        camera.position = start.position + glam::DVec3::new(0.0, 0.0, -80.0 * f64::from(f) / 60.0);
        let ground = f64::from(world.height_at(camera.position.x, camera.position.z));
        camera.position.y = camera.position.y.max(ground + 30.0);
        streamer.update(&camera);
        streamer.receive(renderer);
        let scene = streamer.scene(vegetation);
        let stats = renderer.render_scene(&view, args.size, &camera, &look, &scene);
        renderer
            .device()
            .poll(wgpu::PollType::wait_indefinitely())?;
        flight.times.push(t0.elapsed().as_secs_f64() * 1e3);
        flight.stats.push(stats);
    }
    Ok(flight)
}

/// Loads the view around the start camera completely, then flies the path with and without
/// plants (each from a warm view), then times a cold view until it is fully eroded.
fn bench_frames(
    args: &Args,
    world: World,
    (assets, sky): (&Assets, Option<&SkyboxFaces>),
    declared: bool,
    frames: u32,
) -> anyhow::Result<()> {
    let world = Arc::new(world);
    let renderer = renderer_with(assets, sky)?;
    let threads =
        std::thread::available_parallelism().map_or(2, |n| n.get().saturating_sub(1).max(1));
    let settings = stream_settings(args, declared);
    println!(
        "{frames} frames at {}x{} on {} ({:?}), view distance {:.0} m, {} workers, erosion {}",
        args.size.0,
        args.size.1,
        renderer.adapter_info().name,
        renderer.adapter_info().backend,
        args.view_distance,
        threads,
        if settings.erosion { "on" } else { "off" },
    );
    // Plants on and off with the flags' shadows; then, with shadows on, plants without them.
    let shadows = args.shadows == "on";
    let mut flights = vec![(true, shadows), (false, shadows)];
    if shadows {
        flights.push((true, false));
    }
    let mut results = Vec::new();
    for (plants, shadows) in flights {
        let settings = StreamSettings {
            plants_up_to_lod: plants.then_some(1),
            erosion: false,
            ..settings
        };
        let mut streamer =
            Streamer::with_ground(world.clone(), settings, threads, assets.ground.clone());
        let camera = start_camera(args, &world, -8.0);
        let deadline = Instant::now() + Duration::from_secs(600);
        streamer.update(&camera);
        while !streamer.settled() && Instant::now() < deadline {
            if streamer.receive(&renderer) == 0 {
                std::thread::sleep(Duration::from_millis(2));
            }
        }
        let vegetation = VegetationSettings {
            enabled: plants,
            ..vegetation(args)
        };
        let flight = fly(
            args,
            &world,
            &renderer,
            &mut streamer,
            (vegetation, shadows),
            frames,
        )?;
        flight.print(match (plants, shadows) {
            (true, true) => "vegetation on, shadows on  ",
            (false, true) => "vegetation off, shadows on ",
            (true, false) => "vegetation on, shadows off ",
            (false, false) => "vegetation off, shadows off",
        });
        results.push(flight);
    }
    let p50 = |f: &Flight| {
        let mut s = f.times.clone();
        s.sort_by(f64::total_cmp);
        percentile(&s, 0.5)
    };
    println!(
        "vegetation costs {:.2}x the bare terrain's p50 frame time",
        p50(&results[0]) / p50(&results[1]).max(1e-9)
    );
    if let Some(unshadowed) = results.get(2) {
        println!(
            "shadows cost {:.2}x the unshadowed p50 frame time (with vegetation)",
            p50(&results[0]) / p50(unshadowed).max(1e-9)
        );
    }
    // A cold view with erosion: plain chunks first, then eroded ones.
    let eroding = StreamSettings {
        erosion: true,
        uploads_per_frame: usize::MAX,
        ..settings
    };
    let mut streamer =
        Streamer::with_ground(world.clone(), eroding, threads, assets.ground.clone());
    let camera = start_camera(args, &world, -8.0);
    let t0 = Instant::now();
    let deadline = t0 + Duration::from_secs(600);
    let mut all_plain = None;
    streamer.update(&camera);
    while !streamer.settled() && Instant::now() < deadline {
        if streamer.receive(&renderer) == 0 {
            std::thread::sleep(Duration::from_millis(5));
        }
        if all_plain.is_none() && streamer.counts().0 == streamer.eroded_counts().0 {
            all_plain = Some(t0.elapsed());
        }
    }
    let (wanted, eroded) = streamer.eroded_counts();
    let plain = sorted_ms(streamer.latencies().iter().copied());
    let ero = sorted_ms(streamer.eroded_latencies().iter().copied());
    println!(
        "cold view: every chunk shown after {:.1} s, fully eroded ({eroded} of {wanted} chunks) after {:.1} s",
        all_plain.unwrap_or_default().as_secs_f64(),
        t0.elapsed().as_secs_f64()
    );
    println!(
        "chunk latency ms (request to upload): plain p50 {:.0} p90 {:.0} ({} chunks); eroded p50 {:.0} p90 {:.0} ({} chunks)",
        percentile(&plain, 0.5),
        percentile(&plain, 0.9),
        plain.len(),
        percentile(&ero, 0.5),
        percentile(&ero, 0.9),
        ero.len()
    );
    Ok(())
}

/// Waits until `done(streamer)` holds, receiving chunks; the time it took.
fn wait_for(
    streamer: &mut Streamer,
    renderer: &Renderer,
    done: impl Fn(&Streamer) -> bool,
) -> anyhow::Result<Duration> {
    let t0 = Instant::now();
    while !done(streamer) {
        if streamer.receive(renderer) == 0 {
            std::thread::sleep(Duration::from_millis(1));
        }
        if t0.elapsed() > Duration::from_secs(600) {
            return Err(anyhow!("the view did not load within 10 minutes"));
        }
    }
    Ok(t0.elapsed())
}

/// `--bench-edit`: edit-to-first-new-chunk and edit-to-complete-view latencies.
fn bench_edit(
    args: &Args,
    world: World,
    (assets, sky): (&Assets, Option<&SkyboxFaces>),
    edits: u32,
) -> anyhow::Result<()> {
    let world = Arc::new(world);
    let renderer = renderer_with(assets, sky)?;
    let threads =
        std::thread::available_parallelism().map_or(2, |n| n.get().saturating_sub(1).max(1));
    let camera = start_camera(args, &world, -8.0);
    println!(
        "{edits} edits at a {:.0} m view on {} workers ({})",
        args.view_distance,
        threads,
        renderer.adapter_info().name
    );
    for erosion in [false, true] {
        let settings = StreamSettings {
            erosion,
            uploads_per_frame: usize::MAX,
            ..stream_settings(args, false)
        };
        let mut streamer =
            Streamer::with_ground(world.clone(), settings, threads, assets.ground.clone());
        streamer.update(&camera);
        wait_for(&mut streamer, &renderer, Streamer::settled)?;
        let mut editor = landform_view::editor::Editor::new(world.config().clone(), None);
        let (mut first, mut complete) = (Vec::new(), Vec::new());
        for i in 0..edits {
            let b = i as usize % editor.draft.biomes.len();
            editor.draft.biomes[b].height_multiplier *= if i % 2 == 0 { 1.1 } else { 0.95 };
            let t0 = Instant::now();
            let Some(edited) = editor.commit() else {
                return Err(anyhow!("edit {i} refused: {:?}", editor.error()));
            };
            streamer.set_world(edited, assets.ground.clone());
            streamer.update(&camera);
            wait_for(&mut streamer, &renderer, |s| s.fresh_uploads() > 0)?;
            first.push(t0.elapsed());
            wait_for(&mut streamer, &renderer, Streamer::settled)?;
            complete.push(t0.elapsed());
        }
        let (first, complete) = (
            sorted_ms(first.into_iter()),
            sorted_ms(complete.into_iter()),
        );
        println!(
            "erosion {}: edit to first new chunk p50 {:.0} ms (max {:.0}); to complete view p50 {:.0} ms (max {:.0})",
            if erosion { "on " } else { "off" },
            percentile(&first, 0.5),
            first.last().copied().unwrap_or(0.0),
            percentile(&complete, 0.5),
            complete.last().copied().unwrap_or(0.0),
        );
    }
    Ok(())
}

fn explore(
    args: &Args,
    world: World,
    (assets, sky): (Assets, Option<SkyboxFaces>),
    declared: bool,
) -> anyhow::Result<()> {
    let world = Arc::new(world);
    let camera = start_camera(args, &world, -12.0);
    let look = look(args, &world);
    let settings = stream_settings(args, declared);
    landform_view::app::App::new(world, camera, look, settings)
        .with_skybox(sky)
        .with_time_of_day(args.time)
        .with_assets(assets)
        .with_vegetation(vegetation(args))
        .with_config_path(args.config.clone())
        .run()
}

fn main() -> ExitCode {
    let mut args = match Args::try_parse() {
        Ok(args) => args,
        Err(e) => return landform_cli::messages::parse_failure(&e, "landform-view"),
    };
    // A bad config or skybox is the user's input (exit code 2); a failing GPU or window is
    // not (1).
    let loaded = load_world(&args).and_then(|(world, declared)| {
        let sky = skybox(&args)?;
        let assets = assets(&args, &world);
        resolve_walk_in(&mut args, &world, declared, &assets)?;
        Ok((world, declared, assets, sky))
    });
    let result = match loaded {
        Err(e) => Err((2, e)),
        Ok((world, declared, assets, sky)) => {
            let inputs = (&assets, sky.as_ref());
            match (&args.screenshot, args.bench_frames, args.bench_edit) {
                (_, _, Some(edits)) => bench_edit(&args, world, inputs, edits),
                (_, Some(frames), None) => bench_frames(&args, world, inputs, declared, frames),
                (Some(path), None, None) => {
                    screenshot(&args, world, (assets, sky.as_ref()), declared, path)
                }
                (None, None, None) => explore(&args, world, (assets, sky), declared),
            }
            .map_err(|e| (1, e))
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err((code, e)) => {
            // One line, however many the graphics stack's message has.
            let text = format!("{e:#}");
            let words: Vec<&str> = text
                .lines()
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .collect();
            eprintln!("error: {}", words.join(" "));
            ExitCode::from(code)
        }
    }
}
