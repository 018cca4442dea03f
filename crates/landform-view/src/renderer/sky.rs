//! The six-image skybox: faces loaded from a folder into a cubemap, drawn by `sky_cube.wgsl`.

use std::path::{Path, PathBuf};

use super::pipelines::{self, PipelineSpec};

/// The six faces of a skybox, in wgpu's cube order: +X, -X, +Y, -Y, +Z, -Z.
pub const SKYBOX_FACES: [&str; 6] = ["px", "nx", "py", "ny", "pz", "nz"];
/// The same faces under the names many published skyboxes use.
const SKYBOX_ALIASES: [&str; 6] = ["right", "left", "top", "bottom", "front", "back"];

/// A loaded skybox: its pipeline and the cubemap's bind group.
#[derive(Debug)]
pub(super) struct Skybox {
    pub pipeline: wgpu::RenderPipeline,
    pub group: wgpu::BindGroup,
}

/// A skybox's six faces read from a folder, checked, and not yet on the GPU: read before any
/// window or device exists, so that a missing or broken face is the user's input (exit code 2)
/// found before any work.
#[derive(Debug, Clone)]
pub struct SkyboxFaces {
    /// Each face's path and pixels, in wgpu's cube order; all square and the same size.
    faces: Vec<(PathBuf, image::RgbaImage)>,
}

impl SkyboxFaces {
    /// Reads the faces in `dir`: `px nx py ny pz nz` or `right left top bottom front back`,
    /// each `.png` or `.jpg`, all square and the same size.
    ///
    /// # Errors
    /// A message naming the face that is missing, unreadable or of the wrong size.
    pub fn read(dir: &Path) -> Result<Self, String> {
        let mut faces = Vec::with_capacity(6);
        for (name, alias) in SKYBOX_FACES.iter().zip(SKYBOX_ALIASES) {
            let path = ["png", "jpg", "jpeg"]
                .iter()
                .flat_map(|ext| {
                    [
                        dir.join(format!("{name}.{ext}")),
                        dir.join(format!("{alias}.{ext}")),
                    ]
                })
                .find(|p| p.is_file())
                .ok_or_else(|| {
                    format!(
                        "{}: no face `{name}` (or `{alias}`) as .png or .jpg",
                        dir.display()
                    )
                })?;
            let img = image::open(&path)
                .map_err(|e| format!("{}: {e}", path.display()))?
                .to_rgba8();
            faces.push((path, img));
        }
        let side = faces[0].1.width();
        if let Some((p, img)) = faces
            .iter()
            .find(|(_, i)| i.width() != side || i.height() != side)
        {
            return Err(format!(
                "{}: {}x{}, but every face must be {side}x{side}",
                p.display(),
                img.width(),
                img.height()
            ));
        }
        Ok(Self { faces })
    }
}

/// Puts `faces` on the GPU as a cubemap with its pipeline; it replaces the procedural sky.
pub(super) fn load_skybox(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    globals_layout: &wgpu::BindGroupLayout,
    format: wgpu::TextureFormat,
    faces: &SkyboxFaces,
) -> Skybox {
    let faces = &faces.faces;
    let side = faces[0].1.width();
    let size = wgpu::Extent3d {
        width: side,
        height: side,
        depth_or_array_layers: 6,
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("skybox"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8UnormSrgb,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (layer, (_, img)) in faces.iter().enumerate() {
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: 0,
                origin: wgpu::Origin3d {
                    x: 0,
                    y: 0,
                    z: layer as u32,
                },
                aspect: wgpu::TextureAspect::All,
            },
            img.as_raw(),
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(side * 4),
                rows_per_image: Some(side),
            },
            wgpu::Extent3d {
                width: side,
                height: side,
                depth_or_array_layers: 1,
            },
        );
    }
    let view = texture.create_view(&wgpu::TextureViewDescriptor {
        dimension: Some(wgpu::TextureViewDimension::Cube),
        ..Default::default()
    });
    let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    });
    let layout = super::textures::layout(device, "skybox", wgpu::TextureViewDimension::Cube);
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("skybox"),
        layout: &layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(&view),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::Sampler(&sampler),
            },
        ],
    });
    let shader = pipelines::shader(device, "sky_cube.wgsl", include_str!("sky_cube.wgsl"));
    let pipeline_layout =
        pipelines::layout(device, "skybox", &[Some(globals_layout), Some(&layout)]);
    let pipeline = pipelines::pipeline(
        device,
        &PipelineSpec {
            label: "skybox",
            layout: &pipeline_layout,
            shader: &shader,
            vs: "vs_sky",
            fs: "fs_sky",
            buffers: &[],
            depth_write: false,
            depth_compare: wgpu::CompareFunction::Always,
            blend: None,
            format,
        },
    );
    Skybox { pipeline, group }
}
