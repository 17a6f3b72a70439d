//! The abstract scene: what to draw for the arm at one configuration, built from the model alone.
//!
//! Like MuJoCo's `mjv_updateScene`, this is pure data (solids and coloured line segments in the base
//! frame); the renderer only turns it into GPU buffers. Sizes are proportioned from the model's lengths.

use crate::control::Pose;
use crate::control::detection::Locks;
use crate::gizmo::{Gizmo, Handle, PLANE, RING};
use crate::math::{Joints, Mat3, Transform, Vec3};
use crate::model::kinematics::Kinematics;
use crate::model::puma560::{D2, D3};
use crate::model::singularity_functions::SingularDirections;

/// Height of the floor below the base frame's origin (the PUMA 560 pedestal's shoulder height) \[m\].
pub const FLOOR_HEIGHT: f64 = -0.6604;

/// An RGB colour, components in 0..1 (linear).
pub type Color = [f32; 3];

/// The arm's body colour (the PUMA's cream).
pub const BODY: Color = [0.82, 0.78, 0.68];
/// The colour of joint housings.
pub const HOUSING: Color = [0.30, 0.32, 0.36];
/// The colour of the flange and tool.
pub const FLANGE: Color = [0.55, 0.57, 0.60];

/// A solid cylinder of `radius`, running from the origin of `base_from_solid` along its +z for `length`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    /// The cylinder's frame in the base frame.
    pub base_from_solid: Transform,
    /// Radius \[m\].
    pub radius: f64,
    /// Length along the solid's z \[m\].
    pub length: f64,
    /// Surface colour.
    pub color: Color,
}

impl Cylinder {
    /// A cylinder from point `from` to point `to` (base frame) of `radius`.
    pub fn between(from: Vec3, to: Vec3, radius: f64, color: Color) -> Self {
        let axis = to - from;
        let length = axis.norm();
        Self {
            base_from_solid: Transform { rotation: frame_with_z(&axis), translation: from },
            radius,
            length,
            color,
        }
    }

    /// A cylinder of `length` centred on `center` along the unit direction `axis`.
    pub fn centered(center: Vec3, axis: Vec3, length: f64, radius: f64, color: Color) -> Self {
        let half = axis.normalize() * (0.5 * length);
        Self::between(center - half, center + half, radius, color)
    }

    /// Where the cylinder's axis starts, in the base frame \[m\].
    pub fn start(&self) -> Vec3 {
        self.base_from_solid.translation
    }

    /// Where the cylinder's axis ends, in the base frame \[m\].
    pub fn end(&self) -> Vec3 {
        self.base_from_solid.apply(&Vec3::new(0.0, 0.0, self.length))
    }

    /// The distance along `ray` (unit direction) to the first point where it enters the solid cylinder
    /// (side or caps), if it does, in front of the ray's origin.
    pub fn intersect(&self, ray: &crate::camera::Ray) -> Option<f64> {
        let t = &self.base_from_solid;
        let o = t.inverse_apply(&ray.origin);
        let d = t.rotation.transpose() * ray.direction;
        let r2 = self.radius * self.radius;
        let inside_side = |p: Vec3| p.x * p.x + p.y * p.y <= r2 * (1.0 + 1e-9);
        let within_length = |z: f64| (-1e-12..=self.length + 1e-12).contains(&z);
        let mut best: Option<f64> = None;
        let mut consider = |s: f64| {
            if s > 0.0 && best.is_none_or(|b| s < b) {
                best = Some(s);
            }
        };
        // The side: |(o + s d)_xy|² = r².
        let a = d.x * d.x + d.y * d.y;
        if a > 1e-18 {
            let b = o.x * d.x + o.y * d.y;
            let c = o.x * o.x + o.y * o.y - r2;
            let disc = b * b - a * c;
            if disc >= 0.0 {
                for s in [(-b - disc.sqrt()) / a, (-b + disc.sqrt()) / a] {
                    if within_length(o.z + s * d.z) {
                        consider(s);
                    }
                }
            }
        }
        // The caps: z = 0 and z = length.
        if d.z.abs() > 1e-18 {
            for z in [0.0, self.length] {
                let s = (z - o.z) / d.z;
                if inside_side(o + d * s) {
                    consider(s);
                }
            }
        }
        best
    }
}

/// A rotation whose third column is along `z` (any non-zero vector); the other two complete it.
fn frame_with_z(z: &Vec3) -> Mat3 {
    let z = z.try_normalize(1e-12).unwrap_or_else(Vec3::z);
    let helper = if z.x.abs() < 0.9 { Vec3::x() } else { Vec3::y() };
    let x = helper.cross(&z).normalize();
    let y = z.cross(&x);
    Mat3::from_columns(&[x, y, z])
}

