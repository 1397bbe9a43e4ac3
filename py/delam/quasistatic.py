"""Quasi-static solutions of a test's lattice by linear statics (``delam.statics``).

A test scene (``delam.dcb.DCB`` and its subclasses) states its boundary conditions in static form:
``static_problem(n_dof)`` gives the held DOFs and their prescribed displacements for a 1 mm
load-point move, ``static_load(f)`` the load [N] from the nodal forces. On that:

- ``opening``: the lattice's linear response to the 1 mm move;
- ``crack_growth``: sequential linear statics, breaking the interface bond that reaches Eq. 10 at
  the lowest load, one at a time (no inertia; crack faces only where the test gives them,
  ``static_contacts``, frictionless): the limit a DEM run of the same lattice approaches as its
  rate goes to zero;
- ``solve``: one such static solution, the pressed crack faces found by an active set;
- ``tip_energy_share``: the share of G_c that gives the lattice's critical states Griffith's balance
  by its own compliance (the tip-energy correction of ``DCBParams.tip_correction``), with the
  limit's first critical states it was measured on;
- ``displacement_control``: the curve that the critical states give under displacement control;
- ``loading_frequency``: the Rayleigh frequency of the static loading mode (``delam.control``).
"""
import dataclasses
import itertools
import math
from types import SimpleNamespace

import numpy as np
from yade import O

from delam import engines, lefm, statics


def solve(test, k, contacts=()):
    """Linear statics of *test* with the bond stiffness matrix *k* for a 1 mm load-point move:
    (displacements, nodal forces) as flat arrays. *contacts*: the ``statics.Bond`` springs of crack
    faces that may touch (``test.static_contacts``), frictionless and in compression only: those
    that would open are left out and the problem solved again, until the set of pressed faces
    holds (the faces' friction and their contact in the DEM run are not modelled otherwise)."""
    u, f, _ = _solve_pressed(test, k, contacts, np.ones(len(contacts), bool))
    return u, f


def _solve_pressed(test, k, contacts, pressed, solver=None):
    """``solve`` from the guess *pressed* (bool per contact) of the pressed faces: (u, f, the
    pressed set found). A good guess (the last solution's) saves most of the re-solves.
    *solver*: a ``statics.UpdatedSolver`` of the test's static problem, for a sequence of solves
    (a direct solve if None)."""
    held, u0 = test.static_problem(k.shape[0])
    if solver is None:
        lever = test.static_mechanism()
        solver = SimpleNamespace(solve=lambda kk, u: statics.solve(kk, held, u, mechanism=lever))
    if not contacts:
        u = solver.solve(k, u0)
        return u, k @ u, pressed
    normals = np.array([c.normal for c in contacts])
    id1, id2 = np.array([c.id1 for c in contacts]), np.array([c.id2 for c in contacts])
    for _ in range(50):
        kk = k + statics.assemble([c for c, on in zip(contacts, pressed) if on])
        u = solver.solve(kk, u0.copy()).reshape(-1, 6)
        closing = np.einsum("ij,ij->i", u[id2, :3] - u[id1, :3], normals) < 0  # the faces would overlap
        if np.array_equal(closing, pressed):
            break
        pressed = closing
    u = u.ravel()
    return u, kk @ u, pressed


def opening(test, skip=(), contacts=None):
    """Linear statics of *test* for a 1 mm load-point move, leaving out the bonds between the
    particle pairs in *skip*, with the crack-face springs *contacts* (the pre-crack's,
    ``test.static_contacts()``, if None): (displacements N x 6 [m, rad], load [N], strain energy
    [J])."""
    k = statics.stiffness_matrix(skip)
    u, f = solve(test, k, test.static_contacts() if contacts is None else contacts)
    return u.reshape(-1, 6), test.static_load(f), 0.5 * u @ f


