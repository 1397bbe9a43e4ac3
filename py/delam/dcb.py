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
import time
from dataclasses import dataclass, replace

import numpy as np
from yade import O, utils
from yade.wrapper import PyRunner

from delam import engines, lefm, packing, runner
from delam.packing import Interface, Ply



@dataclass(frozen=True)
class DCBParams:
    """DCB parameters (SI units). Defaults are the paper's (section 4)."""
    length: float = 0.18           # m
    width: float = 0.010           # m, the specimen's (the paper halved the 20 mm specimen)
    model_width: float = None      # m, the simulated slice (None: the whole width)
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
    rate: float = 0.1              # m/s, opening rate of the two load points together
    slow_from: float = None        # m, load-point displacement from which the rate is slow_rate (None: one rate)
    slow_rate: float = None        # m/s, the rate from slow_from on
    damping: float = 0.0           # NewtonIntegrator local damping [-]
    target: float = 12e-3          # m, final opening
    dt_safety: float = 0.6         # fraction of sqrt(m/k) (packing.stable_dt)
    density_scaling: float = 1.0   # particle masses and inertias x this (time step x its square root) [-]
    interval: int = 500            # steps between samples
    track_energy: bool = False
    fast_bonds: bool = True        # bonds in ParallelBondEngine (False: one interaction each, the law functor)
    tip_correction: bool = False   # scale the interface energies by the lattice's tip energy share
    vtk: str = ""                  # VTK file prefix ("" = no VTK output)
    vtk_interval: int = 20000


#: DOFs held by the DEM at an arm's loaded end (YADE's blockedDOFs letters), the standard's hinge:
#: the whole end section (the particles at x = d/4, every other row of each layer) is held in y and
#: in rotation about x and z (END_SECTION_HELD), because in a 2-row slice that is one row, off the
#: slice's centre, and free it lets the arms twist and slide sideways. Only the section's particles
#: in the arm's middle layer, the pin, are moved in z (LOAD_LINE_HELD): held at one z, the
#: particles of a whole section cannot turn together at large rotation without stretching the
#: section by 1/cos(theta) - 1, which stiffened the full-size ELS by 13% at 13 mm (elastica: 2.4%).
END_SECTION_HELD = "yXZ"
LOAD_LINE_HELD = "yzXZ"
DOF_LETTERS = "xyzXYZ"

#: Largest ratio of the free particles' kinetic energy to the strain energy before the first break
#: (DCB.kinetic_ratio) for which the peak load stays within 2% of a converged run: the accuracy map
#: has 0.3-1.1% for runs within 1% and 5% for a run 6-9% off (tests/test_stability.py checks it).
QUASI_STATIC_RATIO = 0.02

#: Named presets: ``paper`` is the paper's setup. ``fast`` keeps the paper's material, layers and
#: interface on a shorter specimen (L = 100 mm, a0 = 30 mm: its arms' first bending period is
#: 0.36 ms instead of 1 ms) sliced to two rows of particles, opened at 0.5 m/s with local damping
#: 0.2 (about 39 bending periods over the run) and the tip-energy correction: a real DCB against
#: LEFM in about 4 minutes (the peak is about 5% above its quasi-static limit at 0.5 m/s, 17%
#: at 1 m/s). ``accurate`` is the same at 0.3 m/s. Their errors against LEFM are in the README.
PRESETS = {
    "paper": {},
    "fast": dict(length=0.10, a0=0.03, target=7e-3, model_width=2 * 0.54e-3, rate=0.5, damping=0.2,
                 dt_safety=0.9, tip_correction=True),
}
PRESETS["accurate"] = dict(PRESETS["fast"], rate=0.3)


def params(preset="paper", **overrides):
    """DCBParams of a preset with *overrides*."""
    if preset not in PRESETS:
        raise ValueError(f"preset must be one of {sorted(PRESETS)}, got {preset!r}")
    return replace(DCBParams(), **{**PRESETS[preset], **overrides})


