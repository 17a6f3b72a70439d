//! `GetNonsingularSelection` (handout): the selection matrix S whose n′ rows span the directions the arm
//! can still move in, orthogonal to the singular directions of the active locks.

use super::detection::Locks;
use crate::math::Vec3;
use crate::model::kinematics::Kinematics;
use crate::model::singularity_functions::SingularDirections;
use nalgebra::Matrix6;

/// An n′×6 selection matrix, stored as a 6×6 whose rows past `rows` are zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Selection {
    /// S, padded with zero rows.
    pub s: Matrix6<f64>,
    /// n′ = 6 − the number of active locks.
    pub rows: usize,
}

/// An orthonormal basis of the plane perpendicular to the unit vector `n`, built from a frame axis:
/// `hint` (not parallel to `n`) projected onto the plane, then n × that.
fn plane_basis(n: &Vec3, hint: &Vec3) -> [Vec3; 2] {
    let a = (hint - n * n.dot(hint)).normalize();
    [a, n.cross(&a)]
}

/// `get_nonsingular_selection` (handout): rows orthonormal and orthogonal to the singular directions of
/// the active `locks`, n′ = 6 − their number.
///
/// The linear rows are built from frame axes, as the handout hints. Head alone: x1 and z0 (the handout's
/// example). Elbow alone: the plane perpendicular to p/|p| from y1 and z0. Head and elbow: the one direction
/// y1 × p/|p|, normalised (p has a component along y1 from the shoulder offset, so the two singular
/// directions are not orthogonal; the remaining row is orthogonal to both). Wrist: y4 and z4 replace the
/// angular rows.
pub fn get_nonsingular_selection(kin: &Kinematics, locks: &Locks) -> Selection {
    let dirs = SingularDirections::new(kin);
    let x1 = kin.base_from_link[0].axis(0);
    let linear: ([Vec3; 3], usize) = match (locks.head, locks.elbow) {
        (false, false) => ([Vec3::x(), Vec3::y(), Vec3::z()], 3),
        (true, false) => ([x1, Vec3::z(), Vec3::zeros()], 2),
        (false, true) => {
            let [a, b] = plane_basis(&dirs.elbow, &Vec3::z());
            ([a, b, Vec3::zeros()], 2)
        }
        (true, true) => ([dirs.head.cross(&dirs.elbow).normalize(), Vec3::zeros(), Vec3::zeros()], 1),
    };
    let angular: ([Vec3; 3], usize) = if locks.wrist {
        let frame4 = &kin.base_from_link[3];
        ([frame4.axis(1), frame4.axis(2), Vec3::zeros()], 2)
    } else {
        ([Vec3::x(), Vec3::y(), Vec3::z()], 3)
    };
    // Built in the return value from scalars: built in a local and moved there (as with `Matrix6::zeros`
    // and rows copied in), it is a `memory.copy` in wasm. (The counts are at most 3 already: `min` shows
    // the compiler that every index is in range, so no panic path keeps the matrix in memory.)
    let (n_linear, n_angular) = (linear.1.min(3), angular.1.min(3));
    let zero = Vec3::zeros();
    let row = |r: usize| {
        if r < n_linear {
            (linear.0[r], zero)
        } else if r - n_linear < n_angular {
            (zero, angular.0[r - n_linear])
        } else {
            (zero, zero)
        }
    };
    let [(l0, a0), (l1, a1), (l2, a2), (l3, a3), (l4, a4), (l5, a5)] =
        [row(0), row(1), row(2), row(3), row(4), row(5)];
    #[rustfmt::skip]
    let s = Matrix6::new(
        l0.x, l0.y, l0.z, a0.x, a0.y, a0.z,
        l1.x, l1.y, l1.z, a1.x, a1.y, a1.z,
        l2.x, l2.y, l2.z, a2.x, a2.y, a2.z,
        l3.x, l3.y, l3.z, a3.x, a3.y, a3.z,
        l4.x, l4.y, l4.z, a4.x, a4.y, a4.z,
        l5.x, l5.y, l5.z, a5.x, a5.y, a5.z,
    );
    Selection { s, rows: n_linear + n_angular }
}
