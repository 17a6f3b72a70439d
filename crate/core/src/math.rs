//! Type aliases that make signatures read like the maths, and the rigid transform used by the model.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// Six joint quantities: angles \[rad\], rates [rad/s], accelerations [rad/s²] or torques [N·m].
pub type Joints = Vector6<f64>;
/// A 6×6 geometric Jacobian, rows [v; ω] in the base frame, columns the joints.
pub type Jacobian = Matrix6<f64>;
/// A 6×6 joint-space mass matrix A(q) [kg·m²].
pub type MassMatrix = Matrix6<f64>;
/// A 3-vector; its name says its frame (`p_wrist_in_base`).
pub type Vec3 = Vector3<f64>;
/// A 3×3 rotation or inertia matrix; its name says its frames (`base_from_link`).
pub type Mat3 = Matrix3<f64>;

/// A rigid transform `to_from_from`: a point p in the "from" frame maps to `rotation * p + translation`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Rotation: the "from" frame's axes as columns, in the "to" frame.
    pub rotation: Mat3,
    /// The "from" frame's origin in the "to" frame \[m\].
    pub translation: Vec3,
}

impl Transform {
    /// The identity transform.
    pub fn identity() -> Self {
        Self { rotation: Mat3::identity(), translation: Vec3::zeros() }
    }

    /// `self ∘ other`: `a_from_c = a_from_b.then(b_from_c)`.
    pub fn then(&self, other: &Transform) -> Transform {
        Transform {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }

    /// Maps a point of the "from" frame into the "to" frame.
    pub fn apply(&self, p: &Vec3) -> Vec3 {
        self.rotation * p + self.translation
    }

    /// Maps a point in the "to" frame back into the "from" frame (the inverse of `apply`).
    pub fn inverse_apply(&self, p: &Vec3) -> Vec3 {
        self.rotation.transpose() * (p - self.translation)
    }

    /// The column `i` of the rotation: the "from" frame's axis i in the "to" frame.
    pub fn axis(&self, i: usize) -> Vec3 {
        self.rotation.column(i).into_owned()
    }
}

/// sin x and cos x together, with one range reduction: `f64::sin_cos` calls the sine and the cosine
/// apart, each reducing x again, and in wasm both are software. The `libm` crate's `sincos` (the port of
/// musl's, whose kernels and reduction by π/2 are fdlibm's, within 1 ulp) does the reduction once, and
/// gives the same bits natively and in wasm.
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}