def check_params(p):
    """Raise ValueError naming the first DCBParams field (or subclass field) that cannot work."""
    from delam.calibration import check_positive
    for name in ("rate", "target", "dt_safety", "width", "thickness", "density_scaling"):
        check_positive(name, getattr(p, name))
    if p.model_width is not None:
        check_positive("model_width", p.model_width)
        if p.model_width > p.width:
            raise ValueError(f"model_width ({p.model_width}) must not exceed width ({p.width})")
    if p.slow_from is not None:
        check_positive("slow_from", p.slow_from)
        check_positive("slow_rate", p.slow_rate)
    elif p.slow_rate is not None:
        raise ValueError(f"slow_rate ({p.slow_rate}) needs slow_from, the displacement it starts at")
    if not 0 <= p.damping < 1:
        raise ValueError(f"damping must lie in [0, 1), got {p.damping!r}")
    if p.dt_safety > 1.4:
        raise ValueError(f"dt_safety must be at most 1.4 (the step sqrt(2 m / k) is the stability bound), got {p.dt_safety}")
    if not (isinstance(p.layers, int) and p.layers >= 1):
        raise ValueError(f"layers must be an integer >= 1, got {p.layers!r}")
    if not (isinstance(p.interval, int) and p.interval >= 1):
        raise ValueError(f"interval must be an integer >= 1, got {p.interval!r}")


