//! Student code (`spec/js-api.md`, "Student code"): `lab.setStudentCode({ getNonsingularSelection?,
//! getEscapeTorque?, opDynamics? } | null)` and the `StudentHandler` that runs the student's JavaScript
//! functions as the lab's `CustomHandler`.
//!
//! Each tick of an OpDynamics mode the handler packs the tick's model into one array, which
//! `js/student.js` (`buildGv`) turns into the frozen `gv` snapshot that every call of that tick shares.
//! `callStudent` (same file) times each call and checks its result inside JavaScript, so a throwing
//! getter or a Proxy on the returned value never unwinds through wasm; what it reports wrong stops the
//! lab through `HandlerError`, like a divergence. Omitted functions fall back to `LabSolution`; without
//! `opDynamics` the law is the handout's switching law (`handler::switching_law`, never the blend).

use super::convert::{ToJs, describe, get, keys, object, short_string, unreadable};
use core::any::Any;
use core::fmt;
use js_sys::{Float64Array, Function, Reflect};
use nalgebra::{Matrix6, Vector6};
use puma_core::control::Pose;
use puma_core::control::detection::Locks;
use puma_core::control::get_nonsingular_selection::Selection;
use puma_core::control::handler::{
    CustomHandler, HandlerError, LabSolution, SingularityHandler, TickContext, TickInput, switching_law,
};
use puma_core::error::InputError;
use puma_core::lab::Lab;
use puma_core::math::{Joints, Transform};
use puma_core::model::puma560::{Q_MAX, Q_MIN};
use puma_core::model::singularity_functions::SingularityFunctions;
use puma_core::settings::Settings;
use wasm_bindgen::prelude::*;

/// The longest one call of a student function may take \[ms\], wall clock (`performance.now()`). A servo
/// tick at 1 kHz has 1 ms of real time, so this is far beyond real time. A garbage collection, the JIT
/// or a busy machine can stretch one call past it now and then, so the lab stops only when
/// `SLOW_CALLS_MAX` calls of one function in a row take longer, or one call takes `CALL_HARD_LIMIT_MS`.
/// (No limit can interrupt an endless loop: the page runs new code in a Worker first for that.)
pub const CALL_LIMIT_MS: f64 = 50.0;
/// Consecutive calls of one function over `CALL_LIMIT_MS` that stop the lab.
pub const SLOW_CALLS_MAX: u32 = 3;
/// One call longer than this stops the lab at once \[ms\].
pub const CALL_HARD_LIMIT_MS: f64 = 1000.0;

/// The longest reason kept in a stop message [characters], so the whole message stays under 300.
const REASON_MAX: usize = 230;

#[wasm_bindgen(module = "/js/student.js")]
extern "C" {
    /// The frozen `gv` from the packed numbers (`GV_LENGTH` of them, in `pack_gv`'s order).
    #[wasm_bindgen(js_name = buildGv, catch)]
    fn build_gv(data: &[f64]) -> Result<JsValue, JsValue>;

    /// Calls `f` with `this` = `this`, on `gv` (and `f_prime` unless undefined), times it and checks the
    /// result: `{ value: Float64Array, ms } | { error: string, ms }`.
    #[wasm_bindgen(js_name = callStudent, catch)]
    fn call_student(
        f: &Function,
        this: &JsValue,
        gv: &JsValue,
        f_prime: &JsValue,
        rows: i32,
    ) -> Result<JsValue, JsValue>;
}

/// The handout's names of the three functions, as a student writes them.
pub const SELECTION: &str = "getNonsingularSelection";
pub const ESCAPE: &str = "getEscapeTorque";
pub const OP_DYNAMICS: &str = "opDynamics";

/// The student's functions, read once from the object given to `setStudentCode`.
#[derive(Clone)]
struct StudentCode {
    /// The object itself: `this` in each call.
    this: JsValue,
    selection: Option<Function>,
    escape: Option<Function>,
    op_dynamics: Option<Function>,
}

