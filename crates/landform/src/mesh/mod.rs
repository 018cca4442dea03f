//! Terrain meshes from height fields: positions in metres, smooth normals from a one-sample
//! apron (so neighbouring regions agree along their shared edge), UVs, vertex colours in the
//! documents' modes, LOD by sample stride with skirts against cracks, either winding, and a
//! flat-shaded variant.
//!
//! This module owns triangles; files are `landform-io`'s business.

mod color;

pub use color::{
    ColorMode, HeightBands, UnknownColorMode, BAND_COLOURS, BLEND_HIGHLIGHT, UNDECIDED_GREY,
};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

#[cfg(doc)]
use crate::grid::Region;
use crate::grid::{RegionError, WorldGrid};
use crate::simd::{with_kernel, Kernel};
use color::{blend_row, VertexFacts};

/// Which side of a triangle is its front.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Winding {
    /// Counter-clockwise seen from the front, as glTF, Godot and Blender expect.
    #[default]
    Ccw,
    /// Clockwise seen from the front, as Unity expects (the first document's engine).
    Cw,
}

/// Smooth (shared vertices, interpolated normals) or flat (a normal per face, the second
/// document's look).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Shading {
    /// Shared vertices with normals from central differences.
    #[default]
    Smooth,
    /// Three vertices a triangle, each with the face's normal and colour.
    Flat,
}

/// How to build a mesh.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshOptions {
    /// Level of detail: every `2^lod`-th sample becomes a vertex. By default 0 (every sample).
    pub lod: u32,
    /// Front-face winding. By default counter-clockwise.
    pub winding: Winding,
    /// Smooth or flat shading. By default smooth.
    pub shading: Shading,
    /// Vertex colours. By default weight-blended biome colours.
    pub color_mode: ColorMode,
    /// Heights of the bands of [`ColorMode::HeightBands`].
    pub bands: HeightBands,
    /// Hang a skirt below every edge, deep enough to hide the gap to a neighbour of any level
    /// of detail up to [`MAX_SKIRT_LOD`]. By default off.
    pub skirts: bool,
}

/// The coarsest neighbour level of detail that skirts are sized for.
pub const MAX_SKIRT_LOD: u32 = 6;

/// One vertex as engines take it: position (metres, relative to [`Mesh::origin`]), unit
/// normal, UV in [0, 1], sRGB colour with alpha 255. 36 bytes, `#[repr(C)]`, no padding.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C)]
pub struct Vertex {
    /// Position in metres from the mesh origin.
    pub position: [f32; 3],
    /// Unit normal.
    pub normal: [f32; 3],
    /// Texture coordinate, (0, 0) at the region's first sample, (1, 1) at its last.
    pub uv: [f32; 2],
    /// sRGB colour and alpha.
    pub color: [u8; 4],
}

/// A triangle mesh: vertices (position relative to [`Mesh::origin`], normal, UV, colour) and
/// triangle indices in the mesh's [`Winding`].
///
/// # Example
///
/// ```
/// use landform::mesh::MeshOptions;
/// use landform::{Region, World, WorldConfig};
///
/// let world = World::new(&WorldConfig::preset("default")?)?;
/// // 33 x 33 samples at LOD 1: every second sample, 17 x 17 vertices
/// let region = Region::new([0.0, 0.0], 4.0, 33, 33)?;
/// let mesh = world.mesh(&region, &MeshOptions { lod: 1, ..Default::default() })?;
/// assert_eq!(mesh.vertices().len(), 17 * 17);
/// assert_eq!(mesh.indices().len(), 16 * 16 * 6);  // two triangles a quad
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    origin: [f64; 3],
    vertices: Vec<Vertex>,
    indices: Vec<u32>,
    skirt_depth: f32,
    winding: Winding,
}

/// Why a mesh cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MeshError {
    /// The region's cells are not a multiple of the LOD stride.
    #[error("lod {lod}: the region's {cells_x}x{cells_z} cells must be a multiple of {stride} on each side")]
    LodStride {
        /// The level of detail asked for.
        lod: u32,
        /// Its stride in samples.
        stride: usize,
        /// Cells across.
        cells_x: usize,
        /// Cells down.
        cells_z: usize,
    },
    /// The grid is too small: it needs its one-sample apron and at least 2x2 samples inside.
    #[error("a mesh needs at least 2x2 samples inside a one-sample apron, got a {0}x{1} grid")]
    TooSmall(usize, usize),
    /// The region is invalid.
    #[error(transparent)]
    Region(#[from] RegionError),
    /// Over 2^32 vertices.
    #[error("{0} vertices do not fit 32-bit indices")]
    TooManyVertices(u64),
}

