//! The real renderer draws offscreen (on Mesa's lavapipe where there is no GPU) and the tests
//! check the pictures. Without any adapter they say so and skip, unless
//! `LANDFORM_REQUIRE_GPU=1` (set by `.ci/run`), which makes a missing adapter a failure.

use std::sync::Arc;
use std::time::{Duration, Instant};

use landform::mesh::ColorMode;
use landform::{World, WorldConfig};
use landform_view::camera::Camera;
use landform_view::ground::GroundLayers;
use landform_view::renderer::{instance_with, project, Look, Renderer};
use landform_view::streaming::{StreamSettings, Streamer};

pub const SIZE: (u32, u32) = (160, 90);

pub fn renderer() -> Option<Renderer> {
    // Pictures are compared across runs: pin the backend (Vulkan and GL differ in a few pixels)
    // unless WGPU_BACKEND names one.
    let backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::VULKAN);
    match Renderer::new(&instance_with(backends), None) {
        Ok(mut r) => {
            // The default world's ground layers, as `Streamer::new` paints them.
            r.set_ground(&GroundLayers::new(&world(), None).0);
            Some(r)
        }
        Err(e) if std::env::var("LANDFORM_REQUIRE_GPU").as_deref() == Ok("1") => {
            panic!("a graphics adapter is required: {e}")
        }
        Err(e) => {
            eprintln!("SKIPPED: {e}");
            None
        }
    }
}

pub fn world() -> Arc<World> {
    Arc::new(World::new(&WorldConfig::preset("default").unwrap()).unwrap())
}

/// A camera 150 m above the origin's ground, looking north and a little down.
fn camera(world: &World) -> Camera {
    Camera::new(
        [0.0, f64::from(world.height_at(0.0, 0.0)) + 150.0, 0.0],
        0.0,
        -10.0,
    )
}

fn frame(r: &Renderer, world: &Arc<World>, settings: StreamSettings, look: &Look) -> Vec<[u8; 4]> {
    let mut s = Streamer::new(
        world.clone(),
        StreamSettings {
            uploads_per_frame: usize::MAX,
            ..settings
        },
        2,
    );
    let cam = camera(world);
    s.update(&cam);
    let deadline = Instant::now() + Duration::from_secs(300);
    while !s.settled() {
        if s.receive(r) == 0 {
            std::thread::sleep(Duration::from_millis(2));
        }
        assert!(Instant::now() < deadline, "chunks did not load");
    }
    assert!(s.errors().is_empty(), "{:?}", s.errors());
    let (pixels, stats) = r.render_to_image(SIZE, &cam, look, s.meshes()).unwrap();
    assert!(stats.draw_calls > 0 && stats.culled > 0, "{stats:?}");
    pixels
        .chunks_exact(4)
        .map(|p| [p[0], p[1], p[2], p[3]])
        .collect()
}

fn at(img: &[[u8; 4]], x: u32, y: u32) -> [u8; 4] {
    img[(y * SIZE.0 + x) as usize]
}

pub fn distance(a: [u8; 4], b: [u8; 4]) -> f32 {
    (0..3)
        .map(|k| (f32::from(a[k]) - f32::from(b[k])).powi(2))
        .sum::<f32>()
        .sqrt()
}

pub fn mean_difference(a: &[[u8; 4]], b: &[[u8; 4]]) -> f32 {
    a.iter().zip(b).map(|(p, q)| distance(*p, *q)).sum::<f32>() / a.len() as f32
}

fn settings() -> StreamSettings {
    StreamSettings {
        view_distance: 2500.0,
        ..StreamSettings::default()
    }
}

