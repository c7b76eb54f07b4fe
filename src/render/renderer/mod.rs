//! The scene renderer: pipelines and meshes built once, one draw function into any texture view.
//!
//! [`SceneRenderer::render`] draws a [`SceneSnapshot`] seen by a [`Camera`] into a
//! [`COLOR_FORMAT`] view of the given size, with its own depth buffer and, where the adapter
//! allows, 4× MSAA resolved into the view. The headless renderer calls it on its output texture;
//! the egui bridge calls it on an offscreen texture that it then copies into egui's pass.

use std::collections::HashMap;

use bytemuck::{Pod, Zeroable};
use egui_wgpu::wgpu;
use egui_wgpu::wgpu::util::DeviceExt;
use glam::Vec3;

use super::camera::Camera;
use super::mesh::{self, Mesh, RingDims, Vertex};
use super::scene::{
    BearingDims, Instance, MeshKind, SceneSnapshot, build_instances, hidden_behind_shaft, palette,
};

mod direct;

mod targets;

/// Colour format of every target the scene draws into: sRGB, so the shader writes linear light
/// and the rasteriser encodes it.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// The same texels read without decoding (how the blit copies them into egui's gamma-space
/// target).
pub const COLOR_FORMAT_RAW: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Depth format.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The WGSL sources, compiled into the binary.
pub const SCENE_WGSL: &str = include_str!("../../../shaders/scene.wgsl");
/// Whether the 3D view is sampled through a non-sRGB view of its sRGB texture (reinterpreting
/// formats: wgpu's downlevel flag VIEW_FORMATS). WebGL2 lacks it, so the browser build draws
/// the 3D view into a non-sRGB texture ([`SCENE_FORMAT`]) and its fragment shader encodes
/// ([`SCENE_ENCODES`]): the same bytes up to rounding, and the blit a plain copy. (Sampling
/// an sRGB texture and encoding again in the blit, as this build did first, cost SwiftShader
/// about 14 ms of a 53 ms frame, measured; the blend of the trail's quads is then done on
/// encoded values, a difference too faint to see.)
const RAW_VIEWS: bool = !cfg!(target_arch = "wasm32");

/// The format the 3D view draws into: [`COLOR_FORMAT`], or [`COLOR_FORMAT_RAW`] with the
/// shader encoding where views cannot reinterpret formats.
pub const SCENE_FORMAT: wgpu::TextureFormat = if RAW_VIEWS {
    COLOR_FORMAT
} else {
    COLOR_FORMAT_RAW
};

/// Whether the 3D view's fragment shader writes sRGB-encoded colours itself (into a
/// non-sRGB [`SCENE_FORMAT`]).
const SCENE_ENCODES: bool = !RAW_VIEWS;

/// The blit shader.
pub const BLIT_WGSL: &str = include_str!("../../../shaders/blit.wgsl");

/// Per-frame uniforms. Keep in sync with `Globals` in `shaders/scene.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    light_dir: [f32; 4],
    section: [f32; 4],
}

/// A pass that draws the scene into `view` (resolved into `resolve`, if any, when
/// multisampled), starting from `load`, with the depth buffer `depth` cleared.
fn scene_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    (view, resolve_target): (&wgpu::TextureView, Option<&wgpu::TextureView>),
    load: wgpu::LoadOp<wgpu::Color>,
    depth: &wgpu::TextureView,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            resolve_target,
            ops: wgpu::Operations {
                load,
                store: wgpu::StoreOp::Store,
            },
            depth_slice: None,
        })],
        depth_stencil_attachment: Some(cleared_depth(depth)),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// `view` as a pass's depth attachment, cleared to the far plane and not kept.
fn cleared_depth(view: &wgpu::TextureView) -> wgpu::RenderPassDepthStencilAttachment<'_> {
    wgpu::RenderPassDepthStencilAttachment {
        view,
        depth_ops: Some(wgpu::Operations {
            load: wgpu::LoadOp::Clear(1.0),
            store: wgpu::StoreOp::Discard,
        }),
        stencil_ops: None,
    }
}

/// The instance ranges of one frame's meshes.
struct Ranges {
    opaque: Vec<(MeshKind, std::ops::Range<u32>)>,
    trail: std::ops::Range<u32>,
    overlay: std::ops::Range<u32>,
}

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
}

