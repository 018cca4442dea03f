// Terrain, plants, water and sky for landform-view: Blinn-Phong from a directional sun in
// cascaded shadows, ambient light from the sky, aerial perspective (fog towards the analytic
// sky behind each point), the daylight sky with a sun disc; textured ground
// from a layer array blended by per-vertex weights, triplanar on slopes, rock on cliffs and
// snow by altitude; instanced plants that dither out at their far distance; depth-only
// shadow casters.

// (Globals, `g`, `vs_sky`, `view_ray` and `sun_disc` come from prelude.wgsl.)

struct Chunk {
    // xyz: the chunk mesh's origin relative to the render origin.
    offset: vec4<f32>,
};

@group(1) @binding(0) var<uniform> chunk: Chunk;
// The ground's layers for terrain (0 rock, 1 snow, then the biomes'), a model's texture for
// plants.
@group(2) @binding(0) var layers: texture_2d_array<f32>;
@group(2) @binding(1) var layer_sampler: sampler;
// The sun's shadow cascades, one layer each, and their comparison sampler.
@group(0) @binding(1) var shadow_maps: texture_depth_2d_array;
@group(0) @binding(2) var shadow_sampler: sampler_comparison;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) color: vec4<f32>,
    @location(4) materials0: vec4<f32>,
    @location(5) materials1: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) albedo: vec3<f32>,
    @location(3) materials0: vec4<f32>,
    @location(4) materials1: vec4<f32>,
    // The share of the sky the point sees (ambient occlusion).
    @location(5) sky_seen: f32,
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
    out.materials0 = v.materials0;
    out.materials1 = v.materials1;
    out.sky_seen = v.color.a;
    return out;
}

// Aerial perspective: exponential fog by distance towards the colour of the air in the
// point's direction, the sky's a few degrees above the horizon there (bright and warm towards
// the sun, blue away from it; the horizon itself is whiter, being seen through far more air).
fn fog(colour: vec3<f32>, world: vec3<f32>) -> vec3<f32> {
    let to = world - g.camera.xyz;
    let distance = length(to);
    let amount = 1.0 - exp(-distance * g.camera.w);
    let ray = to / max(distance, 1e-3);
    let air = sky_colour(normalize(vec3<f32>(ray.x, max(ray.y, 0.12), ray.z)));
    return mix(colour, air, clamp(amount, 0.0, 1.0));
}

// The share of the sunlight that reaches `world` on a surface facing `n`: 1 in the open, 0 in
// shadow. The cascade is picked by view depth; the point is pushed off the surface along its
// normal by a texel or more (more where the sun grazes it) against shadow acne, and four
// filtered comparisons (each 2x2 texels) soften the edge; shadows fade out over the last tenth
// of their distance.
fn sunlight(world: vec3<f32>, n: vec3<f32>) -> f32 {
    let depth = dot(world - g.camera.xyz, g.view_dir.xyz);
    let end = g.shadow_ends.w;
    if (g.view_dir.w < 0.5 || depth > end) {
        return 1.0;
    }
    var c = 3u;
    if (depth <= g.shadow_ends.z) { c = 2u; }
    if (depth <= g.shadow_ends.y) { c = 1u; }
    if (depth <= g.shadow_ends.x) { c = 0u; }
    let texel = g.shadow_texels[c];
    let grazing = 1.0 - clamp(dot(n, g.sun.xyz), 0.0, 1.0);
    let p = world + n * texel * (1.0 + 2.0 * grazing);
    let q = g.shadow_matrices[c] * vec4<f32>(p, 1.0);
    let uv = vec2<f32>(q.x * 0.5 + 0.5, 0.5 - q.y * 0.5);
    let d = 0.75 / f32(textureDimensions(shadow_maps).x);
    var lit = 0.0;
    lit += textureSampleCompareLevel(shadow_maps, shadow_sampler, uv + vec2<f32>(-d, -d), c, q.z);
    lit += textureSampleCompareLevel(shadow_maps, shadow_sampler, uv + vec2<f32>(d, -d), c, q.z);
    lit += textureSampleCompareLevel(shadow_maps, shadow_sampler, uv + vec2<f32>(-d, d), c, q.z);
    lit += textureSampleCompareLevel(shadow_maps, shadow_sampler, uv + vec2<f32>(d, d), c, q.z);
    return mix(lit * 0.25, 1.0, smoothstep(0.9 * end, end, depth));
}

// Blinn-Phong: ambient from the sky (times `sky_seen`, the share of the sky the point sees),
// the sun's diffuse light (times `light`, the share that is not in shadow), and a highlight of `shininess` scaled by `gloss` (ground is matte, water
// glossy).
fn shade(albedo: vec3<f32>, n: vec3<f32>, world: vec3<f32>, shininess: f32, gloss: f32, light: f32, sky_seen: f32) -> vec3<f32> {
    let l = g.sun.xyz;
    let v = normalize(g.camera.xyz - world);
    let h = normalize(l + v);
    let diffuse = max(dot(n, l), 0.0) * light;
    let specular = pow(max(dot(n, h), 0.0), shininess) * g.sun.w * gloss * step(0.0, dot(n, l)) * light;
    let sun_colour = g.sun_colour.rgb;
    let ambient = g.params.z * sky_seen * mix(g.horizon.rgb, g.zenith.rgb, 0.5 + 0.5 * n.y);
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
    var albedo = in.albedo;
    if (g.params.w > 0.5) {
        albedo = ground_albedo(in, n);
    }
    let light = sunlight(in.world, normalize(in.normal));
    let lit = shade(albedo, n, in.world, 24.0, 0.2, light, in.sky_seen);
    return vec4<f32>(fog(lit, in.world), 1.0);
}

