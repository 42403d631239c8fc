//! Linear extrusion of a planar profile into a solid.
//!
//! The profile is validated first ([`super::profile_check`]), so the region lies on the left
//! of every loop. Each segment sweeps one side face, named `feature.side(<source>)`; the two
//! caps are `feature.cap_start` (at the start of the extent) and `feature.cap_end`.
//!
//! Surfaces: a line sweeps a [`Plane`] whose frame is chosen so its normal points out; an arc
//! or circle swept along the plane normal sweeps a [`Cylinder`] with axis along the sweep (an
//! arc turning clockwise — a hole, a concave notch — has its material outside, so its face is
//! reversed); everything else (ellipses, B-splines, circles swept obliquely) sweeps an
//! [`Extrusion`] of the segment's 3D curve, whose natural normal `c' × d` is outward because
//! the region is on the left of `c'`.
//!
//! Parametrisation, shared by every side kind, makes the pcurves exact lines: with `c(t)` the
//! segment's 3D curve on the sketch plane, `v` the signed distance along the unit sweep
//! direction `d`, the side point is `c(t) + v d`; a profile edge is a u-line at `v = v0` or
//! `v1`, a lateral edge `Q + v d` (a [`Line`] with parameter `v`) is a v-line. Caps get their
//! pcurves by exact projection ([`super::pcurve::on_plane`]).

use std::collections::BTreeMap;
use std::f64::consts::TAU;

use glam::{DVec2, DVec3};

use super::pcurve;
use super::profile::Profile;
use super::profile_check::validate;
use super::sweep_util::{lift, translated};
use crate::body::Body;
use crate::error::{KernelError, Result};
use crate::geom::{Curve, Curve2, Cylinder, Extrusion, Interval, Line, Plane, Surface};
use crate::math::Frame;
use crate::name::{EntityName, FaceName, History};
use crate::topo::{EdgeId, VertexId};
use crate::Tolerance;

/// How far to extrude, along the sweep direction (mm).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Extent {
    /// From the sketch plane to `d` along the direction (negative: the opposite side).
    Distance(f64),
    /// `total` split evenly on both sides of the sketch plane (`total > 0`).
    Symmetric(f64),
    /// `forward` along the direction and `backward` against it (either may be negative, as
    /// long as `forward + backward` is not zero).
    TwoSided { forward: f64, backward: f64 },
}

impl Extent {
    /// `(start, end)`: the signed distances of `cap_start` and `cap_end` along the direction.
    fn ends(&self) -> Result<(f64, f64)> {
        let finite = |what: &'static str, v: f64| {
            if v.is_finite() {
                Ok(v)
            } else {
                Err(KernelError::InvalidParameter {
                    what,
                    value: format!("{v}"),
                })
            }
        };
        match *self {
            Extent::Distance(d) => Ok((0.0, finite("extrude distance", d)?)),
            Extent::Symmetric(t) => {
                let t = finite("extrude symmetric total", t)?;
                if t < 0.0 {
                    return Err(KernelError::InvalidParameter {
                        what: "extrude symmetric total",
                        value: format!("{t}"),
                    });
                }
                Ok((-0.5 * t, 0.5 * t))
            }
            Extent::TwoSided { forward, backward } => Ok((
                -finite("extrude backward distance", backward)?,
                finite("extrude forward distance", forward)?,
            )),
        }
    }
}

/// Extrudes `profile` along its plane normal.
///
/// # Errors
/// `BadProfile` from validation, `InvalidParameter` for a non-finite or zero-length extent.
///
/// # Examples
/// ```
/// use kernel::geom::{Curve2, Interval};
/// use kernel::math::{DVec2, Frame};
/// use kernel::ops::{extrude, Extent, Profile, ProfileLoop, ProfileSegment};
/// use kernel::Tolerance;
///
/// let circle = ProfileSegment {
///     source: "sk1.c1".into(),
///     curve: Curve2::circle_ccw(DVec2::ZERO, 2.0),
///     range: Interval::new(0.0, std::f64::consts::TAU),
/// };
/// let outer = ProfileLoop { segments: vec![circle] };
/// let profile = Profile { id: "sk1".into(), plane: Frame::WORLD, outer, holes: vec![] };
/// let (body, _history) = extrude("pad1", &profile, Extent::Distance(5.0), &Tolerance::default())?;
/// assert_eq!(body.face_count(), 3);
/// assert!(body.names.faces.iter().any(|n| n.to_string() == "pad1.side(sk1.c1)"));
/// # Ok::<(), kernel::KernelError>(())
/// ```
pub fn extrude(
    feature: &str,
    profile: &Profile,
    extent: Extent,
    tol: &Tolerance,
) -> Result<(Body, History)> {
    extrude_along(feature, profile, profile.plane.z, extent, tol)
}

