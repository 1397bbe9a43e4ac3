"""A test's DEM run under ``yade.mpy`` (MPI subdomains), its outputs written once by the master.

    scripts/yade-env mpirun -np 3 yade -n -x scripts/dcb_mpi.py    # the master and two workers
    scripts/yade-env yade -n -x scripts/dcb_mpi.py                 # the same run in one process

Every process runs the same script and builds the same scene; ``run`` gives each particle a
subdomain (``decompose``: slabs along x, the specimen's length, of equal work, each particle
weighing half of each of its bonds and its integration, so that a boundary between two subdomains cuts the arms and the
interface once, across their thickness, at the fewest bonds) and ``yade.mpy`` sends the master's scene to the workers. Each worker
integrates its own particles (NewtonIntegrator skips the others) and holds copies of its
neighbours' particles within one bond of its slab (the collider's bounds, widened by
``verletDist``), whose states come after every step (``Exchange``: the C++ messages of mpy's
``Subdomain``, as mpy's own exchange, without its barrier of all processes: neighbours keep each
other in step). The ``ParallelBondEngine`` computes
each bond of which the process holds both particles and integrates one: a bond across two slabs
is computed on both sides from the same states with the same arithmetic, so both sides apply
the same forces and decide its break alike; its energies and its break count on the process of
its first particle. After the split each process keeps only the bonds it computes, each in the
chunk it had in the whole list (``ParallelBondEngine.keepComputed``), and never compacts them
(``compactDropped`` off, in one process too): each particle's force is summed in the same
grouping on every process, and the run equals the one-process run to the last digit. Every
process builds the whole scene first (mpy's split starts from the master's), one process after
the other (``build_in_turn``), so its peak memory is the whole lattice's generation; its run then
holds its share of the bonds and particles (``scripts/bench_mpi.py`` measures both). The master holds no particle: every
*interval* steps the processes sum their shares of the load, the opening, the broken bonds and
the kinetic energy (``Sampler``), and at the end the master gathers the break record and writes
PREFIX.csv, PREFIX-breaks.csv, PREFIX.png and PREFIX-summary.json.

Bodies do not migrate. The lattice's particles move along x by a small fraction of the slab
(the arms bend in z), bonds are never made during a run and new contacts arise only among the
crack faces' contact zone (``contact_zone``: the particles an ELS, FRMM or ENF collider sees),
so the slabs and their copies are fixed at the split: the collider that mpy needs for the
subdomains' bounds is removed after it. The contact zone lies in one slab (``decompose``'s
*together*), and the worker that holds it runs the test's collider and the InteractionLoop (its
contacts and the bonds left to the law) from the second step as the one process does; the DCB
has no InteractionLoop at all (every bond is the engine's). The MMB's lever (a controller)
reads the forces on particles of several workers: they are summed among the workers
(``GatheredForces``). Refused, with a ValueError: controllers that read forces otherwise (no
``forces_z``), the loading controller and the quasi-static checks (both need the whole lattice
in one process), and bonds left as interactions outside the contact zone.
"""
import json
import math
import time

import numpy as np
from yade import O
from yade.wrapper import (Bo1_Sphere_Aabb, InsertionSortCollider, InteractionLoop, NewtonIntegrator,
                          ParallelBondEngine, PyRunner)

from delam import breaks, report, runner

#: the state of this process's run (``Sampler``), for the PyRunner's command
_sampler = None


#: set in the environment of a process started by an MPI launcher: OpenMPI's mpirun, a PMI or
#: PMIx launcher (Slurm's srun --mpi=pmi2 or --mpi=pmix)
LAUNCHED = ("OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK")


def processes():
    """(rank, number of processes) of this process: (0, 1) unless started by an MPI launcher
    (``LAUNCHED``) with more than one process."""
    import os
    if not any(k in os.environ for k in LAUNCHED):
        return 0, 1
    from mpi4py import MPI
    if MPI.COMM_WORLD.Get_size() == 1:
        return 0, 1
    from yade import mpy
    return mpy.rank, mpy.numThreads


