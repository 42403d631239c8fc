//! recad features crate (being written).
