//! The page's session: the lab together with what the page keeps around it: the real-time clock (speed,
//! pause, real-time factor, the catch-up cap), the A/B comparison, the plot history, the wrist trail and a
//! count of resets. Pure: the page turns DOM events into `Command`s and calls `Session::advance` once a
//! frame; tests drive it the same way.
//!
//! Every reset goes through here (`Command::Reset`, `Command::LoadPreset`, `Command::Restore`, or
//! `Session::reset_outside` for a reset made to the lab from outside, such as a script calling
//! `window.lab.reset()`), so the trail, the history and the comparison restart on the reset itself, never
//! on a guess from time going back (which misses a reset at the same time value).

use crate::comparison::Comparison;
use crate::control::Pose;
use crate::control::modes::Mode;
use crate::error::{InputError, check_range};
use crate::lab::Lab;
use crate::math::{Joints, Vec3};
use crate::model::kinematics::Kinematics;
use crate::plots::{History, PlotSample};
use crate::push::Push;
use crate::settings::Settings;
use crate::share::Shared;
use std::collections::VecDeque;

/// The most real time one frame may simulate \[s\], so that a tab hidden for minutes does not run thousands
/// of ticks when it returns.
pub const MAX_FRAME_TIME: f64 = 0.1;
/// The simulation speeds allowed (simulated seconds per real second).
pub const SPEED_RANGE: (f64, f64) = (0.1, 4.0);
/// Wrist-centre positions kept for the trail.
pub const TRAIL_LENGTH: usize = 600;
/// The trail records a point when the wrist has moved this far \[m\].
pub const TRAIL_STEP: f64 = 0.002;

/// What the page (its panel, keys, pointer and link) asks of the session.
#[derive(Clone, Debug)]
pub enum Command {
    SetMode(Mode),
    /// The whole settings (the panel changes one field of what it read and sends them all).
    SetSettings(Box<Settings>),
    /// The joint-space modes' goal \[rad\].
    SetJointGoal(Joints),
    /// The operational-space goal (base frame).
    SetGoal(Pose),
    /// Grab a link with the push spring (`Some`), or let go (`None`).
    SetPush(Option<Push>),
    /// Reset to the preset's start, in goto mode with its goal.
    LoadPreset(&'static str),
    /// Reset to `q` (the home pose when `None`).
    Reset(Option<Joints>),
    /// Restore what a shared link holds (validated by `share::decode`), the A/B comparison included.
    Restore(Box<Shared>),
    /// Pause (true), run (false) or toggle (None).
    Pause(Option<bool>),
    /// Advance one servo tick (the comparison too), paused or not.
    Step,
    /// Simulated seconds per real second, within `SPEED_RANGE`.
    SetSpeed(f64),
    /// Switch the A/B comparison on (true), off (false) or over (None).
    Compare(Option<bool>),
}

/// The draw rate \[frames/s\] at and above which `DrawPacer` draws every animation frame.
pub const UNCAPPED_DRAW_RATE: f64 = 1000.0;

/// Paces drawing to at most `rate` frames a second while the page's frame loop runs every animation
/// frame (the page caps it on a software rasteriser). A credit: each animation frame earns the draws its
/// time allows, a frame draws from `THRESHOLD` on, and a frame drawn and presented spends one. The credit
/// is capped at one draw past the threshold, so the average rate is the cap whatever the animation
/// frames' rate and jitter (at 60 Hz and a cap of 30 every other frame draws, at 40 Hz three frames in
/// four, at 144 Hz one in 4.8), and after an idle spell at most two frames in a row draw before it
/// settles.
#[derive(Clone, Copy, Debug)]
pub struct DrawPacer {
    credit: f64,
    last_frame: f64,
}

impl Default for DrawPacer {
    fn default() -> Self {
        Self::new()
    }
}

impl DrawPacer {
    const THRESHOLD: f64 = 0.9;

    /// A pacer whose first frame draws.
    pub const fn new() -> Self {
        Self { credit: 1.0 + Self::THRESHOLD, last_frame: f64::NEG_INFINITY }
    }

    /// Whether the animation frame at `now` \[ms\] is due to draw at `rate` frames/s at most (always at
    /// `UNCAPPED_DRAW_RATE` and above).
    pub fn due(&mut self, now: f64, rate: f64) -> bool {
        let earned = (now - self.last_frame).max(0.0) * rate / 1000.0;
        self.last_frame = now;
        // Uncapped, the credit stays full (frames closer than a millisecond cannot drive it below zero
        // for a lower cap set later); capped, a frame draws only from the threshold on, so it never
        // falls below the threshold less one.
        let full = 1.0 + Self::THRESHOLD;
        self.credit = if rate >= UNCAPPED_DRAW_RATE { full } else { (self.credit + earned).min(full) };
        self.credit >= Self::THRESHOLD
    }

