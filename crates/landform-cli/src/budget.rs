//! What a run may cost before it starts: memory (against a fixed limit that `--force` lifts,
//! and always against the memory the machine has free) and erosion work (droplet steps).

use anyhow::anyhow;

use crate::Failure;

/// Runs whose memory estimate exceeds this are refused unless `--force`.
pub const MEMORY_LIMIT: u64 = 2 << 30;

/// Droplet steps one erosion run may take unless `--force`: about ten minutes on two cores of
/// the build machine (some 40 million steps a second).
pub const EROSION_STEP_BUDGET: f64 = 2e10;

/// Cell steps (cells of the fluvial pass's grid times its time steps) one run may take unless
/// `--force`: about ten minutes on the build machine (some 200 ns a cell and step).
pub const FLUVIAL_STEP_BUDGET: f64 = 3e9;

/// Droplet steps one erosion tile of `landform tiles` may take unless `--force`: about half a
/// minute on one core. A tile's window grows with the droplets' lifetime (its apron is their
/// reach), so long lifetimes make every tile slow.
pub const TILE_STEP_BUDGET: f64 = 1e9;

const GIB: f64 = (1u64 << 30) as f64;

/// Bytes of memory the system can give a new process without swapping (`MemAvailable` of
/// `/proc/meminfo`), where the system says.
#[must_use]
pub fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib.saturating_mul(1024))
}

/// Refuses `estimate` bytes for `what` (a flag and its value, for the message) above
/// [`MEMORY_LIMIT`] unless `force` (exit 2), and above the memory the machine has free in any
/// case (exit 1): allocating it would abort the process half-way.
///
/// # Errors
/// As above.
pub fn check_memory(what: &str, estimate: u64, force: bool) -> Result<(), Failure> {
    if estimate > MEMORY_LIMIT && !force {
        return Err(Failure::input(anyhow!(
            "{what} needs about {:.1} GiB of memory, over the {} GiB limit; pass --force to go \
             ahead, or ask for less",
            estimate as f64 / GIB,
            MEMORY_LIMIT >> 30
        )));
    }
    if let Some(free) = available_memory() {
        if estimate > free {
            return Err(Failure::other(anyhow!(
                "{what} needs about {:.1} GiB of memory, but only {:.1} GiB is available",
                estimate as f64 / GIB,
                free as f64 / GIB
            )));
        }
    }
    Ok(())
}

/// Refuses erosion of `cells` cells (one run, or one tile's window) whose droplets could take
/// more than `budget` steps, unless `force`.
///
/// # Errors
/// Exit code 2, naming the parameters that set the cost.
pub fn check_erosion_steps(
    config: &landform::ErosionConfig,
    (cells, cell): (u64, f64),
    budget: f64,
    force: bool,
) -> Result<(), Failure> {
    // Lifetimes in metres become steps at this cell size.
    let config = &config
        .resolved(cell)
        .map_err(|e| Failure::input(anyhow!("{e}")))?;
    let droplets = config.droplet_count(cells as usize);
    let steps = droplets as f64 * f64::from(config.max_lifetime);
    if steps > budget && !force {
        return Err(Failure::input(anyhow!(
            "erosion.max_lifetime: {droplets} droplets of up to {} steps on {cells} cells is up \
             to {steps:.1e} droplet steps, over the budget of {budget:.0e}; lower \
             erosion.max_lifetime or erosion.droplets_per_cell, erode less, or pass --force",
            config.max_lifetime
        )));
    }
    Ok(())
}

/// Refuses a fluvial pass over a `width x height` field of `cell` metres whose grid times its
/// steps exceeds [`FLUVIAL_STEP_BUDGET`], unless `force` or the pass is off.
///
/// # Errors
/// Exit code 2, naming the parameters that set the cost.
pub fn check_fluvial_steps(
    config: &landform::ErosionConfig,
    (width, height): (usize, usize),
    cell: f64,
    force: bool,
) -> Result<(), Failure> {
    let step = (config.fluvial.cell / cell).max(1.0);
    let side = |n: usize| (n.saturating_sub(1) as f64 / step).ceil() + 1.0;
    check_fluvial_nodes(config, side(width) * side(height), cell, force)
}

/// Refuses a fluvial pass over a coarse grid of `cells` nodes (a tiled range's valleys) whose
/// nodes times steps exceed [`FLUVIAL_STEP_BUDGET`], unless `force` or the pass is off.
///
/// # Errors
/// Exit code 2, naming the parameters that set the cost.
pub fn check_fluvial_nodes(
    config: &landform::ErosionConfig,
    cells: f64,
    cell: f64,
    force: bool,
) -> Result<(), Failure> {
    let f = &config.fluvial;
    if !f.enabled || force {
        return Ok(());
    }
    let work = cells * f64::from(f.steps);
    if work > FLUVIAL_STEP_BUDGET {
        return Err(Failure::input(anyhow!(
            "erosion.fluvial.steps: {} steps on a grid of {cells:.0} cells of {} m is {work:.1e} \
             cell steps, over the budget of {FLUVIAL_STEP_BUDGET:.0e}; raise erosion.fluvial.cell, \
             lower erosion.fluvial.steps, erode less, or pass --force",
            f.steps,
            f.cell.max(cell)
        )));
    }
    Ok(())
}

/// Both erosion budgets of a finite run over `region` ([`check_erosion_steps`] against
/// [`EROSION_STEP_BUDGET`] and [`check_fluvial_steps`]), as `generate` and `export` check them.
///
/// # Errors
/// As those.
pub fn check_erosion_budgets(
    config: &landform::ErosionConfig,
    region: &landform::Region,
    force: bool,
) -> Result<(), Failure> {
    check_erosion_steps(
        config,
        (region.len() as u64, region.cell()),
        EROSION_STEP_BUDGET,
        force,
    )?;
    check_fluvial_steps(
        config,
        (region.width(), region.height()),
        region.cell(),
        force,
    )
}