def decompose(x, workers, weights=None, together=None):
    """Subdomain (1 .. *workers*) of each particle from its x [m]: *workers* slabs along x of
    equal total *weights* (each particle's work, e.g. its bonds; None: 1 each, equal counts),
    particles at one x in one slab. *together*: (x_lo, x_hi) [m], a range no boundary may cut
    (the crack faces' contact zone): a slab that would end inside it ends past it instead and the
    particles beyond are shared out again among the slabs left."""
    x = np.asarray(x, float)
    w = np.ones_like(x) if weights is None else np.asarray(weights, float)
    if workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    if len(x) < 2 * workers:
        raise ValueError(f"{len(x)} particles cannot make {workers} subdomains")
    if w.shape != x.shape or not np.all(np.isfinite(w)) or np.any(w < 0) or w.sum() <= 0:
        raise ValueError("weights must be one finite, non-negative number per particle, not all zero")
    xs, at = np.unique(x, return_inverse=True)
    per_x, count = np.bincount(at, weights=w), np.bincount(at)
    slab = _slabs(per_x, workers)
    if together is not None:
        inside = (xs >= together[0]) & (xs <= together[1])
        if inside.any() and slab[inside][0] != slab[inside][-1]:
            k, head = slab[inside][0], xs <= together[1]
            slab[head] = np.minimum(slab[head], k)
            if count[~head].sum() < 2 * (workers - k):
                raise ValueError(f"x in [{together[0]:.6g}, {together[1]:.6g}] m must lie in one subdomain, which "
                                 f"leaves too few particles for {workers} subdomains: use fewer processes")
            slab[~head] = k + _slabs(per_x[~head], workers - k)
    return slab[at]


def _slabs(per_x, workers):
    """Slab (1 .. *workers*) of each x of the weights *per_x* (in x order): equal total weights."""
    middle = np.cumsum(per_x) - per_x / 2  # the weight before each x and half its own
    targets = np.arange(1, workers) * per_x.sum() / workers
    return 1 + np.searchsorted(targets, middle, side="right")


def check(test):
    """Raise ValueError if *test* cannot run under mpy (module docstring): its parameter named."""
    p = test.p
    if getattr(p, "control", False):
        raise ValueError("control must be False under MPI: the loading controller needs the whole lattice in one process")
    if getattr(p, "mass_scaling", 1) != 1:
        raise ValueError("mass_scaling must be 1 under MPI: the kinetic energies and frequencies gathered over the "
                         "processes take each body's one mass")
    if test.engine is None:
        raise ValueError("fast_bonds must be True under MPI: the bonds must be the ParallelBondEngine's")
    zone = set(contact_zone(test))
    if any(i.isReal and not (i.id1 in zone and i.id2 in zone) for i in O.interactions):
        raise ValueError("every bond must be the ParallelBondEngine's under MPI (real interactions remain "
                         "outside the crack faces' contact zone)")
    if test.controllers and not hasattr(test, "forces_z"):
        raise ValueError(f"{test.name}: its controllers ({', '.join(c.label for c in test.controllers)}) read "
                         "forces without forces_z, which MPI needs to gather them")
    if test.runners:
        raise ValueError(f"{test.name}: its PyRunners (vtk, slow_from) are not supported under MPI")


def contact_zone(test):
    """Ids of the particles the crack faces' collider sees (bounded: ``DCB._contact_detection``),
    none if the test has no collider (the DCB)."""
    if getattr(test, "collider", None) is None:
        return []
    return [b.id for b in O.bodies if b is not None and b.bounded and not b.isSubdomain]


