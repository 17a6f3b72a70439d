//! Rigid-body dynamics of the PUMA 560, τ = A(q) q̈ + b(q, q̇) + G(q) (AKB 1986 inertial data).
//!
//! Two independent algorithms: the recursive Newton–Euler algorithm (RNEA, Craig's outward/inward
//! recursions for modified-DH frames) gives inverse dynamics, b and G; the composite-rigid-body algorithm
//! (CRBA, Walker & Orin 1982) gives A. The tests check each against the other and against energy identities.

use super::kinematics::Kinematics;
use super::puma560::{DOF, GRAVITY, INERTIA, MASS, ROTOR_INERTIA, com_in_link};
use crate::math::{Joints, MassMatrix, Mat3, Vec3};

/// Link `i`'s principal inertias about its COM, in its own frame axes (the inertia tensor's diagonal;
/// AKB's products of inertia are zero) [kg·m²].
fn inertia_in_link(i: usize) -> Vec3 {
    Vec3::from(INERTIA[i])
}

/// Whether an inverse-dynamics pass includes gravity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Gravity {
    /// Gravity 9.81 m/s² along −z0.
    On,
    /// No gravity (for b alone, or A's columns).
    Off,
}

/// Recursive Newton–Euler inverse dynamics: the torques [N·m] that give accelerations `qdd` at rates `qd`.
///
/// With `Gravity::On` this is A q̈ + b + G; with q̈ = 0 it is b + G in one pass.
pub fn inverse_dynamics(kin: &Kinematics, qd: &Joints, qdd: &Joints, gravity: Gravity) -> Joints {
    let z = Vec3::z();
    // Outward recursion, each quantity in its own link's frame. Gravity enters as an upward acceleration
    // of the base, so every link "feels" it without a separate term.
    let mut omega = Vec3::zeros();
    let mut omega_dot = Vec3::zeros();
    let mut v_dot = match gravity {
        Gravity::On => Vec3::new(0.0, 0.0, GRAVITY),
        Gravity::Off => Vec3::zeros(),
    };
    let mut force = [Vec3::zeros(); DOF];
    let mut moment = [Vec3::zeros(); DOF];
    for i in 0..DOF {
        let p = &Kinematics::parent_translation(i);
        let omega_parent_in_link = kin.to_link(i, &omega);
        let v_dot_link = kin.to_link(i, &(omega_dot.cross(p) + omega.cross(&omega.cross(p)) + v_dot));
        omega_dot = kin.to_link(i, &omega_dot) + omega_parent_in_link.cross(&(z * qd[i])) + z * qdd[i];
        omega = omega_parent_in_link + z * qd[i];
        v_dot = v_dot_link;
        let c = com_in_link(i);
        let v_dot_com = omega_dot.cross(&c) + omega.cross(&omega.cross(&c)) + v_dot;
        let inertia = inertia_in_link(i);
        force[i] = MASS[i] * v_dot_com;
        moment[i] = inertia.component_mul(&omega_dot) + omega.cross(&inertia.component_mul(&omega));
    }
    // Inward recursion: the force f and moment n that link i−1 exerts on link i, in frame i.
    let mut tau = Joints::zeros();
    let mut f = Vec3::zeros();
    let mut n = Vec3::zeros();
    for i in (0..DOF).rev() {
        let (f_child, n_child) = if i + 1 < DOF {
            let f_child = kin.to_parent(i + 1, &f);
            (f_child, kin.to_parent(i + 1, &n) + Kinematics::parent_translation(i + 1).cross(&f_child))
        } else {
            (Vec3::zeros(), Vec3::zeros())
        };
        f = f_child + force[i];
        n = moment[i] + n_child + com_in_link(i).cross(&force[i]);
        tau[i] = n.z;
    }
    tau
}

/// G(q): the torques that hold q still against gravity [N·m].
pub fn gravity_torque(kin: &Kinematics) -> Joints {
    inverse_dynamics(kin, &Joints::zeros(), &Joints::zeros(), Gravity::On)
}

