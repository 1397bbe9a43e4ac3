"""Double cantilever beam (mode I, ASTM D5528 / ISO 15024) with the parallel-bond interface.

Coordinates as in ``delam.packing``: x from the loaded end, the pre-crack from the load line
(the loaded particles' x, d/4) to a0. Boundary conditions: the load line of each arm (the
first particle of every even row in the arm's middle layer: one x, one z) moves apart along z
at the opening rate (half each), free in x and in rotation about y, so that the arm's end
section turns about it like the standard's hinge pin; the end section (those rows, all layers)
is held in y and against twist (``LOAD_LINE_HELD``, ``END_SECTION_HELD``); nothing else is held.
The load P is the force those particles transmit, the displacement the opening of the two
load points (total of both arms). A model narrower than the specimen (``model_width``) is a
slice of it: its forces are scaled by width / model_width.
"""
import math
from dataclasses import dataclass, replace

import numpy as np
from yade import O, utils

from delam import engines, lefm, packing, quasistatic
from delam.packing import Interface, Ply

@dataclass(frozen=True)
class DCBParams:
    """DCB parameters (SI units). Defaults are the paper's (section 4)."""
    length: float = 0.18           # m
    width: float = 0.010           # m, the specimen's (the paper halved the 20 mm specimen)
    model_width: float = None      # m, the simulated slice (None: the whole width, or model_rows)
    model_rows: int = None         # particle rows of the simulated slice, width model_rows x d (d the
                                   # particle diameter, h / layers): the slice fits any specimen (None: model_width)
    thickness: float = 3.24e-3     # m, 2h
    a0: float = 0.05               # m, from the load line
    layers: int = 3                # representative layers per arm
    E1: float = 130e9              # Pa
    E2: float = 6.5e9              # Pa
    G12: float = 2.7e9             # Pa
    density: float = 1550.0        # kg/m^3
    GIc: float = 643.0             # J/m^2
    GIIc: float = None             # J/m^2 (None: GIc)
    model: str = "seven-bond"
    A: float = 4.0
    B: float = 8.0
    kn: float = 1.2e12             # Pa/m, interface stiffness
    split: str = "energy"
    friction: float = 0.3          # Coulomb friction coefficient of touching crack faces [-]
    criterion: str = "linear"      # the interface's mixed-mode criterion: linear (Eq. 10), power, BK
    alpha: float = 1.0             # exponent of the power criterion [-]
    eta: float = 1.0               # exponent of the BK criterion [-]
    rate: float = 0.1              # m/s, opening rate of the two load points together (with control: at the start)
    control: bool = False          # the load line's speed set in the run by delam.control.LoadingController
                                   # (toward tolerance) instead of the fixed rate
    hold: bool = True              # with control: the load line held at the crack's start until the crack
                                   # arrests or catches up with its statics (delam.control); False: the
                                   # controller's aim throughout
    slow_from: float = None        # m, load-point displacement from which the rate is slow_rate (None: one rate)
    slow_rate: float = None        # m/s, the rate from slow_from on
    damping: float = 0.0           # NewtonIntegrator local damping [-]
    target: float = 12e-3          # m, final opening
    dt_safety: float = 0.6         # fraction of sqrt(m/k) (packing.stable_dt)
    density_scaling: float = 1.0   # particle masses and inertias x this (time step x its square root) [-]
    mass_scaling: float = 1.0      # selective mass scaling: the particles' inertia along the fibres (x) and
                                   # their moments of inertia x this, the step lengthened by what the lattice's
                                   # Gershgorin bound then allows; the loading mode's frequency hardly moves [-]
    interval: int = 500            # steps between samples
    track_energy: bool = False
    fast_bonds: bool = True        # bonds in ParallelBondEngine (False: one interaction each, the law functor)
    tip_correction: bool = False   # scale the interface energies by the lattice's tip energy share
                                   # (quasistatic.tip_energy_share; on in every test's fast and accurate)
    vtk: str = ""                  # VTK file prefix ("" = no VTK output)
    vtk_interval: int = 20000
    tolerance: float = 0.05        # the summary warns when the run's load strays further than this from
                                   # the statics of its crack state (runner.QuasiStaticCheck); with
                                   # control, the distance the controller aims at [-]


