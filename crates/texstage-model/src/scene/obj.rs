//! Loading `[geometry] obj = "file.obj"`: a Wavefront OBJ file read
//! through [`crate::text_file::read`] (regular files, size bound, UTF-8)
//! and parsed by the `tobj` crate, triangulated, one index per corner.
//!
//! Every object (`o`/`g`) of the file is drawn; materials (`mtllib`) are
//! ignored. OBJ's texture coordinates have v upwards (OpenGL's
//! convention), so v is flipped to Direct3D's v' = 1 − v, as a Direct3D
//! application loading the file would do. Texture coordinates are
//! required (the tangent frames are computed from them); normals, when
//! the file has none, are the area-weighted average of the face normals
//! around each vertex. tobj's errors carry no line, so the failing line
//! is found by parsing ever longer prefixes of the file (a binary search:
//! tobj stops at the first bad line, so a prefix fails exactly when it
//! holds that line).

use std::path::Path;

use super::geometry::ObjMesh;

/// The most triangles an OBJ file may hold (the tessellated quad's
/// largest count, 512² × 2).
pub const MAX_OBJ_TRIANGLES: usize = 2 * 512 * 512;

/// An OBJ file could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ObjError {
    /// The file could not be read.
    #[error("{path}: cannot read the OBJ file: {source}")]
    Io {
        /// The file as the scene names it.
        path: String,
        /// The error.
        source: std::io::Error,
    },
    /// The file is malformed at `line`.
    #[error("{path}:{line}: malformed OBJ: {message}")]
    Malformed {
        /// The file as the scene names it.
        path: String,
        /// 1-based line of the first bad line.
        line: usize,
        /// What tobj reported.
        message: String,
    },
    /// The file parses but cannot be drawn.
    #[error("{path}: {message}")]
    Unusable {
        /// The file as the scene names it.
        path: String,
        /// Why.
        message: String,
    },
}

fn options() -> tobj::LoadOptions {
    tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
    }
}

fn parse(text: &str) -> tobj::LoadResult {
    tobj::load_obj_buf(&mut text.as_bytes(), &options(), |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
}

/// The 1-based line at which tobj first fails on `text` (which fails whole).
fn failing_line(text: &str) -> usize {
    let ends: Vec<usize> = text
        .match_indices('\n')
        .map(|(i, _)| i + 1)
        .chain(std::iter::once(text.len()))
        .collect();
    // The smallest k whose prefix of k + 1 lines fails.
    let (mut lo, mut hi) = (0usize, ends.len() - 1);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if parse(&text[..ends[mid]]).is_err() {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    lo + 1
}

/// Loads the OBJ file at `file` (`named` is how the scene writes it).
pub fn load(file: &Path, named: &Path) -> Result<ObjMesh, ObjError> {
    let path = named.display().to_string();
    let text = crate::text_file::read(file).map_err(|source| ObjError::Io {
        path: path.clone(),
        source,
    })?;
    let (models, _materials) = parse(&text).map_err(|e| ObjError::Malformed {
        path: path.clone(),
        line: failing_line(&text),
        message: e.to_string(),
    })?;
    let unusable = |message: String| ObjError::Unusable {
        path: path.clone(),
        message,
    };
    let mut mesh = ObjMesh {
        path: named.to_path_buf(),
        ..Default::default()
    };
    for model in &models {
        let m = &model.mesh;
        let count = m.positions.len() / 3;
        if m.texcoords.len() / 2 != count {
            return Err(unusable(format!(
                "object {:?} has no texture coordinates (vt) on every face corner; tangent frames are computed from them",
                model.name
            )));
        }
        let base = mesh.positions.len() as u32;
        mesh.positions
            .extend(m.positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]));
        mesh.uvs
            .extend(m.texcoords.chunks_exact(2).map(|t| [t[0], 1.0 - t[1]]));
        let normals: Vec<[f32; 3]> = if m.normals.len() / 3 == count {
            m.normals.chunks_exact(3).map(|n| [n[0], n[1], n[2]]).collect()
        } else {
            Vec::new()
        };
        mesh.normals.extend(
            normals
                .iter()
                .copied()
                .chain(std::iter::repeat([0.0; 3]))
                .take(count),
        );
        mesh.indices.extend(m.indices.iter().map(|i| i + base));
        if normals.is_empty() {
            let first = base as usize;
            face_normals(&mut mesh, first, &m.indices);
        }
    }
    if mesh.indices.is_empty() {
        return Err(unusable("the file has no faces (f)".into()));
    }
    if mesh.indices.len() / 3 > MAX_OBJ_TRIANGLES {
        return Err(unusable(format!(
            "{} triangles; texstage draws at most {MAX_OBJ_TRIANGLES}",
            mesh.indices.len() / 3
        )));
    }
    let finite = |v: &[f32]| v.iter().all(|x| x.is_finite());
    if !(mesh.positions.iter().all(|p| finite(p)) && mesh.uvs.iter().all(|t| finite(t))) {
        return Err(unusable("a position or texture coordinate is not finite".into()));
    }
    for n in &mut mesh.normals {
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if !(len.is_finite() && len > 0.0) {
            return Err(unusable(
                "a vertex normal is zero or not finite (a vertex of zero-area faces only)".into(),
            ));
        }
        *n = n.map(|c| c / len);
    }
    Ok(mesh)
}

/// Accumulates area-weighted face normals (the unnormalised cross
/// product) into the normals of one object's vertices (`first..`).
fn face_normals(mesh: &mut ObjMesh, first: usize, indices: &[u32]) {
    for tri in indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| mesh.positions[first + tri[k] as usize]);
        let e1 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let e2 = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let n = [
            e1[1] * e2[2] - e1[2] * e2[1],
            e1[2] * e2[0] - e1[0] * e2[2],
            e1[0] * e2[1] - e1[1] * e2[0],
        ];
        for &i in tri {
            let slot = &mut mesh.normals[first + i as usize];
            for k in 0..3 {
                slot[k] += n[k];
            }
        }
    }
}
