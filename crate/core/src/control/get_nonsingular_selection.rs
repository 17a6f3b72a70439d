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
    // Built where it is returned (a finished matrix moved into the result is a `memory.copy` in wasm).
    let mut selection = Selection { s: Matrix6::zeros(), rows: 0 };
    let (s, row) = (&mut selection.s, &mut selection.rows);
    for v in &linear.0[..linear.1] {
        s.fixed_view_mut::<1, 3>(*row, 0).copy_from(&v.transpose());
        *row += 1;
    }
    for w in &angular.0[..angular.1] {
        s.fixed_view_mut::<1, 3>(*row, 3).copy_from(&w.transpose());
        *row += 1;
    }
    selection
}
