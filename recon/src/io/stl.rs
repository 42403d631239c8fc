//! STL (binary or ASCII) read as a point set: the unique triangle corners, in the order of
//! first appearance (duplicates are found by exact bit pattern, so the result is deterministic).

use super::text;
use crate::cloud::PointCloud;
use crate::error::{ReconError, Result};
use glam::DVec3;
use std::collections::HashMap;

const BINARY_HEADER: usize = 80;
const BINARY_RECORD: usize = 50;

fn dedup(corners: Vec<DVec3>) -> PointCloud {
    let mut seen: HashMap<[u64; 3], ()> = HashMap::with_capacity(corners.len() / 4);
    let mut out = Vec::with_capacity(corners.len() / 4);
    for p in corners {
        let key = [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
        if seen.insert(key, ()).is_none() {
            out.push(p);
        }
    }
    PointCloud::from_positions(out)
}

/// Parse STL bytes. A file whose length is exactly `84 + 50 n` for the triangle count `n` in
/// its header is binary; otherwise it must be ASCII starting with `solid`.
///
/// # Errors
/// [`ReconError::Byte`] for a binary file of the wrong length, [`ReconError::Line`] for a bad
/// ASCII `vertex` line.
pub fn read_stl(bytes: &[u8]) -> Result<PointCloud> {
    if bytes.len() >= BINARY_HEADER + 4 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        let need = BINARY_HEADER + 4 + n.saturating_mul(BINARY_RECORD);
        if need == bytes.len() {
            let mut corners = Vec::with_capacity(3 * n);
            for r in bytes[84..].chunks_exact(BINARY_RECORD) {
                for k in 0..3 {
                    let o = 12 + 12 * k;
                    let f = |j: usize| {
                        f32::from_le_bytes([r[o + j], r[o + j + 1], r[o + j + 2], r[o + j + 3]])
                            as f64
                    };
                    corners.push(DVec3::new(f(0), f(4), f(8)));
                }
            }
            return Ok(dedup(corners));
        }
        if !bytes.trim_ascii_start().starts_with(b"solid") {
            return Err(ReconError::Byte {
                offset: bytes.len().min(need) as u64,
                message: format!(
                    "binary STL declares {n} triangles ({need} bytes) but has {} bytes",
                    bytes.len()
                ),
            });
        }
    }
    let mut corners = Vec::new();
    for item in text::lines(bytes) {
        let (line, s) = item?;
        let mut toks = s.split_whitespace();
        if toks.next() == Some("vertex") {
            let v = text::floats(&mut toks, 3, line)?;
            corners.push(DVec3::new(v[0], v[1], v[2]));
        }
    }
    Ok(dedup(corners))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary_triangles_share_corners() {
        let mut b = vec![0u8; 80];
        b.extend_from_slice(&2u32.to_le_bytes());
        let tri = |b: &mut Vec<u8>, pts: [[f32; 3]; 3]| {
            b.extend_from_slice(&[0u8; 12]);
            for p in pts {
                for v in p {
                    b.extend_from_slice(&v.to_le_bytes());
                }
            }
            b.extend_from_slice(&[0u8; 2]);
        };
        tri(&mut b, [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
        tri(&mut b, [[1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]]);
        let c = read_stl(&b).unwrap();
        assert_eq!(c.len(), 4);
        assert_eq!(c.positions[3], DVec3::new(1.0, 1.0, 0.0));
        // One byte short: neither valid binary nor ASCII.
        assert!(matches!(
            read_stl(&b[..b.len() - 1]),
            Err(ReconError::Byte { .. })
        ));
    }

    #[test]
    fn ascii_vertices_are_read() {
        let t = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
        assert_eq!(read_stl(t.as_bytes()).unwrap().len(), 3);
    }
}
