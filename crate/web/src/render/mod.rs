//! The wgpu renderer: an edge that turns the core's abstract scene into pixels (WebGPU or WebGL2).

pub mod gpu;
pub mod mesh;
pub mod scene_renderer;