struct Targets {
    size: [u32; 2],
    depth: wgpu::TextureView,
    msaa: Option<wgpu::TextureView>,
    /// The offscreen resolve texture used by the egui bridge: texture, sRGB view, blit bind
    /// group, raw view.
    offscreen: Option<(
        wgpu::Texture,
        wgpu::TextureView,
        wgpu::BindGroup,
        wgpu::TextureView,
    )>,
}

/// A view to draw into and its size in pixels.
#[derive(Clone, Copy)]
pub struct DrawTarget<'a> {
    /// A single-sampled [`COLOR_FORMAT`] view.
    pub view: &'a wgpu::TextureView,
    /// Its size, pixels.
    pub size: [u32; 2],
}

/// Long-lived GPU state of the 3D view.
pub struct SceneRenderer {
    module: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    /// The pipelines for drawing straight into egui's target ([`Self::render_direct`]), built
    /// for its format and orientation at first use.
    direct: Option<DirectPipelines>,
    /// Opaque meshes, both faces (the section view).
    opaque: wgpu::RenderPipeline,
    /// Opaque meshes, back faces culled (the other views).
    opaque_culled: wgpu::RenderPipeline,
    transparent: wgpu::RenderPipeline,
    /// Blended, over everything (no depth test): the lines of contact.
    overlay: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    globals_bind: wgpu::BindGroup,
    meshes: HashMap<MeshKind, GpuMesh>,
    mesh_dims: Option<BearingDims>,
    instances: wgpu::Buffer,
    instance_capacity: usize,
    sample_count: u32,
    targets: Option<Targets>,
    blit_layout: wgpu::BindGroupLayout,
    blit_sampler: wgpu::Sampler,
    blit_pipelines: HashMap<(wgpu::TextureFormat, bool), wgpu::RenderPipeline>,
    /// Whether the blit draws for a target whose rows count from the bottom.
    flip_y: bool,
    blit_module: wgpu::ShaderModule,
    blit_pipeline_layout: wgpu::PipelineLayout,
    /// Linear scale of the offscreen 3D view against its panel (1 = full resolution); the blit
    /// upscales it with linear filtering.
    internal_scale: f32,
}

/// What a scene pipeline draws into.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ScenePipeline {
    format: wgpu::TextureFormat,
    samples: u32,
    /// Whether the shader encodes sRGB itself (a non-sRGB target).
    encode: bool,
    /// Front faces wound clockwise: the projection mirrored in y (a target whose rows count
    /// from the bottom).
    clockwise: bool,
}

/// How a scene pipeline blends and tests depth.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Layer {
    /// Written to the depth buffer, not blended.
    Opaque,
    /// Blended, depth-tested, not written (the trail, the load zone).
    Blended,
    /// Blended over everything: no depth test (the lines of contact, an X-ray).
    Overlay,
}

