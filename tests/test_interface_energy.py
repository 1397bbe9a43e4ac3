"""Energy conservation of the interface: separating a patch dissipates G_c per unit area.

The lower arm is held, the upper arm moved rigidly (rotations held), so every interface bond of
the patch sees the same pure-mode kinematics: opening along z (mode I) or sliding along the
fibres x (mode II). The external work, integrated from the reaction forces, must equal the
fracture energy times the patch area once every interface bond has broken.
"""
import math

import pytest
from yade import O
from yade.minieigenHP import Vector3

from delam import packing
from delam.packing import Interface, Ply

D = 0.54e-3
GIC, GIIC = 643.0, 856.0
CASES = [("one-bond", 1, 2, "energy")] + \
        [("seven-bond", a, b, s) for a, b in [(1, 2), (1, 8), (4, 8), (1, 16)] for s in ("energy", "paper")]


def separate(model, a, b, split, mode):
    # Long along y and x so that most particles have all six softening neighbours; the edge
    # cells keep their share by the 6/m rule.
    lam = packing.generate(length=14 * D, width=12 * D, arm_thickness=D, layers=1, ply=Ply(),
                           interface=Interface(model=model, kn=1.2e12, GIc=GIC, GIIc=GIIC, A=a, B=b, split=split))
    upper = [int(i) for i in lam.groups["upper"]]
    for body in O.bodies:
        body.state.blockedDOFs = "xyzXYZ"
    u_max = 3 * math.sqrt(2 * max(GIC, GIIC) / 1.2e12)  # beyond the strongest bond's failure
    steps = 6000
    O.dt = 1e-9
    v = (Vector3(0, 0, 1) if mode == "I" else Vector3(1, 0, 0)) * (u_max / steps / O.dt)
    for i in upper:
        O.bodies[i].state.vel = v
    work, last = 0.0, 0.0
    for _ in range(steps):
        O.step()
        force = -sum((O.forces.f(i) for i in upper), Vector3(0, 0, 0)).dot(v) * O.dt
        work += 0.5 * (force + last)  # trapezoid over the step
        last = force
    interface_left = sum(1 for i in O.interactions if i.phys.bonded and i.phys.role.name.startswith(("primary", "soft")))
    area = (14 * D / lam.nx) * (12 * D / lam.ny) * lam.bond_counts["primary"]
    return work / area, interface_left


@pytest.mark.parametrize("model,a,b,split", CASES, ids=lambda v: str(v))
@pytest.mark.parametrize("mode", ["I", "II"])
def test_separation_dissipates_the_fracture_energy(model, a, b, split, mode):
    g, left = separate(model, a, b, split, mode)
    target = GIC if mode == "I" else GIIC
    assert left == 0
    if split == "paper" and model == "seven-bond" and (a, b) == (1, 2):
        # the published split: the inclined bonds release a mixed-mode energy, not G_i
        assert abs(g / target - 1) > 0.05
    elif split == "energy":
        assert g == pytest.approx(target, rel=0.05)
