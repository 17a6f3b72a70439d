//! The page edge: boots the renderer on a canvas and draws frames. The page's JS calls `start`; nothing
//! here runs on module load, so the same module also loads in Node (no `window` there).

use crate::api::lab::JsLab;
use crate::camera::OrbitCamera;
use crate::math::Joints;
use crate::model::kinematics::Kinematics;
use crate::model::puma560::ready_pose;
use crate::render::gpu::Gpu;
use crate::render::scene_renderer::SceneRenderer;
use crate::scene::{ArmSolids, Scene};
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

/// Sends Rust panics to the browser console (once).
fn install_panic_hook() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        std::panic::set_hook(Box::new(|info| web_sys::console::error_1(&info.to_string().into())));
    });
}

/// The 3D view on one canvas: GPU context, renderer, camera and the scene it draws.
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
}

/// The most real time one frame may simulate [s], so that a tab hidden for minutes does not run
/// thousands of ticks when it returns.
pub const MAX_FRAME_TIME: f64 = 0.1;

/// Starts the 3D view on `canvas` (WebGPU when available, WebGL2 otherwise).
#[wasm_bindgen]
pub async fn start(canvas: HtmlCanvasElement) -> Result<View, JsValue> {
    install_panic_hook();
    fit_to_css_size(&canvas);
    let gpu = Gpu::new(canvas.clone()).await?;
    let renderer = SceneRenderer::new(&gpu);
    Ok(View {
        canvas,
        gpu,
        renderer,
        camera: OrbitCamera::default(),
        scene: Scene::default(),
        q: ready_pose(),
        owed: 0.0,
    })
}

/// Sizes the drawing buffer to the canvas's CSS size times devicePixelRatio; returns the new size.
fn fit_to_css_size(canvas: &HtmlCanvasElement) -> (u32, u32) {
    let dpr = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());
    let width = ((f64::from(canvas.client_width()) * dpr).round() as u32).max(1);
    let height = ((f64::from(canvas.client_height()) * dpr).round() as u32).max(1);
    if canvas.width() != width || canvas.height() != height {
        canvas.set_width(width);
        canvas.set_height(height);
    }
    (width, height)
}

#[wasm_bindgen]
impl View {
    /// The backend in use: "webgpu" or "webgl2".
    #[wasm_bindgen(getter)]
    pub fn backend(&self) -> String {
        self.gpu.backend.into()
    }

    /// Sets the joint angles to draw [rad] (6 finite numbers; anything else is refused).
    #[wasm_bindgen(js_name = setJoints)]
    pub fn set_joints(&mut self, q: JsValue) -> Result<(), JsError> {
        let q = crate::api::convert::read_array::<6>("q", &q)
            .map_err(|e| crate::api::convert::js_error("View.setJoints", &e))?;
        self.q = Joints::from(q);
        Ok(())
    }

    /// The arm's solids' midpoints as client pixels `[x, y]` relative to the canvas, for the current camera
    /// (pedestal, waist, shoulder, upper arm, elbow, forearm, wrist, flange); for tests and tools.
    #[wasm_bindgen(js_name = linkPoints)]
    pub fn link_points(&self) -> js_sys::Array {
        let (width, height) = (f64::from(self.canvas.client_width()), f64::from(self.canvas.client_height()));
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

    /// One animation frame: steps `lab` by `elapsed` real seconds at its servo rate (at most
    /// `MAX_FRAME_TIME`), then draws its arm. Returns whether a frame was drawn.
    pub fn frame(&mut self, lab: &mut JsLab, elapsed: f64) -> bool {
        let lab = lab.core_mut();
        let rate = lab.settings().servo_rate;
        self.owed += if elapsed.is_finite() { elapsed.clamp(0.0, MAX_FRAME_TIME) } else { 0.0 };
        let ticks = (self.owed * rate).floor();
        self.owed -= ticks / rate;
        // `ticks` ≤ MAX_FRAME_TIME · 10 kHz, far below the step limit.
        let _ = lab.step(ticks as u32);
        self.q = lab.sim_state().q;
        self.draw()
    }

    /// Draws the current joints without stepping anything. Returns whether a frame was drawn.
    pub fn draw(&mut self) -> bool {
        let (width, height) = fit_to_css_size(&self.canvas);
        self.gpu.resize(width, height);
        self.scene.build(&Kinematics::new(&self.q));
        self.renderer.prepare(&self.gpu, &self.scene, &self.camera);
        self.renderer.render(&self.gpu)
    }
}
