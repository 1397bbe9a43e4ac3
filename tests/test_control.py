"""The loading controller (delam.control): the run sets its load line's speed from the measured
frequency of its loading mode, its displacement and the crack front's failure index, toward a
tolerance on its distance from quasi-static, and stays stable on hard cases (a stiff interface,
a short specimen, no damping)."""
import math

import numpy as np
import pytest

from delam import control, dcb, els, enf, mmb, quasistatic, report, runner
from yade import O

SMALL = dict(layers=2, model_width=1.08e-3, length=0.03, a0=0.01, damping=0.2, target=1.5e-3, interval=100,
             control=True)


def _run(tmp_path, name, **kw):
    p = dcb.params("paper", **{**SMALL, **kw})
    test, table, s = runner.run_test(p, dcb.DCB, prefix=str(tmp_path / name), quiet=True, checkpoint=0)
    rows = np.loadtxt(tmp_path / f"{name}-control.csv", delimiter=",", skiprows=1, ndmin=2)
    return test, table, s, rows


@pytest.mark.slow
def test_controlled_run_meets_its_tolerance_and_measures_its_coefficient(tmp_path):
    """A small DCB under control toward 5%: its peak load is within 5% of the lattice's own
    quasi-static limit (sequential linear statics of the same lattice, a fresh scene), its own
    checks after the peak have a median within the tolerance (a check that falls on a crack jump
    sees the arm's own relaxation, whatever the speed: doc/results.md), and the speed rose above
    the start rate before the crack front neared failure and fell after."""
    test, table, s, rows = _run(tmp_path, "c", tolerance=0.05, rate=0.1)
    assert s["controlled"] and s["quasi_static_checks"] >= 4
    # its summary's wall parts count every check (the hold's too) and every update of omega
    calls = s["wall_parts"]["calls"]
    assert calls["checks"] >= s["quasi_static_checks"] + s["hold_checks"]
    assert calls["loading frequency"] >= 1 and s["wall_parts"]["checks"] > 0
    checks = np.loadtxt(tmp_path / "c-quasistatic.csv", delimiter=",", skiprows=1, ndmin=2)[:, -1]
    assert np.median(np.abs(checks[1:])) < 0.05
    static = quasistatic.crack_growth(dcb.DCB(test.p), breaks=60, until=test.p.target)
    peak = quasistatic.displacement_control(static)[1].max()
    assert s["peak_load"] == pytest.approx(peak, rel=0.05)
    first = int(np.argmax(rows[:, 8] > 0))  # the first control step near failure (column near)
    assert first > 0
    free, slow = rows[:first, 2], rows[first:, 2]
    assert free.max() > 0.1 * 1.5  # it sped up while nothing was near failure
    assert slow[-1] < free.max()  # and is slower where the front breaks
    assert table[-1, 0] >= 1.5 - 1e-6  # it reached the target
    # A DCB's crack grows at omega delta about constant (delta ~ a^2, omega ~ 1/a^2; omega is
    # measured every 3 primary breaks, so it steps): once primary bonds break, the speed aimed at
    # is nearly a fixed rate, and a fixed rate as careful takes the steps the summary states.
    growing = rows[:, 7] > 0
    od = rows[growing, 6] * rows[growing, 1]
    delta = rows[growing, 1]
    assert np.ptp(od) / np.median(od) < 0.5 * np.ptp(delta) / np.median(delta)
    assert s["rate_near"] == pytest.approx(np.median(rows[rows[:, 8] > 0, 2]))
    assert s["steps"] < s["fixed_steps"] < 3 * s["steps"]


@pytest.mark.slow
@pytest.mark.parametrize("case", [dict(kn=1.2e13), dict(length=0.02, a0=0.006), dict(damping=0.0)],
                         ids=["stiff-interface", "short-specimen", "undamped"])
