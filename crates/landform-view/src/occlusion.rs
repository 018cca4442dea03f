//! Ambient occlusion of the terrain, baked into each chunk's vertices on the worker that makes
//! the chunk: how much of the sky a point of the ground sees, from the horizon it has in eight
//! directions (horizon-based ambient occlusion, on the CPU).
//!
//! The horizon is searched on a lattice of heights anchored to the world (every
//! [`LATTICE_CELLS`] cells, the world's own heights there) out to [`REACH_CELLS`] cells, so
//! that it is the same for a point whichever chunk asks: neighbouring chunks read the same
//! lattice heights at the same world points and give their shared edge the same occlusion, bit
//! for bit, with no apron to share. The point's own height is its vertex's (eroded or not), so a
//! carved valley reads darker than the land it was carved from. Valleys and the feet of slopes
//! see less sky than ridges and plains and get less of its light.

use crate::geometry::Geometry;

/// Lattice spacing in world cells.
pub const LATTICE_CELLS: f64 = 4.0;

/// How far the horizon is searched, in world cells.
pub const REACH_CELLS: f64 = 64.0;

/// Horizon directions.
const DIRECTIONS: usize = 8;

/// Distances along each direction, in lattice steps (half a step, then doubling to the reach).
const STEPS: [f64; 6] = [0.5, 1.0, 2.0, 4.0, 8.0, 16.0];

/// Heights on the world-anchored lattice around one chunk.
struct Lattice {
    /// Lattice index of the first column and row.
    first: (i64, i64),
    /// Columns.
    width: usize,
    heights: Vec<f32>,
    /// Metres between lattice points.
    spacing: f64,
}

impl Lattice {
    /// The lattice over `[x0, x1] x [z0, z1]` (world metres) and the reach around it.
    fn around(
        (x0, x1): (f64, f64),
        (z0, z1): (f64, f64),
        cell: f64,
        heights: &impl Fn([i64; 2], usize, usize, f64) -> Vec<f32>,
    ) -> Self {
        let spacing = cell * LATTICE_CELLS;
        let reach = cell * REACH_CELLS;
        let (i0, i1) = (
            ((x0 - reach) / spacing).floor() as i64 - 1,
            ((x1 + reach) / spacing).ceil() as i64 + 1,
        );
        let (j0, j1) = (
            ((z0 - reach) / spacing).floor() as i64 - 1,
            ((z1 + reach) / spacing).ceil() as i64 + 1,
        );
        let width = (i1 - i0 + 1) as usize;
        let rows = (j1 - j0 + 1) as usize;
        Self {
            first: (i0, j0),
            width,
            heights: heights([i0, j0], width, rows, spacing),
            spacing,
        }
    }

    /// The lattice's height at world `(x, z)`, bilinear.
    fn at(&self, x: f64, z: f64) -> f32 {
        let (u, v) = (x / self.spacing, z / self.spacing);
        let (iu, iv) = (u.floor(), v.floor());
        let (fu, fv) = ((u - iu) as f32, (v - iv) as f32);
        let c = (iu as i64 - self.first.0) as usize;
        let r = (iv as i64 - self.first.1) as usize;
        let h = |c: usize, r: usize| self.heights[r * self.width + c];
        let top = h(c, r) + (h(c + 1, r) - h(c, r)) * fu;
        let bottom = h(c, r + 1) + (h(c + 1, r + 1) - h(c, r + 1)) * fu;
        top + (bottom - top) * fv
    }

    /// The share of the sky seen from height `y` at world `(x, z)`: one less the mean, over
    /// the directions, of the sine of the horizon's elevation (0 where it is below level).
    fn visibility(&self, x: f64, z: f64, y: f32) -> f32 {
        let mut occluded = 0.0;
        for d in 0..DIRECTIONS {
            let a = d as f64 / DIRECTIONS as f64 * std::f64::consts::TAU;
            let (dx, dz) = (a.cos(), a.sin());
            let mut steepest = 0.0f32;
            for s in STEPS {
                let r = s * self.spacing;
                let rise = (self.at(x + dx * r, z + dz * r) - y) / r as f32;
                steepest = steepest.max(rise);
            }
            // sin(atan(t)) = t / sqrt(1 + t²)
            occluded += steepest / (1.0 + steepest * steepest).sqrt();
        }
        1.0 - occluded / DIRECTIONS as f32
    }
}

/// The heights of `world` on the lattice `heights` asks for: `width x rows` points `spacing`
/// metres apart from lattice index `first`, row by row, made as one grid (a grid equals its
/// points, bit for bit, in any region).
pub fn world_lattice(
    world: &landform::World,
) -> impl Fn([i64; 2], usize, usize, f64) -> Vec<f32> + '_ {
    move |first, width, rows, spacing| match landform::Region::lattice(first, spacing, width, rows)
    {
        Ok(region) => world.generate(&region).heights().to_vec(),
        // Out of the world's range: no occlusion there (level ground at the vertex's height
        // reads as the open sky).
        Err(_) => vec![f32::NEG_INFINITY; width * rows],
    }
}

