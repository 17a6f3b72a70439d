//! `Lab`: settings, simulator and controller together; what the JavaScript `Lab` class wraps.

use crate::control::Pose;
use crate::control::detection::{Detection, Locks, Weights};
use crate::control::gains::Gains;
use crate::control::handler::{CustomHandler, LabSolution, SingularityHandler, TickContext};
use crate::control::modes::{Mode, Target, command};
use crate::control::stability::stable_push_stiffness;
use crate::control::trajectory::Trajectory;
use crate::error::{
    InputError, check_goal_position, check_joint_goal, check_range, check_within_limits, unit_quaternion,
};
use crate::math::{Joints, Vec3};
use crate::model::kinematics::Kinematics;
use crate::model::puma560::ready_pose;
use crate::model::singularity_functions::SingularityFunctions;
use crate::model::tick::{Algorithms, Dynamics};
use crate::push::Push;
use crate::settings::Settings;
use crate::sim::{State, check_command, integrate};

/// The mode a new lab starts in: it holds the home pose still (decoupled joint hold).
pub const DEFAULT_MODE: Mode = Mode::JHold;
/// The most ticks one `step` call runs (a minute of simulated time at 10 kHz).
pub const MAX_STEP_TICKS: u32 = 600_000;

/// Everything `state()` reports.
#[derive(Clone, Debug, PartialEq)]
pub struct LabState {
    pub time: f64,
    pub mode: Mode,
    pub q: Joints,
    pub dq: Joints,
    /// Applied torque at the last tick (after clamping) [N·m].
    pub tau: Joints,
    /// The controller's command at the last tick (before clamping) [N·m].
    pub tau_commanded: Joints,
    pub pose: Pose,
    pub goal: Pose,
    pub joint_goal: Joints,
    pub singularities: Locks,
    /// How much of each lock's treatment the law applies now, in [0, 1] (`Lab::singularity_weights`).
    pub singularity_weights: Weights,
    pub torque_ratio_peak: f64,
    pub diverged: bool,
    pub message: String,
}

/// The simulated PUMA 560 with its controller.
#[derive(Clone, Debug)]
pub struct Lab {
    settings: Settings,
    mode: Mode,
    state: State,
    joint_goal: Joints,
    goal: Pose,
    /// The pose captured when a hold mode was entered.
    hold_joints: Joints,
    hold_pose: Pose,
    /// `track`'s trajectory and the time it started.
    trajectory: Option<(Trajectory, f64)>,
    locks: Locks,
    tau: Joints,
    tau_commanded: Joints,
    torque_ratio_peak: f64,
    diverged: bool,
    message: String,
    /// The preset the lab was last loaded from, until the next reset.
    preset: Option<&'static str>,
    /// The spring pushing the arm, while a link is grabbed.
    push: Option<Push>,
    /// Ticks since the last reset.
    ticks: u64,
    /// The handout's functions this lab runs instead of its own solution (student code), kept by `reset`.
    handler: Option<Box<dyn CustomHandler>>,
    /// The algorithms of the tick's model and singular law (the closed forms unless a benchmark asks).
    algorithms: Algorithms,
    /// The lab's own solution, kept across ticks for the goal's inverse-kinematics solutions.
    own: LabSolution,
    /// The model at the state of the tick being run, a workspace each tick rewrites.
    dynamics: Dynamics,
}

impl Lab {
    /// A lab at rest at the home pose (the ready pose), in `DEFAULT_MODE`, with `settings`.
    pub fn new(settings: Settings) -> Result<Self, InputError> {
        settings.validate()?;
        let home = ready_pose();
        let pose = Pose::of(&Kinematics::new(&home));
        let mut lab = Self {
            settings,
            mode: DEFAULT_MODE,
            state: State { q: home, dq: Joints::zeros(), time: 0.0 },
            joint_goal: home,
            goal: pose,
            hold_joints: home,
            hold_pose: pose,
            trajectory: None,
            locks: Locks::default(),
            tau: Joints::zeros(),
            tau_commanded: Joints::zeros(),
            torque_ratio_peak: 0.0,
            diverged: false,
            message: String::new(),
            preset: None,
            push: None,
            ticks: 0,
            handler: None,
            own: LabSolution::default(),
            algorithms: Algorithms::default(),
            dynamics: Dynamics::new(&home, &Joints::zeros(), settings.rotor_inertia),
        };
        lab.reset(None)?;
        Ok(lab)
    }

    /// The current settings.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// Replaces the settings after validating them as a whole (nothing changes on error).
    pub fn set_settings(&mut self, settings: Settings) -> Result<(), InputError> {
        settings.validate()?;
        self.settings = settings;
        self.detect_locks();
        Ok(())
    }