// One layer sampled by triplanar projection: `p` is the position in texture repeats, `w` the
// three projections' weights, `dx`/`dy` the screen derivatives of `p` (taken up front, so the
// samples may sit in branches).
fn triplanar(k: i32, p: vec3<f32>, w: vec3<f32>, dx: vec3<f32>, dy: vec3<f32>) -> vec3<f32> {
    var c = vec3<f32>(0.0);
    if (w.y > 0.0) {
        c += w.y * textureSampleGrad(layers, layer_sampler, p.xz, k, dx.xz, dy.xz).rgb;
    }
    if (w.x > 0.0) {
        c += w.x * textureSampleGrad(layers, layer_sampler, p.zy, k, dx.zy, dy.zy).rgb;
    }
    if (w.z > 0.0) {
        c += w.z * textureSampleGrad(layers, layer_sampler, p.xy, k, dx.xy, dy.xy).rgb;
    }
    return c;
}

fn ground_albedo(in: VertexOut, n: vec3<f32>) -> vec3<f32> {
    let p = in.world / g.ground.y;
    let dx = dpdx(p);
    let dy = dpdy(p);
    // Projections by the normal, sharpened; the top one alone on gentle ground.
    var w = pow(abs(n), vec3<f32>(6.0));
    w = max(w / (w.x + w.y + w.z) - vec3<f32>(0.05), vec3<f32>(0.0));
    w = w / (w.x + w.y + w.z);
    let m = array<f32, 8>(
        in.materials0.x, in.materials0.y, in.materials0.z, in.materials0.w,
        in.materials1.x, in.materials1.y, in.materials1.z, in.materials1.w,
    );
    // The biomes' layers (all but snow, layer 1), blended by their weights.
    var colour = vec3<f32>(0.0);
    var total = 0.0;
    for (var k = 0; k < 8; k++) {
        if (k != 1 && m[k] > 0.01) {
            colour += m[k] * triplanar(k, p, w, dx, dy);
            total += m[k];
        }
    }
    colour = colour / max(total, 1e-3);
    // A large-scale tint breaks the repetition: the vertex colour's brightness, gently.
    let tint = dot(in.albedo, vec3<f32>(0.3333));
    colour *= mix(0.85, 1.15, clamp(tint * 3.0, 0.0, 1.0));
    // Rock where the ground is steeper than about 40 degrees, tinted by the biome's ground.
    let cliff = smoothstep(0.80, 0.70, n.y);
    if (cliff > 0.0) {
        let rock = triplanar(0, p, w, dx, dy);
        colour = mix(colour, mix(rock, colour, 0.35), cliff);
    }
    // Snow (the vertex's cover, from height and cold) on ground flat enough to hold it.
    let snow = m[1] * smoothstep(0.55, 0.75, n.y);
    if (snow > 0.0) {
        colour = mix(colour, triplanar(1, p, w, dx, dy), snow);
    }
    return colour;
}

// Plants: a model's vertices turned by the instance's yaw, scaled, moved to its position.
struct PlantIn {
    @location(6) position_yaw: vec4<f32>,
    // x: scale; y, z: fade start and end distances; w: the thinning draw.
    @location(7) params: vec4<f32>,
};

struct PlantOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) albedo: vec3<f32>,
    @location(3) uv: vec2<f32>,
    @location(4) fade: f32,
    // Darker near the ground: the sky a plant's lowest parts see is hidden by the plant and
    // its neighbours.
    @location(5) sky_seen: f32,
};

// The instance's yaw as a rotation about the vertical.
fn plant_turn(p: PlantIn) -> mat3x3<f32> {
    let c = cos(p.position_yaw.w);
    let s = sin(p.position_yaw.w);
    return mat3x3<f32>(vec3<f32>(c, 0.0, s), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(-s, 0.0, c));
}

// Where a plant's vertex lies, relative to the render origin, bent by the wind.
fn plant_world(v: VertexIn, p: PlantIn) -> vec3<f32> {
    var world = p.position_yaw.xyz + plant_turn(p) * (v.position * p.params.x);
    // Wind: the model bends along the wind, not at all at its base and most at its top
    // (quadratic in height), in a slow sway and a faster flutter whose phases come from the
    // instance's position, so neighbours do not move in step.
    let wind = g.ground.z;
    if (wind > 0.0) {
        let h = max(v.position.y, 0.0) * p.params.x;
        let phase = dot(p.position_yaw.xz, vec2<f32>(0.071, 0.113)) + p.position_yaw.w;
        let t = g.ground.w;
        let sway = sin(t * 1.3 + phase) * 0.7 + sin(t * 3.7 + phase * 2.3) * 0.3;
        let bend = wind * 0.012 * h * h * (0.6 + 0.4 * sway);
        world = world + vec3<f32>(0.8, 0.0, 0.6) * bend;
    }
    return world;
}

