//! The page edge: boots the renderer on a canvas and runs the one-way frame loop: DOM events (pointer,
//! panel, keys, the link) become commands for the `Session`, which steps the lab by the clock; then the
//! scene is built from the session and rendered, and the panel reads the session back. Test probes
//! (`window.labView` hooks) are in `probes.rs`. Nothing here runs on module load, so the same module also
//! loads in Node (no `window` there).

use crate::api::lab::JsLab;
use crate::render::gpu::Gpu;
use crate::render::scene_renderer::SceneRenderer;
use puma_core::camera::{OrbitCamera, Ray};
use puma_core::control::Pose;
use puma_core::gizmo::{Gizmo, Handle};
use puma_core::lab::Lab;
use puma_core::math::{Joints, Vec3};
use puma_core::model::kinematics::Kinematics;
use puma_core::model::workspace::reachable;
use puma_core::scene::{GizmoView, Overlays, Scene};
use puma_core::session::{Command, DrawPacer, Session, UNCAPPED_DRAW_RATE};
use puma_core::settings::Settings;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

mod input;
mod link;
pub mod panel;
mod phases;
pub mod plots;
mod probes;

use input::{Gesture, Input, Pointer};
use panel::{Emitted, Panel};
use phases::Phases;

/// Sends Rust panics to the browser console (once).
fn install_panic_hook() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        std::panic::set_hook(Box::new(|info| web_sys::console::error_1(&info.to_string().into())));
    });
}

/// Drawing-buffer pixels per device pixel on a software rasteriser (SwiftShader, llvmpipe). Each pixel
/// there costs CPU time on the cores the page runs on; at 0.75 the frame's main-thread time (p95) roughly
/// halved headless, and the browser's upscaling softens the picture only slightly. GPUs draw at 1.
pub const SOFTWARE_RENDER_SCALE: f64 = 0.75;

/// Frames drawn per second at most on a software rasteriser. There a drawn frame costs the CPU the
/// simulation and the browser share: the rasteriser's threads, the compositor reading the WebGL canvas
/// back, and the main thread waiting for it. Headless on two cores, a page with the arm moving kept 1.54
/// cores busy drawing every frame (about 60 a second) and 1.23 at 30, and a script's round trip to the
/// page took 27 ms instead of 7. The simulation, the panel and the input still run every animation frame;
/// only the drawing is paced. GPUs draw every animation frame (`UNCAPPED_DRAW_RATE`).
pub const SOFTWARE_MAX_DRAW_RATE: f64 = 30.0;

#[wasm_bindgen]
extern "C" {
    /// `performance.now()` [ms].
    #[wasm_bindgen(js_namespace = performance)]
    fn now() -> f64;
    /// `performance.mark(name)`: the boot's steps, for the frame bench's first-frame figure.
    #[wasm_bindgen(js_namespace = performance)]
    fn mark(name: &str);
}

/// The 3D view on one canvas: GPU context, renderer, camera, input state, the session it shows and the
/// scene it draws.
#[wasm_bindgen]
#[derive(Debug)]
pub struct View {
    canvas: HtmlCanvasElement,
    gpu: Gpu,
    renderer: SceneRenderer,
    camera: OrbitCamera,
    scene: Scene,
    /// The lab (swapped in from `window.lab` for each frame), its clock, trail, history and comparison.
    session: Session,
    /// `window.lab`'s count of resets made by scripts, as of the last frame.
    script_resets: u64,
    /// The joint angles drawn (as of the last frame).
    q: Joints,
    inputs: Vec<Input>,
    pointers: Vec<Pointer>,
    gesture: Gesture,
    hovered: Option<Handle>,
    /// The goal and whether the gizmo is shown, as of the last frame.
    goal: Pose,
    gizmo_shown: bool,
    /// The session's trail, contiguous for the scene.
    trail_buffer: Vec<Vec3>,
    /// The lab panel, when the page has one (`#panel`).
    panel: Option<Panel>,
    /// The canvas's CSS size, read once at the start of each frame, before the panel writes to the DOM:
    /// reading it after a write forces a synchronous layout, which cost more than the whole frame.
    size: (f64, f64),
    /// Drawing-buffer pixels per device pixel (below 1 on a software rasteriser).
    render_scale: f64,
    /// Frames drawn per second at most (`SOFTWARE_MAX_DRAW_RATE` on a software rasteriser), its pacing,
    /// and the frames the cap left undrawn.
    max_draw_rate: f64,
    pacer: DrawPacer,
    paced: u64,
    /// The shareable link's hash as last written (or restored), without `#`; `None` until the first frame
    /// has restored the page's own hash.
    hash: Option<String>,
    /// `location.hash` as it read right after the page last wrote or restored it: any other value is an
    /// edit by the user (`link.rs`).
    hash_seen: Option<String>,
    frames: u64,
    /// Main-thread time per phase over the last frames, for `frameBreakdown`.
    phases: Phases,
    /// Set by the GPU device's lost callback (WebGPU): why the device was lost.
    device_lost: std::sync::Arc<std::sync::Mutex<Option<String>>>,
    /// Whether the pointer hovers over a grabbable link, and the cursor shown.
    over_arm: bool,
    cursor: &'static str,
}

