// Terrain, water and sky for landform-view: Blinn-Phong from a directional sun, exponential fog
// towards the horizon colour, a procedural sky with a sun disc.

// (Globals, `g`, `vs_sky`, `view_ray` and `sun_disc` come from prelude.wgsl.)

struct Chunk {
    // xyz: the chunk mesh's origin relative to the render origin.
    offset: vec4<f32>,
};

@group(1) @binding(0) var<uniform> chunk: Chunk;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) albedo: vec3<f32>,
};

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let low = c / 12.92;
    let high = pow((c + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return select(high, low, c <= vec3<f32>(0.04045));
}

@vertex
fn vs_terrain(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    let world = v.position + chunk.offset.xyz;
    out.clip = g.view_proj * vec4<f32>(world, 1.0);
    out.world = world;
    out.normal = v.normal;
    out.albedo = srgb_to_linear(v.color.rgb);
    return out;
}

fn fog(colour: vec3<f32>, world: vec3<f32>) -> vec3<f32> {
    let distance = length(world - g.camera.xyz);
    let amount = 1.0 - exp(-distance * g.camera.w);
    return mix(colour, g.horizon.rgb, clamp(amount, 0.0, 1.0));
}

fn shade(albedo: vec3<f32>, n: vec3<f32>, world: vec3<f32>, shininess: f32) -> vec3<f32> {
    let l = g.sun.xyz;
    let v = normalize(g.camera.xyz - world);
    let h = normalize(l + v);
    let diffuse = max(dot(n, l), 0.0);
    let specular = pow(max(dot(n, h), 0.0), shininess) * g.sun.w * step(0.0, dot(n, l));
    let sun_colour = vec3<f32>(1.0, 0.96, 0.88);
    let ambient = g.params.z * mix(g.horizon.rgb, g.zenith.rgb, 0.5 + 0.5 * n.y);
    return albedo * (ambient + diffuse * sun_colour) + specular * sun_colour;
}

@fragment
fn fs_terrain(in: VertexOut) -> @location(0) vec4<f32> {
    var n = normalize(in.normal);
    if (g.params.x > 0.5) {
        // Flat shading: the face normal from the screen-space derivatives of the position.
        n = normalize(cross(dpdx(in.world), dpdy(in.world)));
        if (n.y < 0.0) { n = -n; }
    }
    let lit = shade(in.albedo, n, in.world, 24.0);
    return vec4<f32>(fog(lit, in.world), 1.0);
}

// Water: a plane at the water level around the camera, drawn after the terrain.
@vertex
fn vs_water(@builtin(vertex_index) i: u32) -> VertexOut {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let c = corners[i] * 20000.0;
    let world = vec3<f32>(g.camera.x + c.x, g.params.y, g.camera.z + c.y);
    var out: VertexOut;
    out.clip = g.view_proj * vec4<f32>(world, 1.0);
    out.world = world;
    out.normal = vec3<f32>(0.0, 1.0, 0.0);
    out.albedo = vec3<f32>(0.02, 0.09, 0.16);
    return out;
}

@fragment
fn fs_water(in: VertexOut) -> @location(0) vec4<f32> {
    let lit = shade(in.albedo, vec3<f32>(0.0, 1.0, 0.0), in.world, 96.0);
    return vec4<f32>(fog(lit, in.world), 0.82);
}

// Sky: the gradient from horizon to zenith along the view ray, with the sun disc and its glow.
@fragment
fn fs_sky(in: SkyOut) -> @location(0) vec4<f32> {
    let ray = view_ray(in.ndc);
    let up = clamp(ray.y, 0.0, 1.0);
    var colour = mix(g.horizon.rgb, g.zenith.rgb, pow(up, 0.6));
    if (ray.y < 0.0) {
        colour = g.horizon.rgb * (1.0 + 0.4 * ray.y);
    }
    let sun = dot(ray, g.sun.xyz);
    let disc = sun_disc(ray);
    let glow = pow(max(sun, 0.0), 256.0) * 0.35;
    colour = colour + vec3<f32>(1.0, 0.9, 0.7) * (disc * 4.0 + glow);
    return vec4<f32>(colour, 1.0);
}