#[test]
fn sky_above_terrain_below_and_fog_towards_the_sky() {
    let Some(r) = renderer() else { return };
    let w = world();
    let look = Look::default();
    let img = frame(&r, &w, settings(), &look);
    let top = at(&img, SIZE.0 / 2, 2);
    assert!(
        top[2] > top[0] && top[2] > 150,
        "the top is blue sky: {top:?}"
    );
    let bottom = at(&img, SIZE.0 / 2, SIZE.1 - 2);
    assert!(
        distance(top, bottom) > 30.0,
        "terrain below differs from the sky: {top:?} {bottom:?}"
    );
    assert!(img.iter().all(|p| p[3] == 255), "opaque");

    // Fog: distant ground (just below the horizon) is nearer the colour of the air ahead than
    // without fog, and fog changes it more than it changes near ground.
    let air = look.daylight().sky(glam::Vec3::new(0.0, 0.12, -1.0));
    let horizon = air.map(|c| (c.powf(1.0 / 2.2) * 255.0) as u8);
    let horizon = [horizon[0], horizon[1], horizon[2], 255];
    // Pixels of ground 300 m and 2200 m ahead of the camera.
    let cam = camera(&w);
    let pixel = |img: &[[u8; 4]], z: f64| {
        let ground = glam::DVec3::new(0.0, f64::from(w.height_at(0.0, z)), z);
        let (x, y) = project(&cam, SIZE, look.far, ground).expect("ahead of the camera");
        at(img, x as u32, (y as u32).min(SIZE.1 - 1))
    };
    let (near, far) = (pixel(&img, -300.0), pixel(&img, -2200.0));
    let clear = frame(
        &r,
        &w,
        settings(),
        &Look {
            fog_density: 0.0,
            ..look
        },
    );
    let (near_clear, far_clear) = (pixel(&clear, -300.0), pixel(&clear, -2200.0));
    assert!(
        distance(far, horizon) < distance(far_clear, horizon),
        "fog {far:?} clear {far_clear:?}"
    );
    assert!(
        distance(far, far_clear) > distance(near, near_clear) + 10.0,
        "fog changes far ground more than near: far {far:?} from {far_clear:?}, near {near:?} \
         from {near_clear:?} (air {horizon:?})"
    );
    image::RgbaImage::from_raw(SIZE.0, SIZE.1, img.iter().flatten().copied().collect())
        .unwrap()
        .save(std::env::temp_dir().join("landform-view-test.png"))
        .unwrap();
}

#[test]
fn each_colour_mode_changes_the_picture() {
    let Some(r) = renderer() else { return };
    let w = world();
    let look = Look {
        textured: false,
        ..Look::default()
    };
    let mut frames: Vec<(String, Vec<[u8; 4]>)> = ColorMode::ALL
        .iter()
        .map(|&m| {
            (
                m.name().to_string(),
                frame(
                    &r,
                    &w,
                    StreamSettings {
                        color_mode: m,
                        ..settings()
                    },
                    &look,
                ),
            )
        })
        .collect();
    frames.push((
        "textured".into(),
        frame(&r, &w, settings(), &Look::default()),
    ));
    for (i, (ma, a)) in frames.iter().enumerate() {
        for (mb, b) in &frames[i + 1..] {
            let d = mean_difference(a, b);
            assert!(d > 0.5, "{ma} and {mb} look the same ({d})");
        }
    }
}

#[test]
fn moving_the_sun_changes_the_lighting() {
    let Some(r) = renderer() else { return };
    let w = world();
    let morning = frame(
        &r,
        &w,
        settings(),
        &Look {
            sun_azimuth: 90.0,
            sun_elevation: 20.0,
            ..Look::default()
        },
    );
    let evening = frame(
        &r,
        &w,
        settings(),
        &Look {
            sun_azimuth: 270.0,
            sun_elevation: 20.0,
            ..Look::default()
        },
    );
    let d = mean_difference(&morning, &evening);
    assert!(d > 2.0, "the sun moved but the picture did not ({d})");
}

