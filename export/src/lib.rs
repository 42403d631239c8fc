//! recad export crate (being written).