def test_controller_is_stable_on_hard_cases(tmp_path, case):
    """A stiff interface (12,000 GPa/m), a very short specimen and an undamped run: the speed
    turns between rising and falling (after more than 10%) only where it measured something new:
    at most once per update of the frequency (every 3 primary breaks) and per quasi-static check
    it learnt from, twice for the hold at the crack's start, and twice more; the run reaches its target with primary bonds broken; and
    before the interface nears failure, once the load line has moved a particle diameter's 1/20, the
    measured r = sqrt(K/U) keeps the dynamic deflection r delta within 10% of the displacement at
    which the front would fail, and where damped r stays within twice the controller's epsilon
    (K at most 4 times the kinetic energy of the static path's motion)."""
    test, table, s, rows = _run(tmp_path, "h", tolerance=0.05, **case)
    assert table[-1, 0] >= 1.5 - 1e-6 and test.broken_counts()[0] > 0
    updates = np.count_nonzero(np.diff(rows[:, 6]) != 0)  # new measurements of the frequency
    assert len(control.swings(rows[:, 2])) <= updates + s["calibrations"] + 2 + 2
    before = rows[:, 8] == 0  # until the interface first nears failure
    free = before & (rows[:, 1] > 0.05 * test.d * 1e3)
    # the dynamic deflection r delta within 10% of the displacement delta / sqrt(F) at which the
    # front would fail: the failure index's dynamic overshoot below 21%
    assert np.all(rows[free, 3] * np.sqrt(rows[free, 4]) <= 0.1)
    if test.p.damping > 0:  # and, damped, the start-up's vibrations are gone
        assert np.all(rows[free, 3] <= 2 * rows[free, 5])


def test_controller_rejects_bad_settings():
    """Bad controller settings raise ValueError naming the setting, before anything is built; a
    fixed schedule cannot be combined with control."""
    class Stub:
        rate, d = 0.1, 1e-3
    for kw, name in ((dict(tolerance=0.0), "tolerance"), (dict(tolerance=1.5), "tolerance"),
                     (dict(tolerance=0.05, near=1.2), "near"), (dict(tolerance=0.05, free=0.0), "free"),
                     (dict(tolerance=0.05, update=0), "update")):
        with pytest.raises(ValueError, match=name):
            control.LoadingController(Stub(), **kw)
    with pytest.raises(ValueError, match="control"):
        dcb.DCB(dcb.params("fast", control=True, slow_from=1e-3, slow_rate=0.1))


#: Short specimens of the other tests on their ``fast`` presets, 2 layers per arm in 2-row slices,
#: each run to just past its peak; the ENF's crack faces frictionless, as its statics have them.
OTHERS = {
    "ELS": (lambda **kw: els.params("ELS", "fast", **kw), els.ELS,
            dict(length=0.05, clamp=0.01, layers=2, model_width=2 * 0.7625e-3, a0=0.022, target=2.6e-3)),
    "FRMM": (lambda **kw: els.params("FRMM", "fast", **kw), els.FRMM,
             dict(length=0.05, clamp=0.01, layers=2, model_width=2 * 0.7625e-3, a0=0.018, target=2.1e-3)),
    "ENF": (lambda **kw: enf.params("fast", **kw), enf.ENF,
            dict(half_span=0.04, overhang=0.002, a0=0.03, layers=2, model_width=2 * 0.7625e-3, friction=0.0,
                 target=2.3e-3)),
    "MMB": (lambda **kw: mmb.params("fast", **kw), mmb.MMB,
            dict(half_span=0.04, overhang=0.002, a0=0.025, layers=2, model_width=2 * 0.78e-3, ratio=0.5,
                 target=3.9e-3)),
}


