//! The lab's named scenarios: a start configuration inside one or more locks and a goal that needs motion
//! along the singular directions, plus one far from every singularity. The page offers them as buttons.

use crate::control::Pose;
use crate::math::{Joints, Vec3};
use crate::model::kinematics::Kinematics;
use crate::model::puma560::{elbow_straight_angle, ready_pose};
use crate::model::singularity_functions::SingularDirections;
pub use crate::model::singularity_functions::head_lock_q2;
use nalgebra::UnitQuaternion;

/// One scenario: reset to `q0`, `goto` mode, goal `goal`.
#[derive(Clone, Debug, PartialEq)]
pub struct Preset {
    pub name: &'static str,
    pub description: &'static str,
    pub q0: Joints,
    pub goal: Pose,
}

/// A goal moved from the start pose: `along` [m] along the start's singular directions (head, elbow) plus
/// `extra` [m] in the base frame, and turned by `turn` [rad] about the start's x4 (the wrist's singular axis).
fn goal_from(q0: &Joints, along_head: f64, along_radial: f64, extra: Vec3, turn: f64) -> Pose {
    let kin = Kinematics::new(q0);
    let start = Pose::of(&kin);
    let dirs = SingularDirections::new(&kin);
    let position = start.position + dirs.head * along_head + dirs.elbow * along_radial + extra;
    let orientation = UnitQuaternion::from_scaled_axis(dirs.wrist * turn) * start.orientation;
    Pose { position, orientation }
}

/// The preset called `name`, if any.
pub fn find(name: &str) -> Option<Preset> {
    presets().into_iter().find(|p| p.name == name)
}

/// Every preset, in the panel's order.
pub fn presets() -> Vec<Preset> {
    let straight = elbow_straight_angle();
    let head_q2 = head_lock_q2(0.9);
    let head_elbow_q2 = head_lock_q2(straight);
    let far = Joints::new(0.3, -0.8, 0.9, 0.5, -0.7, 0.2);
    let head = Joints::new(0.2, head_q2, 0.9, 0.3, 0.8, 0.2);
    let elbow = Joints::new(0.2, -0.6, straight, 0.3, 0.8, 0.2);
    let wrist = Joints::new(0.3, -0.8, 1.2, 0.5, 0.0, 0.2);
    let head_elbow = Joints::new(0.2, head_elbow_q2, straight, 0.3, 0.8, 0.2);
    let head_wrist = Joints::new(0.2, head_q2, 0.9, 0.3, 0.0, 0.2);
    let elbow_wrist = Joints::new(0.2, -0.6, straight, 0.3, 0.0, 0.2);
    vec![
        Preset {
            name: "far-from-singular",
            description: "Far from every singularity: handling on and off behave the same",
            q0: far,
            goal: Pose::of(&Kinematics::new(&Joints::new(0.65, -0.45, 0.85, 0.15, -1.05, 0.55))),
        },
        Preset {
            name: "head-lock",
            description: "Wrist centre over the base; goal 15 cm along y1, the singular direction",
            q0: head,
            goal: goal_from(&head, 0.15, 0.0, Vec3::zeros(), 0.0),
        },
        Preset {
            name: "elbow-lock-near",
            description: "Elbow straight; goal 20 cm nearer the base, along the singular direction",
            q0: elbow,
            goal: goal_from(&elbow, 0.0, -0.2, Vec3::zeros(), 0.0),
        },
        Preset {
            name: "elbow-lock-beyond-reach",
            description: "Elbow straight; goal 15 cm farther out, beyond reach: the arm must stay still",
            q0: elbow,
            goal: goal_from(&elbow, 0.0, 0.15, Vec3::zeros(), 0.0),
        },
        Preset {
            name: "wrist-lock",
            description: "Wrist straight (q5 = 0); goal turned 45° about x4, the singular axis",
            q0: wrist,
            goal: goal_from(&wrist, 0.0, 0.0, Vec3::zeros(), core::f64::consts::FRAC_PI_4),
        },
        Preset {
            name: "head-elbow",
            description: "Arm straight up over the base; goal 10 cm along y1 and 20 cm down toward the base",
            q0: head_elbow,
            goal: goal_from(&head_elbow, 0.1, -0.2, Vec3::zeros(), 0.0),
        },
        Preset {
            name: "head-wrist",
            description: "Over the base with a straight wrist; goal 10 cm along y1 and turned 45° about x4",
            q0: head_wrist,
            goal: goal_from(&head_wrist, 0.1, 0.0, Vec3::zeros(), core::f64::consts::FRAC_PI_4),
        },
        Preset {
            name: "elbow-wrist",
            description: "Elbow and wrist straight; goal 20 cm nearer the base and turned 45° about x4",
            q0: elbow_wrist,
            goal: goal_from(&elbow_wrist, 0.0, -0.2, Vec3::zeros(), core::f64::consts::FRAC_PI_4),
        },
        Preset {
            name: "ready-all-three",
            description: "The ready pose (all three locks); goal 10 cm along y1, 25 cm down, turned 45° about x4",
            q0: ready_pose(),
            goal: goal_from(&ready_pose(), 0.1, -0.25, Vec3::zeros(), core::f64::consts::FRAC_PI_4),
        },
    ]
}
