//! The vector-space operations NURBS algorithms need from a control point, so one generic
//! implementation serves 2D curves (pcurves, sketches), 3D curves and homogeneous points.

use glam::{DVec2, DVec3, DVec4};
use std::fmt::Debug;
use std::ops::{Add, Mul, Sub};

/// A control point: a vector of `DIM` coordinates with the affine operations the algorithms use.
pub trait CtrlPoint:
    Copy
    + Debug
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<f64, Output = Self>
    + 'static
{
    /// The zero vector.
    const ZERO: Self;
    /// Number of coordinates.
    const DIM: usize;
    /// Coordinate `i` (`i < DIM`).
    fn coord(&self, i: usize) -> f64;
    /// The point with coordinates `f(0), .., f(DIM - 1)`.
    fn from_coords(f: impl FnMut(usize) -> f64) -> Self;
    /// Squared Euclidean distance.
    fn dist2(self, o: Self) -> f64;
    /// Whether every coordinate is finite.
    fn all_finite(self) -> bool;
}

macro_rules! impl_ctrl_point {
    ($t:ty, $dim:expr) => {
        impl CtrlPoint for $t {
            const ZERO: Self = <$t>::ZERO;
            const DIM: usize = $dim;
            #[inline]
            fn coord(&self, i: usize) -> f64 {
                self.to_array()[i]
            }
            #[inline]
            fn from_coords(mut f: impl FnMut(usize) -> f64) -> Self {
                let mut a = [0.0; $dim];
                for (i, x) in a.iter_mut().enumerate() {
                    *x = f(i);
                }
                <$t>::from_array(a)
            }
            #[inline]
            fn dist2(self, o: Self) -> f64 {
                self.distance_squared(o)
            }
            #[inline]
            fn all_finite(self) -> bool {
                self.is_finite()
            }
        }
    };
}

impl_ctrl_point!(DVec2, 2);
impl_ctrl_point!(DVec3, 3);
impl_ctrl_point!(DVec4, 4);

/// A control point in homogeneous form `(w P, w)`: knot insertion and splitting are linear in
/// this form, which is why they act on it rather than on `P` and `w` separately.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Homog<P> {
    pub pw: P,
    pub w: f64,
}

impl<P: CtrlPoint> Homog<P> {
    #[inline]
    pub fn new(p: P, w: f64) -> Self {
        Homog { pw: p * w, w }
    }
    /// The Euclidean point `pw / w`.
    #[inline]
    pub fn point(&self) -> P {
        self.pw * (1.0 / self.w)
    }
}

impl<P: CtrlPoint> Add for Homog<P> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Homog {
            pw: self.pw + o.pw,
            w: self.w + o.w,
        }
    }
}

impl<P: CtrlPoint> Sub for Homog<P> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Homog {
            pw: self.pw - o.pw,
            w: self.w - o.w,
        }
    }
}

impl<P: CtrlPoint> Mul<f64> for Homog<P> {
    type Output = Self;
    #[inline]
    fn mul(self, s: f64) -> Self {
        Homog {
            pw: self.pw * s,
            w: self.w * s,
        }
    }
}

/// Binomial coefficient `C(n, k)` for the small `n` of derivative orders.
#[inline]
pub(crate) fn binomial(n: usize, k: usize) -> f64 {
    let mut r = 1.0;
    for i in 0..k.min(n - k.min(n)) {
        r = r * (n - i) as f64 / (i + 1) as f64;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binomials_match_pascal() {
        for n in 0..12 {
            for k in 0..=n {
                let pascal = if k == 0 || k == n {
                    1.0
                } else {
                    binomial(n - 1, k - 1) + binomial(n - 1, k)
                };
                assert_eq!(binomial(n, k), pascal, "C({n},{k})");
            }
        }
    }

    #[test]
    fn homogeneous_round_trip() {
        let h = Homog::new(DVec3::new(1.0, -2.0, 3.0), 0.25);
        assert_eq!(h.pw, DVec3::new(0.25, -0.5, 0.75));
        assert!((h.point() - DVec3::new(1.0, -2.0, 3.0)).length() < 1e-15);
    }
}
