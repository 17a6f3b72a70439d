//! Students written in Rust behind `CustomHandler` (the hook the JS student code uses): one that does
//! nothing about the locks (S = I, Γ0 = 0) runs the plain law's torques and fails the basic test in the
//! singular presets; one with only the selection matrix (Γ0 = 0) keeps within the limits but stays in its
//! lock; a selection of any row count runs; `reset` reaches the handler and `as_any` finds it.

mod common;

use common::dual_test;
use core::any::Any;
use nalgebra::{Matrix6, Vector6};
use puma_core::control::detection::Locks;
use puma_core::control::get_nonsingular_selection::{Selection, get_nonsingular_selection};
use puma_core::control::handler::{CustomHandler, HandlerError, SingularityHandler, TickContext, TickInput};
use puma_core::{Joints, Lab, Settings};

/// The presets that start inside a lock whose goal is reachable.
const SINGULAR: [&str; 7] = [
    "head-lock",
    "elbow-lock-near",
    "wrist-lock",
    "head-elbow",
    "head-wrist",
    "elbow-wrist",
    "ready-all-three",
];
/// Long enough for the lab's own solution to reach each of their goals (the README's table: < 1.8 s).
const TICKS: u32 = 2500;

/// A student: S = I (`identity`) or the handout's S, and Γ0 = 0; counts its resets.
#[derive(Clone, Debug, Default)]
struct Student {
    identity: bool,
    resets: u32,
}

impl SingularityHandler for Student {
    fn selection(&mut self, input: &TickInput<'_>, locks: &Locks) -> Result<Selection, HandlerError> {
        Ok(if self.identity {
            Selection { s: Matrix6::identity(), rows: 6 }
        } else {
            get_nonsingular_selection(&input.d.kin, locks)
        })
    }

    fn escape_torque(
        &mut self,
        _input: &TickInput<'_>,
        _f_prime: &Vector6<f64>,
        _locks: &Locks,
    ) -> Result<Joints, HandlerError> {
        Ok(Joints::zeros())
    }
}

impl CustomHandler for Student {
    fn begin_tick(&mut self, _context: &TickContext<'_>) {}

    fn clone_box(&self) -> Box<dyn CustomHandler> {
        Box::new(self.clone())
    }

    fn reset(&mut self) {
        self.resets += 1;
    }

    fn as_any(&self) -> Option<&dyn Any> {
        Some(self)
    }
}

/// Runs `preset` for `TICKS` with `student` (None: the lab's own, with `settings`); returns the lab.
fn run(preset: &str, settings: Settings, student: Option<Student>) -> Lab {
    let mut lab = Lab::new(settings).unwrap();
    lab.set_handler(student.map(|s| Box::new(s) as Box<dyn CustomHandler>));
    lab.load_preset(preset).unwrap();
    lab.step(TICKS).unwrap();
    lab
}

fn distance_to_goal(lab: &Lab) -> f64 {
    let s = lab.state();
    (s.goal.position - s.pose.position).norm()
}

#[dual_test]
fn doing_nothing_runs_the_plain_law_and_fails_the_basic_test() {
    let off = Settings { singularity_handling: false, ..Settings::default() };
    for preset in SINGULAR {
        let plain = run(preset, off, None).state();
        let student = run(preset, Settings::default(), Some(Student { identity: true, resets: 0 })).state();
        let (a, b) = (student.torque_ratio_peak, plain.torque_ratio_peak);
        assert!(student.diverged || a > 1.0, "{preset}: peak {a}, diverged {}", student.diverged);
        assert!((a - b).abs() <= 0.01 * b, "{preset}: S = I peak {a}, the plain law's {b}");
    }
}

#[dual_test]
fn the_selection_alone_keeps_within_the_limits_but_stays_in_the_lock() {
    for preset in SINGULAR {
        let own = run(preset, Settings::default(), None);
        let student = run(preset, Settings::default(), Some(Student::default()));
        let s = student.state();
        assert!(!s.diverged && s.torque_ratio_peak <= 1.0, "{preset}: peak {}", s.torque_ratio_peak);
        assert!(distance_to_goal(&own) < 0.005, "{preset}: the lab's own solution gets there");
        let angle_left = s.goal.orientation.angle_to(&s.pose.orientation);
        assert!(
            distance_to_goal(&student) > 0.05 || angle_left > 10f64.to_radians(),
            "{preset}: without Γ0 the arm stays {:.3} m, {:.1}° from the goal",
            distance_to_goal(&student),
            angle_left.to_degrees()
        );
    }
}

#[dual_test]
fn reset_reaches_the_handler_and_as_any_finds_it() {
    let mut lab = Lab::new(Settings::default()).unwrap();
    lab.set_handler(Some(Box::new(Student::default())));
    lab.reset(None).unwrap();
    lab.load_preset("wrist-lock").unwrap();
    let student = lab.handler().and_then(|h| h.as_any()).and_then(|a| a.downcast_ref::<Student>());
    assert_eq!(student.map(|s| s.resets), Some(2), "reset and load_preset");
}
