//! Pointer input: each DOM event becomes an `Input`, and the frame applies them in order: picking the gizmo
//! or a link, orbiting, panning, pinching (the camera), and dragging the goal and pushing the arm (commands
//! for the session).

use super::View;
use puma_core::camera::{OrbitCamera, Ray};
use puma_core::gizmo::Drag;
use puma_core::math::Vec3;
use puma_core::model::kinematics::Kinematics;
use puma_core::push::Push;
use puma_core::scene::ArmSolids;
use puma_core::session::Command;
use wasm_bindgen::prelude::*;

/// One pointer event, in canvas CSS pixels.
#[derive(Clone, Copy, Debug)]
pub(super) enum Input {
    Down {
        id: i32,
        x: f64,
        y: f64,
        button: i16,
        shift: bool,
    },
    Move {
        id: i32,
        x: f64,
        y: f64,
    },
    Up {
        id: i32,
    },
    /// The wheel, with the pointer's canvas position when known.
    Wheel {
        delta: f64,
        at: Option<(f64, f64)>,
    },
    ResetView,
}

/// What the pointers are doing.
#[derive(Clone, Copy, Debug)]
pub(super) enum Gesture {
    Idle,
    Orbit,
    Pan,
    Drag(Drag),
    /// Pushing the arm: the grabbed link and point (in its frame), and the camera-facing plane through
    /// the grab point in which the pointer moves the spring's end.
    Push {
        link: usize,
        point: Vec3,
        plane_point: Vec3,
        plane_normal: Vec3,
    },
    Pinch {
        start_gap: f64,
        start_distance: f64,
    },
}

/// A pointer that is down.
#[derive(Clone, Copy, Debug)]
pub(super) struct Pointer {
    id: i32,
    x: f64,
    y: f64,
}

/// The DOM's pointer events, queued for the next frame (`main.js` forwards them).
#[wasm_bindgen]
impl View {
    /// A pointer went down at canvas CSS pixel (x, y) with `button` (0 left, 2 right), shift held or not.
    #[wasm_bindgen(js_name = pointerDown)]
    pub fn pointer_down(&mut self, id: i32, x: f64, y: f64, button: i16, shift: bool) {
        self.inputs.push(Input::Down { id, x, y, button, shift });
    }

    /// A pointer moved to canvas CSS pixel (x, y).
    #[wasm_bindgen(js_name = pointerMove)]
    pub fn pointer_move(&mut self, id: i32, x: f64, y: f64) {
        self.inputs.push(Input::Move { id, x, y });
    }

    /// A pointer went up (or was cancelled).
    #[wasm_bindgen(js_name = pointerUp)]
    pub fn pointer_up(&mut self, id: i32) {
        self.inputs.push(Input::Up { id });
    }

    /// The wheel turned by `delta` (pixels; positive zooms out), zooming toward the view's middle.
    pub fn wheel(&mut self, delta: f64) {
        if delta.is_finite() {
            self.inputs.push(Input::Wheel { delta, at: None });
        }
    }

    /// The wheel turned by `delta` (pixels; positive zooms out) with the pointer at canvas CSS pixel
    /// (x, y): the zoom goes toward what is under the pointer.
    #[wasm_bindgen(js_name = wheelAt)]
    pub fn wheel_at(&mut self, delta: f64, x: f64, y: f64) {
        if delta.is_finite() && x.is_finite() && y.is_finite() {
            self.inputs.push(Input::Wheel { delta, at: Some((x, y)) });
        }
    }

    /// Puts the camera back where it started.
    #[wasm_bindgen(js_name = resetView)]
    pub fn reset_view(&mut self) {
        self.inputs.push(Input::ResetView);
    }
}

impl View {
    /// Applies the pointer input queued since the last frame, in order.
    pub(super) fn apply_inputs(&mut self) {
        let inputs = std::mem::take(&mut self.inputs);
        for input in &inputs {
            self.apply(*input);
        }
        self.inputs = inputs;
        self.inputs.clear();
    }

