//! Drawing straight into the caller's pass (the window's surface) and the blit of the
//! offscreen scene into it.

use super::*;

impl SceneRenderer {
    /// Draws `snapshot` straight into egui's target (`target.viewport` of it, over its
    /// background) in a pass of its own before egui's, at the target's resolution, instead of
    /// into the offscreen texture that [`Self::blit`] then copies. For the browser's WebGL2
    /// canvas (single-sampled): on SwiftShader the offscreen texture's copy cost about as much
    /// as drawing the scene (measured, README). The rows of a target whose rows count from the
    /// bottom ([`Self::set_flip_y`]) are mirrored. egui's pass must then keep (load) what this
    /// drew, and the callback's [`Self::blit`] draws nothing.
    #[allow(clippy::too_many_arguments)]
    pub fn render_direct(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &DirectTarget<'_>,
        snapshot: &SceneSnapshot,
        camera: &Camera,
    ) {
        let [w, h] = target.size;
        let [x, y, vw, vh] = target.viewport;
        let [sx, sy, sw, sh] = target.scissor;
        if vw == 0 || vh == 0 || sw == 0 || sh == 0 || x + vw > w || y + vh > h {
            return;
        }
        let spec = ScenePipeline {
            format: target.format,
            samples: 1,
            encode: !target.format.is_srgb(),
            clockwise: self.flip_y,
        };
        if self.direct.as_ref().map(|d| d.spec) != Some(spec) {
            self.direct = Some(self.direct_pipelines(device, spec));
        }
        if !self.can_draw_direct() {
            return;
        }
        self.ensure_targets(device, target.size, false);
        let ranges = self.upload(
            device,
            queue,
            snapshot,
            camera,
            vw as f32 / vh as f32,
            self.flip_y,
        );
        let (Some(targets), Some(direct)) = (&self.targets, &self.direct) else {
            return;
        };
        // Rows from the bottom where the target counts them so.
        let (vy, sy) = if self.flip_y {
            (h - y - vh, h - sy - sh)
        } else {
            (y, sy)
        };
        let mut pass = scene_pass(
            encoder,
            "ballpass scene, direct",
            (target.view, None),
            target.clear.map_or(wgpu::LoadOp::Load, wgpu::LoadOp::Clear),
            &targets.depth,
        );
        pass.set_viewport(x as f32, vy as f32, vw as f32, vh as f32, 0.0, 1.0);
        pass.set_scissor_rect(sx, sy, sw, sh);
        pass.set_pipeline(&direct.background);
        pass.draw(0..3, 0..1);
        self.record(
            &mut pass,
            &ranges,
            snapshot.section,
            [
                &direct.opaque,
                &direct.opaque_culled,
                &direct.transparent,
                &direct.overlay,
            ],
        );
    }

    /// Whether [`Self::render_direct`] can draw: it draws single-sampled, so not with MSAA
    /// (which the offscreen texture resolves).
    pub fn can_draw_direct(&self) -> bool {
        self.sample_count == 1
    }

    pub(super) fn direct_pipelines(
        &self,
        device: &wgpu::Device,
        spec: ScenePipeline,
    ) -> DirectPipelines {
        let make = |label: &str, layer: Layer, cull: bool| {
            scene_pipeline(device, &self.module, &self.layout, spec, label, layer, cull)
        };
        let bg = palette::BACKGROUND;
        // The background colour as the target stores it (sRGB-encoded either way: an sRGB
        // target encodes the linear value written).
        let colour = if spec.format.is_srgb() {
            bg.map(|c| srgb_to_linear(c) as f32)
        } else {
            bg
        };
        let constants = [
            ("BG_R", f64::from(colour[0])),
            ("BG_G", f64::from(colour[1])),
            ("BG_B", f64::from(colour[2])),
        ];
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("ballpass 3d background"),
            bind_group_layouts: &[],
            immediate_size: 0,
        });
        let background = self.fullscreen_pipeline(
            device,
            "ballpass 3d background",
            &layout,
            false,
            ("fs_background", &constants),
            spec.format,
            Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(false),
                depth_compare: Some(wgpu::CompareFunction::Always),
                stencil: wgpu::StencilState::default(),
                bias: wgpu::DepthBiasState::default(),
            }),
        );
        DirectPipelines {
            spec,
            opaque: make("ballpass opaque, two-sided, direct", Layer::Opaque, false),
            opaque_culled: make("ballpass opaque, direct", Layer::Opaque, true),
            transparent: make("ballpass trail, direct", Layer::Blended, false),
            overlay: make("ballpass contact lines, direct", Layer::Overlay, false),
            background,
        }
    }

    /// Copies the offscreen 3D view into an egui render pass targeting `format`; egui has set
    /// the viewport to the 3D panel.
    pub fn blit(&self, pass: &mut wgpu::RenderPass<'static>) -> bool {
        let (
            Some(Targets {
                offscreen: Some((_, _, bind, _)),
                ..
            }),
            Some(pipeline),
        ) = (&self.targets, self.blit_pipelines.values().next())
        else {
            return false;
        };
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, bind, &[]);
        pass.draw(0..3, 0..1);
        true
    }

    /// Whether egui's target counts its rows from the bottom (WebGL's default framebuffer, see
    /// `egui_wgpu::Renderer::set_flip_y`): the blit then flips its output. Takes effect at the
    /// next [`Self::prepare_blit`].
    pub fn set_flip_y(&mut self, on: bool) {
        self.flip_y = on;
    }

    /// Builds the blit pipeline for egui's target format (once per format and flip).
    pub fn prepare_blit(&mut self, device: &wgpu::Device, format: wgpu::TextureFormat) {
        let key = (format, self.flip_y);
        if self.blit_pipelines.contains_key(&key) {
            return;
        }
        self.blit_pipelines.clear();
        // The texels arrive sRGB-encoded (the raw view of an sRGB texture, or a non-sRGB
        // texture the shader encoded into).
        let entry = if format.is_srgb() {
            "fs_linear"
        } else {
            "fs_gamma"
        };
        let p = self.fullscreen_pipeline(
            device,
            "ballpass blit",
            &self.blit_pipeline_layout,
            self.flip_y,
            (entry, &[]),
            format,
            None,
        );
        self.blit_pipelines.insert(key, p);
    }

    /// A pipeline of `shaders/blit.wgsl`'s full-screen triangle (`vs_main`, mirrored in y when
    /// `flip_y`) drawing `fragment` (entry point, override constants) unblended into `format`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn fullscreen_pipeline(
        &self,
        device: &wgpu::Device,
        label: &str,
        layout: &wgpu::PipelineLayout,
        flip_y: bool,
        (entry, constants): (&str, &[(&str, f64)]),
        format: wgpu::TextureFormat,
        depth_stencil: Option<wgpu::DepthStencilState>,
    ) -> wgpu::RenderPipeline {
        let flip = [("FLIP_Y", f64::from(u8::from(flip_y)))];
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(label),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module: &self.blit_module,
                entry_point: Some("vs_main"),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &flip,
                    ..Default::default()
                },
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &self.blit_module,
                entry_point: Some(entry),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants,
                    ..Default::default()
                },
                targets: &[Some(wgpu::ColorTargetState {
                    format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        })
    }
}
