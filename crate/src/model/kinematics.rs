//! Forward kinematics of every frame and the geometric Jacobians of the PUMA 560 (model document).

use super::puma560::{ALPHA, DOF, FLANGE_OFFSET, LINK_A, LINK_D};
use crate::math::{Jacobian, Joints, Mat3, Transform, Vec3};

/// The link frames at one configuration: the data every other algorithm reads.
///
/// `parent_from_link[i]` is T(i, i+1) of the modified-DH chain (0-based: entry 0 is T(0,1));
/// `base_from_link[i]` is T(0, i+1). Frames 4, 5 and 6 share the wrist centre as origin.
#[derive(Clone, Copy, Debug)]
pub struct Kinematics {
    /// Each link's frame in its parent's frame (modified DH).
    pub parent_from_link: [Transform; DOF],
    /// Each link's frame in the base frame.
    pub base_from_link: [Transform; DOF],
}

/// One modified-DH step T(i−1,i) = Rx(α) · Tx(a) · Rz(q) · Tz(d).
fn modified_dh(alpha: f64, a: f64, d: f64, q: f64) -> Transform {
    let (sa, ca) = alpha.sin_cos();
    let (sq, cq) = q.sin_cos();
    Transform {
        rotation: Mat3::new(cq, -sq, 0.0, ca * sq, ca * cq, -sa, sa * sq, sa * cq, ca),
        translation: Vec3::new(a, -sa * d, ca * d),
    }
}

impl Kinematics {
    /// Forward kinematics of every frame at joint angles `q` [rad].
    pub fn new(q: &Joints) -> Self {
        let parent_from_link: [Transform; DOF] =
            core::array::from_fn(|i| modified_dh(ALPHA[i], LINK_A[i], LINK_D[i], q[i]));
        let mut base_from_link = parent_from_link;
        for i in 1..DOF {
            base_from_link[i] = base_from_link[i - 1].then(&parent_from_link[i]);
        }
        Self { parent_from_link, base_from_link }
    }

    /// Joint i's axis z_i in the base frame (0-based i).
    pub fn z_in_base(&self, i: usize) -> Vec3 {
        self.base_from_link[i].axis(2)
    }

    /// Frame i's origin in the base frame [m] (0-based i: entry 0 is frame 1).
    pub fn origin_in_base(&self, i: usize) -> Vec3 {
        self.base_from_link[i].translation
    }

    /// The wrist centre, origin of frames 4–6, in the base frame [m]: the lab's control point.
    pub fn p_wrist_in_base(&self) -> Vec3 {
        self.base_from_link[5].translation
    }

    /// R06: the orientation of frame 6 in the base frame.
    pub fn base_from_wrist_rotation(&self) -> Mat3 {
        self.base_from_link[5].rotation
    }

    /// The flange frame: frame 6 moved `FLANGE_OFFSET` along z6.
    pub fn base_from_flange(&self) -> Transform {
        let wrist = self.base_from_link[5];
        Transform { rotation: wrist.rotation, translation: wrist.translation + wrist.axis(2) * FLANGE_OFFSET }
    }

    /// The geometric Jacobian at a point `p_in_base` carried by link 6: columns [z_i × (p − o_i); z_i].
    pub fn jacobian_at(&self, p_in_base: &Vec3) -> Jacobian {
        let mut j = Jacobian::zeros();
        for i in 0..DOF {
            let z = self.z_in_base(i);
            let v = z.cross(&(p_in_base - self.origin_in_base(i)));
            j.fixed_view_mut::<3, 1>(0, i).copy_from(&v);
            j.fixed_view_mut::<3, 1>(3, i).copy_from(&z);
        }
        j
    }

    /// The 6×6 Jacobian at the wrist centre, rows [v; ω] in the base frame. Its upper-right 3×3 block is
    /// exactly zero because joints 4–6 rotate about axes through the wrist centre.
    pub fn jacobian(&self) -> Jacobian {
        let mut j = self.jacobian_at(&self.p_wrist_in_base());
        // z_i × 0 is computed as a difference of equal vectors; make the known zeros exact.
        j.fixed_view_mut::<3, 3>(0, 3).fill(0.0);
        j
    }

    /// The 6×6 Jacobian at the flange, rows [v; ω] in the base frame.
    pub fn flange_jacobian(&self) -> Jacobian {
        self.jacobian_at(&self.base_from_flange().translation)
    }
}
