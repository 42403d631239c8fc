//! What an operation did to names: generated, modified, deleted (OCCT's TNaming_Evolution in
//! spirit). Feature regeneration uses it to resolve references across a change.

use super::{EdgeName, FaceName, VertexName};

/// A name of any kind of entity.
#[derive(
    Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub enum EntityName {
    Face(FaceName),
    Edge(EdgeName),
    Vertex(VertexName),
}

impl std::fmt::Display for EntityName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EntityName::Face(n) => n.fmt(f),
            EntityName::Edge(n) => n.fmt(f),
            EntityName::Vertex(n) => n.fmt(f),
        }
    }
}

/// One entry of a history.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Evolution {
    /// A new entity, generated from a source (a sketch entity id, or an input entity's name).
    Generated {
        from: Option<String>,
        to: EntityName,
    },
    /// An input entity that survives as one or more (split) entities.
    Modified {
        from: EntityName,
        to: Vec<EntityName>,
    },
    /// An input entity that no longer exists.
    Deleted { from: EntityName },
}

/// The history an operation returns beside its result.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct History {
    pub entries: Vec<Evolution>,
}

impl History {
    pub fn generated(&mut self, from: Option<String>, to: EntityName) {
        self.entries.push(Evolution::Generated { from, to });
    }
    pub fn modified(&mut self, from: EntityName, to: Vec<EntityName>) {
        self.entries.push(Evolution::Modified { from, to });
    }
    pub fn deleted(&mut self, from: EntityName) {
        self.entries.push(Evolution::Deleted { from });
    }
    /// A history listing every entity of `body` as generated (what a primitive returns).
    pub fn all_generated(body: &crate::Body) -> History {
        let mut h = History::default();
        for (i, n) in body.names.faces.iter().enumerate() {
            let _ = i;
            h.generated(n.source.clone(), EntityName::Face(n.clone()));
        }
        for n in &body.names.edges {
            h.generated(None, EntityName::Edge(n.clone()));
        }
        for n in &body.names.vertices {
            h.generated(None, EntityName::Vertex(n.clone()));
        }
        h
    }
}
