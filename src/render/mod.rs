//! The wgpu scene: pipelines and GPU buffers built once and kept in egui-wgpu's
//! callback resources, and a small per-frame [`SceneCallback`] whose `prepare`
//! writes the camera, the shapes and the new trail points, and whose `paint` draws.
//! Shaders are WGSL in `shaders/`, within WebGL2's limits (vertex inputs and
//! uniforms only).

use eframe::egui_wgpu::{self, wgpu};
use glam::Vec2;

use crate::lab::trail::{SharedTrail, TrailPoint};

/// Camera and timing, as the shaders read them (see `shaders/common.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct CameraUniform {
    pub center: Vec2,
    pub scale: f32,
    pub t_now: f32,
    pub viewport: Vec2,
    pub fade: f32,
    pub grid: f32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
struct StyleUniform {
    color: [f32; 4],
    params: [f32; 4],
}

/// One instanced shape (see `shaders/shapes.wgsl` for the meaning per kind).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ShapeInstance {
    pub geom: [f32; 4],
    pub extra: [f32; 4],
    pub color: [f32; 4],
    pub kind: f32,
}

impl ShapeInstance {
    pub const ELLIPSE_FILL: f32 = 0.0;
    pub const ELLIPSE_OUTLINE: f32 = 1.0;
    pub const CAPSULE: f32 = 2.0;
    pub const GRID: f32 = 3.0;
    pub const TRIANGLE: f32 = 4.0;

    pub fn ellipse(center: Vec2, axes: Vec2, angle: f32, color: [f32; 4]) -> Self {
        Self {
            geom: [center.x, center.y, axes.x, axes.y],
            extra: [angle, 0.0, 0.0, 0.0],
            color,
            kind: Self::ELLIPSE_FILL,
        }
    }

    pub fn outline(center: Vec2, axes: Vec2, angle: f32, width_px: f32, color: [f32; 4]) -> Self {
        Self {
            geom: [center.x, center.y, axes.x, axes.y],
            extra: [angle, width_px, 0.0, 0.0],
            color,
            kind: Self::ELLIPSE_OUTLINE,
        }
    }

    pub fn capsule(a: Vec2, b: Vec2, width_px: f32, color: [f32; 4]) -> Self {
        Self { geom: [a.x, a.y, b.x, b.y], extra: [width_px, 0.0, 0.0, 0.0], color, kind: Self::CAPSULE }
    }

    /// A filled triangle (a body's outline, triangulated); its edges are left to
    /// the outline drawn over it.
    pub fn triangle(a: Vec2, b: Vec2, c: Vec2, color: [f32; 4]) -> Self {
        Self { geom: [a.x, a.y, b.x, b.y], extra: [c.x, c.y, 0.0, 0.0], color, kind: Self::TRIANGLE }
    }

    /// The background grid over `background` (which the scene paints no other
    /// way: a software renderer spends its frame filling pixels, so the scene
    /// is filled once); `origin` is the world point the camera's coordinates
    /// are relative to, so lines sit on round world coordinates.
    pub fn grid(origin: Vec2, color: [f32; 4], background: [f32; 4]) -> Self {
        Self { geom: [origin.x, origin.y, 0.0, 0.0], extra: background, color, kind: Self::GRID }
    }
}

/// Everything one frame draws.
#[derive(Clone, Debug)]
pub struct SceneFrame {
    pub camera: CameraUniform,
    /// Drawn under the trail (the grid).
    pub background: Vec<ShapeInstance>,
    /// Drawn over it (the sleigh).
    pub shapes: Vec<ShapeInstance>,
    pub trail_color: [f32; 4],
    pub trail_width_px: f32,
    /// The trail; `prepare` uploads only the points the GPU has not seen.
    pub trail: SharedTrail,
    /// An ensemble's trails as tagged points, drawn as dots over the trail.
    pub dots: Option<SharedTrail>,
    /// When the app's frame began, and where `prepare` leaves the CPU time
    /// from then to the end of the upload (nanoseconds): the app's own time
    /// in a frame, the page test's figure.
    pub clock: Option<FrameClock>,
}

#[derive(Clone, Debug)]
pub struct FrameClock {
    pub started: web_time::Instant,
    pub spent: std::sync::Arc<std::sync::atomic::AtomicU64>,
}

impl Default for FrameClock {
    fn default() -> Self {
        Self { started: web_time::Instant::now(), spent: Default::default() }
    }
}

/// The per-frame paint callback.
pub struct SceneCallback(pub SceneFrame);

const SHAPE_STRIDE: u64 = std::mem::size_of::<ShapeInstance>() as u64;
const POINT_STRIDE: u64 = std::mem::size_of::<TrailPoint>() as u64;