// How far a plant is faded out at its distance: 1 drawn, 0 gone.
fn plant_fade(p: PlantIn) -> f32 {
    let distance = length(p.position_yaw.xyz - g.camera.xyz);
    return clamp((p.params.z - distance) / max(p.params.z - p.params.y, 1.0), 0.0, 1.0);
}

@vertex
fn vs_plant(v: VertexIn, p: PlantIn) -> PlantOut {
    let turn = plant_turn(p);
    let world = plant_world(v, p);
    var out: PlantOut;
    out.clip = g.view_proj * vec4<f32>(world, 1.0);
    out.world = world;
    out.normal = turn * v.normal;
    out.albedo = srgb_to_linear(v.color.rgb);
    out.uv = v.uv;
    out.fade = plant_fade(p);
    let above = max(v.position.y, 0.0) * p.params.x;
    out.sky_seen = mix(0.35, 1.0, clamp(above / 2.5, 0.0, 1.0));
    return out;
}

// A 4x4 ordered-dither threshold in (0, 1) for pixel `xy`.
fn bayer(xy: vec2<f32>) -> f32 {
    let m = array<f32, 16>(0.0, 8.0, 2.0, 10.0, 12.0, 4.0, 14.0, 6.0, 3.0, 11.0, 1.0, 9.0, 15.0, 7.0, 13.0, 5.0);
    let i = (u32(xy.y) % 4u) * 4u + u32(xy.x) % 4u;
    return (m[i] + 0.5) / 16.0;
}

@fragment
fn fs_plant(in: PlantOut) -> @location(0) vec4<f32> {
    let texel = textureSample(layers, layer_sampler, in.uv, 0);
    if (in.fade < bayer(in.clip.xy) || texel.a < 0.5) {
        discard;
    }
    var n = normalize(in.normal);
    // Leaves and blades are seen from both sides.
    if (dot(n, g.camera.xyz - in.world) < 0.0) { n = -n; }
    let light = sunlight(in.world, n);
    let lit = shade(in.albedo * texel.rgb, n, in.world, 8.0, 0.3, light, in.sky_seen);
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
    out.sky_seen = 1.0;
    return out;
}

// Water: its own colour lit by the sun and sky, mirroring the sky by Fresnel's law (Schlick:
// little looking down into it, nearly all at grazing angles), more opaque where it mirrors.
@fragment
fn fs_water(in: VertexOut) -> @location(0) vec4<f32> {
    let up = vec3<f32>(0.0, 1.0, 0.0);
    let sun = sunlight(in.world, up);
    let lit = shade(in.albedo, up, in.world, 96.0, 1.0, sun, 1.0);
    let v = normalize(g.camera.xyz - in.world);
    let fresnel = 0.02 + 0.98 * pow(1.0 - max(dot(v, up), 0.0), 5.0);
    let mirrored = sky_colour(reflect(-v, up));
    let colour = mix(lit, mirrored, fresnel);
    return vec4<f32>(fog(colour, in.world), mix(0.8, 1.0, fresnel));
}

// Sky: the analytic daylight sky along the view ray, with the sun's disc.
@fragment
fn fs_sky(in: SkyOut) -> @location(0) vec4<f32> {
    let ray = view_ray(in.ndc);
    var colour = sky_colour(ray);
    if (ray.y < 0.0) {
        colour = colour * (1.0 + 0.4 * ray.y);
    }
    colour = colour + g.sun_colour.rgb * sun_disc(ray) * 4.0;
    return vec4<f32>(colour, 1.0);
}

// Shadow casters: depth only, from the sun's view of one cascade (by dynamic offset).
struct Caster {
    view_proj: mat4x4<f32>,
};

@group(0) @binding(3) var<uniform> caster: Caster;

@vertex
fn vs_cast_terrain(v: VertexIn) -> @builtin(position) vec4<f32> {
    return caster.view_proj * vec4<f32>(v.position + chunk.offset.xyz, 1.0);
}

struct CastPlantOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) fade: f32,
};

@vertex
fn vs_cast_plant(v: VertexIn, p: PlantIn) -> CastPlantOut {
    var out: CastPlantOut;
    out.clip = caster.view_proj * vec4<f32>(plant_world(v, p), 1.0);
    out.uv = v.uv;
    out.fade = plant_fade(p);
    return out;
}

// Cut-out leaves cast cut-out shadows; a plant fading out casts none past half its fade.
@fragment
fn fs_cast_plant(in: CastPlantOut) {
    let texel = textureSampleLevel(layers, layer_sampler, in.uv, 0, 0.0);
    if (texel.a < 0.5 || in.fade < 0.5) {
        discard;
    }
}