    fn apply(&mut self, input: Input) {
        match input {
            Input::Down { id, x, y, button, shift } => {
                self.pointers.retain(|p| p.id != id);
                self.pointers.push(Pointer { id, x, y });
                if self.pointers.len() == 2 {
                    let gap = self.pointer_gap();
                    self.gesture =
                        Gesture::Pinch { start_gap: gap.max(1.0), start_distance: self.camera.distance };
                    return;
                }
                let handle = if self.gizmo_shown && button == 0 && !shift {
                    self.gizmo().pick(&self.ray(x, y))
                } else {
                    None
                };
                let ray = self.ray(x, y);
                self.gesture = match handle.and_then(|h| Drag::begin(h, *self.session.lab().goal(), &ray)) {
                    Some(drag) => Gesture::Drag(drag),
                    None if button == 2 || shift => Gesture::Pan,
                    // A link under the pointer is grabbed with the push spring; empty space orbits.
                    None => match (button == 0).then(|| self.arm_under(&ray)).flatten() {
                        Some((link, hit)) => {
                            let kin = Kinematics::new(&self.q);
                            let point = kin.base_from_link[link - 1].inverse_apply(&hit);
                            let push = Push { link, point, target: hit };
                            let _ = self.session.apply(Command::SetPush(Some(push)));
                            Gesture::Push { link, point, plane_point: hit, plane_normal: -ray.direction }
                        }
                        None => Gesture::Orbit,
                    },
                };
                self.set_cursor();
            }
            Input::Move { id, x, y } => {
                let Some(index) = self.pointers.iter().position(|p| p.id == id) else {
                    // A hover: highlight the handle under the pointer; show whether a link can be grabbed.
                    let ray = self.ray(x, y);
                    self.hovered = if self.gizmo_shown { self.gizmo().pick(&ray) } else { None };
                    self.over_arm = self.hovered.is_none() && self.arm_under(&ray).is_some();
                    self.set_cursor();
                    return;
                };
                let (dx, dy) = (x - self.pointers[index].x, y - self.pointers[index].y);
                self.pointers[index] = Pointer { id, x, y };
                match self.gesture {
                    Gesture::Orbit => self.camera.orbit(dx, dy),
                    Gesture::Pan => self.camera.pan(dx, dy, self.css_size().1),
                    Gesture::Drag(drag) => {
                        // A goal outside the accepted box is refused; the goal stays where it was.
                        if let Some(goal) = drag.update(&self.ray(x, y))
                            && self.session.apply(Command::SetGoal(goal)).is_ok()
                        {
                            self.goal = goal;
                        }
                        self.hovered = Some(drag.handle);
                    }
                    Gesture::Push { link, point, plane_point, plane_normal } => {
                        let ray = self.ray(x, y);
                        let along = ray.direction.dot(&plane_normal);
                        if along.abs() > 1e-9 {
                            let target = ray.at((plane_point - ray.origin).dot(&plane_normal) / along);
                            if let Ok(push) = Push::new(link as f64, point, target) {
                                let _ = self.session.apply(Command::SetPush(Some(push)));
                            }
                        }
                    }
                    Gesture::Pinch { start_gap, start_distance } => {
                        self.camera.distance = start_distance;
                        self.camera.zoom(start_gap / self.pointer_gap().max(1.0));
                    }
                    Gesture::Idle => {}
                }
            }
            Input::Up { id } => {
                self.pointers.retain(|p| p.id != id);
                if matches!(self.gesture, Gesture::Push { .. }) {
                    let _ = self.session.apply(Command::SetPush(None));
                }
                self.gesture = Gesture::Idle;
                self.set_cursor();
            }
            Input::Wheel { delta, at: None } => self.camera.zoom((delta * 0.001).exp()),
            Input::Wheel { delta, at: Some((x, y)) } => {
                let ray = self.ray(x, y);
                self.camera.zoom_toward((delta * 0.001).exp(), &ray);
            }
            Input::ResetView => self.camera = OrbitCamera::default(),
        }
    }

    /// The link under `ray` (1 to 6) and the point hit, in the base frame.
    fn arm_under(&self, ray: &Ray) -> Option<(usize, Vec3)> {
        ArmSolids::new(&Kinematics::new(&self.q)).pick(ray).map(|(link, hit, _)| (link, hit))
    }

    /// The canvas cursor: a hand over a grabbable link, closed while pushing; a pointer over a gizmo handle.
    fn set_cursor(&mut self) {
        let cursor = match self.gesture {
            Gesture::Push { .. } => "grabbing",
            Gesture::Drag(_) => "move",
            _ if self.hovered.is_some() => "pointer",
            _ if self.over_arm => "grab",
            _ => "",
        };
        if cursor != self.cursor {
            self.canvas.style().set_property("cursor", cursor).ok();
            self.cursor = cursor;
        }
    }

    fn pointer_gap(&self) -> f64 {
        match self.pointers.as_slice() {
            [a, b, ..] => (a.x - b.x).hypot(a.y - b.y),
            _ => 0.0,
        }
    }
}
