//! The `[erosion]` table: every parameter with its default, unit and valid range.

use serde::{Deserialize, Serialize};

/// Droplet hydraulic and thermal erosion settings (`[erosion]`).
///
/// Horizontal distances are in cells (a droplet moves one cell a step), except the `_m` fields,
/// in metres, which the field's cell size turns into cells. Heights enter the
/// droplet physics in units of `height_unit` metres: the published parameters were tuned on
/// maps whose whole relief is about one unit, so a unit of a few hundred metres keeps their
/// balance of speed, capacity and erosion on terrain in metres.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ErosionConfig {
    /// Droplets per cell of the field, at least 0. Used when `droplets` is not set, so a world
    /// gets the same rain per area at any resolution. By default 1.
    pub droplets_per_cell: f64,
    /// Total droplets, overriding `droplets_per_cell`. By default not set.
    pub droplets: Option<u64>,
    /// Metres of one height unit of the droplet physics, above 0, at most 10^6. By default 200 m.
    pub height_unit: f64,
    /// How much a droplet keeps its direction (0 follows the slope only, below 1). By default 0.1.
    pub inertia: f64,
    /// Sediment a droplet can carry per unit of slope, speed and water, above 0, at most 10^6.
    /// By default 4.
    pub capacity: f64,
    /// Least slope used in the capacity (Beyer's minimum slope), 0 to 10^6: above 0, flat
    /// ground still carries sediment away, which pits it; at 0, droplets on flats only lay
    /// down what they carry. By default 0.
    pub min_slope: f64,
    /// Fraction of free capacity eroded a step, in (0, 1]. By default 0.1.
    pub erode_speed: f64,
    /// Fraction of excess sediment deposited a step, in (0, 1]. By default 0.1.
    pub deposit_speed: f64,
    /// Fraction of water evaporating a step, in [0, 1). By default 0.01.
    pub evaporation: f64,
    /// Gravity in the speed update, above 0, at most 10^6 (cells per step squared per unit of
    /// slope). By default 4.
    pub gravity: f64,
    /// Steps before a droplet dies, 1 to 1024. By default 30.
    pub max_lifetime: u32,
    /// Water of a new droplet, above 0, at most 10^6. By default 1.
    pub initial_water: f64,
    /// Speed of a new droplet in cells per step, 0 to 10^6. By default 1.
    pub initial_speed: f64,
    /// Radius of the erosion brush in cells, 1 to 16. By default 5 (20 m at the default 4 m
    /// cell): a narrower brush cuts rills a cell or two wide that roughen flat ground (at 3,
    /// the default world's desert and plains reach 7.3x and 3.3x their un-eroded |Laplacian|
    /// p99; at 5, 3.4x and 2.2x, for 1.4x the droplets' time).
    pub radius: u32,
    /// The brush radius in metres, replacing `radius` where set: the field's cell size turns it
    /// into cells (rounded; at least 1, and a length over 16 cells is refused), so the brush
    /// keeps its size on the ground at any resolution (`generate --cell 2` with `radius_m = 20`
    /// erodes through 10 cells, `--cell 32` through 1). By default not set.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radius_m: Option<f64>,
    /// How far a droplet runs before it dies, metres, replacing `max_lifetime` where set (a
    /// droplet moves one cell a step: the field's cell size turns it into steps, rounded; at
    /// least 1, and over 1024 is refused). By default not set.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lifetime_m: Option<f64>,
    /// How strongly the humidity map scales rainfall, in [0, 1]: 0 rains evenly, 1 makes a
    /// droplet's water proportional to humidity (mean 1). By default 0.5.
    pub humidity_rainfall: f64,
    /// Settling iterations, 0 to 10,000: the sediment erosion laid down (the cells' height above
    /// where they stood before erosion) creeps downhill by linear diffusion, only that loose
    /// layer moving, so fans and valley floors the droplets build a brush at a time turn into
    /// smooth sheets while the rock they cut keeps its shape. By default 30 (the default
    /// world's plains interiors: 3.6x their un-eroded |Laplacian| p99 without it, 1.7x with it).
    pub settle_iterations: u32,
    /// Fraction of the height difference to each of the four neighbours that loose sediment
    /// moves an iteration, in (0, 0.25] (above 0.25 the explicit diffusion overshoots). By
    /// default 0.2.
    pub settle_rate: f64,
    /// Soil that creeps with the sediment, metres, 0 to 100, where a biome sets none of its
    /// own (`[[biome]] soil_depth`) and on fields without biomes: besides what erosion laid
    /// down, settling may move this much of every cell's ground on land (a mantle of weathered
    /// soil over the rock), so the concave creases where a filled hollow's flat floor meets
    /// the slope above it, or a rill's banks, round off as soil slumps into them. No cell ends
    /// more than its soil below where it stood. By default 1 m.
    pub soil_depth: f64,
    /// Thermal erosion iterations, 0 to 10000. By default 20.
    pub thermal_iterations: u32,
    /// Talus angle in degrees, in (0, 90): slopes steeper than this shed material. By default 40.
    pub talus_angle: f64,
    /// Fraction of the excess over the talus angle moved per iteration, in (0, 0.5]. By default 0.25.
    pub thermal_rate: f64,
    /// Fill the input's depressions before the droplets run (Priority-Flood with a gradient of
    /// a millimetre a cell, Barnes et al. 2014), so every cell drains to the field's edge.
    /// By default off.
    pub fill_pits: bool,
    /// Fill the shallow depressions left at the end (sediment settling flat, within a
    /// millimetre a cell, in the hollows the droplets leave), so that they drain; hollows
    /// deeper than `fill_depth` keep their shape. For finite fields (`generate`, `export`); the
    /// explorer's and `tiles`' erosion tiles, which must agree at their seams, leave it out.
    /// By default on.
    pub fill_after: bool,
    /// The deepest depression `fill_after` fills, metres, 0 to 10^6 (10^6 fills every one).
    /// By default 2 m.
    pub fill_depth: f64,
    /// The deepest cut, metres, 0 to 10^6 (0: none), by which the outlet of a closed basin
    /// is lowered, as a lake's outflow incises its sill until it drains (breaching: Soille
    /// 2004, Lindsay 2016): on a grid of `breach_cell` metres, before the fluvial pass and
    /// again after the thermal steps, each basin drains through a valley cut in its
    /// rim from its lowest point, and one that needs a deeper cut keeps a lake behind a sill
    /// lowered this far (per biome: `[[biome]] breach_depth`). Without it the low ground
    /// between a world's ranges and hills is a chain of closed basins, lakes at their spill
    /// level. For finite fields (`generate`, `export`); the explorer's and `tiles`' erosion
    /// tiles leave it out. By default 50: the default world's Hack exponent at 32 km comes to
    /// real land's (0.47 and 0.48 on two seeds, 0.37 and 0.44 without).
    pub breach_depth: f64,
    /// Side, metres, 1 to 10^4, of the grid the breach cuts on (a field of larger cells is cut
    /// on its own cells): its valleys are about three of these wide, their walls no steeper
    /// than the rim they cut allows over that width. On the 32 m grid of the fluvial pass the
    /// cuts are gorges whose walls the droplets gully (the default world's plains at 4 m to
    /// 2.2x-7.2x their un-eroded |Laplacian| p99); at 256 m, broad valleys (1.0x-2.2x). By
    /// default 256 m.
    pub breach_cell: f64,
    /// Stream-power fluvial erosion on a coarse grid before the droplets
    /// (`[erosion.fluvial]`): valleys and river networks at the kilometre scale, for finite
    /// fields (`generate`, `export`) and tiled ranges (`tiles`, through
    /// [`crate::join::valleys`]); the endless explorer's erosion tiles leave it out. On by
    /// default.
    pub fluvial: FluvialConfig,
}

