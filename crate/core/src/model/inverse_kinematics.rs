//! Closed-form inverse kinematics of the PUMA 560 at the wrist centre (model document, AKB 1986 frames).
//!
//! In frame 1 (the base frame turned by q1 about z0) the wrist centre is
//!
//! ```text
//! x1 = a2 c2 + a3 c23 + d4 s23        (the head-lock function)
//! y1 = d2 + d3                         (the shoulder offset, 0.1501 m)
//! z1 = −a2 s2 − a3 s23 + d4 c23
//! ```
//!
//! so the position splits into the waist angle q1 (from the horizontal position), the elbow angle q3
//! (from the distance |p| to the base origin) and the shoulder angle q2 (from the in-plane position);
//! the wrist angles q4, q5, q6 then follow from R36 = R03ᵀ R06. Every angle returned is brought into its
//! joint range by ±2π where possible, and a branch outside the limits is dropped; only q6 spans more than
//! 2π (±266°), so only q6 can have a second turn within its range. Nothing here allocates
//! or panics; a non-finite input gives no solution.

use super::kinematics::Kinematics;
use super::puma560::{A2, A3, D2, D3, D4, Q_MAX, Q_MIN};
use crate::math::{Joints, Mat3, Vec3};
use core::f64::consts::{PI, TAU};

/// The shoulder offset d2 + d3 \[m\], along y1: the wrist centre's constant distance from the arm's plane.
pub const SHOULDER_OFFSET: f64 = D2 + D3;

/// How far outside a joint range an angle may fall and still count as inside (then clamped) \[rad\]:
/// absorbs the rounding of a configuration that sits on a limit.
pub const LIMIT_TOLERANCE: f64 = 1e-12;

/// Relative slack on the reach tests (|sin| ≤ 1 for the elbow, r ≥ d2 + d3 for the waist) \[1\]: a pose
/// computed from a straight elbow or a head lock rounds to just past the boundary.
pub const REACH_TOLERANCE: f64 = 1e-12;

/// s5 below which the wrist counts as singular \[1\]: only q4 + q6 is then determined. Below it the
/// orientation error of keeping an arbitrary q4 is at most about 2 s5, far under the 1e-10 tests.
pub const WRIST_SINGULAR_TOLERANCE: f64 = 1e-12;

/// At most this many arm solutions (q1, q2, q3): two sides of the shoulder × two elbow bends.
pub const MAX_ARM_SOLUTIONS: usize = 4;

/// At most this many wrist solutions (q4, q5, q6): two wrist flips × two turns of q6 (it spans ±266°).
pub const MAX_WRIST_SOLUTIONS: usize = 4;

/// At most this many full solutions: every arm solution with every wrist solution.
pub const MAX_SOLUTIONS: usize = MAX_ARM_SOLUTIONS * MAX_WRIST_SOLUTIONS;

/// A short list of up to `N` solutions held in place (no allocation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solutions<T: Copy + Default, const N: usize> {
    items: [T; N],
    len: usize,
}

impl<T: Copy + Default, const N: usize> Default for Solutions<T, N> {
    fn default() -> Self {
        Self { items: [T::default(); N], len: 0 }
    }
}

impl<T: Copy + Default, const N: usize> Solutions<T, N> {
    /// The solutions found, in branch order.
    pub fn as_slice(&self) -> &[T] {
        &self.items[..self.len]
    }

    /// The number of solutions found.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when there is no solution.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Iterates over the solutions found.
    pub fn iter(&self) -> core::slice::Iter<'_, T> {
        self.as_slice().iter()
    }

    fn push(&mut self, item: T) {
        if self.len < N {
            self.items[self.len] = item;
            self.len += 1;
        }
    }
}

/// Arm solutions (q1, q2, q3) \[rad\].
pub type ArmSolutions = Solutions<[f64; 3], MAX_ARM_SOLUTIONS>;
/// Wrist solutions (q4, q5, q6) \[rad\].
pub type WristSolutions = Solutions<[f64; 3], MAX_WRIST_SOLUTIONS>;
/// Full solutions q \[rad\].
pub type JointSolutions = Solutions<Joints, MAX_SOLUTIONS>;

