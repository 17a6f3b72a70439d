//! The lab's settings (`spec/js-api.md`'s `Settings`), their defaults and their allowed ranges.
//!
//! Every default is documented in the README. A change is validated as a whole before it is applied.
//!
//! `FIELDS` is the one list of settings: validation, the JS API's reading of a partial `Settings`, the
//! shareable link and the panel all go through it; serde writes `Settings` with the same names (the
//! `settings_table` test pins that they agree).

use crate::error::{InputError, check_range};
use crate::math::Joints;
use crate::model::puma560::TORQUE_LIMITS;
use nalgebra::Vector6;
use serde::{Deserialize, Serialize};

/// Thresholds on the three singularity functions below which the controller considers itself in a lock.
///
/// Units are those of the functions: head and elbow in m (a2c2 + a3c23 + d4s23 is the wrist centre's
/// distance from the z1 axis in the arm's plane; d4c3 − a3s3 is the forearm's length times the sine of
/// the elbow's bend from straight), wrist unitless (s5). A flag turns on when |function| < bound and off
/// again only when |function| > (1 + HYSTERESIS) · bound, so it does not chatter at the boundary.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SingularityBound {
    /// Head-lock bound \[m\].
    pub head: f64,
    /// Elbow-lock bound \[m\].
    pub elbow: f64,
    /// Wrist-lock bound on |s5| \[1\].
    pub wrist: f64,
}

/// The relative width of the hysteresis band above each singularity bound.
pub const HYSTERESIS: f64 = 0.25;

/// The default of `singularityBlendBand`: how far above each bound the blend band reaches, relative to
/// the bound. A lock's law weight goes from 0 at (1 + band) · bound to 1 at the bound, and is 1 inside.
pub const BLEND_BAND: f64 = 0.5;

impl Default for SingularityBound {
    /// Head 0.08 m off the base axis, elbow 0.12 m (about 16° from straight), wrist |s5| 0.15 (about 8.6°):
    /// well before the analytic singularities, as the handout asks.
    fn default() -> Self {
        Self { head: 0.08, elbow: 0.12, wrist: 0.15 }
    }
}

/// Everything the user can set, with the lab's defaults. Serialized with the JS API's names
/// (`servoRate`, `singularityBound.head`, ...), which are `FIELDS`' names.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Settings {
    /// Servo (controller and integration) rate \[Hz\].
    pub servo_rate: f64,
    /// Joint-space proportional gains [1/s²].
    pub kp_joint: Joints,
    /// Joint-space derivative gains [1/s].
    pub kv_joint: Joints,
    /// Operational-space proportional gains, position (x, y, z) then orientation [1/s²].
    pub kp_op: Vector6<f64>,
    /// Operational-space derivative gains, position then orientation [1/s].
    pub kv_op: Vector6<f64>,
    /// Joint velocity limits of the joint goto modes [rad/s].
    pub dq_max: Joints,
    /// Linear velocity limit of the operational-space goto modes [m/s].
    pub v_max: f64,
    /// Angular velocity limit of the operational-space goto modes [rad/s].
    pub w_max: f64,
    /// The lab's "torque limit" switch: clamp the applied torque to `torque_limits`.
    pub torque_limit: bool,
    /// Joint torque limits [N·m].
    pub torque_limits: Joints,
    /// Whether OpDynamics handles singularities (true) or is the plain law (false).
    pub singularity_handling: bool,
    /// Blend the singular and non-singular laws across a band above each bound (true, the lab's
    /// improvement: no torque jump at a flag switch) or switch on the flags as the handout does (false).
    pub singularity_blend: bool,
    /// How far above each bound the blend band reaches, relative to the bound \[1\]: a lock's law weight
    /// rises from 0 at (1 + band) · bound to 1 at the bound.
    pub singularity_blend_band: f64,
    /// When the controller considers itself in each lock.
    pub singularity_bound: SingularityBound,
    /// Include the reflected rotor inertia G²·Jm in the simulated and the controller's A.
    pub rotor_inertia: bool,
    /// The stiffness of the spring that pushes the arm when a link is grabbed with the mouse [N/m].
    pub push_stiffness: f64,
}

