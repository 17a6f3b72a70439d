//! Vertex data: the unit cylinder every solid is drawn from, and the per-instance and per-line layouts.

use nalgebra::{Matrix3, Matrix4};
use puma_core::scene::{Color, Cylinder, Line};

/// One vertex of a mesh: position and normal in the solid's own frame.
#[derive(Clone, Copy, Debug)]
pub struct MeshVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
}

/// Segments around the unit cylinder.
const SEGMENTS: usize = 32;

/// The unit cylinder (radius 1, z from 0 to 1) with flat caps, as a triangle list.
pub fn unit_cylinder() -> Vec<MeshVertex> {
    let mut out = Vec::with_capacity(SEGMENTS * 12);
    let ring = |k: usize| {
        let a = core::f32::consts::TAU * k as f32 / SEGMENTS as f32;
        (a.cos(), a.sin())
    };
    for k in 0..SEGMENTS {
        let (c0, s0) = ring(k);
        let (c1, s1) = ring(k + 1);
        let side = |c: f32, s: f32, z: f32| MeshVertex { position: [c, s, z], normal: [c, s, 0.0] };
        out.extend([side(c0, s0, 0.0), side(c1, s1, 0.0), side(c1, s1, 1.0)]);
        out.extend([side(c0, s0, 0.0), side(c1, s1, 1.0), side(c0, s0, 1.0)]);
        let cap =
            |c: f32, s: f32, z: f32, nz: f32| MeshVertex { position: [c, s, z], normal: [0.0, 0.0, nz] };
        out.extend([cap(0.0, 0.0, 1.0, 1.0), cap(c0, s0, 1.0, 1.0), cap(c1, s1, 1.0, 1.0)]);
        out.extend([cap(0.0, 0.0, 0.0, -1.0), cap(c1, s1, 0.0, -1.0), cap(c0, s0, 0.0, -1.0)]);
    }
    out
}

/// One solid's per-instance data: base_from_solid with its scale, the normal matrix, and the colour.
#[derive(Clone, Copy, Debug, Default)]
pub struct SolidInstance {
    pub base_from_solid: [[f32; 4]; 4],
    pub normal_matrix: [[f32; 4]; 3],
    pub color: [f32; 4],
}

impl SolidInstance {
    /// The instance that draws `cylinder` from the unit cylinder.
    pub fn from_cylinder(cylinder: &Cylinder) -> Self {
        let frame = &cylinder.base_from_solid;
        let scale = Matrix3::from_diagonal(&nalgebra::Vector3::new(
            cylinder.radius,
            cylinder.radius,
            cylinder.length,
        ));
        let linear = frame.rotation * scale;
        let mut m = Matrix4::<f64>::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&linear);
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&frame.translation);
        // The inverse transpose of R·S is R·S⁻¹ (R orthonormal, S diagonal).
        let inverse_scale = Matrix3::from_diagonal(&nalgebra::Vector3::new(
            1.0 / cylinder.radius,
            1.0 / cylinder.radius,
            1.0 / cylinder.length,
        ));
        let normal = frame.rotation * inverse_scale;
        Self {
            base_from_solid: core::array::from_fn(|c| core::array::from_fn(|r| m[(r, c)] as f32)),
            normal_matrix: core::array::from_fn(|c| {
                [normal[(0, c)] as f32, normal[(1, c)] as f32, normal[(2, c)] as f32, 0.0]
            }),
            color: rgba(cylinder.color, 1.0),
        }
    }
}

impl SolidInstance {
    /// The same instance with opacity `alpha`.
    pub fn with_alpha(mut self, alpha: f32) -> Self {
        self.color[3] = alpha;
        self
    }
}

/// One end of a line segment.
#[derive(Clone, Copy, Debug, Default)]
pub struct LineVertex {
    pub position: [f32; 3],
    pub color: [f32; 4],
}

impl LineVertex {
    /// The two vertices of `line`.
    pub fn pair(line: &Line) -> [Self; 2] {
        let color = rgba(line.color, 1.0);
        let at = |p: &puma_core::Vec3| [p.x as f32, p.y as f32, p.z as f32];
        [Self { position: at(&line.from), color }, Self { position: at(&line.to), color }]
    }
}

fn rgba(c: Color, a: f32) -> [f32; 4] {
    [c[0], c[1], c[2], a]
}

/// Plain f32 records that flatten into a GPU buffer's scratch.
pub trait Floats {
    /// Appends this record's floats, in the layout the shader reads.
    fn push_floats(&self, out: &mut Vec<f32>);
}

impl Floats for MeshVertex {
    fn push_floats(&self, out: &mut Vec<f32>) {
        out.extend_from_slice(&self.position);
        out.extend_from_slice(&self.normal);
    }
}

impl Floats for SolidInstance {
    fn push_floats(&self, out: &mut Vec<f32>) {
        self.base_from_solid.iter().for_each(|c| out.extend_from_slice(c));
        self.normal_matrix.iter().for_each(|c| out.extend_from_slice(c));
        out.extend_from_slice(&self.color);
    }
}

impl Floats for LineVertex {
    fn push_floats(&self, out: &mut Vec<f32>) {
        out.extend_from_slice(&self.position);
        out.extend_from_slice(&self.color);
    }
}
