//! Exact mass properties. PLACEHOLDER module root.

pub mod quadrature;