/// `angle` moved by a multiple of 2π into joint `i`'s range \[rad\], or `None` when no turn fits.
///
/// An angle within `LIMIT_TOLERANCE` outside the range is clamped onto the limit.
pub fn into_joint_range(i: usize, angle: f64) -> Option<f64> {
    let (lo, hi) = (Q_MIN[i], Q_MAX[i]);
    let t = lo + (angle - lo).rem_euclid(TAU);
    if t <= hi + LIMIT_TOLERANCE {
        Some(t.min(hi))
    } else if t - TAU >= lo - LIMIT_TOLERANCE {
        // Just below the lower limit, which rem_euclid turned into just below lo + 2π.
        Some(lo)
    } else {
        None
    }
}

/// The two elbow angles q3 \[rad\] that put the wrist centre at distance `distance` \[m\] from the base
/// origin (frame 0's origin, on the waist axis at shoulder height), each in its joint range or `None`.
///
/// |p|² = a2² + a3² + d4² + (d2 + d3)² + 2 a2 (a3 c3 + d4 s3), and a3 c3 + d4 s3 = L sin(q3 + φ) with
/// L = √(a3² + d4²), φ = atan2(a3, d4), so q3 = asin(K / L) − φ (entry 0, bent to q3 ≤ atan2(d4, a3), the
/// straight elbow) or π − asin(K / L) − φ (entry 1, q3 ≥ the straight elbow), K = (|p|² − a2² − a3² −
/// d4² − (d2 + d3)²) / (2 a2). Both are `None` beyond reach (|K| > L); the two coincide at the straight
/// elbow (elbow lock).
pub fn elbow_angles(distance: f64) -> [Option<f64>; 2] {
    let l = A3.hypot(D4);
    let phi = A3.atan2(D4);
    let k =
        (distance * distance - A2 * A2 - A3 * A3 - D4 * D4 - SHOULDER_OFFSET * SHOULDER_OFFSET) / (2.0 * A2);
    let sine = k / l;
    if sine.is_nan() || sine.abs() > 1.0 + REACH_TOLERANCE {
        return [None, None];
    }
    let bend = sine.clamp(-1.0, 1.0).asin();
    [into_joint_range(2, bend - phi), into_joint_range(2, PI - bend - phi)]
}

/// The two waist angles q1 \[rad\] that put the wrist centre's horizontal position at (`x`, `y`) [m, base
/// frame], each in its joint range or `None`.
///
/// The wrist centre lies d2 + d3 along y1 from the arm's plane, so it can never come closer than d2 + d3
/// to the waist axis z0: inside that cylinder (x² + y² < (d2 + d3)²) there is no solution. Otherwise
/// x1 = ±ρ with ρ = √(x² + y² − (d2 + d3)²) and q1 = atan2(y, x) − atan2(d2 + d3, x1): entry 0 has the
/// wrist in front of the shoulder (x1 = +ρ, head function ≥ 0), entry 1 behind it (x1 = −ρ). The two
/// coincide on the cylinder (head lock).
pub fn waist_angles(x: f64, y: f64) -> [Option<f64>; 2] {
    match in_plane_reach(x, y) {
        Some(rho) => [waist_angle(x, y, rho), waist_angle(x, y, -rho)],
        None => [None, None],
    }
}

/// ρ = √(x² + y² − (d2 + d3)²) [m], the wrist centre's distance from the z1 axis, or `None` inside the
/// cylinder of radius d2 + d3 about z0 (or for a non-finite point).
fn in_plane_reach(x: f64, y: f64) -> Option<f64> {
    let d = SHOULDER_OFFSET;
    let excess = x * x + y * y - d * d;
    if !excess.is_finite() {
        None
    } else if excess >= 0.0 {
        Some(excess.sqrt())
    } else if excess >= -REACH_TOLERANCE * d * d {
        Some(0.0)
    } else {
        None
    }
}

/// q1 = atan2(y, x) − atan2(d2 + d3, x1) in joint 1's range [rad], for the wrist at `x1` [m] along x1.
fn waist_angle(x: f64, y: f64, x1: f64) -> Option<f64> {
    into_joint_range(0, y.atan2(x) - SHOULDER_OFFSET.atan2(x1))
}

