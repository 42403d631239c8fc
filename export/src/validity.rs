//! The structural checks every writer runs before it writes a body, so an invalid solid is
//! refused instead of reaching a receiving CAD package as a broken file.
//!
//! These are the rules a reader relies on to rebuild a closed shell: every solid has a shell
//! with faces, every face has non-empty loops whose coedges chain end to start, every
//! non-degenerate edge has a 3D curve and is used exactly twice with opposite senses, vertices
//! lie on their edges' curve ends, and all coordinates are finite. When these hold,
//! `kernel::check` runs its full rule set (pcurve fit, loop orientation, self-intersection...)
//! and any error finding refuses the body too.

use kernel::geom::Curve;
use kernel::{Body, Tolerance};

use crate::error::{ExportError, Result};

/// Findings beyond this many are summarised, so an error message stays readable.
const MAX_FINDINGS: usize = 8;

/// Checks `body` and returns `InvalidSolid` naming `part` and what is wrong.
///
/// # Errors
/// `InvalidSolid` with the findings when any rule fails.
pub fn ensure_valid(part: &str, body: &Body, tol: &Tolerance) -> Result<()> {
    let mut findings = findings(body, tol);
    if findings.is_empty() {
        let report = kernel::check::check(body, tol);
        if report.is_valid() {
            return Ok(());
        }
        findings = report.errors().map(|f| f.to_string()).collect();
    }
    let n = findings.len();
    let mut text = findings
        .into_iter()
        .take(MAX_FINDINGS)
        .collect::<Vec<_>>()
        .join("; ");
    if n > MAX_FINDINGS {
        text.push_str(&format!("; and {} more", n - MAX_FINDINGS));
    }
    Err(ExportError::InvalidSolid {
        part: part.to_string(),
        findings: text,
    })
}

/// Every rule violation found in `body`, in a deterministic order.
pub fn findings(body: &Body, tol: &Tolerance) -> Vec<String> {
    let t = &body.topo;
    let mut out = Vec::new();
    if t.solids.is_empty() {
        out.push("no solid".to_string());
    }
    if body.edges.len() != t.edges.len()
        || body.vertices.len() != t.vertices
        || body.pcurves.len() != t.coedges.len()
        || body.surfaces.len() != t.faces.len()
    {
        out.push("geometry and topology arrays differ in length".to_string());
        return out;
    }
    for (si, s) in t.solids.iter().enumerate() {
        if s.shells.is_empty() {
            out.push(format!("solid {si} has no shell"));
        }
        for sh in &s.shells {
            if t.shell(*sh).faces.is_empty() {
                out.push(format!("solid {si} has an empty shell"));
            }
        }
    }
    for f in t.face_ids() {
        let face = t.face(f);
        if face.loops.is_empty() {
            out.push(format!(
                "face {} ({}) has no loop",
                f.index(),
                body.face_name(f)
            ));
        }
        for &l in &face.loops {
            let cs = &t.lp(l).coedges;
            if cs.is_empty() {
                out.push(format!("face {} has an empty loop", f.index()));
                continue;
            }
            for k in 0..cs.len() {
                let (a, b) = (cs[k], cs[(k + 1) % cs.len()]);
                if t.coedge_end(a) != t.coedge_start(b) {
                    out.push(format!(
                        "face {} ({}): loop {} is not closed",
                        f.index(),
                        body.face_name(f),
                        l.index()
                    ));
                    break;
                }
            }
        }
    }
    for e in t.edge_ids() {
        let et = t.edge(e);
        let eg = body.edge_geom(e);
        if et.degenerate {
            if et.start != et.end {
                out.push(format!("degenerate edge {} has two vertices", e.index()));
            }
            continue;
        }
        let Some(curve) = &eg.curve else {
            out.push(format!("edge {} has no curve", e.index()));
            continue;
        };
        if !(eg.range.is_finite() && eg.range.hi > eg.range.lo) {
            out.push(format!("edge {} has an empty or infinite range", e.index()));
            continue;
        }
        let uses = &et.coedges;
        if uses.len() != 2 {
            out.push(format!(
                "edge {} is used {} times (a closed shell uses every edge twice)",
                e.index(),
                uses.len()
            ));
        } else if t.coedge(uses[0]).reversed == t.coedge(uses[1]).reversed {
            out.push(format!(
                "edge {} is used twice in the same sense",
                e.index()
            ));
        }
        let slack = tol.linear + eg.tol + 10.0 * tol.linear;
        if let Some((p0, p1)) = curve_ends(curve, eg.range) {
            let (v0, v1) = (
                body.vertices[et.start.index()],
                body.vertices[et.end.index()],
            );
            if p0.distance(v0.point) > slack + v0.tol || p1.distance(v1.point) > slack + v1.tol {
                out.push(format!(
                    "edge {}: vertices are off the curve ends",
                    e.index()
                ));
            }
        }
    }
    for (i, v) in body.vertices.iter().enumerate() {
        if !v.point.is_finite() {
            out.push(format!("vertex {i} is not finite"));
        }
    }
    out
}

/// The curve's end points over `range` where they can be evaluated without NURBS evaluation
/// (clamped NURBS over their full domain end at their end control points).
fn curve_ends(
    c: &Curve,
    range: kernel::geom::Interval,
) -> Option<(kernel::math::DVec3, kernel::math::DVec3)> {
    match c {
        Curve::Nurbs(n) => {
            let d = n.domain();
            let clamped = n.knots.first() == n.knots.get(n.degree)
                && n.knots.last() == n.knots.get(n.knots.len() - 1 - n.degree);
            if clamped && d == range {
                Some((*n.ctrl.first()?, *n.ctrl.last()?))
            } else {
                None
            }
        }
        _ => Some((c.point(range.lo), c.point(range.hi))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use kernel::fixtures::catalogue;

    #[test]
    fn catalogue_solids_pass() {
        for f in catalogue().unwrap() {
            assert_eq!(
                findings(&f.body, &Tolerance::default()),
                Vec::<String>::new(),
                "{}",
                f.name
            );
        }
    }

    #[test]
    fn a_box_missing_a_face_fails() {
        let mut b = catalogue().unwrap().remove(0).body;
        // Drop the last face's loop: its four edges are now used once.
        let f = b.topo.faces.len() - 1;
        b.topo.faces[f].loops.clear();
        let found = findings(&b, &Tolerance::default());
        assert!(found.iter().any(|s| s.contains("has no loop")), "{found:?}");
        assert!(ensure_valid("b", &b, &Tolerance::default()).is_err());
    }
}
