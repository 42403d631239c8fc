//! Modelling operations. Each takes a feature id (the prefix of the persistent names it
//! creates) and a [`crate::Tolerance`], validates its input, and returns the new body with its
//! [`crate::name::History`].
//!
//! - `primitives`: box, cylinder (and, from the same builder conventions, cone, sphere, torus);
//! - `primitives_round`: cone, sphere, torus, built by `revolve`;
//! - `revolve`: a profile turned about an axis in its plane (full or partial, seams, poles);
//! - `pcurve`: exact pcurves of curves lying on planes (shared by every builder).

pub mod pcurve;
pub mod primitives;
pub mod primitives_round;
pub mod profile;
pub mod revolve;
// extrude, profile validation, transforms (engineer: extrude)
pub mod extrude;
pub mod profile_check;
pub mod profile_geom;
pub mod profile_intersect;
pub mod sweep_util;
pub mod transform;

pub use extrude::{extrude, extrude_along, Extent};
pub use primitives::{make_box, make_cylinder};
pub use primitives_round::{make_cone, make_sphere, make_torus};
pub use profile::{Profile, ProfileLoop, ProfileSegment};
pub use profile_check::{validate, ValidProfile};
pub use revolve::{revolve, Angle, Axis};
pub use transform::{mirror, rotate, transformed, translate};