    /// A frame was drawn and presented.
    pub fn drew(&mut self) {
        self.credit -= 1.0;
    }
}

/// Real time to simulated time: pause, speed, the time owed below one tick and the real-time factor.
#[derive(Clone, Debug)]
pub struct Clock {
    /// Whether the lab stands still (single steps still run).
    pub paused: bool,
    /// Simulated seconds per real second.
    pub speed: f64,
    /// Simulated time owed to the lab from elapsed real time, below one tick [s].
    owed: f64,
    /// Simulated over real time, smoothed over frames.
    real_time_factor: f64,
}

impl Default for Clock {
    fn default() -> Self {
        Self { paused: false, speed: 1.0, owed: 0.0, real_time_factor: 1.0 }
    }
}

impl Clock {
    /// The whole servo ticks owed after `elapsed` more real seconds (capped at `MAX_FRAME_TIME`, times the
    /// speed; none while paused) at `rate` [Hz]; the remainder stays owed.
    fn ticks(&mut self, elapsed: f64, rate: f64) -> u32 {
        let real = if elapsed.is_finite() { elapsed.clamp(0.0, MAX_FRAME_TIME) } else { 0.0 };
        if !self.paused {
            self.owed += real * self.speed;
        }
        let ticks = (self.owed * rate).floor();
        self.owed -= ticks / rate;
        // `ticks` ≤ MAX_FRAME_TIME · 4 (speed) · 10 kHz, far below the step limit.
        ticks as u32
    }

    /// Smooths in the simulated time `ran / rate` run in `elapsed` real seconds.
    fn measure(&mut self, ran: u32, rate: f64, elapsed: f64) {
        if elapsed > 0.0 && elapsed.is_finite() {
            let factor = f64::from(ran) / rate / elapsed;
            self.real_time_factor += 0.1 * (factor - self.real_time_factor);
        }
    }
}

/// The lab and what the page keeps around it.
#[derive(Clone, Debug)]
pub struct Session {
    lab: Lab,
    /// The A/B comparison arm (handling off), while it is switched on.
    comparison: Option<Comparison>,
    history: History,
    /// The wrist centre's recent positions (base frame), oldest first.
    trail: VecDeque<Vec3>,
    clock: Clock,
    resets: u64,
    /// Each joint's peak torque demand over the last `advance`'s ticks [N·m].
    peak: Joints,
    /// The laws the lab ran ticks under since the last reset, so that the page can say which law(s) the
    /// lab's peak torque ratio (kept since the reset) came from.
    laws: LawsRun,
}

/// The control laws (the singularity handling and blend switches) a lab ran ticks under since its last
/// reset.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LawsRun {
    /// Ticks ran with handling on and the blend on.
    pub handling_blended: bool,
    /// Ticks ran with handling on and the blend off (the locks switch hard).
    pub handling_unblended: bool,
    /// Ticks ran with handling off.
    pub no_handling: bool,
}

impl LawsRun {
    /// Records that ticks ran under `settings`' law.
    fn ran(&mut self, settings: &Settings) {
        match (settings.singularity_handling, settings.singularity_blend) {
            (false, _) => self.no_handling = true,
            (true, true) => self.handling_blended = true,
            (true, false) => self.handling_unblended = true,
        }
    }

    /// Whether ticks ran under more than one law.
    pub fn mixed(&self) -> bool {
        [self.handling_blended, self.handling_unblended, self.no_handling].iter().filter(|&&b| b).count() > 1
    }

    /// Whether no tick ran since the reset.
    pub fn none(&self) -> bool {
        *self == Self::default()
    }
}

impl Session {
    /// A session around `lab`: running at speed 1, no comparison, empty trail and history.
    pub fn new(lab: Lab) -> Self {
        Self {
            lab,
            comparison: None,
            history: History::default(),
            trail: VecDeque::with_capacity(TRAIL_LENGTH + 1),
            clock: Clock::default(),
            resets: 0,
            peak: Joints::zeros(),
            laws: LawsRun::default(),
        }
    }

    /// The lab.
    pub fn lab(&self) -> &Lab {
        &self.lab
    }

    /// Swaps the session's lab with `lab`. The page keeps the lab in `window.lab` between frames, so that
    /// scripts drive the same lab the page shows, and hands it to the session for each frame: swap in, run
    /// the frame, swap back. A reset made to it meanwhile is reported with `reset_outside`.
    pub fn swap_lab(&mut self, lab: &mut Lab) {
        core::mem::swap(&mut self.lab, lab);
    }

    /// Counts a reset made to the lab outside `apply` (a script's `lab.reset()` or `lab.loadPreset()`).
    pub fn reset_outside(&mut self) {
        self.after_reset();
    }

    /// The A/B comparison lab (handling off), while the comparison is on.
    pub fn comparison(&self) -> Option<&Lab> {
        self.comparison.as_ref().map(Comparison::lab)
    }

    /// The plots' history.
    pub fn history(&self) -> &History {
        &self.history
    }

