//! PUMA Lab: a PUMA 560 operational-space control and singularity lab.
//!
//! The pure core (`math`, `model`, `control`, `sim`, `lab`, `plots`, `scene`, `camera`) knows nothing of the browser; `api` (the JavaScript surface),
//! `render` (wgpu) and `web` (the page) are the edges and depend on it, never the other way round.

pub mod api;
pub mod camera;
pub mod comparison;
pub mod control;
pub mod error;
pub mod gizmo;
pub mod lab;
pub mod math;
pub mod model;
pub mod plots;
pub mod presets;
pub mod push;
pub mod scene;
pub mod settings;
pub mod share;
pub mod sim;

#[cfg(target_arch = "wasm32")]
pub mod render;
#[cfg(target_arch = "wasm32")]
pub mod web;

pub use lab::{Lab, LabState};
pub use math::{Jacobian, Joints, MassMatrix, Transform, Vec3};
pub use model::kinematics::Kinematics;
pub use model::singularity::SingularityFunctions;
pub use settings::Settings;
