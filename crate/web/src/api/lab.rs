//! The JavaScript `Lab` class (`spec/js-api.md`): settings, reset, modes, goals, step and state.
//!
//! Every argument is read and checked here or in the core; a call that throws changes nothing.

use super::convert::{describe, get, is_plain_object, js_error, read_array, read_number, short_string};
use super::settings::read_partial;
use super::state::presets_array;
pub use super::state::state_object;
use js_sys::{Array, Object};
use puma_core::control::modes::Mode;
use puma_core::error::{InputError, JsNumber};
use puma_core::lab::{Lab, MAX_STEP_TICKS};
use puma_core::math::{Joints, Vec3};
#[cfg(feature = "reference")]
use puma_core::model::tick::Algorithms;
use puma_core::settings::Settings;
use wasm_bindgen::prelude::*;

/// The simulated PUMA 560 and its controller, for the page, the console and Node scripts.
#[wasm_bindgen(js_name = Lab)]
#[derive(Debug)]
pub struct JsLab {
    lab: Lab,
    /// Resets made through this API (`reset`, `loadPreset`), so that the page's `Session`, which runs this
    /// same lab each frame, counts a script's reset too (it cannot be guessed from time).
    resets: u64,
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

    /// How many times a script reset the lab through this API (`reset`, `loadPreset`).
    pub fn resets(&self) -> u64 {
        self.resets
    }
}

#[wasm_bindgen(js_class = Lab)]
impl JsLab {
    /// A lab at rest at the home (ready) pose in `jhold`, with the defaults overridden by `settings`.
    #[wasm_bindgen(constructor)]
    pub fn new(settings: JsValue) -> Result<JsLab, JsError> {
        let settings = read_partial(&Settings::default(), &settings).map_err(|e| js_error("new Lab", &e))?;
        Ok(JsLab { lab: Lab::new(settings).map_err(|e| js_error("new Lab", &e))?, resets: 0 })
    }

    /// The full settings object.
    pub fn settings(&self) -> Object {
        super::settings::write(self.lab.settings())
    }

    /// Changes some settings; the whole result is validated before anything changes.
    #[wasm_bindgen(js_name = setSettings)]
    pub fn set_settings(&mut self, partial: JsValue) -> Result<(), JsError> {
        let next = read_partial(self.lab.settings(), &partial).map_err(|e| js_error("setSettings", &e))?;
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
        if !is_plain_object("push", &push).map_err(fail)? {
            return Err(fail(InputError::Invalid {
                arg: "push",
                reason: format!("must be {{ link, point, target }} or null, got {}", describe(&push)),
            }));
        }
        let field = |name: &'static str| get(name, &push, &name.into()).map_err(fail);
        let link = read_number("link", None, &field("link")?).map_err(fail)?;
        let point = Vec3::from(read_array::<3>("point", &field("point")?).map_err(fail)?);
        let target = Vec3::from(read_array::<3>("target", &field("target")?).map_err(fail)?);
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
        self.lab.reset(q).map_err(|e| js_error("reset", &e))?;
        self.resets += 1;
        Ok(())
    }

    /// Switches to the mode called `name`.
    #[wasm_bindgen(js_name = setMode)]
    pub fn set_mode(&mut self, name: JsValue) -> Result<(), JsError> {
        let mode = match short_string(&name) {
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
        if !is_plain_object("goal", &goal).map_err(fail)? {
            return Err(fail(InputError::Invalid {
                arg: "goal",
                reason: format!("must be an object {{ position, orientation? }}, got {}", describe(&goal)),
            }));
        }
        let field = |name: &'static str| get(name, &goal, &name.into()).map_err(fail);
        let position = Vec3::from(read_array::<3>("position", &field("position")?).map_err(fail)?);
        let orientation = field("orientation")?;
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
                reason: format!("= {} must be a whole number in [0, {MAX_STEP_TICKS}]", JsNumber(n)),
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
        presets_array()
    }

    /// Applies the preset called `name`: reset to its start, `goto` mode, its goal.
    #[wasm_bindgen(js_name = loadPreset)]
    pub fn load_preset(&mut self, name: JsValue) -> Result<(), JsError> {
        let fail = |e: InputError| js_error("loadPreset", &e);
        let Some(name) = short_string(&name) else {
            return Err(fail(InputError::Invalid {
                arg: "name",
                reason: format!("must be a string, got {}", describe(&name)),
            }));
        };
        self.lab.load_preset(&name).map_err(fail)?;
        self.resets += 1;
        Ok(())
    }

    /// Runs the student's `code` (`{ getNonsingularSelection?, getEscapeTorque?, opDynamics? }`) instead of
    /// the lab's own solution from the next tick on; `null` goes back to the lab's own. Kept by `reset`.
    #[wasm_bindgen(js_name = setStudentCode)]
    pub fn set_student_code(&mut self, code: JsValue) -> Result<(), JsError> {
        super::student::set_student_code(&mut self.lab, &code).map_err(|e| js_error("setStudentCode", &e))
    }

    /// The names of every mode.
    pub fn modes() -> Array {
        Mode::ALL.iter().map(|m| JsValue::from_str(m.name())).collect()
    }
}

/// The benchmark's module only (the `reference` feature, which `cargo xtask bench` builds; the shipped
/// modules leave it out).
#[cfg(feature = "reference")]
#[wasm_bindgen(js_class = Lab)]
impl JsLab {
    /// Internal, for `tests/bench/tick.mjs` only (not part of `spec/js-api.md`): `true` runs the tick on
    /// the general algorithms the closed forms replaced (RNEA, CRBA, nalgebra's factorisations), so that
    /// the benchmark times both in one run; `false` (the default) on the closed forms.
    #[doc(hidden)]
    #[wasm_bindgen(js_name = __benchReferenceAlgorithms, skip_typescript)]
    pub fn bench_reference_algorithms(&mut self, reference: bool) {
        self.lab.set_algorithms(if reference { Algorithms::Reference } else { Algorithms::ClosedForm });
    }
}