def run_contacts(test, broken=None):
    """The crack-face springs of *test* in its state now: the pre-crack's and those of the bonds
    the run has broken so far (*broken*, a ``statics.bond_table`` dict; ``run_broken``'s if None),
    as ``crack_growth`` adds them."""
    broken = run_broken(test)[0] if broken is None else broken
    pre = list(test.static_contacts())
    return pre + (list(test.static_contacts(statics.bonds_of(broken))) if len(broken["id1"]) else [])


def run_broken(test, pos=None):
    """The bonds the run of *test* has broken so far, in the order of its break record (by step),
    as a ``statics.bond_table`` dict with their geometry at the positions *pos* [m] (the bodies'
    now if None), as if they were intact, and the step of each break (an int array). Each bond's
    role is the lattice's (``Laminate.breakable_pairs``), which the record does not tell apart
    (the softening roles of the edge cells share an id)."""
    from delam import breaks
    rec = breaks.break_record(test.lam.law)
    ids = rec["ids"]
    pos = statics.positions() if pos is None else pos
    names = list(test.lam.breakable_pairs)
    roles = [test.lam.roles[nm] for nm in names]
    if not len(ids):
        empty = np.zeros(0, int)
        return statics.geometric_table(roles, empty, empty, empty, np.zeros(0), np.zeros(0), pos), empty
    n = len(pos)
    pairs = [test.lam.breakable_pairs[nm] for nm in names]
    keys = np.concatenate([np.minimum(p[:, 0], p[:, 1]) * n + np.maximum(p[:, 0], p[:, 1]) for p in pairs])
    owner = np.concatenate([np.full(len(p), k) for k, p in enumerate(pairs)])
    order = np.argsort(keys)
    wanted = np.minimum(ids[:, 0], ids[:, 1]) * n + np.maximum(ids[:, 0], ids[:, 1])
    at = np.minimum(np.searchsorted(keys[order], wanted), len(keys) - 1)
    if not np.array_equal(keys[order][at], wanted):
        raise ValueError("run_broken: the break record has bonds that are not the lattice's breakable bonds")
    radius = np.array([O.bodies[int(i)].shape.radius for i in ids.ravel()]).reshape(-1, 2)
    table = statics.geometric_table(roles, owner[order][at], ids[:, 0], ids[:, 1], radius[:, 0], radius[:, 1], pos)
    return table, rec["iter"]


def break_sequence(test):
    """The quasi-static break sequence of the lattice of *test* by sequential linear statics:
    solve, find the interface bond that fails first (G_I/G_IC + G_II/G_IIC = 1 at the lowest load
    scale, Eq. 10, or the role's criterion), remove it, repeat until no interface bond is left.

    Yields one dict per break: ``bond`` (its index in ``statics.interface_bonds()``), ``scale`` (the
    critical load-point displacement [mm], the scale of the unit 1 mm move), ``load`` [N],
    ``response`` (``statics.interface_response`` of the unit move) and ``energy`` (the lattice's
    strain energy of the unit move before the bond is removed [J]; the next break's is the energy
    after). Every index is of degree 1 in the release rates and the rates go with the square of
    the load, so a common factor eta on every interface bond's energies leaves the order as it
    is and scales each critical load by sqrt(eta)."""
    bonds, arr = statics.interface_bonds()
    k = statics.stiffness_matrix()
    contacts = list(test.static_contacts())
    alive = np.ones(len(bonds), bool)
    pressed = np.ones(len(contacts), bool)
    # one factorisation for the sequence: each break changes K in a few DOFs
    solver = statics.UpdatedSolver(test.static_problem(k.shape[0])[0], test.static_mechanism())
    for _ in range(len(bonds)):
        u, f, pressed = _solve_pressed(test, k, contacts, pressed, solver)
        res = statics.interface_response(arr, u.reshape(-1, 6))
        g = np.where(alive, res["failureIndex"], 0.0)
        j = int(np.argmax(g))
        if g[j] <= 0:
            return
        yield dict(bond=j, scale=1 / math.sqrt(g[j]), load=test.static_load(f) / math.sqrt(g[j]),
                   response=res, energy=0.5 * u @ f)
        alive[j] = False
        k = k - statics.assemble([bonds[j]])
        new = test.static_contacts([bonds[j]])  # its faces may press now
        contacts += new
        pressed = np.r_[pressed, np.ones(len(new), bool)]


