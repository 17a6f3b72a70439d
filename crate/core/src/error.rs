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
    /// A name that is not one of the allowed names (a mode, a setting, a preset); shown cut to
    /// `Cut::MAX` characters.
    UnknownName { arg: &'static str, name: String, allowed: String },
    /// An argument (or one of its properties or elements) whose reading threw: a getter or a Proxy trap;
    /// `thrown` describes what it threw ("Error: x"), shown cut to `Cut::MAX` characters.
    Unreadable { arg: &'static str, index: Option<usize>, thrown: String },
    /// Anything else, described in words.
    Invalid { arg: &'static str, reason: String },
}

/// Formats a number in short form with JavaScript's names for the non-finite ones: NaN, Infinity,
/// -Infinity; 0.25 or 1500 in decimal, and 1e308 or 2.5e-200 with an exponent outside [1e-6, 1e15), so
/// that no number takes more than two dozen characters.
#[derive(Clone, Copy, Debug)]
pub struct JsNumber(pub f64);

impl fmt::Display for JsNumber {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x.is_nan() {
            f.write_str("NaN")
        } else if x.is_infinite() {
            f.write_str(if x > 0.0 { "Infinity" } else { "-Infinity" })
        } else if x == 0.0 || (1e-6..1e15).contains(&x.abs()) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// Formats a name or a description cut to its first `Cut::MAX` characters (and "…" when cut), so that a
/// huge name cannot make a huge message.
#[derive(Clone, Copy, Debug)]
pub struct Cut<'a>(pub &'a str);

impl Cut<'_> {
    /// The most characters shown.
    pub const MAX: usize = 40;
}

impl fmt::Display for Cut<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0.char_indices().nth(Self::MAX) {
            Some((end, _)) => write!(f, "{}…", &self.0[..end]),
            None => f.write_str(self.0),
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
                write!(f, "{arg} '{}' is unknown; allowed: {allowed}", Cut(name))
            }
            Self::Unreadable { arg, index, thrown } => {
                write!(f, "{} could not be read: reading it threw {}", Place(arg, *index), Cut(thrown))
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
///
/// Any finite non-zero quaternion is a rotation, however large or small: one whose largest component is
/// outside [1e-100, 1e100] is divided by that component first, so that its norm neither overflows
/// (1e200² = inf) nor underflows (1e-200² = 0). Others are normalised as they are.
pub fn unit_quaternion([w, x, y, z]: [f64; 4]) -> Result<UnitQuaternion<f64>, InputError> {
    let largest = [w, x, y, z].iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    if !largest.is_finite() || largest == 0.0 || [w, x, y, z].iter().any(|c| c.is_nan()) {
        let [w, x, y, z] = [w, x, y, z].map(JsNumber);
        return Err(InputError::Invalid {
            arg: "orientation",
            reason: format!("[{w}, {x}, {y}, {z}] is not a rotation: it needs a finite, non-zero quaternion"),
        });
    }
    let q = Quaternion::new(w, x, y, z);
    let q = if (1e-100..=1e100).contains(&largest) { q } else { q / largest };
    Ok(UnitQuaternion::from_quaternion(q))
}

/// Checks that a joint vector lies within the limits (for `reset`).
pub fn check_within_limits(arg: &'static str, q: &Joints) -> Result<(), InputError> {
    for i in 0..6 {
        check_range(arg, Some(i), q[i], Q_MIN[i], Q_MAX[i])?;
    }
    Ok(())
}
