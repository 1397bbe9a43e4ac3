"""End-notched flexure (mode II, ASTM D7905): three-point bending with the crack faces in contact.

Coordinates as in ``delam.packing``: x from the cracked end. The lower arm rests on two supports
(its bottom layer's particles at one x, every other row): a roller at x_1 (held in z) near the
cracked end and a pin at x_1 + 2L (held in x and z); the load line, the upper arm's top-layer
particles at mid-span x_1 + L, moves down at the loading rate. Supports and load line are held
in y and against twist, as the DCB's hinges. The pre-crack runs from the cracked end to
x_1 + a0, a0 measured from the roller as the standard does; its faces touch and slide with
Coulomb friction (``friction``), detected as for the ELS (``contact_margin`` beyond the front).
The load is the force on the load line, the displacement its deflection, scaled to the width.

Geometry: a0/L = 0.75. Crack growth from the pre-crack is stable under displacement control only
for a0/L above (1/3)^(1/3) = 0.693 (``delam.lefm.ENF``); the standard's own a0 = 30 mm on L = 50 mm
(0.6) grows unstably, which a displacement-controlled run would show as a jump, not a
propagation branch. Material: the paper's ELS ply and interface (section 5).
"""
import math
from dataclasses import dataclass, replace

import numpy as np
from yade import O
from yade.wrapper import ParallelBondRole

from delam import bondlaw, dcb, els, lefm, statics
from delam.calibration import check_positive

#: DOFs held at the supports (the roller; the pin also holds x) and the load line.
ROLLER_HELD = "yzXZ"
PIN_HELD = "xyzXZ"


@dataclass(frozen=True)
class ENFParams(els.ELSParams):
    """ENF parameters (SI): half-span L [m] and the overhang beyond each support [m]; the
    specimen's length is 2 (half_span + overhang). Other fields as ``delam.els.ELSParams``."""
    half_span: float = 0.05        # m, L
    overhang: float = 0.005        # m, beyond each support
    length: float = 0.11           # m, 2 (half_span + overhang)
    a0: float = 0.0375             # m, from the roller support (a0/L = 0.75)
    target: float = 4e-3           # m, load-point deflection
    rate: float = 0.1              # m/s


PRESETS = {
    "paper": dict(rate=0.1 / 60, damping=0.0),
    "fast": dict(model_rows=2, rate=0.1, damping=0.3, **dcb.FAST),
}
PRESETS["accurate"] = dict(PRESETS["fast"], **dcb.ACCURATE)


def params(preset="fast", **overrides):
    """ENFParams of a preset with *overrides*; the length follows half_span and overhang unless given."""
    if preset not in PRESETS:
        raise ValueError(f"preset must be one of {sorted(PRESETS)}, got {preset!r}")
    p = replace(ENFParams(), **dcb.merge(PRESETS[preset], overrides))
    if "length" not in overrides:
        p = replace(p, length=2 * (p.half_span + p.overhang))
    return p


