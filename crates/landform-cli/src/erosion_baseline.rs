//! The erosion benchmark's baseline: a plain single-threaded port of the published droplet
//! algorithm as Sebastian Lague's `Erosion.cs` structures it — one droplet at a time, a brush
//! precomputed for every node (indices and weights), Lague's formulas and minimum capacity.
//! Kept only to measure against; Landform's own erosion is `landform::erosion`.

use landform::seed::SplitMix64;

/// Parameters of the port, named as in the published code.
#[derive(Debug, Clone, Copy)]
pub struct LagueParams {
    /// Brush radius in cells.
    pub radius: usize,
    /// Direction kept from the last step.
    pub inertia: f32,
    /// Sediment capacity factor.
    pub capacity_factor: f32,
    /// Lague's minimum sediment capacity.
    pub min_capacity: f32,
    /// Fraction of free capacity eroded.
    pub erode_speed: f32,
    /// Fraction of excess sediment deposited.
    pub deposit_speed: f32,
    /// Fraction of water evaporating a step.
    pub evaporate_speed: f32,
    /// Gravity.
    pub gravity: f32,
    /// Steps a droplet lives.
    pub max_lifetime: usize,
    /// Water of a new droplet.
    pub initial_water: f32,
    /// Speed of a new droplet.
    pub initial_speed: f32,
}

impl Default for LagueParams {
    fn default() -> Self {
        Self {
            radius: 3,
            inertia: 0.05,
            capacity_factor: 4.0,
            min_capacity: 0.01,
            erode_speed: 0.3,
            deposit_speed: 0.3,
            evaporate_speed: 0.01,
            gravity: 4.0,
            max_lifetime: 30,
            initial_water: 1.0,
            initial_speed: 1.0,
        }
    }
}

/// The per-node brushes of a square map.
#[derive(Debug)]
pub struct LagueErosion {
    size: usize,
    params: LagueParams,
    indices: Vec<Vec<u32>>,
    weights: Vec<Vec<f32>>,
}

impl LagueErosion {
    /// Precomputes a brush for every node of a `size x size` map (as `InitializeBrushIndices`).
    #[must_use]
    pub fn new(size: usize, params: LagueParams) -> Self {
        let r = params.radius as i64;
        let mut indices = Vec::with_capacity(size * size);
        let mut weights = Vec::with_capacity(size * size);
        for i in 0..size * size {
            let (cx, cy) = ((i % size) as i64, (i / size) as i64);
            let (mut idx, mut wts, mut sum) = (Vec::new(), Vec::new(), 0.0f32);
            for y in -r..=r {
                for x in -r..=r {
                    let d2 = (x * x + y * y) as f32;
                    if d2 < (r * r) as f32 {
                        let (px, py) = (cx + x, cy + y);
                        if px >= 0 && px < size as i64 && py >= 0 && py < size as i64 {
                            let w = 1.0 - d2.sqrt() / r as f32;
                            sum += w;
                            idx.push((py * size as i64 + px) as u32);
                            wts.push(w);
                        }
                    }
                }
            }
            for w in &mut wts {
                *w /= sum;
            }
            indices.push(idx);
            weights.push(wts);
        }
        Self {
            size,
            params,
            indices,
            weights,
        }
    }

    fn height_gradient(&self, map: &[f32], x: f32, y: f32) -> (f32, f32, f32) {
        let (cx, cy) = (x as usize, y as usize);
        let (u, v) = (x - cx as f32, y - cy as f32);
        let i = cy * self.size + cx;
        let (nw, ne, sw, se) = (
            map[i],
            map[i + 1],
            map[i + self.size],
            map[i + self.size + 1],
        );
        let gx = (ne - nw) * (1.0 - v) + (se - sw) * v;
        let gy = (sw - nw) * (1.0 - u) + (se - ne) * u;
        let h = nw * (1.0 - u) * (1.0 - v) + ne * u * (1.0 - v) + sw * (1.0 - u) * v + se * u * v;
        (h, gx, gy)
    }

    /// Runs `droplets` droplets, one at a time, on `map` (heights in the algorithm's units).
    pub fn erode(&self, map: &mut [f32], droplets: usize, seed: u64) {
        let p = self.params;
        let n = self.size;
        let mut rng = SplitMix64::new(seed);
        for _ in 0..droplets {
            let mut x = (rng.next_f64() * (n - 1) as f64) as f32;
            let mut y = (rng.next_f64() * (n - 1) as f64) as f32;
            let (mut dx, mut dy) = (0.0f32, 0.0f32);
            let (mut speed, mut water, mut sediment) = (p.initial_speed, p.initial_water, 0.0f32);
            for _ in 0..p.max_lifetime {
                let (nx, ny) = (x as usize, y as usize);
                let node = ny * n + nx;
                let (u, v) = (x - nx as f32, y - ny as f32);
                let (h, gx, gy) = self.height_gradient(map, x, y);
                dx = dx * p.inertia - gx * (1.0 - p.inertia);
                dy = dy * p.inertia - gy * (1.0 - p.inertia);
                let len = (dx * dx + dy * dy).sqrt();
                if len != 0.0 {
                    dx /= len;
                    dy /= len;
                }
                x += dx;
                y += dy;
                if (dx == 0.0 && dy == 0.0)
                    || x < 0.0
                    || x >= (n - 1) as f32
                    || y < 0.0
                    || y >= (n - 1) as f32
                {
                    break;
                }
                let dh = self.height_gradient(map, x, y).0 - h;
                let capacity = (-dh * speed * water * p.capacity_factor).max(p.min_capacity);
                if sediment > capacity || dh > 0.0 {
                    let amount = if dh > 0.0 {
                        dh.min(sediment)
                    } else {
                        (sediment - capacity) * p.deposit_speed
                    };
                    sediment -= amount;
                    map[node] += amount * (1.0 - u) * (1.0 - v);
                    map[node + 1] += amount * u * (1.0 - v);
                    map[node + n] += amount * (1.0 - u) * v;
                    map[node + n + 1] += amount * u * v;
                } else {
                    let amount = ((capacity - sediment) * p.erode_speed).min(-dh);
                    for (&k, &w) in self.indices[node].iter().zip(&self.weights[node]) {
                        let k = k as usize;
                        let delta = map[k].min(amount * w);
                        map[k] -= delta;
                        sediment += delta;
                    }
                }
                // The published update, with the square root's argument clamped.
                speed = (speed * speed + dh * p.gravity).max(0.0).sqrt();
                water *= 1.0 - p.evaporate_speed;
            }
        }
    }
}