    /// Joint angles `q` (default home), zero velocity, time 0, peaks cleared, both goals at the new pose;
    /// the mode is kept (a goto or hold mode then stands still).
    pub fn reset(&mut self, q: Option<Joints>) -> Result<(), InputError> {
        let q = q.unwrap_or_else(ready_pose);
        check_within_limits("q", &q)?;
        self.state = State { q, dq: Joints::zeros(), time: 0.0 };
        let pose = Pose::of(&Kinematics::new(&q));
        self.joint_goal = q;
        self.goal = pose;
        self.detect_locks();
        let d = Dynamics::new(&self.state.q, &self.state.dq, self.settings.rotor_inertia);
        self.tau = d.b_plus_g;
        self.tau_commanded = d.b_plus_g;
        self.torque_ratio_peak = 0.0;
        self.diverged = false;
        self.message.clear();
        self.preset = None;
        self.push = None;
        self.ticks = 0;
        if let Some(handler) = self.handler.as_deref_mut() {
            handler.reset();
        }
        self.start_mode();
        Ok(())
    }

    /// Puts the arm at a shared moment: joint angles `q` \[rad\] (within the limits), rates `dq` \[rad/s\]
    /// (each within ±`sim::MAX_RATE`) at time `time` \[s\] (0 to 10⁶), keeping the settings, mode, goals
    /// and preset. As after a reset, the locks are found from scratch, the peak torque ratio restarts, holds
    /// capture the pose here and `track` plans from here.
    pub fn restore_moment(&mut self, q: Joints, dq: Joints, time: f64) -> Result<(), InputError> {
        check_within_limits("q", &q)?;
        for (i, &x) in dq.iter().enumerate() {
            check_range("dq", Some(i), x, -crate::sim::MAX_RATE, crate::sim::MAX_RATE)?;
        }
        check_range("t", None, time, 0.0, 1e6)?;
        let (goal, joint_goal, preset) = (self.goal, self.joint_goal, self.preset);
        self.reset(Some(q))?;
        self.state = State { q, dq, time };
        (self.goal, self.joint_goal, self.preset) = (goal, joint_goal, preset);
        let d = Dynamics::new(&q, &dq, self.settings.rotor_inertia);
        self.tau = d.b_plus_g;
        self.tau_commanded = d.b_plus_g;
        self.start_mode();
        Ok(())
    }

    /// Switches mode; holds capture the current pose, gotos and `track` start from the current state.
    pub fn set_mode(&mut self, mode: Mode) {
        self.mode = mode;
        self.start_mode();
    }

    /// The lock flags from scratch (no hysteresis history), after a reset or a change of bounds.
    fn detect_locks(&mut self) {
        self.locks =
            Locks::detect(&SingularityFunctions::new(&self.state.q), &self.settings.singularity_bound);
    }

    fn current_pose(&self) -> Pose {
        Pose::of(&Kinematics::new(&self.state.q))
    }

    fn start_mode(&mut self) {
        self.hold_joints = self.state.q;
        self.hold_pose = self.current_pose();
        self.trajectory = None;
        if self.mode == Mode::Track {
            self.plan_track();
        }
    }

    fn plan_track(&mut self) {
        let from = self.current_pose();
        let (v_max, w_max) = (self.settings.v_max, self.settings.w_max);
        let plan = Trajectory::plan(
            from.position,
            from.orientation,
            self.goal.position,
            self.goal.orientation,
            v_max,
            w_max,
        );
        self.trajectory = Some((plan, self.state.time));
    }

    /// Sets the joint-space modes' goal \[rad\] (within ±2π; beyond the joint limits is allowed).
    pub fn set_joint_goal(&mut self, q: Joints) -> Result<(), InputError> {
        check_joint_goal("q", &q)?;
        self.joint_goal = q;
        Ok(())
    }

    /// Sets the operational-space goal: wrist-centre position \[m\] and, optionally, R06 as a quaternion
    /// [w, x, y, z] (normalised here; default: keep the current orientation goal).
    pub fn set_goal(&mut self, position: Vec3, orientation: Option<[f64; 4]>) -> Result<(), InputError> {
        let orientation = match orientation {
            None => self.goal.orientation,
            Some(q) => unit_quaternion(q)?,
        };
        self.set_goal_pose(Pose { position, orientation })
    }

    /// Sets the operational-space goal pose (the position within the accepted box; beyond reach is allowed).
    pub fn set_goal_pose(&mut self, goal: Pose) -> Result<(), InputError> {
        check_goal_position("position", &goal.position)?;
        self.goal = goal;
        if self.mode == Mode::Track {
            self.plan_track();
        }
        Ok(())
    }

