// Copies the resolved 3D view into egui's render pass (the viewport is the 3D panel's rect).
// The 3D view's texels arrive still gamma-encoded: an sRGB texture sampled through a non-sRGB
// view, or (WebGL2, which cannot reinterpret formats) a non-sRGB texture the scene shader
// encoded into.

@group(0) @binding(0) var scene_texture: texture_2d<f32>;
@group(0) @binding(1) var scene_sampler: sampler;

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

// Set for a target whose rows count from the bottom (WebGL's default framebuffer, drawn into
// directly in the browser: `render::renderer::SceneRenderer::set_flip_y`).
override FLIP_Y: bool = false;

// One triangle covering the viewport.
@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> VsOut {
    let x = f32((i << 1u) & 2u);
    let y = f32(i & 2u);
    var out: VsOut;
    let cy = 1.0 - y * 2.0;
    out.clip = vec4<f32>(x * 2.0 - 1.0, select(cy, -cy, FLIP_Y), 0.0, 1.0);
    out.uv = vec2<f32>(x, y);
    return out;
}

// Target in gamma space (Rgba8Unorm, Bgra8Unorm: what egui prefers): copy the encoded values.
@fragment
fn fs_gamma(in: VsOut) -> @location(0) vec4<f32> {
    return textureSample(scene_texture, scene_sampler, in.uv);
}

// Target with sRGB encoding in hardware: decode first so the hardware re-encodes to the same.
@fragment
fn fs_linear(in: VsOut) -> @location(0) vec4<f32> {
    let c = textureSample(scene_texture, scene_sampler, in.uv);
    let lo = c.rgb / 12.92;
    let hi = pow((c.rgb + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return vec4<f32>(select(hi, lo, c.rgb <= vec3<f32>(0.04045)), c.a);
}

// Gamma-space target, texture sampled through its sRGB view (decoded: the browser build, where
// WebGL2 cannot reinterpret formats): encode again.

// The 3D view's background where it is drawn straight into egui's target (the browser's
// canvas): the colour as the target stores it.
override BG_R: f32 = 0.0;
override BG_G: f32 = 0.0;
override BG_B: f32 = 0.0;

@fragment
fn fs_background() -> @location(0) vec4<f32> {
    return vec4<f32>(BG_R, BG_G, BG_B, 1.0);
}