impl Default for Settings {
    /// The course's critically damped gains (kp = 400, kv = 40) and velocity limits under which an ordinary
    /// goto stays within the torque limits with the switch off (the handout's basic test).
    fn default() -> Self {
        Self {
            servo_rate: 1000.0,
            kp_joint: Joints::repeat(400.0),
            kv_joint: Joints::repeat(40.0),
            kp_op: Vector6::repeat(400.0),
            kv_op: Vector6::repeat(40.0),
            dq_max: Joints::repeat(0.4),
            v_max: 0.2,
            w_max: 0.8,
            torque_limit: false,
            torque_limits: Joints::from(TORQUE_LIMITS),
            singularity_handling: true,
            singularity_blend: true,
            singularity_blend_band: BLEND_BAND,
            singularity_bound: SingularityBound::default(),
            rotor_inertia: true,
            push_stiffness: 1000.0,
        }
    }
}

/// Allowed ranges, named once so that validation and error messages agree.
pub mod range {
    /// Servo rate \[Hz\].
    pub const SERVO_RATE: (f64, f64) = (250.0, 10_000.0);
    /// Proportional gains [1/s²] (√kp · dt stays below 0.4 at the slowest servo rate).
    pub const KP: (f64, f64) = (0.0, 10_000.0);
    /// Derivative gains [1/s] (kv · dt stays below 0.8 at the slowest servo rate).
    pub const KV: (f64, f64) = (0.0, 200.0);
    /// Joint velocity limits [rad/s].
    pub const DQ_MAX: (f64, f64) = (0.001, 10.0);
    /// Linear velocity limit [m/s].
    pub const V_MAX: (f64, f64) = (0.001, 5.0);
    /// Angular velocity limit [rad/s].
    pub const W_MAX: (f64, f64) = (0.001, 20.0);
    /// Torque limits [N·m].
    pub const TORQUE_LIMITS: (f64, f64) = (0.01, 10_000.0);
    /// Head and elbow bounds \[m\].
    pub const LINEAR_BOUND: (f64, f64) = (0.001, 0.3);
    /// Wrist bound on |s5|.
    pub const WRIST_BOUND: (f64, f64) = (0.001, 0.9);
    /// Push-spring stiffness [N/m] (at 5000 N/m a 0.2 m pull is 1 kN, about what the arm's motors can
    /// resist).
    pub const PUSH_STIFFNESS: (f64, f64) = (0.0, 5000.0);
    /// The blend band above each singularity bound, relative to the bound.
    pub const BLEND_BAND: (f64, f64) = (0.05, 2.0);
}

impl Settings {
    /// The servo period \[s\].
    pub fn dt(&self) -> f64 {
        1.0 / self.servo_rate
    }

    /// Checks every field of `FIELDS` against its range, in the table's order; the first violation is
    /// the error.
    pub fn validate(&self) -> Result<(), InputError> {
        for f in &FIELDS {
            let (min, max) = f.range;
            match f.access {
                Access::Number(get, _) => {
                    check_range(f.name, None, get(self), min, max)?;
                }
                Access::Six(get, _) => {
                    for (i, &x) in get(self).iter().enumerate() {
                        check_range(f.name, Some(i), x, min, max)?;
                    }
                }
                Access::Flag(..) => {}
            }
        }
        Ok(())
    }
}

/// How a `Field` reads and writes its part of `Settings`.
#[derive(Clone, Copy, Debug)]
pub enum Access {
    /// One number.
    Number(fn(&Settings) -> f64, fn(&mut Settings) -> &mut f64),
    /// Six numbers, one per joint (or per operational-space axis: x, y, z, then rotation about x, y, z).
    Six(fn(&Settings) -> &Vector6<f64>, fn(&mut Settings) -> &mut Vector6<f64>),
    /// A switch.
    Flag(fn(&Settings) -> bool, fn(&mut Settings) -> &mut bool),
}

/// One setting as the panel and shared links name it: the JS API's name (nested fields joined by a dot),
/// a label, the unit and the allowed range (unused for flags).
#[derive(Clone, Copy)]
pub struct Field {
    pub name: &'static str,
    pub label: &'static str,
    pub unit: &'static str,
    pub range: (f64, f64),
    pub access: Access,
}

impl Field {
    /// Sets this number, or entry `index` of this six-vector (all six for `None`), to `x` in `settings`;
    /// false (and nothing set) for a switch. Ranges are checked by `Settings::validate`.
    pub fn set_number(&self, settings: &mut Settings, index: Option<usize>, x: f64) -> bool {
        match (self.access, index) {
            (Access::Number(_, set), _) => *set(settings) = x,
            (Access::Six(_, set), Some(i)) => set(settings)[i] = x,
            (Access::Six(_, set), None) => set(settings).fill(x),
            (Access::Flag(..), _) => return false,
        }
        true
    }
}

