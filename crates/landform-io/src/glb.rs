//! Binary glTF 2.0 (GLB): one mesh, one node, one material; interleaved vertices (position,
//! normal, UV, linear RGBA16 colour) and u32 indices, written straight from the mesh.
//!
//! glTF defines `COLOR_0` as linear, so the mesh's sRGB bytes are decoded to linear light and
//! stored as normalised u16 (u8 would lose the darks). Front faces are counter-clockwise, as
//! glTF requires; the exporter refuses clockwise meshes for GLB.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use landform::mesh::{Mesh, Vertex, Winding};
use serde_json::json;

use crate::IoError;

/// Bytes of one vertex in the file: position, normal, UV (f32) and RGBA (u16).
const VERTEX_BYTES: usize = 12 + 12 + 8 + 8;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const FLOAT: u32 = 5126;
const UNSIGNED_SHORT: u32 = 5123;
const UNSIGNED_INT: u32 = 5125;

/// The glTF JSON of `mesh`, for a binary buffer of vertices then indices.
#[must_use]
pub fn gltf_json(mesh: &Mesh, name: &str) -> serde_json::Value {
    let (lo, hi) = mesh.bounds();
    let (nv, ni) = (mesh.vertices().len(), mesh.indices().len());
    let vertex_bytes = nv * VERTEX_BYTES;
    let o = mesh.origin();
    json!({
        "asset": { "version": "2.0", "generator": format!("landform {}", env!("CARGO_PKG_VERSION")) },
        "scene": 0,
        "scenes": [{ "nodes": [0] }],
        "nodes": [{ "mesh": 0, "name": name, "translation": [o[0], o[1], o[2]] }],
        "meshes": [{
            "name": name,
            "primitives": [{
                "attributes": { "POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2, "COLOR_0": 3 },
                "indices": 4,
                "material": 0,
                "mode": 4
            }]
        }],
        "materials": [{
            "name": "terrain",
            "pbrMetallicRoughness": { "baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0 }
        }],
        "buffers": [{ "byteLength": vertex_bytes + ni * 4 }],
        "bufferViews": [
            { "buffer": 0, "byteOffset": 0, "byteLength": vertex_bytes, "byteStride": VERTEX_BYTES, "target": ARRAY_BUFFER },
            { "buffer": 0, "byteOffset": vertex_bytes, "byteLength": ni * 4, "target": ELEMENT_ARRAY_BUFFER }
        ],
        "accessors": [
            { "bufferView": 0, "byteOffset": 0, "componentType": FLOAT, "count": nv, "type": "VEC3", "min": lo, "max": hi },
            { "bufferView": 0, "byteOffset": 12, "componentType": FLOAT, "count": nv, "type": "VEC3" },
            { "bufferView": 0, "byteOffset": 24, "componentType": FLOAT, "count": nv, "type": "VEC2" },
            { "bufferView": 0, "byteOffset": 32, "componentType": UNSIGNED_SHORT, "normalized": true, "count": nv, "type": "VEC4" },
            { "bufferView": 1, "byteOffset": 0, "componentType": UNSIGNED_INT, "count": ni, "type": "SCALAR" }
        ]
    })
}

/// The linear value of an sRGB byte (the sRGB transfer function), as normalised u16.
fn linear_u16(srgb: u8) -> u16 {
    let c = f64::from(srgb) / 255.0;
    let linear = if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    };
    (linear * 65535.0).round() as u16
}

fn vertex_bytes(v: &Vertex, table: &[u16; 256], out: &mut [u8; VERTEX_BYTES]) {
    let floats = v.position.iter().chain(&v.normal).chain(&v.uv);
    for (k, f) in floats.enumerate() {
        out[k * 4..k * 4 + 4].copy_from_slice(&f.to_le_bytes());
    }
    for (k, &c) in v.color.iter().enumerate() {
        // Alpha is not a colour: it stays linear as it is.
        let value = if k == 3 {
            u16::from(c) * 257
        } else {
            table[usize::from(c)]
        };
        out[32 + 2 * k..34 + 2 * k].copy_from_slice(&value.to_le_bytes());
    }
}

/// The largest GLB: its header stores lengths in 32 bits.
pub const MAX_GLB_BYTES: u64 = u32::MAX as u64;

/// Writes `mesh` as a GLB file: the 12-byte header, the JSON chunk padded with spaces to 4
/// bytes, and the BIN chunk (vertices then indices, little-endian, 4-byte aligned).
///
/// # Errors
/// If the mesh is clockwise (glTF's front faces are counter-clockwise), does not fit a GLB's
/// 4 GiB, or the file cannot be written.
pub fn write_glb(path: &Path, mesh: &Mesh, name: &str) -> Result<(), IoError> {
    let mut json = serde_json::to_vec(&gltf_json(mesh, name)).expect("JSON serialises");
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let bin_len =
        mesh.vertices().len() as u64 * VERTEX_BYTES as u64 + mesh.indices().len() as u64 * 4;
    let total = 12 + 8 + json.len() as u64 + 8 + bin_len;
    if mesh.winding() == Winding::Cw {
        return Err(IoError::Clockwise);
    }
    if total > MAX_GLB_BYTES {
        return Err(IoError::TooLarge(format!(
            "the GLB would take {total} bytes, over glTF's limit of {MAX_GLB_BYTES} (4 GiB); \
             use a coarser --lod, a smaller --size, or --format obj"
        )));
    }
    let file = File::create(path).map_err(IoError::io(path))?;
    let mut out = BufWriter::with_capacity(1 << 20, file);
    let mut write = |bytes: &[u8]| out.write_all(bytes).map_err(IoError::io(path));
    write(b"glTF")?;
    write(&2u32.to_le_bytes())?;
    write(&(total as u32).to_le_bytes())?;
    write(&(json.len() as u32).to_le_bytes())?;
    write(b"JSON")?;
    write(&json)?;
    write(&(bin_len as u32).to_le_bytes())?;
    write(b"BIN\0")?;
    let table: [u16; 256] = std::array::from_fn(|c| linear_u16(c as u8));
    let mut buf = [0u8; VERTEX_BYTES];
    for v in mesh.vertices() {
        vertex_bytes(v, &table, &mut buf);
        write(&buf)?;
    }
    for i in mesh.indices() {
        write(&i.to_le_bytes())?;
    }
    out.flush().map_err(IoError::io(path))
}

/// Bytes a GLB of `mesh` takes.
#[must_use]
pub fn glb_size(mesh: &Mesh) -> u64 {
    glb_bytes(mesh.vertices().len() as u64, mesh.indices().len() as u64)
}

/// Bytes a GLB of `vertices` and `indices` takes (2 KiB allowed for the header and JSON).
#[must_use]
pub fn glb_bytes(vertices: u64, indices: u64) -> u64 {
    vertices * VERTEX_BYTES as u64 + indices * 4 + 2048
}
