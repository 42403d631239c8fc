//! Fitting NURBS to data: interpolation now; approximation within a tolerance comes with recon.

pub mod interpolate;
