//! Geometry entities: points, directions, placements, curves and surfaces, written exactly.
//!
//! The kernel parametrises every kind as STEP and OpenCascade do (see `kernel::geom`), so each
//! maps to one entity with the same parameters: a frame is an `AXIS2_PLACEMENT_3D` (origin,
//! `z`, `x`), a cone's half angle is the STEP semi-angle (radians: the file declares radians),
//! a NURBS becomes `B_SPLINE_*_WITH_KNOTS` (or the rational complex instance) with its knot
//! vector split into distinct knots and multiplicities.

use kernel::geom::{Curve, NurbsCurve, NurbsSurface, Surface};
use kernel::math::DVec3;
use kernel::math::Frame;

use super::writer::{boolean, refs, Ref, Writer};

pub fn point(w: &mut Writer, p: DVec3) -> Ref {
    let c = w.reals(&[p.x, p.y, p.z], "point");
    w.add_shared(format!("CARTESIAN_POINT('',{c})"))
}

pub fn direction(w: &mut Writer, d: DVec3) -> Ref {
    let c = w.reals(&[d.x, d.y, d.z], "direction");
    w.add_shared(format!("DIRECTION('',{c})"))
}

pub fn axis2(w: &mut Writer, f: &Frame) -> Ref {
    let o = point(w, f.origin);
    let z = direction(w, f.z);
    let x = direction(w, f.x);
    w.add(format!("AXIS2_PLACEMENT_3D('',{o},{z},{x})"))
}

/// Distinct knots and their multiplicities, as STEP lists them.
pub fn knots_and_mults(knots: &[f64]) -> (Vec<f64>, Vec<usize>) {
    let mut ks: Vec<f64> = Vec::new();
    let mut ms: Vec<usize> = Vec::new();
    for &k in knots {
        if ks.last() == Some(&k) {
            if let Some(m) = ms.last_mut() {
                *m += 1;
            }
        } else {
            ks.push(k);
            ms.push(1);
        }
    }
    (ks, ms)
}

fn ints(xs: &[usize]) -> String {
    let parts: Vec<String> = xs.iter().map(|x| x.to_string()).collect();
    format!("({})", parts.join(","))
}

/// Writes a 3D curve and returns its reference.
pub fn curve(w: &mut Writer, c: &Curve) -> Ref {
    match c {
        Curve::Line(l) => {
            let p = point(w, l.origin);
            let d = direction(w, l.dir);
            let v = w.add(format!("VECTOR('',{d},1.)"));
            w.add(format!("LINE('',{p},{v})"))
        }
        Curve::Circle(ci) => {
            let a = axis2(w, &ci.frame);
            let r = w.real(ci.radius, "circle radius");
            w.add(format!("CIRCLE('',{a},{r})"))
        }
        Curve::Ellipse(e) => {
            let a = axis2(w, &e.frame);
            let r1 = w.real(e.major, "ellipse semi-axis");
            let r2 = w.real(e.minor, "ellipse semi-axis");
            w.add(format!("ELLIPSE('',{a},{r1},{r2})"))
        }
        Curve::Nurbs(n) => bspline_curve(w, n),
    }
}

fn bspline_curve(w: &mut Writer, n: &NurbsCurve) -> Ref {
    let pts: Vec<Ref> = n.ctrl.iter().map(|&p| point(w, p)).collect();
    let (ks, ms) = knots_and_mults(&n.knots);
    let knots = w.reals(&ks, "knot");
    let pts = refs(&pts);
    let deg = n.degree;
    match &n.weights {
        None => w.add(format!(
            "B_SPLINE_CURVE_WITH_KNOTS('',{deg},{pts},.UNSPECIFIED.,.F.,.F.,{},{knots},.UNSPECIFIED.)",
            ints(&ms)
        )),
        Some(wt) => {
            let wt = w.reals(wt, "weight");
            w.add(format!(
                "(BOUNDED_CURVE()B_SPLINE_CURVE({deg},{pts},.UNSPECIFIED.,.F.,.F.)\
                 B_SPLINE_CURVE_WITH_KNOTS({},{knots},.UNSPECIFIED.)CURVE()\
                 GEOMETRIC_REPRESENTATION_ITEM()RATIONAL_B_SPLINE_CURVE({wt})REPRESENTATION_ITEM(''))",
                ints(&ms)
            ))
        }
    }
}

