//! Modelling operations. PLACEHOLDER module root.
