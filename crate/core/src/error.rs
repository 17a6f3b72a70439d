//! Invalid input from a user or from JavaScript: an error value carrying the offending numbers, and the
//! checks that produce it.
//!
//! Turned into a JavaScript `Error` exactly once, at the `api` boundary, which prefixes the function name.

use crate::math::{Joints, Vec3};
use crate::model::puma560::{Q_MAX, Q_MIN};
use core::fmt;
use nalgebra::{Quaternion, UnitQuaternion};

/// What was wrong with one argument; the `Display` form names the argument and what was allowed.
#[derive(Clone, Debug, PartialEq)]
pub enum InputError {
    /// Not an array (or typed array) at all; `found` is a description like "a string".
    NotAnArray { arg: &'static str, found: String },
    /// An array of the wrong length.
    WrongLength { arg: &'static str, got: usize, expected: usize },
    /// An element (or the whole value, `index: None`) that is not a number; `found` describes it.
    NotANumber { arg: &'static str, index: Option<usize>, found: String },
    /// A number that is NaN or ±Infinity.
    NotFinite { arg: &'static str, index: Option<usize>, value: f64 },
    /// A finite number outside its allowed range [min, max].
    OutOfRange { arg: &'static str, index: Option<usize>, value: f64, min: f64, max: f64 },
    /// A name that is not one of the allowed names (a mode, a setting, a preset).
    UnknownName { arg: &'static str, name: String, allowed: String },
    /// Anything else, described in words.
    Invalid { arg: &'static str, reason: String },
}

/// Formats a number the way JavaScript prints it (NaN, Infinity, -Infinity).
#[derive(Clone, Copy, Debug)]
pub struct JsNumber(pub f64);

impl fmt::Display for JsNumber {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x.is_nan() {
            f.write_str("NaN")
        } else if x.is_infinite() {
            f.write_str(if x > 0.0 { "Infinity" } else { "-Infinity" })
        } else {
            write!(f, "{x}")
        }
    }
}

struct Place(&'static str, Option<usize>);

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.1 {
            Some(i) => write!(f, "{}[{i}]", self.0),
            None => f.write_str(self.0),
        }
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotAnArray { arg, found } => write!(f, "{arg} must be an array of numbers, got {found}"),
            Self::WrongLength { arg, got, expected } => {
                write!(f, "{arg} has length {got}, expected {expected}")
            }
            Self::NotANumber { arg, index, found } => {
                write!(f, "{} is {found}, not a finite number", Place(arg, *index))
            }
            Self::NotFinite { arg, index, value } => {
                write!(f, "{} = {} is not a finite number", Place(arg, *index), JsNumber(*value))
            }
            Self::OutOfRange { arg, index, value, min, max } => write!(
                f,
                "{} = {} is out of range [{}, {}]",
                Place(arg, *index),
                JsNumber(*value),
                JsNumber(*min),
                JsNumber(*max)
            ),
            Self::UnknownName { arg, name, allowed } => {
                write!(f, "{arg} '{name}' is unknown; allowed: {allowed}")
            }
            Self::Invalid { arg, reason } => write!(f, "{arg} {reason}"),
        }
    }
}

impl std::error::Error for InputError {}

/// Checks that `value` is finite and within [min, max].
pub fn check_range(
    arg: &'static str,
    index: Option<usize>,
    value: f64,
    min: f64,
    max: f64,
) -> Result<f64, InputError> {
    if !value.is_finite() {
        Err(InputError::NotFinite { arg, index, value })
    } else if value < min || value > max {
        Err(InputError::OutOfRange { arg, index, value, min, max })
    } else {
        Ok(value)
    }
}

/// Goal positions are accepted within this box around the base \[m\] (goals beyond reach are allowed).
pub const GOAL_POSITION_RANGE: f64 = 3.0;
/// Joint goals are accepted within ±2π (goals beyond the joint limits are allowed; the stops hold).
pub const JOINT_GOAL_RANGE: f64 = core::f64::consts::TAU;
/// Checks a goal position against the accepted box (`arg` names it in the error).
pub fn check_goal_position(arg: &'static str, p: &Vec3) -> Result<(), InputError> {
    for i in 0..3 {
        check_range(arg, Some(i), p[i], -GOAL_POSITION_RANGE, GOAL_POSITION_RANGE)?;
    }
    Ok(())
}

/// Checks a joint goal against ±`JOINT_GOAL_RANGE` (`arg` names it in the error).
pub fn check_joint_goal(arg: &'static str, q: &Joints) -> Result<(), InputError> {
    for i in 0..6 {
        check_range(arg, Some(i), q[i], -JOINT_GOAL_RANGE, JOINT_GOAL_RANGE)?;
    }
    Ok(())
}

/// The rotation of the quaternion `[w, x, y, z]`, normalised; an error for a zero or non-finite one.
pub fn unit_quaternion([w, x, y, z]: [f64; 4]) -> Result<UnitQuaternion<f64>, InputError> {
    let q = Quaternion::new(w, x, y, z);
    let norm = q.norm();
    if !norm.is_finite() || norm < 1e-9 {
        return Err(InputError::Invalid {
            arg: "orientation",
            reason: format!("[{w}, {x}, {y}, {z}] has norm {norm}: a rotation needs a non-zero quaternion"),
        });
    }
    Ok(UnitQuaternion::from_quaternion(q))
}

/// Checks that a joint vector lies within the limits (for `reset`).
pub fn check_within_limits(arg: &'static str, q: &Joints) -> Result<(), InputError> {
    for i in 0..6 {
        check_range(arg, Some(i), q[i], Q_MIN[i], Q_MAX[i])?;
    }
    Ok(())
}