impl Mesh {
    /// Which side of its triangles is the front.
    #[must_use]
    pub fn winding(&self) -> Winding {
        self.winding
    }

    /// World position that vertex positions are relative to, metres `[x, y, z]`.
    #[must_use]
    pub fn origin(&self) -> [f64; 3] {
        self.origin
    }

    /// The vertices.
    #[must_use]
    pub fn vertices(&self) -> &[Vertex] {
        &self.vertices
    }

    /// Triangle list indices into [`Self::vertices`].
    #[must_use]
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

    /// Depth of the skirts in metres (0 without skirts).
    #[must_use]
    pub fn skirt_depth(&self) -> f32 {
        self.skirt_depth
    }

    /// Smallest and largest relative position on each axis.
    #[must_use]
    pub fn bounds(&self) -> ([f32; 3], [f32; 3]) {
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        for v in &self.vertices {
            for k in 0..3 {
                lo[k] = lo[k].min(v.position[k]);
                hi[k] = hi[k].max(v.position[k]);
            }
        }
        (lo, hi)
    }
}

/// Builds the mesh of the inside of `grid`, a grid generated over the wanted region
/// grown by one sample ([`Region::grown`]`(1)`). `colours` are the biome colours in config order.
///
/// # Errors
/// If the grid is too small, or its cells are not a multiple of the LOD stride.
pub fn build_mesh(
    grid: &WorldGrid,
    colours: &[[u8; 3]],
    options: &MeshOptions,
) -> Result<Mesh, MeshError> {
    let region = grid.region();
    let (aw, ah) = (region.width(), region.height());
    if aw < 4 || ah < 4 {
        return Err(MeshError::TooSmall(aw, ah));
    }
    let (w, h) = (aw - 2, ah - 2);
    let stride = 1usize << options.lod.min(20);
    if (w - 1) % stride != 0 || (h - 1) % stride != 0 {
        return Err(MeshError::LodStride {
            lod: options.lod,
            stride,
            cells_x: w - 1,
            cells_z: h - 1,
        });
    }
    let (cols, rows) = ((w - 1) / stride + 1, (h - 1) / stride + 1);
    let cell = region.cell();
    let heights = grid.heights();
    // Rows of vertices on the rayon pool, each vertex written once into the vector's spare
    // capacity: no zeroed buffer filled after, and no task per vertex.
    let n = cols * rows;
    // Room for the skirts' vertices and triangles too, so that adding them copies nothing.
    let (skirt_vertices, skirt_indices) = if options.skirts {
        (2 * (cols + rows), 6 * 2 * (cols - 1 + rows - 1))
    } else {
        (0, 0)
    };
    let mut vertices: Vec<Vertex> = Vec::with_capacity(n + skirt_vertices);
    advise_huge_pages(&mut vertices);
    let two_cells = 2.0 * cell as f32;
    let kernel = Kernel::detect();
    // Each vertex column's position and texture coordinate, the same in every row: worked out
    // once, not a conversion and a division per vertex.
    let columns: Vec<(f32, f32)> = (0..cols)
        .map(|i| {
            let c = i * stride;
            ((c as f64 * cell) as f32, c as f32 / (w - 1) as f32)
        })
        .collect();
    vertices.spare_capacity_mut()[..n]
        .par_chunks_mut(cols)
        .enumerate()
        .for_each_init(
            || RowScratch::new(grid.weights().len(), cols),
            |scratch, (j, row)| {
                let r = j * stride;
                let ar = r + 1;
                let (above, here, below) = (
                    &heights[(ar - 1) * aw..ar * aw],
                    &heights[ar * aw..(ar + 1) * aw],
                    &heights[(ar + 1) * aw..(ar + 2) * aw],
                );
                // The row's normals first, lanes side by side (sample columns 1 + i * stride).
                with_kernel(
                    kernel,
                    #[inline(always)]
                    || scratch.normals(above, here, below, stride, two_cells),
                );
                let z = (r as f64 * cell) as f32;
                let v = r as f32 / (h - 1) as f32;
                // Biome blends of a full-resolution row at once, in vector lanes.
                let blended = options.color_mode == ColorMode::BiomeBlend && stride == 1;
                if blended {
                    let planes: Vec<&[f32]> = grid
                        .weights()
                        .iter()
                        .map(|p| &p[ar * aw + 1..ar * aw + 1 + cols])
                        .collect();
                    with_kernel(
                        kernel,
                        #[inline(always)]
                        || blend_row(&planes, colours, &mut scratch.sums, &mut scratch.rgb),
                    );
                }
                let RowScratch {
                    weights,
                    nx,
                    ny,
                    nz,
                    rgb: row_rgb,
                    ..
                } = scratch;
                if blended {
                    // The common case in one loop of zipped rows: no index checks, no branch
                    // per vertex; every other row takes the loop below.
                    let heights = &here[1..=cols];
                    let [r, g, b] = row_rgb.each_ref().map(|c| &c[..cols]);
                    let normals = nx.iter().zip(ny.iter()).zip(nz.iter());
                    let colours = r.iter().zip(g).zip(b);
                    for (((slot, &(x, u)), &height), (((&nx, &ny), &nz), ((&r, &g), &b))) in row
                        .iter_mut()
                        .zip(&columns)
                        .zip(heights)
                        .zip(normals.zip(colours))
                    {
                        slot.write(Vertex {
                            position: [x, height, z],
                            normal: [nx, ny, nz],
                            uv: [u, v],
                            color: [r, g, b, 255],
                        });
                    }
                    return;
                }
                for (i, (slot, &(x, u))) in row.iter_mut().zip(&columns).enumerate() {
                    let ac = i * stride + 1;
                    let normal = [nx[i], ny[i], nz[i]];
                    let height = here[ac];
                    // (Blended rows took the loop above.)
                    for (wv, plane) in weights.iter_mut().zip(grid.weights()) {
                        *wv = plane[ar * aw + ac];
                    }
                    let rgb = options.color_mode.colour(
                        VertexFacts {
                            height,
                            normal_y: normal[1],
                            weights,
                        },
                        colours,
                        &options.bands,
                    );
                    slot.write(Vertex {
                        position: [x, height, z],
                        normal,
                        uv: [u, v],
                        color: [rgb[0], rgb[1], rgb[2], 255],
                    });
                }
            },
        );
    // SAFETY: the rows above wrote every one of the first `n` slots (a panic there would
    // leave the vector empty).
    unsafe { vertices.set_len(n) };
    let count = vertices.len() as u64
        * if options.shading == Shading::Flat {
            6
        } else {
            1
        }
        + 8 * (cols + rows) as u64;
    if count > u64::from(u32::MAX) {
        return Err(MeshError::TooManyVertices(count));
    }
    // Two triangles a quad, a row of quads a task, written straight into the vector.
    let quad_row = 6 * (cols - 1);
    let index_count = quad_row * (rows - 1);
    let mut indices: Vec<u32> = Vec::with_capacity(index_count + skirt_indices);
    advise_huge_pages(&mut indices);
    // The first row of quads once; every other row is it plus the row's first vertex, one
    // plain loop the compiler vectorises.
    let first_row: Vec<u32> = (0..cols - 1)
        .flat_map(|i| {
            let i0 = i as u32;
            let (i1, i2, i3) = (i0 + 1, i0 + cols as u32, i0 + cols as u32 + 1);
            // Seen from above (+Y): (i0, i2, i1) and (i1, i2, i3) turn counter-clockwise.
            match options.winding {
                Winding::Ccw => [i0, i2, i1, i1, i2, i3],
                Winding::Cw => [i0, i1, i2, i1, i3, i2],
            }
        })
        .collect();
    indices.spare_capacity_mut()[..index_count]
        .par_chunks_mut(quad_row)
        .enumerate()
        .for_each(|(j, row)| {
            let offset = (j * cols) as u32;
            with_kernel(
                kernel,
                #[inline(always)]
                || {
                    for (slot, &index) in row.iter_mut().zip(&first_row) {
                        slot.write(index + offset);
                    }
                },
            );
        });
    // SAFETY: the rows above wrote every one of the first `index_count` slots.
    unsafe { indices.set_len(index_count) };
    let mut mesh = Mesh {
        origin: [region.origin()[0] + cell, 0.0, region.origin()[1] + cell],
        vertices,
        indices,
        skirt_depth: 0.0,
        winding: options.winding,
    };
    if options.skirts {
        let depth = skirt_depth(grid, w, h);
        add_skirts(&mut mesh, cols, rows, depth, options.winding);
        debug_assert!(
            mesh.vertices.len() <= n + skirt_vertices
                && mesh.indices.len() <= index_count + skirt_indices,
            "the skirts fit the room kept for them"
        );
    }
    if options.shading == Shading::Flat {
        mesh = flatten(mesh, options.winding);
    }
    Ok(mesh)
}