def crack_growth(test, breaks=100, until=None):
    """Quasi-static crack growth of the brittle lattice of *test* (``break_sequence``): *breaks*
    breaks at most, up to the critical displacement *until* [m] (the test's target if None).

    Returns an array of rows (load-point displacement [mm], load [N], x of the broken bond
    [mm from the load line], 1 for a primary bond, 0 for a softening bond, its G_I and G_II
    [J/m^2]) at each critical state; ``displacement_control`` makes the curve."""
    _, arr = statics.interface_bonds()
    until = (test.target if until is None else until) * 1e3  # mm, as the unit opening
    rows = []
    for b in itertools.islice(break_sequence(test), breaks):  # no solve beyond the last break asked for
        if b["scale"] > until:
            break
        rows.append(_critical_state(test, arr, b))
    return np.array(rows)


def _critical_state(test, arr, b):
    """The ``crack_growth`` row of the break *b* (``break_sequence``) of the interface bonds *arr*."""
    j, s2 = b["bond"], b["scale"] ** 2
    return (b["scale"], b["load"], (arr["cp"][j, 0] - test.x_load) * 1e3, float(arr["primary"][j]),
            b["response"]["GI"][j] * s2, b["response"]["GII"][j] * s2)


def first_break_load(test):
    """Load [N] at which the first interface bond of *test* fails under quasi-static opening, all
    bonds intact until then."""
    return float(crack_growth(test, breaks=1, until=math.inf)[0, 1])


#: Cells (particle diameters along x) of crack growth the tip-energy share leaves out, then measures over.
TIP_SKIP, TIP_CELLS = 1, 2
#: The break sequence of the tip-energy share goes on, where its cells end sooner, to this factor on
#: the displacement of its first primary break, so that its critical states (``TipShare.start``) hold
#: the peak of a run whose crack starts late by a few per cent (an ELS's, doc/results.md).
START_REACH = 1.05


@dataclasses.dataclass(frozen=True)
class TipShare:
    """What ``tip_energy_share`` measures: the *share* eta [-] and *start*, the critical states of
    the break sequence it ran, as the corrected lattice has them (``crack_growth`` rows: every load
    and displacement times sqrt(eta), every release rate times eta): the lattice's quasi-static
    limit from its first break to *skip* + *cells* cells past its first primary break (and at least
    to ``START_REACH`` times its displacement), at little extra cost
    (``report.start_against_static``). *start* is empty when only the share is known."""
    share: float
    start: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros((0, 6)))


