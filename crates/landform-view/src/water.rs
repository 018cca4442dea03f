//! Rivers and lakes in the endless world: where the drainage of the land puts water, drawn as
//! water surfaces at their own level above each chunk.
//!
//! A river network is global, so the water is made on **water tiles**: world-anchored squares
//! of [`CORE`] x [`CORE`] samples, [`STEP`] world cells apart, each routed (Priority-Flood
//! filling, D8 flow accumulation: [`landform::analyze::water::water_balanced`], the rivers
//! `landform generate` writes to `water.png`, and lakes balanced against evaporation: a basin
//! whose catchment is too small to keep it full holds a lower, terminal lake) over its core
//! and a [`MARGIN`] of samples around it, the margin's water thrown away but for a [`BAND`]
//! beside the core. A tile is made once, on the first chunk worker that needs it, and cached.
//! A lattice point's water is its tile's (and, within [`BAND`] samples of a tile edge, the
//! neighbouring tiles' rivers too), so every chunk draws the same water at a point, whatever
//! its order or level of detail, and chunk edges join exactly.
//!
//! What is exact and what is not: a lake or a river whose whole catchment lies within a tile's
//! core and margin is exactly the finite routing's; a catchment reaching beyond the margin
//! (more than `MARGIN x STEP` cells, 2 km at the default 4 m cell) is cut, so a river can be
//! narrower than its true area makes it, or start at a tile edge; near a tile edge the two
//! tiles' rivers are united, so a river one of them has goes on for [`BAND`] samples past
//! the edge, but where the other routing has it elsewhere or not at all it may still stop or
//! double (measured in `tests/water.rs`: 14 of 31 river points beside tile edges have water
//! across them, against 14 of 17 inside tiles, 5 of 23 without the band; the two misses looked
//! at closely, 7 of the 17 points, are rivers that run along the edge and end by it in both
//! routings alike). The two routings
//! agree on 42 % of the river points in the bands (the unit test
//! `neighbouring_routings_agree_on_rivers_by_their_edges`), and 46 % of one routing's river
//! points at a band's far side, where the other takes over, go on in it. The heights routed are
//! the world's un-eroded heights; lakes lie at their level and the ground drawn over them (the
//! depth test) decides where the shore is; rivers follow the ground each chunk draws.
//!
//! A surface: lattice points in a lake carry its level; points on a river its depth (at least
//! [`RIVER_SHOWN_DEPTH`]) over the ground the chunk draws there, so a river follows the eroded
//! valley it runs in; a dry point next to water carries the lower of its wet neighbours' level
//! and its own ground less half a metre, so a one-sample river becomes a ribbon the banks cut,
//! and water never floats over lower dry land. A chunk knows its own ground only: a dry point
//! on a chunk's edge may take a slightly different level in its two chunks where a river's
//! neighbour across the edge differs between the eroded ground and the un-eroded one.

use std::sync::Arc;

use landform::memo::Memo;

use glam::{DVec3, Vec3};

use crate::geometry::{Geometry, GpuVertex};

/// World cells between water samples.
pub const STEP: i64 = 4;

/// Samples of a water tile's core, a side.
pub const CORE: i64 = 256;

/// Samples routed around a core, each side.
pub const MARGIN: i64 = 128;

/// Samples beside a tile's edge that also take the neighbouring tile's water (its routing holds
/// them in its margin), so a river one routing has and the other has not yet goes on across the
/// edge.
pub const BAND: i64 = 32;

/// Tiles kept (about 1.2 MB each).
const CACHE_TILES: usize = 48;

/// Water's colour in the vertex colours (sRGB).
const WATER_COLOUR: [u8; 4] = [8, 52, 80, 255];

/// The heights and humidity (0 dry to 1 wet) of `width x rows` lattice points `spacing`
/// metres apart from lattice index `first`, row by row.
pub type LatticeHeights = dyn Fn([i64; 2], usize, usize, f64) -> (Vec<f32>, Vec<f32>) + Send + Sync;

/// How deep a river shows over the ground drawn, at least, metres.
pub const RIVER_SHOWN_DEPTH: f32 = 0.6;

/// One lattice point's water.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Wet {
    Dry,
    /// A lake's surface, metres.
    Lake(f32),
    /// A river of this depth, metres, over the ground.
    River(f32),
}

