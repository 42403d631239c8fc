//! Modelling operations. Each takes a feature id (the prefix of the persistent names it
//! creates) and a [`crate::Tolerance`], validates its input, and returns the new body with its
//! [`crate::name::History`].
//!
//! - `primitives`: box, cylinder (and, from the same builder conventions, cone, sphere, torus);
//! - `pcurve`: exact pcurves of curves lying on planes (shared by every builder).

pub mod pcurve;
pub mod profile;
pub mod primitives;

pub use primitives::{make_box, make_cylinder};
pub use profile::{Profile, ProfileLoop, ProfileSegment};
