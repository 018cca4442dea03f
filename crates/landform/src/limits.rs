//! The ranges every config value and region must lie in, in one place. Each bound keeps the
//! pipeline's f32 and f64 arithmetic finite and its memory and time bounded; the README lists
//! them for users.

/// Largest |coordinate| in metres: regions, origins and noise offsets beyond it are refused
/// (the noise keeps millimetre precision up to here).
pub const MAX_COORDINATE: f64 = 1e9;

/// Smallest and largest metres between samples.
pub const CELL_RANGE: (f64, f64) = (1e-3, 1e5);

/// Largest |metres| of any height term: `elevation_base`, `elevation_height`, each biome's
/// `baseline` and `height_multiplier`, and the heights they reach together.
pub const MAX_HEIGHT: f64 = 1e5;

/// Largest |value| of a curve key's input or output.
pub const MAX_CURVE_VALUE: f64 = 1e6;

/// Least distance between two curve keys' inputs (in f32, as the curve is evaluated).
pub const MIN_CURVE_STEP: f64 = 1e-6;

/// Octaves of one noise.
pub const OCTAVE_RANGE: (u32, u32) = (1, 16);

/// Largest persistence (amplitude factor per octave).
pub const MAX_PERSISTENCE: f64 = 16.0;

/// Largest lacunarity (frequency factor per octave).
pub const MAX_LACUNARITY: f64 = 16.0;

/// Smallest metres of a noise's finest octave (`scale / lacunarity^(octaves - 1)`).
pub const MIN_WAVELENGTH: f64 = 1e-3;

/// Largest noise `scale`, metres.
pub const MAX_SCALE: f64 = 1e9;

/// Largest blending factor (the power presences are raised to).
pub const MAX_BLEND_FACTOR: f64 = 16.0;

/// Range of `blend.radius`, metres: above 10 m the weight lattice (half the radius apart) never
/// holds more nodes than a grid of 5 m cells would samples, and 100 km is wider than any biome.
pub const BLEND_RADIUS_RANGE: (f64, f64) = (10.0, 1e5);

/// The minimum weight must stay this far below `1 / biome count`, relatively, so that some
/// weight survives the threshold in f32 even where every biome is equally present.
pub const MIN_WEIGHT_MARGIN: f64 = 1e-3;

/// Most rules one biome may have (added rule values stay small enough to raise to any
/// blending factor in f32).
pub const MAX_RULES: usize = 16;

/// Smallest rule softness (its reciprocal must be finite in f32).
pub const MIN_SOFTNESS: f64 = 1e-6;

/// Smallest and largest biome hardness.
pub const HARDNESS_RANGE: (f64, f64) = (1e-3, 1e3);
/// Metres of soil a biome or the erosion settings may give the settling (`soil_depth`).
pub const SOIL_RANGE: (f64, f64) = (0.0, 100.0);

/// Smallest species spacing, metres: each spacing-sized cell of a chunk is a candidate.
pub const MIN_SPACING: f64 = 0.25;

/// Largest species spacing, metres.
pub const MAX_SPACING: f64 = 1e4;

/// Largest density, instances per hectare.
pub const MAX_DENSITY: f64 = 1e6;

/// Smallest and largest species scale factor.
pub const SPECIES_SCALE_RANGE: (f64, f64) = (1e-3, 1e3);

/// Largest config text, bytes: no real config comes near it, and it bounds the parser's memory.
pub const MAX_CONFIG_BYTES: usize = 1 << 20;

/// Longest biome or species name, characters.
pub const MAX_NAME_CHARS: usize = 64;
