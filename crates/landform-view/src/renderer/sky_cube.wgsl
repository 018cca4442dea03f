// The skybox: a six-image cubemap seen along each pixel's view ray, with the sun disc on top.

// (Globals, `g`, `vs_sky`, `view_ray` and `sun_disc` come from prelude.wgsl.)

@group(1) @binding(0) var sky_texture: texture_cube<f32>;
@group(1) @binding(1) var sky_sampler: sampler;

@fragment
fn fs_sky(in: SkyOut) -> @location(0) vec4<f32> {
    let ray = view_ray(in.ndc);
    let colour = textureSample(sky_texture, sky_sampler, ray).rgb;
    let disc = sun_disc(ray);
    return vec4<f32>(colour + g.sun_colour.rgb * disc * 4.0, 1.0);
}