/// A vertex row's working planes: the biome weights of one vertex, the row's normals, and its
/// blended biome colours (channel sums, then channels).
struct RowScratch {
    weights: Vec<f32>,
    nx: Vec<f32>,
    ny: Vec<f32>,
    nz: Vec<f32>,
    sums: [Vec<f32>; 3],
    rgb: [Vec<u8>; 3],
}

impl RowScratch {
    fn new(biomes: usize, cols: usize) -> Self {
        Self {
            weights: vec![0.0; biomes],
            nx: vec![0.0; cols],
            ny: vec![0.0; cols],
            nz: vec![0.0; cols],
            sums: std::array::from_fn(|_| vec![0.0; cols]),
            rgb: std::array::from_fn(|_| vec![0; cols]),
        }
    }

    /// The unit normals, from central differences over `two_cells` metres, of the samples
    /// `1 + i * stride` of `here` (with the rows `above` and `below` it).
    #[inline(always)]
    fn normals(&mut self, above: &[f32], here: &[f32], below: &[f32], stride: usize, two: f32) {
        let cols = self.nx.len();
        let (nx, ny, nz) = (&mut self.nx[..], &mut self.ny[..], &mut self.nz[..]);
        #[inline(always)]
        fn unit(dx: f32, dz: f32) -> [f32; 3] {
            let len = (dx * dx + 1.0 + dz * dz).sqrt();
            [-dx / len, 1.0 / len, -dz / len]
        }
        if stride == 1 {
            // Slices of one length: no bounds checks, and the loop vectorises.
            let (west, east) = (&here[..cols], &here[2..cols + 2]);
            let (north, south) = (&above[1..=cols], &below[1..=cols]);
            let inv = 1.0 / two;
            if two.is_normal() && inv.is_normal() && two.to_bits() & 0x007f_ffff == 0 {
                // A power of two (two cells of 4 m, the presets'): dividing by it and
                // multiplying by its inverse give the same bits, and the product is cheaper.
                for i in 0..cols {
                    let n = unit((east[i] - west[i]) * inv, (south[i] - north[i]) * inv);
                    (nx[i], ny[i], nz[i]) = (n[0], n[1], n[2]);
                }
            } else {
                for i in 0..cols {
                    let n = unit((east[i] - west[i]) / two, (south[i] - north[i]) / two);
                    (nx[i], ny[i], nz[i]) = (n[0], n[1], n[2]);
                }
            }
        } else {
            for i in 0..cols {
                let ac = 1 + i * stride;
                let n = unit(
                    (here[ac + 1] - here[ac - 1]) / two,
                    (below[ac] - above[ac]) / two,
                );
                (nx[i], ny[i], nz[i]) = (n[0], n[1], n[2]);
            }
        }
    }
}

