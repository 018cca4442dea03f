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
use landform_view::camera::Camera;
use landform_view::renderer::{instance, Look, Renderer};
use landform_view::streaming::{StreamSettings, Streamer};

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
    /// Render one frame offscreen to this PNG once every chunk in view is loaded, and exit.
    #[arg(long, value_name = "PNG")]
    screenshot: Option<PathBuf>,
    /// Image size `WxH`.
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    size: (u32, u32),
    /// Camera `x,y,z,yaw,pitch` (metres, degrees). By default above the origin, looking north.
    #[arg(long, value_parser = parse_camera, allow_hyphen_values = true)]
    camera: Option<[f64; 5]>,
    /// Vertex colours.
    #[arg(long, default_value = "biome-blend", value_parser = options::parse_color_mode)]
    color_mode: ColorMode,
    /// Fog density per metre.
    #[arg(long, default_value_t = 0.00035)]
    fog: f32,
    /// Sun `azimuth,elevation` in degrees.
    #[arg(long, default_value = "135,35", value_parser = parse_pair, allow_hyphen_values = true)]
    sun: (f32, f32),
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
    /// Fly a fixed path for N frames offscreen (80 m/s north, 60 simulated frames a second) and
    /// print frame-time percentiles, chunk latency, triangles and draw calls.
    #[arg(long, value_name = "N")]
    bench_frames: Option<u32>,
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

fn load_world(args: &Args) -> anyhow::Result<World> {
    let config = WorldSource {
        config: args.config.clone(),
        preset: args.preset.clone(),
        seed: args.seed,
    }
    .load()?;
    World::new(&config).map_err(|e| anyhow!("config: {e}"))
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

/// Fog, sun and shading from the flags.
fn look(args: &Args) -> Look {
    Look {
        fog_density: args.fog,
        sun_azimuth: args.sun.0,
        sun_elevation: args.sun.1,
        flat: args.flat,
        ..Look::default()
    }
}

/// Streaming from the flags.
fn stream_settings(args: &Args) -> StreamSettings {
    StreamSettings {
        view_distance: args.view_distance,
        color_mode: args.color_mode,
        flat: args.flat,
        ..StreamSettings::default()
    }
}

fn screenshot(args: &Args, world: World, path: &std::path::Path) -> anyhow::Result<()> {
    let world = Arc::new(world);
    let camera = start_camera(args, &world, -12.0);
    let look = look(args);
    let mut renderer = Renderer::new(&instance(), None)?;
    if let Some(dir) = &args.skybox {
        renderer
            .load_skybox(dir)
            .map_err(|e| anyhow!("--skybox {e}"))?;
    }
    let settings = StreamSettings {
        uploads_per_frame: usize::MAX,
        ..stream_settings(args)
    };
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let mut streamer = Streamer::new(world, settings, threads);
    let deadline = Instant::now() + Duration::from_secs(600);
    streamer.update(&camera);
    while !streamer.settled() {
        if streamer.receive(&renderer) == 0 {
            std::thread::sleep(Duration::from_millis(2));
        }
        if Instant::now() > deadline {
            return Err(anyhow!("chunks did not finish loading within 10 minutes"));
        }
    }
    if let Some(e) = streamer.errors().first() {
        return Err(anyhow!("{e}"));
    }
    let (pixels, stats) = renderer.render_to_image(args.size, &camera, &look, streamer.meshes())?;
    let img = image::RgbaImage::from_raw(args.size.0, args.size.1, pixels).expect("sized buffer");
    img.save(path)
        .with_context(|| format!("{}: cannot write", path.display()))?;
    eprintln!(
        "{}: {}x{}, {} chunks, {} draw calls, {} triangles, {} culled, adapter {} ({:?})",
        path.display(),
        args.size.0,
        args.size.1,
        streamer.counts().0,
        stats.draw_calls,
        stats.triangles,
        stats.culled,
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

fn bench_frames(args: &Args, world: World, frames: u32) -> anyhow::Result<()> {
    let world = Arc::new(world);
    let start = start_camera(args, &world, -8.0);
    let look = look(args);
    let renderer = Renderer::new(&instance(), None)?;
    let settings = stream_settings(args);
    let threads =
        std::thread::available_parallelism().map_or(2, |n| n.get().saturating_sub(1).max(1));
    let mut streamer = Streamer::new(world.clone(), settings, threads);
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
    let (mut times, mut tris, mut calls) = (Vec::new(), Vec::new(), Vec::new());
    let mut camera = start;
    for f in 0..frames {
        let t0 = Instant::now();
        camera.position = start.position + glam::DVec3::new(0.0, 0.0, -80.0 * f64::from(f) / 60.0);
        let ground = f64::from(world.height_at(camera.position.x, camera.position.z));
        camera.position.y = camera.position.y.max(ground + 30.0);
        streamer.update(&camera);
        streamer.receive(&renderer);
        let stats = renderer.render(&view, args.size, &camera, &look, streamer.meshes());
        renderer
            .device()
            .poll(wgpu::PollType::wait_indefinitely())?;
        times.push(t0.elapsed().as_secs_f64() * 1e3);
        tris.push(stats.triangles);
        calls.push(stats.draw_calls);
    }
    let mut sorted = times.clone();
    sorted.sort_by(f64::total_cmp);
    let mut lat: Vec<f64> = streamer
        .latencies()
        .iter()
        .map(|d| d.as_secs_f64() * 1e3)
        .collect();
    lat.sort_by(f64::total_cmp);
    let max_tris = tris.iter().copied().max().unwrap_or(0);
    let mean_tris = tris.iter().sum::<u64>() as f64 / tris.len().max(1) as f64;
    println!(
        "{frames} frames at {}x{} on {} ({:?}), view distance {:.0} m",
        args.size.0,
        args.size.1,
        renderer.adapter_info().name,
        renderer.adapter_info().backend,
        args.view_distance
    );
    println!(
        "frame time ms: p50 {:.2}  p90 {:.2}  p99 {:.2}  max {:.2}",
        percentile(&sorted, 0.5),
        percentile(&sorted, 0.9),
        percentile(&sorted, 0.99),
        sorted.last().copied().unwrap_or(0.0)
    );
    println!(
        "chunk latency ms (request to upload, {} chunks): p50 {:.1}  p90 {:.1}  max {:.1}",
        lat.len(),
        percentile(&lat, 0.5),
        percentile(&lat, 0.9),
        lat.last().copied().unwrap_or(0.0)
    );
    println!(
        "triangles drawn: mean {mean_tris:.0}, max {max_tris}; draw calls: mean {:.1}, max {}",
        calls.iter().map(|&c| f64::from(c)).sum::<f64>() / calls.len().max(1) as f64,
        calls.iter().copied().max().unwrap_or(0)
    );
    Ok(())
}

fn explore(args: &Args, world: World) -> anyhow::Result<()> {
    let world = Arc::new(world);
    let camera = start_camera(args, &world, -12.0);
    let look = look(args);
    let settings = stream_settings(args);
    landform_view::app::App::new(world, camera, look, settings)
        .with_skybox(args.skybox.clone())
        .run()
}

fn main() -> ExitCode {
    let args = Args::parse();
    // A bad config is the user's input (exit code 2); a failing GPU or window is not (1).
    let result = match load_world(&args) {
        Err(e) => Err((2, e)),
        Ok(world) => match (&args.screenshot, args.bench_frames) {
            (_, Some(frames)) => bench_frames(&args, world, frames),
            (Some(path), None) => screenshot(&args, world, path),
            (None, None) => explore(&args, world),
        }
        .map_err(|e| (1, e)),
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
