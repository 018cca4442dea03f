//! Vertex colour modes: the documents' ways of showing a terrain (height bands; dominant,
//! blended and pure biomes; blend zones) and slope.

use serde::{Deserialize, Serialize};

/// How vertices are coloured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ColorMode {
    /// Water, sand, grass, rock and snow by height (the second document's Fig. 4).
    HeightBands,
    /// The colour of the biome with the largest weight (first document, Fig. 21).
    DominantBiome,
    /// Biome colours blended by weight (Fig. 22).
    #[default]
    BiomeBlend,
    /// Blend zones highlighted (Fig. 23): pure ground in its dimmed biome colour, ground where
    /// biomes mix in magenta, brighter the more they mix.
    BlendZones,
    /// A biome's colour where its weight is above 75 %, grey elsewhere (Fig. 24).
    Dominant75,
    /// Biome purity in grey: white where one biome holds all the weight, black where all share
    /// it equally.
    Purity,
    /// Slope in grey: black on flat ground to white on vertical faces.
    Slope,
}

impl ColorMode {
    /// Every mode, in the order of the viewer's keys 1 to 7.
    pub const ALL: [Self; 7] = [
        Self::HeightBands,
        Self::DominantBiome,
        Self::BiomeBlend,
        Self::BlendZones,
        Self::Dominant75,
        Self::Purity,
        Self::Slope,
    ];

    /// The mode's name in configs and on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::HeightBands => "height-bands",
            Self::DominantBiome => "dominant-biome",
            Self::BiomeBlend => "biome-blend",
            Self::BlendZones => "blend-zones",
            Self::Dominant75 => "dominant-75",
            Self::Purity => "purity",
            Self::Slope => "slope",
        }
    }

    /// The mode called `name`.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// A name that is no colour mode.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{0}` is not a colour mode (one of: {modes})", modes = ColorMode::ALL.map(ColorMode::name).join(", "))]
pub struct UnknownColorMode(pub String);

impl std::str::FromStr for ColorMode {
    type Err = UnknownColorMode;

    /// Parses the names [`ColorMode::name`] gives (`height-bands`, ..., `dominant-75`).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::from_name(s.trim()).ok_or_else(|| UnknownColorMode(s.escape_debug().to_string()))
    }
}

/// Heights in metres where the bands of [`ColorMode::HeightBands`] change: below `water` is
/// water, then sand, grass, rock, and snow above `rock`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HeightBands {
    /// Top of the water band, metres. By default 6 m.
    pub water: f32,
    /// Top of the sand band, metres. By default 14 m.
    pub sand: f32,
    /// Top of the grass band, metres. By default 120 m.
    pub grass: f32,
    /// Top of the rock band, metres. By default 300 m.
    pub rock: f32,
}

impl Default for HeightBands {
    fn default() -> Self {
        Self {
            water: 6.0,
            sand: 14.0,
            grass: 120.0,
            rock: 300.0,
        }
    }
}

impl HeightBands {
    /// The bands of a world with sea level `sea_level` metres: water below the sea, sand to
    /// 8 m above it, grass to 114 m, rock to 294 m, snow above (the defaults, moved with the
    /// sea). Without a sea there is no water band: sand from the lowest ground to 14 m.
    #[must_use]
    pub fn for_sea_level(sea_level: Option<f64>) -> Self {
        match sea_level {
            Some(sea) => {
                let sea = sea as f32;
                let d = Self::default();
                let rise = sea - d.water;
                Self {
                    water: sea,
                    sand: d.sand + rise,
                    grass: d.grass + rise,
                    rock: d.rock + rise,
                }
            }
            None => Self {
                water: f32::MIN,
                ..Self::default()
            },
        }
    }
}

/// The band colours: water, sand, grass, rock, snow.
pub const BAND_COLOURS: [[u8; 3]; 5] = [
    [38, 92, 170],
    [214, 196, 140],
    [86, 150, 60],
    [120, 112, 104],
    [245, 247, 250],
];

/// The grey of [`ColorMode::Dominant75`] where no biome passes 75 %.
pub const UNDECIDED_GREY: [u8; 3] = [128, 128, 128];

/// The highlight of [`ColorMode::BlendZones`].
pub const BLEND_HIGHLIGHT: [u8; 3] = [255, 40, 190];

/// What a vertex's colour depends on.
#[derive(Debug, Clone, Copy)]
pub(crate) struct VertexFacts<'a> {
    pub height: f32,
    /// Unit normal's y component: cos of the slope angle.
    pub normal_y: f32,
    pub weights: &'a [f32],
}

/// Rounds a channel value in [0, 255] to the nearest integer. `f32::round` is a library call on
/// baseline x86-64 (no SSE4.1), and this runs per vertex: adding 0.5 and truncating is the same
/// for values that are not negative.
#[inline]
#[allow(clippy::manual_clamp)] // `clamp` keeps a NaN, which the conversion below must not see.
fn channel(v: f32) -> u8 {
    // `max` and `min` take a NaN to 0 (as `(v.clamp(0.0, 255.0) + 0.5) as u8` does) and
    // clamp the rest as `clamp` does, so the value is a number in [0.5, 255.5] and the plain
    // truncating conversion is exact: the saturating cast's checks were made per lane, which
    // kept a row's colours out of vector lanes.
    let v = v.max(0.0).min(255.0) + 0.5;
    // SAFETY: `v` is finite and within `i32`'s range (see above).
    unsafe { v.to_int_unchecked::<i32>() as u8 }
}