class Sampler:
    """The run's rows (``runner.COLUMNS``), each summed over the processes' shares: every
    process adds what its own particles and bonds give, the sums are reduced, and every process
    gets the same row (and pauses at the same step at the target)."""

    def __init__(self, test, interval, comm=None, quiet=False, report=20.0):
        self.test, self.interval, self.comm, self.rows, self.own = test, interval, comm, [], None
        self.rank = comm.Get_rank() if comm is not None else 0
        self.quiet, self.report = quiet or self.rank != 0, report  # the master prints progress every *report* s
        self.t0 = self.last_report = time.time()

    def _owned(self, ids):
        """The particles among *ids* that this process integrates."""
        return [i for i in ids if O.bodies[i] is not None and O.bodies[i].subdomain == self.rank]

    def shares(self):
        """This process's share: force on and height of the two load lines (``DCB.load_lines``), their
        counts, kinetic energy of its particles, broken primary and softening bonds it counts."""
        if self.own is None:  # after the split: the particles this process integrates
            t = self.test
            a, b = t.load_lines
            self.own = (self._owned(a), self._owned(b),
                        [b.id for b in O.bodies if b is not None and b.subdomain == self.rank and not b.isSubdomain])
        up, low, mine = self.own
        fz = lambda ids: sum(O.forces.f(i)[2] for i in ids)
        z = lambda ids: sum(O.bodies[i].state.pos[2] for i in ids)
        kinetic = sum(_kinetic(O.bodies[i].state) for i in mine)
        n1, n2 = self.test.broken_counts(engine().breaks)  # this process's copy of the engine (after mpy's split)
        return np.array([fz(up), fz(low), z(up), len(up), z(low), len(low), kinetic, n1, n2], float)

    def sample(self):
        """One row from the summed shares; pause at the target."""
        s = self.shares()
        if self.comm is not None:
            from mpi4py import MPI
            s = _wait(self.comm, lambda out: self.comm.Iallreduce(s, out, op=MPI.SUM), np.empty_like(s))
        t = self.test
        load = t.load_of(s[0], s[1])
        opening = t.gap_of(s[2], s[3], s[4], s[5]) - t.gap0  # DCB._gap of the summed heights
        n1, n2 = s[7], s[8]
        a1, a2 = t.crack_lengths_of(n1, n2)
        self.rows.append((opening * 1e3, load, a1 * 1e3, a2 * 1e3, n1, n2, s[6], math.nan, math.nan, O.time, O.iter,
                          t.rate))
        if not self.quiet and time.time() - self.last_report >= self.report:
            print(runner.progress_line(self.t0, 0.0, opening, t.target, load, a1), flush=True)
            self.last_report = time.time()
        if opening >= t.target:
            O.pause()

    @property
    def table(self):
        """The rows as an array (columns: ``runner.COLUMNS``)."""
        return np.array(self.rows, float).reshape(-1, len(runner.COLUMNS))


def _kinetic(s):
    """Kinetic energy [J] of a particle's State *s*: translation and rotation (diagonal inertia)."""
    w, inertia = s.angVel, s.inertia
    return 0.5 * s.mass * s.vel.squaredNorm() + 0.5 * sum(inertia[k] * w[k] ** 2 for k in range(3))


def engine():
    """The scene's ``ParallelBondEngine`` (after mpy's split, the process's own copy)."""
    return next(e for e in O.engines if isinstance(e, ParallelBondEngine))


def _wait(comm, start, out):
    """Start a non-blocking collective (*start(out)*) and wait for it: the master, which holds no
    particle, polls and sleeps (its core goes to a worker's), a worker waits in MPI. Returns *out*."""
    request = start(out)
    if comm.Get_rank() == 0:
        nap = 1e-4
        while not request.Test():  # waking seldom: on a shared core each wake takes a worker's time
            time.sleep(nap)
            nap = min(2 * nap, 1e-2)
    else:
        request.Wait()
    return out


class Exchange:
    """The states of the copies, after every step: each worker sends its particles' states to the
    neighbours that copy them and takes theirs (``Subdomain``'s own C++ messages, as mpy's
    ``sendRecvStates``), without mpy's barrier of all processes after it. Neighbours wait for each
    other's states, which keeps them in step; the master, which needs no state, does nothing and
    meets the workers at the samples (``Sampler``). Time spent here: ``seconds``."""

    def __init__(self, rank):
        sd = O.subD
        near = [k for k in sd.intersections[rank] if k not in (0, rank)] if rank else []
        self.sources = [k for k in near if len(sd.mirrorIntersections[k])]  # the copies here are theirs
        self.targets = [k for k in near if len(sd.intersections[k])]  # they copy particles of this one
        self.seconds = 0.0

    def __call__(self):
        t0 = time.perf_counter()
        sd = O.subD
        for k in self.sources:
            sd.mpiIrecvStates(k)
        for k in self.targets:
            sd.mpiSendStates(k)
        for k in self.sources:
            sd.mpiWaitReceived(k)
            sd.setStateValuesFromBuffer(k)
        self.seconds += time.perf_counter() - t0


