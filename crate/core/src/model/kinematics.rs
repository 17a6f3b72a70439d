//! Forward kinematics of every frame and the geometric Jacobians of the PUMA 560 (model document).

use super::puma560::{COS_ALPHA, DOF, FLANGE_OFFSET, LINK_A, LINK_D, SIN_ALPHA};
use crate::math::{Jacobian, Joints, Mat3, Transform, Vec3, sin_cos};

/// The link frames at one configuration: the data every other algorithm reads.
///
/// `base_from_link[i]` is T(0, i+1); `parent_from_link(i)` is T(i, i+1) of the modified-DH chain
/// (0-based: entry 0 is T(0,1)). Frames 4, 5 and 6 share the wrist centre as origin.
#[derive(Clone, Copy, Debug)]
pub struct Kinematics {
    /// Each link's frame in the base frame.
    pub base_from_link: [Transform; DOF],
    /// sin q_i and cos q_i, computed once and shared with the singularity functions.
    pub sin_q: [f64; DOF],
    pub cos_q: [f64; DOF],
}

/// One modified-DH step T(i−1,i) = Rx(α) · Tx(a) · Rz(q) · Tz(d), from sin and cos of α and q.
fn modified_dh(sa: f64, ca: f64, a: f64, d: f64, sq: f64, cq: f64) -> Transform {
    Transform {
        rotation: Mat3::new(cq, -sq, 0.0, ca * sq, ca * cq, -sa, sa * sq, sa * cq, ca),
        translation: Vec3::new(a, -sa * d, ca * d),
    }
}

/// R_{0,i} = R_{0,i−1} Rx(α) Rz(q) for joint i (0-based) from `prev` = R_{0,i−1}: Rx permutes (and
/// negates) the previous columns, Rz mixes the first two; 12 products instead of a 27-product matrix
/// multiplication.
#[inline]
fn next_rotation(prev: &Mat3, i: usize, sq: f64, cq: f64) -> Mat3 {
    let (r0, r1, r2) =
        (prev.column(0).into_owned(), prev.column(1).into_owned(), prev.column(2).into_owned());
    let (m1, m2) = if SIN_ALPHA[i] > 0.5 {
        (r2, -r1)
    } else if SIN_ALPHA[i] < -0.5 {
        (-r2, r1)
    } else {
        (r1, r2)
    };
    Mat3::from_columns(&[r0 * cq + m1 * sq, m1 * cq - r0 * sq, m2])
}

/// Rx(α_{i−1}) w for joint i (0-based): α is 0 or ±π/2, so the rotation is a signed swap of y and z.
#[inline]
fn rx(i: usize, w: Vec3) -> Vec3 {
    if SIN_ALPHA[i] > 0.5 {
        Vec3::new(w.x, -w.z, w.y)
    } else if SIN_ALPHA[i] < -0.5 {
        Vec3::new(w.x, w.z, -w.y)
    } else {
        w
    }
}

/// Rx(α_{i−1})ᵀ v for joint i (0-based).
#[inline]
fn rx_transpose(i: usize, v: Vec3) -> Vec3 {
    if SIN_ALPHA[i] > 0.5 {
        Vec3::new(v.x, v.z, -v.y)
    } else if SIN_ALPHA[i] < -0.5 {
        Vec3::new(v.x, -v.z, v.y)
    } else {
        v
    }
}