/// Writes a surface and returns its reference.
pub fn surface(w: &mut Writer, s: &Surface) -> Ref {
    match s {
        Surface::Plane(p) => {
            let a = axis2(w, &p.frame);
            w.add(format!("PLANE('',{a})"))
        }
        Surface::Cylinder(c) => {
            let a = axis2(w, &c.frame);
            let r = w.real(c.radius, "cylinder radius");
            w.add(format!("CYLINDRICAL_SURFACE('',{a},{r})"))
        }
        Surface::Cone(c) => {
            let a = axis2(w, &c.frame);
            let r = w.real(c.radius, "cone radius");
            let h = w.real(c.half_angle, "cone half angle");
            w.add(format!("CONICAL_SURFACE('',{a},{r},{h})"))
        }
        Surface::Sphere(sp) => {
            let a = axis2(w, &sp.frame);
            let r = w.real(sp.radius, "sphere radius");
            w.add(format!("SPHERICAL_SURFACE('',{a},{r})"))
        }
        Surface::Torus(t) => {
            let a = axis2(w, &t.frame);
            let big = w.real(t.major, "torus major radius");
            let r = w.real(t.minor, "torus minor radius");
            w.add(format!("TOROIDAL_SURFACE('',{a},{big},{r})"))
        }
        Surface::Revolution(rv) => {
            let c = curve(w, &rv.curve);
            let o = point(w, rv.frame.origin);
            let z = direction(w, rv.frame.z);
            let ax = w.add(format!("AXIS1_PLACEMENT('',{o},{z})"));
            w.add(format!("SURFACE_OF_REVOLUTION('',{c},{ax})"))
        }
        Surface::Extrusion(ex) => {
            let c = curve(w, &ex.curve);
            let d = direction(w, ex.dir);
            let v = w.add(format!("VECTOR('',{d},1.)"));
            w.add(format!("SURFACE_OF_LINEAR_EXTRUSION('',{c},{v})"))
        }
        Surface::Nurbs(n) => bspline_surface(w, n),
    }
}

fn bspline_surface(w: &mut Writer, n: &NurbsSurface) -> Ref {
    let mut rows = Vec::with_capacity(n.nu);
    for i in 0..n.nu {
        let row: Vec<Ref> = (0..n.nv).map(|j| point(w, n.ctrl[i * n.nv + j])).collect();
        rows.push(refs(&row));
    }
    let pts = format!("({})", rows.join(","));
    let (ku, mu) = knots_and_mults(&n.knots_u);
    let (kv, mv) = knots_and_mults(&n.knots_v);
    let ku = w.reals(&ku, "knot");
    let kv = w.reals(&kv, "knot");
    let (du, dv) = (n.degree_u, n.degree_v);
    let (mu, mv) = (ints(&mu), ints(&mv));
    match &n.weights {
        None => w.add(format!(
            "B_SPLINE_SURFACE_WITH_KNOTS('',{du},{dv},{pts},.UNSPECIFIED.,.F.,.F.,.F.,{mu},{mv},{ku},{kv},.UNSPECIFIED.)"
        )),
        Some(wt) => {
            let mut wrows = Vec::with_capacity(n.nu);
            for i in 0..n.nu {
                wrows.push(w.reals(&wt[i * n.nv..(i + 1) * n.nv], "weight"));
            }
            let f = boolean(false);
            w.add(format!(
                "(BOUNDED_SURFACE()B_SPLINE_SURFACE({du},{dv},{pts},.UNSPECIFIED.,{f},{f},{f})\
                 B_SPLINE_SURFACE_WITH_KNOTS({mu},{mv},{ku},{kv},.UNSPECIFIED.)\
                 GEOMETRIC_REPRESENTATION_ITEM()RATIONAL_B_SPLINE_SURFACE(({}))REPRESENTATION_ITEM('')SURFACE())",
                wrows.join(",")
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knots_split_into_distinct_values_and_multiplicities() {
        let (k, m) = knots_and_mults(&[0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0]);
        assert_eq!(k, vec![0.0, 0.5, 1.0]);
        assert_eq!(m, vec![3, 1, 3]);
        assert_eq!(m.iter().sum::<usize>(), 7);
    }
}
