"""SphereNewtonIntegrator against NewtonIntegrator, which it replaces in the bonded scenes, and
against the leap-frog's own closed form."""
import math

import numpy as np
import pytest
from yade import O, utils
from yade.minieigenHP import Quaternion, Vector3
from yade.wrapper import (ForceResetter, NewtonIntegrator, SphereNewtonIntegrator)

from delam import dcb, runner

D = 1.08e-3 / 2  # the paper's particle diameter for 3 layers per arm over 2h = 3.24 mm


def with_integrator(cls, **kw):
    """Replace the scene's integrator by a *cls* with the same damping (and *kw*)."""
    engines = list(O.engines)
    k = next(i for i, e in enumerate(engines) if isinstance(e, NewtonIntegrator))
    engines[k] = cls(damping=engines[k].damping, label="newton", **kw)
    O.engines = engines
    return engines[k]


def small_dcb(cls, damping, steps, gravity=(0, 0, 0), dampGravity=True):
    """A small cracking DCB (two layers per arm) with the integrator *cls*, some particles
    undamped and one free particle blocked in x: positions, orientations, load, energies."""
    p = dcb.params("paper", layers=2, model_width=2 * D, length=0.03, a0=0.01, rate=1.0, damping=damping,
                   interval=100)
    test = dcb.DCB(p)
    rec = runner.Recorder(test, interval=p.interval, quiet=True)  # (re)installs the engines
    integrator = with_integrator(cls, gravity=gravity, dampGravity=dampGravity)
    assert type(integrator) is cls
    O.trackEnergy = True
    for b in list(O.bodies)[::7]:
        b.state.isDamped = False
    free = next(b for b in O.bodies if b.state.blockedDOFs == "")
    free.state.blockedDOFs = "xZ"
    O.run(steps, True)
    assert O.iter == steps and O.engines[-2] is integrator
    out = dict(pos=np.array([tuple(b.state.pos) for b in O.bodies]),
               ori=np.array([tuple(b.state.ori) for b in O.bodies]),
               vel=np.array([tuple(b.state.vel) for b in O.bodies]),
               load=rec.table[:, 1], energy=dict(O.energy.items()), flat=getattr(integrator, "flat", None),
               why=getattr(integrator, "why", None),
               breaks=test.broken_counts())
    return out


def test_undamped_lattice_agrees_with_newton_integrator_to_rounding():
    """Undamped, nothing amplifies rounding: 20,000 steps through the first breaks, with gravity,
    blocked DOFs and particles marked undamped."""
    ref = small_dcb(NewtonIntegrator, 0.0, 20000, gravity=(0, 0, -9.81))
    got = small_dcb(SphereNewtonIntegrator, 0.0, 20000, gravity=(0, 0, -9.81))
    assert got["flat"] is True, got["why"]
    assert sum(ref["breaks"]) > 0 and got["breaks"] == ref["breaks"]
    assert np.abs(got["pos"] - ref["pos"]).max() < 1e-12 * D
    assert np.abs(got["ori"] - ref["ori"]).max() < 1e-12
    assert np.abs(got["load"] - ref["load"]).max() < 1e-9 * np.abs(ref["load"]).max()
    for key in ("kinetic", "gravWork", "bondElastic"):
        assert got["energy"][key] == pytest.approx(ref["energy"][key], rel=1e-9, abs=1e-18), key


@pytest.mark.parametrize("dampGravity", [True, False])
def test_damped_lattice_agrees_with_newton_integrator(dampGravity):
    """Local damping flips with the sign of each velocity component, which amplifies a last-bit
    difference (measured: 1e-12 of the particle size after 1,000 steps, 1e-9 after 2,000), so
    the two integrators are compared over 300 steps; damping done otherwise would differ by
    orders of magnitude more (damping x acceleration x dt per step)."""
    ref = small_dcb(NewtonIntegrator, 0.2, 300, gravity=(0, 0, -9.81), dampGravity=dampGravity)
    got = small_dcb(SphereNewtonIntegrator, 0.2, 300, gravity=(0, 0, -9.81), dampGravity=dampGravity)
    assert np.abs(got["pos"] - ref["pos"]).max() < 1e-10 * D
    # a velocity component near zero can take the other damping sign: a jump of 2 damping a dt
    assert np.abs(got["vel"] - ref["vel"]).max() < 1e-7 * np.abs(ref["vel"]).max()
    assert got["energy"]["nonviscDamp"] == pytest.approx(ref["energy"]["nonviscDamp"], rel=1e-9)


