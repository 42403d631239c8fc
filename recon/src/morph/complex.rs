//! The triangle complex MM4UPS works on: a 2D Delaunay triangulation with each triangle's
//! vertex-sharing neighbourhood (the structuring element) built once, and the alpha-complex
//! membership `phi` of each triangle.
//!
//! The neighbourhoods are stored as sorted index lists so erosion and dilation are a plain
//! min/max over a slice and every output is deterministic.

use glam::{DVec2, DVec3};
use spade::{DelaunayTriangulation, Point2, Triangulation};

use crate::pca::PrincipalAxes;
use crate::{ReconError, Result};

/// Project 3D points on the plane through the PCA centroid spanned by two principal axes.
///
/// `u` and `v` index `axes.axes` (0 = least variance ... 2 = most variance); the result is
/// `((p - c) . axes[u], (p - c) . axes[v])` for each point, in mm. The usual choice for a
/// roughly flat patch is `u = 2, v = 1` (the two largest-variance axes).
///
/// # Errors
/// [`ReconError::InvalidParameter`] when `u` or `v` is not 0, 1 or 2, or when `u == v`.
pub fn project_on_eigen_plane(
    points: &[DVec3],
    axes: &PrincipalAxes,
    u: usize,
    v: usize,
) -> Result<Vec<DVec2>> {
    for (name, i) in [("u", u), ("v", v)] {
        if i > 2 {
            return Err(ReconError::InvalidParameter {
                name,
                value: i as f64,
                reason: "an eigen-axis index is 0, 1 or 2",
            });
        }
    }
    if u == v {
        return Err(ReconError::InvalidParameter {
            name: "v",
            value: v as f64,
            reason: "the two eigen-axes of a plane must differ",
        });
    }
    let (a, b, c) = (axes.axes[u], axes.axes[v], axes.centroid);
    Ok(points
        .iter()
        .map(|p| DVec2::new((*p - c).dot(a), (*p - c).dot(b)))
        .collect())
}

/// Circumradius of the triangle `a b c` (infinite for a degenerate triangle).
pub fn circumradius(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    let (ab, bc, ca) = (a.distance(b), b.distance(c), c.distance(a));
    let twice_area = (b - a).perp_dot(c - a).abs();
    if twice_area == 0.0 {
        return f64::INFINITY;
    }
    // R = abc / (4 * area)
    ab * bc * ca / (2.0 * twice_area)
}

/// A 2D Delaunay triangulation with per-triangle neighbourhoods.
///
/// Triangles are numbered `0..len()`; vertices are the distinct input points (duplicates
/// collapse onto the first copy, see [`TriangleComplex::vertex_of_point`]).
#[derive(Clone, Debug)]
pub struct TriangleComplex {
    vertices: Vec<DVec2>,
    point_vertex: Vec<usize>,
    triangles: Vec<[usize; 3]>,
    vertex_neighbours: Vec<Vec<usize>>,
    edge_neighbours: Vec<Vec<usize>>,
    edge_lengths: Vec<f64>,
}

