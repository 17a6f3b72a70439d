//! The three singularity functions of the PUMA 560 and their singular directions (model document).
//!
//! With the AKB frames the wrist-centre Jacobian determinant factors exactly as
//! det J = a2 · head · elbow · wrist, with the three functions below.

use super::kinematics::Kinematics;
use super::puma560::{A2, A3, D4, Q_MAX, Q_MIN};
use crate::math::{Joints, Vec3, sin_cos};

/// The three singularity functions at one configuration [m, m, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SingularityFunctions {
    /// Head lock when zero: a2 c2 + a3 c23 + d4 s23 \[m\], the wrist centre's distance from the z1 axis
    /// measured in the arm's plane (signed).
    pub head: f64,
    /// Elbow lock when zero: d4 c3 − a3 s3 \[m\]; zero at the straight elbow q3 = atan2(d4, a3).
    pub elbow: f64,
    /// Wrist lock when zero: s5 \[1\]; zero with the wrist straight (q5 = 0).
    pub wrist: f64,
}

impl SingularityFunctions {
    /// Evaluates the three functions at `q` \[rad\].
    pub fn new(q: &Joints) -> Self {
        let (s2, c2) = sin_cos(q[1]);
        let (s3, c3) = sin_cos(q[2]);
        Self::from_sines(s2, c2, s3, c3, sin_cos(q[4]).0)
    }

    /// The functions from the sines and cosines the kinematics already computed (no trigonometry).
    pub fn of(kin: &Kinematics) -> Self {
        let (s, c) = (&kin.sin_q, &kin.cos_q);
        Self::from_sines(s[1], c[1], s[2], c[2], s[4])
    }

    fn from_sines(s2: f64, c2: f64, s3: f64, c3: f64, s5: f64) -> Self {
        let (s23, c23) = (s2 * c3 + c2 * s3, c2 * c3 - s2 * s3);
        Self { head: A2 * c2 + A3 * c23 + D4 * s23, elbow: D4 * c3 - A3 * s3, wrist: s5 }
    }

    /// det J of the wrist-centre Jacobian from the factorised formula a2 · head · elbow · wrist.
    pub fn det_jacobian(&self) -> f64 {
        A2 * self.head * self.elbow * self.wrist
    }
}

/// The singular directions at `kin`, in the base frame: head y1 and elbow p/|p| (linear), wrist x4
/// (angular).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SingularDirections {
    pub head: Vec3,
    pub elbow: Vec3,
    pub wrist: Vec3,
}

impl SingularDirections {
    /// The directions at `kin`: head y1 (frame 1's y axis, (−s1, c1, 0)), elbow from the wrist centre,
    /// wrist x4.
    pub fn new(kin: &Kinematics) -> Self {
        Self { head: kin.base_from_link[0].axis(1), elbow: elbow_direction(kin), wrist: wrist_direction(kin) }
    }
}

/// Head lock's singular direction: the y1 axis (−s1, c1, 0), linear.
pub fn head_direction(q: &Joints) -> Vec3 {
    let (s1, c1) = sin_cos(q[0]);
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

/// q2 that puts the wrist centre on the head-lock cylinder (head = 0: d2 + d3 from the waist axis, along
/// y1) for a given q3, within the joint limits:
/// head = c2 (a2 + a3 c3 + d4 s3) + s2 (d4 c3 − a3 s3) = 0.
pub fn head_lock_q2(q3: f64) -> f64 {
    let (s3, c3) = q3.sin_cos();
    let q2 = (-(A2 + A3 * c3 + D4 * s3)).atan2(D4 * c3 - A3 * s3);
    [q2, q2 - core::f64::consts::PI, q2 + core::f64::consts::PI]
        .into_iter()
        .find(|q| (Q_MIN[1]..=Q_MAX[1]).contains(q))
        .expect("a head-lock q2 within the limits")
}
