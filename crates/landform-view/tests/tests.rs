//! landform-view's integration tests, one binary: the renderer's pictures (`render`), plants,
//! models and textured ground (`plants`).

mod editing;
mod plants;
mod render;