class DCB:
    """A DCB scene: build it, run it, post-process it."""

    name = "DCB"
    displacement_name = "opening displacement"

    def __init__(self, p):
        check_params(p)
        self.p = p
        self.h = p.thickness / 2
        self.d = self.h / p.layers
        model_width = p.model_width or p.width
        nx, ny = packing.grid_size(p.length, model_width, self.d)
        self.x_load = self.d / 4  # the load line: the first particle of each even row (see _groups)
        O.reset()
        self.lam = packing.generate(
            p.length, model_width, self.h, layers=p.layers, a0=self.x_load + p.a0,
            ply=Ply(p.E1, p.E2, p.G12, p.density),
            interface=Interface(model=p.model, kn=p.kn, GIc=p.GIc, GIIc=p.GIIc, A=p.A, B=p.B, split=p.split,
                                friction=p.friction),
            groups=self._groups(), damping=p.damping)
        self.scale = p.width / model_width
        if p.density_scaling != 1:
            for b in O.bodies:
                b.state.mass, b.state.inertia = b.state.mass * p.density_scaling, b.state.inertia * p.density_scaling
        self.upper = self._hinge_line(self.lam.groups["load_upper"], upper=True)
        self.lower = self._hinge_line(self.lam.groups["load_lower"], upper=False)
        self._boundary_conditions()
        self.lam.law.recordBreaks = True
        self.eta = 1.0
        if p.tip_correction:
            # A brittle bond keeps only the share eta of the energy the tip releases when it breaks
            # (tip_energy_share): giving the interface bonds eta G_c makes the crack advance at G = G_c.
            self.eta = self.tip_energy_share()
            for name, role in self.lam.roles.items():
                if name.startswith(("primary", "softening")):
                    role.GIc, role.GIIc = role.GIc * self.eta, role.GIIc * self.eta
        # all bonds in one loop over contiguous arrays (same physics as the law functor)
        self.engine = engines.fast_bonds(self.lam.law) if p.fast_bonds else None
        O.trackEnergy = p.track_energy
        O.dt = packing.stable_dt(self.lam, p.dt_safety)
        self.gap0 = self._gap()
        self.target = p.target
        n_soft = sum(v for k, v in self.lam.bond_counts.items() if k.startswith("softening"))
        self.bonded_length = p.length - self.x_load - p.a0
        self.n_primary, self.n_soft = self.lam.bond_counts["primary"], n_soft
        self.theory = {c: self._theory(corrected=(c == "CBT")) for c in ("SBT", "CBT")}
        if p.vtk:
            self._add_vtk()
        if p.slow_from is not None:
            self._slow_runner = self._add_runner("slow_down", p.interval)

    def _add_runner(self, method, period):
        """Append a PyRunner calling this test's *method* every *period* steps (PyRunner commands
        run in YADE's builtins namespace, so the test is put there); returns the engine."""
        import builtins
        builtins.delam_test = self
        runner_engine = PyRunner(iterPeriod=period, command=f"delam_test.{method}()")
        O.engines = O.engines + [runner_engine]
        return runner_engine

    @property
    def loaded(self):
        """Ids of the load lines' particles, the pins the run moves."""
        return self.upper + self.lower

    @property
    def steps(self):
        """Steps the run takes to the target displacement."""
        p = self.p
        if p.slow_from is None or p.slow_from >= p.target:
            return p.target / p.rate / O.dt
        return (p.slow_from / p.rate + (p.target - p.slow_from) / p.slow_rate) / O.dt

    def slow_down(self):
        """From ``slow_from`` on, move the load line at ``slow_rate`` instead of ``rate``: the
        elastic loading goes fast, the crack grows slowly (checked every ``interval`` steps)."""
        if self.displacement() >= self.p.slow_from:
            for i in self.loaded:
                O.bodies[i].state.vel = O.bodies[i].state.vel * (self.p.slow_rate / self.p.rate)
            self._slow_runner.dead = True

    # --- what differs between the tests ------------------------------------------------------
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

    def _static_problem(self, n_dof):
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

    def _theory(self, corrected):
        return dcb_theory(self.p, corrected)

    def _gap(self):
        z = lambda ids: np.mean([O.bodies[i].state.pos[2] for i in ids])
        return z(self.upper) - z(self.lower)

    def displacement(self):
        """Opening of the two load points since the start [m]."""
        return self._gap() - self.gap0

    def load(self):
        """Force pulling the arms apart [N], for the specimen's width."""
        up = -sum(O.forces.f(i)[2] for i in self.upper)
        low = sum(O.forces.f(i)[2] for i in self.lower)
        return 0.5 * (up + low) * self.scale

    def broken_counts(self):
        """Numbers of broken primary and softening bonds."""
        roles = np.asarray(self.lam.law.breaks.role, int)
        return (int(np.count_nonzero(roles == packing.ROLE_IDS["primary"])),
                int(np.count_nonzero(roles == packing.ROLE_IDS["softening"])))

    def crack_lengths(self):
        """Area-equivalent crack lengths [m] of the primary and the softening fronts, from the load line."""
        n1, n2 = self.broken_counts()
        return (self.p.a0 + n1 / self.n_primary * self.bonded_length,
                self.p.a0 + (n2 / self.n_soft * self.bonded_length if self.n_soft else 0.0))

    def kinetic_energy(self):
        """Kinetic energy of all particles [J]."""
        return utils.kineticEnergy()

    def kinetic_ratio(self, table):
        """Largest kinetic energy of the particles (less the load points' own motion) over the
        strain energy 1/2 P delta of the model (P the running median), over the loading from 30% of
        the displacement of the first break up to it: below QUASI_STATIC_RATIO the loading is
        quasi-static."""
        own = sum(0.5 * O.bodies[i].state.mass * O.bodies[i].state.vel[2] ** 2 for i in self.loaded)
        disp, broken = table[:, 0] * 1e-3, table[:, 4] + table[:, 5]
        load = self.smoothed(table[:, 1]) / self.scale
        before = broken == 0
        first = disp[before].max() if np.any(before) else 0.0
        sel = before & (disp >= 0.3 * first) & (load * disp > 0)
        return float(np.max((table[sel, 6] - own) / (0.5 * load[sel] * disp[sel]))) if np.any(sel) else math.nan

    def _add_vtk(self):
        from yade import export
        self._vtk, self._vtk_count = export.VTKExporter(self.p.vtk), 0
        self._add_runner("write_vtk", self.p.vtk_interval)

    def write_vtk(self):
        """VTK files for ParaView: spheres (arm, z-displacement), the bonds (role id, intact or
        not, normal force) and any crack-face contacts."""
        from delam import vtk
        self._vtk.exportSpheres(what=dict(arm="2 if b.groupMask & 4 else 1", dispZ="b.state.displ()[2]"))
        if O.interactions.countReal():
            self._vtk.exportInteractions(what=dict(role="i.phys.role.id if i.phys.bonded else 0",
                                                   bonded="int(i.phys.bonded)", force="i.phys.normalForce.norm()"))
        if self.engine is not None:
            vtk.write_bonds(self.engine, f"{self.p.vtk}-bonds-{self._vtk_count:08d}.vtk")  # yade.export's naming
        self._vtk_count += 1

    def _static_opening(self, skip=()):
        """Linear statics for a 1 mm load-point move: (displacements N x 6, load [N], energy [J])."""
        from delam import statics
        k = statics.stiffness_matrix(skip)
        held, u = self._static_problem(k.shape[0])
        f = k @ statics.solve(k, held, u)
        return u.reshape(-1, 6), self._static_load(f), 0.5 * u @ f

    def _static_load(self, f):
        """Load [N] of the static problem from the nodal forces *f*."""
        return sum(f[6 * i + 2] for i in self.upper) * self.scale

    @staticmethod
    def _interface_bonds():
        """The intact interface bonds (``statics.Bond``, primary and softening) and, as arrays,
        their geometry and role parameters, for ``_interface_response``."""
        from delam import statics
        bonds = [b for b in statics.intact_bonds() if b.role.name.startswith(("primary", "softening"))]
        pos = np.array([O.bodies[i].state.pos for i in range(len(O.bodies))])
        arr = dict(id1=np.array([b.id1 for b in bonds]), id2=np.array([b.id2 for b in bonds]),
                   n=np.array([b.normal for b in bonds]), cp=np.array([b.contact_point for b in bonds]),
                   kn=np.array([b.role.kn for b in bonds]), ks=np.array([b.role.ks for b in bonds]),
                   gic=np.array([b.role.GIc for b in bonds]), giic=np.array([b.role.GIIc for b in bonds]),
                   area=np.array([math.pi * (b.role.radiusMultiplier * min(b.r1, b.r2)) ** 2 for b in bonds]),
                   primary=np.array([b.role.name.startswith("primary") for b in bonds]))
        arr["arm1"], arr["arm2"] = arr["cp"] - pos[arr["id1"]], arr["cp"] - pos[arr["id2"]]
        return bonds, arr

    @staticmethod
    def _interface_response(arr, u):
        """Normal opening dn [m], squared sliding ds^2 [m^2] and failure index
        G_I/G_IC + G_II/G_IIC (Eq. 10) of the bonds *arr* under the displacements *u* (N x 6),
        from the relative displacement at their contact points."""
        id1, id2 = arr["id1"], arr["id2"]
        du = u[id2, :3] + np.cross(u[id2, 3:], arr["arm2"]) - u[id1, :3] - np.cross(u[id1, 3:], arr["arm1"])
        dn = np.einsum("ij,ij->i", du, arr["n"])
        ds2 = np.einsum("ij,ij->i", du, du) - dn * dn
        g = arr["kn"] * np.maximum(dn, 0) ** 2 / (2 * arr["gic"]) + arr["ks"] * ds2 / (2 * arr["giic"])
        return dn, ds2, g

    def static_crack_growth(self, breaks=100, until=None):
        """Quasi-static crack growth of the brittle lattice by sequential linear statics: solve,
        find the interface bond that fails first (G_I/G_IC + G_II/G_IIC = 1 at the lowest load
        scale, Eq. 10), remove it, repeat *breaks* times. No inertia and no crack-face contact:
        the limit a DEM run approaches as its rate goes to zero, where faces do not press.
        It stops after *breaks* breaks, when the critical displacement passes *until* [m] (the
        target if None), or when no interface bond is left.

        Returns an array of rows (load-point displacement [mm], load [N], x of the broken bond
        [mm from the load line], 1 for a primary bond, 0 for a softening bond, its G_I and G_II
        [J/m^2]) at each critical state; ``delam.quasistatic`` makes the curve under
        displacement control."""
        from delam import statics
        bonds, arr = self._interface_bonds()
        kn, ks, cp, primary = arr["kn"], arr["ks"], arr["cp"], arr["primary"]
        k = statics.stiffness_matrix()
        alive, rows = np.ones(len(bonds), bool), []
        until = (self.p.target if until is None else until) * 1e3  # mm, as the unit opening
        for _ in range(min(breaks, len(bonds))):
            held, u = self._static_problem(k.shape[0])
            f = k @ statics.solve(k, held, u)
            load, u = self._static_load(f), u.reshape(-1, 6)
            dn, ds2, g = self._interface_response(arr, u)
            g = np.where(alive, g, 0.0)
            j = int(np.argmax(g))
            scale = 1 / math.sqrt(g[j]) if g[j] > 0 else math.inf  # g grows with the square of the load
            if scale > until:
                break
            gI, gII = 0.5 * kn[j] * (max(dn[j], 0) * scale) ** 2, 0.5 * ks[j] * ds2[j] * scale ** 2
            rows.append((scale, load * scale, (cp[j, 0] - self.x_load) * 1e3, float(primary[j]), gI, gII))
            alive[j] = False
            k = k - statics.assemble([bonds[j]])
        return np.array(rows)

    def static_first_break_load(self):
        """Load [N] at which the first interface bond fails under quasi-static opening, all bonds
        intact until then, by linear statics of the lattice (``delam.statics``)."""
        return float(self.static_crack_growth(breaks=1, until=math.inf)[0, 1])

    def tip_energy_share(self):
        """Share eta of the energy released by breaking the crack-tip cell that its own bonds held.

        At a fixed opening, the cell of the most loaded lattice particle at the tip (its primary
        bond and its softening bonds) is removed: the lattice's energy drops by dU, of which the
        removed bonds held E_b; eta = E_b / dU (1 for a continuum; less where the bond spacing
        does not resolve the crack tip's stress decay)."""
        u, _, energy = self._static_opening()
        bonds, arr = self._interface_bonds()
        dn, ds2, g = self._interface_response(arr, u)
        stored = 0.5 * arr["area"] * (arr["kn"] * dn * dn + arr["ks"] * ds2)
        tip = bonds[int(np.argmax(g))]
        owner = tip.id1 if O.bodies[tip.id1].state.pos[2] < O.bodies[tip.id2].state.pos[2] else tip.id2
        cell = np.flatnonzero((arr["id1"] == owner) | (arr["id2"] == owner))
        _, _, energy_after = self._static_opening(skip=[(bonds[j].id1, bonds[j].id2) for j in cell])
        return float(stored[cell].sum() / (energy - energy_after))

    # --- post-processing ---------------------------------------------------------------------
    @staticmethod
    def smoothed(load, window=9):
        """Running median of the load over *window* samples: removes the one-sample spikes of the
        stress waves each brittle break sends to the load points, keeps the quasi-static curve."""
        half = window // 2
        padded = np.pad(load, half, mode="edge")
        return np.array([np.median(padded[k:k + window]) for k in range(len(load))])

    def against_cbt(self, disp, load):
        """``against_theory`` with this test's CBT: the curve's peak and propagation branch."""
        return against_theory(self.theory["CBT"], self.p.length, disp, load)

    def summary(self, table, wall):
        """Peak (of the smoothed load), initial stiffness and propagation-branch RMS against CBT."""
        disp, load = table[:, 0], self.smoothed(table[:, 1])
        s = self.against_cbt(disp, load)
        d_peak = s["peak_displacement"]
        early = (disp > 0.05 * d_peak) & (disp < 0.5 * d_peak)
        stiff = np.polyfit(disp[early], load[early], 1)[0] if np.count_nonzero(early) > 2 else math.nan
        return dict(s, stiffness=stiff, stiffness_error=stiff / (self.theory["CBT"].initial_stiffness / 1e3) - 1,
                    kinetic_ratio=self.kinetic_ratio(table), wall=wall, steps=O.iter,
                    particles=self.lam.n_particles, bonds=self.lam.n_bonds, name=self.name)

    def plot(self, table, path):
        """Write the load-opening and crack-length plots with the LEFM curves to *path* (PNG)."""
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
        ax1.plot(table[:, 0], table[:, 1], "C3-", lw=0.5, alpha=0.4)
        ax1.plot(table[:, 0], self.smoothed(table[:, 1]), "C3-", lw=1.4,
                 label=f"DEM ({self.p.model}, {self.p.layers} layers), running median")
        dmax = max(self.target, table[-1, 0] * 1e-3)
        for name, style in (("SBT", "k:"), ("CBT", "k--")):
            dd, pp, _ = lefm.branch(self.theory[name], self.p.length)
            keep = dd <= 1.05 * dmax
            ax1.plot(dd[keep] * 1e3, pp[keep], style, label=f"LEFM {name}")
        ax1.set_xlabel(f"{self.displacement_name} (mm)")
        ax1.set_ylabel(f"load (N), width {self.p.width * 1e3:g} mm")
        ax1.set_title(f"{self.name}: load against load-point displacement")
        ax1.legend()
        ax2.plot(table[:, 0], table[:, 2], "C0-", label="primary-bond front")
        if self.n_soft:
            ax2.plot(table[:, 0], table[:, 3], "C0--", label="softening-bond front")
        dd, _, aa = lefm.branch(self.theory["CBT"], self.p.length)
        keep = dd <= 1.05 * dmax
        ax2.plot(np.r_[0, dd[keep]] * 1e3, np.r_[aa[0], aa[keep]] * 1e3, "k--", label="LEFM CBT")
        ax2.set_xlabel(f"{self.displacement_name} (mm)")
        ax2.set_ylabel("crack length from the load line (mm)")
        ax2.set_title(f"{self.name}: crack growth")
        ax2.legend()
        fig.tight_layout()
        fig.savefig(path, dpi=120)
        plt.close(fig)
        return path


