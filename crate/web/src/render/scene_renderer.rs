//! The long-lived scene renderer: pipelines and buffers created once, fed each frame with `prepare`
//! and drawn with `render` (the shape of wgpu's examples and rerun's re_renderer).

use super::gpu::Gpu;
use super::mesh::{Floats, LineVertex, MeshVertex, SolidInstance, unit_cylinder};
use puma_core::camera::OrbitCamera;
use puma_core::scene::Scene;

/// Capacity of the instance buffer (solids per frame).
pub const MAX_SOLIDS: usize = 256;
/// Capacity of the line buffer (line vertices per frame, two per segment).
pub const MAX_LINE_VERTICES: usize = 16_384;

const MESH_STRIDE: u64 = 6 * 4;
const SOLID_STRIDE: u64 = 32 * 4;
const LINE_STRIDE: u64 = 7 * 4;
const GLOBALS_SIZE: u64 = 24 * 4;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;
/// The ghost's opacity.
const GHOST_ALPHA: f32 = 0.28;
/// The background, linear RGB.
const CLEAR: wgpu::Color = wgpu::Color { r: 0.018, g: 0.022, b: 0.03, a: 1.0 };

/// The sRGB encoding of one linear channel.
fn srgb(x: f64) -> f64 {
    if x <= 0.003_130_8 { 12.92 * x } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 }
}

/// A linear colour encoded for a non-sRGB target.
fn encode(c: wgpu::Color) -> wgpu::Color {
    wgpu::Color { r: srgb(c.r), g: srgb(c.g), b: srgb(c.b), a: c.a }
}

/// The multisampled colour target and the depth buffer, sized to the surface.
#[derive(Debug)]
struct Targets {
    size: (u32, u32),
    msaa: Option<wgpu::TextureView>,
    depth: wgpu::TextureView,
}

/// Draws a `Scene` (lit solids and lines) from an `OrbitCamera`.
#[derive(Debug)]
pub struct SceneRenderer {
    solid_pipeline: wgpu::RenderPipeline,
    ghost_pipeline: wgpu::RenderPipeline,
    overlay_solid_pipeline: wgpu::RenderPipeline,
    line_pipeline: wgpu::RenderPipeline,
    overlay_line_pipeline: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    cylinder: wgpu::Buffer,
    cylinder_vertices: u32,
    instances: wgpu::Buffer,
    lines: wgpu::Buffer,
    /// Instance ranges of the opaque solids, the ghost and the overlay (in that order in the buffer).
    solid_ranges: [core::ops::Range<u32>; 3],
    /// Vertex ranges of the depth-tested and the overlay lines.
    line_ranges: [core::ops::Range<u32>; 2],
    targets: Option<Targets>,
    /// This frame's data as prepared: the globals, then the solids, then the line vertices.
    scratch: Vec<f32>,
    /// The data, surface size and ranges of the frame last presented (`None` when the last frame was not
    /// presented), and whether this frame's are the same: then the canvas already shows this frame, and
    /// drawing it again would only cost main-thread and GPU time (a software rasteriser's on the same cores).
    shown: Vec<f32>,
    shown_key: Option<ShownKey>,
    unchanged: bool,
    /// Frames presented, and frames not drawn because the canvas showed them already.
    pub presented: u64,
    pub unchanged_frames: u64,
}

/// What, besides the data, decides the picture: the surface size and the draw ranges.
#[derive(Clone, Debug, PartialEq)]
struct ShownKey {
    size: (u32, u32),
    solid_ranges: [core::ops::Range<u32>; 3],
    line_ranges: [core::ops::Range<u32>; 2],
}