    /// The wrist centre's recent positions (base frame), oldest first.
    pub fn trail(&self) -> impl ExactSizeIterator<Item = &Vec3> {
        self.trail.iter()
    }

    /// Whether the lab stands still between single steps.
    pub fn paused(&self) -> bool {
        self.clock.paused
    }

    /// Simulated seconds per real second.
    pub fn speed(&self) -> f64 {
        self.clock.speed
    }

    /// Simulated over real time, smoothed over frames.
    pub fn real_time_factor(&self) -> f64 {
        self.clock.real_time_factor
    }

    /// How many times the lab was reset (reset, preset loaded, link restored, or a reset from outside).
    pub fn resets(&self) -> u64 {
        self.resets
    }

    /// Each joint's peak torque demand over the last `advance`'s ticks (the demand now when none ran)
    /// [N·m], so that a spike between two frames still shows on the panel's bars.
    pub fn peak(&self) -> &Joints {
        &self.peak
    }

    /// The laws the lab ran ticks under since its last reset (those that produced its peak torque ratio).
    pub fn laws_run(&self) -> LawsRun {
        self.laws
    }

    /// Applies `command`; an invalid one (a goal out of reach, a speed out of range, an unknown preset...)
    /// is refused with the error and changes nothing.
    pub fn apply(&mut self, command: Command) -> Result<(), InputError> {
        let lab = &mut self.lab;
        match command {
            Command::SetMode(mode) => lab.set_mode(mode),
            Command::SetSettings(settings) => lab.set_settings(*settings)?,
            Command::SetJointGoal(q) => lab.set_joint_goal(q)?,
            Command::SetGoal(goal) => lab.set_goal_pose(goal)?,
            Command::SetPush(push) => lab.set_push(push),
            Command::LoadPreset(name) => {
                lab.load_preset(name)?;
                self.after_reset();
            }
            Command::Reset(q) => {
                lab.reset(q)?;
                self.after_reset();
            }
            Command::Restore(shared) => {
                crate::share::apply(lab, &shared);
                // The link says whether the A/B arm runs; `after_reset` starts it from the restored state.
                self.comparison = shared.compare.then(|| Comparison::new(&self.lab));
                self.after_reset();
            }
            Command::Pause(paused) => self.clock.paused = paused.unwrap_or(!self.clock.paused),
            Command::Step => {
                let ran = lab.step(1)?;
                if ran > 0 {
                    self.laws.ran(lab.settings());
                }
                if let Some(b) = self.comparison.as_mut() {
                    b.follow(lab);
                    b.step(ran);
                }
            }
            Command::SetSpeed(speed) => {
                check_range("speed", None, speed, SPEED_RANGE.0, SPEED_RANGE.1)?;
                self.clock.speed = speed;
            }
            Command::Compare(on) => {
                let on = on.unwrap_or(self.comparison.is_none());
                if on != self.comparison.is_some() {
                    self.comparison = on.then(|| Comparison::new(lab));
                }
            }
        }
        Ok(())
    }

    /// Restarts what follows the lab's motion: the trail, the history and the comparison.
    fn after_reset(&mut self) {
        self.resets += 1;
        self.laws = LawsRun::default();
        self.trail.clear();
        self.history.clear();
        if self.comparison.is_some() {
            self.comparison = Some(Comparison::new(&self.lab));
        }
    }

    /// Runs `elapsed` real seconds: steps the lab by the clock at its servo rate (the comparison follows
    /// and runs the same ticks), keeping each joint's peak torque demand over the ticks (`peak`), then
    /// records a plot sample and the wrist's trail.
    pub fn advance(&mut self, elapsed: f64) {
        let rate = self.lab.settings().servo_rate;
        let ticks = self.clock.ticks(elapsed, rate);
        if let Some(b) = self.comparison.as_mut() {
            b.follow(&self.lab);
        }
        // Tick by tick, keeping each joint's peak torque demand over this frame for the panel's bars.
        let mut ran = 0u32;
        let mut peak = Joints::zeros();
        for _ in 0..ticks {
            if self.lab.step(1).unwrap_or(0) == 0 {
                break;
            }
            ran += 1;
            self.laws.ran(self.lab.settings());
            peak = peak.zip_map(self.lab.tau_commanded(), |p, t| if t.abs() > p.abs() { t } else { p });
        }
        if ran == 0 {
            peak = *self.lab.tau_commanded();
        }
        if let Some(b) = self.comparison.as_mut() {
            b.step(ran);
        }
        self.clock.measure(ran, rate, elapsed);
        self.peak = peak;
        self.history.push(PlotSample::of(&self.lab, &peak));
        let wrist = Kinematics::new(&self.lab.sim_state().q).p_wrist_in_base();
        if self.trail.back().is_none_or(|last| (last - wrist).norm() > TRAIL_STEP) {
            if self.trail.len() == TRAIL_LENGTH {
                self.trail.pop_front();
            }
            self.trail.push_back(wrist);
        }
    }
}