#[test]
fn chunks_that_fail_are_reported_and_the_viewer_goes_on() {
    let Some(r) = renderer() else { return };
    let w = world();
    // Beyond the coordinates the noise supports: every chunk fails with a clear error.
    let cam = Camera::new([2.0e9, 100.0, 0.0], 0.0, 0.0);
    let mut s = Streamer::new(
        w.clone(),
        StreamSettings {
            view_distance: 600.0,
            uploads_per_frame: usize::MAX,
            ..StreamSettings::default()
        },
        2,
    );
    s.update(&cam);
    let deadline = Instant::now() + Duration::from_secs(60);
    while !s.settled() {
        s.receive(&r);
        std::thread::sleep(Duration::from_millis(2));
        assert!(Instant::now() < deadline);
    }
    assert!(!s.errors().is_empty());
    assert!(s.errors()[0].contains("origin"), "{}", s.errors()[0]);
    let (pixels, stats) = r
        .render_to_image(SIZE, &cam, &Look::default(), s.meshes())
        .unwrap();
    assert_eq!(stats.draw_calls, 0);
    assert_eq!(
        pixels.len(),
        (SIZE.0 * SIZE.1 * 4) as usize,
        "the sky still draws"
    );
}

pub fn view_bin(args: &[&str]) -> std::process::Output {
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_landform-view"));
    if std::env::var_os("WGPU_BACKEND").is_none() {
        cmd.env("WGPU_BACKEND", "vulkan");
    }
    cmd.args(args).output().unwrap()
}

