"""Hard cases that must stay numerically stable (issue: accuracy versus time), on small specimens."""
import math
import os
import subprocess

import numpy as np
import pytest
from yade import O

from delam import dcb, engines, packing, quasistatic, report, runner
from delam.report import QUASI_STATIC_RATIO
from delam.packing import Interface, Ply

D = 1.08e-3 / 2  # particle diameter of the paper's DCB with 3 layers per arm
SMALL = dict(layers=2, model_width=2 * D, length=0.03, a0=0.01)


class WorkMeter:
    """External work [J] of the prescribed load points, the sum of -f_z v_z dt over every step: the
    loader holds their z velocity (blocked z DOF) against the force f_z the lattice exerts; their
    free x and y exchange no work with it."""

    def __init__(self, test):
        self.ids, self.work, self.rows = list(test.loaded), 0.0, []
        test.add_runner(self.step, 1, "workMeter")

    def step(self):
        self.work -= sum(O.forces.f(i)[2] * O.bodies[i].state.vel[2] for i in self.ids) * O.dt
        if O.iter % 100 == 0:
            e = dict(O.energy.items())
            self.rows.append((self.work, e.get("kinetic", 0.0), e.get("bondElastic", 0.0), e.get("bondFracture", 0.0),
                              e.get("nonviscDamp", 0.0) + e.get("contactFriction", 0.0) + e.get("contactElastic", 0.0)))


def balance(rate, damping, **kw):
    """Run a small DCB with energy tracking; returns (test, rows of WorkMeter, initial kinetic energy)."""
    p = dcb.params("paper", **{**SMALL, "rate": rate, "damping": damping, "track_energy": True, **kw})
    t = dcb.DCB(p)
    for i in t.upper + t.lower:  # prescribed DOFs are not damped: keep them out of the damping account
        O.bodies[i].state.isDamped = False
    kinetic0 = sum(0.5 * O.bodies[i].state.mass * O.bodies[i].state.vel.squaredNorm() for i in t.upper + t.lower)
    meter = WorkMeter(t)
    O.run(int(p.target / p.rate / O.dt), True)
    return t, np.array(meter.rows), kinetic0


def balance_error(rows, kinetic0):
    """Largest |W - (dKE + elastic + fracture + dissipated)| / W once W is 10% of its final value."""
    work, kinetic, elastic, fracture, dissipated = rows.T
    late = work > 0.1 * work[-1]
    return np.max(np.abs(work - (kinetic - kinetic0 + elastic + fracture + dissipated))[late] / work[late])


@pytest.mark.slow
def test_stiffest_interface_closes_the_energy_balance():
    """12,000 GPa/m, the automatic time step, damping 0.1: no NaN, and external work equals strain
    + kinetic + fracture + damping within 1% through a run that cracks."""
    t, rows, kinetic0 = balance(rate=1.0, damping=0.1, kn=1.2e13, target=2.0e-3)
    assert np.all(np.isfinite(rows))
    assert len(t.lam.law.breaks) > 5 and rows[-1, 3] > 0.05 * rows[-1, 0]  # it cracked
    assert balance_error(rows, kinetic0) < 0.01


def test_fast_undamped_loading_stays_bounded_and_breaks_behind_the_wave():
    """5 m/s with no damping: no blow-up (energy balance within 1%, speeds bounded by the loading),
    and no bond breaks before the fastest wave of the lattice, sqrt(E1 / rho), could reach it."""
    t, rows, kinetic0 = balance(rate=5.0, damping=0.0, target=2.0e-3)
    assert np.all(np.isfinite(rows)) and balance_error(rows, kinetic0) < 0.01
    speeds = np.array([b.state.vel.norm() for b in O.bodies])
    assert speeds.max() < 20 * 5.0
    rec = t.lam.law.breaks
    assert len(rec) > 5
    c = math.sqrt(t.p.E1 / t.p.density)
    x = np.array([v[0] for v in rec.pos]) - t.x_load
    assert np.all(np.array(rec.time) >= (x - 2 * t.d) / c)  # x / c: the earliest the loading is felt at x