    /// Advances by `ticks` servo periods; returns how many ran (fewer once the simulation has diverged).
    pub fn step(&mut self, ticks: u32) -> Result<u32, InputError> {
        if ticks > MAX_STEP_TICKS {
            return Err(InputError::OutOfRange {
                arg: "ticks",
                index: None,
                value: f64::from(ticks),
                min: 0.0,
                max: f64::from(MAX_STEP_TICKS),
            });
        }
        // The gains of these ticks, built once: the settings cannot change while they run (and building
        // them each tick was a `memory.copy` of the settings' gain fields in wasm).
        let gains = Gains::from(&self.settings);
        for done in 0..ticks {
            if self.diverged || !self.tick(&gains) {
                return Ok(done);
            }
        }
        Ok(ticks)
    }

    /// One servo tick with `gains` (`Gains::from(&self.settings)`): model, detection, control, actuation,
    /// integration. False when it diverged.
    fn tick(&mut self, gains: &Gains) -> bool {
        let settings = &self.settings;
        let (q, dq) = (&self.state.q, &self.state.dq);
        match self.algorithms {
            Algorithms::ClosedForm => self.dynamics.update(q, dq, settings.rotor_inertia),
            #[cfg(feature = "reference")]
            Algorithms::Reference => self.dynamics = Dynamics::new_reference(q, dq, settings.rotor_inertia),
        }
        let d = &self.dynamics;
        let functions = SingularityFunctions::of(&d.kin);
        let locks = self.locks.update(&functions, &settings.singularity_bound);
        // The blend weights matter only to OpDynamics (the handlers never run in the other modes).
        let weights = if self.mode.uses_op_dynamics() {
            Weights::new(&functions, &settings.singularity_bound, settings.singularity_blend_band)
        } else {
            Weights::default()
        };
        let sample;
        let target = match self.mode {
            Mode::Float => Target::None,
            Mode::NjHold | Mode::JHold => Target::Joints(&self.hold_joints),
            Mode::NjGoto | Mode::JGoto => Target::Joints(&self.joint_goal),
            Mode::NHold | Mode::Hold => Target::Pose(&self.hold_pose),
            Mode::NGoto | Mode::Goto => Target::Pose(&self.goal),
            Mode::Track => {
                let (plan, start) = self.trajectory.expect("track always has a plan");
                sample = plan.sample(self.state.time - start);
                Target::Trajectory(&sample, &self.goal)
            }
        };
        let detection = Detection { locks, weights };
        let goal = match self.mode {
            Mode::NHold | Mode::Hold => &self.hold_pose,
            _ => &self.goal,
        };
        let handler: &mut dyn SingularityHandler = match self.handler.as_deref_mut() {
            Some(custom) => {
                custom.begin_tick(&TickContext { time: self.state.time, tick: self.ticks, goal, settings });
                custom
            }
            None => {
                self.own.begin_tick(goal);
                &mut self.own
            }
        };
        let tau_commanded = match command(self.mode, d, target, gains, &detection, handler) {
            Ok(tau) => tau,
            Err(failure) => {
                self.diverged = true;
                self.message = format!("stopped at t = {:.3} s: {failure}", self.state.time);
                return false;
            }
        };
        if let Err(divergence) =
            check_command(&tau_commanded, &settings.torque_limits, self.state.time + settings.dt())
        {
            self.diverged = true;
            self.message = divergence.message;
            return false;
        }
        let tau = if settings.torque_limit {
            tau_commanded.zip_map(&settings.torque_limits, |t, limit| t.clamp(-limit, limit))
        } else {
            tau_commanded
        };
        // The push spring is an external force: added to what the motors apply, never clamped.
        let applied = match &self.push {
            Some(push) => {
                let stiffness = stable_push_stiffness(d, push, settings.push_stiffness, settings.dt());
                tau + push.torque(&d.kin, &self.state.dq, stiffness)
            }
            None => tau,
        };
        match integrate(&self.state, d, &applied, settings.dt()) {
            Ok(next) => {
                let ratio = tau_commanded.component_div(&settings.torque_limits).abs().max();
                self.torque_ratio_peak = self.torque_ratio_peak.max(ratio);
                // Field by field: the whole state at once is a `memory.copy` in wasm. (Every field named, so
                // a field added to `State` fails to compile here rather than being left behind.)
                let State { q, dq, time } = next;
                (self.state.q, self.state.dq, self.state.time) = (q, dq, time);
                self.locks = locks;
                self.tau = tau;
                self.tau_commanded = tau_commanded;
                self.ticks += 1;
                true
            }
            Err(divergence) => {
                self.diverged = true;
                self.message = divergence.message;
                false
            }
        }
    }