/// Reads `code` (the argument of `setStudentCode`): `null`/`undefined` is `None`; an object whose three
/// members are each a function or undefined is the student's code. Anything else is an error naming the
/// member; unknown members are ignored (a module may export helpers), except a near miss in spelling.
fn read_code(code: &JsValue) -> Result<Option<StudentCode>, InputError> {
    if code.is_null() || code.is_undefined() {
        return Ok(None);
    }
    let expected = "must be null or an object { getNonsingularSelection?, getEscapeTorque?, opDynamics? }";
    let is_array = js_sys::Array::is_array(code);
    if !code.is_object() || code.is_function() || is_array {
        return Err(InputError::Invalid {
            arg: "code",
            reason: format!("{expected}, got {}", describe(code)),
        });
    }
    let member = |name: &'static str| -> Result<Option<Function>, InputError> {
        let value = get(name, code, &JsValue::from_str(name))?;
        if value.is_undefined() {
            Ok(None)
        } else if value.is_function() {
            Ok(Some(value.unchecked_into()))
        } else {
            Err(InputError::Invalid {
                arg: name,
                reason: format!("must be a function (or left out), got {}", describe(&value)),
            })
        }
    };
    let read = StudentCode {
        this: code.clone(),
        selection: member(SELECTION)?,
        escape: member(ESCAPE)?,
        op_dynamics: member(OP_DYNAMICS)?,
    };
    // A member spelled like one of the three but for its case would be silently ignored: refuse it.
    let names = keys("code", code)?;
    for i in 0..names.length().min(1000) {
        let Some(name) = short_string(&names.get(i)) else { continue };
        if let Some(meant) = [SELECTION, ESCAPE, OP_DYNAMICS]
            .into_iter()
            .find(|meant| name != *meant && name.eq_ignore_ascii_case(meant))
        {
            return Err(InputError::Invalid {
                arg: "code",
                reason: format!("has a member '{name}'; the lab calls '{meant}' (names are case-sensitive)"),
            });
        }
    }
    Ok(Some(read))
}

/// Calls made since the last reset, per function.
#[derive(Clone, Copy, Debug, Default)]
pub struct Calls {
    pub get_nonsingular_selection: u64,
    pub get_escape_torque: u64,
    pub op_dynamics: u64,
}

/// S, Γ0 and τ of one solution at one tick; `None` where it gave none (a function left out or not
/// called, or no lock set).
#[derive(Clone, Debug, Default)]
pub struct Values {
    /// The selection matrix, n′ rows of 6 (`S` in JS).
    pub s: Option<Vec<[f64; 6]>>,
    /// The escape torque [N·m] (`gamma0` in JS).
    pub gamma_0: Option<[f64; 6]>,
    /// The torque command [N·m].
    pub tau: Option<[f64; 6]>,
}

/// What the student's code gave at the last tick where any of its functions ran, next to what the lab's
/// own solution gives at the same state (for the editor's "live insight").
#[derive(Clone, Debug)]
pub struct Insight {
    /// Simulated time of that tick \[s\].
    pub t: f64,
    pub tick: u64,
    pub locks: LocksView,
    pub student: Values,
    pub lab: Values,
}

/// The lock flags as JS reads them.
#[derive(Clone, Copy, Debug)]
pub struct LocksView {
    pub head: bool,
    pub elbow: bool,
    pub wrist: bool,
}

impl ToJs for Calls {
    fn to_js(&self) -> JsValue {
        object(&[
            ("getNonsingularSelection", self.get_nonsingular_selection.to_js()),
            ("getEscapeTorque", self.get_escape_torque.to_js()),
            ("opDynamics", self.op_dynamics.to_js()),
        ])
    }
}

impl ToJs for Values {
    fn to_js(&self) -> JsValue {
        object(&[("S", self.s.to_js()), ("gamma0", self.gamma_0.to_js()), ("tau", self.tau.to_js())])
    }
}

impl ToJs for Insight {
    fn to_js(&self) -> JsValue {
        object(&[
            ("t", self.t.to_js()),
            ("tick", self.tick.to_js()),
            ("locks", self.locks.to_js()),
            ("student", self.student.to_js()),
            ("lab", self.lab.to_js()),
        ])
    }
}

impl ToJs for LocksView {
    fn to_js(&self) -> JsValue {
        object(&[("head", self.head.to_js()), ("elbow", self.elbow.to_js()), ("wrist", self.wrist.to_js())])
    }
}

impl From<Locks> for LocksView {
    fn from(l: Locks) -> Self {
        Self { head: l.head, elbow: l.elbow, wrist: l.wrist }
    }
}

