//! Watertight tessellation of a body (design.md section 2).
//!
//! ```text
//! edges  --edge_discretize-->  one polyline per edge (chord + angle tolerance), shared
//! faces  --face_mesh-->        boundary in (u, v) through the pcurves, grid (grid.rs),
//!                              spade constrained Delaunay in the scaled (u, v) plane
//!        --refine-->           insert points until every triangle meets the tolerances,
//!                              never splitting a boundary edge
//!        --mesh-->             one indexed mesh, per-face triangle ranges, outward
//! ```
//!
//! Watertight by construction: every edge is discretised once and both of its faces use the
//! same mesh vertices for it, so a closed shell gives a closed mesh without merging vertices.

pub mod edge_discretize;
pub mod error;
pub mod face_mesh;
pub mod grid;
pub mod mesh;
pub mod options;
mod refine;

pub use error::TessError;
pub use mesh::{FaceRange, Mesh};
pub use options::TessOptions;

use crate::Body;

/// Tessellates every face of `body` into one mesh whose largest distance from the exact
/// surfaces is `opts.chord_tol` and whose normals follow the surface within `opts.angle_tol`.
///
/// # Errors
/// [`TessError::InvalidOption`] for bad options; [`TessError::BadEdge`],
/// [`TessError::OpenLoop`] and [`TessError::BadBoundary`] for topology or geometry the mesher
/// cannot use (run `kernel::check` first to get the full diagnosis);
/// [`TessError::TooManyPoints`] when the tolerance is far too small for the part.
///
/// # Examples
/// ```
/// use kernel::tess::{tessellate, TessOptions};
/// let (body, _) = kernel::ops::make_box("b", glam::DVec3::ZERO, glam::DVec3::ONE, &kernel::Tolerance::default()).unwrap();
/// let mesh = tessellate(&body, &TessOptions::default()).unwrap();
/// assert_eq!(mesh.triangle_count(), 12);
/// assert!((mesh.volume() - 1.0).abs() < 1e-12);
/// ```
pub fn tessellate(body: &Body, opts: &TessOptions) -> Result<Mesh, TessError> {
    opts.validate()?;
    let mut positions: Vec<glam::DVec3> = body.vertices.iter().map(|v| v.point).collect();
    let polylines = edge_discretize::discretize_edges(body, opts, &mut positions)?;
    let mut mesh = Mesh::default();
    for f in body.topo.face_ids() {
        let fm = face_mesh::mesh_face(body, f, &polylines, opts, &mut positions)?;
        let start = mesh.triangles.len();
        mesh.triangles.extend_from_slice(&fm.triangles);
        mesh.normals.extend_from_slice(&fm.normals);
        mesh.faces.push(FaceRange {
            face: f,
            name: body.face_name(f).clone(),
            triangles: start..mesh.triangles.len(),
            max_deviation: fm.max_deviation,
        });
    }
    mesh.positions = positions;
    Ok(mesh)
}
