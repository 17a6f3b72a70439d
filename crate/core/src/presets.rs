//! The lab's named scenarios: starts a little inside one or more locks with goals that need motion along
//! the singular directions, approaches that drive into or through a lock from outside, and one far from
//! every singularity. The page offers them as buttons.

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

/// How far inside its band each singular preset starts, off the analytic singularity [rad]: a real arm is
/// never exactly on one, and exactly there the plain law's pseudo-inverse fallback would hide its failure.
const HEAD_OFFSET: f64 = 3.0 * core::f64::consts::PI / 180.0;
/// The elbow's offset from straight [rad] (the elbow function is then about 0.03 m, inside 0.12 m).
const ELBOW_OFFSET: f64 = 4.0 * core::f64::consts::PI / 180.0;
/// The wrist's offset from straight [rad] (|s5| ≈ 0.05, inside 0.15).
const WRIST_OFFSET: f64 = 3.0 * core::f64::consts::PI / 180.0;

/// Every preset, in the panel's order.
pub fn presets() -> Vec<Preset> {
    use core::f64::consts::FRAC_PI_4;
    let deg = |x: f64| x.to_radians();
    let elbow_q3 = elbow_straight_angle() - ELBOW_OFFSET;
    let head_q2 = head_lock_q2(0.9) + HEAD_OFFSET;
    let head_elbow_q2 = head_lock_q2(elbow_q3) + HEAD_OFFSET;
    let far = Joints::new(0.3, -0.8, 0.9, 0.5, -0.7, 0.2);
    let head = Joints::new(0.2, head_q2, 0.9, 0.3, 0.8, 0.2);
    let elbow = Joints::new(0.2, -0.6, elbow_q3, 0.3, 0.8, 0.2);
    let wrist = Joints::new(0.3, -0.8, 1.2, 0.5, WRIST_OFFSET, 0.2);
    let head_elbow = Joints::new(0.2, head_elbow_q2, elbow_q3, 0.3, 0.8, 0.2);
    let head_wrist = Joints::new(0.2, head_q2, 0.9, 0.3, WRIST_OFFSET, 0.2);
    let elbow_wrist = Joints::new(0.2, -0.6, elbow_q3, 0.3, WRIST_OFFSET, 0.2);
    let mut ready = ready_pose();
    ready[4] = WRIST_OFFSET;
    let beside_head = Joints::new(1.2, head_lock_q2(0.9) + deg(20.0), 0.9, 0.3, 0.8, 0.2);
    let tilted = Joints::new(0.3, -0.8, 1.2, -1.0, deg(20.0), 0.2);
    let tilted_across = Joints::new(0.3, -0.8, 1.2, -1.0 + deg(170.0), deg(20.0), 0.2 - deg(170.0));
    vec![
        Preset {
            name: "far-from-singular",
            description: "Far from every singularity: handling on and off behave the same (the control case)",
            q0: far,
            goal: Pose::of(&Kinematics::new(&Joints::new(0.65, -0.45, 0.85, 0.15, -1.05, 0.55))),
        },
        Preset {
            name: "head-lock",
            description: "Wrist centre 4 cm off the head-lock cylinder; goal 15 cm along y1, the singular direction",
            q0: head,
            goal: goal_from(&head, 0.15, 0.0, Vec3::zeros(), 0.0),
        },
        Preset {
            name: "elbow-lock-near",
            description: "Elbow 4° from straight; goal 20 cm nearer the base, along the singular direction",
            q0: elbow,
            goal: goal_from(&elbow, 0.0, -0.2, Vec3::zeros(), 0.0),
        },
        Preset {
            name: "elbow-lock-beyond-reach",
            description: "Elbow 4° from straight; goal 15 cm farther out, beyond reach: the arm must come to rest",
            q0: elbow,
            goal: goal_from(&elbow, 0.0, 0.15, Vec3::zeros(), 0.0),
        },
        Preset {
            name: "head-lock-inward",
            description: "Wrist centre 4 cm off the head-lock cylinder; goal on the waist axis, inside the cylinder the wrist can never enter: the arm must come to rest on it",
            q0: head,
            goal: {
                let start = Pose::of(&Kinematics::new(&head));
                Pose { position: Vec3::new(0.0, 0.0, start.position.z), ..start }
            },
        },
        Preset {
            name: "wrist-lock",
            description: "Wrist 3° from straight; goal turned 45° about x4, the singular axis",
            q0: wrist,
            goal: goal_from(&wrist, 0.0, 0.0, Vec3::zeros(), FRAC_PI_4),
        },
        Preset {
            name: "head-elbow",
            description: "Arm nearly straight, near the head-lock cylinder; goal 10 cm along y1 and 20 cm toward the base",
            q0: head_elbow,
            goal: goal_from(&head_elbow, 0.1, -0.2, Vec3::zeros(), 0.0),
        },
        Preset {
            name: "head-wrist",
            description: "Near the head-lock cylinder with a nearly straight wrist; goal 10 cm along y1 and turned 45° about x4",
            q0: head_wrist,
            goal: goal_from(&head_wrist, 0.1, 0.0, Vec3::zeros(), FRAC_PI_4),
        },
        Preset {
            name: "elbow-wrist",
            description: "Elbow and wrist nearly straight; goal 20 cm nearer the base and turned 45° about x4",
            q0: elbow_wrist,
            goal: goal_from(&elbow_wrist, 0.0, -0.2, Vec3::zeros(), FRAC_PI_4),
        },
        Preset {
            name: "ready-all-three",
            description: "The ready pose, wrist 3° from straight (all three locks); goal 10 cm along y1, 25 cm down, turned 45° about x4",
            q0: ready,
            goal: goal_from(&ready, 0.1, -0.25, Vec3::zeros(), FRAC_PI_4),
        },
        Preset {
            name: "approach-ready",
            description: "From far away into all three locks: the goal is the ready pose itself",
            q0: far,
            goal: Pose::of(&Kinematics::new(&ready_pose())),
        },
        Preset {
            name: "approach-across-wrist",
            description: "Wrist tilted 20°; the goal tilts it 20° the other way, so the path turns about x4 with the wrist straight",
            q0: tilted,
            goal: Pose::of(&Kinematics::new(&tilted_across)),
        },
        Preset {
            name: "approach-past-head",
            description: "Wrist 31 cm from the waist axis; goal 137° round it at the same height, so the straight path would cut through the head-lock cylinder",
            q0: beside_head,
            goal: {
                let start = Pose::of(&Kinematics::new(&beside_head));
                let turn = UnitQuaternion::from_axis_angle(&Vec3::z_axis(), -2.4);
                Pose { position: turn * start.position, ..start }
            },
        },
    ]
}
