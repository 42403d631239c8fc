//! MM4UPS: mathematical morphology on unorganised point sets (Lomenie & Stamon 2008).
//!
//! A scan has no pixel grid, so the "image" is the Delaunay triangulation of the points
//! (projected on a PCA eigen-plane): each triangle carries a value `phi` (1 = the triangle
//! belongs to the shape, from the alpha complex; grey levels 0..=255 are allowed too), and the
//! structuring element of a triangle is the set of triangles sharing at least one vertex with
//! it. Erosion and dilation are the min and max over that neighbourhood; since "shares a
//! vertex" is a symmetric relation, they form an adjunction, so openings are idempotent and
//! anti-extensive exactly as on a grid. Opening removes sparse noise (small or thin groups of
//! triangles), then [`components`] finds the remaining connected pieces.
//!
//! Data flow: [`complex::project_on_eigen_plane`] -> [`TriangleComplex::new`] ->
//! [`TriangleComplex::alpha_phi`] (with [`TriangleComplex::alpha_opt`] when no alpha is given)
//! -> [`ops`] (erosion, dilation, opening, closing) -> [`components::components`].

pub mod complex;
pub mod components;
pub mod ops;

pub use complex::{project_on_eigen_plane, TriangleComplex};
pub use components::{components, Component, Connectivity};
pub use ops::{closing, complement, dilation, erosion, opening, opening_n};