class ENF(els.ELS):
    """End-notched flexure: the lower arm on two supports, the upper arm loaded at mid-span."""

    name = "ENF"
    displacement_name = "load-point deflection"
    loaded_arms = ("upper",)
    direction = -1.0

    def __init__(self, p, tip_share=None):
        check_positive("half_span", p.half_span)
        check_positive("overhang", p.overhang)
        if p.length < 2 * (p.half_span + p.overhang) - 1e-12:
            raise ValueError(f"length ({p.length}) must hold the span and both overhangs, "
                             f"2 (half_span + overhang) = {2 * (p.half_span + p.overhang)}")
        if not 0 < p.a0 < p.half_span:
            raise ValueError(f"a0 ({p.a0}) must lie between the roller and mid-span: (0, half_span = {p.half_span})")
        super().__init__(p, tip_share)

    def _column(self, x):
        """x [m] of the particle column of even rows nearest to *x*."""
        return self.d / 4 + round((x - self.d / 4) / self.d) * self.d

    def _crack_origin(self):
        return self._column(self.p.overhang)  # the roller support

    def _groups(self):
        x1 = self._crack_origin()
        mid, x2 = self._column(x1 + self.p.half_span), self._column(x1 + 2 * self.p.half_span)
        w = self.d / 4  # one x: the even rows' particle
        return {"load_upper": (mid - w, mid + w, "upper"), "load_lower": (x1 - w, x1 + w, "lower"),
                "pin": (x2 - w, x2 + w, "lower")}

    def _hinge_line(self, ids, upper):
        """The top layer's particles of the load line, or the bottom layer's of a support."""
        z = (2 * self.p.layers - 0.5) * self.d if upper else 0.5 * self.d
        return [int(i) for i in ids if abs(O.bodies[int(i)].state.pos[2] - z) < 0.25 * self.d]

    def _boundary_conditions(self):
        for i in self.lower:
            O.bodies[i].state.blockedDOFs = ROLLER_HELD
        self.pin = self._hinge_line(self.lam.groups["pin"], upper=False)
        for i in self.pin:
            O.bodies[i].state.blockedDOFs = PIN_HELD
        for i in self.upper:
            O.bodies[i].state.blockedDOFs = ROLLER_HELD
            O.bodies[i].state.vel = (0, 0, self.direction * self.p.rate)

    def static_contacts(self, broken=None):
        """Frictionless crack-face springs for the linear statics: each pre-crack particle of the
        lower interface layer against its mirror above (the pairs that touch), or, with *broken*
        (``statics.Bond`` of bonds just broken), those bonds' pairs when they are primary (mirror)
        pairs. Normal stiffness: the DEM's own crack-face contact stiffness of these particles
        (what Ip2 gave the bonds for after their break)."""
        lam, r = self.lam, self.d / 2
        if broken is None:
            lower = lam.ids[(self.p.layers - 1) * lam.nx * lam.ny:self.p.layers * lam.nx * lam.ny]
            pairs = [(int(i), int(i) + lam.nx * lam.ny) for i in lower
                     if O.bodies[int(i)].state.pos[0] < self.x_load + self.p.a0]
        else:
            pairs = [(b.id1, b.id2) for b in broken if b.role.name.startswith("primary")]
        if not pairs:
            return []
        role = ParallelBondRole(name="contact", kn=1.0, ks=0.0, GIc=1.0, GIIc=1.0, breakable=False)  # never breaks
        role.kn = self._face_stiffness() / float(bondlaw.section(role, r, r)["area"][0])
        out = []
        for a, b in pairs:
            p1, p2 = np.array(O.bodies[a].state.pos), np.array(O.bodies[b].state.pos)
            n = (p2 - p1) / np.linalg.norm(p2 - p1)
            out.append(statics.Bond(a, b, role, n, 0.5 * (p1 + p2), r, r))
        return out

    def _face_stiffness(self):
        """Normal stiffness [N/m] of a crack-face contact between two of the specimen's particles, as
        the DEM has it for a broken bond (all particles are alike)."""
        if self.engine is not None and len(self.engine):
            return float(self.engine.contact[0][0])
        return float(next(i.phys.contactKn for i in O.interactions if i.phys.bonded))

    @property
    def free_length(self):
        """Half-span L [m], the span's half from a support to the load line."""
        return self._column(self.x_load + self.p.half_span) - self.x_load

    @property
    def crack_limit(self):
        """The ENF's references hold for a crack up to the load line: L [m]."""
        return self.free_length

    def geometric_stiffening(self, deflection):
        """Not computed for three-point bending at these deflections (a few % of the span): 1."""
        return 1.0

    def _theory(self, corrected):
        p = self.p
        return lefm.ENF(p.E1, p.E2, p.G12, self.h, p.width, self.free_length, p.a0, p.GIIc, corrected=corrected)


def main():
    """What ``scripts/enf.py`` does: read a table line, run, summarise."""
    from delam import report, runner
    p, out = runner.params_from_table(ENFParams, params, out="enf")
    t, _, summary = runner.run_test(p, ENF, prefix=out, resume=runner.resume_requested())
    print(report.summary_line(summary))
    mix = t.mode_mixity()  # G_I / G_II
    print("ENF: G_II/(G_I + G_II) of the broken interface bonds "
          + ("n/a (none broke)" if math.isnan(mix) else f"{1 / (1 + mix):.3f}"))
    print(f"wrote {out}.csv, {out}-breaks.csv, {out}.png")
