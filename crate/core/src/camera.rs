//! The orbit camera: where the eye is and the view-projection matrix (pure, f64; the GPU gets f32).

use crate::math::Vec3;
use nalgebra::{Matrix4, Point3, Vector4};

/// A camera orbiting a target point, z up (the base frame's z0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// The point looked at, in the base frame \[m\].
    pub target: Vec3,
    /// Azimuth of the eye about z0, from +x0 \[rad\].
    pub yaw: f64,
    /// Elevation of the eye above the target's horizontal plane \[rad\], within ±89°.
    pub pitch: f64,
    /// Distance from the target to the eye \[m\].
    pub distance: f64,
    /// Vertical field of view \[rad\].
    pub fov_y: f64,
}

impl Default for OrbitCamera {
    /// A three-quarter view of the whole arm and its pedestal.
    fn default() -> Self {
        Self { target: Vec3::new(0.1, 0.05, 0.12), yaw: 0.65, pitch: 0.3, distance: 2.9, fov_y: 0.75 }
    }
}

/// Near and far clipping distances [m].
const NEAR: f64 = 0.05;
const FAR: f64 = 50.0;

impl OrbitCamera {
    /// The eye position in the base frame \[m\].
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(cp * cy, cp * sy, sp)
    }

    /// The view matrix (base frame to camera frame, right-handed, camera looking along −z).
    pub fn view(&self) -> Matrix4<f64> {
        Matrix4::look_at_rh(&Point3::from(self.eye()), &Point3::from(self.target), &Vec3::z())
    }

    /// A perspective projection with depth mapped to [0, 1] (wgpu's clip space) for `aspect` = w / h.
    pub fn projection(&self, aspect: f64) -> Matrix4<f64> {
        let f = 1.0 / (0.5 * self.fov_y).tan();
        let mut m = Matrix4::zeros();
        m[(0, 0)] = f / aspect;
        m[(1, 1)] = f;
        m[(2, 2)] = FAR / (NEAR - FAR);
        m[(2, 3)] = NEAR * FAR / (NEAR - FAR);
        m[(3, 2)] = -1.0;
        m
    }

    /// Projection times view.
    pub fn view_projection(&self, aspect: f64) -> Matrix4<f64> {
        self.projection(aspect) * self.view()
    }

    /// Where a base-frame point lands in a `width` × `height` viewport, in pixels from the top-left,
    /// or `None` when it is behind the eye.
    pub fn project(&self, p_in_base: &Vec3, width: f64, height: f64) -> Option<[f64; 2]> {
        let clip =
            self.view_projection(width / height) * Vector4::new(p_in_base.x, p_in_base.y, p_in_base.z, 1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let (x, y) = (clip.x / clip.w, clip.y / clip.w);
        Some([(x + 1.0) * 0.5 * width, (1.0 - y) * 0.5 * height])
    }
}

/// A ray in the base frame: origin and unit direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: Vec3,
    pub direction: Vec3,
}

impl Ray {
    /// The point at distance `t` along the ray.
    pub fn at(&self, t: f64) -> Vec3 {
        self.origin + self.direction * t
    }
}

/// The pitch range of the orbit (just short of straight up or down) [rad].
const MAX_PITCH: f64 = 1.5;
/// Orbit speed [rad per pixel dragged].
const ORBIT_PER_PIXEL: f64 = 0.008;

impl OrbitCamera {
    /// The camera's right, up and forward axes in the base frame.
    fn axes(&self) -> (Vec3, Vec3, Vec3) {
        let forward = (self.target - self.eye()).normalize();
        let right = forward.cross(&Vec3::z()).normalize();
        (right, right.cross(&forward), forward)
    }

    /// Orbits by a pointer drag of (dx, dy) pixels: right drags turn the view about z0, down drags tilt it.
    pub fn orbit(&mut self, dx: f64, dy: f64) {
        self.yaw -= dx * ORBIT_PER_PIXEL;
        self.pitch = (self.pitch + dy * ORBIT_PER_PIXEL).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Pans by a drag of (dx, dy) pixels in a viewport `height` pixels tall: the target follows the pointer.
    pub fn pan(&mut self, dx: f64, dy: f64, height: f64) {
        let (right, up, _) = self.axes();
        let meters_per_pixel = 2.0 * self.distance * (0.5 * self.fov_y).tan() / height.max(1.0);
        self.target += (-right * dx + up * dy) * meters_per_pixel;
    }

    /// Zooms by `factor` (> 1 moves away), within 0.3 m and 20 m.
    pub fn zoom(&mut self, factor: f64) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance * factor).clamp(0.3, 20.0);
        }
    }

    /// Zooms by `factor` (> 1 moves away, within 0.3 m and 20 m) toward the point where `ray` (the
    /// pointer's) meets the plane through the target facing the camera: that point stays under the pointer.
    pub fn zoom_toward(&mut self, factor: f64, ray: &Ray) {
        let before = self.distance;
        self.zoom(factor);
        let (_, _, forward) = self.axes();
        let along = ray.direction.dot(&forward);
        if along > 1e-6 {
            let point = ray.at((self.target - ray.origin).dot(&forward) / along);
            // Eye and target scale about `point` by the same factor, so `point` stays on the ray.
            self.target = point + (self.target - point) * (self.distance / before);
        }
    }

    /// The ray from the eye through pixel (x, y) of a `width` × `height` viewport (top-left origin).
    pub fn ray(&self, x: f64, y: f64, width: f64, height: f64) -> Ray {
        let (right, up, forward) = self.axes();
        let tan = (0.5 * self.fov_y).tan();
        let aspect = width / height.max(1.0);
        let ndc_x = 2.0 * x / width.max(1.0) - 1.0;
        let ndc_y = 1.0 - 2.0 * y / height.max(1.0);
        let direction = (forward + right * (ndc_x * tan * aspect) + up * (ndc_y * tan)).normalize();
        Ray { origin: self.eye(), direction }
    }
}