/// Builds one of the scene's pipelines (`cull`: back faces culled).
fn scene_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    spec: ScenePipeline,
    label: &str,
    layer: Layer,
    cull: bool,
) -> wgpu::RenderPipeline {
    let transparent = layer != Layer::Opaque;
    let vertex_layout = wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<Vertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
    };
    let instance_layout = wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<Instance>() as u64,
        step_mode: wgpu::VertexStepMode::Instance,
        attributes: &wgpu::vertex_attr_array![
            2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4,
            6 => Float32x4, 7 => Float32x4
        ],
    };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_main"),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            buffers: &[Some(vertex_layout), Some(instance_layout)],
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            front_face: if spec.clockwise {
                wgpu::FrontFace::Cw
            } else {
                wgpu::FrontFace::Ccw
            },
            // Back faces culled except in the section view, which shows the rings' insides as
            // caps, and for the trail quads, seen from either side. (On a software rasteriser
            // every back face rasterised and then hidden by the depth test costs; culling them
            // saved 1–2 ms of a 17 ms frame.)
            cull_mode: cull.then_some(wgpu::Face::Back),
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(!transparent),
            depth_compare: Some(if layer == Layer::Overlay {
                wgpu::CompareFunction::Always
            } else {
                wgpu::CompareFunction::LessEqual
            }),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: spec.samples,
            mask: !0,
            alpha_to_coverage_enabled: false,
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("fs_main"),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: &[("ENCODE_SRGB", f64::from(u8::from(spec.encode)))],
                ..Default::default()
            },
            targets: &[Some(wgpu::ColorTargetState {
                format: spec.format,
                blend: transparent.then_some(wgpu::BlendState::ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// The pipelines of [`SceneRenderer::render_direct`] for one target format and orientation,
/// and the fill of the view's background.
struct DirectPipelines {
    spec: ScenePipeline,
    opaque: wgpu::RenderPipeline,
    opaque_culled: wgpu::RenderPipeline,
    transparent: wgpu::RenderPipeline,
    overlay: wgpu::RenderPipeline,
    background: wgpu::RenderPipeline,
}

/// Where [`SceneRenderer::render_direct`] draws: egui's target itself, the 3D view's place in
/// it, and whether to clear the rest of it first.
pub struct DirectTarget<'a> {
    /// egui's target (single-sampled).
    pub view: &'a wgpu::TextureView,
    /// Its format.
    pub format: wgpu::TextureFormat,
    /// Its size, pixels.
    pub size: [u32; 2],
    /// The 3D view's rectangle in it, pixels from the top left: x, y, width, height.
    pub viewport: [u32; 4],
    /// The part of it drawn into (the viewport within egui's clip rectangle), the same way.
    pub scissor: [u32; 4],
    /// Clear the whole target to this colour first (a frame drawn whole), else keep it.
    pub clear: Option<wgpu::Color>,
}

impl SceneRenderer {
    /// Builds the pipelines; `msaa_4x` asks for 4× multisampling (use
    /// [`supports_msaa_4x`] to decide).
    pub fn new(device: &wgpu::Device, msaa_4x: bool) -> Self {
        let sample_count = if msaa_4x { 4 } else { 1 };
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("ballpass scene"),
            source: wgpu::ShaderSource::Wgsl(SCENE_WGSL.into()),
        });
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("ballpass globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let globals_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ballpass globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let globals_bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("ballpass globals"),
            layout: &globals_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("ballpass scene"),
            bind_group_layouts: &[Some(&globals_layout)],
            immediate_size: 0,
        });
        let spec = ScenePipeline {
            format: SCENE_FORMAT,
            samples: sample_count,
            encode: SCENE_ENCODES,
            clockwise: false,
        };
        let make = |label: &str, layer: Layer, cull: bool| {
            scene_pipeline(device, &module, &layout, spec, label, layer, cull)
        };
        let opaque = make("ballpass opaque, two-sided", Layer::Opaque, false);
        let opaque_culled = make("ballpass opaque", Layer::Opaque, true);
        let transparent = make("ballpass trail", Layer::Blended, false);
        let overlay = make("ballpass contact lines", Layer::Overlay, false);
        let instance_capacity = 256;
        let instances = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("ballpass instances"),
            size: (instance_capacity * std::mem::size_of::<Instance>()) as u64,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let blit_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("ballpass blit"),
            source: wgpu::ShaderSource::Wgsl(BLIT_WGSL.into()),
        });
        let blit_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ballpass blit"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let blit_pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("ballpass blit"),
            bind_group_layouts: &[Some(&blit_layout)],
            immediate_size: 0,
        });
        let blit_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("ballpass blit"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        Self {
            module,
            layout,
            direct: None,
            opaque,
            opaque_culled,
            transparent,
            overlay,
            globals,
            globals_bind,
            meshes: HashMap::new(),
            mesh_dims: None,
            instances,
            instance_capacity,
            sample_count,
            targets: None,
            blit_layout,
            blit_sampler,
            blit_pipelines: HashMap::new(),
            flip_y: false,
            blit_module,
            blit_pipeline_layout,
            internal_scale: 1.0,
        }
    }

    /// Sets the internal resolution of the offscreen 3D view (for the egui bridge) as a linear
    /// fraction of its panel's pixels, clamped to [0.25, 1]: see [`default_scene_scale`].
    pub fn set_internal_scale(&mut self, scale: f32) {
        self.internal_scale = if scale.is_finite() {
            scale.clamp(0.25, 1.0)
        } else {
            1.0
        };
    }

    /// The internal resolution's linear scale.
    pub fn internal_scale(&self) -> f32 {
        self.internal_scale
    }

    /// MSAA samples in use (1 or 4).
    pub fn sample_count(&self) -> u32 {
        self.sample_count
    }

    /// Draws `snapshot` seen by `camera` into `target.view` (a single-sampled [`COLOR_FORMAT`]
    /// view of `target.size` pixels), clearing it first.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: DrawTarget<'_>,
        snapshot: &SceneSnapshot,
        camera: &Camera,
    ) {
        let keep_offscreen = self.targets.as_ref().is_some_and(|t| t.offscreen.is_some());
        self.ensure_targets(device, target.size, keep_offscreen);
        self.draw(device, queue, encoder, Some(target), snapshot, camera);
    }

    /// Draws into the renderer's own offscreen texture (for the egui bridge); [`Self::blit`]
    /// then copies it into egui's pass.
    pub fn render_offscreen(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        size: [u32; 2],
        snapshot: &SceneSnapshot,
        camera: &Camera,
    ) {
        let k = self.internal_scale;
        let size = size.map(|n| ((n as f32 * k).round() as u32).max(1));
        self.ensure_targets(device, size, true);
        self.draw(device, queue, encoder, None, snapshot, camera);
    }

    /// Uploads the frame's uniforms (the projection for `aspect`, mirrored in y when
    /// `mirror_y`) and instances; returns the instance ranges to draw.
    fn upload(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        snapshot: &SceneSnapshot,
        camera: &Camera,
        aspect: f32,
        mirror_y: bool,
    ) -> Ranges {
        self.ensure_meshes(device, &snapshot.dims);
        let eye = camera.eye();
        // Key light from the upper left, in front of the bearing, following the camera's yaw so
        // that every view is lit from the front.
        let light = (eye.normalize() + Vec3::new(-0.6, 0.9, 0.0)).normalize();
        let mut view_proj = camera.view_proj(aspect);
        if mirror_y {
            view_proj = glam::Mat4::from_scale(Vec3::new(1.0, -1.0, 1.0)) * view_proj;
        }
        let g = Globals {
            view_proj: view_proj.to_cols_array_2d(),
            eye: [eye.x, eye.y, eye.z, 1.0],
            light_dir: [light.x, light.y, light.z, 0.0],
            // Cut away the half towards +x (the viewer's right in the section view).
            section: [1.0, 0.0, 0.0, f32::from(u8::from(snapshot.section))],
        };
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&g));

        let mut list = build_instances(snapshot);
        // Lines of contact are drawn over everything, except where the shaft hides their ball.
        list.overlay.retain(|i| {
            let centre = glam::Mat4::from_cols_array_2d(&i.model).transform_point3(Vec3::ZERO);
            !hidden_behind_shaft(snapshot, eye, centre)
        });
        let (opaque, trail) = (&list.opaque, &list.blended);
        let order = [
            MeshKind::OuterRing,
            MeshKind::InnerRing,
            MeshKind::Shaft,
            MeshKind::Cage,
            MeshKind::Ball,
            MeshKind::Cube,
        ];
        let mut all: Vec<Instance> =
            Vec::with_capacity(opaque.len() + trail.len() + list.overlay.len());
        let mut ranges: Vec<(MeshKind, std::ops::Range<u32>)> = Vec::new();
        for kind in order {
            let start = all.len() as u32;
            all.extend(opaque.iter().filter(|(k, _)| *k == kind).map(|(_, i)| *i));
            let end = all.len() as u32;
            if end > start {
                ranges.push((kind, start..end));
            }
        }
        let trail_range = all.len() as u32..(all.len() + trail.len()) as u32;
        all.extend_from_slice(trail);
        let overlay_range = all.len() as u32..(all.len() + list.overlay.len()) as u32;
        all.extend_from_slice(&list.overlay);
        if all.len() > self.instance_capacity {
            self.instance_capacity = all.len().next_power_of_two();
            self.instances = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("ballpass instances"),
                size: (self.instance_capacity * std::mem::size_of::<Instance>()) as u64,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
        }
        queue.write_buffer(&self.instances, 0, bytemuck::cast_slice(&all));
        Ranges {
            opaque: ranges,
            trail: trail_range,
            overlay: overlay_range,
        }
    }

    /// Records the meshes of `ranges` into `pass` with `opaque` (both faces), `opaque_culled`,
    /// `transparent` (the trail, the load zone) and `overlay` (the lines of contact).
    fn record(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        ranges: &Ranges,
        section: bool,
        [opaque, opaque_culled, transparent, overlay]: [&wgpu::RenderPipeline; 4],
    ) {
        pass.set_bind_group(0, &self.globals_bind, &[]);
        pass.set_vertex_buffer(1, self.instances.slice(..));
        pass.set_pipeline(if section { opaque } else { opaque_culled });
        for (kind, range) in &ranges.opaque {
            self.draw_mesh(pass, *kind, range);
        }
        for (pipeline, kind, range) in [
            (transparent, MeshKind::Quad, &ranges.trail),
            (overlay, MeshKind::Cube, &ranges.overlay),
        ] {
            if !range.is_empty() {
                pass.set_pipeline(pipeline);
                self.draw_mesh(pass, kind, range);
            }
        }
    }

    /// The instances `range` of mesh `kind`, with the pipeline set.
    fn draw_mesh(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        kind: MeshKind,
        range: &std::ops::Range<u32>,
    ) {
        if let Some(m) = self.meshes.get(&kind) {
            pass.set_vertex_buffer(0, m.vertices.slice(..));
            pass.set_index_buffer(m.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..m.count, 0, range.clone());
        }
    }

    fn draw(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: Option<DrawTarget<'_>>,
        snapshot: &SceneSnapshot,
        camera: &Camera,
    ) {
        let size = self.targets.as_ref().map_or([1, 1], |t| t.size);
        let aspect = size[0].max(1) as f32 / size[1].max(1) as f32;
        let ranges = self.upload(device, queue, snapshot, camera, aspect, false);
        let Some(targets) = &self.targets else {
            return;
        };
        let resolve = match (&target, &targets.offscreen) {
            (Some(t), _) => t.view,
            (None, Some((_, v, _, _))) => v,
            (None, None) => return,
        };
        let (view, resolve_target) = match &targets.msaa {
            Some(m) => (m, Some(resolve)),
            None => (resolve, None),
        };
        let bg = palette::BACKGROUND;
        let bg_channel = |k: usize| {
            if SCENE_ENCODES {
                f64::from(bg[k])
            } else {
                srgb_to_linear(bg[k])
            }
        };
        // Clear colours are linear for an sRGB target, stored as given otherwise.
        let clear = wgpu::LoadOp::Clear(wgpu::Color {
            r: bg_channel(0),
            g: bg_channel(1),
            b: bg_channel(2),
            a: 1.0,
        });
        let mut pass = scene_pass(
            encoder,
            "ballpass scene",
            (view, resolve_target),
            clear,
            &targets.depth,
        );
        self.record(
            &mut pass,
            &ranges,
            snapshot.section,
            [
                &self.opaque,
                &self.opaque_culled,
                &self.transparent,
                &self.overlay,
            ],
        );
    }
}