/// GPU objects, created once.
pub struct SceneRenderer {
    shapes_pipeline: wgpu::RenderPipeline,
    trail_pipeline: wgpu::RenderPipeline,
    bind_group: wgpu::BindGroup,
    camera_buffer: wgpu::Buffer,
    style_buffer: wgpu::Buffer,
    shape_buffer: wgpu::Buffer,
    shape_capacity: u64,
    trail_buffer: wgpu::Buffer,
    trail_slots: u64,
    /// Trail points uploaded so far (the trail's own count).
    uploaded: u64,
    dots_pipeline: wgpu::RenderPipeline,
    /// The ensemble's dot ring (made when one is first drawn), the points sent so
    /// far, and how many slots hold points.
    dots: Option<(wgpu::Buffer, u64)>,
    dots_uploaded: u64,
    dots_count: u32,
    background_count: u32,
    shape_count: u32,
    runs: Vec<(usize, usize)>,
}

fn shader(device: &wgpu::Device, label: &str, body: &str) -> wgpu::ShaderModule {
    let source = format!("{}\n{}", include_str!("../../shaders/common.wgsl"), body);
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    })
}

fn uniform_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

impl SceneRenderer {
    /// Builds the pipelines for the target format eframe renders to (no MSAA, no
    /// depth, as eframe is configured) and a trail ring of `trail_capacity` points.
    pub fn new(device: &wgpu::Device, target_format: wgpu::TextureFormat, trail_capacity: usize) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("scene"),
            entries: &[uniform_entry(0), uniform_entry(1)],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let camera_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("camera"),
            size: std::mem::size_of::<CameraUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let style_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("trail style"),
            size: std::mem::size_of::<StyleUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene"),
            layout: &layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: camera_buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: style_buffer.as_entire_binding() },
            ],
        });
        let blend = Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING);
        let targets =
            [Some(wgpu::ColorTargetState { format: target_format, blend, write_mask: wgpu::ColorWrites::ALL })];

        let pipeline = |label: &str, module: &wgpu::ShaderModule, buffers: &[Option<wgpu::VertexBufferLayout<'_>>]| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers,
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: None,
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &targets,
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let instances = |stride: u64, attributes: &'static [wgpu::VertexAttribute]| {
            Some(wgpu::VertexBufferLayout {
                array_stride: stride,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes,
            })
        };
        const SHAPE_ATTRIBUTES: [wgpu::VertexAttribute; 4] =
            wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32x4, 2 => Float32x4, 3 => Float32];
        const P0: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![0 => Float32x4];
        const P1: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![1 => Float32x4];
        let shapes_module = shader(device, "shapes", include_str!("../../shaders/shapes.wgsl"));
        let shapes_pipeline = pipeline("shapes", &shapes_module, &[instances(SHAPE_STRIDE, &SHAPE_ATTRIBUTES)]);
        // The trail reads slots i and i + 1: the same buffer, bound twice.
        let trail_module = shader(device, "trail", include_str!("../../shaders/trail.wgsl"));
        let trail_pipeline =
            pipeline("trail", &trail_module, &[instances(POINT_STRIDE, &P0), instances(POINT_STRIDE, &P1)]);
        let dots_module = shader(device, "dots", include_str!("../../shaders/dots.wgsl"));
        let dots_pipeline = pipeline("dots", &dots_module, &[instances(POINT_STRIDE, &P0)]);

        let shape_capacity = 256;
        let trail_slots = trail_capacity as u64 + 1;
        Self {
            shapes_pipeline,
            trail_pipeline,
            bind_group,
            camera_buffer,
            style_buffer,
            shape_buffer: Self::shape_buffer(device, shape_capacity),
            shape_capacity,
            trail_buffer: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("trail ring"),
                size: trail_slots * POINT_STRIDE,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            trail_slots,
            uploaded: 0,
            dots_pipeline,
            dots: None,
            dots_uploaded: 0,
            dots_count: 0,
            background_count: 0,
            shape_count: 0,
            runs: Vec::new(),
        }
    }

    fn shape_buffer(device: &wgpu::Device, capacity: u64) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shapes"),
            size: capacity * SHAPE_STRIDE,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    /// Installs the renderer in eframe's wgpu render state.
    pub fn install(render_state: &egui_wgpu::RenderState, trail_capacity: usize) {
        let renderer = Self::new(&render_state.device, render_state.target_format, trail_capacity);
        render_state.renderer.write().callback_resources.insert(renderer);
    }

    /// Writes the camera, the shapes and the trail points the GPU has not seen.
    pub fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, frame: &SceneFrame) {
        queue.write_buffer(&self.camera_buffer, 0, bytemuck::bytes_of(&frame.camera));
        let style = StyleUniform { color: frame.trail_color, params: [frame.trail_width_px, 0.0, 0.0, 0.0] };
        queue.write_buffer(&self.style_buffer, 0, bytemuck::bytes_of(&style));

        let all: Vec<ShapeInstance> = frame.background.iter().chain(&frame.shapes).copied().collect();
        if all.len() as u64 > self.shape_capacity {
            self.shape_capacity = (all.len() as u64).next_power_of_two();
            self.shape_buffer = Self::shape_buffer(device, self.shape_capacity);
        }
        if !all.is_empty() {
            queue.write_buffer(&self.shape_buffer, 0, bytemuck::cast_slice(&all));
        }
        self.background_count = frame.background.len() as u32;
        self.shape_count = frame.shapes.len() as u32;

        let trail = crate::sim::locked(&frame.trail);
        if trail.written() < self.uploaded {
            self.uploaded = 0; // a new trail: start over
        }
        let (uploads, cursor) = trail.uploads_since(self.uploaded);
        self.uploaded = cursor;
        for u in &uploads {
            let end = u.first as u64 + u.points.len() as u64;
            if end <= self.trail_slots && !u.points.is_empty() {
                queue.write_buffer(&self.trail_buffer, u.first as u64 * POINT_STRIDE, bytemuck::cast_slice(&u.points));
            }
        }
        self.runs =
            trail.segment_runs().into_iter().filter(|&(first, n)| ((first + n) as u64) < self.trail_slots).collect();
        drop(trail);
        self.prepare_dots(device, queue, frame.dots.as_ref());
    }

    /// Uploads the ensemble's new dots (a ring like the trail's; every kept slot
    /// is drawn, so their order does not matter).
    fn prepare_dots(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, dots: Option<&SharedTrail>) {
        let Some(dots) = dots else {
            self.dots_count = 0;
            return;
        };
        let dots = crate::sim::locked(dots);
        let slots = dots.capacity() as u64 + 1;
        if self.dots.as_ref().is_none_or(|(_, n)| *n != slots) {
            let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("ensemble dots"),
                size: slots * POINT_STRIDE,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            self.dots = Some((buffer, slots));
            self.dots_uploaded = 0;
        }
        if dots.written() < self.dots_uploaded {
            self.dots_uploaded = 0;
        }
        let (uploads, cursor) = dots.uploads_since(self.dots_uploaded);
        self.dots_uploaded = cursor;
        if let Some((buffer, _)) = &self.dots {
            for u in uploads.iter().filter(|u| !u.points.is_empty()) {
                queue.write_buffer(buffer, u.first as u64 * POINT_STRIDE, bytemuck::cast_slice(&u.points));
            }
        }
        self.dots_count = dots.len() as u32;
    }

    fn paint(&self, pass: &mut wgpu::RenderPass<'static>) {
        pass.set_bind_group(0, &self.bind_group, &[]);
        if self.background_count > 0 {
            pass.set_pipeline(&self.shapes_pipeline);
            pass.set_vertex_buffer(0, self.shape_buffer.slice(..));
            pass.draw(0..6, 0..self.background_count);
        }
        if !self.runs.is_empty() {
            pass.set_pipeline(&self.trail_pipeline);
            // Offsets instead of a first instance: WebGL2 has no base instance.
            for &(first, count) in &self.runs {
                let a = first as u64 * POINT_STRIDE;
                pass.set_vertex_buffer(0, self.trail_buffer.slice(a..));
                pass.set_vertex_buffer(1, self.trail_buffer.slice(a + POINT_STRIDE..));
                pass.draw(0..6, 0..count as u32);
            }
        }
        if let Some((buffer, _)) = self.dots.as_ref().filter(|_| self.dots_count > 0) {
            pass.set_pipeline(&self.dots_pipeline);
            pass.set_vertex_buffer(0, buffer.slice(..));
            pass.draw(0..6, 0..self.dots_count);
        }
        if self.shape_count > 0 {
            pass.set_pipeline(&self.shapes_pipeline);
            pass.set_vertex_buffer(0, self.shape_buffer.slice(self.background_count as u64 * SHAPE_STRIDE..));
            pass.draw(0..6, 0..self.shape_count);
        }
    }
}

impl egui_wgpu::CallbackTrait for SceneCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(r) = resources.get_mut::<SceneRenderer>() {
            r.prepare(device, queue, &self.0);
        }
        if let Some(c) = &self.0.clock {
            c.spent.store(c.started.elapsed().as_nanos() as u64, std::sync::atomic::Ordering::Relaxed);
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: eframe::egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        if let Some(r) = resources.get::<SceneRenderer>() {
            r.paint(pass);
        }
    }
}
