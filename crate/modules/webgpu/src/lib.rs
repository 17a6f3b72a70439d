//! The WebGPU page's module: `puma-lab` with the `render-webgpu` feature.
//!
//! Each wasm module that `cargo xtask build` makes is a crate of its own that links `puma-lab` (an rlib)
//! with one set of features. Its exports are puma-lab's `#[wasm_bindgen]` items. Being a crate of its
//! own gives the module a file name of its own, so the modules can share one cargo profile, and with it
//! every dependency compiled once (the proc macros, nalgebra, js-sys, puma-core), without overwriting each
//! other's `.wasm` and relinking on every build.

use puma_lab as _;