/// What `begin_tick` is told, kept for the tick's calls.
#[derive(Clone, Copy, Debug)]
struct Context {
    time: f64,
    tick: u64,
    goal: Pose,
    settings: Settings,
}

/// The student's functions as the lab's `CustomHandler`.
#[derive(Clone)]
pub struct StudentHandler {
    code: StudentCode,
    /// The lab's own solution, for the functions the student left out (fresh each tick).
    own: LabSolution,
    context: Option<Context>,
    /// This tick's `gv`, built at the first call of the tick.
    gv: Option<JsValue>,
    /// What the student's functions returned this tick.
    this_tick: Values,
    called_this_tick: bool,
    calls: Calls,
    last: Option<Insight>,
    /// The durations \[ms\] of the latest calls in a row over `CALL_LIMIT_MS`, per function (selection,
    /// escape, opDynamics).
    slow: [Vec<f64>; 3],
}

impl fmt::Debug for StudentHandler {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("StudentHandler")
            .field("getNonsingularSelection", &self.code.selection.is_some())
            .field("getEscapeTorque", &self.code.escape.is_some())
            .field("opDynamics", &self.code.op_dynamics.is_some())
            .field("calls", &self.calls)
            .finish()
    }
}

/// Row-major entries of a 3×3 block.
fn push_mat3(out: &mut Vec<f64>, m: &puma_core::math::Mat3) {
    for r in 0..3 {
        for c in 0..3 {
            out.push(m[(r, c)]);
        }
    }
}

/// The numbers `buildGv` reads, in its order (see `js/student.js` for each field's meaning).
fn pack_gv(input: &TickInput<'_>, context: &Context) -> Vec<f64> {
    let (d, settings) = (input.d, &context.settings);
    let mut out = Vec::with_capacity(320);
    out.extend([context.time, settings.dt(), context.tick as f64]);
    out.extend(d.q.iter().chain(d.dq.iter()));
    out.extend(d.kin.p_wrist_in_base().iter());
    push_mat3(&mut out, &d.kin.base_from_wrist_rotation());
    for m in [&d.j, &d.a] {
        for r in 0..6 {
            out.extend((0..6).map(|c| m[(r, c)]));
        }
    }
    let g = d.gravity();
    out.extend((d.b_plus_g - g).iter().chain(g.iter()));
    out.extend(d.kin.bias_acceleration(&d.dq).iter());
    let base = Transform::identity();
    for frame in std::iter::once(&base).chain(d.kin.base_from_link.iter()) {
        push_mat3(&mut out, &frame.rotation);
        out.extend(frame.translation.iter());
    }
    let locks = input.detection.locks;
    out.extend([locks.head, locks.elbow, locks.wrist].map(f64::from));
    let f = SingularityFunctions::of(&d.kin);
    out.extend([f.head, f.elbow, f.wrist]);
    out.extend(context.goal.position.iter());
    push_mat3(&mut out, context.goal.orientation.to_rotation_matrix().matrix());
    for v in [&settings.kp_op, &settings.kv_op, &settings.kp_joint, &settings.kv_joint, &settings.dq_max] {
        out.extend(v.iter());
    }
    out.extend([settings.v_max, settings.w_max]);
    out.extend(Q_MIN.iter().chain(Q_MAX.iter()));
    out.extend(settings.torque_limits.iter());
    let bound = &settings.singularity_bound;
    out.extend([bound.head, bound.elbow, bound.wrist]);
    out
}

/// A reason cut to `REASON_MAX` characters.
fn bounded(reason: String) -> String {
    match reason.char_indices().nth(REASON_MAX - 1) {
        Some((end, _)) => format!("{}…", &reason[..end]),
        None => reason,
    }
}

impl StudentHandler {
    fn new(code: StudentCode) -> Self {
        Self {
            code,
            own: LabSolution::default(),
            context: None,
            gv: None,
            this_tick: Values::default(),
            called_this_tick: false,
            calls: Calls::default(),
            last: None,
            slow: Default::default(),
        }
    }

    /// Whether the student gave each of the three functions.
    pub fn functions(&self) -> [bool; 3] {
        [self.code.selection.is_some(), self.code.escape.is_some(), self.code.op_dynamics.is_some()]
    }

