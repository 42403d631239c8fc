//! recad sketch crate (being written).
