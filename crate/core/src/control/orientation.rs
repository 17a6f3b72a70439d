//! Orientation error as a rotation vector, correct for large errors and always the short way round.

use crate::math::{Mat3, Vec3};
use nalgebra::{Rotation3, UnitQuaternion};

/// The rotation vector δφ (base frame) \[rad\] that turns `current` into `goal`: goal = exp(\[δφ\]×) · current.
///
/// Computed from the quaternion q_e = q_goal · q_current⁻¹ with its sign chosen so that w ≥ 0, so the angle
/// |δφ| = 2 atan2(|v|, w) lies in [0, π]: the short way round, exact for any size of error (no small-angle
/// approximation), and well conditioned near π (atan2, not acos).
pub fn orientation_error(goal: &UnitQuaternion<f64>, current: &UnitQuaternion<f64>) -> Vec3 {
    let e = goal * current.inverse();
    let (w, v) = (e.w, e.imag());
    let (w, v) = if w < 0.0 { (-w, -v) } else { (w, v) };
    let s = v.norm();
    if s < 1e-12 {
        // Small angle: δφ ≈ 2v (the exact limit of 2 atan2(s, w) v / s).
        return 2.0 * v;
    }
    v * (2.0 * s.atan2(w) / s)
}

/// The unit quaternion of a rotation matrix (Shepperd's method via nalgebra).
pub fn quaternion(rotation: &Mat3) -> UnitQuaternion<f64> {
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*rotation))
}
