//! Planar profiles: the input of extrude and revolve.
//!
//! A profile lives on a sketch plane (a [`Frame`]: the profile's 2D coordinates `(x, y)` map to
//! `frame.to_world(x, y, 0)`). It is one outer loop and any number of holes, each a closed chain
//! of 2D curve segments. Every segment carries the id of the sketch entity it came from, which
//! becomes the `source` of the persistent names of the faces it generates.

use crate::geom::{Curve2, Interval};
use crate::math::Frame;

/// One segment of a profile loop: `curve` over `range`, traversed from `range.lo` to
/// `range.hi`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ProfileSegment {
    /// The sketch entity id (`sketch1.l3`), used for persistent names.
    pub source: String,
    pub curve: Curve2,
    pub range: Interval,
}

/// A closed chain of segments, each ending where the next begins (within tolerance).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ProfileLoop {
    pub segments: Vec<ProfileSegment>,
}

/// A planar region: an outer loop and holes, on `plane`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Profile {
    /// An id for error messages (`sketch1`).
    pub id: String,
    pub plane: Frame,
    pub outer: ProfileLoop,
    pub holes: Vec<ProfileLoop>,
}