def dcb_theory(p, corrected):
    """LEFM of the DCB with parameters *p*: CBT if *corrected*, else SBT (``delam.lefm.DCB``)."""
    return lefm.DCB(p.E1, p.E2, p.G12, p.thickness / 2, p.width, p.a0, p.GIc, corrected=corrected)


def against_theory(theory, a_max, disp, load):
    """Peak load [N] and displacement [mm] of the curve (*disp* [mm], *load* [N]), their
    deviations from the peak of an LEFM *theory* (``delam.lefm``, crack growing to *a_max* [m]),
    and the RMS deviation from its propagation branch for displacements from 1.3 x that at the
    peak (nan if the curve ends before)."""
    k = int(np.argmax(load))
    p_peak, d_peak = load[k], disp[k]
    p_c, d_c = theory.peak
    prop = disp >= 1.3 * d_peak
    ref = lefm.propagation_load_at(theory, disp[prop] * 1e-3, a_max)
    ok = np.isfinite(ref)
    rms = math.sqrt(np.mean((load[prop][ok] / ref[ok] - 1) ** 2)) if np.any(ok) else math.nan
    return dict(peak_load=p_peak, peak_displacement=d_peak, peak_load_error=p_peak / p_c - 1,
                peak_displacement_error=d_peak / (d_c * 1e3) - 1, propagation_rms=rms)


