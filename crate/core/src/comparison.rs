//! The A/B comparison: a second lab that runs alongside the first from the same start, with the same
//! settings, mode and goals, but with singularity handling off, so that the page can draw it as a
//! translucent arm and a student sees what the handling changes.

use crate::lab::Lab;
use crate::settings::Settings;

/// The second lab ("B") and how it follows the first ("A").
#[derive(Clone, Debug)]
pub struct Comparison {
    lab: Lab,
}

/// A's settings with singularity handling off.
fn without_handling(settings: &Settings) -> Settings {
    Settings { singularity_handling: false, ..*settings }
}

impl Comparison {
    /// B as a copy of `a` now, with handling off.
    pub fn new(a: &Lab) -> Self {
        let mut lab = a.clone();
        // A's settings were valid, and handling is a switch: this cannot fail.
        let _ = lab.set_settings(without_handling(a.settings()));
        Self { lab }
    }

    /// B.
    pub fn lab(&self) -> &Lab {
        &self.lab
    }

    /// Keeps B in step with `a` before a frame's ticks: B takes A's settings (handling off), mode and goals
    /// where they changed, and keeps its own motion. After A is reset (or loads a preset, or a link is
    /// restored) B starts again from A's state with `Comparison::new`: whoever resets A knows it
    /// (`Session` does), so nothing here guesses a reset from time going back.
    pub fn follow(&mut self, a: &Lab) {
        let b = &mut self.lab;
        let settings = without_handling(a.settings());
        if *b.settings() != settings {
            let _ = b.set_settings(settings);
        }
        if b.mode() != a.mode() {
            b.set_mode(a.mode());
        }
        if b.goal() != a.goal() {
            let _ = b.set_goal_pose(*a.goal());
        }
        if b.joint_goal() != a.joint_goal() {
            let _ = b.set_joint_goal(*a.joint_goal());
        }
    }

    /// Advances B by `ticks` servo periods (the ticks A ran); returns the ticks B ran (fewer once it has
    /// diverged and stopped).
    pub fn step(&mut self, ticks: u32) -> u32 {
        self.lab.step(ticks).unwrap_or(0)
    }
}
