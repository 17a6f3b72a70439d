//! The lab's controllers: one small function per mode, OpDynamics, orientation error, trajectories and
//! singularity detection.

pub mod modes;
pub mod op_dynamics;
pub mod orientation;
pub mod singularity;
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
