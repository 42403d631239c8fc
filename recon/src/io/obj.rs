//! Wavefront OBJ: `v x y z [r g b]` lines give the points; `f` lines give triangles for
//! [`read_obj_mesh`] (polygons fan-triangulated, `v/vt/vn` forms and negative indices allowed).

use super::text;
use crate::cloud::PointCloud;
use crate::error::{ReconError, Result};
use glam::DVec3;

/// A plain triangle mesh (positions and index triples), the input of the synthetic scanner.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions.
    pub vertices: Vec<DVec3>,
    /// Triangles as indices into `vertices`, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    /// Check every index is in range and every vertex is finite.
    ///
    /// # Errors
    /// [`ReconError::Degenerate`] otherwise.
    pub fn validate(&self) -> Result<()> {
        let n = self.vertices.len() as u64;
        if self
            .triangles
            .iter()
            .any(|t| t.iter().any(|&i| i as u64 >= n))
        {
            return Err(ReconError::Degenerate("a triangle index is out of range"));
        }
        if !self.vertices.iter().all(|v| v.is_finite()) {
            return Err(ReconError::Degenerate("a mesh vertex is not finite"));
        }
        Ok(())
    }
}

fn parse(bytes: &[u8], want_faces: bool) -> Result<(PointCloud, Vec<[u32; 3]>)> {
    let mut pos = Vec::new();
    let mut col = Vec::new();
    let mut all_colored = true;
    let mut tris = Vec::new();
    for item in text::lines(bytes) {
        let (line, s) = item?;
        let mut toks = s.split_whitespace();
        match toks.next() {
            Some("v") => {
                let rest: Vec<&str> = toks.collect();
                if rest.len() < 3 {
                    return Err(ReconError::Line {
                        line,
                        message: "vertex needs 3 coordinates".into(),
                    });
                }
                let v = text::floats(&mut rest.iter().copied(), rest.len().min(6), line)?;
                pos.push(DVec3::new(v[0], v[1], v[2]));
                if v.len() == 6 {
                    col.push([v[3], v[4], v[5]].map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8));
                } else {
                    all_colored = false;
                }
            }
            Some("f") if want_faces => {
                let mut idx = Vec::new();
                for t in toks {
                    let first = t.split('/').next().unwrap_or("");
                    let k: i64 = first.parse().map_err(|_| ReconError::Line {
                        line,
                        message: format!("bad face index {t:?}"),
                    })?;
                    let n = pos.len() as i64;
                    let i = if k > 0 { k - 1 } else { n + k };
                    if k == 0 || i < 0 || i >= n {
                        return Err(ReconError::Line {
                            line,
                            message: format!("face index {k} refers to no vertex (have {n})"),
                        });
                    }
                    idx.push(i as u32);
                }
                if idx.len() < 3 {
                    return Err(ReconError::Line {
                        line,
                        message: "face with fewer than 3 vertices".into(),
                    });
                }
                for k in 1..idx.len() - 1 {
                    tris.push([idx[0], idx[k], idx[k + 1]]);
                }
            }
            _ => {}
        }
    }
    let colors = (all_colored && !pos.is_empty()).then_some(col);
    Ok((
        PointCloud {
            positions: pos,
            colors,
            ..Default::default()
        },
        tris,
    ))
}

/// Parse OBJ bytes into a point set (the vertices).
///
/// # Errors
/// [`ReconError::Line`] for a malformed vertex line.
pub fn read_obj(bytes: &[u8]) -> Result<PointCloud> {
    parse(bytes, false).map(|(c, _)| c)
}

/// Parse OBJ bytes into a triangle mesh.
///
/// # Errors
/// [`ReconError::Line`] for a malformed vertex or face line.
pub fn read_obj_mesh(bytes: &[u8]) -> Result<TriMesh> {
    let (c, triangles) = parse(bytes, true)?;
    Ok(TriMesh {
        vertices: c.positions,
        triangles,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quads_fan_and_negative_indices_resolve() {
        let m = read_obj_mesh(b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1/1 2 3 4\nf -4 -3 -1\n")
            .unwrap();
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 1, 3]]);
        m.validate().unwrap();
    }

    #[test]
    fn face_index_out_of_range_names_the_line() {
        assert!(matches!(
            read_obj_mesh(b"v 0 0 0\nf 1 2 3\n"),
            Err(ReconError::Line { line: 2, .. })
        ));
    }
}