/// Starts the 3D view on `canvas` (WebGPU when available, WebGL2 otherwise).
#[wasm_bindgen]
pub async fn start(canvas: HtmlCanvasElement) -> Result<View, JsValue> {
    install_panic_hook();
    let size = css_size(&canvas);
    fit_drawing_buffer(&canvas, size, 1.0);
    let gpu = Gpu::new(canvas.clone()).await?;
    mark("puma:device");
    let render_scale = if gpu.software { SOFTWARE_RENDER_SCALE } else { 1.0 };
    let max_draw_rate = if gpu.software { SOFTWARE_MAX_DRAW_RATE } else { UNCAPPED_DRAW_RATE };
    // The page's frame loop reads `lost` after each frame and stops with a message.
    let device_lost = std::sync::Arc::new(std::sync::Mutex::new(None));
    let lost = std::sync::Arc::clone(&device_lost);
    gpu.device.set_device_lost_callback(move |reason, message| {
        if let Ok(mut lost) = lost.lock() {
            *lost = Some(format!("{reason:?}: {message}"));
        }
    });
    let renderer = SceneRenderer::new(&gpu);
    mark("puma:pipelines");
    // A stand-in until the first frame swaps in `window.lab`.
    let session = Session::new(Lab::new(Settings::default()).map_err(|e| JsValue::from_str(&e.to_string()))?);
    let q = session.lab().sim_state().q;
    let panel = web_sys::window().and_then(|w| w.document()).and_then(|d| Panel::new(&d));
    mark("puma:panel");
    Ok(View {
        canvas,
        gpu,
        renderer,
        camera: OrbitCamera::default(),
        scene: Scene::default(),
        session,
        script_resets: 0,
        q,
        inputs: Vec::with_capacity(64),
        pointers: Vec::with_capacity(4),
        gesture: Gesture::Idle,
        hovered: None,
        goal: Pose::of(&Kinematics::new(&q)),
        gizmo_shown: false,
        trail_buffer: Vec::with_capacity(puma_core::session::TRAIL_LENGTH + 1),
        panel,
        size,
        render_scale,
        max_draw_rate,
        pacer: DrawPacer::new(),
        paced: 0,
        hash: None,
        hash_seen: None,
        frames: 0,
        device_lost,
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

    /// Takes the goal, and whether the gizmo shows, from the lab: only in the modes that steer to it
    /// (ngoto, goto, track); the holds, the joint modes and float ignore it, so it is hidden there.
    fn follow(&mut self) {
        let lab = self.session.lab();
        self.goal = *lab.goal();
        self.gizmo_shown = lab.mode().seeks_goal();
    }

    /// Applies what the panel's controls asked for since the last frame, each intent read against the
    /// session as the ones before it left it.
    fn apply_panel(&mut self) {
        let Some(panel) = self.panel.as_mut() else { return };
        for intent in panel.take_intents() {
            match panel.command(intent, &self.session) {
                Some(Emitted::Session(command)) => {
                    // A refused command (a step after divergence, a speed out of range) changes nothing.
                    let _ = self.session.apply(command);
                }
                Some(Emitted::Settings { settings, reason }) => {
                    let result =
                        self.session.apply(Command::SetSettings(settings)).map_err(|e| e.to_string());
                    panel.settings_applied(reason, result, self.session.lab().settings());
                }
                Some(Emitted::Goal(goal)) => {
                    let result = self.session.apply(Command::SetGoal(goal)).map_err(|e| e.to_string());
                    panel.goal_applied(result, self.session.lab().goal());
                }
                Some(Emitted::ResetView) => self.camera = OrbitCamera::default(),
                Some(Emitted::ShareMoment) => {
                    let _ = self.session.apply(Command::Pause(Some(true)));
                    panel.moment_shared(&link::moment_url(&self.session));
                }
                None => {}
            }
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

    /// Why the GPU device was lost (WebGPU's `device.lost`), or undefined while it is not.
    #[wasm_bindgen(getter)]
    pub fn lost(&self) -> Option<String> {
        self.device_lost.lock().ok().and_then(|lost| lost.clone())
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

    /// Frames drawn per second at most: `SOFTWARE_MAX_DRAW_RATE` (30) on a software rasteriser,
    /// `UNCAPPED_DRAW_RATE` (1000: every animation frame) on a GPU. The simulation and the panel run every
    /// animation frame whatever the cap.
    #[wasm_bindgen(getter, js_name = maxDrawRate)]
    pub fn max_draw_rate(&self) -> f64 {
        self.max_draw_rate
    }

    /// Sets the frames drawn per second at most (1 to 1000; 1000 draws every animation frame).
    #[wasm_bindgen(js_name = setMaxDrawRate)]
    pub fn set_max_draw_rate(&mut self, rate: f64) -> Result<(), JsError> {
        puma_core::error::check_range("rate", None, rate, 1.0, UNCAPPED_DRAW_RATE)
            .map_err(|e| crate::api::convert::js_error("View.setMaxDrawRate", &e))?;
        self.max_draw_rate = rate;
        Ok(())
    }

    /// One animation frame: applies the queued input, steps `lab` by `elapsed` real seconds at its servo
    /// rate (at most `session::MAX_FRAME_TIME`), builds the scene and draws it when a draw is due
    /// (`maxDrawRate`). Returns whether a frame was drawn.
    pub fn frame(&mut self, lab: &mut JsLab, elapsed: f64) -> bool {
        let t_start = now();
        // `window.lab` holds the lab between frames, so that scripts drive the lab the page shows; the
        // session runs it for the frame and hands it back at the end. A script's reset meanwhile is counted
        // from the wrapper's own count, not guessed from time.
        self.session.swap_lab(lab.core_mut());
        if lab.resets() != self.script_resets {
            self.script_resets = lab.resets();
            self.session.reset_outside();
        }
        let drew = self.run_frame(elapsed, t_start);
        self.session.swap_lab(lab.core_mut());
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

impl View {
    /// The frame with the session holding the lab: commands, ticks, panel, scene, render.
    fn run_frame(&mut self, elapsed: f64, t_start: f64) -> bool {
        self.size = css_size(&self.canvas);
        if let Some(panel) = self.panel.as_mut() {
            panel.measure();
        }
        self.sync_link();
        // Input is picked against what the lab shows now (a script may have changed it since the last frame).
        self.follow();
        self.apply_inputs();
        self.apply_panel();
        let t_input = now();
        self.session.advance(elapsed);
        let t_sim = now();
        if let Some(panel) = self.panel.as_mut() {
            panel.update(&self.session);
        }
        let t_panel = now();
        if let Some(panel) = self.panel.as_mut() {
            panel.draw_plots(&self.session);
        }
        let t_plots = now();
        self.q = self.session.lab().sim_state().q;
        let kin = Kinematics::new(&self.q);
        self.follow();
        let lab = self.session.lab();
        self.trail_buffer.clear();
        self.trail_buffer.extend(self.session.trail().copied());
        let gizmo = self.gizmo_shown.then(|| GizmoView {
            goal: self.goal,
            gizmo: self.gizmo(),
            hovered: self.hovered,
            reachable: reachable(&self.goal.position),
        });
        let ghost = lab.mode().seeks_joint_goal().then(|| *lab.joint_goal());
        let comparison = self.session.comparison().map(|b| b.sim_state().q);
        let push = lab.push().map(|p| (p.point_in_base(&kin), p.target));
        let overlays =
            Overlays { gizmo, ghost, comparison, push, locks: lab.locks(), trail: &self.trail_buffer };
        self.scene.build_with(&kin, &overlays);
        let t_scene = now();
        let drew = if self.pacer.due(t_start, self.max_draw_rate) {
            let presented = self.renderer.presented;
            let drew = self.draw();
            if self.renderer.presented > presented {
                self.pacer.drew();
            }
            drew
        } else {
            self.paced += 1;
            false
        };
        let t_end = now();
        self.phases.push([t_start, t_input, t_sim, t_panel, t_plots, t_scene, t_end]);
        drew
    }
}
