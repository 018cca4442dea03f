//! Flags, parsed by clap into plain structs, then resolved into pipeline objects.

use std::path::PathBuf;

use std::ops::Range;

use anyhow::anyhow;
use clap::{Args, Parser, Subcommand, ValueEnum};
use landform::mesh::ColorMode;
use landform::{Region, WorldConfig};
use landform_io::engine::Engine;
use landform_io::options::{parse_color_mode, parse_numbers, WorldSource};

use crate::Failure;

/// Biome-first procedural worlds: heightmaps, splat maps and previews from a seed.
#[derive(Debug, Parser)]
#[command(name = "landform", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Generate a world region and write its heightmaps, maps and previews to a folder.
    Generate(GenerateArgs),
    /// Export a region as a mesh (GLB, OBJ), 16-bit heightmaps and splat maps.
    Export(ExportArgs),
    /// Write a rectangle of tiles (heightmaps, splat maps, vegetation) with a manifest, or
    /// check one (`tiles verify DIR`).
    #[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
    Tiles(TilesArgs),
    /// List or print the embedded presets.
    #[command(subcommand)]
    Preset(PresetCommand),
    /// Measure noise and world generation speed against peer libraries, side by side.
    Bench(BenchArgs),
    /// Measure a world's biome borders: slope and curvature of each blend zone against the
    /// interiors of the biomes it joins, the worst places, continuity; optionally
    /// `analyze.json` and `borders.png`.
    Analyze(AnalyzeArgs),
}

/// `landform preset ...`
#[derive(Debug, Subcommand)]
pub enum PresetCommand {
    /// List the embedded presets.
    List,
    /// Print a preset's TOML, to start a config from.
    Show {
        /// Preset name.
        name: String,
    },
}

/// Which world, and which part of it.
#[derive(Debug, Args, Clone)]
pub struct WorldArgs {
    /// World config file (TOML).
    #[arg(long, value_name = "FILE", conflicts_with = "preset")]
    pub config: Option<PathBuf>,
    /// Embedded preset (see `landform preset list`). By default `default`.
    #[arg(long, value_name = "NAME")]
    pub preset: Option<String>,
    /// Override the config's world seed.
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Override one config field, `KEY=VALUE` with a dotted key (`blend.factor=3`,
    /// `biome.desert.height_multiplier=200`, `layout.elevation.noise.octaves=5`,
    /// `biome.mountains.rule.0.min=0.5`); repeatable, applied in order.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Samples per side, `W` or `WxH`.
    #[arg(long, value_name = "W[xH]", default_value = "1024", value_parser = parse_size)]
    pub size: (usize, usize),
    /// Metres between samples. By default the config's `cell`.
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub cell: Option<f64>,
    /// World position of the first sample, `X,Z` metres.
    #[arg(long, value_name = "X,Z", default_value = "0,0", value_parser = parse_origin, allow_hyphen_values = true)]
    pub origin: [f64; 2],
    /// Allow sizes whose memory estimate exceeds 2 GiB.
    #[arg(long)]
    pub force: bool,
}

/// Where a command writes.
#[derive(Debug, Args, Clone)]
pub struct OutputArgs {
    /// Output folder; written beside itself and moved into place when complete. An existing
    /// folder is replaced only if it is empty or Landform wrote it.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Replace `--out` even if it holds files Landform did not write (they are deleted).
    #[arg(long)]
    pub overwrite: bool,
}

impl OutputArgs {
    /// Starts the output folder.
    ///
    /// # Errors
    /// Exit code 2 if `--out` is a file or a folder of someone else's files, 1 if the system
    /// refuses.
    pub fn create(&self) -> Result<landform_io::OutputDir, Failure> {
        landform_io::OutputDir::create(&self.out, self.overwrite).map_err(Failure::io)
    }
}

/// `landform analyze`
#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    /// The world and region.
    #[command(flatten)]
    pub world: WorldArgs,
    /// Blending method to measure (`heights`, `parameters`, `smoothed`, `adaptive`), in place of
    /// the config's `blend.method`.
    #[arg(long, value_name = "M")]
    pub method: Option<String>,
    /// Erode the world first (the config's `[erosion]`, as `generate --erosion` does), so the
    /// drainage measured is the eroded land's.
    #[arg(long)]
    pub erosion: bool,
    /// Measure the drainage and relief of a height field read from a file instead of a world:
    /// a real DEM or a Landform heightmap (greyscale PNG, `.r16`, `.raw`, or a single-band
    /// GeoTIFF `.tif`); needs `--cell` (square cells, metres), except a GeoTIFF whose tags
    /// give its pixel size (projected metres or feet, or degrees, which become metres at its
    /// latitude; cells that are not square are resampled to square ones).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["method", "erosion", "config", "preset"])]
    pub dem: Option<PathBuf>,
    /// The DEM's samples a side, `WxH`, for a RAW file that is not square.
    #[arg(long, value_name = "WxH", requires = "dem", value_parser = parse_size)]
    pub dem_size: Option<(usize, usize)>,
    /// Metres of the DEM's lowest and highest value (0 and 65535, or 255 for 8 bits),
    /// `MIN,MAX`. By default the `height_range` of a Landform JSON file beside it, else each
    /// value is its own height in metres.
    #[arg(
        long,
        value_name = "MIN,MAX",
        requires = "dem",
        allow_hyphen_values = true
    )]
    pub height_range: Option<String>,
    /// Folder for `analyze.json` (and `borders.png` for a world); without it the report is only
    /// printed.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Replace `--out` even if it holds files Landform did not write (they are deleted).
    #[arg(long, requires = "out")]
    pub overwrite: bool,
}

