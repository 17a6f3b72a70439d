//! `LabState` and the presets as JavaScript sees them (`spec/js-api.md`), written through `ToJs`.
//!
//! The JS shape is not the core's: the pose is spread into `position` and `orientation` (a quaternion
//! as [w, x, y, z]), the goal carries the joint goal too, and `state()` adds what the lab derives from
//! the state (the singularity functions, n′, the preset, the push). These views borrow the core's values
//! and name them once.

use super::convert::{ToJs, object, to_js};
use super::student::{Calls, Insight, student_handler};
use js_sys::{Array, Object};
use nalgebra::UnitQuaternion;
use puma_core::control::Pose;
use puma_core::lab::Lab;
use puma_core::math::{Joints, Vec3};
use puma_core::model::kinematics::Kinematics;
use puma_core::model::singularity_functions::SingularityFunctions;
use puma_core::presets::Preset;
use wasm_bindgen::{JsCast, JsValue};

/// A unit quaternion as JS reads it: [w, x, y, z].
fn wxyz(q: &UnitQuaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

/// One value for each of the three locks.
struct PerLock<T> {
    head: T,
    elbow: T,
    wrist: T,
}

impl<T: ToJs> ToJs for PerLock<T> {
    fn to_js(&self) -> JsValue {
        object(&[("head", self.head.to_js()), ("elbow", self.elbow.to_js()), ("wrist", self.wrist.to_js())])
    }
}

struct Goal<'a> {
    position: &'a Vec3,
    orientation: [f64; 4],
    joint_goal: &'a Joints,
}

/// The push spring while a link is grabbed: the link, the grabbed point and the target [m], and the
/// spring's force [N], all in the base frame.
struct PushView {
    link: u32,
    point: Vec3,
    target: Vec3,
    force: Vec3,
}

/// `state()`: `LabState` and `preset`, in the order `spec/js-api.md` lists them.
struct StateView<'a> {
    time: f64,
    mode: &'static str,
    q: &'a Joints,
    dq: &'a Joints,
    tau: &'a Joints,
    tau_commanded: &'a Joints,
    position: &'a Vec3,
    orientation: [f64; 4],
    goal: Goal<'a>,
    joint_goal: &'a Joints,
    singularities: PerLock<bool>,
    singularity_weights: PerLock<f64>,
    singularity_functions: PerLock<f64>,
    n_prime: u32,
    torque_ratio_peak: f64,
    diverged: bool,
    message: &'a str,
    preset: Option<&'static str>,
    push: Option<PushView>,
    student_code: StudentCodeView<'a>,
}

/// `state().studentCode`: whether student code runs, its calls since reset, and the last tick's values
/// (`student.rs`).
struct StudentCodeView<'a> {
    active: bool,
    calls: Calls,
    last: Option<&'a Insight>,
}

impl ToJs for Goal<'_> {
    fn to_js(&self) -> JsValue {
        object(&[
            ("position", self.position.to_js()),
            ("orientation", self.orientation.to_js()),
            ("jointGoal", self.joint_goal.to_js()),
        ])
    }
}

impl ToJs for PushView {
    fn to_js(&self) -> JsValue {
        object(&[
            ("link", self.link.to_js()),
            ("point", self.point.to_js()),
            ("target", self.target.to_js()),
            ("force", self.force.to_js()),
        ])
    }
}

impl ToJs for StateView<'_> {
    fn to_js(&self) -> JsValue {
        object(&[
            ("time", self.time.to_js()),
            ("mode", self.mode.to_js()),
            ("q", self.q.to_js()),
            ("dq", self.dq.to_js()),
            ("tau", self.tau.to_js()),
            ("tauCommanded", self.tau_commanded.to_js()),
            ("position", self.position.to_js()),
            ("orientation", self.orientation.to_js()),
            ("goal", self.goal.to_js()),
            ("jointGoal", self.joint_goal.to_js()),
            ("singularities", self.singularities.to_js()),
            ("singularityWeights", self.singularity_weights.to_js()),
            ("singularityFunctions", self.singularity_functions.to_js()),
            ("nPrime", self.n_prime.to_js()),
            ("torqueRatioPeak", self.torque_ratio_peak.to_js()),
            ("diverged", self.diverged.to_js()),
            ("message", self.message.to_js()),
            ("preset", self.preset.to_js()),
            ("push", self.push.to_js()),
            ("studentCode", self.student_code.to_js()),
        ])
    }
}

impl ToJs for StudentCodeView<'_> {
    fn to_js(&self) -> JsValue {
        object(&[("active", self.active.to_js()), ("calls", self.calls.to_js()), ("last", self.last.to_js())])
    }
}

/// `lab`'s state as a plain JS object (`LabState`, plus `preset`).
pub fn state_object(lab: &Lab) -> Object {
    let s = lab.state();
    let f = SingularityFunctions::new(&s.q);
    let push = lab.push().map(|push| {
        let kin = Kinematics::new(&s.q);
        PushView {
            link: push.link as u32,
            point: push.point_in_base(&kin),
            target: push.target,
            force: push.force(&kin, &s.dq, lab.settings().push_stiffness),
        }
    });
    // With student code these are the switching law's (`Lab::singularity_weights`).
    let (locks, w) = (s.singularities, s.singularity_weights);
    let student = student_handler(lab);
    to_js(&StateView {
        time: s.time,
        mode: s.mode.name(),
        q: &s.q,
        dq: &s.dq,
        tau: &s.tau,
        tau_commanded: &s.tau_commanded,
        position: &s.pose.position,
        orientation: wxyz(&s.pose.orientation),
        goal: Goal {
            position: &s.goal.position,
            orientation: wxyz(&s.goal.orientation),
            joint_goal: &s.joint_goal,
        },
        joint_goal: &s.joint_goal,
        singularities: PerLock { head: locks.head, elbow: locks.elbow, wrist: locks.wrist },
        singularity_weights: PerLock { head: w.head, elbow: w.elbow, wrist: w.wrist },
        singularity_functions: PerLock { head: f.head, elbow: f.elbow, wrist: f.wrist },
        n_prime: 6 - locks.count() as u32,
        torque_ratio_peak: s.torque_ratio_peak,
        diverged: s.diverged,
        message: &s.message,
        preset: lab.preset(),
        push,
        student_code: match student {
            Some(h) => StudentCodeView { active: true, calls: h.calls(), last: h.last() },
            None => StudentCodeView { active: false, calls: Calls::default(), last: None },
        },
    })
    .unchecked_into()
}

/// One preset as `Lab.presets()` lists it.
struct PresetView<'a> {
    name: &'static str,
    description: &'static str,
    q0: &'a Joints,
    position: &'a Vec3,
    orientation: [f64; 4],
}

impl ToJs for PresetView<'_> {
    fn to_js(&self) -> JsValue {
        object(&[
            ("name", self.name.to_js()),
            ("description", self.description.to_js()),
            ("q0", self.q0.to_js()),
            ("position", self.position.to_js()),
            ("orientation", self.orientation.to_js()),
        ])
    }
}

impl<'a> PresetView<'a> {
    fn of(p: &'a Preset) -> Self {
        let Pose { position, orientation } = &p.goal;
        Self { name: p.name, description: p.description, q0: &p.q0, position, orientation: wxyz(orientation) }
    }
}

/// `Lab.presets()`: `[{ name, description, q0, position, orientation }]`.
pub fn presets_array() -> Array {
    let presets = puma_core::presets::presets();
    to_js(&presets.iter().map(PresetView::of).collect::<Vec<_>>()).unchecked_into()
}