def run_dcb(p, prefix="dcb", quiet=False, test_class=None):
    """Build, run and post-process a DCB (or *test_class*, e.g. ``delam.els.ELS``); writes
    PREFIX.csv, PREFIX.png, PREFIX-breaks.csv and returns (test, table, summary dict)."""
    t0 = time.time()
    test = (test_class or DCB)(p)
    rec = runner.Recorder(test, interval=p.interval, quiet=quiet)
    if not quiet:
        print(f"{test.name}: {test.lam.n_particles} particles, {test.lam.n_bonds} bonds, dt = {O.dt:.3g} s, "
              f"{test.steps:.3g} steps to {p.target * 1e3:g} mm", flush=True)
    runner.run()
    wall = time.time() - t0
    table = rec.table
    rec.write_csv(prefix + ".csv")
    runner.write_breaks(test.lam.law, prefix + "-breaks.csv")
    test.plot(table, prefix + ".png")
    return test, table, test.summary(table, wall)


def summary_line(s):
    """One line: peak, its deviation from CBT, stiffness, propagation RMS, wall time, steps, sizes."""
    rms = (f"{100 * s['propagation_rms']:.1f}%" if math.isfinite(s["propagation_rms"])
           else "n/a (the run ends before 1.3 x the peak displacement)")
    return (f"{s.get('name', 'DCB')} summary: peak {s['peak_load']:.2f} N at {s['peak_displacement']:.2f} mm "
            f"(CBT: {100 * s['peak_load_error']:+.1f}% load, {100 * s['peak_displacement_error']:+.1f}% displacement), "
            f"initial stiffness {s['stiffness']:.2f} N/mm ({100 * s['stiffness_error']:+.1f}%), "
            f"propagation RMS {rms}, wall {s['wall']:.0f} s, {s['steps']} steps, "
            f"{s['particles']} particles, {s['bonds']} bonds")


__all__ = ["DCBParams", "PRESETS", "params", "DCB", "dcb_theory", "against_theory", "run_dcb", "summary_line"]
