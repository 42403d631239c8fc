#!/usr/bin/env python3
"""Solve recad sketch specs with python-solvespace (GPL; run out of process, tests only).

Reads a JSON list of cases from stdin, each {"name", "entities", "constraints"} in the
recad sketch spec shape (sketch/src/spec.rs), and writes a JSON list of
{"name", "result", "dof", "entities": {id: [values...]}} to stdout, where the values are:
point [x, y]; line [x1, y1, x2, y2]; circle [cx, cy, r]; arc [cx, cy, sx, sy, ex, ey].
Only the constraint types SolveSpace expresses are accepted; anything else is an error
(exit status 2), so the Rust test cannot silently compare less than it thinks.
"""
import json
import math
import sys

from python_solvespace import Constraint, Entity, ResultFlag, SolverSystem


def shared_arc_end(constraints, arc, line):
    for c in constraints:
        if c["type"] != "coincident":
            continue
        for x, y in ((c["a"], c["b"]), (c["b"], c["a"])):
            if x in (arc + ".start", arc + ".end") and y in (line + ".start", line + ".end"):
                return x.split(".")[1]
    raise ValueError(f"tangent {arc}/{line}: no shared end point")


def solve_case(case):
    s = SolverSystem()
    wp = s.create_2d_base()
    # The sketch plane's normal (identity quaternion) in the fixed group 1, like the work plane.
    nm = s.add_normal_3d(1.0, 0.0, 0.0, 0.0)
    s.set_group(2)
    fixes = {}
    for c in case["constraints"]:
        if c["type"] == "fix":
            fixes[c["point"]] = c["at"]

    def at(ref, xy):
        return fixes.get(ref, xy)

    points, ents, kinds, handles = {}, {}, {}, {}
    for e in case["entities"]:
        i, k = e["id"], e["kind"]
        kinds[i] = k
        if k == "point":
            x, y = at(i, e["at"])
            points[i] = s.add_point_2d(x, y, wp)
        elif k == "line":
            a = s.add_point_2d(*at(i + ".start", e["start"]), wp)
            b = s.add_point_2d(*at(i + ".end", e["end"]), wp)
            points[i + ".start"], points[i + ".end"] = a, b
            ents[i] = s.add_line_2d(a, b, wp)
            handles[i] = (a, b)
        elif k == "circle":
            c = s.add_point_2d(*at(i + ".center", e["center"]), wp)
            points[i + ".center"] = c
            d = s.add_distance(e["radius"], wp)
            ents[i] = s.add_circle(nm, c, d, wp)
            handles[i] = (c, d)
        elif k == "arc":
            cx, cy = at(i + ".center", e["center"])
            r, a0, a1 = e["radius"], e["start_angle"], e["end_angle"]
            c = s.add_point_2d(cx, cy, wp)
            p0 = s.add_point_2d(*at(i + ".start", [cx + r * math.cos(a0), cy + r * math.sin(a0)]), wp)
            p1 = s.add_point_2d(*at(i + ".end", [cx + r * math.cos(a1), cy + r * math.sin(a1)]), wp)
            points[i + ".center"], points[i + ".start"], points[i + ".end"] = c, p0, p1
            ents[i] = s.add_arc(nm, c, p0, p1, wp)
            handles[i] = (c, p0, p1)
        else:
            raise ValueError(f"entity kind {k} not expressible in SolveSpace")

    for c in case["constraints"]:
        if not c.get("driving", True):
            continue
        t = c["type"]
        if t == "coincident":
            s.coincident(points[c["a"]], points[c["b"]], wp)
        elif t == "point_on_curve":
            s.coincident(points[c["point"]], ents[c["curve"]], wp)
        elif t == "horizontal":
            s.horizontal(ents[c["line"]], wp)
        elif t == "vertical":
            s.vertical(ents[c["line"]], wp)
        elif t == "parallel":
            s.parallel(ents[c["a"]], ents[c["b"]], wp)
        elif t == "perpendicular":
            s.perpendicular(ents[c["a"]], ents[c["b"]], wp)
        elif t == "tangent":
            a, b = c["a"], c["b"]
            if kinds[a] == "line":
                a, b = b, a
            if kinds[a] != "arc" or kinds[b] != "line":
                raise ValueError("only arc-line tangency at a shared end is compared")
            # SolveSpace's ARC_LINE_TANGENT acts at the arc's start (other = 0) or end
            # (other = 1); python-solvespace's tangent() always passes 0, so find the shared end.
            end = shared_arc_end(case["constraints"], a, b)
            s.add_constraint(int(Constraint.ARC_LINE_TANGENT), wp, 0.0, Entity.NONE, Entity.NONE,
                             ents[a], ents[b], other=1 if end == "end" else 0)
        elif t == "equal":
            s.equal(ents[c["a"]], ents[c["b"]], wp)
        elif t == "symmetric":
            s.symmetric(points[c["a"]], points[c["b"]], ents[c["axis"]], wp)
        elif t == "midpoint":
            s.midpoint(points[c["point"]], ents[c["line"]], wp)
        elif t == "concentric":
            s.coincident(points[c["a"] + ".center"], points[c["b"] + ".center"], wp)
        elif t == "fix":
            s.dragged(points[c["point"]], wp)
        elif t == "distance":
            if c["b"] in kinds and kinds[c["b"]] == "line" and "." not in c["b"]:
                raise ValueError("point-line distance sign conventions differ; not compared")
            s.distance(points[c["a"]], points[c["b"]], c["value"], wp)
        elif t == "length":
            a, b = handles[c["entity"]]
            s.distance(a, b, c["value"], wp)
        elif t == "radius":
            s.diameter(ents[c["entity"]], 2.0 * c["value"])
        elif t == "diameter":
            s.diameter(ents[c["entity"]], c["value"])
        elif t == "angle":
            s.angle(ents[c["a"]], ents[c["b"]], math.degrees(c["value"]), wp)
        else:
            raise ValueError(f"constraint type {t} not expressible in SolveSpace")

    result = s.solve()
    out = {}

    def xy(p):
        return list(s.params(p.params))

    for e in case["entities"]:
        i, k = e["id"], e["kind"]
        if k == "point":
            out[i] = xy(points[i])
        elif k == "line":
            a, b = handles[i]
            out[i] = xy(a) + xy(b)
        elif k == "circle":
            c, d = handles[i]
            out[i] = xy(c) + list(s.params(d.params))
        elif k == "arc":
            c, p0, p1 = handles[i]
            out[i] = xy(c) + xy(p0) + xy(p1)
    name = {ResultFlag.OKAY: "okay", ResultFlag.INCONSISTENT: "inconsistent",
            ResultFlag.DIDNT_CONVERGE: "didnt_converge", ResultFlag.TOO_MANY_UNKNOWNS: "too_many_unknowns"}
    return {"name": case["name"], "result": name.get(result, str(result)), "dof": s.dof(), "entities": out}


def main():
    cases = json.load(sys.stdin)
    try:
        res = [solve_case(c) for c in cases]
    except (ValueError, KeyError) as e:
        print(f"solvespace_check: {e}", file=sys.stderr)
        sys.exit(2)
    json.dump(res, sys.stdout)


if __name__ == "__main__":
    main()
