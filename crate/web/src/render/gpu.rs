//! The GPU context: instance, canvas surface, adapter, device and queue, created once per page.

use wasm_bindgen::JsValue;
use web_sys::HtmlCanvasElement;

/// The device and the canvas surface it presents to.
#[derive(Debug)]
pub struct Gpu {
    pub surface: wgpu::Surface<'static>,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub config: wgpu::SurfaceConfiguration,
    /// The format the scene renders in: the surface's own.
    pub view_format: wgpu::TextureFormat,
    /// Whether the shader must encode sRGB itself (the surface format is not an sRGB one).
    pub encode_srgb: bool,
    /// MSAA sample count (4 where the format allows, else 1).
    pub sample_count: u32,
    /// "webgpu" or "webgl2".
    pub backend: &'static str,
    /// The adapter's name and device type, for diagnostics.
    pub adapter: String,
    /// Whether the adapter is a software rasteriser.
    pub software: bool,
}

impl Gpu {
    /// Creates the context on `canvas`: WebGPU when the browser has an adapter, WebGL2 otherwise.
    pub async fn new(canvas: HtmlCanvasElement) -> Result<Self, JsValue> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = wgpu::Backends::BROWSER_WEBGPU | wgpu::Backends::GL;
        // WebGL2: no fence per submission (a fence, its polling and its deletion were a tenth of a frame's
        // main-thread time). Nothing here waits for GPU work: buffer writes are ordered by the GL itself.
        desc.backend_options.gl.fence_behavior = wgpu::GlFenceBehavior::AutoFinish;
        let (width, height) = (canvas.width().max(1), canvas.height().max(1));
        // With navigator.gpu present but no adapter, the detection drops WebGPU so that GL is tried.
        let instance = wgpu::util::new_instance_with_webgpu_detection(desc).await;
        // The surface must exist before a GL adapter is requested.
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
            .map_err(|e| JsValue::from_str(&format!("cannot create a surface on the canvas: {e}")))?;
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface: Some(&surface),
                ..Default::default()
            })
            .await
            .map_err(|e| JsValue::from_str(&format!("no WebGPU or WebGL2 adapter: {e}")))?;
        let backend = match adapter.get_info().backend {
            wgpu::Backend::BrowserWebGpu => "webgpu",
            _ => {
                skip_explicit_flushes(&canvas);
                "webgl2"
            }
        };
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("puma-lab"),
                required_limits: wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits()),
                ..Default::default()
            })
            .await
            .map_err(|e| JsValue::from_str(&format!("cannot open the GPU device: {e}")))?;
        let mut config = surface
            .get_default_config(&adapter, width, height)
            .ok_or_else(|| JsValue::from_str("the canvas surface is not supported by the adapter"))?;
        // The scene's colours are linear, and the shader encodes them to sRGB itself on a non-sRGB surface
        // (and so is the clear colour). WebGPU's canvas is Bgra8Unorm/Rgba8Unorm, and an sRGB view of it was
        // seen not to encode in Chromium. On WebGL2 a non-sRGB surface is preferred too: wgpu presents an
        // sRGB one with an extra full-screen shader pass, a plain one with a blit, which is cheaper (on a
        // software rasteriser, a third of the frame's main-thread time).
        if let Some(plain) = surface
            .get_capabilities(&adapter)
            .formats
            .into_iter()
            .find(|f| !f.is_srgb() && f.components() == 4)
        {
            config.format = plain;
        }
        let view_format = config.format;
        let encode_srgb = !view_format.is_srgb();
        config.alpha_mode = wgpu::CompositeAlphaMode::Auto;
        surface.configure(&device, &config);
        let flags = adapter.get_texture_format_features(view_format).flags;
        let info = adapter.get_info();
        // A software rasteriser (SwiftShader, llvmpipe) pays for every sample on the CPU the page runs on.
        let software = info.device_type == wgpu::DeviceType::Cpu
            || ["swiftshader", "llvmpipe", "software"]
                .iter()
                .any(|n| info.name.to_ascii_lowercase().contains(n));
        let sample_count = if flags.sample_count_supported(4) && !software { 4 } else { 1 };
        let adapter_name = format!(
            "{} ({:?}{})",
            info.name,
            info.device_type,
            if software { ", software: no MSAA" } else { "" }
        );
        Ok(Self {
            surface,
            device,
            queue,
            config,
            view_format,
            encode_srgb,
            sample_count,
            backend,
            adapter: adapter_name,
            software,
        })
    }

    /// Reconfigures the surface for a new drawing-buffer size in physical pixels (no-op if unchanged).
    pub fn resize(&mut self, width: u32, height: u32) -> bool {
        let (width, height) = (width.max(1), height.max(1));
        if (width, height) == (self.config.width, self.config.height) {
            return false;
        }
        self.config.width = width;
        self.config.height = height;
        self.surface.configure(&self.device, &self.config);
        true
    }
}

/// Makes `flush()` on the canvas's WebGL2 context do nothing. wgpu's GL backend flushes after each
/// submission (twice a frame: the scene, then the surface's transition at present) so that fences signal
/// on native headless contexts; in a browser the page's GL commands are flushed at the end of the frame's
/// task anyway, before the canvas is composited, and there are no fences here (`AutoFinish`). Each
/// explicit flush is a round of inter-process messages to the GPU process, and was the largest single
/// cost of a frame's main-thread time on a software rasteriser.
fn skip_explicit_flushes(canvas: &HtmlCanvasElement) {
    let Ok(Some(context)) = canvas.get_context("webgl2") else { return };
    let noop = wasm_bindgen::closure::Closure::<dyn Fn()>::new(|| {}).into_js_value();
    // A context without the property (a stand-in) keeps its own flush.
    let _ = js_sys::Reflect::set(&context, &"flush".into(), &noop);
}
