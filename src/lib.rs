//! chaplygin-sleigh: a laboratory for the Chaplygin sleigh with an internal mass in an
//! ideal fluid. [`sim`] is the physics shared by the command line and the app;
//! [`app`] is the interactive page and window; [`render`] its wgpu scene.

#[cfg(feature = "app")]
pub mod app;
#[cfg(feature = "app")]
pub mod render;
pub mod sim;

#[cfg(all(feature = "app", target_arch = "wasm32"))]
mod web;
