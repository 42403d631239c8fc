//! Persistent names: structured values with a stable text form, on every face, edge and vertex.
//!
//! A face is named by the feature that made it, its role and the source entity it came from:
//! `pad1.side(sketch1.l3)`, `pad1.cap_end`, `rev2.face(sketch2.a1)`, plus an ordinal `#n` for a
//! piece of a split face. Edges are named by the (sorted) pair of faces they separate and
//! vertices by the sorted set of faces around them, each with an ordinal that separates entities
//! sharing the same faces, assigned in construction order (stable when only dimensions change).
//! See design.md section 2.

mod history;

pub use history::{EntityName, Evolution, History};

use std::fmt;

/// The persistent name of a face.
#[derive(
    Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct FaceName {
    /// The feature that created the face (`pad1`, `rev2`, `box1`).
    pub feature: String,
    /// Its role within the feature (`side`, `cap_start`, `cap_end`, `xmin`, ...).
    pub role: String,
    /// The source entity it was generated from (`sketch1.l3`), if any.
    pub source: Option<String>,
    /// 0 for an unsplit face; `1..` for pieces ordered by a stable key.
    pub ordinal: u32,
}

impl FaceName {
    pub fn new(feature: &str, role: &str) -> FaceName {
        FaceName {
            feature: feature.to_string(),
            role: role.to_string(),
            source: None,
            ordinal: 0,
        }
    }
    pub fn with_source(feature: &str, role: &str, source: &str) -> FaceName {
        FaceName {
            source: Some(source.to_string()),
            ..FaceName::new(feature, role)
        }
    }
    pub fn with_ordinal(mut self, ordinal: u32) -> FaceName {
        self.ordinal = ordinal;
        self
    }
}

impl fmt::Display for FaceName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}.{}", self.feature, self.role)?;
        if let Some(s) = &self.source {
            write!(f, "({s})")?;
        }
        if self.ordinal > 0 {
            write!(f, "#{}", self.ordinal)?;
        }
        Ok(())
    }
}

/// The persistent name of an edge: the two faces it separates (sorted; equal for a seam or a
/// pole) and an ordinal among edges between the same faces.
#[derive(
    Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct EdgeName {
    pub faces: [FaceName; 2],
    pub ordinal: u32,
}

impl fmt::Display for EdgeName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "edge[{}|{}]", self.faces[0], self.faces[1])?;
        if self.ordinal > 0 {
            write!(f, "#{}", self.ordinal)?;
        }
        Ok(())
    }
}

/// The persistent name of a vertex: the sorted set of faces around it and an ordinal.
#[derive(
    Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct VertexName {
    pub faces: Vec<FaceName>,
    pub ordinal: u32,
}

impl fmt::Display for VertexName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "vertex[")?;
        for (i, n) in self.faces.iter().enumerate() {
            if i > 0 {
                write!(f, "|")?;
            }
            write!(f, "{n}")?;
        }
        write!(f, "]")?;
        if self.ordinal > 0 {
            write!(f, "#{}", self.ordinal)?;
        }
        Ok(())
    }
}

/// Names of every entity of a body, indexed by id.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Names {
    pub faces: Vec<FaceName>,
    pub edges: Vec<EdgeName>,
    pub vertices: Vec<VertexName>,
}
