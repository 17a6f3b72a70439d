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
    /// kp/kv where kv > 0, else 0 [1/s]: the velocity-saturated goto's rate per unit error, divided once
    /// here instead of in every law that reads it (`JointGains::new` keeps it in step with kp and kv).
    rate: Joints,
}

impl JointGains {
    /// The gains `kp`, `kv` and limits `dq_max`.
    pub fn new(kp: Joints, kv: Joints, dq_max: Joints) -> Self {
        Self { kp, kv, dq_max, rate: rates(&kp, &kv) }
    }

    /// kp/kv of joint `i` where kv > 0, else 0 [1/s].
    pub fn rate(&self, i: usize) -> f64 {
        self.rate[i]
    }
}

/// kp/kv entry by entry where kv > 0, else 0.
fn rates(kp: &Vector6<f64>, kv: &Vector6<f64>) -> Vector6<f64> {
    Vector6::from(core::array::from_fn(|i| if kv[i] > 0.0 { kp[i] / kv[i] } else { 0.0 }))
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
    /// kp/kv where kv > 0, else 0 [1/s] (as `JointGains`'s, kept by `OpGains::new`).
    rate: Vector6<f64>,
}

impl OpGains {
    /// The gains `kp`, `kv` and the limits `v_max`, `w_max`.
    pub fn new(kp: Vector6<f64>, kv: Vector6<f64>, v_max: f64, w_max: f64) -> Self {
        Self { kp, kv, v_max, w_max, rate: rates(&kp, &kv) }
    }

    /// kp/kv of direction `i` where kv > 0, else 0 [1/s].
    pub fn rate(&self, i: usize) -> f64 {
        self.rate[i]
    }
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
            joint: JointGains::new(settings.kp_joint, settings.kv_joint, settings.dq_max),
            op: OpGains::new(settings.kp_op, settings.kv_op, settings.v_max, settings.w_max),
            handling: Handling { enabled: settings.singularity_handling, blend: settings.singularity_blend },
            dt: settings.dt(),
        }
    }
}
