//! PUMA Lab's browser edges over the pure core (`puma-core`): the JavaScript API (`api`), the wgpu
//! renderer (`render`) and the page (`page`). They read the core; the core never sees them.
//!
//! The page and the renderer exist only in a wasm32 build with a renderer feature (`render-webgpu` or
//! `render-webgl2`, Cargo.toml); without one the module is the JavaScript API alone, for Node, the grader
//! and the page's Workers. This is the one place that decides.

pub mod api;
#[cfg(all(target_arch = "wasm32", feature = "render"))]
pub mod page;
#[cfg(all(target_arch = "wasm32", feature = "render"))]
pub mod render;
