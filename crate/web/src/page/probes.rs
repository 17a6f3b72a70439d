//! The test probes: what `window.labView.view` tells tests and tools about the view (the gizmo's handles,
//! the arm's link points, the plots' history, the hovered handle, the camera, where frame time goes, the
//! A/B arm's state, projecting a point). They read; they change nothing.

use super::View;
use super::phases::PHASES;
use js_sys::Object;
use puma_core::gizmo::Handle;
use puma_core::math::Vec3;
use puma_core::model::kinematics::Kinematics;
use puma_core::scene::ArmSolids;
use wasm_bindgen::prelude::*;

fn point(object: &Object, key: &str, xy: Option<[f64; 2]>) {
    let [x, y] = xy.unwrap_or([f64::NAN, f64::NAN]);
    crate::api::convert::set(object, key, &crate::api::convert::numbers([x, y].iter()));
}

#[wasm_bindgen]
impl View {
    /// The gizmo's grab points as canvas CSS pixels `{ center, x, y, z, rx, ry, rz, yz, zx, xy }` (the
    /// last three the plane handles), for the current camera (NaN when it is hidden).
    #[wasm_bindgen(js_name = gizmoHandles)]
    pub fn gizmo_handles(&self) -> Object {
        let (w, h) = self.css_size();
        let gizmo = self.gizmo();
        let shown = self.gizmo_shown;
        let at = |p: Vec3| if shown { self.camera.project(&p, w, h) } else { None };
        let out = Object::new();
        point(&out, "center", at(gizmo.center));
        for (i, name) in ["x", "y", "z"].into_iter().enumerate() {
            point(&out, name, at(gizmo.grab_point(Handle::Axis(i))));
        }
        for (i, name) in ["rx", "ry", "rz"].into_iter().enumerate() {
            point(&out, name, at(gizmo.grab_point(Handle::Ring(i))));
        }
        // The plane handles, named by the plane they move the goal in.
        for (i, name) in ["yz", "zx", "xy"].into_iter().enumerate() {
            point(&out, name, at(gizmo.grab_point(Handle::Plane(i))));
        }
        out
    }

    /// The arm's solids' midpoints as canvas CSS pixels `[x, y]`, for the current camera (pedestal, waist,
    /// shoulder, upper arm, elbow, forearm, wrist, flange); for tests and tools.
    #[wasm_bindgen(js_name = linkPoints)]
    pub fn link_points(&self) -> js_sys::Array {
        let (width, height) = self.css_size();
        let arm = ArmSolids::new(&Kinematics::new(&self.q));
        arm.all()
            .iter()
            .map(|solid| {
                let mid = (solid.start() + solid.end()) * 0.5;
                let [x, y] = self.camera.project(&mid, width, height).unwrap_or([f64::NAN, f64::NAN]);
                JsValue::from(crate::api::convert::numbers([x, y].iter()))
            })
            .collect()
    }

    /// The live plots' data over the last 10 s, as arrays per quantity: `{ time, torqueRatio (6 per
    /// sample, flat), positionError, orientationError, sigmaMin, locks: { head, elbow, wrist } }` (empty
    /// when the page has no panel); for tests and tools.
    #[wasm_bindgen(js_name = plotHistory)]
    pub fn plot_history(&self) -> Object {
        use crate::api::convert::{numbers, set};
        let out = Object::new();
        let empty = puma_core::plots::History::default();
        let history = if self.panel.is_some() { self.session.history() } else { &empty };
        let column = |f: &dyn Fn(&puma_core::plots::PlotSample) -> f64| {
            let values: Vec<f64> = history.samples().map(f).collect();
            numbers(values.iter())
        };
        set(&out, "time", &column(&|s| s.time));
        let ratios: Vec<f64> = history.samples().flat_map(|s| s.torque_ratio).collect();
        set(&out, "torqueRatio", &numbers(ratios.iter()));
        set(&out, "positionError", &column(&|s| s.position_error));
        set(&out, "orientationError", &column(&|s| s.orientation_error));
        set(&out, "sigmaMin", &column(&|s| s.sigma_min));
        let locks = Object::new();
        for (k, name) in ["head", "elbow", "wrist"].into_iter().enumerate() {
            let on: js_sys::Array = history.samples().map(|s| JsValue::from_bool(s.locks[k])).collect();
            set(&locks, name, &on);
        }
        set(&out, "locks", &locks);
        out
    }

    /// The gizmo handle under the pointer (highlighted): "center", "x", "y", "z", "rx", "ry", "rz", "yz",
    /// "zx", "xy", or "" for none; for tests and tools.
    #[wasm_bindgen(getter)]
    pub fn hovered(&self) -> String {
        match self.hovered {
            Some(Handle::Axis(i)) => ["x", "y", "z"][i],
            Some(Handle::Ring(i)) => ["rx", "ry", "rz"][i],
            Some(Handle::Plane(i)) => ["yz", "zx", "xy"][i],
            Some(Handle::Center) => "center",
            None => "",
        }
        .into()
    }

    /// The camera's distance from its target \[m\] (zoom), for tests and tools.
    #[wasm_bindgen(getter, js_name = cameraDistance)]
    pub fn camera_distance(&self) -> f64 {
        self.camera.distance
    }

    /// Where the frame's main-thread time goes, over the last frames: `{ input, sim, panel, plots, scene,
    /// render }` (`phases::PHASES`), each `{ medianMs, p95Ms }`. For `cargo xtask bench`.
    #[wasm_bindgen(js_name = frameBreakdown)]
    pub fn frame_breakdown(&self) -> Object {
        let out = Object::new();
        for (k, name) in PHASES.into_iter().enumerate() {
            let (median, p95) = self.phases.percentiles(k);
            let phase = Object::new();
            crate::api::convert::set(&phase, "medianMs", &median.into());
            crate::api::convert::set(&phase, "p95Ms", &p95.into());
            crate::api::convert::set(&out, name, &phase);
        }
        out
    }

    /// Frames drawn and presented, frames not drawn because the canvas showed them already (nothing in
    /// the scene, the camera or the canvas size changed), and animation frames left undrawn by the draw
    /// rate's cap (`maxDrawRate`): `{ presented, unchanged, paced }`.
    #[wasm_bindgen(js_name = renderCounts)]
    pub fn render_counts(&self) -> Object {
        let out = Object::new();
        crate::api::convert::set(&out, "presented", &(self.renderer.presented as f64).into());
        crate::api::convert::set(&out, "unchanged", &(self.renderer.unchanged_frames as f64).into());
        crate::api::convert::set(&out, "paced", &(self.paced as f64).into());
        out
    }

    /// The A/B comparison lab's state (singularity handling off), as `lab.state()`, or null when the
    /// comparison is off; for tests and tools.
    #[wasm_bindgen(js_name = comparisonState)]
    pub fn comparison_state(&self) -> JsValue {
        self.session.comparison().map_or(JsValue::NULL, |b| crate::api::lab::state_object(b).into())
    }

    /// Where a base-frame point lands on the canvas, in CSS pixels `[x, y]` (for tests and tools).
    pub fn project(&self, p: JsValue) -> Result<js_sys::Array, JsError> {
        let p = crate::api::convert::read_array::<3>("p", &p)
            .map_err(|e| crate::api::convert::js_error("View.project", &e))?;
        let (w, h) = self.css_size();
        let [x, y] = self.camera.project(&Vec3::from(p), w, h).unwrap_or([f64::NAN, f64::NAN]);
        Ok(crate::api::convert::numbers([x, y].iter()))
    }
}