/// Extrudes `profile` along `direction` (not parallel to the sketch plane); distances are
/// measured along the unit direction, so the height above the plane is `distance * cos`.
///
/// # Errors
/// As [`extrude`], and `Degenerate` when the direction is zero, not finite or parallel to the
/// plane (within `tol.angular`).
pub fn extrude_along(
    feature: &str,
    profile: &Profile,
    direction: DVec3,
    extent: Extent,
    tol: &Tolerance,
) -> Result<(Body, History)> {
    let valid = validate(profile, tol)?;
    let p = valid.profile();
    let f = p.plane;
    let dir = direction.try_normalize().ok_or_else(|| {
        KernelError::Degenerate(format!(
            "extrude direction {direction} of feature {feature}"
        ))
    })?;
    let cos = dir.dot(f.z);
    if cos.abs() <= tol.angular {
        return Err(KernelError::Degenerate(format!(
            "extrude direction {direction} of feature {feature} is parallel to the sketch plane"
        )));
    }
    let (mut start, mut end) = extent.ends()?;
    if (end - start).abs() * cos.abs() <= tol.linear {
        return Err(KernelError::InvalidParameter {
            what: "extrude length (zero)",
            value: format!("{} mm in feature {feature}", end - start),
        });
    }
    // Sweep towards the side of the plane normal so the region is on the left of every loop
    // seen along the sweep.
    let d = if cos < 0.0 {
        start = -start;
        end = -end;
        -dir
    } else {
        dir
    };
    // Along the plane normal when the sideways drift over the extent is within the linear
    // tolerance: then sweep exactly along the normal, and arcs become cylinders.
    let upright = d.cross(f.z).length() * start.abs().max(end.abs()) <= tol.linear;
    let d = if upright { f.z } else { d };
    let (v0, v1, low_is_start) = if start < end {
        (start, end, true)
    } else {
        (end, start, false)
    };
    let cap_start = FaceName::new(feature, "cap_start");
    let cap_end = FaceName::new(feature, "cap_end");
    let (low_name, high_name) = if low_is_start {
        (cap_start, cap_end)
    } else {
        (cap_end, cap_start)
    };

    let mut b = Body::new();
    let shell = b.topo.add_shell();
    let mut edge_source: Vec<Option<String>> = Vec::new();
    let mut add_edge =
        |b: &mut Body, c: Curve, r: Interval, s: VertexId, e: VertexId, src: Option<String>| {
            edge_source.push(src);
            b.add_edge(c, r, s, e, tol.linear)
        };

    struct LoopEdges {
        bottom: Vec<EdgeId>,
        top: Vec<EdgeId>,
    }
    let mut loops_edges = Vec::new();
    let mut side_ordinal: BTreeMap<String, u32> = BTreeMap::new();
    for lp in std::iter::once(&p.outer).chain(p.holes.iter()) {
        let n = lp.segments.len();
        let mut curves = Vec::with_capacity(n);
        for s in &lp.segments {
            let lifted = lift(&f, s).ok_or_else(|| {
                KernelError::Internal(format!("segment {} lifted to nothing", s.source))
            })?;
            curves.push(lifted);
        }
        let q: Vec<DVec3> = curves.iter().map(|(c, r)| c.point(r.lo)).collect();
        let vb: Vec<VertexId> = q
            .iter()
            .map(|&x| b.add_vertex(x + d * v0, tol.linear))
            .collect();
        let vt: Vec<VertexId> = q
            .iter()
            .map(|&x| b.add_vertex(x + d * v1, tol.linear))
            .collect();
        let lateral: Vec<EdgeId> = (0..n)
            .map(|k| {
                add_edge(
                    &mut b,
                    Curve::Line(Line {
                        origin: q[k],
                        dir: d,
                    }),
                    Interval::new(v0, v1),
                    vb[k],
                    vt[k],
                    None,
                )
            })
            .collect();
        let mut bottom = Vec::with_capacity(n);
        let mut top = Vec::with_capacity(n);
        for (k, (c, r)) in curves.iter().enumerate() {
            let src = Some(lp.segments[k].source.clone());
            bottom.push(add_edge(
                &mut b,
                translated(c, d * v0),
                *r,
                vb[k],
                vb[(k + 1) % n],
                src.clone(),
            ));
            top.push(add_edge(
                &mut b,
                translated(c, d * v1),
                *r,
                vt[k],
                vt[(k + 1) % n],
                src,
            ));
        }
        for (k, (c, r)) in curves.iter().enumerate() {
            let seg = &lp.segments[k];
            let ord = side_ordinal.entry(seg.source.clone()).or_insert(0);
            let name = FaceName::with_source(feature, "side", &seg.source).with_ordinal(*ord);
            *ord += 1;
            let (l_start, l_end) = (lateral[k], lateral[(k + 1) % n]);
            let side = side_face(c, *r, d, upright)?;
            let pc = |e: EdgeId, b: &Body| match &side.surface {
                Surface::Plane(pl) => b.edges[e.index()]
                    .curve
                    .as_ref()
                    .map(|c| pcurve::on_plane(pl, c)),
                _ => None,
            };
            let uses = match &side.surface {
                Surface::Plane(_) => {
                    let get = |e: EdgeId| {
                        pc(e, &b)
                            .ok_or_else(|| KernelError::Internal("side edge without curve".into()))
                    };
                    vec![
                        (bottom[k], false, get(bottom[k])?),
                        (l_end, false, get(l_end)?),
                        (top[k], true, get(top[k])?),
                        (l_start, true, get(l_start)?),
                    ]
                }
                _ => {
                    let (s, off) = (side.u_scale, side.u_offset);
                    vec![
                        (
                            bottom[k],
                            false,
                            Curve2::line(DVec2::new(off, v0), DVec2::new(s, 0.0)),
                        ),
                        (
                            l_end,
                            false,
                            Curve2::line(DVec2::new(s * r.hi + off, 0.0), DVec2::Y),
                        ),
                        (
                            top[k],
                            true,
                            Curve2::line(DVec2::new(off, v1), DVec2::new(s, 0.0)),
                        ),
                        (
                            l_start,
                            true,
                            Curve2::line(DVec2::new(s * r.lo + off, 0.0), DVec2::Y),
                        ),
                    ]
                }
            };
            let face = b.add_face(shell, side.surface, side.reversed, name);
            b.add_loop(face, uses);
        }
        loops_edges.push(LoopEdges { bottom, top });
    }

    // Caps: the top agrees with the sketch plane's normal, the bottom faces the other way.
    let top_plane = Plane {
        frame: Frame {
            origin: f.origin + d * v1,
            ..f
        },
    };
    let bot_plane = Plane {
        frame: Frame {
            origin: f.origin + d * v0,
            x: f.x,
            y: -f.y,
            z: -f.z,
        },
    };
    let cap = |b: &mut Body, plane: Plane, name: FaceName, low: bool| -> Result<()> {
        let face = b.add_face(shell, Surface::Plane(plane), false, name);
        for le in &loops_edges {
            let es: Vec<EdgeId> = if low {
                le.bottom.iter().rev().copied().collect()
            } else {
                le.top.clone()
            };
            let mut uses = Vec::with_capacity(es.len());
            for e in es {
                let c = b.edges[e.index()]
                    .curve
                    .as_ref()
                    .ok_or_else(|| KernelError::Internal("cap edge without curve".into()))?;
                uses.push((e, low, pcurve::on_plane(&plane, c)));
            }
            b.add_loop(face, uses);
        }
        Ok(())
    };
    cap(&mut b, bot_plane, low_name, true)?;
    cap(&mut b, top_plane, high_name, false)?;
    b.topo.add_solid(vec![shell]);
    b.assign_derived_names();

    let mut h = History::default();
    for n in &b.names.faces {
        let from = n.source.clone().or_else(|| Some(p.id.clone()));
        h.generated(from, EntityName::Face(n.clone()));
    }
    for (i, n) in b.names.edges.iter().enumerate() {
        h.generated(
            edge_source.get(i).cloned().flatten(),
            EntityName::Edge(n.clone()),
        );
    }
    for n in &b.names.vertices {
        h.generated(None, EntityName::Vertex(n.clone()));
    }
    Ok((b, h))
}