#: DOFs held by the DEM at an arm's loaded end (YADE's blockedDOFs letters), the standard's hinge:
#: the whole end section (the particles at x = d/4, every other row of each layer) is held in y and
#: in rotation about x and z (END_SECTION_HELD), because in a 2-row slice that is one row, off the
#: slice's centre, and free it lets the arms twist and slide sideways. Only the section's particles
#: in the arm's middle layer, the pin, are moved in z (LOAD_LINE_HELD): held at one z, the
#: particles of a whole section cannot turn together at large rotation without stretching the
#: section by 1/cos(theta) - 1, which stiffens a long arm well beyond its elastica (doc/results.md).
END_SECTION_HELD = "yXZ"
LOAD_LINE_HELD = "yzXZ"
DOF_LETTERS = "xyzXYZ"

#: Named presets: ``paper`` is the paper's setup (a fixed rate). ``fast`` keeps the paper's
#: material, layers and interface on a shorter specimen (L = 100 mm, a0 = 30 mm, so that its arms'
#: bending period is shorter) sliced to two rows of particles, with local damping and the
#: tip-energy correction, its load line's speed set by the loading controller (delam.control)
#: toward a 5% distance from quasi-static: a DCB against LEFM in minutes. ``accurate`` is the same
#: toward 2%. ``control=False`` with a ``rate`` gives a fixed rate. What each costs and how far
#: each is from LEFM and from its quasi-static limit: doc/results.md.
#: ``FAST`` and ``ACCURATE`` are what every test's ``fast`` and ``accurate`` presets add: the
#: controller and its tolerance, and the tip-energy correction, one rule for every test and mode.
#: Their time step is 1.2 sqrt(m / k) (``packing.stable_dt``), 85% of Gershgorin's bound sqrt(2 m / k) on
#: the lattice's critical step 2 / omega_max, which it never exceeds: a run's accuracy does not depend
#: on the step (doc/results.md, "The time step"), its cost is inversely proportional to it.
#: The tip-energy share is measured on a ligament this many decay lengths long (``DCB.tip_specimen``;
#: the arm's deflection there is e^-10 of the tip's), beyond the cells the measurement grows the
#: crack over (``quasistatic.TIP_SKIP`` + ``TIP_CELLS``).
TIP_LIGAMENT = 10.0
FAST = dict(control=True, tolerance=0.05, tip_correction=True, dt_safety=1.2)
ACCURATE = dict(tolerance=0.02)
PRESETS = {
    "paper": {},
    "fast": dict(length=0.10, a0=0.03, target=7e-3, model_rows=2, damping=0.2, **FAST),
}
PRESETS["accurate"] = dict(PRESETS["fast"], **ACCURATE)


def params(preset="paper", **overrides):
    """DCBParams of a preset with *overrides*."""
    if preset not in PRESETS:
        raise ValueError(f"preset must be one of {sorted(PRESETS)}, got {preset!r}")
    return replace(DCBParams(), **merge(PRESETS[preset], overrides))


def merge(preset, overrides):
    """A preset's fields with a user's *overrides*. The slice is one of ``model_width`` and
    ``model_rows``: the one the user gives replaces the preset's other."""
    out = dict(preset)
    for given, other in (("model_width", "model_rows"), ("model_rows", "model_width")):
        if overrides.get(given) is not None and other not in overrides:
            out.pop(other, None)
    return {**out, **overrides}


def model_width(p):
    """Width of the simulated slice [m]: ``model_rows`` particle diameters, ``model_width``, or the
    specimen's width."""
    if p.model_rows is not None:
        return p.model_rows * p.thickness / (2 * p.layers)
    return p.model_width or p.width


#: A slice narrower than this fraction of an arm's thickness is warned about: a 2-row slice of 6
#: layers (width a third of the arm's thickness) buckled sideways in DEM (doc/results.md).
SLENDER_SLICE = 0.5