def free_sphere(cls, force, torque, steps, angVel=(0, 0, 0)):
    O.reset()
    O.bodies.append(utils.sphere((0, 0, 0), 1e-3))
    b = O.bodies[0]
    b.state.angVel = angVel
    O.engines = [ForceResetter(), cls(damping=0.0)]
    O.dt = 1e-6
    O.forces.setPermF(0, force)
    O.forces.setPermT(0, torque)
    O.run(steps, True)
    return b


def test_constant_force_follows_the_leapfrog_closed_form():
    """v_{n+1/2} = v_{n-1/2} + F/m dt, x_{n+1} = x_n + v_{n+1/2} dt: after N steps x = F/m dt^2 N(N+1)/2
    and the sphere turns by T/I dt^2 N(N+1)/2 about the torque's axis."""
    f, t, n = Vector3(1e-3, -2e-3, 0.5e-3), Vector3(0, 0, 1e-9), 500
    b = free_sphere(SphereNewtonIntegrator, f, t, n)
    m, inertia, dt = b.state.mass, b.state.inertia[2], 1e-6
    expected = np.array(f) / m * dt ** 2 * n * (n + 1) / 2
    assert np.array(b.state.pos) == pytest.approx(expected, rel=1e-12)
    axis, angle = b.state.ori.toAxisAngle()
    assert angle * axis[2] == pytest.approx(t[2] / inertia * dt ** 2 * n * (n + 1) / 2, rel=1e-9)


@pytest.mark.parametrize("turn", [1e-12, 1e-8, 1e-5, 9e-4, 1.1e-3, 0.1])
def test_one_turn_is_newton_integrators_to_rounding(turn):
    """The rotation increment by the series (|w| dt < 1e-3) and by sine and cosine (above) give
    NewtonIntegrator's quaternion to rounding."""
    w = Vector3(0.3, -0.5, 0.8).normalized() * (turn / 1e-6)
    ref = free_sphere(NewtonIntegrator, Vector3(0, 0, 0), Vector3(0, 0, 0), 3, angVel=w).state.ori
    got = free_sphere(SphereNewtonIntegrator, Vector3(0, 0, 0), Vector3(0, 0, 0), 3, angVel=w).state.ori
    assert max(abs(got[i] - ref[i]) for i in range(4)) < 4e-16


def test_scenes_it_cannot_move_flat_go_to_newton_integrator():
    """A clump or a periodic cell: NewtonIntegrator's own loop, the same result to every bit."""
    for setup, reason in ((lambda: O.bodies.appendClumped([utils.sphere((0, 0, 0), 1e-3),
                                                            utils.sphere((2e-3, 0, 0), 1e-3)]), "clumps"),
                          (lambda: (setattr(O, "periodic", True), O.bodies.append(utils.sphere((0, 0, 0), 1e-3))),
                           "periodic")):
        results = []
        for cls in (NewtonIntegrator, SphereNewtonIntegrator):
            O.reset()
            setup()
            O.engines = [ForceResetter(), cls(damping=0.2, gravity=(0, 0, -9.81))]
            O.dt = 1e-5
            O.run(50, True)
            results.append(np.array([tuple(b.state.pos) + tuple(b.state.ori) for b in O.bodies]))
        assert not O.engines[-1].flat and reason in O.engines[-1].why
        assert np.array_equal(results[0], results[1])


def test_bonded_scenes_use_it():
    test = dcb.DCB(dcb.params("paper", layers=2, model_width=2 * D, length=0.03, a0=0.01))
    test.install_engines()
    newton = [e for e in O.engines if isinstance(e, NewtonIntegrator)]
    assert len(newton) == 1 and isinstance(newton[0], SphereNewtonIntegrator)
    O.run(2, True)
    assert newton[0].flat and newton[0].why == ""