def test_time_step_above_the_critical_one_is_reduced_before_it_diverges(capfd):
    p = dcb.params("paper", **SMALL, rate=1.0)
    t = dcb.DCB(p)
    start = np.array([tuple(b.state.pos) for b in O.bodies])
    critical = t.engine.criticalDt
    assert O.dt < critical  # the scene's own step is below the bound
    O.dt = 3 * critical
    O.run(500, True)
    assert t.engine.dtLimited == 1 and O.dt == pytest.approx(critical, rel=1e-12)
    assert "reduced to" in capfd.readouterr().err
    moved = np.abs(np.array([tuple(b.state.pos) for b in O.bodies]) - start).max()
    assert moved < 1e-4  # 500 steps at 1 m/s move the load points by a few micrometres
    # without the guard the same step diverges: the guard is what kept the state finite
    t = dcb.DCB(p)
    t.engine.limitDt = False
    O.dt = 3 * t.engine.criticalDt
    O.run(500, True)
    moved = np.nan_to_num(np.abs(np.array([tuple(b.state.pos) for b in O.bodies]) - start), nan=np.inf).max()
    assert moved > 1e-2


@pytest.mark.parametrize("name", ["DCB", "ELS"])
def test_the_presets_time_step_lies_below_the_critical_step_of_their_lattice(name):
    """The ``fast`` presets' step, 1.2 sqrt(m / k), against the lattice's own highest frequency
    (Lanczos on its stiffness and masses): below 2 / omega_max reduced by the local damping's
    force factor sqrt(1 + damping); and the bond engine's Gershgorin bound (``criticalDt``, which it
    enforces) is a lower bound of 2 / omega_max."""
    from delam import els, statics
    if name == "DCB":
        test = dcb.DCB(dcb.params("fast"))
    else:
        test = els.ELS(els.params("ELS", "fast", length=0.05, clamp=0.01, layers=2, model_width=2 * 0.7625e-3,
                                  a0=0.022))
    assert test.p.dt_safety == dcb.FAST["dt_safety"]
    critical = 2 / statics.highest_frequency()
    assert O.dt * math.sqrt(1 + test.p.damping) < critical
    assert test.engine.criticalDt <= critical * (1 + 1e-6)
    assert O.dt <= test.engine.criticalDt  # the engine did not have to reduce it


@pytest.mark.slow
def test_undamped_elastic_lattice_keeps_its_energy_for_a_million_steps():
    """A free single-arm lattice vibrating in its bending modes: total energy (kinetic + bonds),
    averaged over 50 samples at the start and at the end of 10^6 steps, drifts by less than 0.1%."""
    O.reset()
    lam = packing.generate(4e-3, 2 * D, 2 * D, layers=2, a0=0.0, ply=Ply(130e9, 6.5e9, 2.7e9, 1550.0),
                           interface=Interface(), arms=1)
    samples = []
    engine = engines.install(lam.loop, bond_engine=True, roles=list(lam.roles.values()), runners=[
        engines.runner(lambda: samples.append(O.energy["kinetic"] + O.energy["bondElastic"]), 1000, "energySamples")])
    O.dt = packing.stable_dt(lam)
    length = 4e-3
    for b in O.bodies:
        b.state.vel = (0, 0, 0.05 * math.cos(math.pi * b.state.pos[0] / length))
    O.trackEnergy = True
    O.run(1_000_000, True)
    assert len(engine) == lam.n_bonds and len(samples) >= 999
    first, last = np.mean(samples[:50]), np.mean(samples[-50:])
    assert first > 0 and abs(last / first - 1) < 1e-3, f"drift {last / first - 1:.2e}"