/// Stream-power fluvial erosion (`[erosion.fluvial]`): `dh/dt = U - K A^m S^n + D ∇²h`,
/// solved implicitly (Braun and Willett 2013) on a grid of `cell` metres laid over the field;
/// the change in height is carried back to the field's own cells. Drainage area `A` is in
/// square metres, slope `S` in metres a metre, time in years.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FluvialConfig {
    /// Whether the pass runs. By default on.
    pub enabled: bool,
    /// Side of the coarse grid's cells in metres, 1 to 10^4 (a field of larger cells is solved
    /// on its own cells). By default 32 m.
    pub cell: f64,
    /// Years simulated, above 0, at most 10^9. By default 200,000.
    pub years: f64,
    /// Time steps the years are split into, 1 to 10,000. By default 40.
    pub steps: u32,
    /// Erodibility `K` in m^(1-2m) a year, above 0, at most 1 (scaled per cell by the biomes'
    /// hardness). By default 2 x 10^-5.
    pub k: f64,
    /// Drainage area exponent `m`, 0 to 2. By default 0.5.
    pub m: f64,
    /// Slope exponent `n`, 0.5 to 4 (1 is solved in closed form, others by Newton's method).
    /// By default 1.
    pub n: f64,
    /// Uplift `U` in metres a year, 0 to 1, added everywhere but at the outlets. By default 0.
    pub uplift: f64,
    /// Least drainage area of a channel, square metres, 0 to 10^12: cells with less upstream
    /// are hillslopes, shaped by diffusion only (stream power there would wear every slope
    /// away). By default 10^5 m² (a tenth of a square kilometre).
    pub channel_area: f64,
    /// Hillslope diffusivity `D` in square metres a year, 0 to 10^4. By default 0.01.
    pub diffusion: f64,
}

