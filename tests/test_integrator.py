"""LatticeIntegrator against NewtonIntegrator, whose leap-frog it runs in one flat loop: the same
motion to rounding (translation, local damping, blocked DOFs, gravity, rotation, energies), and
NewtonIntegrator's own loop where the fast one does not apply."""
import numpy as np
import pytest
from yade import O
from yade.wrapper import LatticeIntegrator, NewtonIntegrator

from delam import dcb

D = 1.08e-3 / 2  # the paper's particle diameter for 3 layers per arm over 2h = 3.24 mm


def small_dcb(cls, steps, damping=0.0, before=None, **integrator):
    """A small DCB (its load lines have blocked DOFs) integrated by *cls* for *steps* steps, with
    energy tracking; *before* (a callable) runs before the first step. Returns positions,
    velocities, angular velocities, orientations, energies and the integrator."""
    O.reset()
    p = dcb.params("paper", layers=2, model_width=2 * D, length=0.03, a0=0.01, rate=1.0, damping=damping,
                   interval=100)
    dcb.DCB(p)
    k = next(i for i, e in enumerate(O.engines) if isinstance(e, NewtonIntegrator))
    engines = list(O.engines)
    engines[k] = cls(damping=damping, label="newton", **integrator)
    O.engines = engines
    O.trackEnergy = True
    if before:
        before()
    O.run(steps, True)
    states = [b.state for b in O.bodies]
    arrays = [np.array([tuple(getattr(s, a)) for s in states]) for a in ("pos", "vel", "angVel", "ori")]
    return arrays + [dict(O.energy.items()), engines[k]]


def _agree(ref, got, rel):
    """Each array of *got* within *rel* of the largest entry of *ref*'s, and the energies within *rel*."""
    for a, b in zip(ref[:4], got[:4]):
        assert np.abs(b - a).max() <= rel * np.abs(a).max()
    assert set(ref[4]) == set(got[4])
    for name, value in ref[4].items():
        assert got[4][name] == pytest.approx(value, rel=rel, abs=1e-30)


def test_the_lattice_integrator_moves_as_newton_undamped_with_gravity():
    """Undamped, gravity damped or not: 200 steps of a loaded DCB agree to rounding, the kinetic
    energy and gravity's work included; no step fell back. (The lattice's rotations amplify a
    difference of rounding, here the rotation increment's series, over longer runs even undamped:
    doc/benchmarks.md, "The lattice integrator": by 300 steps it grows past 1e-10, from rounding's
    size at 200.)"""
    for damp_gravity in (True, False):
        kw = dict(gravity=(0, 0, -9.81), dampGravity=damp_gravity)
        ref = small_dcb(NewtonIntegrator, 200, **kw)
        got = small_dcb(LatticeIntegrator, 200, **kw)
        _agree(ref, got, 1e-10)
        assert got[5].fallbacks == 0 and got[4]["kinetic"] > 0 and got[4]["gravWork"] != 0


def test_the_lattice_integrator_damps_as_newton():
    """Local damping 0.2, whose sign flips with the velocity and so amplifies rounding over long
    runs (tests/test_engine.py): over 50 steps the motion and the damping's dissipated energy agree
    to rounding."""
    ref = small_dcb(NewtonIntegrator, 50, damping=0.2, gravity=(0, 0, -9.81), dampGravity=False)
    got = small_dcb(LatticeIntegrator, 50, damping=0.2, gravity=(0, 0, -9.81), dampGravity=False)
    _agree(ref, got, 1e-10)
    assert got[4]["nonviscDamp"] > 0


def test_the_lattice_integrator_falls_back_to_newton_where_it_does_not_apply():
    """An aspherical body: every step is NewtonIntegrator's own loop (counted), with its very
    result."""
    def aspherical():
        O.bodies[5].aspherical = True
    ref = small_dcb(NewtonIntegrator, 200, damping=0.2, before=aspherical)
    got = small_dcb(LatticeIntegrator, 200, damping=0.2, before=aspherical)
    _agree(ref, got, 0.0)
    assert got[5].fallbacks == 200