/// A line segment in the base frame, for grids, frames and overlays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    /// Start point in the base frame \[m\].
    pub from: Vec3,
    /// End point in the base frame \[m\].
    pub to: Vec3,
    /// Colour.
    pub color: Color,
}

/// The arm's links as solids, from the pedestal to the flange, in drawing order.
///
/// The chain solids (`upper arm`, `forearm`, `wrist`, `flange`) are segments between consecutive joint
/// points, so each ends exactly where the next begins.
#[derive(Clone, Copy, Debug)]
pub struct ArmSolids {
    /// Fixed pedestal from the floor to under the waist.
    pub pedestal: Cylinder,
    /// The waist (link 1) turning about z1.
    pub waist: Cylinder,
    /// The shoulder housing on the joint-2 axis.
    pub shoulder: Cylinder,
    /// The upper arm (link 2), from the shoulder axis to the elbow (frame 3's origin).
    pub upper_arm: Cylinder,
    /// The elbow housing on the joint-3 axis.
    pub elbow: Cylinder,
    /// The forearm (link 3), from the elbow to the wrist centre.
    pub forearm: Cylinder,
    /// The wrist (links 4–5) around the wrist centre, on the joint-5 axis.
    pub wrist: Cylinder,
    /// The flange (link 6), from the wrist centre to the flange.
    pub flange: Cylinder,
}

impl ArmSolids {
    /// The solids at the configuration `kin`.
    pub fn new(kin: &Kinematics) -> Self {
        let o2 = kin.origin_in_base(1);
        let z2 = kin.z_in_base(1);
        let o3 = kin.origin_in_base(2);
        let wrist = kin.p_wrist_in_base();
        let flange = kin.base_from_flange().translation;
        // The upper arm lies in the plane of the elbow, d3 along z2 from the shoulder frame's origin.
        let shoulder_point = o2 + z2 * D3;
        Self {
            pedestal: Cylinder::between(
                Vec3::new(0.0, 0.0, FLOOR_HEIGHT),
                Vec3::new(0.0, 0.0, -0.16),
                0.10,
                BODY,
            ),
            waist: Cylinder::between(Vec3::new(0.0, 0.0, -0.16), Vec3::new(0.0, 0.0, 0.09), 0.095, HOUSING),
            shoulder: Cylinder::between(o2 - z2 * (D2 + 0.02), o2 + z2 * 0.02, 0.085, BODY),
            upper_arm: Cylinder::between(shoulder_point, o3, 0.06, BODY),
            elbow: Cylinder::centered(o3, kin.z_in_base(2), 0.13, 0.065, HOUSING),
            forearm: Cylinder::between(o3, wrist, 0.045, BODY),
            wrist: Cylinder::centered(wrist, kin.z_in_base(4), 0.085, 0.04, HOUSING),
            flange: Cylinder::between(wrist, flange, 0.03, FLANGE),
        }
    }

    /// The link each of `all()`'s solids moves with (0 for the fixed pedestal, else 1 to 6).
    pub const LINKS: [usize; 8] = [0, 1, 1, 2, 3, 3, 5, 6];

    /// The solid a ray first hits, as (link, the hit point in the base frame, the distance along the ray);
    /// `None` when the ray misses the arm or hits only the fixed pedestal.
    pub fn pick(&self, ray: &crate::camera::Ray) -> Option<(usize, Vec3, f64)> {
        let (index, t) = self
            .all()
            .iter()
            .enumerate()
            .filter_map(|(i, c)| c.intersect(ray).map(|t| (i, t)))
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        let link = Self::LINKS[index];
        (link > 0).then(|| (link, ray.at(t), t))
    }

    /// All solids in drawing order.
    pub fn all(&self) -> [Cylinder; 8] {
        [
            self.pedestal,
            self.waist,
            self.shoulder,
            self.upper_arm,
            self.elbow,
            self.forearm,
            self.wrist,
            self.flange,
        ]
    }
}

/// The colours of a frame's x, y and z axes (red, green, blue).
pub const AXIS_COLORS: [Color; 3] = [[0.9, 0.2, 0.2], [0.2, 0.8, 0.3], [0.25, 0.45, 1.0]];

/// The three axes of `frame` as lines of `length` \[m\], coloured x red, y green, z blue.
pub fn frame_axes(frame: &Transform, length: f64) -> [Line; 3] {
    core::array::from_fn(|i| Line {
        from: frame.translation,
        to: frame.translation + frame.axis(i) * length,
        color: AXIS_COLORS[i],
    })
}

