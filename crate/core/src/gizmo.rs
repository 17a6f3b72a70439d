//! The goal gizmo: a centre ball, three translate arrows, three plane handles and three rotate rings at the
//! goal, all aligned with the base frame; picking by ray casting and the drags that move the goal (pure,
//! tested). The centre moves the goal in the view plane (the plane through it facing the pointer ray).

use crate::camera::Ray;
use crate::control::Pose;
use crate::math::Vec3;
use nalgebra::UnitQuaternion;

/// One grabbable part of the gizmo.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Handle {
    /// Translate along base axis 0, 1 or 2.
    Axis(usize),
    /// Translate in the plane normal to base axis 0, 1 or 2.
    Plane(usize),
    /// Rotate about base axis 0, 1 or 2.
    Ring(usize),
    /// Translate in the view plane (the centre ball).
    Center,
}

/// The gizmo's size relative to the eye's distance, so that it keeps its size on screen.
pub const SCREEN_SCALE: f64 = 0.11;
/// Arrow length, plane-handle square (from, to) and ring radius, as multiples of the gizmo size.
pub const ARROW: f64 = 1.0;
pub const PLANE: (f64, f64) = (0.25, 0.45);
pub const RING: f64 = 0.8;
/// Pick tolerance, as a multiple of the gizmo size.
pub const PICK: f64 = 0.07;
/// The centre ball's pick radius, as a multiple of the gizmo size (the drawn ball is 0.09).
pub const CENTER: f64 = 0.12;

/// The gizmo at one goal, for one camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gizmo {
    pub center: Vec3,
    /// The gizmo size \[m\].
    pub size: f64,
}

fn axis(i: usize) -> Vec3 {
    Vec3::ith(i, 1.0)
}

/// The closest approach of a ray to the line `p + s·u` (u unit): (ray distance t, line parameter s, gap).
fn ray_line(ray: &Ray, p: &Vec3, u: &Vec3) -> Option<(f64, f64, f64)> {
    let w = ray.origin - p;
    let (b, d, e) = (ray.direction.dot(u), ray.direction.dot(&w), u.dot(&w));
    let denom = 1.0 - b * b;
    if denom < 1e-9 {
        return None; // parallel
    }
    let t = (b * e - d) / denom;
    let s = (e - b * d) / denom;
    Some((t, s, (ray.at(t) - (p + u * s)).norm()))
}

/// Where a ray meets the plane through `p` with normal `n`: (ray distance t, point).
fn ray_plane(ray: &Ray, p: &Vec3, n: &Vec3) -> Option<(f64, Vec3)> {
    let denom = ray.direction.dot(n);
    if denom.abs() < 1e-9 {
        return None;
    }
    let t = (p - ray.origin).dot(n) / denom;
    (t > 0.0).then(|| (t, ray.at(t)))
}

impl Gizmo {
    /// The gizmo at `center` seen from `eye`.
    pub fn new(center: Vec3, eye: Vec3) -> Self {
        Self { center, size: SCREEN_SCALE * (eye - center).norm().max(0.1) }
    }

    /// The handle a ray hits first, if any.
    pub fn pick(&self, ray: &Ray) -> Option<Handle> {
        let tol = PICK * self.size;
        let mut best: Option<(f64, Handle)> = None;
        let mut consider = |t: f64, handle: Handle| {
            if t > 0.0 && best.is_none_or(|(bt, _)| t < bt) {
                best = Some((t, handle));
            }
        };
        // The centre ball, where the ray passes closest to the centre.
        let t = (self.center - ray.origin).dot(&ray.direction);
        if (ray.at(t) - self.center).norm() < CENTER * self.size {
            consider(t - CENTER * self.size, Handle::Center);
        }
        for i in 0..3 {
            if let Some((t, s, gap)) = ray_line(ray, &self.center, &axis(i))
                && gap < tol
                && (0.15 * self.size..=ARROW * self.size * 1.1).contains(&s)
            {
                consider(t, Handle::Axis(i));
            }
            if let Some((t, p)) = ray_plane(ray, &self.center, &axis(i)) {
                let local = p - self.center;
                let (a, b) = (local[(i + 1) % 3], local[(i + 2) % 3]);
                let (lo, hi) = (PLANE.0 * self.size, PLANE.1 * self.size);
                if (lo..=hi).contains(&a) && (lo..=hi).contains(&b) {
                    consider(t, Handle::Plane(i));
                }
                if (local.norm() - RING * self.size).abs() < tol {
                    consider(t, Handle::Ring(i));
                }
            }
        }
        best.map(|(_, h)| h)
    }

    /// A point on each handle for a person (or a test) to grab: the arrows' middles, the plane squares'
    /// centres, and points on the rings away from the arrows.
    pub fn grab_point(&self, handle: Handle) -> Vec3 {
        let c = self.center;
        match handle {
            Handle::Center => c,
            Handle::Axis(i) => c + axis(i) * (0.65 * ARROW * self.size),
            Handle::Plane(i) => {
                let mid = 0.5 * (PLANE.0 + PLANE.1) * self.size;
                c + (axis((i + 1) % 3) + axis((i + 2) % 3)) * mid
            }
            Handle::Ring(i) => {
                let (a, b) = (axis((i + 1) % 3), axis((i + 2) % 3));
                let angle = 0.3 * core::f64::consts::PI; // between the two arrows in the ring's plane
                c + (a * angle.cos() + b * angle.sin()) * (RING * self.size)
            }
        }
    }
}

/// A drag in progress: the handle, the goal when it began, and where on the handle it began.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drag {
    pub handle: Handle,
    start: Pose,
    anchor: Vec3,
    /// The view plane's normal for the centre (the pointer ray's direction when the drag began).
    normal: Vec3,
}

impl Drag {
    /// Starts dragging `handle` of a gizmo at `goal` with the pointer ray `ray`.
    pub fn begin(handle: Handle, goal: Pose, ray: &Ray) -> Option<Self> {
        let normal = ray.direction;
        let anchor = drag_point(handle, &goal.position, &normal, ray)?;
        Some(Self { handle, start: goal, anchor, normal })
    }

    /// The goal for the pointer ray `ray`: moved along the axis or in the plane, or turned about the
    /// ring's axis; `None` when the ray is parallel to the handle's line or plane.
    pub fn update(&self, ray: &Ray) -> Option<Pose> {
        let here = drag_point(self.handle, &self.start.position, &self.normal, ray)?;
        let (position, orientation) = match self.handle {
            Handle::Axis(_) | Handle::Plane(_) | Handle::Center => {
                (self.start.position + (here - self.anchor), self.start.orientation)
            }
            Handle::Ring(i) => {
                let (a, b) = (self.anchor - self.start.position, here - self.start.position);
                let angle = a.cross(&b).dot(&axis(i)).atan2(a.dot(&b));
                (
                    self.start.position,
                    UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_unchecked(axis(i)), angle)
                        * self.start.orientation,
                )
            }
        };
        Some(Pose { position, orientation })
    }
}

/// Where the pointer ray meets a handle's line (axis) or plane (plane handle, ring; the view plane of
/// normal `normal` for the centre).
fn drag_point(handle: Handle, center: &Vec3, normal: &Vec3, ray: &Ray) -> Option<Vec3> {
    match handle {
        Handle::Center => ray_plane(ray, center, normal).map(|(_, p)| p),
        Handle::Axis(i) => ray_line(ray, center, &axis(i)).map(|(_, s, _)| center + axis(i) * s),
        Handle::Plane(i) | Handle::Ring(i) => ray_plane(ray, center, &axis(i)).map(|(_, p)| p),
    }
}
