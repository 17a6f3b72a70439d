//! The model at one state: what the controller and the integrator read during one servo tick (the
//! "data" half of Pinocchio's model/data split; the constant model is `puma560`).

use super::dynamics::{coriolis_and_gravity, gravity_torque, mass_matrix, mass_matrix_with_rotors};
use super::kinematics::Kinematics;
use crate::math::{Jacobian, Joints, MassMatrix};
use nalgebra::{Cholesky, Const, Vector6};

/// The model at one state: everything the controller and the integrator read during a tick.
#[derive(Clone, Copy, Debug)]
pub struct Dynamics {
    pub q: Joints,
    pub dq: Joints,
    pub kin: Kinematics,
    /// A(q), with the rotor inertia when it is on [kg·m²].
    pub a: MassMatrix,
    a_factor: Cholesky<f64, Const<6>>,
    /// b(q, q̇) + G(q) [N·m].
    pub b_plus_g: Joints,
    /// The wrist-centre Jacobian.
    pub j: Jacobian,
}

impl Dynamics {
    /// Computes the model at joint angles `q` \[rad\] and rates `dq` [rad/s]; `rotors` adds G²·Jm to A.
    pub fn new(q: &Joints, dq: &Joints, rotors: bool) -> Self {
        let kin = Kinematics::new(q);
        let a = if rotors { mass_matrix_with_rotors(&kin) } else { mass_matrix(&kin) };
        // A is symmetric positive definite everywhere (tested over the whole joint range).
        let a_factor = a.cholesky().expect("A(q) is positive definite");
        Self { q: *q, dq: *dq, kin, a, a_factor, b_plus_g: coriolis_and_gravity(&kin, dq), j: kin.jacobian() }
    }

    /// A⁻¹ x, by the Cholesky factor.
    pub fn solve_a(&self, x: &Joints) -> Joints {
        self.a_factor.solve(x)
    }

    /// A⁻¹ M for a 6-column matrix M.
    pub fn solve_a_matrix(&self, m: &Jacobian) -> Jacobian {
        self.a_factor.solve(m)
    }

    /// G(q) alone (one more RNEA pass; only the modes without dynamic decoupling need it).
    pub fn gravity(&self) -> Joints {
        gravity_torque(&self.kin)
    }

    /// The wrist centre's twist ẋ = J q̇ = [v; ω].
    pub fn twist(&self) -> Vector6<f64> {
        self.j * self.dq
    }
}