/// The floor grid: `2n + 1` lines each way at `spacing` \[m\] on the floor plane, centred under the base.
pub fn floor_grid(n: i32, spacing: f64) -> impl Iterator<Item = Line> {
    let half = f64::from(n) * spacing;
    let color = [0.05, 0.06, 0.075];
    (-n..=n).flat_map(move |k| {
        let t = f64::from(k) * spacing;
        [
            Line { from: Vec3::new(t, -half, FLOOR_HEIGHT), to: Vec3::new(t, half, FLOOR_HEIGHT), color },
            Line { from: Vec3::new(-half, t, FLOOR_HEIGHT), to: Vec3::new(half, t, FLOOR_HEIGHT), color },
        ]
    })
}

/// What the view draws on top of the arm, chosen by the page's state.
#[derive(Clone, Copy, Debug, Default)]
pub struct Overlays<'a> {
    /// The operational-space goal, drawn as a frame with the gizmo around it.
    pub gizmo: Option<GizmoView>,
    /// The joint goal, drawn as a translucent ghost arm (joint-space modes).
    pub ghost: Option<Joints>,
    /// The A/B comparison arm (singularity handling off), drawn translucent in `COMPARISON_COLOR`.
    pub comparison: Option<Joints>,
    /// The push spring: from the grabbed point to where it pulls (base frame).
    pub push: Option<(Vec3, Vec3)>,
    /// The locks the controller is in: their singular directions are drawn at the wrist.
    pub locks: Locks,
    /// Recent wrist-centre positions, oldest first.
    pub trail: &'a [Vec3],
}

/// The gizmo as drawn: where, how big, which handle the pointer is over, and whether the goal is reachable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GizmoView {
    pub goal: Pose,
    pub gizmo: Gizmo,
    pub hovered: Option<Handle>,
    pub reachable: bool,
}

/// Singular-direction colours: head (magenta), elbow (orange), wrist (cyan).
pub const HEAD_COLOR: Color = [0.95, 0.25, 0.85];
pub const ELBOW_COLOR: Color = [1.0, 0.55, 0.1];
pub const WRIST_COLOR: Color = [0.1, 0.85, 1.0];
/// The highlight of the handle under the pointer.
pub const HOVER_COLOR: Color = [1.0, 0.92, 0.3];
/// The gizmo's colour when the goal is out of reach.
pub const UNREACHABLE_COLOR: Color = [0.55, 0.55, 0.58];
const TRAIL_COLOR: Color = [0.95, 0.7, 0.25];
/// The push spring's colour.
pub const SPRING_COLOR: Color = [1.0, 0.95, 0.4];
/// The A/B comparison arm's tint (a translucent red: "handling off").
pub const COMPARISON_COLOR: Color = [1.0, 0.3, 0.25];

/// A circle of `segments` lines about `axis` (unit) through `center`, of `radius`.
fn ring(center: Vec3, axis: &Vec3, radius: f64, segments: usize, color: Color) -> impl Iterator<Item = Line> {
    let helper = if axis.x.abs() < 0.9 { Vec3::x() } else { Vec3::y() };
    let a = axis.cross(&helper).normalize();
    let b = axis.cross(&a);
    let at = move |k: usize| {
        let t = core::f64::consts::TAU * k as f64 / segments as f64;
        center + (a * t.cos() + b * t.sin()) * radius
    };
    (0..segments).map(move |k| Line { from: at(k), to: at(k + 1), color })
}

/// Everything drawn in one frame, in the base frame. The vectors are cleared and refilled each frame,
/// so after the first frame building a scene allocates nothing.
#[derive(Clone, Debug, Default)]
pub struct Scene {
    /// Lit, opaque solids.
    pub solids: Vec<Cylinder>,
    /// Translucent solids (the joint-goal ghost), drawn after the opaque ones.
    pub ghost: Vec<Cylinder>,
    /// Solids drawn on top of everything (the gizmo, singular directions).
    pub overlay: Vec<Cylinder>,
    /// Depth-tested line segments.
    pub lines: Vec<Line>,
    /// Line segments drawn on top of everything.
    pub overlay_lines: Vec<Line>,
}

impl Scene {
    /// Refills the scene for the arm at `kin`: the arm, the floor grid, the base and wrist frames.
    pub fn build(&mut self, kin: &Kinematics) {
        self.build_with(kin, &Overlays::default());
    }

