"""End-loaded split (mode II, ISO 15114) and fixed-ratio mixed mode (FRMM) tests.

Both clamp the uncracked end (all particles with x >= length - clamp held) and load the load
line at the cracked end (a hinge as for the DCB: the arm's middle layer at x = d/4 moved along z,
free in x and in rotation about y, the end section held in y and against twist):
ELS pushes both arms down together, FRMM pulls the upper arm up and leaves the lower arm free.
The crack faces may touch and slide: the particles of the two interface layers over the
pre-crack (and ``contact_margin`` beyond it) get bounds, a collider finds their contacts, and a
broken bond or a new contact is a frictional crack-face contact (Coulomb friction of the
``ParallelBondPhys``). The load-point displacement is that of the
loaded particles, the load the force on them, scaled to the specimen's width.

Rates: the paper quotes 0.1 m/min for the ELS (``paper`` preset). The ``fast`` and ``accurate``
presets let the loading controller set the load line's speed toward 5% and 2% from quasi-static
(``delam.control``, as the DCB's), with local damping.
Before the first break a run follows the lattice's linear statics times the elastica's geometric
stiffening (``ELS.geometric_stiffening``); doc/results.md has the measured ratios.

The tip-energy correction (``tip_correction``, on in ``fast`` and ``accurate``) is the DCB's,
``delam.quasistatic.tip_energy_share``: Griffith's balance of the lattice's critical states by its
own compliance, at the mode ratio of its broken primary bonds.
"""
import math
from dataclasses import dataclass, replace

from yade import O
from yade.wrapper import Bo1_Sphere_Aabb, InsertionSortCollider

from delam import dcb, elastica, lefm, packing
from delam.calibration import check_non_negative

ELS_STRENGTH = 48e6  # Pa, the paper's interfacial strength: k = tau^2 / (2 G_IIC) (Eq. 9)


@dataclass(frozen=True)
class ELSParams(dcb.DCBParams):
    """ELS/FRMM parameters (SI). Defaults: the paper's ELS (section 5): free length 105 mm
    (plus a 20 mm clamp), width 24 mm, 2h = 3.05 mm, a0 = 60 mm, E1 = 130 GPa, E2 = 8 GPa,
    G = 6 GPa, G_IIC = 856 J/m^2 (G_IC taken equal), interface stiffness from the 48 MPa
    strength, seven-bond A = 1, B = 8."""
    length: float = 0.125
    clamp: float = 0.02
    width: float = 0.024
    thickness: float = 3.05e-3
    a0: float = 0.06
    E2: float = 8e9
    G12: float = 6e9
    GIc: float = 856.0
    GIIc: float = 856.0
    A: float = 1.0
    B: float = 8.0
    kn: float = ELS_STRENGTH ** 2 / (2 * 856.0)
    rate: float = 0.5
    damping: float = 0.3
    target: float = 20e-3
    contact_margin: float = 5e-3   # m, contact detection this far beyond the pre-crack front


PRESETS = {
    "paper": dict(rate=0.1 / 60, damping=0.0),
    "fast": dict(model_rows=2, rate=0.1, damping=0.3, target=17e-3, **dcb.FAST),
}
PRESETS["accurate"] = dict(PRESETS["fast"], **dcb.ACCURATE)
#: FRMM (section 6): ELS material, a0 = 45 mm, G_c = G_IC = G_IIC, bond strength 48 MPa, A = 1, B = 2.
FRMM_DEFAULTS = dict(a0=0.045, A=1.0, B=2.0, target=15e-3)


def params(test="ELS", preset="fast", **overrides):
    """ELSParams for ``ELS`` or ``FRMM`` with a preset and *overrides*."""
    if preset not in PRESETS:
        raise ValueError(f"preset must be one of {sorted(PRESETS)}, got {preset!r}")
    if test not in ("ELS", "FRMM"):
        raise ValueError(f"test must be 'ELS' or 'FRMM', got {test!r}")
    base = {**(FRMM_DEFAULTS if test == "FRMM" else {}), **PRESETS[preset]}
    return replace(ELSParams(), **dcb.merge(base, overrides))


