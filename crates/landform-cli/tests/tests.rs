//! The `landform` command's integration tests: one test binary, one module per subject,
//! helpers in `util`.

mod util;

mod blender;
mod commands;
mod overrides;
mod parts;
mod refusals;