/// `landform generate`
#[derive(Debug, Args)]
pub struct GenerateArgs {
    /// The world and region.
    #[command(flatten)]
    pub world: WorldArgs,
    /// Where to write.
    #[command(flatten)]
    pub output: OutputArgs,
    /// Erode the world (the config's `[erosion]` settings) and write its masks and flow map.
    #[arg(long)]
    pub erosion: bool,
}

/// `landform export`
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The world and region.
    #[command(flatten)]
    pub world: WorldArgs,
    /// What to write; repeat or separate with commas.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "all")]
    pub format: Vec<Format>,
    /// Vertex colours of the mesh.
    /// (`height-bands`, `dominant-biome`, `biome-blend`, `blend-zones`, `dominant-75`, `purity`,
    /// `slope`).
    #[arg(long, default_value = "biome-blend", value_parser = parse_color_mode)]
    pub color_mode: ColorMode,
    /// Level of detail: every 2^N-th sample becomes a vertex (cells must divide by 2^N).
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u32).range(0..=10))]
    pub lod: u32,
    /// Clockwise front faces (Unity) instead of counter-clockwise (glTF, Godot, Blender).
    #[arg(long = "clockwise")]
    pub winding_cw: bool,
    /// Flat shading: a normal per face.
    #[arg(long)]
    pub flat: bool,
    /// Hang skirts below the mesh edges so neighbouring tiles of other LODs leave no crack.
    #[arg(long)]
    pub skirts: bool,
    /// Erode the region first (the config's `[erosion]` settings).
    #[arg(long = "erosion")]
    pub world_erosion: bool,
    /// Write what a game engine's own importer takes instead of `--format`'s files (`unity`,
    /// `unreal` or `godot`): heightmap, layers and plants in its sizes, orders, units and axes,
    /// with `import.json`, `IMPORT.md` and an importer script.
    #[arg(long, value_name = "ENGINE", value_parser = parse_engine, conflicts_with = "format")]
    pub engine: Option<Engine>,
    /// With `--engine`: snap `--size` to the nearest size the engine takes (said on stdout)
    /// instead of refusing it.
    #[arg(long, requires = "engine")]
    pub fit: bool,
    /// Where to write.
    #[command(flatten)]
    pub output: OutputArgs,
}

fn parse_engine(s: &str) -> Result<Engine, String> {
    s.parse()
}

/// `landform tiles`
#[derive(Debug, Args)]
pub struct TilesArgs {
    /// Check a folder of tiles instead of writing one.
    #[command(subcommand)]
    pub command: Option<TilesCommand>,
    /// The world (`--size`, `--origin` and `--cell` do not apply: tiles sit on the world's own
    /// lattice at the config's cell size).
    #[command(flatten)]
    pub world: WorldArgs,
    /// Tile coordinates `X0..X1,Z0..Z1`, ends exclusive.
    #[arg(long, required = true, value_name = "X0..X1,Z0..Z1", value_parser = parse_range, allow_hyphen_values = true)]
    pub range: Option<(Range<i64>, Range<i64>)>,
    /// Write only share `I` of `N` near-equal shares of the range's tiles (row-major order),
    /// `I` from 0 to N-1: one job of a Slurm array or a Kubernetes Indexed Job. Every share
    /// writes the same `manifest.json`; the union of the shares' folders is one run's.
    #[arg(long, value_name = "I/N", value_parser = parse_part)]
    pub part: Option<(u64, u64)>,
    /// Cells a tile side (samples: one more). By default the config's `chunk_size`.
    #[arg(long, value_name = "N")]
    pub tile_size: Option<usize>,
    /// Erode the world (seamless erosion tiles; the config's `[erosion]` settings).
    #[arg(long)]
    pub erosion: bool,
    /// Also write each tile as a game engine's tiled import takes it (`unity`: `Name_X_Z`
    /// terrains of 2^n+1 samples sharing their edges; `unreal`: `_x<N>_y<M>` tiles of a
    /// recommended size with no shared edge; `godot`: EXR heightmaps), with `import.json`,
    /// `IMPORT.md` and an importer script.
    #[arg(long, value_name = "ENGINE", value_parser = parse_engine)]
    pub engine: Option<Engine>,
    /// Output folder; written beside itself and moved into place when complete. An existing
    /// folder is replaced only if it is empty or Landform wrote it.
    #[arg(long, required = true, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Replace `--out` even if it holds files Landform did not write (they are deleted).
    #[arg(long)]
    pub overwrite: bool,
}