/// One tile's core and band: each point's water and un-eroded ground.
#[derive(Debug)]
struct Tile {
    wet: Vec<Wet>,
    ground: Vec<f32>,
}

/// The water tiles of one world, made on demand and cached.
pub struct WaterTiles {
    heights: Box<LatticeHeights>,
    /// Metres between water samples.
    spacing: f64,
    sea_level: Option<f32>,
    /// Routed tiles by key, each made once by the first thread that asks.
    tiles: Memo<[i64; 2], Arc<Tile>>,
}

impl std::fmt::Debug for WaterTiles {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WaterTiles")
            .field("spacing", &self.spacing)
            .field("sea_level", &self.sea_level)
            .finish_non_exhaustive()
    }
}

impl WaterTiles {
    /// The water of the land `heights` gives, for a world of `cell` metres between samples
    /// and a sea at `sea_level`.
    #[must_use]
    pub fn new(heights: Box<LatticeHeights>, cell: f64, sea_level: Option<f64>) -> Self {
        Self {
            heights,
            spacing: cell * STEP as f64,
            sea_level: sea_level.map(|s| s as f32),
            tiles: Memo::new(CACHE_TILES),
        }
    }

    /// The water of `world`.
    #[must_use]
    pub fn of_world(world: Arc<landform::World>) -> Self {
        let cell = world.config().cell;
        let sea = world.config().sea_level;
        Self::new(
            Box::new(move |first, width, rows, spacing| {
                match landform::Region::lattice(first, spacing, width, rows) {
                    Ok(region) => {
                        let (heights, _, layout) = world.generate(&region).into_planes();
                        let [_, _, humidity, _] = layout;
                        (heights, humidity)
                    }
                    // Beyond the world's range: no land, no water.
                    Err(_) => (
                        vec![f32::NEG_INFINITY; width * rows],
                        vec![0.0; width * rows],
                    ),
                }
            }),
            cell,
            sea,
        )
    }

    /// Routes tile `key`: its core and margin, the margin's water dropped but for a band.
    fn route(&self, key: [i64; 2]) -> Tile {
        let side = (CORE + 2 * MARGIN) as usize;
        let first = [key[0] * CORE - MARGIN, key[1] * CORE - MARGIN];
        let (heights, humidity) = (self.heights)(first, side, side, self.spacing);
        let water = landform::analyze::water::water_balanced(
            &heights,
            (side, side),
            self.spacing,
            self.sea_level,
            &|i| {
                landform::analyze::water::LAKE_CATCHMENT_SHARE
                    * f64::from(humidity[i].clamp(0.0, 1.0))
            },
        );
        // The core and a band of BAND samples around it, kept for the neighbours' seams.
        let kept = (CORE + 2 * BAND) as usize;
        let m = (MARGIN - BAND) as usize;
        let mut wet = Vec::with_capacity(kept * kept);
        let mut ground = Vec::with_capacity(kept * kept);
        for r in m..m + kept {
            for c in m..m + kept {
                let i = r * side + c;
                let d = water.depth[i];
                wet.push(if d <= 0.0 {
                    Wet::Dry
                } else if water.lake[i] {
                    Wet::Lake(heights[i] + d)
                } else {
                    Wet::River(d)
                });
                ground.push(heights[i]);
            }
        }
        Tile { wet, ground }
    }

    /// Lattice point `(i, j)` as tile `key` routed it (within its core and band).
    fn routed(&self, key: [i64; 2], i: i64, j: i64) -> (Wet, f32) {
        let tile = self.tiles.get_or_make(key, || Arc::new(self.route(key)));
        let kept = CORE + 2 * BAND;
        let (c, r) = (i - key[0] * CORE + BAND, j - key[1] * CORE + BAND);
        let k = (r * kept + c) as usize;
        (tile.wet[k], tile.ground[k])
    }

