//! The PUMA 560's constant parameters, exactly as `shared/spec/puma560-model.md` gives them.
//!
//! Frames are the modified-DH layout of Armstrong, Khatib & Burdick (1986), "The explicit dynamic model and
//! inertial parameters of the PUMA 560 arm" (AKB), with all joint offsets zero, so that the handout's
//! singularity conditions hold exactly: T(i−1,i) = Rx(α_{i−1}) · Tx(a_{i−1}) · Rz(q_i) · Tz(d_i).

use crate::math::{Joints, Vec3};

/// Number of joints.
pub const DOF: usize = 6;

/// Link twist α_{i−1} of joint i \[rad\] (AKB 1986, modified DH; model document's kinematics table).
pub const ALPHA: [f64; DOF] = [
    0.0,
    -core::f64::consts::FRAC_PI_2,
    0.0,
    core::f64::consts::FRAC_PI_2,
    -core::f64::consts::FRAC_PI_2,
    core::f64::consts::FRAC_PI_2,
];
/// sin α_{i−1}, exact (α is 0 or ±π/2, whose floating-point sines and cosines are not exactly 0 and ±1).
pub const SIN_ALPHA: [f64; DOF] = [0.0, -1.0, 0.0, 1.0, -1.0, 1.0];
/// cos α_{i−1}, exact.
pub const COS_ALPHA: [f64; DOF] = [1.0, 0.0, 1.0, 0.0, 0.0, 0.0];
/// Link length a_{i−1} of joint i \[m\] (AKB 1986; model document's kinematics table).
pub const LINK_A: [f64; DOF] = [0.0, 0.0, A2, A3, 0.0, 0.0];
/// Link offset d_i of joint i \[m\] (AKB 1986; model document's kinematics table).
pub const LINK_D: [f64; DOF] = [0.0, D2, D3, D4, 0.0, 0.0];

/// Upper-arm length a2 \[m\] (AKB 1986).
pub const A2: f64 = 0.4318;
/// Elbow offset a3 \[m\]; note the sign (AKB 1986; model document).
pub const A3: f64 = -0.0203;
/// Shoulder offset d2 \[m\] (AKB 1986).
pub const D2: f64 = 0.2435;
/// Shoulder offset d3 \[m\] (AKB 1986); d2 + d3 = 0.1501.
pub const D3: f64 = -0.0934;
/// Forearm length d4 \[m\] (AKB 1986's value; some sources use 0.4318).
pub const D4: f64 = 0.4331;
/// Flange distance from the wrist centre along z6 \[m\] (a commonly quoted PUMA d6, not an AKB number).
pub const FLANGE_OFFSET: f64 = 0.05625;

/// The straight-elbow angle q3 = atan2(d4, a3) \[rad\] where d4 c3 − a3 s3 = 0 (model document).
pub fn elbow_straight_angle() -> f64 {
    D4.atan2(A3)
}

const fn deg(x: f64) -> f64 {
    x * core::f64::consts::PI / 180.0
}

/// Lower joint limits \[rad\] (model document: −160, −225, −45, −110, −100, −266 deg).
pub const Q_MIN: [f64; DOF] = [deg(-160.0), deg(-225.0), deg(-45.0), deg(-110.0), deg(-100.0), deg(-266.0)];
/// Upper joint limits \[rad\] (model document: 160, 45, 225, 170, 100, 266 deg).
pub const Q_MAX: [f64; DOF] = [deg(160.0), deg(45.0), deg(225.0), deg(170.0), deg(100.0), deg(266.0)];

/// Maximum joint torques [N·m] (AKB 1986's maximum-torque table, as quoted by the model document).
pub const TORQUE_LIMITS: [f64; DOF] = [97.6, 186.4, 89.4, 24.2, 20.1, 21.3];

/// Gravitational acceleration [m/s²], along −z0 (model document).
pub const GRAVITY: f64 = 9.81;

/// Link masses \[kg\] (AKB 1986; link 1's mass is folded into the fixed base).
pub const MASS: [f64; DOF] = [0.0, 17.4, 4.8, 0.82, 0.34, 0.09];
/// Centres of mass in each link's own frame \[m\] (AKB 1986).
pub const COM: [[f64; 3]; DOF] = [
    [0.0, 0.0, 0.0],
    [0.068, 0.006, -0.016],
    [0.0, -0.070, 0.014],
    [0.0, 0.0, -0.019],
    [0.0, 0.0, 0.0],
    [0.0, 0.0, 0.032],
];
/// Principal inertias (Ixx, Iyy, Izz) about each COM, in the link's frame axes [kg·m²] (AKB 1986; all
/// products of inertia zero; link 3's Izz is 0.086, one transcription's 0.066 being a typo).
pub const INERTIA: [[f64; 3]; DOF] = [
    [0.0, 0.0, 0.35],
    [0.13, 0.524, 0.539],
    [0.066, 0.0125, 0.086],
    [1.8e-3, 1.8e-3, 1.3e-3],
    [0.3e-3, 0.3e-3, 0.4e-3],
    [0.15e-3, 0.15e-3, 0.04e-3],
];
/// Motor rotor inertias Jm [kg·m²] (AKB 1986).
pub const ROTOR_JM: [f64; DOF] = [291e-6, 409e-6, 299e-6, 35e-6, 35e-6, 35e-6];
/// Gear ratios (AKB 1986; the sign is the motor's direction and does not affect G²·Jm).
pub const GEAR_RATIO: [f64; DOF] = [-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686];

/// Reflected rotor inertia G²·Jm of each joint [kg·m²], added to A's diagonal when rotors are on.
pub const ROTOR_INERTIA: [f64; DOF] = {
    let mut out = [0.0; DOF];
    let mut i = 0;
    while i < DOF {
        out[i] = GEAR_RATIO[i] * GEAR_RATIO[i] * ROTOR_JM[i];
        i += 1;
    }
    out
};

/// The lower joint limits as a vector \[rad\].
pub fn q_min() -> Joints {
    Joints::from(Q_MIN)
}

/// The upper joint limits as a vector \[rad\].
pub fn q_max() -> Joints {
    Joints::from(Q_MAX)
}

/// The torque limits as a vector [N·m].
pub fn torque_limits() -> Joints {
    Joints::from(TORQUE_LIMITS)
}

/// The COM of link `i` (0-based) in its own frame \[m\].
pub fn com_in_link(i: usize) -> Vec3 {
    Vec3::from(COM[i])
}

/// The ready pose (0, −π/2, π/2, 0, 0, 0): arm nearly vertical, in all three locks at once \[rad\].
pub fn ready_pose() -> Joints {
    Joints::new(0.0, -core::f64::consts::FRAC_PI_2, core::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0)
}
