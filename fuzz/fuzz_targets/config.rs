//! Any text as a world config: parsing never panics, and a config that validates gives finite
//! heights and weights that sum to 1 wherever it is sampled.
#![no_main]

use landform::{World, WorldConfig};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let Ok(config) = WorldConfig::from_toml_str(&text) else {
        return;
    };
    let world = World::new(&config).expect("a validated config makes a world");
    for k in 0..16i64 {
        let (x, z) = ((k * 7919 % 60_000 - 30_000) as f64, (k * 104_729 % 60_000 - 30_000) as f64);
        let s = world.sample(x, z);
        assert!(s.height.is_finite(), "height {} at ({x}, {z})", s.height);
        let sum: f32 = s.weights.iter().sum();
        assert!((sum - 1.0).abs() <= 1e-3, "weights sum to {sum} at ({x}, {z})");
    }
});
