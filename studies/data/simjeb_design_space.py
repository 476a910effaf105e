# Makes studies/data/simjeb_design_space.stl, the design space of the SimJEB studies
# (studies/simjeb_*.toml; AGPL-3.0-or-later, part of medialcad; the hole positions are measured
# on SimJEB design 252, MIT, and are those of every design of tests/data/simjeb): the box of the
# six SimJEB designs minus the bores that the pin and the bolts occupy, so that the
# reconstruction's fill of them is clipped away and the kept cylindrical regions around them (the
# lug and boss rings) are identified automatically. Run with OpenCascade (OCP), naming the
# designs (OBJ) to check against the holes:
#
#     sh tests/reference/setup_occ.sh
#     tests/reference/.venv/bin/python studies/data/simjeb_design_space.py tests/data/simjeb/*.obj
#
# Holes (fe_models/simjeb_ge.toml's selectors): the clevis pin bore, radius 9.556 mm, axis
# through (-21.0, -74.5, 44.72) along (-0.0295, 1, 0), through the whole box; the four vertical
# bolt holes, radius 5.2 mm, through the whole height. For each design given, the script prints
# how near its vertices come to each axis inside and outside the lugs or bosses and stops when a
# through-hole would cut the design anywhere but at its own bore. Designs 252, 30, 40, 440 and
# 631 pass (no vertex nearer than 9.38 mm to the pin axis in the lugs and 14.0 mm outside them,
# nor than 5.14 mm to a bolt axis below z = 13 and 11.0 mm above it); design 69 does not (its
# lugs reach 9.43 mm of the pin axis outside the y ranges below).
import math
import os
import sys

from OCP.BRepAlgoAPI import BRepAlgoAPI_Cut
from OCP.BRepMesh import BRepMesh_IncrementalMesh
from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox, BRepPrimAPI_MakeCylinder
from OCP.gp import gp_Ax2, gp_Dir, gp_Pnt
from OCP.StlAPI import StlAPI_Writer

LO, HI = (-40.0, -166.0, 0.0), (84.0, 20.0, 63.0)
PIN = ((-21.0, -74.5, 44.72), (-0.0295, 1.0, 0.0), 9.556)
# The lugs' extent along y (fe_models/simjeb_ge.toml), with 0.5 mm to spare.
LUGS = [(-93.5, -84.3), (-65.1, -53.8)]
BOLTS = [(0.0, 0.0), (52.05, 1.58), (38.08, -146.97), (0.0, -148.13)]
BOLT_RADIUS = 5.2
# Height of the bosses, above which nothing of a design may come near a bolt hole.
BOSS_TOP = 13.0
# A design's vertices must stay this far outside a hole away from its bore.
CLEARANCE = 2.0


def cylinder(point, axis, radius, back, length):
    """A solid cylinder of `length` starting `back` before `point` along `axis`."""
    n = math.sqrt(sum(a * a for a in axis))
    d = [a / n for a in axis]
    start = gp_Pnt(*[p - back * a for p, a in zip(point, d)])
    return BRepPrimAPI_MakeCylinder(gp_Ax2(start, gp_Dir(*d)), radius, length).Shape()


def vertices(path):
    """The vertex positions of an OBJ file."""
    with open(path) as f:
        return [tuple(float(x) for x in line.split()[1:4]) for line in f if line.startswith("v ")]


def check(path):
    """Prints how near the design comes to each hole's axis; exits when a hole would cut it
    outside its own bore (the pin bore outside the lugs, a bolt hole above the bosses)."""
    (px, py, pz), axis, _ = PIN
    n = math.sqrt(sum(a * a for a in axis))
    ax = [a / n for a in axis]
    near = {"pin in lugs": math.inf, "pin outside lugs": math.inf}
    near.update({f"bolt {i + 1} {where}": math.inf for i in range(len(BOLTS)) for where in ("boss", "above")})
    for x, y, z in vertices(path):
        r = (x - px, y - py, z - pz)
        t = sum(a * b for a, b in zip(r, ax))
        d = math.sqrt(max(sum(a * a for a in r) - t * t, 0.0))
        key = "pin in lugs" if any(lo < y < hi for lo, hi in LUGS) else "pin outside lugs"
        near[key] = min(near[key], d)
        for i, (bx, by) in enumerate(BOLTS):
            key = f"bolt {i + 1} {'boss' if z <= BOSS_TOP else 'above'}"
            near[key] = min(near[key], math.hypot(x - bx, y - by))
    print(path, ", ".join(f"{k} {v:.2f}" for k, v in near.items()))
    cut = [k for k, v in near.items() if k.endswith(("outside lugs", "above")) and v < (PIN[2] if k.startswith("pin") else BOLT_RADIUS) + CLEARANCE]
    if cut:
        sys.exit(f"{path}: the through-holes would cut the design at {', '.join(cut)}")


for design in sys.argv[1:]:
    check(design)
shape = BRepPrimAPI_MakeBox(gp_Pnt(*LO), gp_Pnt(*HI)).Shape()
# Each hole is long enough to leave the box at both ends.
tools = [cylinder(PIN[0], PIN[1], PIN[2], 150.0, 300.0)]
tools += [cylinder((x, y, LO[2]), (0.0, 0.0, 1.0), BOLT_RADIUS, 10.0, HI[2] - LO[2] + 20.0) for x, y in BOLTS]
for tool in tools:
    cut = BRepAlgoAPI_Cut(shape, tool)
    assert cut.IsDone()
    shape = cut.Shape()
BRepMesh_IncrementalMesh(shape, 0.005, False, 0.05, False)
writer = StlAPI_Writer()
writer.ASCIIMode = False
out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "simjeb_design_space.stl")
assert writer.Write(shape, out)
print(out)
