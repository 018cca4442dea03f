//! The library's integration tests: one test binary (quicker to build and link than one per
//! file), one module per subject, helpers in `util`.

mod util;

mod borders;
mod chunk;
mod config_errors;
mod config_reference;
mod drainage;
mod erosion;
mod fluvial;
mod fuzz;
mod layers;
mod mesh;
mod noise_reference;
mod sea;
mod world;
