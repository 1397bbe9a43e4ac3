"""The engine list of a bonded scene: the one place that builds ``O.engines``, and its checks.

A scene of parallel bonds runs, in this order: ``ForceResetter``, the ``ParallelBondEngine``
(when the bonds are held by it), a collider (when crack faces can meet), the
``InteractionLoop`` with the bond law, the scene's controllers (PyRunners that set a load line's
velocities from the forces), the integrator (``LatticeIntegrator``, NewtonIntegrator's leap-frog in one
flat loop) and the scene's other ``PyRunner``s.
``install`` builds that list from what the scene needs and checks it (``check_engines``) before
it is set; nothing else in the package edits ``O.engines`` (``fast_bonds`` is for scenes whose
engine list a user wrote by hand).

PyRunner commands are strings that YADE runs in its ``__main__`` namespace. ``runner`` gives
each one a name in a registry of this module and a command that calls that name, so that a
scene's methods are called without putting objects into ``builtins``. ``call`` times each
callable (``timed``), so that a run can tell where its wall time went (``timed_parts``,
``delam.runner.wall_parts``).
"""

import contextlib
import time

from yade import O
from yade.wrapper import (ForceResetter, Ig2_Sphere_Sphere_ScGeom, Ig2_Sphere_Sphere_ScGeom6D,
                          InteractionLoop, Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys,
                          LatticeIntegrator, Law2_ScGeom_ParallelBondPhys_Brittle, ParallelBondEngine,
                          PyRunner)

#: Callables of the PyRunners made by ``runner``, by label.
_CALLBACKS = {}

#: Wall time [s] of each part of a run timed by ``timed`` since ``reset_wall``, by name, less the
#: parts timed inside it (a check inside the recorder's call counts as the check's).
WALL = {}
#: How many times each part was timed since ``reset_wall`` [-].
CALLS = {}
_inner = []  # per open ``timed`` block: [its start (perf_counter) [s], the blocks timed inside it so far [s]]


class timed(contextlib.ContextDecorator):
    """Add the wall time of a ``with`` block (or of each call of a function it decorates) to
    ``WALL[name]`` (and one to ``CALLS[name]``), less the time of the blocks timed inside it,
    which count under their own names. A class, not a generator: ``call`` runs it around every
    PyRunner's call, some of them every step (an MMB's lever)."""

    __slots__ = ("name",)

    def __init__(self, name):
        self.name = name

    def __enter__(self):
        _inner.append([time.perf_counter(), 0.0])
        return self

    def __exit__(self, *exc):
        t0, inside = _inner.pop()
        total = time.perf_counter() - t0
        WALL[self.name] = WALL.get(self.name, 0.0) + total - inside
        CALLS[self.name] = CALLS.get(self.name, 0) + 1
        if _inner:
            _inner[-1][1] += total
        return False


def reset_wall():
    """Start ``WALL`` and ``CALLS`` afresh (at a run's start)."""
    WALL.clear()
    CALLS.clear()


def timed_parts():
    """(``WALL``, ``CALLS``) as copies: the parts a run timed since ``reset_wall``."""
    return dict(WALL), dict(CALLS)


def bond_loop(bond_role=None, moments=False, record_breaks=False):
    """Return (InteractionLoop, Ip2, Law2) for parallel bonds.

    The geometry functor has ``avoidGranularRatcheting=False``: bonds need the relative velocity
    at the contact point. ``moments`` selects ``Ig2_Sphere_Sphere_ScGeom6D`` (needed by roles with
    moments; it costs the relative rotations otherwise). ``bond_role`` is the
    ``ParallelBondRole`` that new interactions get (None: they are crack-face contacts).
    """
    ig2_class = Ig2_Sphere_Sphere_ScGeom6D if moments else Ig2_Sphere_Sphere_ScGeom
    ip2 = Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys(bondRole=bond_role)
    law = Law2_ScGeom_ParallelBondPhys_Brittle(recordBreaks=record_breaks)
    return InteractionLoop([ig2_class(avoidGranularRatcheting=False)], [ip2], [law]), ip2, law


