// The bearing scene: instanced meshes, Blinn-Phong lighting, an optional section cut.
//
// Colours come in as sRGB, are converted to linear once per vertex, lit in linear space and
// written linear into an sRGB-format target, whose encoding the rasteriser does in fixed function
// (cheaper than a per-fragment pow on a software rasteriser).

// Keep in sync with `Globals` in src/render/renderer.rs.
struct Globals {
    view_proj: mat4x4<f32>,
    // Camera position (w unused).
    eye: vec4<f32>,
    // Direction towards the key light (w unused).
    light_dir: vec4<f32>,
    // Section plane normal (xyz) through the origin; w = 1 cuts, 0 does not.
    section: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

// Whether the target is a non-sRGB texture (WebGL2's 3D view, see `SCENE_FORMAT`): the colour
// is then sRGB-encoded here, as an sRGB target's rasteriser would.
override ENCODE_SRGB: bool = false;

// Keep in sync with `mesh::Vertex`.
struct VertexInput {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

// Keep in sync with `scene::Instance`.
struct InstanceInput {
    @location(2) m0: vec4<f32>,
    @location(3) m1: vec4<f32>,
    @location(4) m2: vec4<f32>,
    @location(5) m3: vec4<f32>,
    @location(6) color: vec4<f32>,
    // x: cut by the section plane; y: unlit; z: specular strength.
    @location(7) params: vec4<f32>,
};

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
    @location(3) params: vec4<f32>,
};

@vertex
fn vs_main(v: VertexInput, i: InstanceInput) -> VsOut {
    let model = mat4x4<f32>(i.m0, i.m1, i.m2, i.m3);
    let world = model * vec4<f32>(v.position, 1.0);
    var out: VsOut;
    out.clip = globals.view_proj * world;
    out.world = world.xyz;
    // Models are rotations, translations and axis-aligned scales of axis-aligned faces, for
    // which the transformed normal keeps its direction once normalised.
    out.normal = normalize((model * vec4<f32>(v.normal, 0.0)).xyz);
    out.color = vec4<f32>(srgb_to_linear(i.color.rgb), i.color.a);
    out.params = i.params;
    return out;
}

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let lo = c / 12.92;
    let hi = pow((c + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return select(hi, lo, c <= vec3<f32>(0.04045));
}

// x^64 by squaring (Blinn-Phong highlight), cheaper than pow.
fn pow64(x: f32) -> f32 {
    var y = x * x;
    y = y * y;
    y = y * y;
    y = y * y;
    y = y * y;
    return y * y;
}

fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - vec3<f32>(0.055);
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

fn output(c: vec4<f32>) -> vec4<f32> {
    if (ENCODE_SRGB) {
        return vec4<f32>(linear_to_srgb(clamp(c.rgb, vec3<f32>(0.0), vec3<f32>(1.0))), c.a);
    }
    return c;
}

@fragment
fn fs_main(in: VsOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    if (globals.section.w > 0.5 && in.params.x > 0.5 && dot(in.world, globals.section.xyz) > 0.0) {
        discard;
    }
    let base = in.color.rgb;
    if (in.params.y > 0.5) {
        return output(vec4<f32>(base, in.color.a));
    }
    if (!front) {
        // The inside of a ring cut open by the section plane: a flat, darker cap.
        return output(vec4<f32>(base * 0.2, 1.0));
    }
    let n = normalize(in.normal);
    let l = normalize(globals.light_dir.xyz);
    let view_dir = normalize(globals.eye.xyz - in.world);
    let h = normalize(l + view_dir);
    let key = max(dot(n, l), 0.0);
    let fill = 0.3 * max(dot(n, normalize(vec3<f32>(-0.5, -0.3, 0.6))), 0.0);
    let rim = 0.15 * pow(1.0 - max(dot(n, view_dir), 0.0), 2.0);
    let spec = in.params.z * pow64(max(dot(n, h), 0.0));
    let c = base * (0.16 + 0.78 * key + fill) + vec3<f32>(spec + rim);
    return output(vec4<f32>(c, in.color.a));
}