/// A side face's surface, sense and, for the ruled kinds, the map `u = u_scale t + u_offset`
/// from the segment parameter to the surface's `u`.
struct Side {
    surface: Surface,
    reversed: bool,
    u_scale: f64,
    u_offset: f64,
}

fn side_face(c: &Curve, r: Interval, d: DVec3, upright: bool) -> Result<Side> {
    match c {
        Curve::Line(l) => {
            let y = (d - l.dir * d.dot(l.dir))
                .try_normalize()
                .ok_or_else(|| KernelError::Internal("side plane along the sweep".into()))?;
            let frame = Frame {
                origin: l.origin,
                x: l.dir,
                y,
                z: l.dir.cross(y),
            };
            Ok(Side {
                surface: Surface::Plane(Plane { frame }),
                reversed: false,
                u_scale: 1.0,
                u_offset: 0.0,
            })
        }
        Curve::Circle(k) if upright => {
            // Axis along the sweep, x at the arc's parameter origin; the arc runs with u when it
            // turns counter-clockwise about the sweep, against it otherwise.
            let x = k.frame.x;
            let frame = Frame {
                origin: k.frame.origin,
                x,
                y: d.cross(x),
                z: d,
            };
            let s = if k.frame.z.dot(d) > 0.0 { 1.0 } else { -1.0 };
            let lo = (s * r.lo).min(s * r.hi);
            let off = -(lo / TAU).floor() * TAU;
            Ok(Side {
                surface: Surface::Cylinder(Cylinder {
                    frame,
                    radius: k.radius,
                }),
                reversed: s < 0.0,
                u_scale: s,
                u_offset: off,
            })
        }
        _ => Ok(Side {
            surface: Surface::Extrusion(Extrusion {
                curve: Box::new(c.clone()),
                dir: d,
            }),
            reversed: false,
            u_scale: 1.0,
            u_offset: 0.0,
        }),
    }
}
