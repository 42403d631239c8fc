#!/usr/bin/env python3
"""OpenCascade anchor for the kernel benchmark (benches/kernel.rs).

Reads on stdin a JSON list of parts, each described by the same planar profile recad uses
(3D line, arc, circle and B-spline segments in loops) and one operation (revolve or extrude),
builds the part with OpenCascade (OCP, imported once), and times BRepMesh_IncrementalMesh at
the given deflection and angle and GProp volume properties. Prints one JSON object on stdout.
"""
import json
import math
import sys
import time

from OCP.BRep import BRep_Tool
from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge, BRepBuilderAPI_MakeFace, BRepBuilderAPI_MakeWire
from OCP.BRepGProp import BRepGProp
from OCP.BRepMesh import BRepMesh_IncrementalMesh
from OCP.BRepPrimAPI import BRepPrimAPI_MakePrism, BRepPrimAPI_MakeRevol
from OCP.BRepTools import BRepTools
from OCP.GC import GC_MakeArcOfCircle, GC_MakeSegment
from OCP.GeomAPI import GeomAPI_Interpolate
from OCP.GProp import GProp_GProps
from OCP.gp import gp_Ax1, gp_Ax2, gp_Circ, gp_Dir, gp_Pnt, gp_Vec
from OCP.TColgp import TColgp_HArray1OfPnt
from OCP.TopAbs import TopAbs_FACE
from OCP.TopExp import TopExp_Explorer
from OCP.TopLoc import TopLoc_Location
from OCP.TopoDS import TopoDS


def pnt(p):
    return gp_Pnt(*p)


def edge(seg):
    k = seg["kind"]
    if k == "line":
        return BRepBuilderAPI_MakeEdge(GC_MakeSegment(pnt(seg["a"]), pnt(seg["b"])).Value()).Edge()
    if k == "arc":
        return BRepBuilderAPI_MakeEdge(GC_MakeArcOfCircle(pnt(seg["a"]), pnt(seg["m"]), pnt(seg["b"])).Value()).Edge()
    if k == "circle":
        circ = gp_Circ(gp_Ax2(pnt(seg["center"]), gp_Dir(*seg["normal"])), seg["radius"])
        return BRepBuilderAPI_MakeEdge(circ).Edge()
    if k == "bspline":
        pts = TColgp_HArray1OfPnt(1, len(seg["points"]))
        for i, p in enumerate(seg["points"]):
            pts.SetValue(i + 1, pnt(p))
        it = GeomAPI_Interpolate(pts, False, 1e-9)
        it.Perform()
        return BRepBuilderAPI_MakeEdge(it.Curve()).Edge()
    if k == "nurbs":
        from OCP.Geom import Geom_BSplineCurve
        from OCP.TColgp import TColgp_Array1OfPnt
        from OCP.TColStd import TColStd_Array1OfInteger, TColStd_Array1OfReal
        knots, mults = [], []
        for t in seg["knots"]:
            if knots and abs(t - knots[-1]) < 1e-15:
                mults[-1] += 1
            else:
                knots.append(t)
                mults.append(1)
        poles = TColgp_Array1OfPnt(1, len(seg["poles"]))
        for i, p in enumerate(seg["poles"]):
            poles.SetValue(i + 1, pnt(p))
        kn = TColStd_Array1OfReal(1, len(knots))
        mu = TColStd_Array1OfInteger(1, len(mults))
        for i, (t, m) in enumerate(zip(knots, mults)):
            kn.SetValue(i + 1, t)
            mu.SetValue(i + 1, m)
        if seg.get("weights"):
            w = TColStd_Array1OfReal(1, len(seg["weights"]))
            for i, x in enumerate(seg["weights"]):
                w.SetValue(i + 1, x)
            c = Geom_BSplineCurve(poles, w, kn, mu, seg["degree"])
        else:
            c = Geom_BSplineCurve(poles, kn, mu, seg["degree"])
        return BRepBuilderAPI_MakeEdge(c).Edge()
    raise ValueError(k)


def wire(loop):
    mk = BRepBuilderAPI_MakeWire()
    for s in loop:
        mk.Add(edge(s))
    return mk.Wire()


def build(part):
    outer = wire(part["outer"])
    mkf = BRepBuilderAPI_MakeFace(outer, True)
    for h in part["holes"]:
        w = wire(h)
        mkf.Add(w)
    face = mkf.Face()
    # Let OCC fix hole orientation.
    from OCP.ShapeFix import ShapeFix_Face
    fix = ShapeFix_Face(face)
    fix.FixOrientation()
    fix.Perform()
    face = fix.Face()
    op = part["op"]
    if op["kind"] == "revolve":
        ax = gp_Ax1(pnt(op["origin"]), gp_Dir(*op["dir"]))
        return BRepPrimAPI_MakeRevol(face, ax, op["angle"]).Shape()
    v = op["vector"]
    if op.get("symmetric"):
        from OCP.gp import gp_Trsf
        from OCP.BRepBuilderAPI import BRepBuilderAPI_Transform
        t = gp_Trsf()
        t.SetTranslation(gp_Vec(-v[0] / 2, -v[1] / 2, -v[2] / 2))
        face = TopoDS.Face_s(BRepBuilderAPI_Transform(face, t, True).Shape())
    return BRepPrimAPI_MakePrism(face, gp_Vec(*v)).Shape()


def triangles(shape):
    n = 0
    exp = TopExp_Explorer(shape, TopAbs_FACE)
    while exp.More():
        tri = BRep_Tool.Triangulation_s(TopoDS.Face_s(exp.Current()), TopLoc_Location())
        if tri is not None:
            n += tri.NbTriangles()
        exp.Next()
    return n


def main():
    req = json.load(sys.stdin)
    out = {}
    for part in req["parts"]:
        shape = build(part)
        reps = req["reps"]
        t0 = time.perf_counter()
        for _ in range(reps):
            BRepTools.Clean_s(shape)
            BRepMesh_IncrementalMesh(shape, req["chord_tol"], False, req["angle_tol"], False)
        tess = (time.perf_counter() - t0) / reps
        ntri = triangles(shape)
        t0 = time.perf_counter()
        for _ in range(reps):
            g = GProp_GProps()
            BRepGProp.VolumeProperties_s(shape, g)
            vol = g.Mass()
        props = (time.perf_counter() - t0) / reps
        out[part["name"]] = {"tess_s": tess, "triangles": ntri, "props_s": props, "volume": vol}
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
