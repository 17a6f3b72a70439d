//! The gains and limits each control law reads: small structs taken from the settings once per tick, so
//! that a law's signature says what it depends on.

use crate::math::Joints;
use crate::settings::Settings;
use nalgebra::Vector6;

/// Joint-space gains and the joint velocity limit of the gotos and the escape torque.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointGains {
    /// Proportional gains [1/s²].
    pub kp: Joints,
    /// Derivative gains [1/s].
    pub kv: Joints,
    /// Joint velocity limits [rad/s].
    pub dq_max: Joints,
}

/// Operational-space gains (x, y, z, then rx, ry, rz) and the velocity limits of the gotos.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpGains {
    /// Proportional gains [1/s²].
    pub kp: Vector6<f64>,
    /// Derivative gains [1/s].
    pub kv: Vector6<f64>,
    /// Linear velocity limit [m/s].
    pub v_max: f64,
    /// Angular velocity limit [rad/s].
    pub w_max: f64,
}

/// Whether and how OpDynamics treats singularities (`singularityHandling`, `singularityBlend`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Handling {
    /// Off: the plain law everywhere.
    pub enabled: bool,
    /// On: blend the laws across each lock's band; off: switch at the flags, as the handout does.
    pub blend: bool,
}

/// Everything the controllers read from the settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    pub joint: JointGains,
    pub op: OpGains,
    pub handling: Handling,
    /// The servo period the gains act at \[s\] (the undecoupled modes scale their gains by it to stay
    /// stable, `stability.rs`).
    pub dt: f64,
}

impl From<&Settings> for Gains {
    fn from(settings: &Settings) -> Self {
        Self {
            joint: JointGains { kp: settings.kp_joint, kv: settings.kv_joint, dq_max: settings.dq_max },
            op: OpGains {
                kp: settings.kp_op,
                kv: settings.kv_op,
                v_max: settings.v_max,
                w_max: settings.w_max,
            },
            handling: Handling { enabled: settings.singularity_handling, blend: settings.singularity_blend },
            dt: settings.dt(),
        }
    }
}
