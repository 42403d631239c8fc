//! A catalogue of test solids with closed-form mass properties, shared by the tests of every
//! crate (tessellation, mass properties, checks, exporters) and by the benchmarks.
//!
//! Each entry's `exact` values are computed from formulas written here independently of the
//! kernel's integrators, so a test comparing `kernel::props` against them has an independent
//! truth.

use std::f64::consts::PI;

use glam::DVec3;

use crate::math::Frame;
use crate::ops;
use crate::{Body, Tolerance};

/// Closed-form mass properties of a fixture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exact {
    pub volume: f64,
    pub area: f64,
    pub centroid: DVec3,
}

/// A named test solid and its exact properties.
#[derive(Clone, Debug)]
pub struct Fixture {
    pub name: &'static str,
    pub body: Body,
    pub exact: Exact,
}

/// Every fixture. Building them must not fail; a failure is a kernel bug, reported as an error.
pub fn catalogue() -> Result<Vec<Fixture>, crate::KernelError> {
    let tol = Tolerance::default();
    let mut out = Vec::new();

    let (a, b, c) = (10.0, 20.0, 30.0);
    let corner = DVec3::new(-1.0, 2.0, 3.0);
    out.push(Fixture {
        name: "box",
        body: ops::make_box("box1", corner, DVec3::new(a, b, c), &tol)?.0,
        exact: Exact {
            volume: a * b * c,
            area: 2.0 * (a * b + b * c + a * c),
            centroid: corner + 0.5 * DVec3::new(a, b, c),
        },
    });

    let (r, h) = (4.0, 12.0);
    let frame = Frame::from_z_x(DVec3::new(1.0, -2.0, 0.5), DVec3::new(1.0, 1.0, 2.0), DVec3::X)
        .ok_or_else(|| crate::KernelError::Internal("fixture frame".into()))?;
    out.push(Fixture {
        name: "cylinder_tilted",
        body: ops::make_cylinder("cyl1", frame, r, h, &tol)?.0,
        exact: Exact {
            volume: PI * r * r * h,
            area: 2.0 * PI * r * (r + h),
            centroid: frame.origin + frame.z * (0.5 * h),
        },
    });
    Ok(out)
}
