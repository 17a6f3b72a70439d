//! The page edge: boots the renderer on a canvas and runs the one-way frame loop. Pointer events arrive as
//! commands and are applied at the next frame, which then steps the lab, builds the scene and renders.
//! Nothing here runs on module load, so the same module also loads in Node (no `window` there).

use crate::api::lab::JsLab;
use crate::render::gpu::Gpu;
use crate::render::scene_renderer::SceneRenderer;
use js_sys::Object;
use puma_core::camera::{OrbitCamera, Ray};
use puma_core::control::Pose;
use puma_core::gizmo::{Gizmo, Handle};
use puma_core::math::{Joints, Vec3};
use puma_core::model::kinematics::Kinematics;
use puma_core::model::puma560::ready_pose;
use puma_core::model::workspace::reachable;
use puma_core::scene::{ArmSolids, GizmoView, Overlays, Scene};
use std::cell::Cell;
use std::collections::VecDeque;
use std::rc::Rc;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

mod input;
mod link;
pub mod panel;
mod phases;
pub mod plots;

use input::{Gesture, Input, Pointer};
use panel::{Command, Panel};
use phases::{PHASES, Phases};

/// Sends Rust panics to the browser console (once).
fn install_panic_hook() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        std::panic::set_hook(Box::new(|info| web_sys::console::error_1(&info.to_string().into())));
    });
}

/// The most real time one frame may simulate [s], so that a tab hidden for minutes does not run
/// thousands of ticks when it returns.
pub const MAX_FRAME_TIME: f64 = 0.1;
/// Drawing-buffer pixels per device pixel on a software rasteriser (SwiftShader, llvmpipe). Each pixel
/// there costs CPU time on the cores the page runs on; at 0.75 the frame's main-thread time (p95) roughly
/// halved headless, and the browser's upscaling softens the picture only slightly. GPUs draw at 1.
pub const SOFTWARE_RENDER_SCALE: f64 = 0.75;
/// Wrist-centre positions kept for the trail.
const TRAIL_LENGTH: usize = 600;
/// The trail records a point when the wrist has moved this far [m].
const TRAIL_STEP: f64 = 0.002;

#[wasm_bindgen]
extern "C" {
    /// `performance.now()` [ms].
    #[wasm_bindgen(js_namespace = performance)]
    fn now() -> f64;
}

/// The 3D view on one canvas: GPU context, renderer, camera, input state and the scene it draws.
#[wasm_bindgen]
#[derive(Debug)]
pub struct View {
    canvas: HtmlCanvasElement,
    gpu: Gpu,
    renderer: SceneRenderer,
    camera: OrbitCamera,
    scene: Scene,
    q: Joints,
    /// Simulated time owed to the lab from elapsed real time, below one tick [s].
    owed: f64,
    inputs: Vec<Input>,
    pointers: Vec<Pointer>,
    gesture: Gesture,
    hovered: Option<Handle>,
    /// The goal and whether the gizmo is shown, as of the last frame.
    goal: Pose,
    gizmo_shown: bool,
    trail: VecDeque<Vec3>,
    trail_buffer: Vec<Vec3>,
    last_time: f64,
    /// The lab panel, when the page has one (`#panel`).
    panel: Option<Panel>,
    paused: bool,
    /// Simulated seconds per real second.
    speed: f64,
    /// Simulated over real time, smoothed over frames.
    real_time_factor: f64,
    /// The canvas's CSS size, read once at the start of each frame, before the panel writes to the DOM:
    /// reading it after a write forces a synchronous layout, which cost more than the whole frame.
    size: (f64, f64),
    /// Drawing-buffer pixels per device pixel (below 1 on a software rasteriser).
    render_scale: f64,
    /// The shareable link's hash as last written (or restored), without `#`; `None` until the first frame
    /// has restored the page's own hash.
    hash: Option<String>,
    /// Set by the window's `hashchange` listener (the user edited the link).
    hash_changed: Rc<Cell<bool>>,
    _hash_listener: Option<Closure<dyn FnMut()>>,
    frames: u64,
    /// Main-thread time per phase over the last frames, for `frameBreakdown`.
    phases: Phases,
    /// Whether the pointer hovers over a grabbable link, and the cursor shown.
    over_arm: bool,
    cursor: &'static str,
    /// The A/B comparison arm (handling off), while it is switched on.
    comparison: Option<puma_core::comparison::Comparison>,
}

