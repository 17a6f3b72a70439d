//! The PUMA 560 model: constants, kinematics, dynamics, singularity functions and the per-tick model data.

pub mod cholesky;
mod cholesky_unrolled;
pub mod closed_form;
pub mod dynamics;
pub mod inverse_kinematics;
pub mod kinematics;
pub mod puma560;
pub mod singularity_functions;
pub mod tick;
pub mod workspace;