impl Default for FluvialConfig {
    fn default() -> Self {
        Self {
            enabled: true,
            cell: 32.0,
            years: 200_000.0,
            steps: 40,
            k: 2e-5,
            m: 0.5,
            n: 1.0,
            uplift: 0.0,
            channel_area: 1e5,
            diffusion: 0.01,
        }
    }
}

impl FluvialConfig {
    fn check(&self) -> Result<(), FieldError> {
        let ranges: [(&'static str, f64, Bound, Bound); 9] = [
            (
                "fluvial.channel_area",
                self.channel_area,
                (0.0, true),
                (1e12, true),
            ),
            ("fluvial.cell", self.cell, (1.0, true), (1e4, true)),
            ("fluvial.years", self.years, (0.0, false), (1e9, true)),
            (
                "fluvial.steps",
                f64::from(self.steps),
                (1.0, true),
                (1e4, true),
            ),
            ("fluvial.k", self.k, (0.0, false), (1.0, true)),
            ("fluvial.m", self.m, (0.0, true), (2.0, true)),
            ("fluvial.n", self.n, (0.5, true), (4.0, true)),
            ("fluvial.uplift", self.uplift, (0.0, true), (1.0, true)),
            (
                "fluvial.diffusion",
                self.diffusion,
                (0.0, true),
                (1e4, true),
            ),
        ];
        for (name, v, (lo, lo_in), (hi, hi_in)) in ranges {
            range(name, v, lo, lo_in, hi, hi_in)?;
        }
        Ok(())
    }
}

impl Default for ErosionConfig {
    fn default() -> Self {
        Self {
            droplets_per_cell: 1.0,
            droplets: None,
            height_unit: 200.0,
            inertia: 0.1,
            capacity: 4.0,
            min_slope: 0.0,
            erode_speed: 0.1,
            deposit_speed: 0.1,
            evaporation: 0.01,
            gravity: 4.0,
            max_lifetime: 30,
            initial_water: 1.0,
            initial_speed: 1.0,
            radius: 5,
            radius_m: None,
            lifetime_m: None,
            humidity_rainfall: 0.5,
            settle_iterations: 30,
            settle_rate: 0.2,
            soil_depth: 1.0,
            thermal_iterations: 20,
            talus_angle: 40.0,
            thermal_rate: 0.25,
            fill_pits: false,
            fill_after: true,
            fill_depth: 2.0,
            breach_depth: 50.0,
            breach_cell: 256.0,
            fluvial: FluvialConfig::default(),
        }
    }
}

/// One end of a range: the value and whether it is included.
type Bound = (f64, bool);

/// One field out of range: its name under `erosion.` and what is wrong.
type FieldError = (&'static str, String);

fn range(
    name: &'static str,
    v: f64,
    lo: f64,
    lo_inclusive: bool,
    hi: f64,
    hi_inclusive: bool,
) -> Result<(), FieldError> {
    let ok = v.is_finite()
        && (if lo_inclusive { v >= lo } else { v > lo })
        && (if hi_inclusive { v <= hi } else { v < hi });
    if ok {
        Ok(())
    } else {
        let (l, h) = (
            if lo_inclusive { "[" } else { "(" },
            if hi_inclusive { "]" } else { ")" },
        );
        let hi = if hi.is_infinite() {
            "inf".to_string()
        } else {
            hi.to_string()
        };
        Err((name, format!("must lie in {l}{lo}, {hi}{h}, got {v}")))
    }
}

impl ErosionConfig {
    /// Checks every parameter's range.
    ///
    /// # Errors
    /// The first field out of range.
    pub(crate) fn check(&self) -> Result<(), FieldError> {
        // Upper bounds keep the droplet physics finite in f32; `true` includes the bound.
        const BIG: f64 = 1e6;
        let ranges: [(&'static str, f64, Bound, Bound); 23] = [
            ("fill_depth", self.fill_depth, (0.0, true), (BIG, true)),
            ("breach_depth", self.breach_depth, (0.0, true), (BIG, true)),
            ("breach_cell", self.breach_cell, (1.0, true), (1e4, true)),
            (
                "droplets_per_cell",
                self.droplets_per_cell,
                (0.0, true),
                (1e4, true),
            ),
            ("height_unit", self.height_unit, (0.0, false), (BIG, true)),
            ("inertia", self.inertia, (0.0, true), (1.0, false)),
            ("capacity", self.capacity, (0.0, false), (BIG, true)),
            ("min_slope", self.min_slope, (0.0, true), (BIG, true)),
            ("erode_speed", self.erode_speed, (0.0, false), (1.0, true)),
            (
                "deposit_speed",
                self.deposit_speed,
                (0.0, false),
                (1.0, true),
            ),
            ("evaporation", self.evaporation, (0.0, true), (1.0, false)),
            ("gravity", self.gravity, (0.0, false), (BIG, true)),
            (
                "max_lifetime",
                f64::from(self.max_lifetime),
                (1.0, true),
                (1024.0, true),
            ),
            (
                "initial_water",
                self.initial_water,
                (0.0, false),
                (BIG, true),
            ),
            (
                "initial_speed",
                self.initial_speed,
                (0.0, true),
                (BIG, true),
            ),
            ("radius", f64::from(self.radius), (1.0, true), (16.0, true)),
            (
                "humidity_rainfall",
                self.humidity_rainfall,
                (0.0, true),
                (1.0, true),
            ),
            (
                "settle_iterations",
                f64::from(self.settle_iterations),
                (0.0, true),
                (1e4, true),
            ),
            ("settle_rate", self.settle_rate, (0.0, false), (0.25, true)),
            ("soil_depth", self.soil_depth, (0.0, true), (100.0, true)),
            (
                "thermal_iterations",
                f64::from(self.thermal_iterations),
                (0.0, true),
                (1e4, true),
            ),
            ("talus_angle", self.talus_angle, (0.0, false), (90.0, false)),
            ("thermal_rate", self.thermal_rate, (0.0, false), (0.5, true)),
        ];
        for (name, v, (lo, lo_in), (hi, hi_in)) in ranges {
            range(name, v, lo, lo_in, hi, hi_in)?;
        }
        for (name, v) in [("radius_m", self.radius_m), ("lifetime_m", self.lifetime_m)] {
            if let Some(v) = v {
                range(name, v, 0.0, false, BIG, true)?;
            }
        }
        self.fluvial.check()
    }

    /// These settings for a field of `cell` metres: `radius_m` and `lifetime_m`, where set,
    /// turned into `radius` (cells) and `max_lifetime` (steps of one cell), rounded; a length
    /// under half a cell comes to one cell, the least the field can hold.
    ///
    /// # Errors
    /// The field whose length comes to too many cells at this cell size.
    pub(crate) fn in_cells(&self, cell: f64) -> Result<Self, FieldError> {
        let mut out = self.clone();
        let cells = |name: &'static str, metres: f64, most: f64, unit: &str| {
            let n = (metres / cell).round().max(1.0);
            if n <= most {
                Ok(n)
            } else {
                Err((
                    name,
                    format!(
                        "{metres} m is {n} {unit} of {cell} m cells; it must come to 1 to {most}"
                    ),
                ))
            }
        };
        if let Some(m) = self.radius_m {
            out.radius = cells("radius_m", m, 16.0, "cells")? as u32;
            out.radius_m = None;
        }
        if let Some(m) = self.lifetime_m {
            out.max_lifetime = cells("lifetime_m", m, 1024.0, "steps")? as u32;
            out.lifetime_m = None;
        }
        Ok(out)
    }

    /// Droplets for a field of `cells` cells.
    #[must_use]
    pub fn droplet_count(&self, cells: usize) -> u64 {
        self.droplets
            .unwrap_or_else(|| (self.droplets_per_cell * cells as f64).round() as u64)
    }

    /// Cells a droplet can reach from where it starts: one a step, the brush radius, and the
    /// bilinear corners (of settings in cells: see [`Self::resolved`]).
    #[must_use]
    pub fn reach(&self) -> usize {
        self.max_lifetime as usize + self.radius as usize + 2
    }

    /// Cells beyond which settling moves next to nothing: three standard deviations of its
    /// diffusion (`2 * settle_rate * settle_iterations` cells squared along each axis).
    #[must_use]
    pub fn settle_reach(&self) -> usize {
        (3.0 * (2.0 * self.settle_rate * f64::from(self.settle_iterations)).sqrt()).ceil() as usize
    }
}