@engines.timed("tip share")
def tip_energy_share(test, cells=TIP_CELLS, skip=TIP_SKIP):
    """Share eta of G_c that every interface bond is given so that the lattice's critical states
    meet Griffith's balance by the lattice's own compliance, G = P^2/2 dC/dA = G_c, as a
    ``TipShare`` (with the critical states it was measured on).

    The quasi-static break sequence (``break_sequence``, eta = 1) runs under the test's own loading
    while the crack advances *skip* + *cells* cells (a cell: the primary bonds in a length d along
    x) from its first primary break, and on to ``START_REACH`` times that break's displacement
    (for ``TipShare.start`` only). Each primary break k is a critical state: load P_k,
    compliance C_k = delta_k / P_k, and the crack area grows by one primary bond's share of the
    interface, dA (``crack_area_per_primary``). With G the same at the critical states of the last
    *cells* cells, dC/dA = 2 G / P^2 integrates (``path_release_rate``) to C_m - C_s = 2 G dA sum
    n_k (1/P_k^2 + 1/P_k+1^2) / 2: G with no model of C(a), in any test. The sum runs over the
    states the displacement-control path reaches, n_k primary breaks apart: a primary break whose
    critical displacement lies below an earlier one's comes within that one's jump (on a model six
    rows wide or more, a column of the front breaks at once, its later bonds at lower loads), and
    its lower load is not on the curve the lattice follows; the window goes on past its cells
    until two states are on the path (a crack that starts unstably, as an ENF's). The first
    *skip* cells are left out: the crack leaves the pre-crack's tip before its process zone has
    formed (under sliding, G at the first cell's breaks is below its value after: doc/results.md,
    "The tip-energy rule"). G_c is the criterion's at the mode ratio G_II / G of those primary
    bonds' release rates (``lefm.critical_energy``). Every
    index is of degree 1 in the release rates, so eta G_c on every bond scales G by eta:
    eta = G_c / G, and the same sequence, in the same order, is the corrected lattice's with every
    critical load and displacement times sqrt(eta) (``TipShare.start``). A spacing that does not
    resolve the tip lets a brittle bond release more than it held (the lattice's snap): eta < 1,
    tending to 1 as the lattice is refined. Raises ValueError if the crack does not advance that
    far."""
    _, arr = statics.interface_bonds()
    primary = arr["primary"]
    area, first, last = tip_window(test, arr, cells, skip)
    path, GI, GII, rows, reach, furthest, front, count = [], 0.0, 0.0, [], math.inf, 0.0, 0.0, 0
    for b in break_sequence(test):
        rows.append(_critical_state(test, arr, b))
        furthest = max(furthest, b["scale"])
        if primary[b["bond"]] and (count <= last or len(path) < 2):
            if count == 0:
                reach = START_REACH * b["scale"]
            if count >= first and b["scale"] > front:  # not reached within an earlier primary break's jump
                path.append((count, b["load"], b["scale"] * 1e-3 / b["load"]))
            front = max(front, b["scale"])
            if count >= first:
                GI, GII = GI + rows[-1][4], GII + rows[-1][5]
            count += 1
        if count > last and len(path) >= 2 and furthest >= reach:
            break
    if count <= last or len(path) < 2:
        raise ValueError(f"{test.name}: the crack of the quasi-static lattice stops after {count} primary "
                         f"breaks, before the {last + 1} the tip energy share is measured over"
                         + ("" if count <= last else " hold two states on its displacement-control path"))
    G = path_release_rate(np.array(path), area)
    eta = lefm.critical_energy(test.criterion(), GII / (GI + GII)) / G
    return TipShare(eta, np.array(rows) * [math.sqrt(eta), math.sqrt(eta), 1, 1, eta, eta])


def tip_window(test, arr, cells=TIP_CELLS, skip=TIP_SKIP):
    """Where ``tip_energy_share`` measures on the interface bonds *arr* (``statics.interface_bonds``):
    (dA, the crack area one primary break adds [m^2] (``crack_area_per_primary``), the index of
    the first and of the last primary break of its *cells* cells after *skip* [-])."""
    area = crack_area_per_primary(test, arr)
    per_cell = test.d * test.p.width / area  # primary bonds in a length d of the interface
    return area, int(round(skip * per_cell)), int(round((skip + cells) * per_cell))


def path_release_rate(path, area):
    """G [J/m^2] of the critical states *path* on a displacement-control path, rows (primary
    breaks before the state, load P [N], compliance C [m/N]), each primary break adding *area*
    [m^2] of crack: with G the same at them, dC/dA = 2 G / P^2 integrates (trapezoids over the
    path) to C_m - C_s = 2 G sum n_k dA (1/P_k^2 + 1/P_k+1^2) / 2, n_k the primary breaks
    between neighbours on the path."""
    n, load, compliance = path[:, 0], path[:, 1], path[:, 2]
    inv = 1 / load ** 2
    return (compliance[-1] - compliance[0]) / (2 * area * np.sum(np.diff(n) * 0.5 * (inv[1:] + inv[:-1])))


