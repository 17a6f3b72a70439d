//! The wrist centre's reachable workspace, ignoring joint limits: the gizmo's "out of reach" cue, and the
//! nearest reachable point that the escape torque aims at for a goal outside it.

use super::puma560::{A2, A3, D2, D3, D4};
use crate::math::Vec3;

/// Whether some configuration puts the wrist centre at `p` (base frame) \[m\], joint limits aside.
///
/// The wrist lies at ρ x1 + (d2 + d3) y1 + h z0 for some q1, where (ρ, h) is reachable by the planar arm
/// of lengths a2 and |(a3, d4)|: so |p_xy| ≥ d2 + d3 and |a2 − L| ≤ |(ρ, h)| ≤ a2 + L.
pub fn reachable(p: &Vec3) -> bool {
    let offset = D2 + D3;
    let radial_sq = p.x * p.x + p.y * p.y - offset * offset;
    if radial_sq < -1e-12 {
        return false;
    }
    let reach_sq = radial_sq.max(0.0) + p.z * p.z;
    let (inner, outer) = reach_annulus();
    reach_sq <= outer * outer && reach_sq >= inner * inner
}

/// The distances \[m\] the planar arm of lengths a2 and |(a3, d4)| reaches, from the z1 axis's foot in the
/// arm plane: |a2 − L| to a2 + L.
fn reach_annulus() -> (f64, f64) {
    let forearm = A3.hypot(D4);
    ((A2 - forearm).abs(), A2 + forearm)
}

/// The nearest point to `p` \[m\] that the wrist centre can reach (joint limits aside), `margin` \[m\]
/// inside the boundary: the horizontal distance from the waist axis at least d2 + d3 (the head-lock
/// cylinder, which the wrist can never enter), and the distance from the shoulder within the elbow's range.
///
/// A point inside the cylinder is pulled out along its own horizontal direction. One on the axis itself is
/// as near to every point of the cylinder; it takes the point on the cylinder at the waist angle `q1`
/// \[rad\] (the current one, so that a target derived from it does not turn with the arm).
pub fn nearest_reachable(p: &Vec3, q1: f64, margin: f64) -> Vec3 {
    let shoulder_offset = D2 + D3;
    let (inner, outer) = reach_annulus();
    let (inner, outer) = (inner + margin, outer - margin);
    let offset = shoulder_offset + margin;
    let mut p = *p;
    let horizontal = p.xy().norm();
    if horizontal < offset {
        let (direction, radius) = if horizontal > 1e-9 {
            (p.y.atan2(p.x), offset)
        } else {
            // On the cylinder itself (x1 = 0, where the task's own pull along x1 leads) at q1:
            // q1 = atan2(y, x) − atan2(d2 + d3, 0).
            (q1 + core::f64::consts::FRAC_PI_2, shoulder_offset)
        };
        p.x = radius * direction.cos();
        p.y = radius * direction.sin();
    }
    // The in-plane distance from the z1 axis and the height, scaled into the planar arm's annulus.
    let rho = (p.xy().norm_squared() - shoulder_offset * shoulder_offset).max(0.0).sqrt();
    let reach = rho.hypot(p.z);
    let scaled = reach.clamp(inner, outer);
    if reach > 0.0 && scaled != reach {
        let (rho, z) = (rho * scaled / reach, p.z * scaled / reach);
        let horizontal = rho.hypot(shoulder_offset);
        let toward = p.xy().normalize();
        p = Vec3::new(toward.x * horizontal, toward.y * horizontal, z);
    }
    p
}
