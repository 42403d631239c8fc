//! Validity checks (design.md section 2). PLACEHOLDER module root: rules are being written.