@pytest.mark.slow
@pytest.mark.parametrize("name", OTHERS)
def test_every_test_is_controlled_toward_its_tolerance(tmp_path, name):
    """The ELS, FRMM, ENF and MMB presets run under the same controller as the DCB, with no schedule
    of their own; toward 4%, each short specimen's peak load is within 5% of its lattice's
    quasi-static limit (sequential linear statics, a fresh scene). In mode II the softening bonds
    ahead of the tip break long before the front's primary bonds, and their first break (not the
    primary bonds' index) is what slows the run down in time; the primary bonds the law functor
    computes (where the crack faces may touch) report their index too. The summary's peak against
    the limit's start (``report.start_against_static``: the tip share's break sequence, no statics
    of its own) is the peak against that whole limit (``report.run_against_static``)."""
    make, cls, kw = OTHERS[name]
    assert make().control and make().slow_from is None  # the preset
    p = make(interval=100, tolerance=0.04, **kw)
    test, table, s = runner.run_test(p, cls, prefix=str(tmp_path / name), quiet=True, checkpoint=0)
    rows = np.loadtxt(tmp_path / f"{name}-control.csv", delimiter=",", skiprows=1, ndmin=2)
    static = quasistatic.crack_growth(cls(test.p), breaks=400, until=p.target)
    peak = quasistatic.displacement_control(static)[1].max()
    assert s["peak_load"] == pytest.approx(peak, rel=0.05)
    # the summary's reading against the limit's start (the tip share's break sequence) is the one
    # against that whole limit
    whole = report.run_against_static(test, static, table)["static_peak_error"]
    assert s["start_static_peak_error"] == pytest.approx(whole, abs=1e-4)
    first = int(np.argmax(rows[:, 8] > 0))
    assert 0 < first and rows[first, 7] == 0  # near failure before the first primary bond broke
    assert rows[:first, 2].max() > 2 * rows[-1, 2]  # fast while nothing was near failure, slow after
    _assert_held_at_the_crack_start(test, rows, s)


def _assert_held_at_the_crack_start(test, rows, summary):
    """The controller's rows (``LoadingController.COLUMNS``) show the hold at the crack's start:
    from the first control step that sees a primary bond broken, the speed is the floor
    (``control.FLOOR`` of the start rate) until no primary bond has broken for a period of the
    loading mode (2 pi / omega), or a check in the hold, made once a period, finds the run within
    its tolerance of the statics of its crack state, or the cap (``HOLD_PERIODS``) is reached,
    whichever comes first (the summary names which); then the speed rises."""
    held = np.flatnonzero(rows[:, 9] > 0)
    assert len(held) and held[0] == np.argmax(rows[:, 7] > 0)  # from the crack's start
    assert np.all(np.diff(held) == 1)  # once, without a break
    floor = control.FLOOR * test.p.rate
    assert rows[held, 2] == pytest.approx(floor)
    end = held[-1] + 1
    assert end < len(rows)  # it ended before the run did
    last = held[0] + int(np.argmax(rows[held, 7] == rows[held[-1], 7]))  # the hold's last primary break
    period = 2 * math.pi / rows[end, 6] / O.dt  # steps, as the step that ended it had it
    quiet, whole = rows[end, 0] - rows[last, 0], rows[end, 0] - rows[held[0], 0]
    checks = np.flatnonzero(np.isfinite(rows[:, 10]))
    assert np.all(np.isin(checks, np.r_[held, end]))  # checks only in the hold
    assert np.all(np.diff(rows[np.r_[held[0], checks], 0]) >= period - 201)  # a period apart (steps 100 apart)
    assert summary["hold_checks"] == len(checks)
    if summary["hold_end"] == "caught up":  # the check of the step that ended it, and no earlier one, within
        assert checks[-1] == end and abs(rows[end, 10]) <= test.p.tolerance
        assert np.all(np.abs(rows[checks[:-1], 10]) > test.p.tolerance)
        assert quiet <= period + 200 and whole <= control.HOLD_PERIODS * period + 200
    else:
        assert not np.any(np.abs(rows[checks, 10]) <= test.p.tolerance)
        assert summary["hold_end"] == ("quiet" if quiet >= period - 1 else "cap")
        assert quiet >= period - 1 or whole >= control.HOLD_PERIODS * period - 1
        assert quiet <= period + 200 or whole <= control.HOLD_PERIODS * period + 200  # (control steps 100 apart)
    assert rows[end:, 2].max() > 2 * floor  # the speed rose again