def law_of(loop):
    """The ``Law2_ScGeom_ParallelBondPhys_Brittle`` of an InteractionLoop (ValueError if none)."""
    laws = [f for f in loop.lawDispatcher.functors if isinstance(f, Law2_ScGeom_ParallelBondPhys_Brittle)]
    if not laws:
        raise ValueError("loop: the InteractionLoop has no Law2_ScGeom_ParallelBondPhys_Brittle")
    return laws[0]


def runner(func, period, label, real_period=None):
    """A ``PyRunner`` that calls *func* () every *period* steps (or, with *period* None, every
    *real_period* seconds of wall time); *label* (a Python identifier) names it in the registry
    and in YADE (a later runner of the same label replaces it)."""
    if not label.isidentifier():
        raise ValueError(f"label must be a Python identifier, got {label!r}")
    _CALLBACKS[label] = func
    command = f"from delam.engines import call as _delam_call; _delam_call({label!r})"
    if period is None:
        if not (isinstance(real_period, (int, float)) and real_period > 0):
            raise ValueError(f"real_period must be a number of seconds > 0, got {real_period!r}")
        return PyRunner(realPeriod=real_period, label=label, command=command)
    if not (isinstance(period, int) and period >= 1):
        raise ValueError(f"period must be an integer >= 1, got {period!r}")
    return PyRunner(iterPeriod=period, label=label, command=command)


def call(label):
    """Call the registered callable of the PyRunner *label* (the command ``runner`` writes), timed
    under its label (``timed``)."""
    with timed(label):
        _CALLBACKS[label]()


def install(loop, damping=0.0, bond_engine=None, collider=None, runners=(), roles=(), controllers=(),
            mass_scale=(1, 1, 1)):
    """Set ``O.engines`` for a bonded scene and return its ``ParallelBondEngine`` (or None).

    *loop*: the InteractionLoop of the bond law (``bond_loop``). *damping*: the integrator's
    local damping [-] (``LatticeIntegrator``, labelled ``newton``). *bond_engine*: a ``ParallelBondEngine``, or True for a new one, that takes
    the scene's intact bonds (``ParallelBondEngine.adopt``; it shares the law's break record and
    ``recordBreaks``), None to leave every bond an interaction. *collider*: a collider for
    crack-face contacts, or None. *runners*: PyRunners (``runner``), run last in their order.
    *controllers*: PyRunners that set held DOFs' velocities from the step's forces (a loading
    lever), run right before NewtonIntegrator so that it moves them by this step's velocities.
    *mass_scale*: the integrator's translational inertia per global axis, a multiple of each mass
    (``LatticeIntegrator.massScale``; selective mass scaling, ``DCBParams.mass_scaling``).
    The list is checked by ``check_engines`` before it is set.
    """
    law = law_of(loop)
    if bond_engine is True:
        bond_engine = ParallelBondEngine(label="parallelBonds")
    if bond_engine is not None:
        bond_engine.breaks, bond_engine.recordBreaks = law.breaks, law.recordBreaks
    engines = ([ForceResetter()] + ([bond_engine] if bond_engine is not None else []) +
               ([collider] if collider is not None else []) +
               [loop] + list(controllers) +
               [LatticeIntegrator(damping=damping, massScale=tuple(mass_scale), label="newton")] + list(runners))
    check_engines(engines, roles)
    # With the bonds in the engine and no collider, the loop is left nothing (but what a user adds):
    # on one thread it spares each step a parallel region with nothing in it.
    loop.ompThreads = 1 if bond_engine is not None and collider is None else -1
    O.engines = engines
    if bond_engine is not None:
        bond_engine.adopt()  # after the collider is in place: bonds it could see stay interactions
    return bond_engine


