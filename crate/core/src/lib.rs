//! PUMA Lab's pure core: the PUMA 560 model, the controllers and singularity handling, the simulator, the
//! lab session and the abstract scene.
//!
//! Nothing here knows of a browser: no wasm-bindgen, js-sys, web-sys or wgpu. The `puma-lab` crate
//! (`crate/web`) holds the edges (the JavaScript API, the wgpu renderer, the page) and depends on this one.

pub mod camera;
pub mod comparison;
pub mod control;
pub mod decimal;
pub mod error;
pub mod gizmo;
pub mod grading;
pub mod lab;
pub mod math;
pub mod model;
pub mod plots;
pub mod presets;
pub mod push;
pub mod scene;
pub mod session;
pub mod settings;
pub mod share;
pub mod sim;

pub use lab::{Lab, LabState};
pub use math::{Jacobian, Joints, MassMatrix, Transform, Vec3};
pub use model::kinematics::Kinematics;
pub use model::singularity_functions::SingularityFunctions;
pub use session::{Command, Session};
pub use settings::Settings;
