//! The checks of [`WorldConfig::validate`]: every range in [`crate::limits`], each error naming
//! the field by its dotted path.

use super::{invalid, BiomeConfig, ConfigError, LayoutMap, SpeciesConfig, WorldConfig, MAX_BIOMES};
use crate::curve::Curve;
use crate::limits::*;
use crate::noise::NoiseSettings;

/// Checks every range the pipeline relies on.
pub(super) fn world(c: &WorldConfig) -> Result<(), ConfigError> {
    within("cell", c.cell, CELL_RANGE, "m")?;
    if !(c.chunk_size.is_power_of_two() && (8..=1024).contains(&c.chunk_size)) {
        return Err(invalid(
            "chunk_size",
            format!(
                "must be a power of two from 8 to 1024, got {}",
                c.chunk_size
            ),
        ));
    }
    height("elevation_base", c.elevation_base)?;
    height("elevation_height", c.elevation_height)?;
    if let Some(sea) = c.sea_level {
        height("sea_level", sea)?;
    }
    above_zero_to("blend.factor", c.blend.factor, MAX_BLEND_FACTOR)?;
    within("blend.radius", c.blend.radius, BLEND_RADIUS_RANGE, "m")?;
    above_zero_to("blend.relief", c.blend.relief, MAX_HEIGHT)?;
    c.erosion
        .check()
        .and_then(|()| c.erosion.in_cells(c.cell).map(|_| ()))
        .map_err(|(field, message)| invalid(format!("erosion.{field}"), message))?;
    c.uplift
        .check()
        .map_err(|(field, message)| invalid(format!("uplift.{field}"), message))?;
    let n = c.biomes.len();
    if n == 0 {
        return Err(invalid("biome", "at least one [[biome]] is required"));
    }
    if n > MAX_BIOMES {
        return Err(invalid(
            "biome",
            format!("at most {MAX_BIOMES} biomes are supported, got {n}"),
        ));
    }
    let mw = c.blend.min_weight;
    let most = (1.0 - MIN_WEIGHT_MARGIN) / n as f64;
    if !(mw.is_finite() && (0.0..=most).contains(&mw)) {
        return Err(invalid(
            "blend.min_weight",
            format!(
                "must be at least 0 and at most {most:.6} (just below 1 / biome count, so that \
                 some weight survives it), got {mw}"
            ),
        ));
    }
    for map in LayoutMap::ALL {
        let m = c.layout.map(map);
        let field = format!("layout.{}", map.name());
        noise(&format!("{field}.noise"), &m.noise)?;
        if let Some(keys) = &m.curve {
            curve(&format!("{field}.curve"), keys, Some((0.0, 1.0)))?;
        }
    }
    for (i, b) in c.biomes.iter().enumerate() {
        biome(&format!("biome[{i}]"), b, &c.biomes[..i])?;
    }
    let (lo, hi) = c.height_bounds();
    if !(lo.is_finite() && hi.is_finite() && lo.abs() <= MAX_HEIGHT && hi.abs() <= MAX_HEIGHT) {
        return Err(invalid(
            "biome",
            format!(
                "the heights reach {lo:e} to {hi:e} m (elevation plus baseline plus multiplier \
                 times curve); they must stay within ±{MAX_HEIGHT:e} m"
            ),
        ));
    }
    Ok(())
}

fn biome(field: &str, b: &BiomeConfig, before: &[BiomeConfig]) -> Result<(), ConfigError> {
    name(&format!("{field}.name"), &b.name)?;
    if let Some(j) = before.iter().position(|o| o.name == b.name) {
        return Err(invalid(
            format!("{field}.name"),
            format!(
                "duplicate biome name `{}` (also biome[{j}])",
                b.name.escape_debug()
            ),
        ));
    }
    noise(&format!("{field}.noise"), &b.noise)?;
    height(&format!("{field}.height_multiplier"), b.height_multiplier)?;
    height(&format!("{field}.baseline"), b.baseline)?;
    within(&format!("{field}.hardness"), b.hardness, HARDNESS_RANGE, "")?;
    if let Some(soil) = b.soil_depth {
        within(&format!("{field}.soil_depth"), soil, SOIL_RANGE, " m")?;
    }
    if let Some(depth) = b.breach_depth {
        within(&format!("{field}.breach_depth"), depth, (0.0, 1e6), " m")?;
    }
    within(&format!("{field}.rainfall"), b.rainfall, (0.0, 10.0), "")?;
    if let Some(keys) = &b.curve {
        curve(&format!("{field}.curve"), keys, None)?;
    }
    for (k, sp) in b.species.iter().enumerate() {
        species(&format!("{field}.species[{k}]"), sp, &b.species[..k])?;
    }
    if b.rules.len() > MAX_RULES {
        return Err(invalid(
            format!("{field}.rule"),
            format!("at most {MAX_RULES} rules a biome, got {}", b.rules.len()),
        ));
    }
    for (k, r) in b.rules.iter().enumerate() {
        let rf = format!("{field}.rule[{k}]");
        within(
            &format!("{rf}.min"),
            r.min,
            (-MAX_CURVE_VALUE, MAX_CURVE_VALUE),
            "",
        )?;
        within(
            &format!("{rf}.max"),
            r.max,
            (-MAX_CURVE_VALUE, MAX_CURVE_VALUE),
            "",
        )?;
        if r.min > r.max {
            return Err(invalid(
                format!("{rf}.min"),
                format!("min ({}) must not exceed max ({})", r.min, r.max),
            ));
        }
        within(
            &format!("{rf}.softness"),
            r.softness,
            (MIN_SOFTNESS, MAX_CURVE_VALUE),
            "",
        )?;
    }
    Ok(())
}

