//! Pushing the arm: a spring from a point on one link to a target point, as the course simulator's
//! contact spring. The force F = k (target − p) − c ṗ acts at p, and the joints feel τ = J_p(p)ᵀ F, with
//! J_p the linear Jacobian of that point (zero for the joints beyond its link). The damping c = k ·
//! `DAMPING_TIME` keeps a floating arm from swinging about the target forever. It is an external force:
//! not part of the motors' torque, and no torque limit applies to it.

use crate::error::check_goal_position;
use crate::error::{InputError, check_range};
use crate::math::{Joints, Vec3};
use crate::model::kinematics::Kinematics;

/// The spring's damping over its stiffness \[s\].
pub const DAMPING_TIME: f64 = 0.1;

/// Grab points are accepted within this distance of their link frame's origin \[m\].
pub const POINT_RANGE: f64 = 2.0;

/// A spring from `point` on link `link` to `target`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Push {
    /// The link grabbed: 1 to 6 (link i moves with joint i).
    pub link: usize,
    /// The grabbed point in that link's frame \[m\].
    pub point: Vec3,
    /// Where the spring pulls it, in the base frame \[m\].
    pub target: Vec3,
}

impl Push {
    /// A push, validated: `link` 1 to 6, `point` within `POINT_RANGE`, `target` within the goals' box.
    pub fn new(link: f64, point: Vec3, target: Vec3) -> Result<Self, InputError> {
        let link = check_range("link", None, link, 1.0, 6.0)?;
        if link.fract() != 0.0 {
            return Err(InputError::Invalid {
                arg: "link",
                reason: format!("{link} is not a whole number 1 to 6"),
            });
        }
        for i in 0..3 {
            check_range("point", Some(i), point[i], -POINT_RANGE, POINT_RANGE)?;
        }
        check_goal_position("target", &target)?;
        Ok(Self { link: link as usize, point, target })
    }

    /// The grabbed point in the base frame at `kin`.
    pub fn point_in_base(&self, kin: &Kinematics) -> Vec3 {
        kin.base_from_link[self.link - 1].apply(&self.point)
    }

    /// The grabbed point's velocity at `kin` with joint rates `qd`, J_p q̇ [m/s].
    pub fn point_velocity(&self, kin: &Kinematics, qd: &Joints) -> Vec3 {
        self.velocity_at(kin, &self.point_in_base(kin), qd)
    }

    /// The spring's force on the link at `kin` and `qd` with `stiffness` [N/m], in the base frame \[N\].
    pub fn force(&self, kin: &Kinematics, qd: &Joints, stiffness: f64) -> Vec3 {
        self.force_at(kin, &self.point_in_base(kin), qd, stiffness)
    }

    /// The joint torques the spring exerts, J_p(p)ᵀ F [N·m].
    pub fn torque(&self, kin: &Kinematics, qd: &Joints, stiffness: f64) -> Joints {
        let p = self.point_in_base(kin);
        let f = self.force_at(kin, &p, qd, stiffness);
        Joints::from_fn(|j, _| {
            if j < self.link { kin.z_in_base(j).dot(&(p - kin.origin_in_base(j)).cross(&f)) } else { 0.0 }
        })
    }

    /// J_p q̇ for the grabbed point at `p` (base frame).
    fn velocity_at(&self, kin: &Kinematics, p: &Vec3, qd: &Joints) -> Vec3 {
        (0..self.link).map(|j| kin.z_in_base(j).cross(&(p - kin.origin_in_base(j))) * qd[j]).sum()
    }

    /// The spring's force with the grabbed point at `p` (base frame).
    fn force_at(&self, kin: &Kinematics, p: &Vec3, qd: &Joints, stiffness: f64) -> Vec3 {
        (self.target - p - self.velocity_at(kin, p, qd) * DAMPING_TIME) * stiffness
    }
}
