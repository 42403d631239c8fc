//! Point references: how constraints name points.
//!
//! A point is named by a point entity's id (`"p1"`) or by `"<entity>.<role>"`:
//! `start`/`end` of lines, arcs, elliptic arcs and B-splines, `center` of circles, arcs,
//! ellipses and elliptic arcs, and `p<k>` for a B-spline's `k`-th interpolation point.

/// A parsed point reference: entity id and role (`None` for a point entity).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PointRef<'a> {
    pub entity: &'a str,
    pub role: Option<&'a str>,
}

/// Splits `"l1.start"` into entity and role; `"p1"` has no role. Ids may not contain dots.
pub fn parse(s: &str) -> PointRef<'_> {
    match s.split_once('.') {
        Some((e, r)) => PointRef {
            entity: e,
            role: Some(r),
        },
        None => PointRef {
            entity: s,
            role: None,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_entity_and_role() {
        assert_eq!(
            parse("l1.start"),
            PointRef {
                entity: "l1",
                role: Some("start")
            }
        );
        assert_eq!(
            parse("p7"),
            PointRef {
                entity: "p7",
                role: None
            }
        );
        assert_eq!(
            parse("s1.p3"),
            PointRef {
                entity: "s1",
                role: Some("p3")
            }
        );
    }
}