class GatheredForces:
    """A test's ``forces_z`` under MPI, for its controllers (the MMB's lever): the z forces [N]
    on the particles *ids*, each taken on the worker that integrates it and summed among the
    workers (*comm*, the master left out) with zeros from the others, which is exact: every
    worker gets the one-process list and sums it in the same order."""

    def __init__(self, comm, rank, ids):
        self.comm, self.ids = comm, list(ids)
        self.own = [k for k, i in enumerate(self.ids) if O.bodies[i] is not None and O.bodies[i].subdomain == rank]
        self.mine, self.all = np.zeros(len(self.ids)), np.zeros(len(self.ids))

    def __call__(self, ids):
        if list(ids) != self.ids:
            raise ValueError(f"forces_z: set at the split for {len(self.ids)} particles, asked for others")
        from mpi4py import MPI
        f = O.forces
        for k in self.own:
            self.mine[k] = f.f(self.ids[k], True)[2]
        self.comm.Allreduce(self.mine, self.all, op=MPI.SUM)
        return self.all.tolist()


#: this process's ``Exchange`` (after the split)
_exchange = None


def _exchange_states():
    """The PyRunner's call after NewtonIntegrator: this process's ``Exchange``."""
    _exchange()


def _sample():
    """The PyRunner's call: this process's ``Sampler``."""
    _sampler.sample()


def build_in_turn(make):
    """*make()* on every process, one process after the other: each builds the same scene (mpy
    sends the master's to the workers), and a lattice's generation peaks at several times the
    memory its run needs (doc/benchmarks.md), so the processes' peaks do not coincide."""
    rank, size = processes()
    if size == 1:
        return make()
    from yade import mpy
    made = None
    for turn in range(size):
        if turn == rank:
            made = make()
            runner.trim_memory()  # what the generation freed goes back before the next process builds
        mpy.comm.barrier()
    return made


def prepare(test, interval=None, quiet=False):
    """The engines of *test*'s run under mpy (or in one process): checks, the subdomains
    (``decompose``, the crack faces' contact zone in one), the collider mpy needs for the split,
    the ``Sampler`` and its PyRunner. Returns (comm or None, each particle's subdomain)."""
    global _sampler, _zone
    check(test)
    # mpy finds the integrator by its class's name: NewtonIntegrator itself, in one process alike (the same arithmetic)
    O.engines = [_newton(e) if isinstance(e, NewtonIntegrator) else e for e in O.engines]
    rank, size = processes()
    interval = interval or test.p.interval
    _zone = contact_zone(test)
    if not _zone:  # every bond is the engine's and no contact is ever made
        O.engines = [e for e in O.engines if not isinstance(e, InteractionLoop)]
    comm, sub = None, np.zeros(len(O.bodies), int)
    if size > 1:
        from yade import mpy
        comm = mpy.comm
        e = engine()
        x = np.array([b.state.pos[0] for b in O.bodies])
        # a particle's work: half of each of its bonds, and its integration, weighed as two bonds (from the
        # engine's and NewtonIntegrator's shares of a step, doc/benchmarks.md)
        ends = np.bincount(np.concatenate([e.id1, e.id2]).astype(int), minlength=len(O.bodies))
        sub = decompose(x, size - 1, weights=ends / 2 + 2,
                        together=(x[_zone].min(), x[_zone].max()) if _zone else None)
        for b, k in zip(O.bodies, sub):
            b.subdomain = int(k)
            b.bounded = True  # mpy's collider finds each subdomain's extent from every particle's bounds
        r = min(b.shape.radius for b in O.bodies)
        # mpy finds a subdomain's neighbours by the collider's bounds: within one bond of a slab
        O.engines = O.engines[:1] + [InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=0.5 * r,
                                                           label=MPY_COLLIDER)] + O.engines[1:]
        mpy.VERBOSE_OUTPUT, mpy.ACCUMULATE_FORCES, mpy.ERASE_REMOTE_MASTER = False, False, True
    engine().compactDropped = False  # every process keeps the one-process chunks (ParallelBondEngine.compactDropped)
    # the split's step applies no force, in one process alike: mpy makes the copies during it, after the bond
    # engine has run (a worker would miss its crossing bonds' forces), its collider sees every particle, and a
    # controller would read only this worker's forces (NewtonIntegrator runs: mpy needs it)
    for e in _physics(test):
        e.dead = True
        if isinstance(e, InteractionLoop):
            # the collider may find a worker's new contacts in another order than the one process's (ties in its
            # sort): the loop goes through them sorted by ids, in one process too, so each sum has one order
            e.loopOnSortedInteractions = True
    _sampler = Sampler(test, interval, comm, quiet)
    O.engines = O.engines + [PyRunner(command="import delam.mpi; delam.mpi._sample()", iterPeriod=interval,
                                      label="delamMpiSampler")]
    return comm, sub


