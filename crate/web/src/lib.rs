//! PUMA Lab's browser edges over the pure core (`puma-core`): the JavaScript API (`api`), the wgpu
//! renderer (`render`) and the page (`page`). They read the core; the core never sees them.

pub mod api;
#[cfg(target_arch = "wasm32")]
pub mod page;
#[cfg(target_arch = "wasm32")]
pub mod render;
