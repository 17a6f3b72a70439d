//! The JavaScript `Lab` class (`spec/js-api.md`): settings, reset, modes, goals, step and state.
//!
//! Every argument is read and checked here or in the core; a call that throws changes nothing.

use super::convert::{describe, js_error, numbers, read_array, read_number, set};
use js_sys::{Array, Object, Reflect};
use nalgebra::Vector6;
use puma_core::control::modes::Mode;
use puma_core::error::InputError;
use puma_core::lab::{Lab, MAX_STEP_TICKS};
use puma_core::math::{Joints, Vec3};
use puma_core::settings::Settings;
use wasm_bindgen::prelude::*;

/// The names `setSettings` accepts, in `settings()`'s order.
const SETTING_NAMES: [&str; 15] = [
    "servoRate",
    "kpJoint",
    "kvJoint",
    "kpOp",
    "kvOp",
    "dqMax",
    "vMax",
    "wMax",
    "torqueLimit",
    "torqueLimits",
    "singularityHandling",
    "singularityBlend",
    "singularityBound",
    "rotorInertia",
    "pushStiffness",
];

/// The own enumerable property names of a plain object.
fn keys(object: &JsValue) -> Vec<String> {
    let object: &Object = object.unchecked_ref();
    Object::keys(object).iter().filter_map(|k| k.as_string()).collect()
}

fn get(object: &JsValue, key: &str) -> JsValue {
    Reflect::get(object, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED)
}

/// A number (applied to all six) or an array of six numbers.
fn read_six(arg: &'static str, value: &JsValue) -> Result<Vector6<f64>, InputError> {
    if value.as_f64().is_some() {
        Ok(Vector6::repeat(read_number(arg, None, value)?))
    } else {
        Ok(Vector6::from(read_array::<6>(arg, value)?))
    }
}

fn read_bool(arg: &'static str, value: &JsValue) -> Result<bool, InputError> {
    value.as_bool().ok_or_else(|| InputError::Invalid {
        arg,
        reason: format!("must be true or false, got {}", describe(value)),
    })
}

fn is_plain_object(value: &JsValue) -> bool {
    value.is_object() && !Array::is_array(value) && !value.is_function()
}

/// Applies a partial settings object to a copy of `base` (checked for types here, ranges in the core).
fn apply_partial(base: &Settings, partial: &JsValue) -> Result<Settings, InputError> {
    let mut s = *base;
    if partial.is_undefined() {
        return Ok(s);
    }
    if !is_plain_object(partial) {
        return Err(InputError::Invalid {
            arg: "settings",
            reason: format!("must be an object, got {}", describe(partial)),
        });
    }
    for name in keys(partial) {
        let value = get(partial, &name);
        match name.as_str() {
            "servoRate" => s.servo_rate = read_number("servoRate", None, &value)?,
            "kpJoint" => s.kp_joint = read_six("kpJoint", &value)?,
            "kvJoint" => s.kv_joint = read_six("kvJoint", &value)?,
            "kpOp" => s.kp_op = read_six("kpOp", &value)?,
            "kvOp" => s.kv_op = read_six("kvOp", &value)?,
            "dqMax" => s.dq_max = read_six("dqMax", &value)?,
            "vMax" => s.v_max = read_number("vMax", None, &value)?,
            "wMax" => s.w_max = read_number("wMax", None, &value)?,
            "torqueLimit" => s.torque_limit = read_bool("torqueLimit", &value)?,
            "torqueLimits" => s.torque_limits = Joints::from(read_array::<6>("torqueLimits", &value)?),
            "singularityHandling" => s.singularity_handling = read_bool("singularityHandling", &value)?,
            "singularityBlend" => s.singularity_blend = read_bool("singularityBlend", &value)?,
            "rotorInertia" => s.rotor_inertia = read_bool("rotorInertia", &value)?,
            "pushStiffness" => s.push_stiffness = read_number("pushStiffness", None, &value)?,
            "singularityBound" => {
                if !is_plain_object(&value) {
                    return Err(InputError::Invalid {
                        arg: "singularityBound",
                        reason: format!(
                            "must be an object {{ head, elbow, wrist }}, got {}",
                            describe(&value)
                        ),
                    });
                }
                for part in keys(&value) {
                    let bound = &mut s.singularity_bound;
                    let x = get(&value, &part);
                    match part.as_str() {
                        "head" => bound.head = read_number("singularityBound.head", None, &x)?,
                        "elbow" => bound.elbow = read_number("singularityBound.elbow", None, &x)?,
                        "wrist" => bound.wrist = read_number("singularityBound.wrist", None, &x)?,
                        _ => {
                            return Err(InputError::UnknownName {
                                arg: "singularityBound field",
                                name: part,
                                allowed: "head, elbow, wrist".into(),
                            });
                        }
                    }
                }
            }
            _ => {
                return Err(InputError::UnknownName {
                    arg: "setting",
                    name,
                    allowed: SETTING_NAMES.join(", "),
                });
            }
        }
    }
    s.validate()?;
    Ok(s)
}