fn buffer(gpu: &Gpu, label: &str, size: u64, usage: wgpu::BufferUsages) -> wgpu::Buffer {
    gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: usage | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

impl SceneRenderer {
    /// Creates the pipelines and the fixed-capacity buffers for `gpu`.
    pub fn new(gpu: &Gpu) -> Self {
        let device = &gpu.device;
        let shader = device.create_shader_module(wgpu::include_wgsl!("shaders/scene.wgsl"));
        let layout_entry = wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: wgpu::BufferSize::new(GLOBALS_SIZE),
            },
            count: None,
        };
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[layout_entry],
        });
        let globals = buffer(gpu, "globals", GLOBALS_SIZE, wgpu::BufferUsages::UNIFORM);
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &bind_group_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: globals.as_entire_binding() }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&bind_group_layout)],
            immediate_size: 0,
        });

        let mesh_attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
        let solid_attributes = wgpu::vertex_attr_array![
            2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4,
            6 => Float32x4, 7 => Float32x4, 8 => Float32x4, 9 => Float32x4
        ];
        let line_attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4];
        let solid_buffers = [
            Some(wgpu::VertexBufferLayout {
                array_stride: MESH_STRIDE,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &mesh_attributes,
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: SOLID_STRIDE,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &solid_attributes,
            }),
        ];
        let line_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: LINE_STRIDE,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &line_attributes,
        })];
        // `on_top`: drawn over everything (no depth test, no depth write); `depth_write` false for the ghost.
        let pipeline = |label,
                        vs,
                        fs,
                        buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
                        topology,
                        cull,
                        depth_write: bool,
                        on_top: bool| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some(vs),
                    compilation_options: Default::default(),
                    buffers,
                },
                primitive: wgpu::PrimitiveState {
                    topology,
                    cull_mode: cull,
                    front_face: wgpu::FrontFace::Ccw,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(depth_write && !on_top),
                    depth_compare: Some(if on_top {
                        wgpu::CompareFunction::Always
                    } else {
                        wgpu::CompareFunction::Less
                    }),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState { count: gpu.sample_count, ..Default::default() },
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some(fs),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: gpu.view_format,
                        blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let triangles = wgpu::PrimitiveTopology::TriangleList;
        let back = Some(wgpu::Face::Back);
        let solid_pipeline =
            pipeline("solids", "vs_solid", "fs_solid", &solid_buffers, triangles, back, true, false);
        let ghost_pipeline =
            pipeline("ghost", "vs_solid", "fs_solid", &solid_buffers, triangles, back, false, false);
        let overlay_solid_pipeline =
            pipeline("overlay solids", "vs_solid", "fs_solid", &solid_buffers, triangles, back, false, true);
        let list = wgpu::PrimitiveTopology::LineList;
        let line_pipeline = pipeline("lines", "vs_line", "fs_line", &line_buffers, list, None, true, false);
        let overlay_line_pipeline =
            pipeline("overlay lines", "vs_line", "fs_line", &line_buffers, list, None, false, true);

        let mesh = unit_cylinder();
        let mut scratch = Vec::with_capacity(MAX_LINE_VERTICES * 7);
        mesh.iter().for_each(|v: &MeshVertex| v.push_floats(&mut scratch));
        let cylinder = buffer(gpu, "unit cylinder", (scratch.len() * 4) as u64, wgpu::BufferUsages::VERTEX);
        gpu.queue.write_buffer(&cylinder, 0, bytemuck::cast_slice(&scratch));
        Self {
            solid_pipeline,
            ghost_pipeline,
            overlay_solid_pipeline,
            line_pipeline,
            overlay_line_pipeline,
            globals,
            bind_group,
            cylinder,
            cylinder_vertices: mesh.len() as u32,
            instances: buffer(gpu, "solids", MAX_SOLIDS as u64 * SOLID_STRIDE, wgpu::BufferUsages::VERTEX),
            lines: buffer(gpu, "lines", MAX_LINE_VERTICES as u64 * LINE_STRIDE, wgpu::BufferUsages::VERTEX),
            solid_ranges: [0..0, 0..0, 0..0],
            line_ranges: [0..0, 0..0],
            targets: None,
            scratch,
            shown: Vec::with_capacity(MAX_LINE_VERTICES * 7),
            shown_key: None,
            unchanged: false,
            presented: 0,
            unchanged_frames: 0,
        }
    }

    /// Writes this frame's camera, solids and lines into the existing buffers (no GPU allocation), unless
    /// they are the frame the canvas shows already.
    pub fn prepare(&mut self, gpu: &Gpu, scene: &Scene, camera: &OrbitCamera) {
        let (width, height) = (gpu.config.width, gpu.config.height);
        let view_proj = camera.view_projection(f64::from(width) / f64::from(height));
        let eye = camera.eye();
        let light = (eye - camera.target).normalize() + puma_core::Vec3::new(0.3, -0.4, 1.2);
        let light = light.normalize();
        self.scratch.clear();
        self.scratch.extend(view_proj.iter().map(|&x| x as f32));
        // eye.w tells the shader to encode sRGB itself (see Gpu::encode_srgb).
        self.scratch.extend([
            eye.x as f32,
            eye.y as f32,
            eye.z as f32,
            if gpu.encode_srgb { 1.0 } else { 0.0 },
        ]);
        self.scratch.extend([light.x as f32, light.y as f32, light.z as f32, 0.0]);
        // Solids: opaque, ghost (translucent), overlay, one after the other in the instance buffer.
        let solids_start = self.scratch.len();
        let mut count = 0u32;
        for (k, (list, alpha)) in
            [(&scene.solids, 1.0), (&scene.ghost, GHOST_ALPHA), (&scene.overlay, 1.0)].into_iter().enumerate()
        {
            let start = count;
            for cylinder in list.iter().take(MAX_SOLIDS - count as usize) {
                SolidInstance::from_cylinder(cylinder).with_alpha(alpha).push_floats(&mut self.scratch);
                count += 1;
            }
            self.solid_ranges[k] = start..count;
        }
        let lines_start = self.scratch.len();
        let mut vertices = 0u32;
        for (k, list) in [&scene.lines, &scene.overlay_lines].into_iter().enumerate() {
            let start = vertices;
            for line in list.iter().take((MAX_LINE_VERTICES - vertices as usize) / 2) {
                LineVertex::pair(line).iter().for_each(|v| v.push_floats(&mut self.scratch));
                vertices += 2;
            }
            self.line_ranges[k] = start..vertices;
        }
        self.unchanged =
            self.shown_key.as_ref().is_some_and(|key| *key == self.key(gpu)) && self.shown == self.scratch;
        if self.unchanged {
            return;
        }
        let (globals, rest) = self.scratch.split_at(solids_start);
        let (solids, lines) = rest.split_at(lines_start - solids_start);
        gpu.queue.write_buffer(&self.globals, 0, bytemuck::cast_slice(globals));
        if !solids.is_empty() {
            gpu.queue.write_buffer(&self.instances, 0, bytemuck::cast_slice(solids));
        }
        if !lines.is_empty() {
            gpu.queue.write_buffer(&self.lines, 0, bytemuck::cast_slice(lines));
        }
        self.ensure_targets(gpu);
    }

    fn key(&self, gpu: &Gpu) -> ShownKey {
        ShownKey {
            size: (gpu.config.width, gpu.config.height),
            solid_ranges: self.solid_ranges.clone(),
            line_ranges: self.line_ranges.clone(),
        }
    }

    /// (Re)creates the MSAA and depth targets when the surface size changed (only then).
    fn ensure_targets(&mut self, gpu: &Gpu) {
        let size = (gpu.config.width, gpu.config.height);
        if self.targets.as_ref().is_some_and(|t| t.size == size) {
            return;
        }
        let texture = |label, format, usage| {
            gpu.device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d { width: size.0, height: size.1, depth_or_array_layers: 1 },
                    mip_level_count: 1,
                    sample_count: gpu.sample_count,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        };
        let msaa = (gpu.sample_count > 1)
            .then(|| texture("msaa colour", gpu.view_format, wgpu::TextureUsages::RENDER_ATTACHMENT));
        let depth = texture("depth", DEPTH_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT);
        self.targets = Some(Targets { size, msaa, depth });
    }

    /// Draws the prepared frame into the surface and presents it. Returns false when the frame was
    /// skipped (surface outdated, lost or busy; it is reconfigured and the next frame draws); true, without
    /// drawing, when the canvas shows this frame already.
    pub fn render(&mut self, gpu: &Gpu) -> bool {
        if self.unchanged {
            self.unchanged_frames += 1;
            return true;
        }
        self.shown_key = None;
        let frame = match gpu.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(frame) | wgpu::CurrentSurfaceTexture::Suboptimal(frame) => {
                frame
            }
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                gpu.surface.configure(&gpu.device, &gpu.config);
                return false;
            }
            _ => return false,
        };
        let Some(targets) = self.targets.as_ref() else { return false };
        let view = frame.texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(gpu.view_format),
            ..Default::default()
        });
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        {
            let (target, resolve) = match &targets.msaa {
                Some(msaa) => (msaa, Some(&view)),
                None => (&view, None),
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: resolve,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(if gpu.encode_srgb { encode(CLEAR) } else { CLEAR }),
                        store: if resolve.is_some() { wgpu::StoreOp::Discard } else { wgpu::StoreOp::Store },
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &targets.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.set_vertex_buffer(1, self.instances.slice(..));
            let [opaque, ghost, overlay] = self.solid_ranges.clone();
            let [lines, overlay_lines] = self.line_ranges.clone();
            // Depth-tested lines and solids, then the translucent ghost, then everything drawn on top.
            if !lines.is_empty() {
                pass.set_pipeline(&self.line_pipeline);
                pass.set_vertex_buffer(0, self.lines.slice(..));
                pass.draw(lines, 0..1);
            }
            for (pipeline, range) in [(&self.solid_pipeline, opaque), (&self.ghost_pipeline, ghost)] {
                if !range.is_empty() {
                    pass.set_pipeline(pipeline);
                    pass.set_vertex_buffer(0, self.cylinder.slice(..));
                    pass.draw(0..self.cylinder_vertices, range);
                }
            }
            if !overlay_lines.is_empty() {
                pass.set_pipeline(&self.overlay_line_pipeline);
                pass.set_vertex_buffer(0, self.lines.slice(..));
                pass.draw(overlay_lines, 0..1);
            }
            if !overlay.is_empty() {
                pass.set_pipeline(&self.overlay_solid_pipeline);
                pass.set_vertex_buffer(0, self.cylinder.slice(..));
                pass.draw(0..self.cylinder_vertices, overlay);
            }
        }
        gpu.queue.submit([encoder.finish()]);
        gpu.queue.present(frame);
        std::mem::swap(&mut self.shown, &mut self.scratch);
        self.shown_key = Some(self.key(gpu));
        self.presented += 1;
        true
    }
}