class ELS(dcb.DCB):
    """End-loaded split: both arms pushed down at the cracked end, the other end clamped."""

    name = "ELS"
    displacement_name = "load-point displacement"
    loaded_arms = ("upper", "lower")
    direction = -1.0

    def __init__(self, p, tip_share=None):
        check_non_negative("contact_margin", p.contact_margin)
        super().__init__(p, tip_share)

    def tip_specimen(self):
        """The specimen itself: its clamp is at the far end, and cutting the ligament would move it
        toward the tip."""
        return self.p

    def _groups(self):
        p = self.p
        return {**super()._groups(), "clamp": (p.length - p.clamp, p.length, "both")}  # DCB's load line

    @property
    def loaded(self):
        """Ids of the loaded arms' pins."""
        return self.upper + (self.lower if "lower" in self.loaded_arms else [])

    @property
    def free_length(self):
        """Length [m] from the load line to the clamp's face."""
        return self.p.length - self.p.clamp - self.x_load

    def _boundary_conditions(self):
        for i in self.lam.groups["clamp"]:
            O.bodies[int(i)].state.blockedDOFs = "xyzXYZ"
        for arm, line in (("upper", self.upper), ("lower", self.lower)):
            if arm in self.loaded_arms:
                self._hold_end(self.lam.groups["load_" + arm], line, self.direction * self.p.rate)

    def _contact_detection(self):
        """Crack faces: only the two interface layers over the pre-crack and ``contact_margin``
        beyond it take part in contact detection, and pairs inside one arm are skipped (same
        groupMask, avoidSelfInteractionMask), so that the bond engine keeps every bond but the few
        across that zone. Faces that open later behind the front touch their former bond partners
        (the engine's crack-face contact): their slip stays well under a particle spacing."""
        layers, x_end = self.p.layers, self.x_load + self.p.a0 + self.p.contact_margin
        z_lo, z_hi = (layers - 1) * self.d, (layers + 1) * self.d
        for b in O.bodies:
            b.bounded = z_lo < b.state.pos[2] < z_hi and b.state.pos[0] < x_end
        return InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=0.1 * self.d,
                                     avoidSelfInteractionMask=packing.MASK_ALL)

    def _static_bcs(self, held, u):
        u[[6 * i + 2 for i in self.loaded]] = self.direction * 1e-3  # the clamp holds the rigid modes

    def static_load(self, f):
        """Load [N] along the loading direction from the nodal forces *f* [N], for the specimen's width."""
        return self.direction * sum(f[6 * i + 2] for i in self.loaded) * self.scale

    def gap_of(self, z_upper, n_upper, z_lower, n_lower):
        """The loaded particles' mean height along the loading direction [m] from the heights z [m]
        summed over the upper and the lower load line (the lower only if loaded)."""
        low = "lower" in self.loaded_arms
        return self.direction * (z_upper + (z_lower if low else 0.0)) / (n_upper + (n_lower if low else 0))

    def load_of(self, upper, lower):
        """Force on the loaded particles along the loading direction [N], for the specimen's width,
        from the z forces [N] summed over the upper and the lower load line (the lower only if loaded)."""
        return -self.direction * (upper + (lower if "lower" in self.loaded_arms else 0.0)) * self.scale

    def geometric_stiffening(self, deflection):
        """Load over linear beam theory's at the load-point *deflection* [m] by the elastica of
        the specimen's beam (``delam.elastica``): the loaded arms over the crack, the whole
        thickness beyond it, clamped at the clamp's face. LEFM (SBT, CBT) is linear."""
        p, h = self.p, self.h
        arm = p.E1 * p.width * h ** 3 / 12
        segments = [(p.a0, len(self.loaded_arms) * arm), (self.free_length - p.a0, 8 * arm)]
        return elastica.stiffening(segments, deflection)

    def _theory(self, corrected):
        p = self.p
        return lefm.ELS(p.E1, p.E2, p.G12, self.h, p.width, self.free_length, p.a0, p.GIIc, corrected=corrected)


class FRMM(ELS):
    """Fixed-ratio mixed mode: the upper arm pulled up at the cracked end, the lower arm free."""

    name = "FRMM"
    loaded_arms = ("upper",)
    direction = 1.0

    def _theory(self, corrected):
        p = self.p
        return lefm.FRMM(p.E1, p.E2, p.G12, self.h, p.width, self.free_length, p.a0, p.GIc, p.GIIc,
                         corrected=corrected, crit=self.criterion())



def main(test):
    """What ``scripts/els.py`` and ``scripts/frmm.py`` do: read a table line, run, summarise."""
    from delam import report, runner
    cls = ELS if test == "ELS" else FRMM
    p, out = runner.params_from_table(ELSParams, lambda preset="fast", **kw: params(test, preset, **kw),
                                      out=test.lower())
    t, _, summary = runner.run_test(p, cls, prefix=out, resume=runner.resume_requested())
    print(report.summary_line(summary))
    print(f"{test} large deflection: the elastica puts the load at the peak displacement "
          f"{100 * (t.geometric_stiffening(summary['peak_displacement'] * 1e-3) - 1):+.1f}% above linear beam theory")
    if test == "FRMM":
        mix = t.mode_mixity()
        print("FRMM mode mixity of the broken interface bonds: " +
              ("none broke" if math.isnan(mix) else f"G_I/G_II = {mix:.2f}") + " (LEFM 4/3)")
    print(f"wrote {out}.csv, {out}-breaks.csv, {out}.png")