fn settings_object(s: &Settings) -> Object {
    let out = Object::new();
    set(&out, "servoRate", &s.servo_rate.into());
    set(&out, "kpJoint", &numbers(s.kp_joint.iter()));
    set(&out, "kvJoint", &numbers(s.kv_joint.iter()));
    set(&out, "kpOp", &numbers(s.kp_op.iter()));
    set(&out, "kvOp", &numbers(s.kv_op.iter()));
    set(&out, "dqMax", &numbers(s.dq_max.iter()));
    set(&out, "vMax", &s.v_max.into());
    set(&out, "wMax", &s.w_max.into());
    set(&out, "torqueLimit", &s.torque_limit.into());
    set(&out, "torqueLimits", &numbers(s.torque_limits.iter()));
    set(&out, "singularityHandling", &s.singularity_handling.into());
    set(&out, "singularityBlend", &s.singularity_blend.into());
    let bound = Object::new();
    set(&bound, "head", &s.singularity_bound.head.into());
    set(&bound, "elbow", &s.singularity_bound.elbow.into());
    set(&bound, "wrist", &s.singularity_bound.wrist.into());
    set(&out, "singularityBound", &bound);
    set(&out, "rotorInertia", &s.rotor_inertia.into());
    set(&out, "pushStiffness", &s.push_stiffness.into());
    out
}

fn quaternion_array(q: &nalgebra::UnitQuaternion<f64>) -> Array {
    numbers([q.w, q.i, q.j, q.k].iter())
}

/// `lab`'s state as a plain JS object (`LabState`, plus `preset`).
pub fn state_object(lab: &Lab) -> Object {
    let s = lab.state();
    let out = Object::new();
    set(&out, "time", &s.time.into());
    set(&out, "mode", &s.mode.name().into());
    set(&out, "q", &numbers(s.q.iter()));
    set(&out, "dq", &numbers(s.dq.iter()));
    set(&out, "tau", &numbers(s.tau.iter()));
    set(&out, "tauCommanded", &numbers(s.tau_commanded.iter()));
    set(&out, "position", &numbers(s.pose.position.iter()));
    set(&out, "orientation", &quaternion_array(&s.pose.orientation));
    let goal = Object::new();
    set(&goal, "position", &numbers(s.goal.position.iter()));
    set(&goal, "orientation", &quaternion_array(&s.goal.orientation));
    set(&goal, "jointGoal", &numbers(s.joint_goal.iter()));
    set(&out, "goal", &goal);
    set(&out, "jointGoal", &numbers(s.joint_goal.iter()));
    let locks = Object::new();
    set(&locks, "head", &s.singularities.head.into());
    set(&locks, "elbow", &s.singularities.elbow.into());
    set(&locks, "wrist", &s.singularities.wrist.into());
    set(&out, "singularities", &locks);
    let f = puma_core::model::singularity::SingularityFunctions::new(&s.q);
    let measures = Object::new();
    set(&measures, "head", &f.head.into());
    set(&measures, "elbow", &f.elbow.into());
    set(&measures, "wrist", &f.wrist.into());
    set(&out, "singularityFunctions", &measures);
    set(&out, "nPrime", &(6 - s.singularities.count() as u32).into());
    set(&out, "torqueRatioPeak", &s.torque_ratio_peak.into());
    set(&out, "diverged", &s.diverged.into());
    set(&out, "message", &s.message.into());
    set(&out, "preset", &lab.preset().map_or(JsValue::NULL, JsValue::from_str));
    let push = lab.push().map_or(JsValue::NULL, |push| {
        let kin = puma_core::model::kinematics::Kinematics::new(&s.q);
        let o = Object::new();
        set(&o, "link", &(push.link as u32).into());
        set(&o, "point", &numbers(push.point_in_base(&kin).iter()));
        set(&o, "target", &numbers(push.target.iter()));
        set(&o, "force", &numbers(push.force(&kin, &s.dq, lab.settings().push_stiffness).iter()));
        o.into()
    });
    set(&out, "push", &push);
    out
}

