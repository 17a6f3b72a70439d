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
    /// The format the scene renders in: the surface's format with the sRGB suffix.
    pub view_format: wgpu::TextureFormat,
    /// MSAA sample count (4 where the format allows, else 1).
    pub sample_count: u32,
    /// "webgpu" or "webgl2".
    pub backend: &'static str,
}

impl Gpu {
    /// Creates the context on `canvas`: WebGPU when the browser has an adapter, WebGL2 otherwise.
    pub async fn new(canvas: HtmlCanvasElement) -> Result<Self, JsValue> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = wgpu::Backends::BROWSER_WEBGPU | wgpu::Backends::GL;
        let (width, height) = (canvas.width().max(1), canvas.height().max(1));
        // With navigator.gpu present but no adapter, the detection drops WebGPU so that GL is tried.
        let instance = wgpu::util::new_instance_with_webgpu_detection(desc).await;
        // The surface must exist before a GL adapter is requested.
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas))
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
            _ => "webgl2",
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
        // Render in sRGB so that the linear colours of the scene are encoded for display on either backend
        // (WebGPU's canvas prefers Rgba8Unorm/Bgra8Unorm, GL's Rgba8UnormSrgb).
        let view_format = config.format.add_srgb_suffix();
        if view_format != config.format {
            config.view_formats.push(view_format);
        }
        config.alpha_mode = wgpu::CompositeAlphaMode::Auto;
        surface.configure(&device, &config);
        let flags = adapter.get_texture_format_features(view_format).flags;
        let sample_count = if flags.sample_count_supported(4) { 4 } else { 1 };
        Ok(Self { surface, device, queue, config, view_format, sample_count, backend })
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