def check_params(p):
    """Raise ValueError naming the first DCBParams field (or subclass field) that cannot work."""
    from delam.calibration import check_positive
    for name in ("rate", "target", "dt_safety", "width", "thickness", "density_scaling", "tolerance"):
        check_positive(name, getattr(p, name))
    if not (isinstance(p.mass_scaling, (int, float)) and math.isfinite(p.mass_scaling) and p.mass_scaling >= 1):
        raise ValueError(f"mass_scaling must be a finite number >= 1 (the inertia along the fibres and in rotation "
                         f"x this; 1: none), got {p.mass_scaling!r}")
    if not p.tolerance < 1:
        raise ValueError(f"tolerance is a fraction of the load, below 1; got {p.tolerance!r}")
    if p.model_width is not None and p.model_rows is not None:
        raise ValueError(f"model_width ({p.model_width}) and model_rows ({p.model_rows}) both set the slice: give one")
    if p.model_rows is not None and not (isinstance(p.model_rows, int) and p.model_rows >= 1):
        raise ValueError(f"model_rows must be an integer >= 1, got {p.model_rows!r}")
    if p.model_width is not None:
        check_positive("model_width", p.model_width)
    if not (isinstance(p.layers, int) and p.layers >= 1):
        raise ValueError(f"layers must be an integer >= 1, got {p.layers!r}")
    if model_width(p) > p.width * (1 + 1e-9):
        raise ValueError(f"the slice ({'model_rows' if p.model_rows else 'model_width'}: {model_width(p)} m) "
                         f"must not exceed width ({p.width} m)")
    if model_width(p) < SLENDER_SLICE * p.thickness / 2:
        import warnings
        warnings.warn(f"the slice ({model_width(p) * 1e3:.2f} mm wide) is narrower than {SLENDER_SLICE} of an arm's "
                      f"thickness ({p.thickness / 2 * 1e3:.2f} mm): its arms can buckle sideways, which the specimen "
                      f"does not (doc/results.md, 'Convergence'); give more model_rows", stacklevel=3)
    if p.slow_from is not None:
        check_positive("slow_from", p.slow_from)
        check_positive("slow_rate", p.slow_rate)
    elif p.slow_rate is not None:
        raise ValueError(f"slow_rate ({p.slow_rate}) needs slow_from, the displacement it starts at")
    if p.control and p.slow_from is not None:
        raise ValueError("control: the loading controller sets the speed; a fixed schedule (slow_from) cannot go with it")
    if not isinstance(p.control, bool):
        raise ValueError(f"control must be True or False, got {p.control!r}")
    if not 0 <= p.damping < 1:
        raise ValueError(f"damping must lie in [0, 1), got {p.damping!r}")
    # sqrt(2 m / k) bounds the undamped critical step; Cundall's damping scales a force by up to 1 + damping
    if p.dt_safety * math.sqrt(1 + p.damping) > math.sqrt(2):
        raise ValueError(f"dt_safety must be at most sqrt(2 / (1 + damping)) = {math.sqrt(2 / (1 + p.damping)):.3f} "
                         f"(the step sqrt(2 m / k) is the undamped stability bound, and local damping raises a "
                         f"force by up to 1 + damping), got {p.dt_safety}")
    packing.check_criterion(p.criterion, p.alpha, p.eta)
    if not (isinstance(p.interval, int) and p.interval >= 1):
        raise ValueError(f"interval must be an integer >= 1, got {p.interval!r}")