def integrator(required=True):
    """The scene's ``LatticeIntegrator`` (labelled ``newton`` by ``install``); without one, a
    RuntimeError if *required*, else None."""
    found = next((e for e in O.engines if isinstance(e, LatticeIntegrator)), None)
    if found is None and required:
        raise RuntimeError("O.engines has no LatticeIntegrator (delam.engines.install sets one)")
    return found


def engine_roles(engines=None):
    """The ``ParallelBondRole`` objects held by the ``ParallelBondEngine``s of *engines*
    (O.engines if None); the roles of bonds that are interactions are the scene's to give."""
    return [r for e in (engines if engines is not None else O.engines) if isinstance(e, ParallelBondEngine)
            for r in e.roles]


def check_engines(engines=None, roles=None):
    """Raise ValueError if an engine list would give parallel bonds wrong kinematics.

    An exception cannot leave the parallel interaction loop, so the checks that need the whole
    scene are made here, before running (``install`` and ``delam.runner.run`` call it): every
    ``Ig2_Sphere_Sphere_ScGeom`` (or 6D) beside ``Law2_ScGeom_ParallelBondPhys_Brittle`` must have
    ``avoidGranularRatcheting=False``, and where any of *roles* (``ParallelBondRole``; those of
    the list's bond engines if None) has moments the geometry must be ``Ig2_Sphere_Sphere_ScGeom6D``.
    """
    engines = list(engines if engines is not None else O.engines)
    roles = engine_roles(engines) if roles is None else roles
    for engine in engines:
        if not isinstance(engine, InteractionLoop):
            continue
        if not any(isinstance(f, Law2_ScGeom_ParallelBondPhys_Brittle) for f in engine.lawDispatcher.functors):
            continue
        for f in engine.geomDispatcher.functors:
            if isinstance(f, Ig2_Sphere_Sphere_ScGeom) and f.avoidGranularRatcheting:
                raise ValueError(f"{type(f).__name__}.avoidGranularRatcheting must be False for parallel bonds "
                                 "(it scales the shear increment of a bond of length L by (R1+R2)/L)")
            for r in roles:
                if r.moments and isinstance(f, Ig2_Sphere_Sphere_ScGeom) and \
                        not isinstance(f, Ig2_Sphere_Sphere_ScGeom6D):
                    raise ValueError(f"ParallelBondRole '{r.name}' has moments: the geometry functor must be "
                                     "Ig2_Sphere_Sphere_ScGeom6D, not Ig2_Sphere_Sphere_ScGeom")


def fast_bonds(law=None, all=False):
    """For a scene whose engine list was written by hand: move its intact bonds into a
    ``ParallelBondEngine`` (one loop over contiguous arrays, the same physics as the law functor)
    and return the engine.

    The engine goes right after ``ForceResetter`` (it is reused if O.engines has one). It shares
    the break record and ``recordBreaks`` of *law* (a ``Law2_ScGeom_ParallelBondPhys_Brittle``,
    found in O.engines if None). Bonds a collider of the scene could see stay with the law
    unless *all* (see ``ParallelBondEngine.adopt``). ``delam.statics`` sees bonds of both kinds.
    Scenes built by this package get their engine from ``install``.
    """
    if law is None:
        laws = [f for e in O.engines if isinstance(e, InteractionLoop) for f in e.lawDispatcher.functors
                if isinstance(f, Law2_ScGeom_ParallelBondPhys_Brittle)]
        if not laws:
            raise ValueError("law: O.engines has no Law2_ScGeom_ParallelBondPhys_Brittle")
        law = laws[0]
    engines = list(O.engines)
    found = [e for e in engines if isinstance(e, ParallelBondEngine)]
    if found:
        engine = found[0]
    else:
        engine = ParallelBondEngine(label="parallelBonds")
        at = next((k + 1 for k, e in enumerate(engines) if isinstance(e, ForceResetter)), 0)
        engines.insert(at, engine)
        check_engines(engines)
        O.engines = engines
    engine.breaks, engine.recordBreaks = law.breaks, law.recordBreaks
    engine.adopt(all)
    return engine
