# Makes studies/data/simjeb_252_design_space.stl for studies/simjeb_252.toml (AGPL-3.0-or-later,
# part of medialcad; the hole positions are measured on SimJEB design 252, MIT): the box of the
# six SimJEB designs of tests/data/simjeb minus the bores that the pin and the bolts occupy, so
# that the reconstruction's fill of them is clipped away and the kept cylindrical regions around
# them (the lug and boss rings) are identified automatically. Run with OpenCascade (OCP):
#
#     sh tests/reference/setup_occ.sh
#     tests/reference/.venv/bin/python studies/data/simjeb_252_design_space.py
#
# Holes (fe_models/simjeb_252.toml's selectors): the clevis pin bore, radius 9.556 mm, axis
# through (-21.0, -74.5, 44.72) along (-0.0295, 1, 0), through the whole box (no proposal vertex
# lies within 15.9 mm of that axis outside the lugs); the four vertical bolt holes, radius
# 5.2 mm, through the whole height (none within 15.5 mm above z = 13).
import math
import os

from OCP.BRepAlgoAPI import BRepAlgoAPI_Cut
from OCP.BRepMesh import BRepMesh_IncrementalMesh
from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox, BRepPrimAPI_MakeCylinder
from OCP.gp import gp_Ax2, gp_Dir, gp_Pnt
from OCP.StlAPI import StlAPI_Writer

LO, HI = (-40.0, -166.0, 0.0), (84.0, 20.0, 63.0)
PIN = ((-21.0, -74.5, 44.72), (-0.0295, 1.0, 0.0), 9.556)
BOLTS = [(0.0, 0.0), (52.05, 1.58), (38.08, -146.97), (0.0, -148.13)]
BOLT_RADIUS = 5.2


def cylinder(point, axis, radius, back, length):
    """A solid cylinder of `length` starting `back` before `point` along `axis`."""
    n = math.sqrt(sum(a * a for a in axis))
    d = [a / n for a in axis]
    start = gp_Pnt(*[p - back * a for p, a in zip(point, d)])
    return BRepPrimAPI_MakeCylinder(gp_Ax2(start, gp_Dir(*d)), radius, length).Shape()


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
out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "simjeb_252_design_space.stl")
assert writer.Write(shape, out)
print(out)
