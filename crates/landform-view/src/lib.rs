//! `landform-view`: a realtime explorer for Landform worlds on wgpu.
//!
//! This crate owns drawing and streaming; worlds, chunks and meshes come from [`landform`].
//! The same [`renderer::Renderer`] draws into a window or offscreen for screenshots, which is
//! how the tests check the pictures.

#![forbid(unsafe_code)]

pub mod app;
pub mod camera;
pub mod editor;
pub mod geometry;
pub mod ground;
pub mod minimap;
pub mod models;
pub mod occlusion;
pub mod panels;
pub mod renderer;
pub mod streaming;
pub mod vegetation;
pub mod water;