    /// Everything the API reports.
    pub fn state(&self) -> LabState {
        LabState {
            time: self.state.time,
            mode: self.mode,
            q: self.state.q,
            dq: self.state.dq,
            tau: self.tau,
            tau_commanded: self.tau_commanded,
            pose: self.current_pose(),
            goal: self.goal,
            joint_goal: self.joint_goal,
            singularities: self.locks,
            singularity_weights: self.singularity_weights(),
            torque_ratio_peak: self.torque_ratio_peak,
            diverged: self.diverged,
            message: self.message.clone(),
        }
    }

    /// The simulator's state (q, q̇, t).
    pub fn sim_state(&self) -> &State {
        &self.state
    }

    /// Applies the preset called `name`: reset to its start, `goto` mode, its goal.
    pub fn load_preset(&mut self, name: &str) -> Result<(), InputError> {
        let Some(preset) = crate::presets::find(name) else {
            let allowed = crate::presets::presets().iter().map(|p| p.name).collect::<Vec<_>>().join(", ");
            return Err(InputError::UnknownName { arg: "preset", name: name.into(), allowed });
        };
        self.reset(Some(preset.q0))?;
        self.set_mode(Mode::Goto);
        self.set_goal_pose(preset.goal)?;
        self.preset = Some(preset.name);
        Ok(())
    }

    /// Runs `handler` instead of the lab's own solution from the next tick on (`None`: the lab's own);
    /// `reset` and `load_preset` keep it.
    pub fn set_handler(&mut self, handler: Option<Box<dyn CustomHandler>>) {
        self.handler = handler;
    }

    /// The handler set with `set_handler`, if any.
    pub fn handler(&self) -> Option<&dyn CustomHandler> {
        self.handler.as_deref()
    }

    /// The handler set with `set_handler`, mutably (to read what it recorded).
    pub fn handler_mut(&mut self) -> Option<&mut (dyn CustomHandler + 'static)> {
        self.handler.as_deref_mut()
    }

    /// Runs the tick on `algorithms`: `Algorithms::Reference` is the general RNEA/CRBA path the closed forms
    /// replaced, kept for the benchmark's ratio and the tests (the results agree to rounding).
    #[doc(hidden)]
    pub fn set_algorithms(&mut self, algorithms: Algorithms) {
        self.algorithms = algorithms;
    }

    /// Ticks run since the last reset.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// Grabs a link with the push spring (`Some`), or lets go (`None`).
    pub fn set_push(&mut self, push: Option<Push>) {
        self.push = push;
    }

    /// The push spring, while a link is grabbed.
    pub fn push(&self) -> Option<&Push> {
        self.push.as_ref()
    }

    /// The preset the lab was last loaded from (`None` after a reset).
    pub fn preset(&self) -> Option<&'static str> {
        self.preset
    }

    /// The controller's command at the last tick (before clamping) [N·m].
    pub fn tau_commanded(&self) -> &Joints {
        &self.tau_commanded
    }

    /// The operational-space goal.
    pub fn goal(&self) -> &Pose {
        &self.goal
    }

    /// The joint-space goal \[rad\].
    pub fn joint_goal(&self) -> &Joints {
        &self.joint_goal
    }

    /// How much of each lock's treatment OpDynamics applies at the current state, in \[0, 1\]: with blending
    /// the C¹ weight (1 inside the bound, 0 from 1.5× the bound, so the law starts acting before the light
    /// comes on); with the handout's switching, and always with a custom handler (student code switches at
    /// the flags), 1 while the flag is set; 0 with handling off and in the modes that do not go through
    /// OpDynamics (the joint modes, float, nhold, ngoto).
    pub fn singularity_weights(&self) -> Weights {
        let settings = &self.settings;
        if !settings.singularity_handling || !self.mode.uses_op_dynamics() {
            Weights::default()
        } else if settings.singularity_blend && self.handler.is_none() {
            Weights::new(
                &SingularityFunctions::new(&self.state.q),
                &settings.singularity_bound,
                settings.singularity_blend_band,
            )
        } else {
            let on = |flag: bool| if flag { 1.0 } else { 0.0 };
            Weights { head: on(self.locks.head), elbow: on(self.locks.elbow), wrist: on(self.locks.wrist) }
        }
    }

    /// The locks the controller considers itself in.
    pub fn locks(&self) -> Locks {
        self.locks
    }

    /// The current mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }
}