/// The shoulder angle q2 \[rad\] (in its joint range, or `None`) that puts the wrist centre at (`x1`, `z1`)
/// \[m\] in frame 1 with the elbow at `q3` \[rad\].
///
/// (x1, z1) = [[c2, s2], [−s2, c2]] (u, w) with u = a2 + a3 c3 + d4 s3 and w = d4 c3 − a3 s3 (the
/// elbow-lock function), so q2 = atan2(x1 w − z1 u, x1 u + z1 w).
pub fn shoulder_angle(x1: f64, z1: f64, q3: f64) -> Option<f64> {
    let (s3, c3) = q3.sin_cos();
    let u = A2 + A3 * c3 + D4 * s3;
    let w = D4 * c3 - A3 * s3;
    into_joint_range(1, (x1 * w - z1 * u).atan2(x1 * u + z1 * w))
}

/// Every arm configuration (q1, q2, q3) \[rad\] within the limits that puts the wrist centre at
/// `p_wrist_in_base` [m, base frame].
///
/// Up to four: front / behind the shoulder (`waist_angles`) × the two elbow bends (`elbow_angles`), in
/// that order. None beyond reach, inside the cylinder of radius d2 + d3 about z0 (the wrist centre can
/// never be closer than d2 + d3 to the waist axis), or when every branch leaves the joint limits.
pub fn arm_solutions(p_wrist_in_base: &Vec3) -> ArmSolutions {
    let mut out = ArmSolutions::default();
    let p = p_wrist_in_base;
    let Some(rho) = in_plane_reach(p.x, p.y) else {
        return out;
    };
    let elbows = elbow_angles(p.norm());
    for x1 in [rho, -rho] {
        let Some(q1) = waist_angle(p.x, p.y, x1) else {
            continue;
        };
        for q3 in elbows.into_iter().flatten() {
            if let Some(q2) = shoulder_angle(x1, p.z, q3) {
                out.push([q1, q2, q3]);
            }
        }
    }
    out
}

/// The wrist angles (q4, q5, q6) \[rad\] within the limits that give link 6 the orientation
/// `base_from_wrist` (R06) with the arm at `q_arm` = (q1, q2, q3).
///
/// R36 = R03ᵀ R06 = Rx(π/2) Rz(q4) Rx(−π/2) Rz(q5) Rx(π/2) Rz(q6), whose entries give c5 = −R36\[1,2\],
/// s5 c4 = R36\[0,2\], s5 s4 = R36\[2,2\], s5 c6 = R36\[1,0\], s5 s6 = −R36\[1,1\]. The first branch has
/// q5 = atan2(√(R36\[0,2\]² + R36\[2,2\]²), −R36\[1,2\]) ≥ 0, q4 = atan2(R36\[2,2\], R36\[0,2\]),
/// q6 = atan2(−R36\[1,1\], R36\[1,0\]); the second (−q5, q4 + π, q6 + π); each with q6 and q6 + 2π where both
/// fit its ±266°. At the wrist lock (s5 < `WRIST_SINGULAR_TOLERANCE`, c5 > 0) only q4 + q6 =
/// atan2(−R36\[0,1\], R36\[0,0\]) is determined: q4 is then `q4_at_singularity` (e.g. the current q4, brought
/// into its range or clamped onto it; none when it is not finite) and q6 the rest, one branch.
pub fn wrist_solutions(q_arm: &[f64; 3], base_from_wrist: &Mat3, q4_at_singularity: f64) -> WristSolutions {
    let mut out = WristSolutions::default();
    let (r36, c5, s5) = wrist_rotation(q_arm, base_from_wrist);
    if s5 < WRIST_SINGULAR_TOLERANCE && c5 > 0.0 {
        let sum = (-r36[(0, 1)]).atan2(r36[(0, 0)]);
        if q4_at_singularity.is_finite() {
            let q4 = into_joint_range(3, q4_at_singularity)
                .unwrap_or_else(|| q4_at_singularity.clamp(Q_MIN[3], Q_MAX[3]));
            push_wrist(&mut out, q4, s5.atan2(c5), sum - q4);
        }
        return out;
    }
    let q5 = s5.atan2(c5);
    let q4 = r36[(2, 2)].atan2(r36[(0, 2)]);
    let q6 = (-r36[(1, 1)]).atan2(r36[(1, 0)]);
    push_wrist(&mut out, q4, q5, q6);
    push_wrist(&mut out, q4 + PI, -q5, q6 + PI);
    out
}

/// R36 = R03ᵀ R06 for the arm at `q_arm`, with c5 and s5 ≥ 0 read from it (see `wrist_solutions`).
fn wrist_rotation(q_arm: &[f64; 3], base_from_wrist: &Mat3) -> (Mat3, f64, f64) {
    let r36 = Kinematics::arm_rotation(q_arm).transpose() * base_from_wrist;
    (r36, -r36[(1, 2)], r36[(0, 2)].hypot(r36[(2, 2)]))
}

