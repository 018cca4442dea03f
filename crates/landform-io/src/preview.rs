//! Pictures to look at: layout maps as colour ramps, the dominant biome, and a hill-shaded
//! relief in blended biome colours.

use landform::WorldGrid;

/// The colour each layout map ramps to from black (elevation, temperature, humidity, erosion),
/// as in the first document's Figs. 10-13.
pub const LAYOUT_RAMP_COLOURS: [[u8; 3]; 4] = [
    [255, 255, 255],
    [255, 72, 40],
    [56, 140, 255],
    [96, 230, 96],
];

/// RGB pixels ramping from black at 0 to `colour` at 1.
#[must_use]
pub fn layout_ramp(values: &[f32], colour: [u8; 3]) -> Vec<u8> {
    let mut out = Vec::with_capacity(values.len() * 3);
    for &v in values {
        let t = v.clamp(0.0, 1.0);
        out.extend(colour.map(|c| (f32::from(c) * t).round() as u8));
    }
    out
}

/// RGB pixels in the colour of each sample's dominant biome.
#[must_use]
pub fn biome_map(grid: &WorldGrid, colours: &[[u8; 3]]) -> Vec<u8> {
    grid.dominant_biomes()
        .into_iter()
        .flat_map(|b| colours[b as usize])
        .collect()
}

/// The relief's sea colour (before darkening by depth).
const SEA: [f32; 3] = [38.0, 92.0, 170.0];

/// A hill-shaded relief: biome colours blended by weight, lit by a sun from the north-west at
/// 45 degrees. Normals come from central differences of the heights in metres, so the shading
/// shows true slopes at the grid's cell size. Ground below `sea_level` is under the sea's blue,
/// darker with depth (to 30 m).
#[must_use]
pub fn relief(grid: &WorldGrid, colours: &[[u8; 3]], sea_level: Option<f32>) -> Vec<u8> {
    let (w, h) = (grid.region().width(), grid.region().height());
    let cell = grid.region().cell() as f32;
    let light = {
        let l = [-1.0f32, std::f32::consts::SQRT_2, -1.0];
        let n = (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt();
        l.map(|c| c / n)
    };
    let mut out = Vec::with_capacity(w * h * 3);
    for r in 0..h {
        for c in 0..w {
            let hx = |c: usize| grid.height(c, r);
            let hz = |r: usize| grid.height(c, r);
            let (c0, c1) = (c.saturating_sub(1), (c + 1).min(w - 1));
            let (r0, r1) = (r.saturating_sub(1), (r + 1).min(h - 1));
            let dx = (hx(c1) - hx(c0)) / (cell * (c1 - c0).max(1) as f32);
            let dz = (hz(r1) - hz(r0)) / (cell * (r1 - r0).max(1) as f32);
            let n = [-dx, 1.0, -dz];
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            let lambert = ((n[0] * light[0] + n[1] * light[1] + n[2] * light[2]) / len).max(0.0);
            let shade = 0.3 + 0.85 * lambert;
            let i = r * w + c;
            let mut rgb = [0.0f32; 3];
            for (b, col) in colours.iter().enumerate() {
                let wgt = grid.weights()[b][i];
                for k in 0..3 {
                    rgb[k] += wgt * f32::from(col[k]);
                }
            }
            let mut lit = rgb.map(|v| v * shade);
            if let Some(sea) = sea_level {
                let depth = sea - grid.heights()[i];
                if depth > 0.0 {
                    // Under water: the sea's colour over the lit ground, opaque and darker
                    // with depth.
                    let deep = (depth / 30.0).min(1.0);
                    let t = 0.7 + 0.3 * deep;
                    for (v, water) in lit.iter_mut().zip(SEA) {
                        *v += (water * (1.0 - 0.4 * deep) - *v) * t;
                    }
                }
            }
            out.extend(lit.map(|v| v.clamp(0.0, 255.0).round() as u8));
        }
    }
    out
}

/// Lays lakes and rivers over a [`relief`]: where `depth` (metres of water a cell) is above 0,
/// the sea's colour over the lit ground, from 40 % opaque in the shallows to fully at 3 m.
///
/// # Panics
/// If `rgb` does not hold three bytes for each value of `depth`.
pub fn lay_water(rgb: &mut [u8], depth: &[f32]) {
    assert_eq!(rgb.len(), depth.len() * 3, "one RGB pixel a depth");
    for (pixel, &d) in rgb.chunks_exact_mut(3).zip(depth) {
        if d > 0.0 {
            let t = (d / 3.0).clamp(0.4, 1.0);
            for (v, water) in pixel.iter_mut().zip(SEA) {
                *v = (f32::from(*v) + (water - f32::from(*v)) * t).round() as u8;
            }
        }
    }
}
