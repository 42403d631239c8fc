//! The output of tessellation: one indexed triangle mesh for the whole body.
//!
//! Points on edges and vertices are stored once and referenced by every face that touches them,
//! so the mesh of a closed shell is closed without any vertex merging. Triangles are grouped
//! per face (face colouring, previews, per-face export) and oriented outward.

use std::ops::Range;

use glam::DVec3;

use crate::name::FaceName;
use crate::topo::FaceId;

/// The triangles of one face inside [`Mesh::triangles`].
#[derive(Clone, Debug, PartialEq)]
pub struct FaceRange {
    pub face: FaceId,
    pub name: FaceName,
    /// Indices into [`Mesh::triangles`] (and [`Mesh::normals`]).
    pub triangles: Range<usize>,
    /// The largest chord deviation (mm) the refinement measured on this face's triangles:
    /// distance from the centroid and interior edge midpoints to the exact surface. At most
    /// the chord tolerance unless refinement hit its budget.
    pub max_deviation: f64,
}

/// An indexed triangle mesh with per-face ranges.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions (mm). Body vertices come first (same order as the body's vertex ids),
    /// then edge points, then face interior points.
    pub positions: Vec<DVec3>,
    /// Triangles as indices into `positions`, counter-clockwise seen from outside the solid.
    pub triangles: Vec<[u32; 3]>,
    /// Per triangle, the unit normal of the exact surface at each corner (oriented outward),
    /// for smooth shading. A vertex shared by two faces has one normal per face.
    pub normals: Vec<[DVec3; 3]>,
    /// One entry per face, in face order; the ranges tile `triangles`.
    pub faces: Vec<FaceRange>,
}

impl Mesh {
    /// The number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The corner positions of triangle `i`.
    pub fn triangle(&self, i: usize) -> [DVec3; 3] {
        let t = self.triangles[i];
        [
            self.positions[t[0] as usize],
            self.positions[t[1] as usize],
            self.positions[t[2] as usize],
        ]
    }

    /// The unit normal of the flat triangle `i` (zero if it has no area), the facet normal of STL.
    pub fn facet_normal(&self, i: usize) -> DVec3 {
        let [a, b, c] = self.triangle(i);
        (b - a).cross(c - a).normalize_or_zero()
    }

    /// The enclosed volume (mm^3): the signed sum of the tetrahedra from the origin to each
    /// triangle. Exact for a closed, outward mesh; positive for a solid.
    pub fn volume(&self) -> f64 {
        (0..self.triangles.len())
            .map(|i| {
                let [a, b, c] = self.triangle(i);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    /// The total area of the triangles (mm^2).
    pub fn area(&self) -> f64 {
        (0..self.triangles.len())
            .map(|i| {
                let [a, b, c] = self.triangle(i);
                0.5 * (b - a).cross(c - a).length()
            })
            .sum()
    }

    /// The triangles of face `face`, if the mesh has it.
    pub fn face_range(&self, face: FaceId) -> Option<&FaceRange> {
        self.faces.iter().find(|f| f.face == face)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit right tetrahedron, outward: volume 1/6, area 3/2 + sqrt(3)/2.
    fn tetra() -> Mesh {
        Mesh {
            positions: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
            triangles: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
            normals: vec![[DVec3::ZERO; 3]; 4],
            faces: Vec::new(),
        }
    }

    #[test]
    fn volume_and_area_of_a_tetrahedron() {
        let m = tetra();
        assert!((m.volume() - 1.0 / 6.0).abs() < 1e-15);
        assert!((m.area() - (1.5 + 0.75f64.sqrt())).abs() < 1e-15);
        assert!((m.facet_normal(3) - DVec3::ONE / 3f64.sqrt()).length() < 1e-15);
    }

    #[test]
    fn volume_is_translation_invariant() {
        let mut m = tetra();
        for p in &mut m.positions {
            *p += DVec3::new(100.0, -50.0, 7.0);
        }
        assert!((m.volume() - 1.0 / 6.0).abs() < 1e-11);
    }
}
