"""Mixed-mode bending (ASTM D6671): a DCB and an ENF loaded together through a lever.

Coordinates as in ``delam.packing``: x from the cracked end. The hinges are the DCB's load lines
(each arm's middle layer at x = d/4, the end section held in y and against twist): the lower one
is pinned to the base (held in x and z), the upper one pulled by the lever. The saddle, the upper
arm's top-layer particles at mid-span x_1 + L, is pushed down by the lever; the roller, the lower
arm's bottom-layer particles at x_1 + 2L, is held in z. The pre-crack runs from the hinge line to
a0; its faces touch and slide with friction as in the ENF (``delam.enf``).

The lever is rigid and weightless, as the standard's analysis takes it: a kinematic constraint,
not a body. Its load point, c beyond the saddle, moves down at the loading rate; the lever turns
freely about it, so that the hinge's rise delta_h and the saddle's descent delta_s are tied by
delta = (c/L) delta_h + ((c + L)/L) delta_s (the load point's travel) and the lever's rotation is
the one free coordinate. Each step (a controller before NewtonIntegrator) integrates that
coordinate from the generalised force of the specimen on the hinge and the saddle, with the
inertia of the particles it moves (times ``lever_mass``) and NewtonIntegrator's local damping,
and sets the two lines' velocities. In equilibrium the lever pulls the hinge with P c / L and
pushes the saddle with P (c + L) / L, the standard's loads. The linear statics hold the same
constraint exactly (``static_mechanism``).

The lever length c is set from the requested mode ratio G_II/G by the standard's formula
(``delam.lefm.lever_length``, with CBT's crack-length corrections at a0) unless given.

Defaults: AS4/PEEK, the material of the cohesive-zone MMB studies (Camanho, Davila and de Moura,
J. Composite Materials 37 (2003) 1415, after Reeder and Crews): E1 = 122.7 GPa, E2 = 10.1 GPa,
G12 = 5.5 GPa, G_IC = 969 J/m^2, G_IIC = 1719 J/m^2 and the B-K criterion with eta = 2.284, a
specimen 25.4 mm wide, 2h = 3.12 mm, on a half-span L = 51 mm with a0 = 34 mm from the hinge.
"""
import math
from dataclasses import dataclass, replace

from yade import O

from delam import dcb, els, engines, enf, lefm
from delam.calibration import check_positive

#: The lower hinge (pinned to the base: held in x and z) and the saddle and roller (held in z).
HINGE_PINNED = "xyzXZ"


@dataclass(frozen=True)
class MMBParams(enf.ENFParams):
    """MMB parameters (SI). *ratio*: the requested G_II / G [-], which sets the lever length c
    unless *lever* [m] gives it. *lever_mass*: the lever's inertia along its free rotation, in
    units of that of the particles it moves [-]. The specimen's length is the hinge line, the span
    2L and the overhang beyond the roller. Other fields as ``delam.enf.ENFParams``; defaults:
    AS4/PEEK (module docstring)."""
    ratio: float = 0.5
    lever: float = None
    lever_mass: float = 4.0
    half_span: float = 0.051
    overhang: float = 0.002
    length: float = 0.104
    width: float = 0.0254
    thickness: float = 3.12e-3
    a0: float = 0.034
    E1: float = 122.7e9
    E2: float = 10.1e9
    G12: float = 5.5e9
    density: float = 1600.0
    GIc: float = 969.0
    GIIc: float = 1719.0
    criterion: str = "BK"
    eta: float = 2.284
    A: float = 4.0
    B: float = 8.0
    kn: float = 1.2e12
    rate: float = 0.2
    damping: float = 0.2
    target: float = 8e-3


#: ``fast``: a two-row slice scaled to the width, local damping and the tip-energy correction (as
#: every test's ``fast``), the lever's load point moved by the loading controller toward 5% from
#: quasi-static (``delam.control``); ``accurate`` toward 2%.
PRESETS = {
    "paper": dict(rate=0.1 / 60, damping=0.0),
    "fast": dict(model_rows=2, rate=0.1, **dcb.FAST),
}
PRESETS["accurate"] = dict(PRESETS["fast"], **dcb.ACCURATE)


def params(preset="fast", **overrides):
    """MMBParams of a preset with *overrides*; the length follows half_span and overhang unless given."""
    if preset not in PRESETS:
        raise ValueError(f"preset must be one of {sorted(PRESETS)}, got {preset!r}")
    p = replace(MMBParams(), **dcb.merge(PRESETS[preset], overrides))
    if "length" not in overrides:
        p = replace(p, length=2 * p.half_span + p.overhang + p.thickness / (2 * p.layers))
    return p


