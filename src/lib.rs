//! chaplygin-sleigh: a laboratory for the Chaplygin sleigh with an internal mass in an
//! ideal fluid. [`sim`] is the physics shared by the command line and the app;
//! [`lab`] the running laboratory, headless; [`app`] the interactive page and
//! window (egui); [`render`] its wgpu scene. Imports go one way:
//! sim ← lab ← app, and render reads sim and lab only.

#[cfg(feature = "app")]
pub mod app;
pub mod lab;
#[cfg(feature = "app")]
pub mod render;
pub mod sim;

#[cfg(all(feature = "app", target_arch = "wasm32"))]
mod web;