def _newton(integrator):
    """A NewtonIntegrator with *integrator*'s attributes (*integrator* itself if it is one)."""
    if type(integrator) is NewtonIntegrator:
        return integrator
    keep = {k: v for k, v in integrator.dict().items() if k in NewtonIntegrator().dict()}
    return NewtonIntegrator(**keep)


#: label of the collider ``prepare`` adds for mpy's split
MPY_COLLIDER = "delamMpyCollider"
#: ids of the crack faces' contact zone (``contact_zone``) at ``prepare``
_zone = []


def _is_contact_engine(e):
    """Whether engine *e* is the crack faces' collider or the InteractionLoop (not mpy's collider)."""
    return isinstance(e, InteractionLoop) or (isinstance(e, InsertionSortCollider) and e.label != MPY_COLLIDER)


def _contact_engines():
    """The crack faces' collider and the InteractionLoop, if the scene has them."""
    return [e for e in O.engines if _is_contact_engine(e)]


def _controllers(test):
    """The PyRunners of *test*'s controllers in O.engines (the MMB's lever)."""
    labels = {c.label for c in test.controllers}
    return [e for e in O.engines if isinstance(e, PyRunner) and e.label in labels]


def _physics(test):
    """The engines that give the particles forces: the bond engine, the crack faces' collider and
    the InteractionLoop, and *test*'s controllers."""
    return [e for e in O.engines if isinstance(e, ParallelBondEngine)] + _contact_engines() + _controllers(test)


def split(comm, test):
    """The first step, and with it mpy's split (the master's scene to the workers, each
    subdomain's copies of its neighbours' particles); then mpy's collider and the potential
    contacts it made go (bodies do not migrate) and each process keeps only the bonds it
    computes (``ParallelBondEngine.keepComputed``, their chunks as before). The crack faces'
    collider and the InteractionLoop, which sat out the first step, run from the second on the
    worker that holds the contact zone (in one process: in it), its particles bounded as before,
    and go elsewhere; *test*'s controllers, which sat it out too, run from the second step on the
    workers, reading their forces through ``GatheredForces``. *test* is pointed at the new
    scene's bond engine (a worker's scene is the master's, sent at the split), so that the one it
    built and all its bonds are freed. Returns how many bonds this process dropped."""
    if comm is None:
        O.run(1, True)
        for e in _physics(test):
            e.dead = False
        return 0
    global _exchange
    from yade import mpy
    mpy.mpirun(1)
    O.engines = [e for e in O.engines if e.label != MPY_COLLIDER]
    O.interactions.eraseNonReal()
    rank = comm.Get_rank()
    holds = bool(_zone) and O.bodies[_zone[0]] is not None and O.bodies[_zone[0]].subdomain == rank
    zone = set(_zone) if holds else set()
    for b in O.bodies:  # bounds as before the split: the zone's for its collider, none elsewhere (NewtonIntegrator
        if b is not None:  # would trigger the collider by a bound left behind)
            b.bounded, b.bound = b.id in zone, None
    if holds:
        # mpy's redirection (loops over the bodies present) keeps the collider's lists short and it then finds no
        # contact: off here (setting enableRedirection False clears it), NewtonIntegrator still moves only this
        # subdomain's particles
        O.bodies.enableRedirection = False
        O.bodies.enableRedirection = True
    else:
        O.engines = [e for e in O.engines if not _is_contact_engine(e)]
    _exchange = Exchange(rank)
    if test.controllers:  # a lever: its forces gathered among the workers, the master without it
        from mpi4py import MPI
        workers = comm.Split(1 if rank else MPI.UNDEFINED, rank)
        if rank:
            test.forces_z = GatheredForces(workers, rank, test.loaded)
        else:
            drop = {e.label for e in _controllers(test)}
            O.engines = [e for e in O.engines if e.label not in drop]
    for e in _physics(test):  # what this process kept of them, from the second step on
        e.dead = False
    for e in O.engines:  # mpy's runners with nothing to do (no collider, no forces to the master), and its exchange ours
        if isinstance(e, PyRunner) and e.label in ("collisionChecker", "isendRecvForcesRunner", "waitForcesRunner"):
            e.dead = True
        if isinstance(e, PyRunner) and e.label == "sendRecvStatesRunner":
            e.command = "import delam.mpi; delam.mpi._exchange_states()"
    test.engine = engine()
    dropped = engine().keepComputed()
    runner.trim_memory()
    return dropped


