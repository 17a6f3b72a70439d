//! The three singularity functions of the PUMA 560 and their singular directions (model document).
//!
//! With the AKB frames the wrist-centre Jacobian determinant factors exactly as
//! det J = a2 · head · elbow · wrist, with the three functions below.

use super::kinematics::Kinematics;
use super::puma560::{A2, A3, D4};
use crate::math::{Joints, Vec3};

/// The three singularity functions at one configuration [m, m, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SingularityFunctions {
    /// Head lock when zero: a2 c2 + a3 c23 + d4 s23 [m], the wrist centre's distance from the z1 axis
    /// measured in the arm's plane (signed).
    pub head: f64,
    /// Elbow lock when zero: d4 c3 − a3 s3 [m]; zero at the straight elbow q3 = atan2(d4, a3).
    pub elbow: f64,
    /// Wrist lock when zero: s5 [1]; zero with the wrist straight (q5 = 0).
    pub wrist: f64,
}

impl SingularityFunctions {
    /// Evaluates the three functions at `q` [rad].
    pub fn new(q: &Joints) -> Self {
        let c2 = q[1].cos();
        let (s3, c3) = q[2].sin_cos();
        let (s23, c23) = (q[1] + q[2]).sin_cos();
        Self { head: A2 * c2 + A3 * c23 + D4 * s23, elbow: D4 * c3 - A3 * s3, wrist: q[4].sin() }
    }

    /// det J of the wrist-centre Jacobian from the factorised formula a2 · head · elbow · wrist.
    pub fn det_jacobian(&self) -> f64 {
        A2 * self.head * self.elbow * self.wrist
    }
}

/// Head lock's singular direction: the y1 axis (−s1, c1, 0), linear.
pub fn head_direction(q: &Joints) -> Vec3 {
    let (s1, c1) = q[0].sin_cos();
    Vec3::new(-s1, c1, 0.0)
}

/// Elbow lock's singular direction: the unit vector from the base origin to the wrist centre, linear.
pub fn elbow_direction(kin: &Kinematics) -> Vec3 {
    kin.p_wrist_in_base().normalize()
}

/// Wrist lock's singular direction: rotation about x4 (angular), in the base frame.
pub fn wrist_direction(kin: &Kinematics) -> Vec3 {
    kin.base_from_link[3].axis(0)
}
