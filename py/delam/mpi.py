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
(the arms bend in z), bonds are never made during a run and the DCB's crack faces open, so the
slabs and their copies are fixed at the split: the collider that mpy needs for the subdomains'
bounds is removed after it, and no contact between particles is ever created (the
InteractionLoop is left out; every bond is the engine's). Refused, with a ValueError: tests with
crack faces that touch (their own collider: ELS, FRMM, ENF, MMB), the loading controller and the
quasi-static checks (both need the whole lattice in one process), and bonds left as
interactions.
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


def decompose(x, workers, weights=None):
    """Subdomain (1 .. *workers*) of each particle from its x [m]: *workers* slabs along x of
    equal total *weights* (each particle's work, e.g. its bonds; None: 1 each, equal counts),
    particles at one x in one slab."""
    x = np.asarray(x, float)
    w = np.ones_like(x) if weights is None else np.asarray(weights, float)
    if workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    if len(x) < 2 * workers:
        raise ValueError(f"{len(x)} particles cannot make {workers} subdomains")
    if w.shape != x.shape or not np.all(np.isfinite(w)) or np.any(w < 0) or w.sum() <= 0:
        raise ValueError("weights must be one finite, non-negative number per particle, not all zero")
    _, at = np.unique(x, return_inverse=True)
    per_x = np.bincount(at, weights=w)
    middle = np.cumsum(per_x) - per_x / 2  # the weight before each x and half its own
    targets = np.arange(1, workers) * per_x.sum() / workers
    return (1 + np.searchsorted(targets, middle, side="right"))[at]


def check(test):
    """Raise ValueError if *test* cannot run under mpy (module docstring): its parameter named."""
    p = test.p
    if getattr(test, "collider", None) is not None:
        raise ValueError(f"{test.name}: crack faces that touch (a collider) are not supported under MPI; the DCB's open")
    if getattr(p, "control", False):
        raise ValueError("control must be False under MPI: the loading controller needs the whole lattice in one process")
    if test.engine is None:
        raise ValueError("fast_bonds must be True under MPI: the bonds must be the ParallelBondEngine's")
    if any(i.isReal for i in O.interactions):
        raise ValueError("every bond must be the ParallelBondEngine's under MPI (real interactions remain)")
    if test.runners or test.controllers:
        raise ValueError(f"{test.name}: its PyRunners (vtk, slow_from) are not supported under MPI")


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
        """This process's share: force on and height of the upper and lower load lines, their
        counts, kinetic energy of its particles, broken primary and softening bonds it counts."""
        if self.own is None:  # after the split: the particles this process integrates
            t = self.test
            self.own = (self._owned(t.upper), self._owned(t.lower),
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
        opening = s[2] / s[3] - s[4] / s[5] - t.gap0  # DCB._gap of the summed heights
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
    (``decompose``), the collider mpy needs for the split, the ``Sampler`` and its PyRunner.
    Returns (comm or None, each particle's subdomain)."""
    global _sampler
    check(test)
    rank, size = processes()
    interval = interval or test.p.interval
    O.engines = [e for e in O.engines if not isinstance(e, InteractionLoop)]  # every bond is the engine's
    comm, sub = None, np.zeros(len(O.bodies), int)
    if size > 1:
        from yade import mpy
        comm = mpy.comm
        e = engine()
        # a particle's work: half of each of its bonds, and its integration, weighed as two bonds (from the
        # engine's and NewtonIntegrator's shares of a step, doc/benchmarks.md)
        ends = np.bincount(np.concatenate([e.id1, e.id2]).astype(int), minlength=len(O.bodies))
        sub = decompose([b.state.pos[0] for b in O.bodies], size - 1, weights=ends / 2 + 2)
        for b, k in zip(O.bodies, sub):
            b.subdomain = int(k)
        r = min(b.shape.radius for b in O.bodies)
        # mpy finds a subdomain's neighbours by the collider's bounds: within one bond of a slab
        O.engines = O.engines[:1] + [InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=0.5 * r)] + O.engines[1:]
        mpy.VERBOSE_OUTPUT, mpy.ACCUMULATE_FORCES, mpy.ERASE_REMOTE_MASTER = False, False, True
    engine().compactDropped = False  # every process keeps the one-process chunks (ParallelBondEngine.compactDropped)
    _sampler = Sampler(test, interval, comm, quiet)
    O.engines = O.engines + [PyRunner(command="import delam.mpi; delam.mpi._sample()", iterPeriod=interval,
                                      label="delamMpiSampler")]
    return comm, sub


def split(comm, test=None):
    """The first step, and with it mpy's split (the master's scene to the workers, each
    subdomain's copies of its neighbours' particles); then the collider goes (bodies do not
    migrate) and each process keeps only the bonds it computes
    (``ParallelBondEngine.keepComputed``, their chunks as before). In one process: the first
    step. *test*: pointed at the new scene's bond engine (a worker's scene is the master's, sent
    at the split), so that the one it built and all its bonds are freed. Returns how many bonds
    this process dropped."""
    if comm is None:
        O.run(1, True)
        return 0
    global _exchange
    from yade import mpy
    mpy.mpirun(1)
    O.engines = [e for e in O.engines if not isinstance(e, InsertionSortCollider)]  # bodies do not migrate
    _exchange = Exchange(comm.Get_rank())
    for e in O.engines:  # mpy's runners with nothing to do (no collider, no forces to the master), and its exchange ours
        if isinstance(e, PyRunner) and e.label in ("collisionChecker", "isendRecvForcesRunner", "waitForcesRunner"):
            e.dead = True
        if isinstance(e, PyRunner) and e.label == "sendRecvStatesRunner":
            e.command = "import delam.mpi; delam.mpi._exchange_states()"
    if test is not None:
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
    O.run(steps - 1, True)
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
    s = dict(report.against_cbt(test, table[:, 0], report.smoothed(table[:, 1])), wall=wall, steps=O.iter,
             processes=size, particles=test.lam.n_particles, bonds=test.lam.n_bonds, breaks=int(len(ids)),
             crossing_bonds=crossing, crossing_breaks=int(np.count_nonzero(sub[ids[:, 0]] != sub[ids[:, 1]])),
             bonds_held=held)
    runner.write_summary(s, prefix + "-summary.json")
    if not quiet:
        print(f"{test.name} under MPI ({size} processes): peak {s['peak_load']:.2f} N at {s['peak_displacement']:.2f} mm "
              f"(CBT {100 * s['peak_load_error']:+.1f}%), {s['breaks']} breaks, {s['steps']} steps, wall {wall:.0f} s")
    return table, s