class DCB:
    """A DCB scene: the specimen's lattice, its boundary conditions and what is measured on it.

    Building it generates the lattice (``delam.packing.generate``), holds the load lines, applies
    the tip-energy correction if asked (``delam.quasistatic.tip_energy_share``) and installs the
    engines (``delam.engines.install``). Runs are made by ``delam.runner``, the quasi-static limit
    by ``delam.quasistatic``, reports and plots by ``delam.report``.
    """

    name = "DCB"
    displacement_name = "opening displacement"
    front_roles = ("primary",)  # the roles whose failure advances the crack (delam.control)

    def __init__(self, p, tip_share=None):
        """*tip_share*: the interface energies' tip-energy share if it is known (a checkpoint's, on
        resuming a run), a number or a ``quasistatic.TipShare``: with ``tip_correction`` it is given
        to the bonds without being measured again."""
        check_params(p)
        self.p, self.engine = p, None  # the bond engine comes with install_engines, after the statics below
        self.rate = p.rate  # the load line's speed now [m/s] (a controller changes it, _change_rate)
        self.h = p.thickness / 2
        self.d = self.h / p.layers
        self.x_load = self._crack_origin()  # where a0 is measured from (the DCB's load line)
        self.tip = quasistatic.TipShare(1.0)  # the interface energies' tip-energy share (tip_correction)
        known = p.tip_correction and tip_share is not None
        if known:
            self.tip = tip_share if isinstance(tip_share, quasistatic.TipShare) else quasistatic.TipShare(float(tip_share))
        short = self.tip_specimen() if p.tip_correction and not known else p
        if short is not p:  # measured first, on its own scene (tip_energy_share reads the current one)
            self.tip = quasistatic.tip_energy_share(type(self)(short))
        O.reset()
        self.lam = packing.generate(
            p.length, model_width(p), self.h, layers=p.layers, a0=self.x_load + p.a0,
            ply=Ply(p.E1, p.E2, p.G12, p.density),
            interface=Interface(model=p.model, kn=p.kn, GIc=p.GIc, GIIc=p.GIIc, A=p.A, B=p.B, split=p.split,
                                friction=p.friction, criterion=p.criterion, alpha=p.alpha, eta=p.eta),
            groups=self._groups())
        self.scale = p.width / model_width(p)
        if p.density_scaling != 1:
            for b in O.bodies:
                b.state.mass, b.state.inertia = b.state.mass * p.density_scaling, b.state.inertia * p.density_scaling
        if p.mass_scaling != 1:  # the x part is the integrator's (install_engines: LatticeIntegrator.massScale)
            for b in O.bodies:
                b.state.inertia = b.state.inertia * p.mass_scaling
        self.upper = self._hinge_line(self.lam.groups["load_upper"], upper=True)
        self.lower = self._hinge_line(self.lam.groups["load_lower"], upper=False)
        self._boundary_conditions()
        self.collider = self._contact_detection()
        self.lam.law.recordBreaks = True
        if p.tip_correction:
            # A brittle bond at a spacing that does not resolve the tip releases more than it held (the
            # lattice's snap): with eta G_c its critical states meet G = G_c by its own compliance.
            if short is p and not known:
                self.tip = quasistatic.tip_energy_share(self)
            for name, role in self.lam.roles.items():
                if name.startswith(("primary", "softening")):
                    role.GIc, role.GIIc = role.GIc * self.eta, role.GIIc * self.eta
        O.trackEnergy = p.track_energy
        self.runners = []
        if p.vtk:
            from delam import vtk
            self.runners.append(engines.runner(vtk.VTKOutput(self, p.vtk).write, p.vtk_interval, "delamVTK"))
        if p.slow_from is not None:
            self.runners.append(engines.runner(self.slow_down, p.interval, "delamSlowDown"))
        self.controllers = self._controllers()
        self.install_engines()
        O.dt = packing.stable_dt(self.lam, p.dt_safety)
        if p.mass_scaling != 1:
            O.dt *= self.mass_scaling_gain()
            if self.engine is not None:  # and within the presets' fraction of the bond engine's own bound
                O.dt = min(O.dt, p.dt_safety / math.sqrt(2) * self.engine.criticalDt)
        self.gap0 = self._gap()
        self.target = p.target
        n_soft = sum(v for k, v in self.lam.bond_counts.items() if k.startswith("softening"))
        self.bonded_length = p.length - self.x_load - p.a0
        self.n_primary, self.n_soft = self.lam.bond_counts["primary"], n_soft
        self.theory = {c: self._theory(corrected=(c == "CBT")) for c in ("SBT", "CBT")}

    @property
    def eta(self):
        """The share eta of G_c the interface bonds were given [-] (``tip``; 1 without the tip-energy
        correction)."""
        return self.tip.share

    def tip_specimen(self):
        """Parameters of the specimen the tip-energy share (``quasistatic.tip_energy_share``) is
        measured on: this one, cut to a ligament of ``TIP_LIGAMENT`` decay lengths of the arm on its
        interface (``lefm.foundation_decay_length``) beyond the cells the measurement grows the crack
        over, where its own is longer. The share is the tip's: what lies further carries nothing the
        tip feels (doc/results.md, "The tip-energy rule"), and a long specimen's break sequence costs
        its whole lattice's statics for every break."""
        p = self.p
        ligament = TIP_LIGAMENT * lefm.foundation_decay_length(p.E1, p.E2, self.h, p.kn)
        ligament += (quasistatic.TIP_SKIP + quasistatic.TIP_CELLS) * self.d
        length = self.x_load + p.a0 + ligament
        return p if length >= p.length else replace(p, length=length, tip_correction=False, vtk="")

    def install_engines(self, fast_bonds=None):
        """Set the scene's engine list from what it needs (``delam.engines.install``): damping,
        the bonds in a ``ParallelBondEngine`` (if *fast_bonds*; ``DCBParams.fast_bonds`` if None),
        the collider of the crack faces (``collider``, None for the DCB) and the PyRunners
        (``runners``)."""
        fast_bonds = self.p.fast_bonds if fast_bonds is None else fast_bonds
        bond_engine = (self.engine or True) if fast_bonds or self.engine is not None else None
        self.engine = engines.install(self.lam.loop, damping=self.p.damping, bond_engine=bond_engine,
                                      collider=self.collider, runners=self.runners,
                                      roles=list(self.lam.roles.values()), controllers=self.controllers,
                                      mass_scale=self.mass_scale)

    @property
    def mass_scale(self):
        """The integrator's translational inertia per global axis, a multiple of each mass [-]: the
        fibres' direction (x) x ``mass_scaling`` (``LatticeIntegrator.massScale``)."""
        return (self.p.mass_scaling, 1.0, 1.0)

    def mass_scaling_gain(self):
        """How much longer a step selective mass scaling allows [-]: Gershgorin's lower bound of the
        lattice's critical step (``statics.gershgorin_step``) with the scaled inertia over the same
        bound with the particles' own, so that the scaled step keeps the presets' distance from the
        critical one (the bound's ratio is below the critical steps' own, doc/results.md)."""
        from delam import statics
        masses = statics.dof_masses()
        own = masses.copy()
        own[:, 0] /= self.p.mass_scaling
        own[:, 3:] /= self.p.mass_scaling
        k = statics.stiffness_matrix()  # assembled once for both bounds
        return statics.gershgorin_step(masses, k) / statics.gershgorin_step(own, k)

    def add_runner(self, func, period, label, real_period=None):
        """Run *func* () every *period* steps, or every *real_period* seconds of wall time if
        *period* is None (after the scene's own runners); returns the PyRunner."""
        engine = engines.runner(func, period, label, real_period)
        self.runners = [r for r in self.runners if r.label != label] + [engine]
        self.install_engines()
        return engine

    def checkpoint_state(self):
        """What a checkpoint must keep of the test beyond the scene file (``delam.runner.Checkpoint``):
        for the DCB the load line's speed (the particles' velocities are in the scene file)."""
        return dict(rate=self.rate)

    def restore_state(self, state):
        """Take back ``checkpoint_state``'s dict."""
        self.rate = float(state.get("rate", self.p.rate))

    def rebind(self):
        """After the scene was loaded from a file: point the test at the loaded scene's bond
        engine, bond law, collider and PyRunners (the same labels as the ones it built)."""
        from yade.wrapper import Collider, InteractionLoop, ParallelBondEngine, PyRunner
        self.engine = next((e for e in O.engines if isinstance(e, ParallelBondEngine)), None)
        self.lam.loop = next(e for e in O.engines if isinstance(e, InteractionLoop))
        self.lam.law = engines.law_of(self.lam.loop)
        self.collider = next((e for e in O.engines if isinstance(e, Collider)), None)
        labels = {c.label for c in self.controllers}
        pyrunners = [e for e in O.engines if isinstance(e, PyRunner)]
        self.controllers = [e for e in pyrunners if e.label in labels]
        self.runners = [e for e in pyrunners if e.label not in labels]

    @property
    def crack_limit(self):
        """Longest crack [m, from the crack origin] the LEFM references hold for: the specimen."""
        return self.p.length

    @property
    def loaded(self):
        """Ids of the load lines' particles, the pins the run moves."""
        return self.upper + self.lower

    @property
    def steps(self):
        """Steps the run takes to the target displacement (at the start rate if controlled)."""
        p = self.p
        if p.slow_from is None or p.slow_from >= p.target:
            return p.target / p.rate / O.dt
        return (p.slow_from / p.rate + (p.target - p.slow_from) / p.slow_rate) / O.dt

    def slow_down(self):
        """From ``slow_from`` on, move the load line at ``slow_rate`` instead of ``rate`` (checked
        every ``interval`` steps by a PyRunner, which then stops)."""
        if self.displacement() >= self.p.slow_from:
            self._change_rate(self.p.slow_rate / self.p.rate)
            for r in self.runners:
                if r.label == "delamSlowDown":
                    r.dead = True

    def _change_rate(self, factor):
        """Multiply the loading rate by *factor*: the load lines' velocities."""
        self.rate *= factor
        for i in self.loaded:
            O.bodies[i].state.vel = O.bodies[i].state.vel * factor

    # --- what differs between the tests ------------------------------------------------------
    def _crack_origin(self):
        """x [m] from which the crack length is measured: the load line, the first particle of each
        even row (d/4, see _groups)."""
        return self.d / 4

    def _groups(self):
        # one x only: particles at two x (odd rows start at 3d/4) held at one z would stop the
        # section turning, a guided end instead of a hinge, stiffer the more rows there are
        return {"load_upper": (0, self.d / 2, "upper"), "load_lower": (0, self.d / 2, "lower")}

    def _hinge_line(self, ids, upper):
        """The load line among an arm's end section *ids*: its particles in the arm's middle layer
        (of the two middle layers, the one nearer the crack plane), the hinge's pin."""
        layers = self.p.layers
        k = 2 * layers - 1 - layers // 2 if upper else layers // 2
        z = (k + 0.5) * self.d
        return [int(i) for i in ids if abs(O.bodies[int(i)].state.pos[2] - z) < 0.25 * self.d]

    def _hold_end(self, section, line, vz):
        """The standard's hinge at an arm's end: the end *section* held in y and against twist, its
        *line* (the pin) moved along z at *vz* [m/s]."""
        for i in section:
            O.bodies[int(i)].state.blockedDOFs = END_SECTION_HELD
        for i in line:
            O.bodies[i].state.blockedDOFs = LOAD_LINE_HELD
            O.bodies[i].state.vel = (0, 0, vz)

    def _boundary_conditions(self):
        self._hold_end(self.lam.groups["load_upper"], self.upper, self.p.rate / 2)
        self._hold_end(self.lam.groups["load_lower"], self.lower, -self.p.rate / 2)

    def _contact_detection(self):
        """The collider of crack faces that can touch (None: the DCB's faces open)."""
        return None

    def _controllers(self):
        """PyRunners that set the load line's velocities from this step's forces, run every step
        before NewtonIntegrator (none for the DCB, whose load lines move at the rate)."""
        return []

    def criterion(self):
        """The interface's mixed-mode criterion for LEFM (``delam.lefm.criterion``), with the
        specimen's toughnesses."""
        p = self.p
        return lefm.criterion(p.GIc, p.GIIc if p.GIIc is not None else p.GIc, p.criterion, p.alpha, p.eta)

    def static_mechanism(self):
        """(DOF indices, weights) of the held DOFs that move together with one free coordinate q
        (u[dofs] = prescribed + weights q) in the static problem, or None: the DCB has none."""
        return None

    def static_problem(self, n_dof):
        """(held DOFs, prescribed displacements) of the static problem for a 1 mm load-point move:
        the DOFs the DEM holds (every particle's blockedDOFs) and the test's prescribed moves."""
        held, u = np.zeros(n_dof, bool), np.zeros(n_dof)
        for b in O.bodies:
            for letter in b.state.blockedDOFs:
                held[6 * b.id + DOF_LETTERS.index(letter)] = True
        self._static_bcs(held, u)
        return held, u

    def _static_bcs(self, held, u):
        """Prescribed displacements of the held DOFs for a 1 mm load-point move (and, for the DCB,
        whose far end is free, the DOFs that remove its rigid modes)."""
        for ids, sign in ((self.upper, 1), (self.lower, -1)):
            u[[6 * i + 2 for i in ids]] = sign * 0.5e-3
        far = int(np.argmax([b.state.pos[0] for b in O.bodies]))
        held[6 * far], held[6 * far + 1] = True, True  # rigid modes (y is held at the load line)

    def static_contacts(self, broken=None):
        """Springs (``delam.statics.Bond``) of crack faces that press on each other under the
        test's load, for its linear statics: none for the DCB, whose faces open."""
        return []

    def static_load(self, f):
        """Load [N] of the static problem from the nodal forces *f* [N], for the specimen's width."""
        return sum(f[6 * i + 2] for i in self.upper) * self.scale

    def _theory(self, corrected):
        return dcb_theory(self.p, corrected)

    @property
    def load_lines(self):
        """The two lines of particles [ids] whose forces and heights give the load and the
        load-point displacement (``load_of``, ``gap_of``): the upper and the lower load line."""
        return self.upper, self.lower

    def _gap(self):
        (a, b), z = self.load_lines, lambda ids: sum(O.bodies[i].state.pos[2] for i in ids)
        return self.gap_of(z(a), len(a), z(b), len(b))

    def gap_of(self, z_upper, n_upper, z_lower, n_lower):
        """The load points' separation [m] from the heights z [m] summed over the *n_upper* particles
        of the upper and the *n_lower* of the lower load line: their mean heights' difference."""
        return z_upper / n_upper - z_lower / n_lower

    # --- measurements ------------------------------------------------------------------------
    def displacement(self):
        """Opening of the two load points since the start [m]."""
        return self._gap() - self.gap0

    def displacement_of(self, pos):
        """The load-point displacement [m] that the positions *pos* [m] (N x 3, row = body id)
        carry: ``displacement`` for the bodies' positions now, summed in the same order."""
        (a, b), z = self.load_lines, lambda ids: sum(pos[i, 2] for i in ids)
        return self.gap_of(z(a), len(a), z(b), len(b)) - self.gap0

    def load(self):
        """Force pulling the arms apart [N], for the specimen's width."""
        a, b = self.load_lines
        return self.load_of(sum(O.forces.f(i)[2] for i in a), sum(O.forces.f(i)[2] for i in b))

    def load_of(self, upper, lower):
        """``load`` from the z forces [N] summed over the upper and the lower load line (of the
        model's width)."""
        return 0.5 * (-upper + lower) * self.scale

    def broken_counts(self, record=None):
        """Numbers of broken primary and softening bonds in the break *record* (the law's if None)."""
        roles = np.asarray((record if record is not None else self.lam.law.breaks).role, int)
        return (int(np.count_nonzero(roles == packing.ROLE_IDS["primary"])),
                int(np.count_nonzero(roles == packing.ROLE_IDS["softening"])))

    def crack_lengths(self):
        """Area-equivalent crack lengths [m] of the primary and the softening fronts, from the load line."""
        return self.crack_lengths_of(*self.broken_counts())

    def crack_lengths_of(self, n1, n2):
        """``crack_lengths`` with *n1* primary and *n2* softening bonds broken [m]."""
        return (self.p.a0 + n1 / self.n_primary * self.bonded_length,
                self.p.a0 + (n2 / self.n_soft * self.bonded_length if self.n_soft else 0.0))

    def mode_mixity(self):
        """Mean G_I / G_II recorded by the broken interface bonds (primary and softening): nan if
        none broke, inf if they released no G_II."""
        ratio = self.released_ratio()  # G_II / G
        if math.isnan(ratio):
            return math.nan  # no interface bond broke
        return (1 - ratio) / ratio if ratio > 0 else math.inf

    def released_ratio(self, primary_only=False):
        """G_II / (G_I + G_II) released by the broken interface bonds, or by the primary bonds only
        (their normal is the crack plane's, so their G_I and G_II are the crack's own split; the
        softening bonds are inclined to it): nan if none broke."""
        from delam import breaks
        return breaks.released_ratio(breaks.break_record(self.lam.law), primary_only)

    def kinetic_energy(self):
        """Kinetic energy of all particles [J], with the inertia the integrator gives them (under
        ``mass_scaling``: ``LatticeIntegrator.kineticEnergy``)."""
        if self.p.mass_scaling != 1:
            return engines.integrator().kineticEnergy()
        return utils.kineticEnergy()


def dcb_theory(p, corrected):
    """LEFM of the DCB with parameters *p*: CBT if *corrected*, else SBT (``delam.lefm.DCB``)."""
    return lefm.DCB(p.E1, p.E2, p.G12, p.thickness / 2, p.width, p.a0, p.GIc, corrected=corrected)


__all__ = ["DCBParams", "PRESETS", "params", "check_params", "DCB", "dcb_theory"]