/// Whether the wrist solutions for the arm at `q_arm` fall on the wrist lock, where they depend on the
/// given q4 (`wrist_solutions`).
fn wrist_is_singular(q_arm: &[f64; 3], base_from_wrist: &Mat3) -> bool {
    let (_, c5, s5) = wrist_rotation(q_arm, base_from_wrist);
    s5 < WRIST_SINGULAR_TOLERANCE && c5 > 0.0
}

/// Adds (q4, q5, q6) brought into the limits, with q6 + 2π as a second entry where it fits too.
fn push_wrist(out: &mut WristSolutions, q4: f64, q5: f64, q6: f64) {
    let (Some(q4), Some(q5), Some(q6)) =
        (into_joint_range(3, q4), into_joint_range(4, q5), into_joint_range(5, q6))
    else {
        return;
    };
    out.push([q4, q5, q6]);
    if q6 + TAU <= Q_MAX[5] {
        out.push([q4, q5, q6 + TAU]);
    }
}

/// Every configuration q \[rad\] within the limits that puts the wrist centre at `p_wrist_in_base` \[m\] with
/// link 6 at orientation `base_from_wrist` (R06), both in the base frame.
///
/// Every arm solution (`arm_solutions`) with every wrist solution (`wrist_solutions`, which keeps
/// `q4_at_singularity` at the wrist lock); up to 16.
pub fn solutions(p_wrist_in_base: &Vec3, base_from_wrist: &Mat3, q4_at_singularity: f64) -> JointSolutions {
    let mut out = JointSolutions::default();
    for arm in arm_solutions(p_wrist_in_base).iter() {
        for wrist in wrist_solutions(arm, base_from_wrist, q4_at_singularity).iter() {
            out.push(Joints::new(arm[0], arm[1], arm[2], wrist[0], wrist[1], wrist[2]));
        }
    }
    out
}

/// Of all solutions within the limits for the goal pose (wrist centre `p_goal` \[m\], orientation `r_goal`
/// = R06, base frame), the one nearest `q_current` \[rad\]; `None` when the goal is unreachable.
///
/// Nearest in the Euclidean joint-space metric Σ (q_i − q_current,i)² \[rad²\] (the first of equals in
/// branch order). At a wrist lock the current q4 is kept and q6 takes the rest of q4 + q6.
pub fn nearest(q_current: &Joints, p_goal: &Vec3, r_goal: &Mat3) -> Option<Joints> {
    // The arm solutions nearest first by their own share of the distance: the wrist's share only adds
    // to it, so once an arm's share exceeds the best full distance found (with a margin far above the
    // rounding of the two sums), neither it nor any later arm can hold a nearer solution, and their wrist
    // solutions are never computed. Ties still go to the first in branch order (arm-major, as
    // `solutions` lists them), so the result is exactly that of a search over every solution.
    let arms = arm_solutions(p_goal);
    let mut order = [(0.0, 0); MAX_ARM_SOLUTIONS];
    for (k, arm) in arms.iter().enumerate() {
        order[k] = ((0..3).map(|i| (arm[i] - q_current[i]).powi(2)).sum::<f64>(), k);
    }
    let order = &mut order[..arms.len()];
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut best: Option<(f64, usize, Joints)> = None;
    for &(arm_distance, k) in order.iter() {
        if best.is_some_and(|(d, _, _)| arm_distance > d * (1.0 + 1e-9)) {
            break;
        }
        let arm = arms.as_slice()[k];
        for (w, wrist) in wrist_solutions(&arm, r_goal, q_current[3]).iter().enumerate() {
            let q = Joints::new(arm[0], arm[1], arm[2], wrist[0], wrist[1], wrist[2]);
            let distance = (q - q_current).norm_squared();
            let rank = k * MAX_WRIST_SOLUTIONS + w;
            if best.is_none_or(|(d, r, _)| distance < d || (distance == d && rank < r)) {
                best = Some((distance, rank, q));
            }
        }
    }
    best.map(|(_, _, q)| q)
}