/// `landform tiles ...` subcommands.
#[derive(Debug, Subcommand)]
pub enum TilesCommand {
    /// Check a folder of tiles: every tile of its manifest present, made from the manifest's
    /// config, of the right size, and neighbours' shared edge samples equal. Exit 2 naming the
    /// first tile that is missing or inconsistent.
    Verify {
        /// The folder (with `manifest.json`).
        dir: PathBuf,
    },
}

/// Parses `--part I/N`.
///
/// # Errors
/// Not two integers, `N` of 0, or `I` not below `N`.
pub fn parse_part(s: &str) -> Result<(u64, u64), String> {
    let (i, n) = s
        .split_once('/')
        .ok_or_else(|| format!("`{s}`: expected I/N, e.g. 3/16"))?;
    let (i, n): (u64, u64) = (
        i.trim()
            .parse()
            .map_err(|_| format!("`{i}` is not a share index"))?,
        n.trim()
            .parse()
            .map_err(|_| format!("`{n}` is not a share count"))?,
    );
    if n == 0 || i >= n {
        return Err(format!(
            "share {i} of {n}: I must be 0 to N-1 and N at least 1"
        ));
    }
    Ok((i, n))
}

/// `landform bench`
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Grid side in samples.
    #[arg(long, default_value_t = 1024)]
    pub size: usize,
    /// Timed repetitions per contender (the median is reported).
    #[arg(long, default_value_t = 5)]
    pub repeat: usize,
}

/// The largest side `--size` takes, in samples.
pub const MAX_SIDE: usize = 1 << 20;

fn parse_size(s: &str) -> Result<(usize, usize), String> {
    landform_io::options::parse_size(s, MAX_SIDE)
}

fn parse_origin(s: &str) -> Result<[f64; 2], String> {
    parse_numbers::<2>(s, "X,Z")
}

/// What `--format` asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Binary glTF mesh (`terrain.glb`).
    Glb,
    /// Wavefront OBJ and MTL (`terrain.obj`, `terrain.mtl`).
    Obj,
    /// 16-bit grey PNG heightmap (`heightmap.png`).
    Png16,
    /// RAW u16 little-endian heightmap (`heightmap.r16`).
    R16,
    /// RGBA splat maps, four biomes an image (`splat.png`, `splat_1.png`, ...).
    Splat,
    /// All of the above.
    All,
}

/// Parses `X0..X1,Z0..Z1` (end exclusive).
///
/// # Errors
/// A message naming what is wrong.
pub fn parse_range(s: &str) -> Result<(Range<i64>, Range<i64>), String> {
    let (x, z) = s
        .split_once(',')
        .ok_or_else(|| format!("`{s}` is not `X0..X1,Z0..Z1`"))?;
    let one = |t: &str| -> Result<Range<i64>, String> {
        let (a, b) = t
            .split_once("..")
            .ok_or_else(|| format!("`{t}` is not `A..B`"))?;
        let p = |v: &str| {
            v.trim()
                .parse::<i64>()
                .map_err(|_| format!("`{v}` is not a whole number"))
        };
        let (a, b) = (p(a)?, p(b)?);
        if a >= b {
            return Err(format!("`{t}` is empty (the end is exclusive)"));
        }
        if b.checked_sub(a).is_none() {
            return Err(format!("`{t}` holds more tiles than can be counted"));
        }
        Ok(a..b)
    };
    Ok((one(x)?, one(z)?))
}

/// Memory the generate pipeline needs per sample, in bytes, for `biomes` biomes: heights,
/// weights and layout planes (f32), quantised heights, and the preview and splat images.
#[must_use]
pub fn bytes_per_sample(biomes: usize) -> usize {
    4 + 4 * biomes + 16 + 2 * 2 + 3 * 3 + biomes + 4 * biomes.div_ceil(4)
}

impl WorldArgs {
    /// Loads the config (file or preset) and applies the overrides.
    ///
    /// # Errors
    /// Bad input (exit code 2): unreadable file, invalid config, unknown preset.
    pub fn config(&self) -> Result<WorldConfig, Failure> {
        let config = WorldSource {
            config: self.config.clone(),
            preset: self.preset.clone(),
            seed: self.seed,
            sets: self.sets.clone(),
        }
        .load()
        .map_err(Failure::input)?;
        Ok(config)
    }

    /// Metres between samples: `--cell`, or the config's.
    #[must_use]
    pub fn cell_of(&self, config: &WorldConfig) -> f64 {
        self.cell.unwrap_or(config.cell)
    }

    /// The region the flags ask for, for a command that needs `per_sample` bytes a sample,
    /// refused over the memory limit unless `--force` and over the memory the machine has free.
    ///
    /// # Errors
    /// Bad input (exit code 2).
    pub fn region_with(&self, config: &WorldConfig, per_sample: usize) -> Result<Region, Failure> {
        let (width, height) = self.size;
        let region = Region::new(self.origin, self.cell_of(config), width, height)
            .map_err(|e| Failure::input(anyhow!("--{e}")))?;
        let estimate = (width as u64)
            .saturating_mul(height as u64)
            .saturating_mul(per_sample as u64);
        crate::budget::check_memory(&format!("--size {width}x{height}"), estimate, self.force)?;
        Ok(region)
    }
}