/// Starts the 3D view on `canvas` (WebGPU when available, WebGL2 otherwise).
#[wasm_bindgen]
pub async fn start(canvas: HtmlCanvasElement) -> Result<View, JsValue> {
    install_panic_hook();
    let size = css_size(&canvas);
    fit_drawing_buffer(&canvas, size, 1.0);
    let gpu = Gpu::new(canvas.clone()).await?;
    let render_scale = if gpu.software { SOFTWARE_RENDER_SCALE } else { 1.0 };
    let hash_changed = Rc::new(Cell::new(false));
    let hash_listener = web_sys::window().map(|window| {
        let flag = Rc::clone(&hash_changed);
        let listener = Closure::<dyn FnMut()>::new(move || flag.set(true));
        window.add_event_listener_with_callback("hashchange", listener.as_ref().unchecked_ref()).ok();
        listener
    });
    let renderer = SceneRenderer::new(&gpu);
    let q = ready_pose();
    Ok(View {
        canvas,
        gpu,
        renderer,
        camera: OrbitCamera::default(),
        scene: Scene::default(),
        q,
        owed: 0.0,
        inputs: Vec::with_capacity(64),
        pointers: Vec::with_capacity(4),
        gesture: Gesture::Idle,
        hovered: None,
        goal: Pose::of(&Kinematics::new(&q)),
        gizmo_shown: false,
        trail: VecDeque::with_capacity(TRAIL_LENGTH + 1),
        trail_buffer: Vec::with_capacity(TRAIL_LENGTH + 1),
        last_time: 0.0,
        panel: web_sys::window().and_then(|w| w.document()).and_then(|d| Panel::new(&d)),
        paused: false,
        speed: 1.0,
        real_time_factor: 1.0,
        size,
        render_scale,
        hash: None,
        hash_changed,
        _hash_listener: hash_listener,
        frames: 0,
        comparison: None,
        over_arm: false,
        cursor: "",
        phases: Phases::default(),
    })
}

/// The canvas's CSS size (at least one pixel each way).
fn css_size(canvas: &HtmlCanvasElement) -> (f64, f64) {
    (f64::from(canvas.client_width()).max(1.0), f64::from(canvas.client_height()).max(1.0))
}

/// Sizes the drawing buffer to the CSS size `(w, h)` times devicePixelRatio times `scale`; returns the new
/// size.
fn fit_drawing_buffer(canvas: &HtmlCanvasElement, (w, h): (f64, f64), scale: f64) -> (u32, u32) {
    let dpr = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio()) * scale;
    let width = ((w * dpr).round() as u32).max(1);
    let height = ((h * dpr).round() as u32).max(1);
    if canvas.width() != width || canvas.height() != height {
        canvas.set_width(width);
        canvas.set_height(height);
    }
    (width, height)
}

fn point(object: &Object, key: &str, xy: Option<[f64; 2]>) {
    let [x, y] = xy.unwrap_or([f64::NAN, f64::NAN]);
    crate::api::convert::set(object, key, &crate::api::convert::numbers([x, y].iter()));
}

impl View {
    fn css_size(&self) -> (f64, f64) {
        self.size
    }

    fn ray(&self, x: f64, y: f64) -> Ray {
        let (w, h) = self.css_size();
        self.camera.ray(x, y, w, h)
    }

    fn gizmo(&self) -> Gizmo {
        Gizmo::new(self.goal.position, self.camera.eye())
    }

    /// Takes the goal, and whether the gizmo shows (not in joint-space modes), from the lab.
    fn follow(&mut self, lab: &puma_core::lab::Lab) {
        self.goal = *lab.goal();
        self.gizmo_shown = !lab.mode().is_joint_space();
    }

    /// Applies what the panel's controls asked for since the last frame.
    fn apply_panel(&mut self, lab: &mut puma_core::lab::Lab) {
        let Some(panel) = self.panel.as_mut() else { return };
        for command in panel.take_commands() {
            match command {
                Command::Mode(mode) => lab.set_mode(mode),
                Command::Number(field, index, text) => panel.apply_number(lab, field, index, &text),
                Command::Flag(field, value) => panel.apply_flag(lab, field, value),
                Command::JointGoal(i, value) => {
                    let mut goal = *lab.joint_goal();
                    goal[i] = value;
                    let _ = lab.set_joint_goal(goal);
                }
                Command::Preset(name) => {
                    let _ = lab.load_preset(name);
                }
                Command::Reset => {
                    let _ = lab.reset(None);
                }
                Command::TogglePause => {
                    self.paused = !self.paused;
                    panel.set_paused(self.paused);
                }
                Command::Step => {
                    let _ = lab.step(1);
                }
                Command::Speed(speed) => {
                    self.speed = speed;
                    panel.set_speed(speed);
                }
                Command::ResetView => self.camera = OrbitCamera::default(),
                Command::Help(show) => panel.help(show),
                Command::TogglePanel => panel.toggle_panel(),
                Command::Compare(on) => {
                    let on = on.unwrap_or(self.comparison.is_none());
                    self.comparison = on.then(|| puma_core::comparison::Comparison::new(lab));
                    panel.set_comparing(on);
                }
            }
        }
    }