fn species(field: &str, sp: &SpeciesConfig, before: &[SpeciesConfig]) -> Result<(), ConfigError> {
    name(&format!("{field}.name"), &sp.name)?;
    if before.iter().any(|o| o.name == sp.name) {
        return Err(invalid(
            format!("{field}.name"),
            format!("duplicate species `{}`", sp.name.escape_debug()),
        ));
    }
    within(
        &format!("{field}.density"),
        sp.density,
        (0.0, MAX_DENSITY),
        "per ha",
    )?;
    within(
        &format!("{field}.min_spacing"),
        sp.min_spacing,
        (MIN_SPACING, MAX_SPACING),
        "m",
    )?;
    above_zero_to(&format!("{field}.max_slope"), sp.max_slope, 90.0)?;
    for (what, [lo, hi], range) in [
        ("altitude", sp.altitude, (-MAX_COORDINATE, MAX_COORDINATE)),
        ("scale", sp.scale, SPECIES_SCALE_RANGE),
    ] {
        within(&format!("{field}.{what}"), lo, range, "")?;
        within(&format!("{field}.{what}"), hi, range, "")?;
        if lo > hi {
            return Err(invalid(
                format!("{field}.{what}"),
                format!("needs min <= max, got [{lo}, {hi}]"),
            ));
        }
    }
    Ok(())
}

/// A name: not blank, at most [`MAX_NAME_CHARS`] characters, no control characters.
fn name(field: &str, name: &str) -> Result<(), ConfigError> {
    if name.trim().is_empty() {
        return Err(invalid(field, "must not be empty"));
    }
    if name.chars().count() > MAX_NAME_CHARS {
        return Err(invalid(
            field,
            format!(
                "at most {MAX_NAME_CHARS} characters, got {}",
                name.chars().count()
            ),
        ));
    }
    if name.chars().any(char::is_control) {
        return Err(invalid(
            field,
            format!(
                "must not hold control characters, got `{}`",
                name.escape_debug()
            ),
        ));
    }
    Ok(())
}

fn noise(field: &str, n: &NoiseSettings) -> Result<(), ConfigError> {
    let (lo, hi) = OCTAVE_RANGE;
    if !(lo..=hi).contains(&n.octaves) {
        return Err(invalid(
            format!("{field}.octaves"),
            format!("must be {lo} to {hi}, got {}", n.octaves),
        ));
    }
    above_zero_to(
        &format!("{field}.persistence"),
        n.persistence,
        MAX_PERSISTENCE,
    )?;
    within(
        &format!("{field}.scale"),
        n.scale,
        (MIN_WAVELENGTH, MAX_SCALE),
        "m",
    )?;
    within(
        &format!("{field}.lacunarity"),
        n.lacunarity,
        (1.0, MAX_LACUNARITY),
        "",
    )?;
    let finest = n.scale / n.lacunarity.powi(n.octaves as i32 - 1);
    if finest < MIN_WAVELENGTH {
        return Err(invalid(
            format!("{field}.lacunarity"),
            format!(
                "the finest octave's wavelength (scale / lacunarity^(octaves - 1)) is {finest:e} m, \
                 below {MIN_WAVELENGTH} m; lower the lacunarity or the octaves, or raise the scale"
            ),
        ));
    }
    for (axis, v) in ["x", "z"].iter().zip(n.offset) {
        within(
            &format!("{field}.offset.{axis}"),
            v,
            (-MAX_COORDINATE, MAX_COORDINATE),
            "m",
        )?;
    }
    Ok(())
}

fn curve(field: &str, keys: &[[f64; 2]], outputs: Option<(f64, f64)>) -> Result<(), ConfigError> {
    Curve::new(keys).map_err(|e| invalid(field, e.to_string()))?;
    if let Some((lo, hi)) = outputs {
        if let Some((i, k)) = keys
            .iter()
            .enumerate()
            .find(|(_, k)| !(lo..=hi).contains(&k[1]))
        {
            return Err(invalid(
                format!("{field}[{i}]"),
                format!("output {} must lie in [{lo}, {hi}]", k[1]),
            ));
        }
    }
    Ok(())
}

/// `v` finite and in `[lo, hi]`; `unit` for the message.
fn within(field: &str, v: f64, (lo, hi): (f64, f64), unit: &str) -> Result<(), ConfigError> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(())
    } else {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        Err(invalid(
            field,
            format!(
                "must lie in [{}, {}]{unit}, got {}",
                number(lo),
                number(hi),
                number(v)
            ),
        ))
    }
}

/// `v` finite, above 0 and at most `hi`.
fn above_zero_to(field: &str, v: f64, hi: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v > 0.0 && v <= hi {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("must lie in (0, {}], got {}", number(hi), number(v)),
        ))
    }
}

/// A height term in metres.
fn height(field: &str, v: f64) -> Result<(), ConfigError> {
    within(field, v, (-MAX_HEIGHT, MAX_HEIGHT), "m")
}

/// A number as a message shows it: scientific where plain digits would run long.
pub(super) fn number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e7).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}
