//! An SVG drawing of a solved sketch with its dimensions: profile curves solid, construction
//! dashed, external grey, and each dimension labelled `id = value` at the geometry it measures.
//! y points up in sketch space, so the drawing flips it.

use std::fmt::Write;

use crate::spec::{ConstraintKind, EntitySpec, Geometry, Sketch};

/// Margin around the drawing, as a fraction of its size.
const MARGIN: f64 = 0.08;

fn bounds(entities: &[EntitySpec]) -> (f64, f64, f64, f64) {
    let (mut x0, mut y0, mut x1, mut y1) = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    let mut add = |p: [f64; 2], r: f64| {
        x0 = x0.min(p[0] - r);
        y0 = y0.min(p[1] - r);
        x1 = x1.max(p[0] + r);
        y1 = y1.max(p[1] + r);
    };
    for e in entities {
        match &e.geometry {
            Geometry::Point { at } => add(*at, 0.0),
            Geometry::Line { start, end } => {
                add(*start, 0.0);
                add(*end, 0.0)
            }
            Geometry::Circle { center, radius } | Geometry::Arc { center, radius, .. } => {
                add(*center, *radius)
            }
            Geometry::Ellipse { center, major, .. }
            | Geometry::EllipticArc { center, major, .. } => add(*center, *major),
            Geometry::Bspline { points } => points.iter().for_each(|p| add(*p, 0.0)),
        }
    }
    if !x0.is_finite() {
        return (0.0, 0.0, 1.0, 1.0);
    }
    (x0, y0, x1.max(x0 + 1e-6), y1.max(y0 + 1e-6))
}

/// A representative point of an entity (for labels).
fn anchor(entities: &[EntitySpec], r: &str) -> Option<[f64; 2]> {
    let id = r.split('.').next()?;
    let e = entities.iter().find(|e| e.id == id)?;
    Some(match &e.geometry {
        Geometry::Point { at } => *at,
        Geometry::Line { start, end } => [(start[0] + end[0]) / 2.0, (start[1] + end[1]) / 2.0],
        Geometry::Circle { center, radius } => [center[0] + radius, center[1]],
        Geometry::Arc {
            center,
            radius,
            start_angle,
            end_angle,
        } => {
            let m = 0.5 * (start_angle + end_angle);
            [center[0] + radius * m.cos(), center[1] + radius * m.sin()]
        }
        Geometry::Ellipse { center, .. } | Geometry::EllipticArc { center, .. } => *center,
        Geometry::Bspline { points } => points[points.len() / 2],
    })
}

/// Draws `sketch`'s constraints over the solved `entities`.
pub fn to_svg(sketch: &Sketch, entities: &[EntitySpec]) -> String {
    let (x0, y0, x1, y1) = bounds(entities);
    let size = (x1 - x0).max(y1 - y0);
    let m = MARGIN * size;
    let (w, h) = (x1 - x0 + 2.0 * m, y1 - y0 + 2.0 * m);
    let stroke = size / 400.0;
    let font = size / 40.0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="{:.6} {:.6} {:.6} {:.6}" width="800" height="{:.0}">"#,
        x0 - m,
        -(y1 + m),
        w,
        h,
        800.0 * h / w
    );
    let _ = writeln!(
        s,
        r#"<g transform="scale(1,-1)" fill="none" stroke-width="{stroke:.6}">"#
    );
    for e in entities {
        let style = if e.external {
            r##"stroke="#999""##.to_string()
        } else if e.construction {
            format!(
                r##"stroke="#36c" stroke-dasharray="{:.6} {:.6}""##,
                4.0 * stroke,
                3.0 * stroke
            )
        } else {
            r##"stroke="#000""##.to_string()
        };
        let id = &e.id;
        match &e.geometry {
            Geometry::Point { at } => {
                let _ = writeln!(
                    s,
                    r##"<circle id="{id}" cx="{:.6}" cy="{:.6}" r="{:.6}" fill="#000"/>"##,
                    at[0],
                    at[1],
                    2.0 * stroke
                );
            }
            Geometry::Line { start, end } => {
                let _ = writeln!(
                    s,
                    r#"<line id="{id}" x1="{:.6}" y1="{:.6}" x2="{:.6}" y2="{:.6}" {style}/>"#,
                    start[0], start[1], end[0], end[1]
                );
            }
            Geometry::Circle { center, radius } => {
                let _ = writeln!(
                    s,
                    r#"<circle id="{id}" cx="{:.6}" cy="{:.6}" r="{:.6}" {style}/>"#,
                    center[0], center[1], radius
                );
            }
            Geometry::Ellipse {
                center,
                major,
                minor,
                rotation,
            } => {
                let _ = writeln!(
                    s,
                    r#"<ellipse id="{id}" cx="0" cy="0" rx="{major:.6}" ry="{minor:.6}" transform="translate({:.6},{:.6}) rotate({:.6})" {style}/>"#,
                    center[0],
                    center[1],
                    rotation.to_degrees()
                );
            }
            g => {
                // Arcs, elliptic arcs and splines as polylines.
                let pts = crate::profile::flatten(g);
                let p: Vec<String> = pts
                    .iter()
                    .map(|q| format!("{:.6},{:.6}", q.x, q.y))
                    .collect();
                let _ = writeln!(
                    s,
                    r#"<polyline id="{id}" points="{}" {style}/>"#,
                    p.join(" ")
                );
            }
        }
    }
    let _ = writeln!(s, "</g>");
    for c in &sketch.constraints {
        let Some(value) = c.kind.value() else {
            continue;
        };
        let target = match &c.kind {
            ConstraintKind::Distance { a, .. }
            | ConstraintKind::HorizontalDistance { a, .. }
            | ConstraintKind::VerticalDistance { a, .. }
            | ConstraintKind::Angle { a, .. } => a,
            ConstraintKind::Length { entity, .. }
            | ConstraintKind::Radius { entity, .. }
            | ConstraintKind::Diameter { entity, .. }
            | ConstraintKind::MajorRadius { entity, .. }
            | ConstraintKind::MinorRadius { entity, .. } => entity,
            _ => continue,
        };
        let Some(p) = anchor(entities, target) else {
            continue;
        };
        let shown = if matches!(c.kind, ConstraintKind::Angle { .. }) {
            format!("{:.3}°", value.to_degrees())
        } else {
            format!("{value:.3}")
        };
        let colour = if c.driving { "#c00" } else { "#080" };
        let _ = writeln!(
            s,
            r#"<text x="{:.6}" y="{:.6}" font-size="{font:.6}" fill="{colour}" font-family="sans-serif">{} = {}</text>"#,
            p[0], -p[1], c.id, shown
        );
    }
    s.push_str("</svg>\n");
    s
}
