//! The renderer's GPU resources, made when they change: the meshes of a bearing's dimensions,
//! the colour, depth and multisample targets of a size.

use super::*;

impl SceneRenderer {
    pub(super) fn upload_mesh(device: &wgpu::Device, m: &Mesh) -> GpuMesh {
        GpuMesh {
            vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("ballpass mesh vertices"),
                contents: bytemuck::cast_slice(&m.vertices),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("ballpass mesh indices"),
                contents: bytemuck::cast_slice(&m.indices),
                usage: wgpu::BufferUsages::INDEX,
            }),
            count: m.indices.len() as u32,
        }
    }

    /// (Re)builds the meshes when the bearing's dimensions change.
    pub(super) fn ensure_meshes(&mut self, device: &wgpu::Device, d: &BearingDims) {
        if self.mesh_dims.as_ref() == Some(d) {
            return;
        }
        let slices = 72;
        let rb = 0.5 * d.ball_diameter;
        let ring =
            |back_diameter: f32, land_radius: f32, raceway_diameter: f32, groove: f32| RingDims {
                back_radius: 0.5 * back_diameter,
                land_radius,
                raceway_radius: 0.5 * raceway_diameter,
                groove_radius: groove,
                width: d.width,
            };
        let outer = mesh::outer_ring(
            &ring(
                d.outside_diameter,
                d.outer_land_radius(),
                d.outer_raceway_diameter,
                d.outer_groove_radius,
            ),
            slices,
        );
        let inner = mesh::inner_ring(
            &ring(
                d.bore_diameter,
                d.inner_land_radius(),
                d.inner_raceway_diameter,
                d.inner_groove_radius,
            ),
            slices,
        );
        let meshes = [
            (MeshKind::OuterRing, outer),
            (MeshKind::InnerRing, inner),
            (MeshKind::Ball, mesh::sphere(1.0, 12, 24)),
            (
                MeshKind::Cage,
                mesh::cage(d.ball_count, rb, 0.5 * d.pitch_diameter, slices),
            ),
            (
                MeshKind::Shaft,
                mesh::shaft(0.49 * d.bore_diameter, d.shaft_length(), 64),
            ),
            (MeshKind::Quad, mesh::quad()),
            (MeshKind::Cube, mesh::boxed([0.0; 3], [0.5; 3], 0.0)),
        ];
        self.meshes = meshes
            .iter()
            .map(|(k, m)| (*k, Self::upload_mesh(device, m)))
            .collect();
        self.mesh_dims = Some(*d);
    }

    pub(super) fn ensure_targets(
        &mut self,
        device: &wgpu::Device,
        size: [u32; 2],
        offscreen: bool,
    ) {
        let fresh = match &self.targets {
            Some(t) => t.size != size || (offscreen && t.offscreen.is_none()),
            None => true,
        };
        if !fresh {
            return;
        }
        let extent = wgpu::Extent3d {
            width: size[0].max(1),
            height: size[1].max(1),
            depth_or_array_layers: 1,
        };
        let tex = |label: &str, format, samples, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: extent,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let depth = tex(
            "ballpass depth",
            DEPTH_FORMAT,
            self.sample_count,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        )
        .create_view(&wgpu::TextureViewDescriptor::default());
        let msaa = (self.sample_count > 1).then(|| {
            tex(
                "ballpass msaa",
                SCENE_FORMAT,
                self.sample_count,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            )
            .create_view(&wgpu::TextureViewDescriptor::default())
        });
        let offscreen = offscreen.then(|| {
            let t = device.create_texture(&wgpu::TextureDescriptor {
                label: Some("ballpass 3d view"),
                size: extent,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: SCENE_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: if RAW_VIEWS { &[COLOR_FORMAT_RAW] } else { &[] },
            });
            let v = t.create_view(&wgpu::TextureViewDescriptor::default());
            let raw = t.create_view(&wgpu::TextureViewDescriptor {
                // The texels as stored, sRGB-encoded (a non-sRGB view of either format).
                format: Some(COLOR_FORMAT_RAW),
                ..Default::default()
            });
            let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("ballpass blit"),
                layout: &self.blit_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(&raw),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::Sampler(&self.blit_sampler),
                    },
                ],
            });
            (t, v, bind, raw)
        });
        self.targets = Some(Targets {
            size,
            depth,
            msaa,
            offscreen,
        });
    }
}
