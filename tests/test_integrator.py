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


def _free_sphere(scale, force):
    """One free sphere under a constant *force* [N], integrated by a LatticeIntegrator with
    ``massScale`` *scale*; returns the body and the integrator."""
    from yade import utils
    from yade.wrapper import ForceResetter
    O.reset()
    body = utils.sphere((0, 0, 0), 1e-3, fixed=False)
    O.bodies.append(body)
    integrator = LatticeIntegrator(massScale=scale, damping=0.0, label="newton")
    O.engines = [ForceResetter(), integrator]
    O.forces.setPermF(body.id, force)
    O.dt = 1e-6
    return body, integrator


def test_mass_scaling_accelerates_each_axis_by_its_own_inertia():
    """Selective mass scaling (``massScale``): under a constant force each axis moves as a mass of
    m s_i would, v_i = F_i n dt / (m s_i) and x_i = F_i n (n + 1) dt^2 / (2 m s_i) after n
    leap-frog steps, and the kinetic energy the integrator reports is sum m s_i v_i^2 / 2 (plus the
    rotation's, here none)."""
    scale, force, n = (4.0, 1.0, 2.5), (1e-3, -2e-3, 3e-3), 100
    body, integrator = _free_sphere(scale, force)
    O.run(n, True)
    m, dt = body.state.mass, O.dt
    for i in range(3):
        assert body.state.vel[i] == pytest.approx(force[i] * n * dt / (m * scale[i]), rel=1e-12)
        assert body.state.pos[i] == pytest.approx(force[i] * n * (n + 1) * dt ** 2 / (2 * m * scale[i]), rel=1e-12)
    expected = sum(0.5 * m * scale[i] * body.state.vel[i] ** 2 for i in range(3))
    assert integrator.kineticEnergy() == pytest.approx(expected, rel=1e-12)
    assert integrator.kineticEnergy() != pytest.approx(0.5 * m * body.state.vel.squaredNorm(), rel=1e-3)
    assert integrator.fallbacks == 0


def test_mass_scaling_refuses_what_it_cannot_integrate():
    """A scale that is not positive, or a step only NewtonIntegrator's loop can take (one mass per
    body: here an aspherical body), stops the run with an error naming massScale."""
    body, integrator = _free_sphere((0.0, 1.0, 1.0), (1e-3, 0, 0))
    with pytest.raises(Exception, match="massScale"):
        O.step()
    body, integrator = _free_sphere((2.0, 1.0, 1.0), (1e-3, 0, 0))
    body.aspherical = True
    with pytest.raises(Exception, match="massScale"):
        O.step()
    assert body.state.vel.norm() == 0  # nothing was integrated


@pytest.mark.parametrize("bad", [0.5, float("nan"), float("inf"), -4.0])
def test_mass_scaling_rejects_bad_values(bad):
    with pytest.raises(ValueError, match="mass_scaling"):
        dcb.check_params(dcb.params("fast", mass_scaling=bad))