@pytest.mark.slow
def test_one_and_two_threads_give_the_same_run(tmp_path):
    """The bonds are summed in fixed chunks in a fixed order: a DCB that cracks gives bit-identical
    positions and the same breaks in the same order with 1 and with 2 OpenMP threads; and numpy's
    BLAS sums a long dot product alike on both (``delam`` keeps it on one thread: the statics that
    steer a controlled run would otherwise differ in the last bit)."""
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "threads_run.py")
    out = {}
    for threads in (1, 2):
        path = str(tmp_path / f"run{threads}.npz")
        run = subprocess.run(["yade", "-j", str(threads), "-n", "-x", script, path], capture_output=True, text=True)
        assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
        out[threads] = np.load(path)
    assert len(out[1]["iter"]) > 5
    for key in ("pos", "iter", "ids", "dot"):
        assert np.array_equal(out[1][key], out[2][key]), key


def test_roles_made_in_python_survive_bonds_destroyed_by_parallel_threads():
    """A role made in Python and held by bonds is freed through Python (boost.python's deleter);
    the InteractionLoop destroys bonds in its OpenMP threads, which must not do that without the
    GIL: on 2 threads the sequence of tests/roles_run.py runs to its end."""
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "roles_run.py")
    run = subprocess.run(["yade", "-j", "2", "-n", "-x", script], capture_output=True, text=True)
    assert run.returncode == 0 and "ROLES-RUN-OK" in run.stdout, run.stdout[-2000:] + run.stderr[-2000:]


@pytest.mark.slow
def test_density_scaling_keeps_the_quasi_static_initiation():
    """Masses x4 (time step x2, half the steps) at the same opening rate: both runs break their
    first primary bond within 2% of the lattice's static one (sequential statics),
    and the kinetic energy stays below QUASI_STATIC_RATIO of the strain energy up to the first
    break (the ratio the accuracy map reports). After the first break the load of a brittle
    lattice overshoots for a while (inertia; more with more mass), so the test compares the
    initiation, not the running maximum."""
    firsts, ratios, steps = [], [], []
    for scaling in (1.0, 4.0):
        p = dcb.params("paper", **SMALL, rate=0.5, damping=0.1, target=1.6e-3, interval=50, density_scaling=scaling)
        t = dcb.DCB(p)
        rows = quasistatic.crack_growth(t, breaks=60, until=p.target)
        static = rows[rows[:, 3] == 1][0, 1]  # the first primary bond's critical load
        rec = runner.Recorder(t, interval=p.interval, quiet=True)
        runner.run()
        table = rec.table
        first = np.nonzero(table[:, 4] > 0)[0][0]
        firsts.append(table[first, 1])
        ratios.append(report.kinetic_ratio(t, table))
        steps.append(O.iter)
    assert steps[1] < 0.6 * steps[0]
    assert firsts[0] == pytest.approx(static, rel=0.02)
    assert firsts[1] == pytest.approx(static, rel=0.02)
    assert max(ratios) < QUASI_STATIC_RATIO, ratios


def test_mass_scaling_lengthens_the_step_below_the_critical_one_and_keeps_the_loading_mode():
    """Selective mass scaling (``mass_scaling`` = 4: the inertia along the fibres and in rotation x 4)
    on the main job's lattice: the step grows by Gershgorin's bound (by more than 1.8), stays below the
    scaled lattice's own critical step 2 / omega_max reduced by the damping's force factor (Lanczos
    on its stiffness and its scaled inertia), and below the bond engine's bound, which sees the
    integrator's inertia; the loading mode's frequency (the Rayleigh quotient of its statics) moves
    by less than 1%, so the steps a loading takes at a given epsilon fall by the step's gain."""
    from delam import quasistatic, statics
    plain = dcb.DCB(dcb.params("fast"))
    dt, omega = O.dt, quasistatic.loading_frequency(plain)
    scaled = dcb.DCB(dcb.params("fast", mass_scaling=4.0))
    critical = 2 / statics.highest_frequency()
    assert tuple(statics.mass_scale()) == (4.0, 1.0, 1.0)
    assert O.dt > 1.8 * dt
    assert O.dt * math.sqrt(1 + scaled.p.damping) < critical
    assert scaled.engine.criticalDt <= critical * (1 + 1e-6)
    assert O.dt <= scaled.engine.criticalDt
    assert quasistatic.loading_frequency(scaled) == pytest.approx(omega, rel=0.01)