    /// Refills the scene for the arm at `kin` with `overlays`.
    pub fn build_with(&mut self, kin: &Kinematics, overlays: &Overlays<'_>) {
        self.solids.clear();
        self.ghost.clear();
        self.overlay.clear();
        self.lines.clear();
        self.overlay_lines.clear();
        self.solids.extend(ArmSolids::new(kin).all());
        self.lines.extend(floor_grid(10, 0.1));
        self.lines.extend(frame_axes(&Transform::identity(), 0.25));
        self.lines.extend(frame_axes(&kin.base_from_link[5], 0.15));
        self.lines.extend(overlays.trail.windows(2).map(|w| Line {
            from: w[0],
            to: w[1],
            color: TRAIL_COLOR,
        }));
        if let Some(q) = overlays.ghost {
            self.ghost.extend(ArmSolids::new(&Kinematics::new(&q)).all());
        }
        if let Some(q) = overlays.comparison {
            self.ghost.extend(
                ArmSolids::new(&Kinematics::new(&q)).all().map(|c| Cylinder { color: COMPARISON_COLOR, ..c }),
            );
        }
        if let Some(view) = overlays.gizmo {
            self.add_gizmo(&view);
        }
        if let Some((from, to)) = overlays.push {
            self.overlay_lines.push(Line { from, to, color: SPRING_COLOR });
            for p in [from, to] {
                self.overlay.push(Cylinder::centered(p, Vec3::z(), 0.02, 0.012, SPRING_COLOR));
            }
        }
        self.add_singular_directions(kin, &overlays.locks);
    }

    fn add_gizmo(&mut self, view: &GizmoView) {
        let (c, size) = (view.gizmo.center, view.gizmo.size);
        let color = |handle: Handle, base: Color| {
            if view.hovered == Some(handle) {
                HOVER_COLOR
            } else if view.reachable {
                base
            } else {
                UNREACHABLE_COLOR
            }
        };
        let goal_frame =
            Transform { rotation: *view.goal.orientation.to_rotation_matrix().matrix(), translation: c };
        self.overlay_lines.extend(frame_axes(&goal_frame, 0.6 * size));
        for (i, &base_color) in AXIS_COLORS.iter().enumerate() {
            let u = Vec3::ith(i, 1.0);
            let axis_color = color(Handle::Axis(i), base_color);
            self.overlay.push(Cylinder::between(
                c + u * (0.15 * size),
                c + u * (0.82 * size),
                0.022 * size,
                axis_color,
            ));
            self.overlay.push(Cylinder::between(
                c + u * (0.82 * size),
                c + u * size,
                0.06 * size,
                axis_color,
            ));
            let (a, b) = (Vec3::ith((i + 1) % 3, 1.0), Vec3::ith((i + 2) % 3, 1.0));
            let (lo, hi) = (PLANE.0 * size, PLANE.1 * size);
            let corners =
                [c + a * lo + b * lo, c + a * hi + b * lo, c + a * hi + b * hi, c + a * lo + b * hi];
            let plane_color = color(Handle::Plane(i), base_color);
            self.overlay_lines.extend((0..4).map(|k| Line {
                from: corners[k],
                to: corners[(k + 1) % 4],
                color: plane_color,
            }));
            self.overlay_lines.extend(ring(c, &u, RING * size, 64, color(Handle::Ring(i), base_color)));
        }
        // The centre: where the wrist is asked to go.
        self.overlay.push(Cylinder::centered(
            c,
            Vec3::z(),
            0.09 * size,
            0.06 * size,
            color(Handle::Center, if view.reachable { [0.95; 3] } else { UNREACHABLE_COLOR }),
        ));
    }

    fn add_singular_directions(&mut self, kin: &Kinematics, locks: &Locks) {
        let p = kin.p_wrist_in_base();
        let dirs = SingularDirections::new(kin);
        let mut double_arrow = |u: Vec3, color: Color| {
            self.overlay.push(Cylinder::between(p - u * 0.16, p + u * 0.16, 0.007, color));
            for sign in [1.0, -1.0] {
                self.overlay.push(Cylinder::between(
                    p + u * (sign * 0.16),
                    p + u * (sign * 0.2),
                    0.018,
                    color,
                ));
            }
        };
        if locks.head {
            double_arrow(dirs.head, HEAD_COLOR);
        }
        if locks.elbow {
            double_arrow(dirs.elbow, ELBOW_COLOR);
        }
        if locks.wrist {
            // Rotation about x4: a ring around the axis, and the axis itself.
            self.overlay_lines.extend(ring(p, &dirs.wrist, 0.09, 48, WRIST_COLOR));
            self.overlay_lines.extend(ring(p, &dirs.wrist, 0.095, 48, WRIST_COLOR));
            self.overlay.push(Cylinder::between(
                p - dirs.wrist * 0.14,
                p + dirs.wrist * 0.14,
                0.006,
                WRIST_COLOR,
            ));
        }
    }
}