/// The simulated PUMA 560 and its controller, for the page, the console and Node scripts.
#[wasm_bindgen(js_name = Lab)]
#[derive(Debug)]
pub struct JsLab {
    lab: Lab,
}

impl JsLab {
    /// The core lab, for the page's frame loop.
    pub fn core(&self) -> &Lab {
        &self.lab
    }

    /// The core lab, mutably, for the page's frame loop.
    pub fn core_mut(&mut self) -> &mut Lab {
        &mut self.lab
    }
}

#[wasm_bindgen(js_class = Lab)]
impl JsLab {
    /// A lab at rest at the home (ready) pose in `jhold`, with the defaults overridden by `settings`.
    #[wasm_bindgen(constructor)]
    pub fn new(settings: JsValue) -> Result<JsLab, JsError> {
        let settings = apply_partial(&Settings::default(), &settings).map_err(|e| js_error("new Lab", &e))?;
        Ok(JsLab { lab: Lab::new(settings).map_err(|e| js_error("new Lab", &e))? })
    }

    /// The full settings object.
    pub fn settings(&self) -> Object {
        settings_object(self.lab.settings())
    }

    /// Changes some settings; the whole result is validated before anything changes.
    #[wasm_bindgen(js_name = setSettings)]
    pub fn set_settings(&mut self, partial: JsValue) -> Result<(), JsError> {
        let next = apply_partial(self.lab.settings(), &partial).map_err(|e| js_error("setSettings", &e))?;
        self.lab.set_settings(next).map_err(|e| js_error("setSettings", &e))
    }

    /// Grabs link `link` (1 to 6) at `point` (in that link's frame \[m\]) with the push spring and pulls it
    /// towards `target` (base frame \[m\]): `setPush({ link, point, target })`. `setPush(null)` lets go.
    /// The spring's stiffness is the `pushStiffness` setting.
    #[wasm_bindgen(js_name = setPush)]
    pub fn set_push(&mut self, push: JsValue) -> Result<(), JsError> {
        if push.is_null() || push.is_undefined() {
            self.lab.set_push(None);
            return Ok(());
        }
        let fail = |e: InputError| js_error("setPush", &e);
        if !is_plain_object(&push) {
            return Err(fail(InputError::Invalid {
                arg: "push",
                reason: format!("must be {{ link, point, target }} or null, got {}", describe(&push)),
            }));
        }
        let link = read_number("link", None, &get(&push, "link")).map_err(fail)?;
        let point = Vec3::from(read_array::<3>("point", &get(&push, "point")).map_err(fail)?);
        let target = Vec3::from(read_array::<3>("target", &get(&push, "target")).map_err(fail)?);
        let push = puma_core::push::Push::new(link, point, target).map_err(fail)?;
        self.lab.set_push(Some(push));
        Ok(())
    }

    /// Joint angles `q` (default home), zero velocity, time 0, peaks cleared, goals at the new pose.
    pub fn reset(&mut self, q: JsValue) -> Result<(), JsError> {
        let q = if q.is_undefined() {
            None
        } else {
            Some(Joints::from(read_array::<6>("q", &q).map_err(|e| js_error("reset", &e))?))
        };
        self.lab.reset(q).map_err(|e| js_error("reset", &e))
    }