/// b(q, q̇) = C(q, q̇) q̇: the Coriolis and centrifugal torques [N·m].
pub fn coriolis_torque(kin: &Kinematics, qd: &Joints) -> Joints {
    inverse_dynamics(kin, qd, &Joints::zeros(), Gravity::Off)
}

/// b(q, q̇) + G(q) in one RNEA pass [N·m].
pub fn coriolis_and_gravity(kin: &Kinematics, qd: &Joints) -> Joints {
    inverse_dynamics(kin, qd, &Joints::zeros(), Gravity::On)
}

/// A(q) without rotor inertia, by the composite-rigid-body algorithm [kg·m²].
///
/// Everything is expressed in the base frame about the base origin O. The composite of links j..6 has
/// mass M, first moment h = Σ m c and rotational inertia I_O about O. A unit acceleration of joint j alone
/// (ω̇ = z_j, v̇_O = o_j × z_j, from rest) needs the spatial force f = M v̇_O + ω̇ × h,
/// n_O = h × v̇_O + I_O ω̇, and A_ij = z_i · (n_O − o_i × f) for every i ≤ j.
pub fn mass_matrix(kin: &Kinematics) -> MassMatrix {
    // Each joint's axis as a spatial (Plücker) motion vector about O: [z_i; o_i × z_i]. Then
    // A_ij = z_i · (n_O − o_i × f) = z_i · n_O + (o_i × z_i) · f, one 6-D dot product.
    let axes: [(Vec3, Vec3); DOF] = core::array::from_fn(|i| {
        let z = kin.z_in_base(i);
        (z, kin.origin_in_base(i).cross(&z))
    });
    let mut a = MassMatrix::zeros();
    let mut mass = 0.0;
    let mut first_moment = Vec3::zeros();
    let mut inertia_about_origin = Mat3::zeros();
    for j in (0..DOF).rev() {
        let base_from_link = &kin.base_from_link[j];
        let c = base_from_link.apply(&com_in_link(j));
        let rotation = &base_from_link.rotation;
        mass += MASS[j];
        first_moment += MASS[j] * c;
        // R diag(I) Rᵀ = Σ_k I_k r_k r_kᵀ with r_k the link's axes, plus the parallel-axis term.
        let principal = inertia_in_link(j);
        for k in 0..3 {
            let axis = rotation.column(k);
            inertia_about_origin += principal[k] * axis * axis.transpose();
        }
        inertia_about_origin += MASS[j] * (Mat3::identity() * c.norm_squared() - c * c.transpose());

        let (z_j, v_dot_origin) = axes[j];
        let f = mass * v_dot_origin + z_j.cross(&first_moment);
        let n_origin = first_moment.cross(&v_dot_origin) + inertia_about_origin * z_j;
        for (i, (z_i, m_i)) in axes.iter().enumerate().take(j + 1) {
            let value = z_i.dot(&n_origin) + m_i.dot(&f);
            a[(i, j)] = value;
            a[(j, i)] = value;
        }
    }
    a
}

/// A(q) with the reflected rotor inertia G²·Jm added to its diagonal [kg·m²] (model document).
pub fn mass_matrix_with_rotors(kin: &Kinematics) -> MassMatrix {
    let mut a = mass_matrix(kin);
    for i in 0..DOF {
        a[(i, i)] += ROTOR_INERTIA[i];
    }
    a
}

/// The total kinetic energy ½ q̇ᵀ A q̇ \[J\] (without rotors).
pub fn kinetic_energy(kin: &Kinematics, qd: &Joints) -> f64 {
    0.5 * qd.dot(&(mass_matrix(kin) * qd))
}

/// The gravitational potential energy Σ m g z_com \[J\], zero at the base frame's height.
pub fn potential_energy(kin: &Kinematics) -> f64 {
    (0..DOF).map(|i| MASS[i] * GRAVITY * kin.base_from_link[i].apply(&com_in_link(i)).z).sum()
}