/// The sRGB transfer function's inverse, for clear colours.
pub fn srgb_to_linear(c: f32) -> f64 {
    let c = f64::from(c);
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Multisampling choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Msaa {
    /// 4× on a hardware GPU, off on a software rasteriser (see [`default_msaa_4x`]).
    #[default]
    Auto,
    /// No multisampling.
    Off,
    /// 4× where the adapter supports it.
    X4,
}

/// The default: 4× MSAA on hardware adapters that support it; off on CPU adapters (lavapipe,
/// llvmpipe), where it was measured to halve the frame rate of a 1280×720 frame with panels
/// (14 against 30 frames/s on 2 cores) for edges that egui's own anti-aliasing does not cover.
pub fn default_msaa_4x(adapter: &wgpu::Adapter) -> bool {
    adapter.get_info().device_type != wgpu::DeviceType::Cpu && supports_msaa_4x(adapter)
}

/// Linear scale of the 3D view's internal resolution on a software rasteriser (lavapipe,
/// llvmpipe, SwiftShader): the fragment work of the 3D view is most of a frame there, and at
/// this scale it falls to CPU_SCENE_SCALE² of full resolution; the view is upscaled with linear
/// filtering into its panel. The panels (text, plots) are always drawn at full resolution.
pub const CPU_SCENE_SCALE: f32 = 0.75;

/// The default internal scale of the 3D view: 1 on hardware GPUs, [`CPU_SCENE_SCALE`] on CPU
/// adapters.
pub fn default_scene_scale(adapter: &wgpu::Adapter) -> f32 {
    if adapter.get_info().device_type == wgpu::DeviceType::Cpu {
        CPU_SCENE_SCALE
    } else {
        1.0
    }
}

/// Whether the adapter can render [`COLOR_FORMAT`] and [`DEPTH_FORMAT`] with 4× MSAA.
pub fn supports_msaa_4x(adapter: &wgpu::Adapter) -> bool {
    let ok = |f| {
        adapter
            .get_texture_format_features(f)
            .flags
            .contains(wgpu::TextureFormatFeatureFlags::MULTISAMPLE_X4)
    };
    ok(COLOR_FORMAT) && ok(DEPTH_FORMAT)
}