def crack_area_per_primary(test, arr):
    """Crack area [m^2], for the specimen's width, that the break of one primary bond of *arr*
    (``statics.interface_bonds``) adds: the width times the bonded length (the primary bonds'
    extent along x, one spacing beyond the last) over the number of primary bonds."""
    x = np.unique(np.round(arr["cp"][arr["primary"], 0], 9))
    span = x[-1] - x[0] + (np.median(np.diff(x)) if len(x) > 1 else test.d)
    return test.p.width * span / np.count_nonzero(arr["primary"])


def displacement_control(rows):
    """(displacement [mm], load [N]) of the critical states that set a new largest displacement:
    between two of them the load falls at once (the breaks in between are unstable)."""
    new = np.r_[True, rows[1:, 0] > np.maximum.accumulate(rows[:, 0])[:-1]]
    return rows[new, 0], rows[new, 1]


def distance(test, load, span=0.0, pos=None):
    """How far a DEM run of *test* is from quasi-static at its current state: its *load* [N]
    against the load its lattice carries quasi-statically at the same load-point displacement,
    estimated by linear statics of the run's crack state (the bonds broken so far, with the
    crack-face springs of the pre-crack and of those bonds, ``run_contacts``; the current
    positions give the bonds' directions).

    The statics give the largest failure index F of the intact interface bonds (Eq. 10, at this
    displacement), which tells how the run's crack stands against the limit's:

    - F > 1: the crack lags. Quasi-statically this state became critical at the load
      static / sqrt(F) (the index goes with the square of the load), its bonds broke there, and in
      growth that does not stiffen the specimen the load did not rise after it: the distance is
      against that load, a lower bound of the run's distance where its crack lags.
    - F < 1: the crack may have run ahead of the limit's, whose shorter crack carries more. The
      run's breaks are undone a crack advance at a time, the latest first (a break of the test's
      ``front_roles`` and the breaks after it up to the next), as long as the state stays
      sub-critical (F <= 1) at this displacement: the quasi-static growth, breaking in the run's
      order, would have stopped there. The distance is against that state's load at this
      displacement, the limit's as the run would follow it at a vanishing rate (linear in the
      displacement within a crack state, a sawtooth over the breaks): the run's own where undoing
      its last advance makes the state critical (a crack jump the limit makes as well). One
      solution per advance undone, on one factorisation. Where the limit stops at a
      state before a crack jump the run has made (F > 1 in the jump, <= 1 before it) this stops
      at the jump: the distance then lies between the run's own and the limit's.
    - A check cannot resolve a crack jump of the limit within the *span* [mm] of displacement its
      load was averaged over: where the state the undoing reached is critical within *span* of
      this displacement, the limit leaves it there for the state after it (the last one undone),
      and the distance is the smaller in magnitude against the two. Such a jump is a crack's
      start that the run made a little earlier than its limit (a ring's swing), whose difference
      in displacement the load would turn into a large one (the limit's peak against the run's
      post-peak load).

    - The DEM turns its beams' rotations as they are. The statics are linearised about the
      positions *pos* [m] (N x 3; the bodies' positions now if None), and a stiffness assembled
      on the deformed beam carries its geometric stiffening already: an ELS or FRMM brought to
      rest in its crack state (``rest``) carries close to these statics, and clearly less than
      them times the elastica's factor on top (doc/results.md, "The checks' statics against the
      DEM at rest"). So the static loads are stiffened only for the displacement the positions
      do not carry (``geometric_stiffening`` at this displacement over that at the displacement
      of *pos*, ``displacement_of``: 1 in a run, the elastica's factor for the undeformed
      positions; 1 for tests without an elastica).

    Returns a dict: ``displacement`` [mm], ``load``, ``static`` (the static load of the run's
    crack state), ``reference`` (the load the distance is against) [N], ``failure_index`` (F of
    the run's crack state) [-], ``restored`` (the bonds undone) [-], ``distance`` =
    load / reference - 1 [-] and ``frequency`` (``rayleigh`` of the run's state) [rad/s]; all
    nan where the statics is singular (the broken bonds left the linear lattice a mechanism: its
    strain energy of the 1 mm move comes out <= 0)."""
    d = test.displacement() * 1e3
    pos = statics.positions() if pos is None else pos
    table = statics.bond_table(pos)
    broken, when = run_broken(test, pos)
    k = statics.assemble(table, pos=pos)
    intact = statics.interface_arrays(table, pos)
    solver = statics.UpdatedSolver(test.static_problem(k.shape[0])[0], test.static_mechanism())
    names = np.array([r.name for r in broken["roles"]], dtype=object)[broken["role"]] if len(when) else []
    front = np.array([nm.startswith(tuple(test.front_roles)) for nm in names], bool)
    advance = np.cumsum(front)  # of each break: the crack advances (front breaks) up to it, itself included
    last = int(advance[-1]) if len(advance) else 0
    undoing = lambda j: advance > last - j  # the breaks of the last j crack advances

    def state(j):
        """Statics of the run's crack state with its last *j* crack advances undone: (u, load of the
        1 mm move [N], strain energy [J], F at this displacement)."""
        undone = undoing(j)
        back = statics.selected(broken, undone)
        kk = k + statics.assemble(back, pos=pos) if undone.any() else k
        contacts = run_contacts(test, statics.selected(broken, ~undone))
        u, f, _ = _solve_pressed(test, kk, contacts, np.ones(len(contacts), bool), solver)
        arr = statics.concatenated(intact, statics.interface_arrays(back, pos)) if undone.any() else intact
        index = float(statics.interface_response(arr, u.reshape(-1, 6))["failureIndex"].max()) * d * d \
            if len(arr["id1"]) else 0.0
        return u.reshape(-1, 6), test.static_load(f), 0.5 * u @ f, index

    u, per_mm, energy, index = state(0)
    if not energy > 0:  # K u = f singular: the broken bonds left a mechanism in the linear lattice
        return dict(displacement=d, load=load, static=math.nan, reference=math.nan, failure_index=math.nan,
                    restored=0, distance=math.nan, frequency=math.nan)
    g = geometric_stiffening(test, d) / geometric_stiffening(test, test.displacement_of(pos) * 1e3)
    static = per_mm * d * g
    reference, undone = static / math.sqrt(max(index, 1.0)), 0
    j, after, reached = 1, None, index
    while index < 1 and len(when) and j <= last + int(advance[0] == 0):
        _, back_mm, _, back_index = state(j)
        if back_index > 1:
            break
        after = (reference, undone)
        reference, undone, reached = back_mm * d * g, int(np.count_nonzero(undoing(j))), back_index
        j += 1
    if after is not None and reached * (1 + span / d) ** 2 > 1 and abs(load / after[0] - 1) < abs(load / reference - 1):
        reference, undone = after
    return dict(displacement=d, load=load, static=static, reference=reference, failure_index=index,
                restored=undone, distance=load / reference - 1 if reference else math.nan,
                frequency=rayleigh(u, energy))


