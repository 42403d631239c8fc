//! Exact mass properties: volume, area, centroid and inertia by Gauss-Legendre quadrature on
//! the exact surfaces over each face's trimmed `(u, v)` domain (divergence theorem on the
//! boundary, Green's theorem on each face), never on a mesh, so analytic solids come out to
//! ~1e-12 relative.
//!
//! - [`quadrature`]: Gauss-Legendre rules and adaptive 1D integration (also used by
//!   `Curve::length`);
//! - `breaks`: where integration intervals are cut (angles, knots, crossings);
//! - `green`: face integrals as loop integrals along the pcurves;
//! - `mass`: the moment integrands and the assembly into [`MassProps`];
//! - `options`: [`PropsOptions`] (order, error estimate, refinement).

pub mod breaks;
mod green;
mod mass;
mod options;
pub mod quadrature;

pub use mass::{face_area, face_area_with, mass_properties, shell_signed_volume, MassProps};
pub use options::{PropsOptions, MAX_ORDER};

pub(crate) use green::{loop_uv_area, Quad};
