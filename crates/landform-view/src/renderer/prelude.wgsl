// Shared by every shader of landform-view (prepended to each at build time): the per-frame
// globals, the full-screen sky triangle and the view ray through a pixel.

struct Globals {
    view_proj: mat4x4<f32>,
    inv_view_proj: mat4x4<f32>,
    // xyz: camera position relative to the render origin; w: fog density per metre.
    camera: vec4<f32>,
    // xyz: unit direction towards the sun; w: specular strength.
    sun: vec4<f32>,
    // The sky's light on ground facing up and facing the horizon (linear RGB).
    zenith: vec4<f32>,
    horizon: vec4<f32>,
    // x: 1 for flat shading; y: water level relative to the render origin; z: ambient;
    // w: 1 for the textured ground.
    params: vec4<f32>,
    // x: unused; y: metres per repeat of a ground texture; z: wind strength, 0 to 1; w: the
    // wind's clock in seconds.
    ground: vec4<f32>,
    // The sun's shadow cascades: light view-projections (relative to the render origin), the
    // view depth where each ends and the metres of one texel of each.
    shadow_matrices: array<mat4x4<f32>, 4>,
    shadow_ends: vec4<f32>,
    shadow_texels: vec4<f32>,
    // xyz: the camera's forward; w: 1 with shadows.
    view_dir: vec4<f32>,
    // The sunlight's colour on the ground (linear RGB).
    sun_colour: vec4<f32>,
    // The sky (Preetham): Perez's coefficients A to E for (Y, x, y), then the zenith's
    // (Y, x, y) over Perez's function there, and in w how much daylight is left.
    sky: array<vec4<f32>, 6>,
};

@group(0) @binding(0) var<uniform> g: Globals;

// Sky: one triangle over the screen; each pixel's view ray picks its colour.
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

// The unit view ray through a pixel at normalised device coordinates `ndc`.
fn view_ray(ndc: vec2<f32>) -> vec3<f32> {
    let far = g.inv_view_proj * vec4<f32>(ndc, 1.0, 1.0);
    let near = g.inv_view_proj * vec4<f32>(ndc, 0.0, 1.0);
    return normalize(far.xyz / far.w - near.xyz / near.w);
}

// The sun's disc along `ray`: 1 inside, 0 outside, soft at the rim (the sky adds its colour).
fn sun_disc(ray: vec3<f32>) -> f32 {
    return smoothstep(0.9995, 0.9998, dot(ray, g.sun.xyz));
}

// Perez's distribution for the three channels (Y, x, y) at a view ray `cos_theta` from the
// zenith and `gamma` radians from the sun.
fn perez(cos_theta: f32, gamma: f32) -> vec3<f32> {
    let a = g.sky[0].xyz;
    let b = g.sky[1].xyz;
    let c = g.sky[2].xyz;
    let d = g.sky[3].xyz;
    let e = g.sky[4].xyz;
    let cg = cos(gamma);
    return (vec3<f32>(1.0) + a * exp(b / max(cos_theta, 0.02)))
        * (vec3<f32>(1.0) + c * exp(d * gamma) + e * cg * cg);
}

// The clear sky's colour along the unit `ray` (linear, tone-mapped), as `Daylight::sky`
// computes it on the CPU; below the horizon the horizon's haze.
fn sky_colour(ray: vec3<f32>) -> vec3<f32> {
    let gamma = acos(clamp(dot(ray, g.sun.xyz), -1.0, 1.0));
    let yxy = g.sky[5].xyz * perez(max(ray.y, 0.02), gamma);
    let y = max(yxy.z, 1e-4);
    let cx = yxy.y / y * yxy.x;
    let cz = (1.0 - yxy.y - yxy.z) / y * yxy.x;
    let rgb = max(vec3<f32>(
        3.2406 * cx - 1.5372 * yxy.x - 0.4986 * cz,
        -0.9689 * cx + 1.8758 * yxy.x + 0.0415 * cz,
        0.0557 * cx - 0.2040 * yxy.x + 1.0570 * cz,
    ), vec3<f32>(0.0)) * 0.11 * g.sky[5].w;
    return vec3<f32>(1.0) - exp(-rgb) + vec3<f32>(0.004, 0.007, 0.016);
}
