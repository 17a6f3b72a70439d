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

/// sin x and cos x together, with one range reduction (`f64::sin_cos` calls the sine and the cosine
/// apart, each reducing x again: in wasm both are software). Within 1 ulp: fdlibm's kernels and its
/// Cody–Waite reduction by π/2 (Ng 1992, as musl and Rust's libm), for |x| up to 2²⁰·π/2; beyond that, or
/// for a non-finite x, `f64::sin_cos`.
pub fn sin_cos(x: f64) -> (f64, f64) {
    use core::f64::consts::FRAC_PI_4;
    let magnitude = x.abs();
    if magnitude <= FRAC_PI_4 {
        if magnitude < 7.450580596923828e-9 {
            // |x| < 2⁻²⁷: sin x = x and cos x = 1 to working precision.
            return (x, 1.0);
        }
        return (kernel_sin(x, 0.0, false), kernel_cos(x, 0.0));
    }
    if magnitude >= 1_647_099.329_165_285_5 || magnitude.is_nan() {
        // |x| ≥ 2²⁰·π/2 or NaN: the full reduction.
        return x.sin_cos();
    }
    let (n, y0, y1) = reduce_by_half_pi(x);
    let (s, c) = (kernel_sin(y0, y1, true), kernel_cos(y0, y1));
    match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// x = n·π/2 + (y0 + y1) with |y0 + y1| ≤ π/4 (about), y0 + y1 to 118 bits: fdlibm's `__rem_pio2`,
/// medium case (Cody–Waite with π/2 split in three parts, a second and third round where cancellation
/// needs them).
fn reduce_by_half_pi(x: f64) -> (i32, f64, f64) {
    const TO_INT: f64 = 1.5 / f64::EPSILON;
    const PIO2_1: f64 = 1.5707963267341256;
    const PIO2_1T: f64 = 6.077100506506192e-11;
    const PIO2_2: f64 = 6.077100506303966e-11;
    const PIO2_2T: f64 = 2.0222662487959506e-21;
    const PIO2_3: f64 = 2.0222662487111665e-21;
    const PIO2_3T: f64 = 8.4784276603689e-32;
    use core::f64::consts::FRAC_PI_4;
    let exponent = |v: f64| ((v.to_bits() >> 52) & 0x7ff) as i32;
    let mut f = x * core::f64::consts::FRAC_2_PI + TO_INT - TO_INT;
    let mut r = x - f * PIO2_1;
    let mut w = f * PIO2_1T;
    // Matters with directed rounding only, kept as fdlibm has it.
    if r - w < -FRAC_PI_4 {
        f -= 1.0;
        r = x - f * PIO2_1;
        w = f * PIO2_1T;
    } else if r - w > FRAC_PI_4 {
        f += 1.0;
        r = x - f * PIO2_1;
        w = f * PIO2_1T;
    }
    let mut y0 = r - w;
    let ex = exponent(x);
    if ex - exponent(y0) > 16 {
        // Second round, good to 118 bits.
        let t = r;
        w = f * PIO2_2;
        r = t - w;
        w = f * PIO2_2T - ((t - r) - w);
        y0 = r - w;
        if ex - exponent(y0) > 49 {
            // Third round, good to 151 bits.
            let t = r;
            w = f * PIO2_3;
            r = t - w;
            w = f * PIO2_3T - ((t - r) - w);
            y0 = r - w;
        }
    }
    let y1 = (r - y0) - w;
    (f as i32, y0, y1)
}

/// sin(x + y) for |x + y| ≤ π/4, y the tail of x (fdlibm's `__kernel_sin`; `tail` says whether y is used).
fn kernel_sin(x: f64, y: f64, tail: bool) -> f64 {
    const S1: f64 = -0.16666666666666632;
    const S2: f64 = 0.00833333333332249;
    const S3: f64 = -0.0001984126982985795;
    const S4: f64 = 2.7557313707070068e-06;
    const S5: f64 = -2.5050760253406863e-08;
    const S6: f64 = 1.58969099521155e-10;
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    if tail { x - ((z * (0.5 * y - v * r) - y) - v * S1) } else { x + v * (S1 + z * r) }
}

/// cos(x + y) for |x + y| ≤ π/4, y the tail of x (fdlibm's `__kernel_cos`).
fn kernel_cos(x: f64, y: f64) -> f64 {
    const C1: f64 = 0.0416666666666666;
    const C2: f64 = -0.001388888888887411;
    const C3: f64 = 2.480158728947673e-05;
    const C4: f64 = -2.7557314351390663e-07;
    const C5: f64 = 2.087572321298175e-09;
    const C6: f64 = -1.1359647557788195e-11;
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}
