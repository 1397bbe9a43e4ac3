"""Engine lists for bonded scenes, and the checks the C++ law cannot raise mid-loop."""

from yade import O
from yade.wrapper import (ForceResetter, Ig2_Sphere_Sphere_ScGeom, Ig2_Sphere_Sphere_ScGeom6D,
                          InteractionLoop, Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys,
                          Law2_ScGeom_ParallelBondPhys_Brittle, NewtonIntegrator, ParallelBondEngine)


def bond_engines(bond_role=None, moments=False, damping=0.0, record_breaks=False):
    """Return (engines, ip2, law) for a scene of parallel bonds.

    The geometry functor has ``avoidGranularRatcheting=False``: bonds need the relative
    velocity at the contact point. ``moments`` selects ``Ig2_Sphere_Sphere_ScGeom6D``
    (needed by roles with moments; costs the relative rotations otherwise).
    ``damping`` is NewtonIntegrator's local damping [-].
    """
    ig2_class = Ig2_Sphere_Sphere_ScGeom6D if moments else Ig2_Sphere_Sphere_ScGeom
    ip2 = Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys(bondRole=bond_role)
    law = Law2_ScGeom_ParallelBondPhys_Brittle(recordBreaks=record_breaks)
    engines = [ForceResetter(),
               InteractionLoop([ig2_class(avoidGranularRatcheting=False)], [ip2], [law]),
               NewtonIntegrator(damping=damping)]
    return engines, ip2, law


def check_engines(engines=None, roles=()):
    """Raise ValueError if an engine list would give parallel bonds wrong kinematics.

    An exception cannot leave the parallel interaction loop, so the checks that need
    the whole scene are made here, before running: every ``Ig2_Sphere_Sphere_ScGeom``
    (or 6D) beside ``Law2_ScGeom_ParallelBondPhys_Brittle`` must have
    ``avoidGranularRatcheting=False``, and where any of *roles* (``ParallelBondRole``) has
    moments the geometry must be ``Ig2_Sphere_Sphere_ScGeom6D``.
    """
    for engine in engines if engines is not None else O.engines:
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
    """Move the scene's intact bonds into a ``ParallelBondEngine`` (one loop over contiguous
    arrays, the same physics as the law functor) and return the engine.

    The engine goes right after ``ForceResetter`` (it is reused if O.engines has one). It shares
    the break record and ``recordBreaks`` of *law* (a ``Law2_ScGeom_ParallelBondPhys_Brittle``,
    found in O.engines if None). Bonds a collider of the scene could see stay with the law
    unless *all* (see ``ParallelBondEngine.adopt``). ``delam.statics`` sees bonds of both kinds.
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
        O.engines = engines[:at] + [engine] + engines[at:]
    engine.breaks, engine.recordBreaks = law.breaks, law.recordBreaks
    engine.adopt(all)
    return engine
