//! Planar profiles: the input of extrude and revolve.
//!
//! A profile lives on a sketch plane (a [`Frame`]: the profile's 2D coordinates `(x, y)` map to
//! `frame.to_world(x, y, 0)`). It is one outer loop and any number of holes, each a closed chain
//! of 2D curve segments. Every segment carries the id of the sketch entity it came from, which
//! becomes the `source` of the persistent names of the faces it generates.

use crate::geom::{Curve2, Interval};
use crate::math::Frame;

/// One segment of a profile loop: `curve` over `range`, traversed from `range.lo` to
/// `range.hi`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ProfileSegment {
    /// The sketch entity id (`sketch1.l3`), used for persistent names.
    pub source: String,
    pub curve: Curve2,
    pub range: Interval,
}

/// A closed chain of segments, each ending where the next begins (within tolerance).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ProfileLoop {
    pub segments: Vec<ProfileSegment>,
}

/// A planar region: an outer loop and holes, on `plane`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Profile {
    /// An id for error messages (`sketch1`).
    pub id: String,
    pub plane: Frame,
    pub outer: ProfileLoop,
    pub holes: Vec<ProfileLoop>,
}

impl ProfileSegment {
    /// The start point (at `range.lo`).
    pub fn start(&self) -> glam::DVec2 {
        self.curve.point(self.range.lo)
    }

    /// The end point (at `range.hi`).
    pub fn end(&self) -> glam::DVec2 {
        self.curve.point(self.range.hi)
    }

    /// The same segment traversed the other way: a curve whose parameter runs backwards, over
    /// a range that again runs from `lo` to `hi`. Exact for lines and conics; for NURBS the
    /// control polygon and knots are reflected (`t -> a + b - t`).
    pub fn reversed(&self) -> ProfileSegment {
        let Interval { lo, hi } = self.range;
        let (curve, range) = match &self.curve {
            Curve2::Line { origin, dir } => {
                // p(t) = o + t d; q(s) = p(lo + hi - s) = (o + (lo + hi) d) - s d.
                (
                    Curve2::Line {
                        origin: *origin + (lo + hi) * *dir,
                        dir: -*dir,
                    },
                    self.range,
                )
            }
            Curve2::Circle {
                center,
                x,
                y,
                radius,
            } => {
                // Flip y and negate t: q(s) = c + r (cos s x - sin s y) equals p(-s).
                (
                    Curve2::Circle {
                        center: *center,
                        x: *x,
                        y: -*y,
                        radius: *radius,
                    },
                    Interval::new(-hi, -lo),
                )
            }
            Curve2::Ellipse {
                center,
                x,
                y,
                major,
                minor,
            } => (
                Curve2::Ellipse {
                    center: *center,
                    x: *x,
                    y: -*y,
                    major: *major,
                    minor: *minor,
                },
                Interval::new(-hi, -lo),
            ),
            Curve2::Nurbs(n) => {
                let a = n.knots[n.degree];
                let b = n.knots[n.knots.len() - n.degree - 1];
                let mut knots: Vec<f64> = n.knots.iter().rev().map(|k| a + b - k).collect();
                // Keep the knot vector exactly non-decreasing.
                for i in 1..knots.len() {
                    if knots[i] < knots[i - 1] {
                        knots[i] = knots[i - 1];
                    }
                }
                let ctrl = n.ctrl.iter().rev().copied().collect();
                let weights = n
                    .weights
                    .as_ref()
                    .map(|w| w.iter().rev().copied().collect());
                let c = crate::geom::nurbs::NurbsCurveG {
                    degree: n.degree,
                    knots,
                    ctrl,
                    weights,
                };
                (Curve2::Nurbs(c), Interval::new(a + b - hi, a + b - lo))
            }
        };
        ProfileSegment {
            source: self.source.clone(),
            curve,
            range,
        }
    }
}

impl ProfileLoop {
    /// The loop traversed the other way (segments in reverse order, each reversed).
    pub fn reversed(&self) -> ProfileLoop {
        ProfileLoop {
            segments: self.segments.iter().rev().map(|s| s.reversed()).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    fn check_reversal(seg: &ProfileSegment) {
        let r = seg.reversed();
        assert_eq!(r.source, seg.source);
        for k in 0..=10 {
            let s = k as f64 / 10.0;
            let p = seg.curve.point(seg.range.lerp(s));
            let q = r.curve.point(r.range.lerp(1.0 - s));
            assert!(p.distance(q) < 1e-12, "{p} vs {q}");
        }
    }

    #[test]
    fn reversal_is_pointwise_exact_for_lines_and_conics() {
        check_reversal(&ProfileSegment {
            source: "l1".into(),
            curve: Curve2::line(DVec2::new(1.0, 2.0), DVec2::new(0.6, 0.8)),
            range: Interval::new(-1.0, 4.0),
        });
        check_reversal(&ProfileSegment {
            source: "a1".into(),
            curve: Curve2::circle_ccw(DVec2::new(3.0, -1.0), 2.0),
            range: Interval::new(0.3, 2.5),
        });
        check_reversal(&ProfileSegment {
            source: "e1".into(),
            curve: Curve2::Ellipse {
                center: DVec2::ZERO,
                x: DVec2::Y,
                y: -DVec2::X,
                major: 3.0,
                minor: 1.0,
            },
            range: Interval::new(-1.0, 1.0),
        });
    }
}