#[inline]
fn mix(a: [u8; 3], b: [u8; 3], t: f32) -> [u8; 3] {
    std::array::from_fn(|k| channel(f32::from(a[k]) + (f32::from(b[k]) - f32::from(a[k])) * t))
}

#[inline]
fn grey(v: f32) -> [u8; 3] {
    let g = channel(v.clamp(0.0, 1.0) * 255.0);
    [g, g, g]
}

impl ColorMode {
    /// The colour of one vertex. Inlined into the mesh's vertex loop, where the mode does not
    /// change from vertex to vertex.
    #[inline]
    pub(crate) fn colour(
        self,
        f: VertexFacts<'_>,
        biomes: &[[u8; 3]],
        bands: &HeightBands,
    ) -> [u8; 3] {
        // The strongest biome and its weight, for the modes that read it.
        let strongest = || {
            f.weights
                .iter()
                .copied()
                .enumerate()
                .fold(
                    (0, f32::MIN),
                    |acc, (i, w)| if w > acc.1 { (i, w) } else { acc },
                )
        };
        match self {
            Self::HeightBands => {
                let band = [bands.water, bands.sand, bands.grass, bands.rock]
                    .iter()
                    .filter(|&&top| f.height >= top)
                    .count();
                BAND_COLOURS[band]
            }
            Self::DominantBiome => biomes[strongest().0],
            Self::BiomeBlend => {
                let mut rgb = [0.0f32; 3];
                for (w, c) in f.weights.iter().zip(biomes) {
                    for k in 0..3 {
                        rgb[k] += w * f32::from(c[k]);
                    }
                }
                rgb.map(channel)
            }
            Self::BlendZones => {
                let (best, best_w) = strongest();
                let dim = mix(biomes[best], [0, 0, 0], 0.55);
                // 0 where one biome is pure, 1 where the two strongest are equal.
                let mixing = ((1.0 - best_w) * 2.0).clamp(0.0, 1.0);
                if mixing > 0.0 {
                    mix(dim, BLEND_HIGHLIGHT, 0.35 + 0.65 * mixing)
                } else {
                    dim
                }
            }
            Self::Dominant75 => {
                let (best, best_w) = strongest();
                if best_w > 0.75 {
                    biomes[best]
                } else {
                    UNDECIDED_GREY
                }
            }
            Self::Purity => {
                let best_w = strongest().1;
                let n = f.weights.len().max(1) as f32;
                if n <= 1.0 {
                    grey(1.0)
                } else {
                    grey((best_w - 1.0 / n) / (1.0 - 1.0 / n))
                }
            }
            Self::Slope => grey(f.normal_y.clamp(-1.0, 1.0).acos() / std::f32::consts::FRAC_PI_2),
        }
    }
}

/// [`ColorMode::BiomeBlend`] for a run of vertices at once, bit for bit what
/// [`ColorMode::colour`] gives each: `weights[b]` holds biome `b`'s weight at each vertex,
/// `sums` is scratch of one value per vertex and channel, and `out[k][i]` gets channel `k` of
/// vertex `i`. The same additions in the same order per vertex, in plain loops across vertices
/// that the compiler vectorises (see [`crate::simd`]).
#[inline(always)]
pub(crate) fn blend_row(
    weights: &[&[f32]],
    biomes: &[[u8; 3]],
    sums: &mut [Vec<f32>; 3],
    out: &mut [Vec<u8>; 3],
) {
    for ((channel_sum, channel_out), k) in sums.iter_mut().zip(out.iter_mut()).zip(0..) {
        channel_sum.fill(0.0);
        for (plane, c) in weights.iter().zip(biomes) {
            let c = f32::from(c[k]);
            for (s, &w) in channel_sum.iter_mut().zip(plane.iter()) {
                *s += w * c;
            }
        }
        for (o, &s) in channel_out.iter_mut().zip(channel_sum.iter()) {
            *o = channel(s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn band_at(bands: &HeightBands, height: f32) -> [u8; 3] {
        ColorMode::HeightBands.colour(
            VertexFacts {
                height,
                normal_y: 1.0,
                weights: &[1.0],
            },
            &[[0, 0, 0]],
            bands,
        )
    }

    #[test]
    fn a_channel_rounds_as_the_saturating_cast_does() {
        let cast = |v: f32| (v.clamp(0.0, 255.0) + 0.5) as u8;
        let mut values = vec![
            f32::NAN,
            -f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            -0.0,
            0.0,
            f32::MAX,
            f32::MIN,
            f32::MIN_POSITIVE,
        ];
        // Every quarter from -10 to 270 (the ties at .5 among them), and each one's neighbours.
        for k in -40..=1080 {
            let v = k as f32 / 4.0;
            values.extend([v, v.next_down(), v.next_up()]);
        }
        for v in values {
            assert_eq!(channel(v), cast(v), "{v:?}");
        }
    }

    #[test]
    fn the_height_bands_follow_the_sea_level() {
        let sea = HeightBands::for_sea_level(Some(-20.0));
        assert_eq!(band_at(&sea, -20.5), BAND_COLOURS[0], "water below the sea");
        assert_eq!(band_at(&sea, -19.5), BAND_COLOURS[1], "sand above it");
        assert_eq!(
            band_at(&sea, 90.0),
            BAND_COLOURS[2],
            "grass to 114 m above the sea"
        );
        assert_eq!(band_at(&sea, 280.0), BAND_COLOURS[4], "snow 294 m above it");
        let dry = HeightBands::for_sea_level(None);
        assert_eq!(band_at(&dry, -500.0), BAND_COLOURS[1], "no sea, no water");
        assert_eq!(
            HeightBands::for_sea_level(Some(6.0)),
            HeightBands::default()
        );
    }
}