impl Kinematics {
    /// `parent_from_link(i).rotation * v` without a matrix product: R = Rx(α) Rz(q).
    #[inline]
    pub fn to_parent(&self, i: usize, v: &Vec3) -> Vec3 {
        let (s, c) = (self.sin_q[i], self.cos_q[i]);
        rx(i, Vec3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z))
    }

    /// `parent_from_link(i).rotation.transpose() * v` without a matrix product: Rᵀ = Rz(q)ᵀ Rx(α)ᵀ.
    #[inline]
    pub fn to_link(&self, i: usize, v: &Vec3) -> Vec3 {
        let (s, c) = (self.sin_q[i], self.cos_q[i]);
        let u = rx_transpose(i, *v);
        Vec3::new(c * u.x + s * u.y, -s * u.x + c * u.y, u.z)
    }

    /// Link i's frame in its parent's frame, T(i, i+1) (modified DH).
    pub fn parent_from_link(&self, i: usize) -> Transform {
        modified_dh(SIN_ALPHA[i], COS_ALPHA[i], LINK_A[i], LINK_D[i], self.sin_q[i], self.cos_q[i])
    }

    /// Link i's origin in its parent's frame \[m\]: T(i, i+1)'s translation, the same at every q.
    pub fn parent_translation(i: usize) -> Vec3 {
        Vec3::new(LINK_A[i], -SIN_ALPHA[i] * LINK_D[i], COS_ALPHA[i] * LINK_D[i])
    }

    /// Forward kinematics of every frame at joint angles `q` \[rad\]. (Not inlined: its callers are
    /// many, and each inlined copy would carry the frames' initial values.)
    #[inline(never)]
    pub fn new(q: &Joints) -> Self {
        let mut kin =
            Self { base_from_link: [Transform::identity(); DOF], sin_q: [0.0; DOF], cos_q: [0.0; DOF] };
        kin.update(q);
        kin
    }

    /// `Kinematics::new(q)` written in place (the tick's model is kept, so no frame is copied each tick).
    pub fn update(&mut self, q: &Joints) {
        for i in 0..DOF {
            (self.sin_q[i], self.cos_q[i]) = sin_cos(q[i]);
        }
        let (sin_q, cos_q, base_from_link) = (&self.sin_q, &self.cos_q, &mut self.base_from_link);
        base_from_link[0] = modified_dh(SIN_ALPHA[0], COS_ALPHA[0], LINK_A[0], LINK_D[0], sin_q[0], cos_q[0]);
        for i in 1..DOF {
            let prev = &base_from_link[i - 1];
            let rotation = next_rotation(&prev.rotation, i, sin_q[i], cos_q[i]);
            // R_{0,i−1} (a x̂ + d Rx(α) ẑ): Rx(α) ẑ is ±y or z, so one column stands for the product.
            let (r0, r1, r2) = (prev.rotation.column(0), prev.rotation.column(1), prev.rotation.column(2));
            let along_d = if SIN_ALPHA[i] > 0.5 {
                -r1
            } else if SIN_ALPHA[i] < -0.5 {
                r1.into_owned()
            } else {
                r2.into_owned()
            };
            // Frames 5 and 6 (a = d = 0) keep the wrist centre: no products that only add zeros.
            let translation = if LINK_A[i] == 0.0 && LINK_D[i] == 0.0 {
                prev.translation
            } else {
                r0 * LINK_A[i] + along_d * LINK_D[i] + prev.translation
            };
            base_from_link[i] = Transform { rotation, translation };
        }
    }

    /// R03, the orientation of frame 3 in the base frame, at the arm angles `q_arm` = (q1, q2, q3) \[rad\]:
    /// the same products as `Kinematics::new` (bit for bit), without the wrist's three frames or any
    /// translation (the inverse kinematics needs it once per arm solution).
    pub fn arm_rotation(q_arm: &[f64; 3]) -> Mat3 {
        let (s1, c1) = sin_cos(q_arm[0]);
        let mut rotation = modified_dh(SIN_ALPHA[0], COS_ALPHA[0], LINK_A[0], LINK_D[0], s1, c1).rotation;
        for (i, q) in q_arm.iter().enumerate().skip(1) {
            let (sq, cq) = sin_cos(*q);
            rotation = next_rotation(&rotation, i, sq, cq);
        }
        rotation
    }

    /// Joint i's axis z_i in the base frame (0-based i).
    pub fn z_in_base(&self, i: usize) -> Vec3 {
        self.base_from_link[i].axis(2)
    }

    /// Frame i's origin in the base frame \[m\] (0-based i: entry 0 is frame 1).
    pub fn origin_in_base(&self, i: usize) -> Vec3 {
        self.base_from_link[i].translation
    }

    /// The wrist centre, origin of frames 4–6, in the base frame \[m\]: the lab's control point.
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
        let p = self.p_wrist_in_base();
        let mut j = Jacobian::zeros();
        for i in 0..DOF {
            let z = self.z_in_base(i);
            // Joints 4–6: p − o_i is exactly zero, and so is the block (left as zeros, not computed).
            if i < 3 {
                let v = z.cross(&(p - self.origin_in_base(i)));
                j.fixed_view_mut::<3, 1>(0, i).copy_from(&v);
            }
            j.fixed_view_mut::<3, 1>(3, i).copy_from(&z);
        }
        j
    }

    /// The 6×6 Jacobian at the flange, rows [v; ω] in the base frame.
    pub fn flange_jacobian(&self) -> Jacobian {
        self.jacobian_at(&self.base_from_flange().translation)
    }
}

impl Kinematics {
    /// J̇ q̇ at the wrist centre: the acceleration [a; α] (base frame) the arm has with q̈ = 0 at rates `qd`.
    ///
    /// Column i of J is [z_i × (p − o_i); z_i] (0-based i; z_i, o_i joint i+1's axis and origin); with
    /// ω_i the angular velocity of the link joint i+1 turns (link i, ω_0 = 0) and v_i the velocity of o_i,
    /// ż_i = ω_i × z_i and d/dt (p − o_i) = v_p − v_i, so
    /// J̇q̇ = Σ q̇_i [ż_i × (p − o_i) + z_i × (v_p − v_i); ż_i].
    pub fn bias_acceleration(&self, qd: &Joints) -> nalgebra::Vector6<f64> {
        let p = self.p_wrist_in_base();
        let z: [Vec3; DOF] = core::array::from_fn(|i| self.z_in_base(i));
        // ω_i: the angular velocity of link i (ω_0 = 0, the base).
        let mut omega = [Vec3::zeros(); DOF];
        for i in 1..DOF {
            omega[i] = omega[i - 1] + z[i - 1] * qd[i - 1];
        }
        // The velocities of the origins o_1 (on the base, still), o_2, o_3 and of p, the origin of frames
        // 4–6 (o_4 = o_5 = o_6, fixed on link 3).
        let o = [self.origin_in_base(0), self.origin_in_base(1), self.origin_in_base(2)];
        let v1 = omega[1].cross(&(o[1] - o[0]));
        let v2 = v1 + omega[2].cross(&(o[2] - o[1]));
        let v_p = v2 + omega[3].cross(&(p - o[2]));
        let v_origin = [Vec3::zeros(), v1, v2];
        let mut angular = Vec3::zeros();
        for i in 1..DOF {
            angular += omega[i].cross(&z[i]) * qd[i];
        }
        // Joints 4–6 turn about axes through p, so their linear terms vanish (p − o_i = 0, v_p − v_i = 0).
        let mut linear = z[0].cross(&v_p) * qd[0];
        for i in 1..3 {
            let z_dot = omega[i].cross(&z[i]);
            linear += (z_dot.cross(&(p - o[i])) + z[i].cross(&(v_p - v_origin[i]))) * qd[i];
        }
        nalgebra::Vector6::new(linear.x, linear.y, linear.z, angular.x, angular.y, angular.z)
    }
}
