//! Wavefront OBJ with an MTL file: positions in world metres with vertex colours (the `v x y z
//! r g b` extension Blender and MeshLab read), UVs, normals and triangles.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use landform::mesh::Mesh;

use crate::IoError;

/// Writes `mesh` as `<stem>.obj` and `<stem>.mtl` in `dir`.
///
/// # Errors
/// If a file cannot be written.
pub fn write_obj(dir: &Path, stem: &str, mesh: &Mesh) -> Result<(), IoError> {
    let mtl_path = dir.join(format!("{stem}.mtl"));
    std::fs::write(
        &mtl_path,
        "# Landform terrain material: colours come from the vertices\nnewmtl terrain\nKd 1.000 1.000 1.000\nKa 0.000 0.000 0.000\nKs 0.000 0.000 0.000\nillum 1\n",
    )
    .map_err(IoError::io(&mtl_path))?;
    let path = dir.join(format!("{stem}.obj"));
    let file = File::create(&path).map_err(IoError::io(&path))?;
    let mut out = BufWriter::with_capacity(1 << 20, file);
    let o = mesh.origin();
    let result = (|| -> std::io::Result<()> {
        writeln!(out, "# Landform terrain: metres, +Y up, +X east, +Z south")?;
        writeln!(out, "mtllib {stem}.mtl")?;
        writeln!(out, "o {stem}")?;
        for v in mesh.vertices() {
            let c = v.color.map(|x| f32::from(x) / 255.0);
            writeln!(
                out,
                "v {} {} {} {:.4} {:.4} {:.4}",
                o[0] + f64::from(v.position[0]),
                o[1] + f64::from(v.position[1]),
                o[2] + f64::from(v.position[2]),
                c[0],
                c[1],
                c[2]
            )?;
        }
        for v in mesh.vertices() {
            // OBJ's v runs up the image; ours runs down the rows.
            writeln!(out, "vt {} {}", v.uv[0], 1.0 - v.uv[1])?;
        }
        for v in mesh.vertices() {
            writeln!(out, "vn {} {} {}", v.normal[0], v.normal[1], v.normal[2])?;
        }
        writeln!(out, "usemtl terrain")?;
        writeln!(out, "s 1")?;
        for t in mesh.indices().chunks_exact(3) {
            let [a, b, c] = [t[0] + 1, t[1] + 1, t[2] + 1];
            writeln!(out, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}")?;
        }
        out.flush()
    })();
    result.map_err(IoError::io(&path))
}
