//! The model at one state: what the controller and the integrator read during one servo tick (the
//! "data" half of Pinocchio's model/data split; the constant model is `puma560`).
//!
//! Computed once per tick and shared by detection, control and integration: the kinematics (with the
//! joints' sines and cosines), J, A and its Cholesky factor, b + G. By default A, b + G and G come from
//! the closed forms of `closed_form.rs` and A⁻¹ from the unrolled `Cholesky6`; `Dynamics::new_reference`
//! computes them with the general algorithms of `dynamics.rs` (RNEA, CRBA) and nalgebra's Cholesky, as
//! every tick did before the closed forms: the tests' reference, and the benchmark's baseline.

use super::cholesky::Cholesky6;
use super::closed_form;
#[cfg(feature = "reference")]
use super::dynamics::{coriolis_and_gravity, gravity_torque, mass_matrix, mass_matrix_with_rotors};
use super::kinematics::Kinematics;
use super::puma560::ROTOR_INERTIA;
use crate::math::{Jacobian, Joints, MassMatrix};
use nalgebra::Vector6;
#[cfg(feature = "reference")]
use nalgebra::{Cholesky, Const};

/// Which algorithms a tick's model quantities (and the singular law) come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Algorithms {
    /// The closed forms and the block-structured laws (the lab's default).
    #[default]
    ClosedForm,
    /// The general algorithms (RNEA, CRBA, nalgebra's 6×6 factorisations): the reference the closed forms
    /// are tested against and the benchmark's baseline (with the `reference` feature: the tests and the
    /// benchmarks build it, the shipped modules do not).
    #[cfg(feature = "reference")]
    Reference,
}

/// A⁻¹ as one of two factorisations of the same A.
#[derive(Clone, Copy, Debug)]
enum Factor {
    Unrolled(Cholesky6),
    #[cfg(feature = "reference")]
    Reference(Cholesky<f64, Const<6>>),
}

/// The model at one state: everything the controller and the integrator read during a tick.
#[derive(Clone, Copy, Debug)]
pub struct Dynamics {
    pub q: Joints,
    pub dq: Joints,
    pub kin: Kinematics,
    /// A(q), with the rotor inertia when it is on [kg·m²].
    pub a: MassMatrix,
    a_factor: Factor,
    /// b(q, q̇) + G(q) [N·m].
    pub b_plus_g: Joints,
    /// The wrist-centre Jacobian.
    pub j: Jacobian,
    /// The algorithms these quantities came from (the control laws follow the same choice).
    pub algorithms: Algorithms,
}

impl Dynamics {
    /// Computes the model at joint angles `q` \[rad\] and rates `dq` [rad/s] from the closed forms;
    /// `rotors` adds G²·Jm to A.
    #[inline(never)]
    pub fn new(q: &Joints, dq: &Joints, rotors: bool) -> Self {
        let identity = MassMatrix::identity();
        let mut d = Self {
            q: *q,
            dq: *dq,
            kin: Kinematics::new(q),
            a: identity,
            a_factor: Factor::Unrolled(Cholesky6::new(&identity).expect("I is positive definite")),
            b_plus_g: Joints::zeros(),
            j: Jacobian::zeros(),
            algorithms: Algorithms::ClosedForm,
        };
        d.update(q, dq, rotors);
        d
    }

    /// `Dynamics::new(q, dq, rotors)` written in place: the lab keeps the tick's model, so that its frames,
    /// A and A's factor are written where they are read instead of copied there each tick.
    #[inline(never)]
    pub fn update(&mut self, q: &Joints, dq: &Joints, rotors: bool) {
        self.q = *q;
        self.dq = *dq;
        self.kin.update(q);
        let (s, c) = (&self.kin.sin_q, &self.kin.cos_q);
        closed_form::write_mass_matrix(s, c, &mut self.a);
        if rotors {
            for (i, inertia) in ROTOR_INERTIA.iter().enumerate() {
                self.a[(i, i)] += inertia;
            }
        }
        // A is symmetric positive definite everywhere (tested over the whole joint range).
        let factored = match &mut self.a_factor {
            Factor::Unrolled(factor) => factor.refactor(&self.a),
            #[cfg(feature = "reference")]
            Factor::Reference(_) => {
                Cholesky6::new(&self.a).map(|factor| self.a_factor = Factor::Unrolled(factor)).is_some()
            }
        };
        assert!(factored, "A(q) is positive definite");
        self.b_plus_g = closed_form::coriolis_and_gravity(s, c, dq);
        self.j = self.kin.jacobian();
        self.algorithms = Algorithms::ClosedForm;
    }

    /// The same quantities from the general algorithms (CRBA, RNEA, nalgebra's Cholesky): the reference.
    #[cfg(feature = "reference")]
    pub fn new_reference(q: &Joints, dq: &Joints, rotors: bool) -> Self {
        let kin = Kinematics::new(q);
        let a = if rotors { mass_matrix_with_rotors(&kin) } else { mass_matrix(&kin) };
        let a_factor = Factor::Reference(a.cholesky().expect("A(q) is positive definite"));
        let b_plus_g = coriolis_and_gravity(&kin, dq);
        Self {
            q: *q,
            dq: *dq,
            kin,
            a,
            a_factor,
            b_plus_g,
            j: kin.jacobian(),
            algorithms: Algorithms::Reference,
        }
    }

    /// The model by the chosen `algorithms`.
    pub fn with(algorithms: Algorithms, q: &Joints, dq: &Joints, rotors: bool) -> Self {
        match algorithms {
            Algorithms::ClosedForm => Self::new(q, dq, rotors),
            #[cfg(feature = "reference")]
            Algorithms::Reference => Self::new_reference(q, dq, rotors),
        }
    }

    /// A⁻¹ x, by the Cholesky factor.
    pub fn solve_a(&self, x: &Joints) -> Joints {
        match &self.a_factor {
            Factor::Unrolled(factor) => factor.solve(x),
            #[cfg(feature = "reference")]
            Factor::Reference(factor) => factor.solve(x),
        }
    }

    /// A⁻¹ M for a 6-column matrix M.
    pub fn solve_a_matrix(&self, m: &Jacobian) -> Jacobian {
        match &self.a_factor {
            Factor::Unrolled(factor) => factor.solve_matrix(m),
            #[cfg(feature = "reference")]
            Factor::Reference(factor) => factor.solve(m),
        }
    }

    /// Λ⁻¹ = J A⁻¹ Jᵀ, the inverse of the wrist centre's operational inertia [1/kg, m/(kg·m²), 1/(kg·m²)]:
    /// by the factor's half solves on J's zero block, or, on the reference algorithms, as written.
    pub fn lambda_inv(&self) -> Jacobian {
        match &self.a_factor {
            Factor::Unrolled(factor) => factor.j_a_inv_j_t(&self.j),
            #[cfg(feature = "reference")]
            Factor::Reference(factor) => self.j * factor.solve(&self.j.transpose()),
        }
    }

    /// G(q) alone (only the modes without dynamic decoupling need it).
    pub fn gravity(&self) -> Joints {
        match self.algorithms {
            Algorithms::ClosedForm => closed_form::gravity_torque(&self.kin.sin_q, &self.kin.cos_q),
            #[cfg(feature = "reference")]
            Algorithms::Reference => gravity_torque(&self.kin),
        }
    }

    /// The wrist centre's twist ẋ = J q̇ = [v; ω].
    pub fn twist(&self) -> Vector6<f64> {
        self.j * self.dq
    }
}