def run(test, prefix, interval=None, quiet=False):
    """Run *test* (built from its parameters) to its target under mpy if launched by mpirun with
    a master and at least one worker, else in this process, the same engines either way; the
    master (or the single process) writes PREFIX.csv, PREFIX-breaks.csv, PREFIX.png and
    PREFIX-summary.json. Returns (table, summary) on the master, (None, None) on a worker."""
    rank, size = processes()
    comm, sub = prepare(test, interval, quiet)
    e = engine()
    crossing = int(np.count_nonzero(sub[np.asarray(e.id1)] != sub[np.asarray(e.id2)]))  # bonds computed on two sides
    steps = int(2 * test.steps) + _sampler.interval
    t0 = time.time()
    split(comm, test)
    held = [len(engine().id1)]  # the bonds this process keeps (keepComputed)
    try:
        O.run(steps - 1, True)
    except Exception:
        if comm is None:
            raise
        import traceback
        traceback.print_exc()
        comm.Abort(1)  # the others would wait for this process's messages for ever
    wall = time.time() - t0
    record = breaks.break_record(engine())
    if comm is not None:
        held = comm.gather(held[0], root=0)
        parts = comm.gather(record, root=0)
        if rank != 0:
            return None, None
        record = breaks.sorted_record({k: np.concatenate([p[k] for p in parts]) for k in record})
    table = _sampler.table
    runner.write_table(table, prefix + ".csv")
    breaks.write_record(record, prefix + "-breaks.csv")
    report.plot(test, table, prefix + ".png")
    ids = record["ids"]
    period = report.ring_period(table)
    load = report.averaged(table[:, 1], period)
    s = dict(report.against_cbt(test, table[:, 0], load, period), wall=wall, steps=O.iter,
             start_static_peak_error=report.start_against_static(test, table[:, 0], load, period),
             processes=size, particles=test.lam.n_particles, bonds=test.lam.n_bonds, breaks=int(len(ids)),
             crossing_bonds=crossing, crossing_breaks=int(np.count_nonzero(sub[ids[:, 0]] != sub[ids[:, 1]])),
             bonds_held=held)
    runner.write_summary(s, prefix + "-summary.json")
    if not quiet:
        print(f"{test.name} under MPI ({size} processes): peak {s['peak_load']:.2f} N at {s['peak_displacement']:.2f} mm "
              f"(CBT {100 * s['peak_load_error']:+.1f}%), {s['breaks']} breaks, {s['steps']} steps, wall {wall:.0f} s"
              + report.start_text(s) + report.start_warning(dict(s, tolerance=getattr(test.p, "tolerance", None),
                                                                 controlled=getattr(test.p, "control", False))))
    return table, s
