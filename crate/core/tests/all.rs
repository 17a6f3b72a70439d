//! Every integration test of the core in one binary (natively and in wasm): one link and, in wasm, one
//! start of `wasm-bindgen-test-runner` instead of one per file. Each file stays where it is, with its own
//! `mod common;`, and is compiled here as a module. `no_allocation.rs` keeps its own binary: its counting
//! global allocator would see the other tests' allocations. Cargo.toml sets `autotests = false`, so a new
//! test file must be listed here (or as its own `[[test]]`); the last test below fails when one is not.

// Each file declares `mod common;` itself (it compiles the same on its own), so the helpers are loaded once
// per module here.
#![allow(clippy::duplicate_mod)]

#[path = "closed_form_dynamics.rs"]
mod closed_form_dynamics;
#[path = "comparison.rs"]
mod comparison;
#[path = "custom_handler.rs"]
mod custom_handler;
#[path = "decimal.rs"]
mod decimal;
#[path = "dynamics_identities.rs"]
mod dynamics_identities;
#[path = "error_messages.rs"]
mod error_messages;
#[path = "explain.rs"]
mod explain;
#[path = "gizmo.rs"]
mod gizmo;
#[path = "grading.rs"]
mod grading;
#[path = "in_band_goals.rs"]
mod in_band_goals;
#[path = "inverse_kinematics.rs"]
mod inverse_kinematics;
#[path = "kinematics.rs"]
mod kinematics;
#[path = "lab_fuzz.rs"]
mod lab_fuzz;
#[path = "modes.rs"]
mod modes;
#[path = "op_dynamics.rs"]
mod op_dynamics;
#[path = "plots.rs"]
mod plots;
#[path = "pseudo_inverse.rs"]
mod pseudo_inverse;
#[path = "push.rs"]
mod push;
#[path = "reference_trajectory.rs"]
mod reference_trajectory;
#[path = "sanity_table.rs"]
mod sanity_table;
#[path = "scene.rs"]
mod scene;
#[path = "session.rs"]
mod session;
#[path = "settings_table.rs"]
mod settings_table;
#[path = "share.rs"]
mod share;
#[path = "simulator.rs"]
mod simulator;
#[path = "sin_cos.rs"]
mod sin_cos;
#[path = "singularities.rs"]
mod singularities;
#[path = "singularity_handling.rs"]
mod singularity_handling;
#[path = "stability.rs"]
mod stability;
#[path = "student_handlers.rs"]
mod student_handlers;

/// Every `tests/*.rs` is compiled: a module above or a `[[test]]` of its own in Cargo.toml.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn every_test_file_is_compiled() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let here = include_str!("all.rs");
    let manifest = std::fs::read_to_string(dir.join("Cargo.toml")).expect("crate/core/Cargo.toml");
    let mut forgotten = Vec::new();
    for entry in std::fs::read_dir(dir.join("tests")).expect("crate/core/tests") {
        let name = entry.expect("a directory entry").file_name().to_string_lossy().into_owned();
        let Some(module) = name.strip_suffix(".rs") else { continue };
        let listed = here.contains(&format!("#[path = \"{name}\"]\nmod {module};"))
            || manifest.contains(&format!("path = \"tests/{name}\""));
        if !listed {
            forgotten.push(name);
        }
    }
    assert!(
        forgotten.is_empty(),
        "crate/core/tests/{forgotten:?} would never run: add `#[path = \"NAME.rs\"] mod NAME;` to tests/all.rs \
         (or a [[test]] to crate/core/Cargo.toml)"
    );
}
