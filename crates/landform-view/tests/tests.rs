//! landform-view's integration tests, one binary: the renderer's pictures (`render`), plants,
//! models and textured ground (`plants`), the editor (`editing`), the panels and minimap
//! under pointer input (`panels`).

#[path = "../../landform-cli/tests/doc_blocks.rs"]
mod doc_blocks;
mod docs;
mod editing;
mod light;
mod panels;
mod plants;
mod render;
mod water;