    /// Steps `lab` (and the comparison lab) by `elapsed` real seconds at the servo rate (at most
    /// `MAX_FRAME_TIME`, times the speed; nothing while paused); returns each joint's peak torque demand
    /// over the ticks run, so that a spike between two frames still shows on the panel's bars.
    fn step_lab(&mut self, lab: &mut puma_core::lab::Lab, elapsed: f64) -> Joints {
        let rate = lab.settings().servo_rate;
        let real = if elapsed.is_finite() { elapsed.clamp(0.0, MAX_FRAME_TIME) } else { 0.0 };
        if !self.paused {
            self.owed += real * self.speed;
        }
        let ticks = (self.owed * rate).floor();
        self.owed -= ticks / rate;
        // `ticks` ≤ MAX_FRAME_TIME · 4 (speed) · 10 kHz, far below the step limit.
        // Tick by tick, keeping each joint's peak torque demand over this frame for the panel's bars, so
        // that a spike between two frames still shows.
        let mut ran = 0u32;
        let mut peak = Joints::zeros();
        for _ in 0..ticks as u32 {
            if lab.step(1).unwrap_or(0) == 0 {
                break;
            }
            ran += 1;
            peak = peak.zip_map(lab.tau_commanded(), |p, t| if t.abs() > p.abs() { t } else { p });
        }
        if ran == 0 {
            peak = *lab.tau_commanded();
        }
        if let Some(b) = self.comparison.as_mut() {
            b.step(ran);
        }
        if elapsed > 0.0 && elapsed.is_finite() {
            let factor = f64::from(ran) / rate / elapsed;
            self.real_time_factor += 0.1 * (factor - self.real_time_factor);
        }
        peak
    }

    fn update_trail(&mut self, time: f64, wrist: Vec3) {
        if time < self.last_time {
            self.trail.clear(); // the lab was reset
        }
        self.last_time = time;
        if self.trail.back().is_none_or(|last| (last - wrist).norm() > TRAIL_STEP) {
            if self.trail.len() == TRAIL_LENGTH {
                self.trail.pop_front();
            }
            self.trail.push_back(wrist);
        }
    }
}

#[wasm_bindgen]
impl View {
    /// The backend in use: "webgpu" or "webgl2".
    #[wasm_bindgen(getter)]
    pub fn backend(&self) -> String {
        self.gpu.backend.into()
    }

    /// The adapter's name and type (and whether MSAA was left off for a software rasteriser).
    #[wasm_bindgen(getter)]
    pub fn adapter(&self) -> String {
        self.gpu.adapter.clone()
    }

    /// The MSAA sample count in use (4, or 1 where the format or a software rasteriser rules it out).
    #[wasm_bindgen(getter, js_name = sampleCount)]
    pub fn sample_count(&self) -> u32 {
        self.gpu.sample_count
    }

    /// Drawing-buffer pixels per device pixel: 1 on a GPU, `SOFTWARE_RENDER_SCALE` on a software
    /// rasteriser.
    #[wasm_bindgen(getter, js_name = renderScale)]
    pub fn render_scale(&self) -> f64 {
        self.render_scale
    }

    /// Sets the drawing-buffer pixels per device pixel (0.25 to 1), e.g. 1 for full-resolution screenshots
    /// on a software rasteriser.
    #[wasm_bindgen(js_name = setRenderScale)]
    pub fn set_render_scale(&mut self, scale: f64) -> Result<(), JsError> {
        puma_core::error::check_range("scale", None, scale, 0.25, 1.0)
            .map_err(|e| crate::api::convert::js_error("View.setRenderScale", &e))?;
        self.render_scale = scale;
        Ok(())
    }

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

    /// The wheel turned by `delta` (pixels; positive zooms out).
    pub fn wheel(&mut self, delta: f64) {
        if delta.is_finite() {
            self.inputs.push(Input::Wheel { delta });
        }
    }

    /// Puts the camera back where it started.
    #[wasm_bindgen(js_name = resetView)]
    pub fn reset_view(&mut self) {
        self.inputs.push(Input::ResetView);
    }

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
        let history = self.panel.as_ref().and_then(Panel::history).unwrap_or(&empty);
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