    /// Lattice point `(i, j)`'s water and un-eroded ground: its tile's, and within [`BAND`]
    /// samples of the tile's edge also the neighbouring tiles' rivers (their routings hold the
    /// point in their margins): a river where any of them has one and its own tile no lake.
    fn point(&self, i: i64, j: i64) -> (Wet, f32) {
        let key = [i.div_euclid(CORE), j.div_euclid(CORE)];
        let own = self.routed(key, i, j);
        let (u, v) = (i.rem_euclid(CORE), j.rem_euclid(CORE));
        let side = |t: i64| {
            if t < BAND {
                -1
            } else if t >= CORE - BAND {
                1
            } else {
                0
            }
        };
        let (du, dv) = (side(u), side(v));
        if du == 0 && dv == 0 {
            return own;
        }
        let mut wet = own.0;
        // The tiles across the edges the point is near, each once: one beside an edge, three
        // by a corner.
        let neighbours = [
            (du, 0, du != 0),
            (0, dv, dv != 0),
            (du, dv, du != 0 && dv != 0),
        ];
        for (a, b, _) in neighbours.into_iter().filter(|n| n.2) {
            let other = self.routed([key[0] + a, key[1] + b], i, j).0;
            // Rivers only: a lake is its own tile's (a neighbour's other lake would end in a
            // straight line at the band's edge).
            wet = match (wet, other) {
                (Wet::River(x), Wet::River(y)) => Wet::River(x.max(y)),
                (Wet::Dry, Wet::River(y)) => Wet::River(y),
                (w, _) => w,
            };
        }
        (wet, own.1)
    }

    /// The water surface over the world cells `[x0, x1] x [z0, z1]` (cell indices, multiples
    /// of [`STEP`]), relative to `origin`, over the ground drawn there: `ground(x, z)` the
    /// height at world cell `(x, z)` where it is known (the chunk's own, eroded or not), the
    /// un-eroded ground elsewhere. Lakes lie at their level; rivers [`RIVER_SHOWN_DEPTH`] or
    /// their depth over the ground drawn, whichever is more. `None` where there is no water.
    #[must_use]
    pub fn surface(
        &self,
        (x0, x1): (i64, i64),
        (z0, z1): (i64, i64),
        origin: DVec3,
        ground: &dyn Fn(i64, i64) -> Option<f32>,
    ) -> Option<Geometry> {
        let (i0, i1) = (x0.div_euclid(STEP), x1.div_euclid(STEP));
        let (j0, j1) = (z0.div_euclid(STEP), z1.div_euclid(STEP));
        // The points and a ring around them (for the dry points' neighbours).
        let w = (i1 - i0 + 3) as usize;
        let h = (j1 - j0 + 3) as usize;
        let mut level = vec![f32::NAN; w * h];
        let mut floor = vec![0.0f32; w * h];
        let mut any = false;
        for r in 0..h {
            for c in 0..w {
                let (i, j) = (i0 - 1 + c as i64, j0 - 1 + r as i64);
                let (wet, base) = self.point(i, j);
                let drawn = ground(i * STEP, j * STEP).unwrap_or(base);
                floor[r * w + c] = drawn;
                level[r * w + c] = match wet {
                    Wet::Dry => f32::NAN,
                    Wet::Lake(l) => l,
                    Wet::River(d) => drawn + d.max(RIVER_SHOWN_DEPTH),
                };
                any |= wet != Wet::Dry;
            }
        }
        if !any {
            return None;
        }
        // Each point's surface: its water's level, or beside water the lower of its wet
        // neighbours' highest level and its own ground less half a metre.
        let (pw, ph) = (w - 2, h - 2);
        let mut surface = vec![f32::NAN; pw * ph];
        let mut wet = vec![false; pw * ph];
        for r in 0..ph {
            for c in 0..pw {
                let k = (r + 1) * w + c + 1;
                if !level[k].is_nan() {
                    surface[r * pw + c] = level[k];
                    wet[r * pw + c] = true;
                    continue;
                }
                let near = (0..9)
                    .map(|n| level[(r + n / 3) * w + c + n % 3])
                    .filter(|l| !l.is_nan())
                    .fold(f32::NAN, f32::max);
                if !near.is_nan() {
                    surface[r * pw + c] = near.min(floor[k] - 0.5);
                }
            }
        }
        let spacing = self.spacing;
        let mut vertices = Vec::new();
        let mut index_of = vec![u32::MAX; pw * ph];
        let mut indices = Vec::new();
        let mut vertex = |k: usize, vertices: &mut Vec<GpuVertex>| {
            if index_of[k] == u32::MAX {
                let (c, r) = ((k % pw) as i64, (k / pw) as i64);
                let x = (i0 + c) as f64 * spacing - origin.x;
                let z = (j0 + r) as f64 * spacing - origin.z;
                index_of[k] = vertices.len() as u32;
                vertices.push(GpuVertex {
                    position: [
                        x as f32,
                        (f64::from(surface[k]) - origin.y) as f32,
                        z as f32,
                    ],
                    normal: [0.0, 1.0, 0.0],
                    uv: [0.0; 2],
                    color: WATER_COLOUR,
                    materials: [0; 8],
                });
            }
            index_of[k]
        };
        for r in 0..ph - 1 {
            for c in 0..pw - 1 {
                let quad = [
                    r * pw + c,
                    r * pw + c + 1,
                    (r + 1) * pw + c,
                    (r + 1) * pw + c + 1,
                ];
                if !quad.iter().any(|&k| wet[k]) || quad.iter().any(|&k| surface[k].is_nan()) {
                    continue;
                }
                let v = quad.map(|k| vertex(k, &mut vertices));
                indices.extend([v[0], v[2], v[1], v[1], v[2], v[3]]);
            }
        }
        if indices.is_empty() {
            return None;
        }
        let lo = vertices.iter().fold(Vec3::splat(f32::MAX), |a, v| {
            a.min(Vec3::from_array(v.position))
        });
        let hi = vertices.iter().fold(Vec3::splat(f32::MIN), |a, v| {
            a.max(Vec3::from_array(v.position))
        });
        Some(Geometry {
            vertices,
            indices,
            origin,
            bounds: (lo, hi),
        })
    }