impl core::fmt::Debug for Field {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name)
    }
}

const fn number(
    name: &'static str,
    label: &'static str,
    unit: &'static str,
    range: (f64, f64),
    get: fn(&Settings) -> f64,
    set: fn(&mut Settings) -> &mut f64,
) -> Field {
    Field { name, label, unit, range, access: Access::Number(get, set) }
}

const fn six(
    name: &'static str,
    label: &'static str,
    unit: &'static str,
    range: (f64, f64),
    get: fn(&Settings) -> &Vector6<f64>,
    set: fn(&mut Settings) -> &mut Vector6<f64>,
) -> Field {
    Field { name, label, unit, range, access: Access::Six(get, set) }
}

const fn flag(
    name: &'static str,
    label: &'static str,
    get: fn(&Settings) -> bool,
    set: fn(&mut Settings) -> &mut bool,
) -> Field {
    Field { name, label, unit: "", range: (0.0, 1.0), access: Access::Flag(get, set) }
}

/// Every setting, in the panel's order.
pub const FIELDS: [Field; 18] = [
    flag("torqueLimit", "Torque limit", |s| s.torque_limit, |s| &mut s.torque_limit),
    flag(
        "singularityHandling",
        "Singularity handling",
        |s| s.singularity_handling,
        |s| &mut s.singularity_handling,
    ),
    flag("singularityBlend", "Blend at lock switches", |s| s.singularity_blend, |s| &mut s.singularity_blend),
    flag("rotorInertia", "Rotor inertia", |s| s.rotor_inertia, |s| &mut s.rotor_inertia),
    number("servoRate", "Servo rate", "Hz", range::SERVO_RATE, |s| s.servo_rate, |s| &mut s.servo_rate),
    six(
        "kpJoint",
        "kp joint",
        "1/s² (N·m/rad in njhold, njgoto)",
        range::KP,
        |s| &s.kp_joint,
        |s| &mut s.kp_joint,
    ),
    six(
        "kvJoint",
        "kv joint",
        "1/s (N·m·s/rad in njhold, njgoto)",
        range::KV,
        |s| &s.kv_joint,
        |s| &mut s.kv_joint,
    ),
    six("kpOp", "kp op", "1/s² (N/m in nhold, ngoto)", range::KP, |s| &s.kp_op, |s| &mut s.kp_op),
    six("kvOp", "kv op", "1/s (N·s/m in nhold, ngoto)", range::KV, |s| &s.kv_op, |s| &mut s.kv_op),
    six("dqMax", "dq max", "rad/s", range::DQ_MAX, |s| &s.dq_max, |s| &mut s.dq_max),
    number("vMax", "v max", "m/s", range::V_MAX, |s| s.v_max, |s| &mut s.v_max),
    number("wMax", "ω max", "rad/s", range::W_MAX, |s| s.w_max, |s| &mut s.w_max),
    six(
        "torqueLimits",
        "τ limits",
        "N·m",
        range::TORQUE_LIMITS,
        |s| &s.torque_limits,
        |s| &mut s.torque_limits,
    ),
    number(
        "singularityBound.head",
        "head bound",
        "m",
        range::LINEAR_BOUND,
        |s| s.singularity_bound.head,
        |s| &mut s.singularity_bound.head,
    ),
    number(
        "singularityBound.elbow",
        "elbow bound",
        "m",
        range::LINEAR_BOUND,
        |s| s.singularity_bound.elbow,
        |s| &mut s.singularity_bound.elbow,
    ),
    number(
        "singularityBound.wrist",
        "wrist bound",
        "|s5|",
        range::WRIST_BOUND,
        |s| s.singularity_bound.wrist,
        |s| &mut s.singularity_bound.wrist,
    ),
    number(
        "singularityBlendBand",
        "blend band",
        "× bound",
        range::BLEND_BAND,
        |s| s.singularity_blend_band,
        |s| &mut s.singularity_blend_band,
    ),
    number(
        "pushStiffness",
        "push spring",
        "N/m",
        range::PUSH_STIFFNESS,
        |s| s.push_stiffness,
        |s| &mut s.push_stiffness,
    ),
];

/// The field called `name`, if any.
pub fn field(name: &str) -> Option<&'static Field> {
    FIELDS.iter().find(|f| f.name == name)
}