/// Of all arm solutions (q1, q2, q3) within the limits for the wrist centre at `p_goal` [m, base frame],
/// the one nearest q_current's first three joints \[rad\]; `None` when the point is unreachable.
///
/// Nearest in the Euclidean metric Σ_{i ≤ 3} (q_i − q_current,i)² \[rad²\] (the first of equals).
pub fn nearest_position(q_current: &Joints, p_goal: &Vec3) -> Option<[f64; 3]> {
    let mut best: Option<(f64, [f64; 3])> = None;
    for arm in arm_solutions(p_goal).iter() {
        let distance: f64 = (0..3).map(|i| (arm[i] - q_current[i]).powi(2)).sum();
        if best.is_none_or(|(d, _)| distance < d) {
            best = Some((distance, *arm));
        }
    }
    best.map(|(_, arm)| arm)
}

/// The solutions for one goal pose, kept while the goal stays the same, so that finding the nearest from
/// each new q is a scan of at most 16 configurations instead of a new inverse kinematics.
///
/// Keyed by the exact bits of the goal (wrist centre and R06): any change, however small, solves again,
/// so `nearest` returns exactly what `inverse_kinematics::nearest` returns, bit for bit. A goal on the
/// wrist lock (where the solutions depend on the current q4) is never kept.
#[derive(Clone, Copy, Debug, Default)]
pub struct SolutionCache {
    /// The goal's bits and its solutions (in branch order), `None` for a goal whose solutions depend on
    /// q4; nothing before the first goal.
    kept: Option<([u64; 12], Option<JointSolutions>)>,
    /// The last full scan of the kept solutions: from where (q), which was nearest, and how far q may move
    /// from there [rad] with that one still the nearest.
    pick: Option<(Joints, usize, f64)>,
}

impl SolutionCache {
    /// `nearest(q_current, p_goal, r_goal)`, from the kept solutions when the goal is unchanged.
    pub fn nearest(&mut self, q_current: &Joints, p_goal: &Vec3, r_goal: &Mat3) -> Option<Joints> {
        // The goal's bits: p, then R column by column. Entry by entry from slices (chaining nalgebra's
        // matrix iterators took their generic path in wasm, some 3 % of a tick inside the locks).
        let mut key = [0u64; 12];
        for (k, x) in p_goal.as_slice().iter().enumerate() {
            key[k] = x.to_bits();
        }
        for (k, x) in r_goal.as_slice().iter().enumerate() {
            key[3 + k] = x.to_bits();
        }
        if self.kept.as_ref().is_none_or(|(kept, _)| *kept != key) {
            let arms = arm_solutions(p_goal);
            let depends_on_q4 = arms.iter().any(|arm| wrist_is_singular(arm, r_goal));
            // Off the wrist lock the given q4 is never read.
            self.kept = Some((key, (!depends_on_q4).then(|| solutions(p_goal, r_goal, f64::NAN))));
            self.pick = None;
        }
        let Some((_, Some(all))) = &self.kept else {
            return nearest(q_current, p_goal, r_goal);
        };
        let all = all.as_slice();
        // Within `reach` of the last scan's q the same solution is still the nearest (below), strictly, by
        // far more than the scan's rounding: it is what the scan would pick.
        if let Some((from, k, reach)) = self.pick
            && (q_current - from).norm() < reach
        {
            return Some(all[k]);
        }
        // The first of the nearest in branch order, as `nearest` picks it, and the next nearest distance.
        let mut best: Option<(f64, usize)> = None;
        let mut second = f64::INFINITY;
        for (k, q) in all.iter().enumerate() {
            let distance = (q - q_current).norm_squared();
            if best.is_none_or(|(d, _)| distance < d) {
                if let Some((d, _)) = best {
                    second = second.min(d);
                }
                best = Some((distance, k));
            } else {
                second = second.min(distance);
            }
        }
        // Moving q by δ changes each distance by at most |δ| (the triangle inequality), so the nearest
        // stays the nearest while 2|δ| < (second − nearest); a margin of 1e-9 of the distance keeps the
        // pick clear of the scan's rounding (about 1e-16 of it).
        // (With one solution it is the nearest from everywhere.)
        self.pick = best.map(|(d, k)| {
            let (nearest, next) = (d.sqrt(), second.sqrt());
            let reach = if next.is_finite() { 0.5 * (next - nearest) - 1e-9 * next } else { f64::INFINITY };
            (*q_current, k, reach)
        });
        best.map(|(_, k)| all[k])
    }
}