/// Asks the kernel to back `v`'s spare capacity with huge pages where it is large: a mesh's
/// vectors are written once, straight after they are allocated, and faulting them in 4 KiB at
/// a time cost a quarter of a large mesh's time. Only the aligned 2 MiB extents inside the
/// buffer are advised; a kernel without transparent huge pages ignores it.
fn advise_huge_pages<T>(v: &mut Vec<T>) {
    #[cfg(target_os = "linux")]
    {
        const HUGE: usize = 2 << 20;
        let bytes = v.capacity() * std::mem::size_of::<T>();
        let start = v.as_mut_ptr() as usize;
        let (first, end) = (
            (start + HUGE - 1) & !(HUGE - 1),
            (start + bytes) & !(HUGE - 1),
        );
        if end > first {
            // SAFETY: the range lies inside the vector's own allocation; the advice changes
            // how its pages are backed, never their contents.
            unsafe {
                libc::madvise(first as *mut libc::c_void, end - first, libc::MADV_HUGEPAGE);
            }
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = v;
}

/// The deepest gap any neighbour of level of detail up to [`MAX_SKIRT_LOD`] can leave along an
/// edge: the largest distance between the full-resolution edge samples and the polyline through
/// every `2^l`-th of them, plus 10 cm.
fn skirt_depth(grid: &WorldGrid, w: usize, h: usize) -> f32 {
    let aw = grid.region().width();
    let heights = grid.heights();
    let at = |c: usize, r: usize| heights[(r + 1) * aw + c + 1];
    let edges: [Vec<f32>; 4] = [
        (0..w).map(|c| at(c, 0)).collect(),
        (0..w).map(|c| at(c, h - 1)).collect(),
        (0..h).map(|r| at(0, r)).collect(),
        (0..h).map(|r| at(w - 1, r)).collect(),
    ];
    let mut deepest = 0.0f32;
    for edge in &edges {
        for l in 1..=MAX_SKIRT_LOD {
            let s = 1usize << l;
            if s >= edge.len() {
                break;
            }
            for (k, &v) in edge.iter().enumerate() {
                // (A shift: `k / s` was an integer division a sample, `s` unknown to the
                // compiler.)
                let a = k >> l << l;
                let b = (a + s).min(edge.len() - 1);
                let t = if b > a {
                    (k - a) as f32 / (b - a) as f32
                } else {
                    0.0
                };
                let line = edge[a] + (edge[b] - edge[a]) * t;
                deepest = deepest.max((v - line).abs());
            }
        }
    }
    deepest + 0.1
}

/// Per-face vertices: each triangle gets its own three, with the face normal and the mean of
/// its corners' colours.
fn flatten(mesh: Mesh, winding: Winding) -> Mesh {
    let sign = match winding {
        Winding::Ccw => 1.0,
        Winding::Cw => -1.0,
    };
    let mut vertices = Vec::with_capacity(mesh.indices.len());
    for tri in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| mesh.vertices[tri[k] as usize]);
        let u = sub(b.position, a.position);
        let v = sub(c.position, a.position);
        let n = normalize(cross(u, v).map(|x| x * sign));
        let color: [u8; 4] = std::array::from_fn(|k| {
            ((u16::from(a.color[k]) + u16::from(b.color[k]) + u16::from(c.color[k]) + 1) / 3) as u8
        });
        for p in [a, b, c] {
            vertices.push(Vertex {
                normal: n,
                color,
                ..p
            });
        }
    }
    let indices = (0..vertices.len() as u32).collect();
    Mesh {
        vertices,
        indices,
        ..mesh
    }
}