class MMB(enf.ENF):
    """Mixed-mode bending: the lever pulls the upper arm's hinge up and pushes its mid-span down."""

    name = "MMB"
    displacement_name = "lever load-point displacement"
    loaded_arms = ("upper",)
    direction = 1.0

    def __init__(self, p, tip_share=None):
        check_positive("half_span", p.half_span)
        check_positive("overhang", p.overhang)
        check_positive("lever_mass", p.lever_mass)
        if p.lever is None:
            if not (isinstance(p.ratio, (int, float)) and 0 < p.ratio < 1):
                raise ValueError(f"ratio (G_II/G) must lie in (0, 1), got {p.ratio!r}")
        else:
            check_positive("lever", p.lever)
            if p.lever < p.half_span / 3:
                raise ValueError(f"lever ({p.lever}) must be at least half_span / 3 = {p.half_span / 3} (pure mode II)")
        if not 0 < p.a0 < p.half_span:
            raise ValueError(f"a0 ({p.a0}) must lie between the hinge and the saddle: (0, half_span = {p.half_span})")
        if p.length < 2 * p.half_span + p.overhang - 1e-12:
            raise ValueError(f"length ({p.length}) must hold the span and the overhang, "
                             f"2 half_span + overhang = {2 * p.half_span + p.overhang}")
        els.ELS.__init__(self, p, tip_share)

    _crack_origin = dcb.DCB._crack_origin  # the hinge line, as the DCB's load line

    def _groups(self):
        x1 = self._crack_origin()
        mid, x2 = self._column(x1 + self.p.half_span), self._column(x1 + 2 * self.p.half_span)
        w = self.d / 4
        return {**dcb.DCB._groups(self), "saddle": (mid - w, mid + w, "upper"), "roller": (x2 - w, x2 + w, "lower")}

    _hinge_line = dcb.DCB._hinge_line  # the hinges are the DCB's pins

    def _boundary_conditions(self):
        g, p = self.lam.groups, self.p
        self._hold_end(g["load_upper"], self.upper, 0.0)
        self._hold_end(g["load_lower"], self.lower, 0.0)
        for i in self.lower:
            O.bodies[i].state.blockedDOFs = HINGE_PINNED
        self.saddle = enf.ENF._hinge_line(self, g["saddle"], upper=True)
        self.roller = enf.ENF._hinge_line(self, g["roller"], upper=False)
        for i in self.saddle + self.roller:
            O.bodies[i].state.blockedDOFs = enf.ROLLER_HELD
        L = self.free_length
        if p.lever is not None:
            self.lever = p.lever
        else:
            self.lever = lefm.lever_length(p.ratio, p.a0, L, *lefm.root_rotation(p.E1, p.E2, p.G12, self.h))
        # delta = w_h delta_h + w_s delta_s; the free coordinate q moves (delta_h, delta_s) along (w_s, -w_h)
        self.w_h, self.w_s = self.lever / L, (self.lever + L) / L
        m_h = sum(O.bodies[i].state.mass for i in self.upper)
        m_s = sum(O.bodies[i].state.mass for i in self.saddle)
        self.lever_inertia = p.lever_mass * (m_h * self.w_s ** 2 + m_s * self.w_h ** 2)
        self.q_dot, self.rate = 0.0, p.rate
        self._set_lever_velocities()

    def _controllers(self):
        return [engines.runner(self.lever_step, 1, "delamLever")]

    def _set_lever_velocities(self):
        base = self.rate / (self.w_h ** 2 + self.w_s ** 2)
        up, down = base * self.w_h + self.q_dot * self.w_s, base * self.w_s - self.q_dot * self.w_h
        for ids, vz in ((self.upper, up), (self.saddle, -down)):
            for b in (O.bodies[i] for i in ids):
                if b is None:
                    continue  # under MPI: on another worker
                v = b.state.vel
                b.state.vel = (v[0], v[1], vz)

    def forces_z(self, ids):
        """The z forces [N] on the particles *ids* this step, synced (the controller runs before
        NewtonIntegrator has summed the threads' forces); under MPI ``delam.mpi`` replaces it by
        the same list gathered from the processes that hold them."""
        f = O.forces
        return [f.f(i, True)[2] for i in ids]

    def _lever_forces(self):
        """(T_h, T_s) [N, the model's width]: the lever's pull up on the hinge and push down on the
        saddle, the opposites of the specimen's forces on those particles."""
        fz = self.forces_z(self.loaded)
        return -sum(fz[:len(self.upper)]), sum(fz[len(self.upper):])

    def lever_step(self):
        """One step of the lever's free rotation (the controller): the generalised force of the
        specimen on it, NewtonIntegrator's local damping, the velocity update, the two lines' velocities."""
        t_h, t_s = self._lever_forces()
        q = self.w_h * t_s - self.w_s * t_h  # along (w_s, -w_h): the specimen's forces are -T
        if self.p.damping and self.q_dot:
            q *= 1 - self.p.damping * math.copysign(1.0, q * self.q_dot)
        self.q_dot += q / self.lever_inertia * O.dt
        self._set_lever_velocities()

    def _change_rate(self, factor):
        self.rate *= factor  # the load point's; the controller sets the velocities

    def checkpoint_state(self):
        """The lever's rotation rate [m/s along its free coordinate] and the load point's rate
        [m/s], for a checkpoint."""
        return dict(q_dot=self.q_dot, rate=self.rate)

    def restore_state(self, state):
        self.q_dot, self.rate = float(state["q_dot"]), float(state["rate"])

    @property
    def loaded(self):
        """Ids of the particles the lever moves: the upper hinge and the saddle."""
        return self.upper + self.saddle

    @property
    def load_lines(self):
        """The upper hinge's and the saddle's particle ids (``DCB.load_lines``)."""
        return self.upper, self.saddle

    def gap_of(self, z_upper, n_upper, z_saddle, n_saddle):
        """The lever's load-point travel [m] from the heights z [m] summed over the hinge's
        *n_upper* and the saddle's *n_saddle* particles: w_h z_h - w_s z_s of their means."""
        return self.w_h * (z_upper / n_upper) - self.w_s * (z_saddle / n_saddle)

    def load(self):
        """Load P [N] at the lever's load point, for the specimen's width: the generalised force of
        its travel, (w_h T_h + w_s T_s) / (w_h^2 + w_s^2) (P c/L on the hinge and P (c+L)/L on
        the saddle in equilibrium)."""
        return self._load_point_force(*self._lever_forces())

    def load_of(self, upper, saddle):
        """``load`` from the z forces [N] summed over the hinge and over the saddle (of the model's width)."""
        return self._load_point_force(-upper, saddle)

    def _load_point_force(self, t_h, t_s):
        """P [N, the specimen's width] from the lever's forces on the hinge and the saddle [N]."""
        return (self.w_h * t_h + self.w_s * t_s) / (self.w_h ** 2 + self.w_s ** 2) * self.scale

    def _static_bcs(self, held, u):
        """1 mm of the load point's travel, shared between hinge and saddle along (w_h, w_s)."""
        base = 1e-3 / (self.w_h ** 2 + self.w_s ** 2)
        u[[6 * i + 2 for i in self.upper]] = base * self.w_h
        u[[6 * i + 2 for i in self.saddle]] = -base * self.w_s

    def static_mechanism(self):
        """The lever's free rotation: the hinge's z DOFs move by w_s q, the saddle's by w_h q (down
        by -w_h q), the load point staying put."""
        dofs = [6 * i + 2 for i in self.upper] + [6 * i + 2 for i in self.saddle]
        return dofs, [self.w_s] * len(self.upper) + [self.w_h] * len(self.saddle)

    def static_load(self, f):
        """Load [N] at the lever's load point from the nodal forces *f* [N], for the specimen's width."""
        return self._load_point_force(sum(f[6 * i + 2] for i in self.upper), -sum(f[6 * i + 2] for i in self.saddle))

    def _theory(self, corrected):
        p = self.p
        return lefm.MMB(p.E1, p.E2, p.G12, self.h, p.width, self.free_length, self.lever, p.a0, self.criterion(),
                        corrected=corrected)


def main():
    """What ``scripts/mmb.py`` does: read a table line, run, summarise (and OUT.json, the record
    the envelope study reads, ``delam.envelope``)."""
    from delam import envelope, report, runner
    p, out = runner.params_from_table(MMBParams, params, out="mmb")
    t, _, summary = runner.run_test(p, MMB, prefix=out, resume=runner.resume_requested())
    print(report.summary_line(summary))
    cbt = t.theory["CBT"]
    print(f"MMB lever c = {t.lever * 1e3:.2f} mm; G_II/G: requested {p.ratio if p.lever is None else math.nan:.3f}, "
          f"CBT at a0 {cbt.mode_ratio(p.a0):.3f}, released by the broken primary bonds {t.released_ratio(True):.3f} "
          f"(all interface bonds {t.released_ratio():.3f})")
    envelope.write_record(t, summary, out)
    print(f"wrote {out}.csv, {out}-breaks.csv, {out}.png")