    /// The level of the lake at world `(x, z)` (the nearest lattice point's), if there is one:
    /// what a walker stays above. Rivers are waded.
    #[must_use]
    pub fn lake_level_at(&self, x: f64, z: f64) -> Option<f64> {
        match self.nearest(x, z) {
            Wet::Lake(l) => Some(f64::from(l)),
            _ => None,
        }
    }

    /// Whether a river or a lake covers world `(x, z)` (the nearest lattice point).
    #[must_use]
    pub fn is_wet(&self, x: f64, z: f64) -> bool {
        self.nearest(x, z) != Wet::Dry
    }

    fn nearest(&self, x: f64, z: f64) -> Wet {
        let (i, j) = (
            (x / self.spacing).round() as i64,
            (z / self.spacing).round() as i64,
        );
        self.point(i, j).0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Land tilted east, with a bowl 6 m deep centred at lattice (40, 40) (cell 160, 640 m)
    /// whose lowest rim is east.
    fn bowl() -> Box<LatticeHeights> {
        Box::new(|first, width, rows, spacing| {
            let mut out = Vec::with_capacity(width * rows);
            for r in 0..rows {
                for c in 0..width {
                    let (i, j) = ((first[0] + c as i64) as f64, (first[1] + r as i64) as f64);
                    let (dx, dz) = (i - 40.0, j - 40.0);
                    let hollow = (6.0 - (dx * dx + dz * dz).sqrt() * 0.5).max(0.0);
                    out.push((100.0 - 0.02 * i * spacing - hollow) as f32);
                }
            }
            let wet = vec![1.0; out.len()];
            (out, wet)
        })
    }

    /// The bowl holds a lake: its surface is flat at one level above the bowl's floor, and two
    /// chunks give their shared edge the same vertices.
    #[test]
    fn a_bowl_holds_a_flat_lake_that_chunks_share() {
        let tiles = WaterTiles::new(bowl(), 4.0, None);
        // The floor at lattice (40, 40): 640 m, 640 m.
        let level = tiles
            .lake_level_at(640.0, 640.0)
            .expect("the bowl's floor is under water");
        assert!(level > 100.0 - 0.02 * 640.0 - 6.0 + 1.0, "{level}");
        let west = tiles
            .surface(
                (128, 160),
                (128, 192),
                DVec3::new(512.0, 0.0, 512.0),
                &|_, _| None,
            )
            .expect("water in the west half");
        let east = tiles
            .surface(
                (160, 192),
                (128, 192),
                DVec3::new(640.0, 0.0, 512.0),
                &|_, _| None,
            )
            .expect("water in the east half");
        let wet_level = |g: &Geometry| {
            g.vertices
                .iter()
                .map(|v| f64::from(v.position[1]) + g.origin.y)
                .fold(f64::MIN, f64::max)
        };
        assert!((wet_level(&west) - level).abs() < 1e-3);
        // The shared edge at cell x = 160 (640 m): where both have a vertex, the same height.
        let edge = |g: &Geometry| -> std::collections::HashMap<i64, f32> {
            g.vertices
                .iter()
                .filter(|v| (g.origin.x + f64::from(v.position[0]) - 640.0).abs() < 1e-6)
                .map(|v| {
                    let z = (g.origin.z + f64::from(v.position[2])).round() as i64;
                    (z, (f64::from(v.position[1]) + g.origin.y) as f32)
                })
                .collect()
        };
        let (we, ee) = (edge(&west), edge(&east));
        let shared: Vec<_> = we.keys().filter(|z| ee.contains_key(z)).collect();
        assert!(shared.len() > 4, "{we:?} {ee:?}");
        for z in shared {
            assert_eq!(we[z].to_bits(), ee[z].to_bits(), "at z {z}");
        }
        // Far from the bowl the land is dry.
        assert!(tiles.lake_level_at(3000.0, 640.0).is_none() && !tiles.is_wet(3000.0, 640.0));
        assert!(tiles
            .surface((1024, 1056), (1024, 1056), DVec3::ZERO, &|_, _| None)
            .is_none());
    }

    /// How the two routings of neighbouring tiles agree on rivers where both hold a point (the
    /// band each side of their shared edge), over the 36 tiles around the origin of the default
    /// world (24 km square), and where a river of one routing ends because the other takes
    /// over: at the band's far side, the share of one routing's river points the other has too.
    /// Measured: 656 of 1555 (42 %) and 13 of 28 (46 %); with a margin of 256 samples, 517 of 860
    /// (60 %) and 15 of 17 (88 %), for 2.25x the samples routed a tile. The two routings differ
    /// where a catchment reaches past one of them (its rivers there are short of area) and where
    /// a closed basin near one's edge drains out of it instead of filling.
    #[test]
    fn neighbouring_routings_agree_on_rivers_by_their_edges() {
        let world = std::sync::Arc::new(
            landform::World::new(&landform::WorldConfig::preset("default").unwrap()).unwrap(),
        );
        let tiles = WaterTiles::of_world(world);
        let river =
            |key: [i64; 2], i: i64, j: i64| matches!(tiles.routed(key, i, j).0, Wet::River(_));
        let (mut both, mut either, mut far, mut far_kept) = (0usize, 0usize, 0usize, 0usize);
        for tx in -3..3i64 {
            for tz in -3..3i64 {
                let a = [tx, tz];
                // The edge east of `a` (to `b`) and the edge south of it (to `c`).
                for (b, east) in [([tx + 1, tz], true), ([tx, tz + 1], false)] {
                    if b[0] >= 3 || b[1] >= 3 {
                        continue;
                    }
                    for along in 0..CORE {
                        for across in -BAND..BAND {
                            let (i, j) = if east {
                                ((tx + 1) * CORE + across, tz * CORE + along)
                            } else {
                                (tx * CORE + along, (tz + 1) * CORE + across)
                            };
                            let (ra, rb) = (river(a, i, j), river(b, i, j));
                            both += usize::from(ra && rb);
                            either += usize::from(ra || rb);
                            // The band's far sides: `a`'s rivers deepest into `b`'s core, and
                            // `b`'s deepest into `a`'s.
                            if across == BAND - 1 && ra || across == -BAND && rb {
                                far += 1;
                                far_kept += usize::from(ra && rb);
                            }
                        }
                    }
                }
            }
        }
        let (agree, kept) = (both as f64 / either as f64, far_kept as f64 / far as f64);
        eprintln!(
            "neighbouring routings: {both} of {either} river points in the bands agree ({:.0} %); at the bands' far sides {far_kept} of {far} go on in the other routing ({:.0} %)",
            agree * 100.0,
            kept * 100.0
        );
        assert!(
            either > 1000 && far > 20,
            "rivers in the bands: {either}, {far}"
        );
        // What the design gives today, held so that it does not fall.
        assert!(agree > 0.38 && kept > 0.4, "{agree} {kept}");
    }
}
