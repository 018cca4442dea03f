//! The editor's panels and the minimap driven by pointer input, frame by frame, as a user
//! drives them: the curve editor's add, delete and drag; a refused value shown under its own
//! field, scrolled into view; the minimap's picture, readout and click to move.

use std::sync::Arc;

use egui::epaint::{ClippedShape, ImageData, Shape};
use egui::{Event, Modifiers, PointerButton, Pos2, RawInput, Rect, Vec2};
use landform::{World, WorldConfig};
use landform_view::editor::Editor;
use landform_view::minimap::Minimap;
use landform_view::panels::{curve_ui, world_panel, Action, PanelState};

/// A text drawn in a frame: its string, its rectangle and the clip rectangle it was drawn in.
#[derive(Debug, Clone)]
struct Text {
    text: String,
    rect: Rect,
    clip: Rect,
}

fn texts(shapes: &[ClippedShape]) -> Vec<Text> {
    fn walk(shape: &Shape, clip: Rect, out: &mut Vec<Text>) {
        match shape {
            Shape::Text(t) => out.push(Text {
                text: t.galley.text().to_string(),
                rect: t.visual_bounding_rect(),
                clip,
            }),
            Shape::Vec(v) => v.iter().for_each(|s| walk(s, clip, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    for s in shapes {
        walk(&s.shape, s.clip_rect, &mut out);
    }
    out
}

/// Frames of one egui context, the widgets drawn in an area at the screen's top left corner.
struct Frames {
    ctx: egui::Context,
    time: f64,
}

/// What a frame drew.
struct Drawn {
    texts: Vec<Text>,
    /// Colour images uploaded this frame.
    images: Vec<egui::ColorImage>,
}

impl Frames {
    fn new() -> Self {
        Self {
            ctx: egui::Context::default(),
            time: 0.0,
        }
    }

    fn run(&mut self, events: Vec<Event>, mut widgets: impl FnMut(&mut egui::Ui)) -> Drawn {
        self.time += 1.0 / 60.0;
        let input = RawInput {
            events,
            time: Some(self.time),
            screen_rect: Some(Rect::from_min_size(Pos2::ZERO, Vec2::new(1600.0, 1200.0))),
            ..RawInput::default()
        };
        let mut output = self.ctx.run_pass(input, |ctx| {
            egui::Area::new(egui::Id::unique("test"))
                .fixed_pos(Pos2::ZERO)
                .show(ctx, |ui| widgets(ui));
        });
        let images = output
            .textures_delta
            .set
            .values()
            .flat_map(|deltas| deltas.iter())
            .map(|delta| match &delta.image {
                ImageData::Color(image) => (**image).clone(),
            })
            .collect();
        output.textures_delta.clear();
        Drawn {
            texts: texts(&output.shapes),
            images,
        }
    }
}

fn button(pos: Pos2, button: PointerButton, pressed: bool) -> Event {
    Event::PointerButton {
        pos,
        button,
        pressed,
        modifiers: Modifiers::NONE,
    }
}

/// A click of `which` at `pos`, over three frames.
fn click(
    frames: &mut Frames,
    pos: Pos2,
    which: PointerButton,
    widgets: &mut dyn FnMut(&mut egui::Ui),
) {
    frames.run(vec![Event::PointerMoved(pos)], &mut *widgets);
    frames.run(vec![button(pos, which, true)], &mut *widgets);
    frames.run(vec![button(pos, which, false)], &mut *widgets);
}

#[test]
fn the_curve_editor_adds_deletes_and_drags_keys() {
    // The editor's 220 x 130 point square sits at the area's corner: key (x, y) is drawn at
    // (220 x, 130 (1 - y)).
    let at = |x: f32, y: f32| Pos2::new(220.0 * x, 130.0 * (1.0 - y));
    let mut keys = vec![[0.0, 0.0], [1.0, 1.0]];
    let mut frames = Frames::new();
    frames.run(vec![], |ui| curve_ui(ui, &mut keys));

    let centre = at(0.5, 0.25);
    let mut draw = |ui: &mut egui::Ui| curve_ui(ui, &mut keys);
    frames.run(vec![Event::PointerMoved(centre)], &mut draw);
    for pressed in [true, false, true, false] {
        frames.run(
            vec![button(centre, PointerButton::Primary, pressed)],
            &mut draw,
        );
    }
    assert_eq!(keys.len(), 3, "a double click adds a key: {keys:?}");
    let added = keys[1];
    assert!(
        (added[0] - 0.5).abs() < 0.01 && (added[1] - 0.25).abs() < 0.01,
        "the key lies under the pointer: {keys:?}"
    );

    // Drag the new key up and to the right.
    let to = at(0.7, 0.6);
    let mut draw = |ui: &mut egui::Ui| curve_ui(ui, &mut keys);
    frames.run(vec![Event::PointerMoved(centre)], &mut draw);
    frames.run(
        vec![button(centre, PointerButton::Primary, true)],
        &mut draw,
    );
    frames.run(vec![Event::PointerMoved(centre.lerp(to, 0.5))], &mut draw);
    frames.run(vec![Event::PointerMoved(to)], &mut draw);
    frames.run(vec![button(to, PointerButton::Primary, false)], &mut draw);
    assert_eq!(keys.len(), 3);
    assert!(
        (keys[1][0] - 0.7).abs() < 0.01 && (keys[1][1] - 0.6).abs() < 0.01,
        "the dragged key follows the pointer: {keys:?}"
    );

    // A right click deletes it; the last two keys stay whatever is clicked.
    click(&mut frames, to, PointerButton::Secondary, &mut |ui| {
        curve_ui(ui, &mut keys)
    });
    assert_eq!(
        keys,
        vec![[0.0, 0.0], [1.0, 1.0]],
        "a right click deletes a key"
    );
    click(
        &mut frames,
        at(0.0, 0.0),
        PointerButton::Secondary,
        &mut |ui| {
            curve_ui(ui, &mut keys);
        },
    );
    assert_eq!(keys.len(), 2, "a curve keeps two keys");
}

#[test]
fn a_refused_value_is_shown_under_its_own_field_in_view() {
    let mut e = Editor::new(WorldConfig::preset("default").unwrap(), None);
    let last = e.draft.biomes.len() - 1;
    e.draft.biomes[last].noise.octaves = 0;
    assert!(e.commit().is_none(), "octaves 0 is refused");
    let (field, message) = e
        .refused_field()
        .map(|(f, m)| (f.to_string(), m.to_string()))
        .unwrap();
    assert_eq!(field, format!("biome[{last}].noise.octaves"));

    let mut state = PanelState::default();
    let mut frames = Frames::new();
    let mut drawn = None;
    // The refusal opens the biome and its noise section and scrolls to the message while they
    // open.
    for _ in 0..24 {
        drawn = Some(frames.run(vec![], |ui| {
            assert_eq!(world_panel(ui, &mut e, &mut state), Action::None);
        }));
    }
    let texts = drawn.unwrap().texts;
    assert!(
        texts.iter().any(|t| t.text.contains(&field)),
        "the panel's head names the field"
    );
    let note = texts.iter().find(|t| t.text == message).unwrap_or_else(|| {
        panic!(
            "{message:?} is drawn; drawn: {:?}",
            texts.iter().map(|t| &t.text).collect::<Vec<_>>()
        )
    });
    assert!(
        note.clip.intersects(note.rect),
        "the message is scrolled into view: {:?} in {:?}",
        note.rect,
        note.clip
    );
    // Its field's label is the "octaves" just above it (only that noise section is open).
    let labels: Vec<&Text> = texts.iter().filter(|t| t.text == "octaves").collect();
    assert_eq!(labels.len(), 1, "one noise section is open");
    let gap = note.rect.top() - labels[0].rect.bottom();
    assert!(
        (0.0..30.0).contains(&gap) && note.rect.left() > labels[0].rect.right(),
        "the message sits under its field: label {:?}, message {:?}",
        labels[0].rect,
        note.rect
    );

    // Fixed, the message goes.
    e.draft.biomes[last].noise.octaves = 4;
    assert!(e.commit().is_some());
    let texts = frames
        .run(vec![], |ui| {
            world_panel(ui, &mut e, &mut state);
        })
        .texts;
    assert!(!texts
        .iter()
        .any(|t| t.text == message || t.text.contains("not applied")));
}

#[test]
fn the_minimap_shows_the_world_reads_it_out_and_moves_the_camera() {
    let world = Arc::new(World::new(&WorldConfig::preset("default").unwrap()).unwrap());
    let mut map = Minimap::default();
    let camera = (1000.0, -2000.0);
    let mut frames = Frames::new();
    let mut goto = None;
    let first = frames.run(vec![], |ui| {
        goto = map.ui(ui, &world, camera, 0.0);
    });
    // An area's first frame only measures it: draw it once more before pointing at it.
    frames.run(vec![], |ui| {
        goto = map.ui(ui, &world, camera, 0.0);
    });
    assert_eq!(goto, None);

    // The picture: 96 x 96 biome colours blended by weight, its centre at the camera.
    let image = first
        .images
        .iter()
        .find(|i| i.size == [96, 96])
        .expect("the map's picture is uploaded");
    let step = map.span / 96.0;
    let (px, pz) = (50, 20);
    let sample = world.sample(
        camera.0 - map.span / 2.0 + (px as f64 + 0.5) * step,
        camera.1 - map.span / 2.0 + (pz as f64 + 0.5) * step,
    );
    let mut rgb = [0.0f32; 3];
    for (w, b) in sample.weights.iter().zip(world.biomes()) {
        for (c, &v) in rgb.iter_mut().zip(&b.color) {
            *c += w * f32::from(v);
        }
    }
    let pixel = image.pixels[pz * 96 + px];
    assert_eq!(
        [pixel.r(), pixel.g(), pixel.b()],
        rgb.map(|c| c as u8),
        "the pixel is the biome colours under it"
    );

    // Hover a quarter of the map east of the camera: the readout is that point's.
    let rect = map.rect().expect("the map was drawn");
    let pointer = rect.center() + Vec2::new(rect.width() / 4.0, 0.0);
    let (wx, wz) = (camera.0 + map.span / 4.0, camera.1);
    let hovered = frames.run(vec![Event::PointerMoved(pointer)], |ui| {
        goto = map.ui(ui, &world, camera, 0.0);
    });
    let s = world.sample(wx, wz);
    let readout = format!("{wx:.0}, {wz:.0}: {:.1} m", s.height);
    assert!(
        hovered.texts.iter().any(|t| t.text == readout),
        "{readout:?} is read out; drawn: {:?}",
        hovered.texts.iter().map(|t| &t.text).collect::<Vec<_>>()
    );
    let heaviest = s
        .weights
        .iter()
        .zip(world.biomes())
        .max_by(|a, b| a.0.total_cmp(b.0))
        .map(|(w, b)| format!("{} {w:.2}", b.name))
        .unwrap();
    assert!(
        hovered.texts.iter().any(|t| t.text.contains(&heaviest)),
        "the weights under the pointer ({heaviest}) are read out"
    );

    // A click there moves the camera there.
    frames.run(vec![button(pointer, PointerButton::Primary, true)], |ui| {
        goto = map.ui(ui, &world, camera, 0.0);
    });
    frames.run(vec![button(pointer, PointerButton::Primary, false)], |ui| {
        if let Some(p) = map.ui(ui, &world, camera, 0.0) {
            goto = Some(p);
        }
    });
    let (gx, gz) = goto.expect("the click asks to move");
    assert!(
        (gx - wx).abs() < 1e-6 && (gz - wz).abs() < 1e-6,
        "moves to the clicked point: {gx}, {gz}"
    );
}

#[test]
fn the_minimap_draws_the_sea_blue() {
    let world = Arc::new(World::new(&WorldConfig::preset("islands").unwrap()).unwrap());
    let mut map = Minimap::default();
    let camera = (1900.0, 480.0);
    let mut frames = Frames::new();
    let first = frames.run(vec![], |ui| {
        map.ui(ui, &world, camera, 0.0);
    });
    let image = first.images.iter().find(|i| i.size == [96, 96]).unwrap();
    let step = map.span / 96.0;
    let (mut sea, mut checked) = (0, 0);
    for (k, pixel) in image.pixels.iter().enumerate() {
        let (px, pz) = (k % 96, k / 96);
        let h = world.height_at(
            camera.0 - map.span / 2.0 + (px as f64 + 0.5) * step,
            camera.1 - map.span / 2.0 + (pz as f64 + 0.5) * step,
        );
        let blue = [pixel.r(), pixel.g(), pixel.b()] == [38, 92, 170];
        assert_eq!(blue, h <= 0.0, "pixel {px},{pz} at {h} m");
        sea += usize::from(blue);
        checked += 1;
    }
    assert!(sea > checked / 20, "{sea} of {checked} pixels are sea");
}
