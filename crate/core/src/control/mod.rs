//! The lab's controllers, in the handout's terms.
//!
//! - `explain`: the lab's own solution's terms at the next tick, for the page's Method tab.
//! - `detection`: the lock flags (with hysteresis) and blend weights from the singularity functions.
//! - `get_nonsingular_selection`, `get_escape_torque`, `op_dynamics`: the handout's three functions.
//! - `handler`: the trait they sit behind, with the lab's own solution as its implementation.
//! - `laws`: the joint and operational-space laws (PD, velocity saturation, tracking) that the modes and
//!   the escape torque share; `gains`: what they read from the settings.
//! - `modes`: one small arm per mode; `orientation`, `trajectory`, `pseudo_inverse`: their helpers; `stability`: the gain
//!   scale that keeps the undecoupled modes' loops stable at the servo rate.

pub mod detection;
pub mod explain;
pub mod gains;
pub mod get_escape_torque;
pub mod get_nonsingular_selection;
pub mod handler;
pub mod laws;
pub mod modes;
pub mod op_dynamics;
pub mod orientation;
pub mod pseudo_inverse;
pub mod stability;
pub mod trajectory;

use crate::math::Vec3;
use crate::model::kinematics::Kinematics;
use nalgebra::UnitQuaternion;

/// A pose of the wrist centre: position \[m\] and R06 as a unit quaternion, both in the base frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub position: Vec3,
    pub orientation: UnitQuaternion<f64>,
}

impl Pose {
    /// The wrist centre's pose at `kin`.
    pub fn of(kin: &Kinematics) -> Self {
        Self {
            position: kin.p_wrist_in_base(),
            orientation: orientation::quaternion(&kin.base_from_wrist_rotation()),
        }
    }
}