/// A bad flag or value is one line of error (a newline in the value escaped), then clap's
/// usage or hint on lines of their own, and exit code 2, as `landform` prints them.
#[test]
fn a_bad_argument_is_one_line_of_error() {
    for (args, usage) in [(&["--size", "1\n2"][..], false), (&["--bogus"][..], true)] {
        let o = view_bin(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        let lines: Vec<&str> = err.lines().collect();
        assert!(lines[0].starts_with("error: "), "{args:?}: {err}");
        assert!(!lines[0].contains("For more information"), "{err}");
        assert_eq!(lines[0].contains("\\n"), args.len() == 2, "{err}");
        assert_eq!(lines.iter().filter(|l| l.starts_with("error")).count(), 1);
        assert_eq!(
            lines.iter().any(|l| l.starts_with("Usage: landform-view")),
            usage,
            "{err}"
        );
        assert!(lines.iter().any(|l| l.starts_with("For more information")));
    }
}

/// Bad values of the light's flags are named, with exit code 2, before any work.
#[test]
fn bad_light_flags_are_refused() {
    for (args, named) in [
        (&["--time", "25:00"][..], "25:00"),
        (&["--time", "noon"][..], "noon"),
        (&["--turbidity", "20"][..], "between 1.7 and 10"),
        (&["--shadows", "maybe"][..], "maybe"),
        (&["--time", "12:00", "--sun", "90,10"][..], "--sun"),
    ] {
        let o = view_bin(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.starts_with("error: ") && err.contains(named),
            "{args:?}: {err}"
        );
    }
}

/// A broken or missing skybox face is the user's input: exit code 2 naming the face, before
/// any window, device or picture.
#[test]
fn a_broken_skybox_is_refused_before_any_work() {
    let dir = std::env::temp_dir().join(format!("landform-bad-sky-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let shot = dir.join("shot.png");
    std::fs::write(dir.join("px.png"), b"not a png").unwrap();
    for (sky, named) in [(dir.clone(), "px.png"), (dir.join("none"), "no face `px`")] {
        let o = view_bin(&[
            "--skybox",
            sky.to_str().unwrap(),
            "--screenshot",
            shot.to_str().unwrap(),
            "--size",
            "64x64",
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains("--skybox") && err.contains(named), "{err}");
        assert!(!shot.exists());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn screenshot_and_bench_frames_from_the_command_line() {
    if renderer().is_none() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("landform-view-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let shot = dir.join("shot.png");
    let o = view_bin(&[
        "--screenshot",
        shot.to_str().unwrap(),
        "--size",
        "200x120",
        "--camera",
        "500,300,-200,45,-15",
        "--color-mode",
        "height-bands",
        "--view-distance",
        "1500",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = image::open(&shot).unwrap();
    assert_eq!((img.width(), img.height()), (200, 120));
    let o = view_bin(&[
        "--bench-frames",
        "8",
        "--size",
        "96x54",
        "--view-distance",
        "1200",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    for line in [
        "vegetation on, shadows on  : frame ms p50",
        "vegetation off, shadows on : frame ms p50",
        "vegetation on, shadows off : frame ms p50",
        "shadows cost",
        "fully eroded",
        "eroded p50",
    ] {
        assert!(out.contains(line), "{line:?} missing from {out}");
    }
    let o = view_bin(&[
        "--screenshot",
        shot.to_str().unwrap(),
        "--color-mode",
        "rainbow",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("rainbow"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The water plane lies at the world's sea level: over the islands' sea (0 m) the view down
/// is water; with the sea lowered below the sea floor the same view shows the ground.
#[test]
fn the_water_plane_follows_the_sea_level() {
    if renderer().is_none() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("landform-view-sea-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let shot = |name: &str, extra: &[&str]| {
        let path = dir.join(name);
        let mut args = vec![
            "--preset",
            "islands",
            "--screenshot",
            path.to_str().unwrap(),
            "--size",
            "160x90",
            "--camera",
            "1900,80,480,0,-70",
            "--vegetation",
            "off",
            "--erosion",
            "off",
            "--view-distance",
            "1500",
        ];
        args.extend_from_slice(extra);
        let o = view_bin(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        image::open(&path).unwrap().to_rgba8()
    };
    let sea = shot("sea.png", &[]);
    let dry = shot("dry.png", &["--set", "sea_level=-1000"]);
    let watery = |img: &image::RgbaImage| {
        img.pixels()
            .filter(|p| p.0[2] > p.0[0] + 25 && p.0[2] > p.0[1])
            .count()
    };
    let (w, d) = (watery(&sea), watery(&dry));
    let all = (sea.width() * sea.height()) as usize;
    assert!(w > all / 2, "{w} of {all} pixels are water over the sea");
    assert!(
        d < all / 10,
        "{d} of {all} pixels look like water without it"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_skybox_replaces_the_procedural_sky() {
    let Some(mut r) = renderer() else { return };
    let dir = std::env::temp_dir().join(format!("landform-skybox-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, rgb) in [
        ("px", [0, 255, 0]),
        ("nx", [0, 255, 0]),
        ("py", [255, 0, 0]),
        ("ny", [0, 255, 0]),
        ("pz", [0, 255, 0]),
        ("nz", [0, 0, 255]),
    ] {
        image::RgbImage::from_pixel(8, 8, image::Rgb(rgb))
            .save(dir.join(format!("{name}.png")))
            .unwrap();
    }
    r.load_skybox(&dir).unwrap();
    let look = Look {
        sun_elevation: -30.0,
        ..Look::default()
    };
    let up = Camera::new([0.0, 5000.0, 0.0], 0.0, 89.0);
    let (img, _) = r.render_to_image(SIZE, &up, &look, []).unwrap();
    let centre = |img: &[u8]| {
        let i = ((SIZE.1 / 2 * SIZE.0 + SIZE.0 / 2) * 4) as usize;
        [img[i], img[i + 1], img[i + 2]]
    };
    assert_eq!(centre(&img), [255, 0, 0], "looking up sees +Y");
    let north = Camera::new([0.0, 5000.0, 0.0], 0.0, 0.0);
    let (img, _) = r.render_to_image(SIZE, &north, &look, []).unwrap();
    assert_eq!(centre(&img), [0, 0, 255], "looking north (-Z) sees -Z");
    std::fs::remove_file(dir.join("nz.png")).unwrap();
    let err = r.load_skybox(&dir).unwrap_err();
    assert!(err.contains("nz"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_same_frame_renders_to_the_same_pixels() {
    let Some(r) = renderer() else { return };
    let w = world();
    let a = frame(&r, &w, settings(), &Look::default());
    let b = frame(&r, &w, settings(), &Look::default());
    assert!(a == b, "two renders of one view differ");
}

/// Issue 12 (26): the window destroyed under the explorer (a crashed window manager, a closed
/// remote session: `xdotool windowclose`) ends it with one line of error and exit code 1, not a
/// panic. Runs the real binary in a window under Xvfb; skipped where Xvfb or xdotool is missing
/// unless `LANDFORM_REQUIRE_GPU=1` (`.ci/run` installs both).
#[test]
fn a_destroyed_window_ends_the_explorer_with_a_message() {
    use std::process::{Command, Stdio};
    let have = |tool: &str| {
        Command::new("sh")
            .args(["-c", &format!("command -v {tool}")])
            .output()
            .is_ok_and(|o| o.status.success())
    };
    if !(have("Xvfb") && have("xdotool")) {
        assert!(
            std::env::var("LANDFORM_REQUIRE_GPU").as_deref() != Ok("1"),
            "Xvfb and xdotool are required"
        );
        eprintln!("SKIPPED: Xvfb or xdotool is missing");
        return;
    }
    /// Kills its process when dropped, so that a failed assertion leaves no Xvfb behind.
    struct KillOnDrop(std::process::Child);
    impl Drop for KillOnDrop {
        fn drop(&mut self) {
            let _ = self.0.kill();
            let _ = self.0.wait();
        }
    }
    let display = format!(":{}", 90 + std::process::id() % 9);
    let xvfb = KillOnDrop(
        Command::new("Xvfb")
            .args([display.as_str(), "-screen", "0", "640x480x24"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("start Xvfb"),
    );
    std::thread::sleep(Duration::from_secs(2));
    let runtime = std::env::temp_dir().join(format!("landform-xdg-{}", std::process::id()));
    std::fs::create_dir_all(&runtime).unwrap();
    let mut view = Command::new(env!("CARGO_BIN_EXE_landform-view"))
        .env("DISPLAY", &display)
        .env("WGPU_BACKEND", "vulkan")
        .env("XDG_RUNTIME_DIR", &runtime)
        .args(["--view-distance", "600"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start landform-view");
    // Its messages are read as they come: a pipe nobody reads would stall it once full.
    let mut pipe = view.stderr.take().expect("piped stderr");
    let messages = std::thread::Builder::new()
        .name("explorer-stderr".into())
        .spawn(move || {
            let mut text = String::new();
            let _ = std::io::Read::read_to_string(&mut pipe, &mut text);
            text
        })
        .expect("spawn the reader");
    let find = || {
        Command::new("xdotool")
            .env("DISPLAY", &display)
            .args(["search", "--name", "landform-view"])
            .output()
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
            .unwrap_or_default()
    };
    let deadline = Instant::now() + Duration::from_secs(240);
    let mut window = String::new();
    while window.is_empty() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(500));
        window = find();
    }
    if window.is_empty() {
        let _ = view.kill();
        let _ = view.wait();
        let err = messages.join().unwrap();
        panic!("the explorer's window never appeared: {err}");
    }
    // Let it draw a few frames, then destroy the window under it.
    std::thread::sleep(Duration::from_secs(3));
    let closed = Command::new("xdotool")
        .env("DISPLAY", &display)
        .args(["windowclose", window.lines().next().unwrap()])
        .status()
        .expect("run xdotool");
    assert!(closed.success());
    let mut status = None;
    while status.is_none() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(200));
        status = view.try_wait().unwrap();
    }
    if status.is_none() {
        let _ = view.kill();
    }
    drop(xvfb);
    let _ = std::fs::remove_dir_all(&runtime);
    let code = view.wait().unwrap().code();
    let err = messages.join().unwrap();
    assert!(status.is_some(), "the explorer did not stop: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(code, Some(1), "{err}");
    assert_eq!(
        err.lines().filter(|l| l.starts_with("error")).count(),
        1,
        "{err}"
    );
}
