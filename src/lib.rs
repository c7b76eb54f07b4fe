// `!(x > 0.0)` is used on purpose throughout: unlike `x <= 0.0` it is also true for NaN, so one
// comparison rejects non-finite input.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

//! ballpass: a polymer hybrid ball bearing (6203) and the shaft it carries, simulated with
//! Hertz and elasto-plastic contact and fixed-step RK4, analysed by spectra and waterfalls, and
//! shown in 3D.
//!
//! Layers, each knowing only those before it:
//! - [`scenario`]: the TOML bearing case, presets, materials, validation;
//! - [`physics`]: contact mechanics, kinematics, equations of motion, modal analysis;
//! - [`analysis`]: spectra, envelope spectra, sweeps, run-ups;
//! - `render`, `ui`, `app`: the wgpu scene, the egui panels and the window;
//! - `cli`: the subcommands.

pub mod analysis;
pub mod app;
pub mod bench;
pub mod cli;
pub mod export;
pub mod frame;
pub mod headless;
pub mod live;
pub mod physics;
pub mod render;
pub mod scenario;
pub mod ui;
