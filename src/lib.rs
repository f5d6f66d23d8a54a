//! chaplygin-sleigh: a laboratory for the Chaplygin sleigh with an internal mass in an
//! ideal fluid. [`sim`] is the physics shared by the command line and the app;
//! [`lab`] the running laboratory, headless; [`app`] the interactive page and
//! window (egui); [`render`] its wgpu scene. Imports go one way:
//! sim ← lab ← app, and render reads sim and lab only.

#[cfg(feature = "app")]
pub mod app;
// The lab keeps time by the clock (web-time), which in a page is JavaScript's:
// the bare wasm32 core (the Node benchmark, workers with no JavaScript
// bindings) is `sim` alone.
#[cfg(any(not(target_arch = "wasm32"), feature = "app"))]
pub mod lab;
#[cfg(feature = "app")]
pub mod render;
pub mod sim;

#[cfg(all(feature = "app", target_arch = "wasm32"))]
mod web;
