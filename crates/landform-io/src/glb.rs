//! Binary glTF 2.0 (GLB): one mesh, one node, one material; interleaved vertices (position,
//! normal, UV, RGBA8 colour) and u32 indices, written straight from the mesh.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use landform::mesh::{Mesh, Vertex};
use serde_json::json;

use crate::IoError;

const VERTEX_BYTES: usize = std::mem::size_of::<Vertex>();
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const FLOAT: u32 = 5126;
const UNSIGNED_BYTE: u32 = 5121;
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
            { "bufferView": 0, "byteOffset": 32, "componentType": UNSIGNED_BYTE, "normalized": true, "count": nv, "type": "VEC4" },
            { "bufferView": 1, "byteOffset": 0, "componentType": UNSIGNED_INT, "count": ni, "type": "SCALAR" }
        ]
    })
}

fn vertex_bytes(v: &Vertex, out: &mut [u8; VERTEX_BYTES]) {
    let floats = v.position.iter().chain(&v.normal).chain(&v.uv);
    for (k, f) in floats.enumerate() {
        out[k * 4..k * 4 + 4].copy_from_slice(&f.to_le_bytes());
    }
    out[32..36].copy_from_slice(&v.color);
}

/// Writes `mesh` as a GLB file: the 12-byte header, the JSON chunk padded with spaces to 4
/// bytes, and the BIN chunk (vertices then indices, little-endian, 4-byte aligned).
///
/// # Errors
/// If the file cannot be written.
pub fn write_glb(path: &Path, mesh: &Mesh, name: &str) -> Result<(), IoError> {
    let mut json = serde_json::to_vec(&gltf_json(mesh, name)).expect("JSON serialises");
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let bin_len = mesh.vertices().len() * VERTEX_BYTES + mesh.indices().len() * 4;
    let total = 12 + 8 + json.len() + 8 + bin_len;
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
    let mut buf = [0u8; VERTEX_BYTES];
    for v in mesh.vertices() {
        vertex_bytes(v, &mut buf);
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
    (mesh.vertices().len() * VERTEX_BYTES + mesh.indices().len() * 4) as u64 + 2048
}