def test_the_hold_ends_when_its_check_finds_the_crack_caught_up_or_after_a_quiet_period():
    """The hold's rule (``LoadingController._hold``) on its own, over real steps of an empty scene
    and a crack that goes on breaking a primary bond every 30 steps (stable growth at the floor):
    a quasi-static check once a period of the loading mode (here 200 steps) from the hold's start,
    a singular crack state (nan) holding on, the first check within the tolerance ending it
    (``caught up``); without checks the cap ends it (``HOLD_PERIODS`` periods); a crack that stops
    breaking ends it a period after its last break (``quiet``), before a check is due."""
    O.reset()
    O.dt, O.engines = 1.0, []
    period = 200

    class Stub:  # the controller's state that _hold reads
        hold, hold_until, holding, hold_count, hold_break, hold_from, hold_checked = True, None, False, 0, 0, 0, None
        omega, tolerance, hold_distance, hold_end = 2 * math.pi / period, 0.02, math.nan, None
        _hold, _end_hold = control.LoadingController._hold, control.LoadingController._end_hold

    def drive(distances, breaks_every=30, steps=3000):
        c, asked = Stub(), []
        c.hold_check = (lambda: asked.append(O.iter) or dict(distance=distances[len(asked) - 1])) if distances else None
        O.run(100, True)  # the crack starts at step 100
        start, broken = O.iter, 1
        while c.hold_end is None and O.iter < start + steps:
            c._hold(broken)
            O.run(10, True)
            if breaks_every and (O.iter - start) % breaks_every == 0:
                broken += 1
        return c, start, asked

    c, start, asked = drive([0.3, math.nan, -0.01, 0.0])
    assert c.hold_end == "caught up" and not c.holding and c.hold_until == asked[2]
    assert np.diff([start] + asked).tolist() == [period] * 3  # once a period, from the hold's start
    assert c.hold_distance == -0.01
    c, start, asked = drive(None)
    assert c.hold_end == "cap" and c.hold_until - start == control.HOLD_PERIODS * period
    c, start, asked = drive([0.3] * 20, breaks_every=0)
    assert c.hold_end == "quiet" and c.hold_until - start == period and not asked


def test_a_rise_of_the_coefficient_waits_for_a_check_that_confirms_it():
    """The calibration's rule (``LoadingController.calibrate``) on its own, over real steps of an
    empty scene at epsilon 0.01: a check that would raise the coefficient leaves it as it was until
    a second check, due a period of the loading mode later (here 200 steps), while the speed aims
    at the rise at once (``target``: tolerance / 12 instead of / 5), and the coefficient then takes
    the smaller of the two measurements (one found on a crack's jump is not borne out, and the
    aim returns to tolerance / 5);
    a check below the coefficient changes nothing; a confirming check with a singular crack state
    (nan) defers the confirmation by a period; no check calibrates during the hold."""
    O.reset()
    O.dt, O.engines = 1.0, []
    period, eps = 200, 0.01

    class Test:
        def broken_counts(self):
            return (3, 0)

        def displacement(self):
            return 1e-3

    class Stub:  # the controller's state that calibrate reads
        coefficient, pending, confirm_at, unconfirmed, calibrations = 5.0, None, None, 0, []
        holding, hold_until, omega, test = False, None, 2 * math.pi / period, Test()
        tolerance, free, was_near = 0.05, 0.1, True
        rows = [(k, 0, 0, 0, 0, eps) for k in range(0, 10000, 10)]
        calibrate, confirm_due = control.LoadingController.calibrate, control.LoadingController.confirm_due
        target = control.LoadingController.target
        _defer, _period_steps = control.LoadingController._defer, control.LoadingController._period_steps

        def _frequency(self):
            return self.omega

    c = Stub()
    O.run(1000, True)
    c.calibrate(dict(distance=0.03), 500)  # 3 per unit epsilon: below 5, nothing changes
    assert (c.coefficient, c.pending) == (5.0, None) and c.target() == pytest.approx(0.05 / 5)
    c.calibrate(dict(distance=0.12), 500)  # 12: waits, the speed aiming at it already
    assert c.coefficient == 5.0 and c.pending == pytest.approx(12) and c.confirm_at == pytest.approx(1200)
    assert not c.confirm_due() and c.target() == pytest.approx(0.05 / 12)
    O.run(200, True)
    assert c.confirm_due()
    c.calibrate(dict(distance=math.nan), 500)  # a singular crack state: a period later
    assert not c.confirm_due() and c.confirm_at == pytest.approx(1400) and c.coefficient == 5.0
    O.run(200, True)
    c.calibrate(dict(distance=-0.004), 500)  # not borne out: 0.4
    assert (c.coefficient, c.pending, c.unconfirmed) == (5.0, None, 1) and c.target() == pytest.approx(0.05 / 5)
    c.calibrate(dict(distance=0.12), 500)
    c.calibrate(dict(distance=0.09), 500)  # borne out: the smaller, 9
    assert c.coefficient == pytest.approx(9) and c.pending is None and c.unconfirmed == 1
    c.holding = True
    c.calibrate(dict(distance=0.5), 500)
    assert c.coefficient == pytest.approx(9) and c.pending is None