    /// Calls since the last reset.
    pub fn calls(&self) -> Calls {
        self.calls
    }

    /// The last tick's values where the student's code ran, with the lab's at the same state.
    pub fn last(&self) -> Option<&Insight> {
        self.last.as_ref()
    }

    fn error(&self, function: &'static str, what: &str) -> HandlerError {
        let tick = self.context.map_or(0, |c| c.tick);
        HandlerError { function, reason: bounded(format!("at tick {tick} {what}")) }
    }

    /// This tick's `gv`, built once at its first call.
    fn gv(&mut self, function: &'static str, input: &TickInput<'_>) -> Result<JsValue, HandlerError> {
        if let Some(gv) = &self.gv {
            return Ok(gv.clone());
        }
        let context = self.context.ok_or_else(|| self.error(function, "ran before the tick began"))?;
        let gv = build_gv(&pack_gv(input, &context)).map_err(|e| {
            self.error(function, &format!("could not build gv: {}", unreadable("gv", None, &e)))
        })?;
        self.gv = Some(gv.clone());
        Ok(gv)
    }

    /// Calls the student's `f` (the handout's `function`) and returns its checked numbers: with `rows` ≥ 0
    /// S, 0 to 6 rows of 6 (`rows` is the handout's n′, for messages); with `rows` = −1, 6 numbers.
    fn call(
        &mut self,
        function: &'static str,
        f: &Function,
        input: &TickInput<'_>,
        f_prime: Option<&Vector6<f64>>,
        rows: i32,
    ) -> Result<Vec<f64>, HandlerError> {
        let gv = self.gv(function, input)?;
        self.called_this_tick = true;
        let f_prime = match f_prime {
            Some(v) => Float64Array::from(v.as_slice()).into(),
            None => JsValue::UNDEFINED,
        };
        let outcome = call_student(f, &self.code.this, &gv, &f_prime, rows).map_err(|e| {
            self.error(function, &format!("could not be called: {}", unreadable("function", None, &e)))
        })?;
        let field = |key: &str| Reflect::get(&outcome, &key.into()).unwrap_or(JsValue::UNDEFINED);
        if let Some(reason) = field("error").as_string() {
            return Err(self.error(function, &reason));
        }
        self.time_limit(function, field("ms").as_f64().unwrap_or(0.0))?;
        let value: Float64Array = field("value").unchecked_into();
        Ok(value.to_vec())
    }

    /// Applies the per-call time limit to a call of `function` that took `ms`.
    fn time_limit(&mut self, function: &'static str, ms: f64) -> Result<(), HandlerError> {
        let slow =
            &mut self.slow[[SELECTION, ESCAPE, OP_DYNAMICS].iter().position(|f| *f == function).unwrap_or(2)];
        if ms <= CALL_LIMIT_MS {
            slow.clear();
            return Ok(());
        }
        slow.push(ms);
        if ms > CALL_HARD_LIMIT_MS {
            return Err(
                self.error(function, &format!("took {ms:.0} ms; the limit is {CALL_LIMIT_MS} ms per call"))
            );
        }
        if slow.len() as u32 >= SLOW_CALLS_MAX {
            let times = slow.iter().map(|ms| format!("{ms:.0}")).collect::<Vec<_>>().join(", ");
            let what = format!(
                "took {times} ms in {SLOW_CALLS_MAX} calls in a row; the limit is {CALL_LIMIT_MS} ms per call"
            );
            return Err(self.error(function, &what));
        }
        Ok(())
    }

    /// The lab's own S, Γ0 and τ (the switching law) at this tick's state.
    fn lab_values(input: &TickInput<'_>, f_prime: &Vector6<f64>) -> Values {
        let mut own = LabSolution::default();
        let locks = input.detection.locks;
        let mut values = Values::default();
        if input.gains.handling.enabled && locks.count() > 0 {
            values.s = own.selection(input, &locks).ok().map(|s| rows_of(&s));
            values.gamma_0 = own.escape_torque(input, f_prime, &locks).ok().map(|g| g.into());
        }
        values.tau = switching_law(&mut own, input, f_prime).ok().map(|t| t.into());
        values
    }
}

/// S's n′ rows.
fn rows_of(selection: &Selection) -> Vec<[f64; 6]> {
    (0..selection.rows).map(|r| std::array::from_fn(|c| selection.s[(r, c)])).collect()
}

