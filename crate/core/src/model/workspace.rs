//! The wrist centre's reachable workspace, ignoring joint limits (for the gizmo's "out of reach" cue).

use super::puma560::{A2, A3, D2, D3, D4};
use crate::math::Vec3;

/// Whether some configuration puts the wrist centre at `p` (base frame) \[m\], joint limits aside.
///
/// The wrist lies at ρ x1 + (d2 + d3) y1 + h z0 for some q1, where (ρ, h) is reachable by the planar arm
/// of lengths a2 and |(a3, d4)|: so |p_xy| ≥ d2 + d3 and |a2 − L| ≤ |(ρ, h)| ≤ a2 + L.
pub fn reachable(p: &Vec3) -> bool {
    let offset = D2 + D3;
    let forearm = A3.hypot(D4);
    let radial_sq = p.x * p.x + p.y * p.y - offset * offset;
    if radial_sq < -1e-12 {
        return false;
    }
    let reach_sq = radial_sq.max(0.0) + p.z * p.z;
    let (inner, outer) = ((A2 - forearm).abs(), A2 + forearm);
    reach_sq <= outer * outer && reach_sq >= inner * inner
}
