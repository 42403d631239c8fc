//! recad recon crate (being written).