impl TriangleComplex {
    /// Triangulate `points` (Delaunay, by `spade`) and build the neighbourhoods.
    ///
    /// # Errors
    /// [`ReconError::Degenerate`] for a non-finite or out-of-range coordinate, or when the
    /// points make no triangle (fewer than 3 distinct points, or all collinear).
    pub fn new(points: &[DVec2]) -> Result<TriangleComplex> {
        let mut dt: DelaunayTriangulation<Point2<f64>> = DelaunayTriangulation::new();
        let mut point_vertex = Vec::with_capacity(points.len());
        for p in points {
            let h = dt
                .insert(Point2::new(p.x, p.y))
                .map_err(|_| ReconError::Degenerate("a point is not finite or out of range"))?;
            point_vertex.push(h.index());
        }
        let vertices: Vec<DVec2> = dt
            .vertices()
            .map(|v| DVec2::new(v.position().x, v.position().y))
            .collect();
        // spade's face 0 is the outer face; inner faces are numbered from 1.
        let mut face_to_tri = vec![usize::MAX; dt.all_faces().len()];
        let mut triangles = Vec::with_capacity(dt.num_inner_faces());
        for f in dt.inner_faces() {
            face_to_tri[f.fix().index()] = triangles.len();
            triangles.push(f.vertices().map(|v| v.fix().index()));
        }
        if triangles.is_empty() {
            return Err(ReconError::Degenerate(
                "the points make no triangle (fewer than 3 distinct or all collinear)",
            ));
        }
        let mut edge_neighbours = vec![Vec::new(); triangles.len()];
        for f in dt.inner_faces() {
            let t = face_to_tri[f.fix().index()];
            for e in f.adjacent_edges() {
                if let Some(g) = e.rev().face().as_inner() {
                    edge_neighbours[t].push(face_to_tri[g.fix().index()]);
                }
            }
            edge_neighbours[t].sort_unstable();
        }
        let mut incident = vec![Vec::new(); vertices.len()];
        for (t, tri) in triangles.iter().enumerate() {
            for &v in tri {
                incident[v].push(t);
            }
        }
        let vertex_neighbours = triangles
            .iter()
            .map(|tri| {
                let mut n: Vec<usize> = tri
                    .iter()
                    .flat_map(|&v| incident[v].iter().copied())
                    .collect();
                n.sort_unstable();
                n.dedup();
                n
            })
            .collect();
        let edge_lengths = dt
            .undirected_edges()
            .map(|e| {
                let [a, b] = e.positions();
                DVec2::new(a.x, a.y).distance(DVec2::new(b.x, b.y))
            })
            .collect();
        Ok(TriangleComplex {
            vertices,
            point_vertex,
            triangles,
            vertex_neighbours,
            edge_neighbours,
            edge_lengths,
        })
    }

    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.triangles.len()
    }

    /// True when there is no triangle (never, for a complex built by [`TriangleComplex::new`]).
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// Distinct vertex positions.
    pub fn vertices(&self) -> &[DVec2] {
        &self.vertices
    }

    /// The vertex index of input point `i` (`None` when out of range).
    pub fn vertex_of_point(&self, i: usize) -> Option<usize> {
        self.point_vertex.get(i).copied()
    }

    /// Triangles as vertex-index triples (counter-clockwise).
    pub fn triangles(&self) -> &[[usize; 3]] {
        &self.triangles
    }

    /// The structuring element of triangle `t`: every triangle sharing at least one vertex
    /// with it, `t` included, sorted.
    pub fn vertex_neighbours(&self, t: usize) -> &[usize] {
        &self.vertex_neighbours[t]
    }

    /// The triangles sharing an edge with `t` (at most 3, `t` excluded), sorted.
    pub fn edge_neighbours(&self, t: usize) -> &[usize] {
        &self.edge_neighbours[t]
    }

    /// Circumradius of triangle `t`, mm.
    pub fn circumradius(&self, t: usize) -> f64 {
        let [a, b, c] = self.triangles[t].map(|v| self.vertices[v]);
        circumradius(a, b, c)
    }

    /// Lengths of the Delaunay edges (each undirected edge once), in spade's edge order.
    pub fn edge_lengths(&self) -> &[f64] {
        &self.edge_lengths
    }

    /// Automatic alpha: `factor` times the median Delaunay edge length.
    ///
    /// This is a stand-in, not the paper's exact rule (which derives alpha from the edge-length
    /// statistics of the triangulation as well): the median tracks the sampling step of the
    /// dense part of the cloud and ignores the long edges that sparse noise and the convex
    /// hull add. A triangle of a regular sampling with step `h` has circumradius about
    /// `h / sqrt(3)`, and random samplings have many obtuse triangles with larger radii, so
    /// `factor` about 1 to 2 keeps the dense region filled.
    ///
    /// # Errors
    /// [`ReconError::InvalidParameter`] when `factor` is not finite and positive.
    pub fn alpha_opt(&self, factor: f64) -> Result<f64> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(ReconError::InvalidParameter {
                name: "factor",
                value: factor,
                reason: "the alpha factor must be finite and positive",
            });
        }
        let mut l = self.edge_lengths.clone();
        l.sort_unstable_by(f64::total_cmp);
        let n = l.len();
        let median = if n % 2 == 1 {
            l[n / 2]
        } else {
            0.5 * (l[n / 2 - 1] + l[n / 2])
        };
        Ok(factor * median)
    }

    /// Alpha-complex membership: `phi[t] = 1` when triangle `t`'s circumradius is at most
    /// `alpha` (mm), else 0.
    ///
    /// # Errors
    /// [`ReconError::InvalidParameter`] when `alpha` is NaN or negative.
    pub fn alpha_phi(&self, alpha: f64) -> Result<Vec<u8>> {
        if alpha.is_nan() || alpha < 0.0 {
            return Err(ReconError::InvalidParameter {
                name: "alpha",
                value: alpha,
                reason: "alpha must be a non-negative radius",
            });
        }
        Ok((0..self.len())
            .map(|t| u8::from(self.circumradius(t) <= alpha))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circumradius_of_right_triangle_is_half_hypotenuse() {
        let r = circumradius(DVec2::ZERO, DVec2::new(3.0, 0.0), DVec2::new(0.0, 4.0));
        assert!((r - 2.5).abs() < 1e-12, "{r}");
        assert!(circumradius(DVec2::ZERO, DVec2::X, 2.0 * DVec2::X).is_infinite());
    }

    #[test]
    fn square_with_centre_has_four_triangles_all_sharing_the_centre() {
        let p = [
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(0.0, 2.0),
            DVec2::new(1.0, 1.0),
        ];
        let c = TriangleComplex::new(&p).unwrap();
        assert_eq!(c.len(), 4);
        for t in 0..4 {
            assert_eq!(c.vertex_neighbours(t), &[0, 1, 2, 3]);
            assert_eq!(c.edge_neighbours(t).len(), 2);
            assert!((c.circumradius(t) - 1.0).abs() < 1e-12);
        }
        // 4 hull edges of length 2, 4 spokes of length sqrt 2: median = (sqrt2 + 2) / 2.
        let a = c.alpha_opt(1.0).unwrap();
        assert!((a - (2f64.sqrt() + 2.0) / 2.0).abs() < 1e-12, "{a}");
        assert_eq!(c.alpha_phi(0.99).unwrap(), vec![0; 4]);
        // The radius is 1 up to rounding: just above it every triangle is in.
        assert_eq!(c.alpha_phi(1.0 + 1e-9).unwrap(), vec![1; 4]);
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(TriangleComplex::new(&[DVec2::ZERO, DVec2::X, 2.0 * DVec2::X]).is_err());
        assert!(TriangleComplex::new(&[DVec2::ZERO, DVec2::X, DVec2::new(f64::NAN, 1.0)]).is_err());
    }
}
