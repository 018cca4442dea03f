// The skybox: a six-image cubemap seen along each pixel's view ray, with the sun disc on top.

struct Globals {
    view_proj: mat4x4<f32>,
    inv_view_proj: mat4x4<f32>,
    camera: vec4<f32>,
    sun: vec4<f32>,
    zenith: vec4<f32>,
    horizon: vec4<f32>,
    params: vec4<f32>,
};

@group(0) @binding(0) var<uniform> g: Globals;
@group(1) @binding(0) var sky_texture: texture_cube<f32>;
@group(1) @binding(1) var sky_sampler: sampler;

struct SkyOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) ndc: vec2<f32>,
};

@vertex
fn vs_sky(@builtin(vertex_index) i: u32) -> SkyOut {
    let p = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u)) * 2.0 - 1.0;
    var out: SkyOut;
    out.clip = vec4<f32>(p, 1.0, 1.0);
    out.ndc = p;
    return out;
}

@fragment
fn fs_sky(in: SkyOut) -> @location(0) vec4<f32> {
    let far = g.inv_view_proj * vec4<f32>(in.ndc, 1.0, 1.0);
    let near = g.inv_view_proj * vec4<f32>(in.ndc, 0.0, 1.0);
    let ray = normalize(far.xyz / far.w - near.xyz / near.w);
    let colour = textureSample(sky_texture, sky_sampler, ray).rgb;
    let disc = smoothstep(0.9995, 0.9998, dot(ray, g.sun.xyz));
    return vec4<f32>(colour + vec3<f32>(1.0, 0.9, 0.7) * disc * 4.0, 1.0);
}