@pytest.mark.slow
def test_the_hold_at_the_crack_start_takes_the_crack_run_out_of_the_peak(tmp_path):
    """The short ELS toward 5% (its ``fast`` preset), with and without the hold at the crack's
    start: in mode II its crack starts unstably, and while it runs the moving load line adds to
    the peak what the arm cannot yet shed. Held, the peak's excess over the lattice's quasi-static
    limit (the summary's reading against the limit's start) is within the tolerance and below
    the one without the hold; the hold is in the rows where the crack started."""
    make, cls, kw = OTHERS["ELS"]
    out = {}
    for hold in (True, False):
        p = make(interval=100, hold=hold, **kw)
        test, table, s = runner.run_test(p, cls, prefix=str(tmp_path / f"h{hold}"), quiet=True, checkpoint=0)
        out[hold] = s
        rows = np.loadtxt(tmp_path / f"h{hold}-control.csv", delimiter=",", skiprows=1, ndmin=2)
        if hold:
            _assert_held_at_the_crack_start(test, rows, s)
        else:
            assert not np.any(rows[:, 9]) and math.isnan(s["hold_steps"])
    assert abs(out[True]["start_static_peak_error"]) < 0.05
    assert out[True]["start_static_peak_error"] < out[False]["start_static_peak_error"]


@pytest.mark.slow
def test_mass_scaling_halves_the_steps_of_a_run_within_its_tolerance(tmp_path):
    """The small DCB toward 5% with selective mass scaling (``mass_scaling`` = 4) and without: the
    scaled run's peak is within the tolerance of the lattice's own quasi-static limit (sequential
    linear statics, no inertia), its crack reaches the same length at the target, and it takes at
    most 0.65 of the steps (its step about 2x, the controller's speeds alike)."""
    plain, plain_table, ps, _ = _run(tmp_path, "plain", tolerance=0.05, rate=0.1)
    test, table, s, _ = _run(tmp_path, "scaled", tolerance=0.05, rate=0.1, mass_scaling=4.0)
    static = quasistatic.crack_growth(dcb.DCB(plain.p), breaks=60, until=plain.p.target)
    peak = quasistatic.displacement_control(static)[1].max()
    assert s["peak_load"] == pytest.approx(peak, rel=0.05)
    assert s["steps"] <= 0.65 * ps["steps"]
    crack = 2  # crack_primary [mm], the last row
    assert table[-1, crack] == pytest.approx(plain_table[-1, crack], abs=2 * test.d * 1e3)