#: Factor on the interface's fracture energies while ``rest`` holds the crack state: no bond
#: reaches its failure index then (it falls by this factor), and the energies are restored after.
REST_TOUGHENING = 1e6


def rest(test, damping=0.8, steps=20000, tol=1e-5, max_steps=400000):
    """Bring the DEM scene of *test* to rest in its crack state and return what it carries there:
    the load line stopped where it is, the runners stopped (recorder, controller, checks), no
    interface bond let break (its fracture energies ``REST_TOUGHENING`` times larger while it
    runs; the test's own controllers, the MMB's lever, go on), the particles damped (local
    damping *damping*) over *steps* steps at a time until the
    load changes by less than *tol* of itself over a tenth of them (at most *max_steps*). That is
    the load the lattice carries quasi-statically in that crack state at that displacement, with
    its geometry as the DEM has it (the beams' rotations, the crack faces' contacts): what a
    quasi-static check (``distance``) estimates by linear statics. The scene does not go on as
    the run would (the run's PyRunners stay dead and its load line still): a diagnostic at the
    end of a run. Returns a dict: ``displacement`` [mm], ``load`` [N], ``steps`` [-] and
    ``kinetic`` (the kinetic energy left [J])."""
    from yade import utils
    from yade.wrapper import PyRunner
    if not 0 <= damping < 1:
        raise ValueError(f"rest: damping must be in [0, 1), got {damping!r}")
    if not (steps > 0 and float(steps).is_integer() and max_steps >= steps):
        raise ValueError(f"rest: steps must be a positive integer at most max_steps, got steps={steps!r}, "
                         f"max_steps={max_steps!r}")
    if not tol > 0:
        raise ValueError(f"rest: tol must be positive, got {tol!r}")
    test._change_rate(0.0)  # the load lines stopped (the MMB's lever: its load point's rate)
    own = {c.label for c in test.controllers}  # the test's own (the MMB's lever), which must go on
    for e in O.engines:
        if isinstance(e, PyRunner) and e.label not in own:
            e.dead = True
    roles = [test.lam.roles[name] for name in test.lam.breakable_pairs]
    before = [(r.GIc, r.GIIc) for r in roles]
    integrator = engines.integrator()
    held_damping, start = integrator.damping, O.iter
    try:
        for r in roles:
            r.GIc, r.GIIc = r.GIc * REST_TOUGHENING, r.GIIc * REST_TOUGHENING
        integrator.damping = damping
        load = math.nan
        while O.iter - start < max_steps:
            O.run(int(steps), True)
            last = test.load()
            O.run(max(1, int(steps) // 10), True)
            load = test.load()
            if abs(load - last) <= tol * abs(load):
                break
    finally:
        for r, (gi, gii) in zip(roles, before):
            r.GIc, r.GIIc = gi, gii
        integrator.damping = held_damping
    return dict(displacement=test.displacement() * 1e3, load=load, steps=O.iter - start,
                kinetic=utils.kineticEnergy())


def geometric_stiffening(test, displacement):
    """The factor on a linear static load of *test* at the load-point *displacement* [mm] for
    its beam's geometric stiffening (the test's ``geometric_stiffening``, the elastica: ELS, FRMM),
    which the DEM has and linear statics has not; 1 for a test without one (a DCB's arms turn too
    little) and at no displacement [-]."""
    if not hasattr(test, "geometric_stiffening") or not displacement > 0:
        return 1.0
    return float(test.geometric_stiffening(displacement * 1e-3))


def rayleigh(u, energy):
    """Rayleigh quotient of the displacement field *u* (N x 6 [m, rad]) that stores *energy* [J]:
    omega = sqrt(2 energy / sum(m u^2 + I theta^2)) [rad/s], the frequency of a mode of that shape,
    with the inertia per DOF the integrator gives (``statics.mass_scale``). For the static field of
    the load-point move it is the loading mode's: a structure that follows its static path at
    load-point speed v has kinetic energy K = U (v / (omega delta))^2."""
    mass = np.array([b.state.mass for b in O.bodies])
    inertia = np.array([tuple(b.state.inertia) for b in O.bodies])
    scale = statics.mass_scale()  # x 1 exactly where there is none: the same sums as without
    modal = float(np.sum(mass * np.sum(scale * u[:, :3] ** 2, axis=1)) + np.sum(inertia * u[:, 3:] ** 2))
    return math.sqrt(2 * energy / modal) if modal > 0 else math.inf


def loading_frequency(test):
    """The Rayleigh frequency [rad/s] of *test*'s static loading mode with the bonds broken so far
    (``rayleigh`` of ``opening``): one static solution."""
    u, _, energy = opening(test)
    return rayleigh(u, energy)
