//! Loop orientation agrees with the face sense. The signed area `∮ u dv` of a loop in
//! `(u, v)` is positive when it runs counter-clockwise. On a non-reversed face the outer
//! (first) loop must be counter-clockwise and every hole clockwise; on a reversed face the
//! reverse. Holes must also be smaller than the outer loop. A face whose `reversed` flag was
//! flipped without reversing its loops, or whose loops were reversed alone, is caught here
//! (its normal no longer agrees with the side its loops keep the face on).

use super::{Ctx, Entity, Finding, FindingKind, Severity};
use crate::props::quadrature::GaussRule;
use crate::props::{loop_uv_area, Quad};

/// Points of the Gauss rule for the loop areas: exact on line pcurves, ~1e-15 on pi/4 arcs.
pub const AREA_ORDER: usize = 10;

/// A loop running the wrong way.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum LoopOrientationFinding {
    /// The loop's signed `(u, v)` area has the wrong sign for its role and its face's sense.
    WrongSense { signed_area: f64, outer: bool },
    /// A hole encloses at least as much `(u, v)` area as the outer loop.
    HoleLargerThanOuter { hole_area: f64, outer_area: f64 },
}

pub fn check(ctx: &Ctx, out: &mut Vec<Finding>) {
    let b = ctx.body;
    let rule = GaussRule::new(AREA_ORDER);
    let q = Quad {
        rule: &rule,
        refine: 1,
    };
    for f in b.topo.face_ids() {
        let face = b.topo.face(f);
        let sense = if face.reversed { -1.0 } else { 1.0 };
        let mut outer_area = None;
        for (k, &l) in face.loops.iter().enumerate() {
            let a = loop_uv_area(b, l, &q);
            let outer = k == 0;
            let want = if outer { sense } else { -sense };
            if !(a * want > 0.0) {
                out.push(ctx.finding(
                    FindingKind::LoopOrientation(LoopOrientationFinding::WrongSense {
                        signed_area: a,
                        outer,
                    }),
                    Severity::Error,
                    Entity::Loop(l),
                    format!(
                        "{} loop has signed (u, v) area {a:e} on a {} face (expected {})",
                        if outer { "outer" } else { "inner" },
                        if face.reversed {
                            "reversed"
                        } else {
                            "non-reversed"
                        },
                        if want > 0.0 { "positive" } else { "negative" }
                    ),
                ));
            }
            match outer_area {
                None => outer_area = Some(a.abs()),
                Some(oa) if a.abs() >= oa => out.push(ctx.finding(
                    FindingKind::LoopOrientation(LoopOrientationFinding::HoleLargerThanOuter {
                        hole_area: a.abs(),
                        outer_area: oa,
                    }),
                    Severity::Error,
                    Entity::Loop(l),
                    format!(
                        "hole area {:e} is not smaller than the outer loop's {oa:e}",
                        a.abs()
                    ),
                )),
                Some(_) => {}
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_bodies::{cube, cylinder, run};
    use super::*;
    use crate::topo::LoopId;

    #[test]
    fn primitive_loops_are_counter_clockwise() {
        assert!(run(&cube(), check).is_empty());
        assert!(run(&cylinder(), check).is_empty());
    }

    #[test]
    fn flipped_sense_is_found_with_the_area() {
        let mut b = cylinder();
        b.topo.faces[0].reversed = true; // the side: [0, 2 pi] x [0, 5]
        let f = run(&b, check);
        assert_eq!(f.len(), 1);
        assert_eq!(f[0].entity, Entity::Loop(LoopId::new(0)));
        let FindingKind::LoopOrientation(LoopOrientationFinding::WrongSense {
            signed_area,
            outer: true,
        }) = f[0].kind
        else {
            panic!()
        };
        assert!((signed_area - std::f64::consts::TAU * 5.0).abs() < 1e-12);
    }
}