impl SingularityHandler for StudentHandler {
    fn selection(&mut self, input: &TickInput<'_>, locks: &Locks) -> Result<Selection, HandlerError> {
        let Some(f) = self.code.selection.clone() else {
            return self.own.selection(input, locks);
        };
        let n_prime = 6 - locks.count();
        self.calls.get_nonsingular_selection += 1;
        let entries = self.call(SELECTION, &f, input, None, n_prime as i32)?;
        let mut s = Matrix6::zeros();
        for (k, x) in entries.iter().enumerate() {
            s[(k / 6, k % 6)] = *x;
        }
        let selection = Selection { s, rows: entries.len() / 6 };
        self.this_tick.s = Some(rows_of(&selection));
        Ok(selection)
    }

    fn escape_torque(
        &mut self,
        input: &TickInput<'_>,
        f_prime: &Vector6<f64>,
        locks: &Locks,
    ) -> Result<Joints, HandlerError> {
        let Some(f) = self.code.escape.clone() else {
            return self.own.escape_torque(input, f_prime, locks);
        };
        self.calls.get_escape_torque += 1;
        let gamma_0 = Joints::from_column_slice(&self.call(ESCAPE, &f, input, Some(f_prime), -1)?);
        self.this_tick.gamma_0 = Some(gamma_0.into());
        Ok(gamma_0)
    }

    /// The lab's own A⁻¹ Γ0 where Γ0 is the lab's own (no `getEscapeTorque`), so that the law runs as the
    /// lab's does, bit for bit; none for the student's Γ0 (the law solves for it).
    fn escape_acceleration(&self) -> Option<Joints> {
        if self.code.escape.is_none() { self.own.escape_acceleration() } else { None }
    }

    /// The student's `opDynamics` (its τ is the whole command), or the handout's switching law with the
    /// student's S and Γ0 (never the blend, whatever `singularityBlend` says).
    fn op_dynamics(&mut self, input: &TickInput<'_>, f_prime: &Vector6<f64>) -> Result<Joints, HandlerError> {
        let tau = match self.code.op_dynamics.clone() {
            Some(f) => {
                self.calls.op_dynamics += 1;
                Joints::from_column_slice(&self.call(OP_DYNAMICS, &f, input, Some(f_prime), -1)?)
            }
            None => switching_law(self, input, f_prime)?,
        };
        if self.called_this_tick {
            let context = self.context.expect("op_dynamics runs inside a tick");
            let mut student = core::mem::take(&mut self.this_tick);
            student.tau = Some(tau.into());
            self.last = Some(Insight {
                t: context.time,
                tick: context.tick,
                locks: input.detection.locks.into(),
                student,
                lab: Self::lab_values(input, f_prime),
            });
        }
        Ok(tau)
    }
}

impl CustomHandler for StudentHandler {
    fn begin_tick(&mut self, context: &TickContext<'_>) {
        self.context = Some(Context {
            time: context.time,
            tick: context.tick,
            goal: *context.goal,
            settings: *context.settings,
        });
        self.own.begin_tick(context.goal);
        self.gv = None;
        self.this_tick = Values::default();
        self.called_this_tick = false;
    }

    fn clone_box(&self) -> Box<dyn CustomHandler> {
        Box::new(Self::new(self.code.clone()))
    }

    fn reset(&mut self) {
        self.calls = Calls::default();
        self.last = None;
        self.slow = Default::default();
    }

    fn as_any(&self) -> Option<&dyn Any> {
        Some(self)
    }
}

/// `setStudentCode(code)`: runs `code`'s functions instead of the lab's own from the next tick on
/// (`null`: the lab's own solution). Throws, changing nothing, when `code` is not an object or null or a
/// member is not a function.
pub fn set_student_code(lab: &mut Lab, code: &JsValue) -> Result<(), InputError> {
    let handler = read_code(code)?.map(|code| Box::new(StudentHandler::new(code)) as Box<dyn CustomHandler>);
    lab.set_handler(handler);
    Ok(())
}

/// The lab's student handler, if it runs one.
pub fn student_handler(lab: &Lab) -> Option<&StudentHandler> {
    lab.handler()?.as_any()?.downcast_ref::<StudentHandler>()
}
