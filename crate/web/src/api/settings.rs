//! `Settings` at the JS boundary: a partial settings object read through the settings table
//! (`settings::FIELDS`), the full object written through `ToJs`, both with the names `spec/js-api.md`
//! gives.
//!
//! Reading goes field by field through the table rather than through serde so that an error names the
//! field, the index and the allowed range in the lab's words. Writing names each field by hand, in the
//! struct's order (the order serde wrote them in before); tests/api/settings-table.test.mjs round-trips
//! every name written here through the table, which keeps the two lists the same.

use super::convert::{
    ToJs, describe, get, is_plain_object, keys, object, read_array, read_number, short_string, to_js,
};
use js_sys::Object;
use nalgebra::Vector6;
use puma_core::error::{Cut, InputError};
use puma_core::settings::{Access, FIELDS, Field, Settings, SingularityBound, field};
use wasm_bindgen::{JsCast, JsValue};

/// The full settings object (`settings()`).
pub fn write(settings: &Settings) -> Object {
    to_js(settings).unchecked_into()
}

impl ToJs for Settings {
    /// In the order of the struct's fields, each named (a field added to `Settings` fails to compile here
    /// until it is written).
    fn to_js(&self) -> JsValue {
        let Settings {
            servo_rate,
            kp_joint,
            kv_joint,
            kp_op,
            kv_op,
            dq_max,
            v_max,
            w_max,
            torque_limit,
            torque_limits,
            singularity_handling,
            singularity_blend,
            singularity_blend_band,
            singularity_bound: SingularityBound { head, elbow, wrist },
            rotor_inertia,
            push_stiffness,
        } = self;
        object(&[
            ("servoRate", servo_rate.to_js()),
            ("kpJoint", kp_joint.to_js()),
            ("kvJoint", kv_joint.to_js()),
            ("kpOp", kp_op.to_js()),
            ("kvOp", kv_op.to_js()),
            ("dqMax", dq_max.to_js()),
            ("vMax", v_max.to_js()),
            ("wMax", w_max.to_js()),
            ("torqueLimit", torque_limit.to_js()),
            ("torqueLimits", torque_limits.to_js()),
            ("singularityHandling", singularity_handling.to_js()),
            ("singularityBlend", singularity_blend.to_js()),
            ("singularityBlendBand", singularity_blend_band.to_js()),
            (
                "singularityBound",
                object(&[("head", head.to_js()), ("elbow", elbow.to_js()), ("wrist", wrist.to_js())]),
            ),
            ("rotorInertia", rotor_inertia.to_js()),
            ("pushStiffness", push_stiffness.to_js()),
        ])
    }
}

/// Reads `value` into `field` of `settings`: a switch takes a boolean, a number a finite number, a
/// six-vector a number (for all six) or an array of six numbers.
fn read_field(field: &Field, settings: &mut Settings, value: &JsValue) -> Result<(), InputError> {
    let arg = field.name;
    match field.access {
        Access::Flag(_, set) => {
            *set(settings) = value.as_bool().ok_or_else(|| InputError::Invalid {
                arg,
                reason: format!("must be true or false, got {}", describe(value)),
            })?;
        }
        Access::Number(_, set) => *set(settings) = read_number(arg, None, value)?,
        Access::Six(_, set) => {
            *set(settings) = if value.as_f64().is_some() {
                Vector6::repeat(read_number(arg, None, value)?)
            } else {
                Vector6::from(read_array::<6>(arg, value)?)
            };
        }
    }
    Ok(())
}

/// The table's fields nested under `name` (`singularityBound` → head, elbow, wrist), each with its name
/// inside the group.
fn group(name: &str) -> Vec<(&'static str, &'static Field)> {
    FIELDS.iter().filter_map(|f| Some((f.name.strip_prefix(name)?.strip_prefix('.')?, f))).collect()
}

/// Applies a partial settings object to a copy of `base` and checks the whole result: types here, ranges
/// by `Settings::validate`. Each key is a table name, or a group's name with an object of its fields.
pub fn read_partial(base: &Settings, partial: &JsValue) -> Result<Settings, InputError> {
    let mut settings = *base;
    if partial.is_undefined() {
        return Ok(settings);
    }
    if !is_plain_object("settings", partial)? {
        return Err(InputError::Invalid {
            arg: "settings",
            reason: format!("must be a plain object, got {}", describe(partial)),
        });
    }
    for key in keys("settings", partial)?.iter() {
        let name = short_string(&key).unwrap_or_default();
        if let Some(f) = field(&name) {
            read_field(f, &mut settings, &get(f.name, partial, &key)?)?;
            continue;
        }
        let parts = group(&name);
        let Some((_, first)) = parts.first() else {
            // `settings()`'s own names, in its order.
            let names = Object::keys(&write(&Settings::default()));
            let allowed = names.iter().filter_map(|k| k.as_string()).collect::<Vec<_>>().join(", ");
            return Err(InputError::UnknownName { arg: "setting", name, allowed });
        };
        let arg = &first.name[..name.len()];
        let allowed = parts.iter().map(|(part, _)| *part).collect::<Vec<_>>().join(", ");
        let value = get(arg, partial, &key)?;
        if !is_plain_object(arg, &value)? {
            return Err(InputError::Invalid {
                arg,
                reason: format!("must be an object {{ {allowed} }}, got {}", describe(&value)),
            });
        }
        for key in keys(arg, &value)?.iter() {
            let part = short_string(&key).unwrap_or_default();
            let Some((_, f)) = parts.iter().find(|(p, _)| *p == part) else {
                return Err(InputError::Invalid {
                    arg,
                    reason: format!("field '{}' is unknown; allowed: {allowed}", Cut(&part)),
                });
            };
            read_field(f, &mut settings, &get(f.name, &value, &key)?)?;
        }
    }
    settings.validate()?;
    Ok(settings)
}
