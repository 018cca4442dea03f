//! The settings of biomes shaped by uplift and rivers (`[uplift]`), shared by every biome whose
//! `shape` is `uplift`: their uplift patterns are blended by weight and evolve together.

use serde::{Deserialize, Serialize};

/// The most an uplift biome's ranges rise above its baseline, in multipliers: the steady state
/// is cut there, so that [`super::WorldConfig::height_bounds`] holds for ranges of any size
/// (ranges of 30 km reach about twice the multiplier).
pub const RELIEF_CAP: f64 = 3.0;

/// How a biome's relief is made (`biome.shape`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Shape {
    /// The first document's: `baseline + height_multiplier * curve(noise)`.
    #[default]
    Noise,
    /// Ranges raised by tectonic uplift and carved by rivers: the biome's curved noise is an
    /// uplift pattern, the landscape is the steady state of the stream-power law over it
    /// (ridges, spurs, branching valleys), about `height_multiplier` metres high in ranges a
    /// few kilometres across, with `uplift.detail` of the noise laid on top.
    Uplift,
}

impl Shape {
    /// The name in a config file.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Noise => "noise",
            Self::Uplift => "uplift",
        }
    }
}

/// Settings of the uplift biomes' evolution (`[uplift]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct UpliftConfig {
    /// Metres between the nodes of the world-anchored lattice the ranges evolve on, 8 to 1000:
    /// the finest valley the rivers cut is about two of them wide. By default 32 m.
    pub cell: f64,
    /// The channels' concavity `θ = m / n` of the stream-power law, 0.1 to 1: how fast a
    /// river's slope falls as its catchment grows (real ranges: 0.3 to 0.6). By default 0.45.
    pub concavity: f64,
    /// Square metres upstream where channels begin, above the square of `cell` and at most
    /// 10^7: above them hillslopes stand at the channel heads' slope. By default 4000 m².
    pub channel_area: f64,
    /// The steepest hillslope, degrees, 5 to 80. By default 45°.
    pub max_slope: f64,
    /// Share of the biome's `height_multiplier` its curved noise adds on top of the ranges, 0
    /// to 1: the detail below the lattice. By default 0.05.
    pub detail: f64,
    /// Rounds of routing and steady state, 1 to 32: each re-routes the rivers over the last
    /// round's landscape. By default 4.
    pub rounds: u32,
    /// Lattice nodes a side of a window's core, 16 to 2048: the ranges are solved a window at a
    /// time, over the core and a third of it around, and neighbouring windows cross-fade over a
    /// sixteenth of it each side of their edge. Larger windows join fewer times and keep larger
    /// ranges whole, and cost more before the first view (a window of 384 takes about 0.25 s).
    /// By default 384.
    pub window: u32,
    /// Passes of hillslope diffusion over the steady state, 0 to 32: they round the ridges and
    /// hillslopes, which the lattice alone leaves as sharp facets; channels (from
    /// `channel_area`) keep their stream-power slopes. By default 4.
    pub smoothing: u32,
}

impl Default for UpliftConfig {
    fn default() -> Self {
        Self {
            cell: 32.0,
            concavity: 0.45,
            channel_area: 4e3,
            max_slope: 45.0,
            detail: 0.05,
            rounds: 4,
            window: 384,
            smoothing: 4,
        }
    }
}

impl UpliftConfig {
    /// The first field out of range, with its message.
    pub(super) fn check(&self) -> Result<(), (&'static str, String)> {
        let within = |field: &'static str, v: f64, (lo, hi): (f64, f64), unit: &str| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err((field, format!("must be from {lo} to {hi}{unit}, got {v}")))
            }
        };
        within("cell", self.cell, (8.0, 1000.0), " m")?;
        within("concavity", self.concavity, (0.1, 1.0), "")?;
        within("max_slope", self.max_slope, (5.0, 80.0), "°")?;
        within("detail", self.detail, (0.0, 1.0), "")?;
        let least = self.cell * self.cell;
        if !(self.channel_area.is_finite() && self.channel_area > least && self.channel_area <= 1e7)
        {
            return Err((
                "channel_area",
                format!(
                    "must be above uplift.cell squared ({least} m²) and at most 1e7 m², got {}",
                    self.channel_area
                ),
            ));
        }
        if !(16..=2048).contains(&self.window) {
            return Err((
                "window",
                format!("must be from 16 to 2048 nodes, got {}", self.window),
            ));
        }
        if self.smoothing > 32 {
            return Err((
                "smoothing",
                format!("must be from 0 to 32, got {}", self.smoothing),
            ));
        }
        if !(1..=32).contains(&self.rounds) {
            return Err((
                "rounds",
                format!("must be from 1 to 32, got {}", self.rounds),
            ));
        }
        Ok(())
    }
}
