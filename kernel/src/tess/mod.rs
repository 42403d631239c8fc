//! Tessellation. PLACEHOLDER module root.
