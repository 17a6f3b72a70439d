//! The PUMA 560 model: constants, kinematics, dynamics and singularity functions.

pub mod dynamics;
pub mod kinematics;
pub mod puma560;
pub mod singularity;
pub mod workspace;