    /// Switches to the mode called `name`.
    #[wasm_bindgen(js_name = setMode)]
    pub fn set_mode(&mut self, name: JsValue) -> Result<(), JsError> {
        let mode = match name.as_string() {
            Some(text) => Mode::from_name(&text).ok_or(InputError::UnknownName {
                arg: "mode",
                name: text,
                allowed: Mode::names(),
            }),
            None => Err(InputError::Invalid {
                arg: "mode",
                reason: format!("must be a string, got {}", describe(&name)),
            }),
        };
        self.lab.set_mode(mode.map_err(|e| js_error("setMode", &e))?);
        Ok(())
    }

    /// The joint-space modes' goal \[rad\].
    #[wasm_bindgen(js_name = setJointGoal)]
    pub fn set_joint_goal(&mut self, q: JsValue) -> Result<(), JsError> {
        let q = read_array::<6>("q", &q).map_err(|e| js_error("setJointGoal", &e))?;
        self.lab.set_joint_goal(Joints::from(q)).map_err(|e| js_error("setJointGoal", &e))
    }

    /// The operational-space goal `{ position, orientation? }`: wrist centre \[m\], R06 as [w, x, y, z].
    #[wasm_bindgen(js_name = setGoal)]
    pub fn set_goal(&mut self, goal: JsValue) -> Result<(), JsError> {
        let fail = |e: InputError| js_error("setGoal", &e);
        if !is_plain_object(&goal) {
            return Err(fail(InputError::Invalid {
                arg: "goal",
                reason: format!("must be an object {{ position, orientation? }}, got {}", describe(&goal)),
            }));
        }
        let position = Vec3::from(read_array::<3>("position", &get(&goal, "position")).map_err(fail)?);
        let orientation = get(&goal, "orientation");
        let orientation = if orientation.is_undefined() {
            None
        } else {
            Some(read_array::<4>("orientation", &orientation).map_err(fail)?)
        };
        self.lab.set_goal(position, orientation).map_err(fail)
    }

    /// Advances `ticks` servo periods (an integer in [0, 600000]); returns how many ran.
    pub fn step(&mut self, ticks: JsValue) -> Result<u32, JsError> {
        let fail = |e: InputError| js_error("step", &e);
        let n = read_number("ticks", None, &ticks).map_err(fail)?;
        if n.fract() != 0.0 || n < 0.0 || n > f64::from(MAX_STEP_TICKS) {
            return Err(fail(InputError::Invalid {
                arg: "ticks",
                reason: format!("= {n} must be a whole number in [0, {MAX_STEP_TICKS}]"),
            }));
        }
        self.lab.step(n as u32).map_err(fail)
    }

    /// Everything `LabState` lists in `spec/js-api.md`, and `preset` (the preset last loaded, or null).
    pub fn state(&self) -> Object {
        state_object(&self.lab)
    }

    /// The named scenarios: `[{ name, description, q0, position, orientation }]`.
    pub fn presets() -> Array {
        puma_core::presets::presets()
            .iter()
            .map(|p| {
                let out = Object::new();
                set(&out, "name", &p.name.into());
                set(&out, "description", &p.description.into());
                set(&out, "q0", &numbers(p.q0.iter()));
                set(&out, "position", &numbers(p.goal.position.iter()));
                set(&out, "orientation", &quaternion_array(&p.goal.orientation));
                JsValue::from(out)
            })
            .collect()
    }

    /// Applies the preset called `name`: reset to its start, `goto` mode, its goal.
    #[wasm_bindgen(js_name = loadPreset)]
    pub fn load_preset(&mut self, name: JsValue) -> Result<(), JsError> {
        let fail = |e: InputError| js_error("loadPreset", &e);
        let Some(name) = name.as_string() else {
            return Err(fail(InputError::Invalid {
                arg: "name",
                reason: format!("must be a string, got {}", describe(&name)),
            }));
        };
        self.lab.load_preset(&name).map_err(fail)
    }

    /// The names of every mode.
    pub fn modes() -> Array {
        Mode::ALL.iter().map(|m| JsValue::from_str(m.name())).collect()
    }
}