/// Bakes the ambient visibility of every vertex of `geometry` (a chunk of a world with `cell`
/// metres between samples) into its colour's alpha (255 sees the whole sky), the lattice's
/// heights from `heights` (see [`world_lattice`]).
pub fn bake(
    geometry: &mut Geometry,
    cell: f64,
    heights: &impl Fn([i64; 2], usize, usize, f64) -> Vec<f32>,
) {
    if geometry.vertices.is_empty() {
        return;
    }
    let o = geometry.origin;
    // Each vertex at its world sample's exact place (vertex positions are relative to the
    // chunk's origin in f32; the sample's index is not).
    let place = |p: [f32; 3]| {
        let snap = |v: f64| (v / cell).round() * cell;
        (
            snap(o.x + f64::from(p[0])),
            snap(o.z + f64::from(p[2])),
            (o.y + f64::from(p[1])) as f32,
        )
    };
    let (lo, hi) = geometry.bounds;
    let lattice = Lattice::around(
        (o.x + f64::from(lo.x), o.x + f64::from(hi.x)),
        (o.z + f64::from(lo.z), o.z + f64::from(hi.z)),
        cell,
        heights,
    );
    for v in &mut geometry.vertices {
        let (x, z, y) = place(v.position);
        let seen = lattice.visibility(x, z, y);
        v.color[3] = (seen.clamp(0.0, 1.0) * 255.0).round() as u8;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::GpuVertex;
    use glam::{DVec3, Vec3};

    /// A lattice sampler from a height function.
    fn from(h: impl Fn(f64, f64) -> f32) -> impl Fn([i64; 2], usize, usize, f64) -> Vec<f32> {
        move |first, width, rows, spacing| {
            (0..rows)
                .flat_map(|r| (0..width).map(move |c| (c, r)))
                .map(|(c, r)| {
                    h(
                        (first[0] + c as i64) as f64 * spacing,
                        (first[1] + r as i64) as f64 * spacing,
                    )
                })
                .collect()
        }
    }

    fn strip(points: &[[f32; 3]], origin: DVec3) -> Geometry {
        let vertices: Vec<GpuVertex> = points
            .iter()
            .map(|&position| GpuVertex {
                position,
                normal: [0.0, 1.0, 0.0],
                uv: [0.0; 2],
                color: [128; 4],
                materials: [0; 8],
            })
            .collect();
        let lo = points
            .iter()
            .fold(Vec3::splat(f32::MAX), |a, p| a.min(Vec3::from_array(*p)));
        let hi = points
            .iter()
            .fold(Vec3::splat(f32::MIN), |a, p| a.max(Vec3::from_array(*p)));
        Geometry {
            vertices,
            indices: Vec::new(),
            origin,
            bounds: (lo, hi),
        }
    }

    /// Flat land sees the whole sky; the floor of a V valley sees less than its rim, and a
    /// steeper valley less than a gentle one.
    #[test]
    fn valleys_see_less_sky_than_ridges_and_plains_see_it_all() {
        let cell = 4.0;
        let flat = |_: f64, _: f64| 10.0f32;
        let mut g = strip(&[[0.0, 10.0, 0.0]], DVec3::ZERO);
        bake(&mut g, cell, &from(flat));
        assert_eq!(g.vertices[0].color[3], 255);
        let valley = |slope: f32| move |x: f64, _: f64| (x.abs() as f32) * slope;
        let seen = |slope: f32, x: f32| {
            let mut g = strip(&[[x, x.abs() * slope, 0.0]], DVec3::ZERO);
            bake(&mut g, cell, &from(valley(slope)));
            g.vertices[0].color[3]
        };
        let (floor, rim) = (seen(0.5, 0.0), seen(0.5, 200.0));
        assert!(floor < rim, "floor {floor} rim {rim}");
        assert!(seen(1.0, 0.0) < floor, "steeper valleys are darker");
        assert!(
            floor < 200,
            "a 27° valley's floor sees much less sky: {floor}"
        );
    }

    /// The same world point gets the same occlusion from two chunks with different origins.
    #[test]
    fn a_point_gets_the_same_occlusion_from_any_chunk() {
        let height = |x: f64, z: f64| ((x * 0.013).sin() * 40.0 + (z * 0.021).cos() * 25.0) as f32;
        let p = DVec3::new(512.0, f64::from(height(512.0, 256.0)), 256.0);
        let a_origin = DVec3::new(0.0, 0.0, 0.0);
        let b_origin = DVec3::new(512.0, 0.0, 0.0);
        let mut a = strip(&[(p - a_origin).as_vec3().to_array(), [0.0; 3]], a_origin);
        let mut b = strip(
            &[(p - b_origin).as_vec3().to_array(), [400.0, 0.0, 0.0]],
            b_origin,
        );
        bake(&mut a, 4.0, &from(height));
        bake(&mut b, 4.0, &from(height));
        assert_eq!(a.vertices[0].color[3], b.vertices[0].color[3]);
        assert!(a.vertices[0].color[3] < 255);
    }
}