/// Hangs a skirt `depth` metres deep below each edge of a smooth grid of `cols x rows`
/// vertices, its faces turned outward.
fn add_skirts(mesh: &mut Mesh, cols: usize, rows: usize, depth: f32, winding: Winding) {
    let at = |i: usize, j: usize| j * cols + i;
    let edges: [(Vec<usize>, [f32; 2]); 4] = [
        ((0..cols).map(|i| at(i, 0)).collect(), [0.0, -1.0]),
        ((0..cols).map(|i| at(i, rows - 1)).collect(), [0.0, 1.0]),
        ((0..rows).map(|j| at(0, j)).collect(), [-1.0, 0.0]),
        ((0..rows).map(|j| at(cols - 1, j)).collect(), [1.0, 0.0]),
    ];
    for (edge, outward) in edges {
        let mut bottom = Vec::with_capacity(edge.len());
        for &top in &edge {
            let mut v = mesh.vertices[top];
            v.position[1] -= depth;
            bottom.push(mesh.vertices.len() as u32);
            mesh.vertices.push(v);
        }
        for k in 0..edge.len() - 1 {
            let (a, b) = (edge[k] as u32, edge[k + 1] as u32);
            let (c, d) = (bottom[k], bottom[k + 1]);
            let pa = mesh.vertices[a as usize].position;
            let pb = mesh.vertices[b as usize].position;
            let pc = mesh.vertices[c as usize].position;
            // (a, b, c) turns counter-clockwise seen from where its normal points.
            let n = cross(sub(pb, pa), sub(pc, pa));
            let abc_faces_out = n[0] * outward[0] + n[2] * outward[1] > 0.0;
            let tris = if abc_faces_out == (winding == Winding::Ccw) {
                [a, b, c, b, d, c]
            } else {
                [a, c, b, b, c, d]
            };
            mesh.indices.extend_from_slice(&tris);
        }
    }
    mesh.skirt_depth = depth;
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn normalize(v: [f32; 3]) -> [f32; 3] {
    let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if len > 0.0 {
        v.map(|x| x / len)
    } else {
        [0.0, 1.0, 0.0]
    }
}