    /// The gizmo handle under the pointer (highlighted): "x", "y", "z", "rx", "ry", "rz", "yz", "zx",
    /// "xy", or "" for none; for tests and tools.
    #[wasm_bindgen(getter)]
    pub fn hovered(&self) -> String {
        match self.hovered {
            Some(Handle::Axis(i)) => ["x", "y", "z"][i],
            Some(Handle::Ring(i)) => ["rx", "ry", "rz"][i],
            Some(Handle::Plane(i)) => ["yz", "zx", "xy"][i],
            None => "",
        }
        .into()
    }

    /// The camera's distance from its target [m] (zoom), for tests and tools.
    #[wasm_bindgen(getter, js_name = cameraDistance)]
    pub fn camera_distance(&self) -> f64 {
        self.camera.distance
    }

    /// Where the frame's main-thread time goes, over the last frames: `{ sim, panel, scene, render }`, each
    /// `{ medianMs, p95Ms }` (sim: input, commands and the ticks; panel: its DOM and the plots; scene: the
    /// draw list; render: wgpu's prepare, encode, submit and present). For `cargo xtask bench`.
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

    /// The A/B comparison lab's state (singularity handling off), as `lab.state()`, or null when the
    /// comparison is off; for tests and tools.
    #[wasm_bindgen(js_name = comparisonState)]
    pub fn comparison_state(&self) -> JsValue {
        self.comparison.as_ref().map_or(JsValue::NULL, |b| crate::api::lab::state_object(b.lab()).into())
    }

    /// Where a base-frame point lands on the canvas, in CSS pixels `[x, y]` (for tests and tools).
    pub fn project(&self, p: JsValue) -> Result<js_sys::Array, JsError> {
        let p = crate::api::convert::read_array::<3>("p", &p)
            .map_err(|e| crate::api::convert::js_error("View.project", &e))?;
        let (w, h) = self.css_size();
        let [x, y] = self.camera.project(&Vec3::from(p), w, h).unwrap_or([f64::NAN, f64::NAN]);
        Ok(crate::api::convert::numbers([x, y].iter()))
    }

    /// One animation frame: applies the queued input, steps `lab` by `elapsed` real seconds at its servo
    /// rate (at most `MAX_FRAME_TIME`), builds the scene and draws it. Returns whether a frame was drawn.
    pub fn frame(&mut self, lab: &mut JsLab, elapsed: f64) -> bool {
        let lab = lab.core_mut();
        let t_start = now();
        self.size = css_size(&self.canvas);
        if let Some(panel) = self.panel.as_mut() {
            panel.measure();
        }
        self.sync_link(lab);
        // Input is picked against what the lab shows now (a script may have changed it since the last frame).
        self.follow(lab);
        self.apply_inputs(lab);
        self.apply_panel(lab);
        if let Some(b) = self.comparison.as_mut() {
            b.follow(lab);
        }
        let peak = self.step_lab(lab, elapsed);
        let t_sim = now();
        if let Some(panel) = self.panel.as_mut() {
            panel.update(lab, &peak, self.real_time_factor, self.comparison.as_ref().map(|b| b.lab()));
        }
        let t_panel = now();
        let state = lab.sim_state();
        self.q = state.q;
        let kin = Kinematics::new(&self.q);
        self.update_trail(state.time, kin.p_wrist_in_base());
        self.follow(lab);
        self.trail_buffer.clear();
        self.trail_buffer.extend(self.trail.iter().copied());
        let gizmo = self.gizmo_shown.then(|| GizmoView {
            goal: self.goal,
            gizmo: self.gizmo(),
            hovered: self.hovered,
            reachable: reachable(&self.goal.position),
        });
        let ghost = lab.mode().seeks_joint_goal().then(|| *lab.joint_goal());
        let comparison = self.comparison.as_ref().map(|b| b.lab().sim_state().q);
        let push = lab.push().map(|p| (p.point_in_base(&kin), p.target));
        let overlays =
            Overlays { gizmo, ghost, comparison, push, locks: lab.locks(), trail: &self.trail_buffer };
        self.scene.build_with(&kin, &overlays);
        let t_scene = now();
        let drew = self.draw();
        let t_end = now();
        self.phases.push([t_sim - t_start, t_panel - t_sim, t_scene - t_panel, t_end - t_scene]);
        drew
    }

    /// Draws the current scene again without stepping anything. Returns whether a frame was drawn.
    pub fn draw(&mut self) -> bool {
        let (width, height) = fit_drawing_buffer(&self.canvas, self.size, self.render_scale);
        self.gpu.resize(width, height);
        self.renderer.prepare(&self.gpu, &self.scene, &self.camera);
        self.renderer.render(&self.gpu)
    }
}
