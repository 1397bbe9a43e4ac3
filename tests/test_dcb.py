"""DCB on reduced specimens, against LEFM and against the lattice's own statics."""
import math

import numpy as np
import pytest
from yade import O

from delam import dcb, quasistatic, report, runner

SHORT = dict(length=0.06, a0=0.02, model="one-bond")


@pytest.mark.slow
def test_lattice_initiation_converges_to_lefm():
    """A brittle-bond lattice resolves the crack tip only as well as its spacing: the first bond
    breaks above the LEFM load, less so as the layers get thinner (tends to CBT)."""
    ratios = []
    for layers in (2, 4, 6):
        d = 1.62e-3 / layers
        t = dcb.DCB(dcb.params("paper", layers=layers, model_width=2 * d, **SHORT))
        ratios.append(quasistatic.first_break_load(t) / t.theory["CBT"].peak[0])
    assert ratios[0] > ratios[1] > ratios[2] > 1.0
    assert ratios[2] < 1.08


@pytest.mark.slow
@pytest.mark.parametrize("model", ["one-bond", "seven-bond"])
def test_reduced_dcb_run(model):
    """Dynamic run of a short DCB slice: initial stiffness against CBT, first break where the
    static lattice puts it (so loading is quasi-static and the strength formula is right),
    and the fracture energy released per broken primary bond's area is G_IC."""
    d = 0.81e-3
    p = dcb.params("paper", layers=2, model_width=2 * d, rate=1.0, damping=0.2, target=2.6e-3,
                   interval=100, **{**SHORT, "model": model})
    test = dcb.DCB(p)
    static_first = quasistatic.first_break_load(test) if model == "one-bond" else None
    static_stiffness = quasistatic.opening(test)[1]  # N/mm: the load for a 1 mm opening
    rec = runner.Recorder(test, interval=p.interval, quiet=True)
    runner.run()
    table = rec.table
    s = report.summary(test, table, 0.0, O.iter)
    # two coarse layers in a two-row slice with free edges: more compliant than CBT, and the run
    # follows its own statics
    assert s["stiffness_error"] == pytest.approx(0, abs=0.15)
    assert s["stiffness"] == pytest.approx(static_stiffness, rel=0.03)
    law = test.lam.law
    roles = np.array(law.breaks.role)
    assert np.count_nonzero(roles == 4) > 3
    if model == "one-bond":
        first = int(np.argmax(table[:, 4] > 0))
        p_first = table[max(first - 1, 0):first + 1, 1].max()
        assert p_first == pytest.approx(static_first, rel=0.05)
        # every broken interface bond released G_IC over its share of the interface
        a_p = test.lam.roles["primary"].radiusMultiplier ** 2 * math.pi * (d / 2) ** 2
        released = np.array(law.breaks.energy)[roles == 4]
        assert np.allclose(released / a_p, 643.0, rtol=0.02)


def test_summary_line_says_when_the_run_has_no_propagation_branch():
    """A run that ends before 1.3 x its peak displacement (the ELS to 17 mm) has no propagation
    RMS: the summary says so instead of printing nan; a finite one is printed in percent."""
    s = dict(name="ELS", peak_load=175.5, peak_displacement=14.67, peak_load_error=0.067,
             peak_displacement_error=-0.023, stiffness=11.65, stiffness_error=0.063,
             propagation_rms=math.nan, wall=4154.0, steps=5613001, particles=2952, bonds=9123)
    line = report.summary_line(s)
    assert "nan" not in line and "propagation RMS n/a" in line and "+6.7% load" in line
    assert "propagation RMS 6.6%," in report.summary_line(dict(s, propagation_rms=0.066))


def test_a_run_is_compared_with_its_quasi_static_limit_by_interpolation():
    """report.against_static: a curve 3% above the limit's displacement-control curve past the
    peak, and the peak 2% above the limit's, reads +2% and 3% RMS."""
    rows = np.array([[1.0, 10.0, 0, 0, 0, 0], [2.0, 20.0, 0, 1, 0, 0], [1.9, 15.0, 0, 1, 0, 0],
                     [3.0, 16.0, 0, 1, 0, 0], [5.0, 12.0, 0, 1, 0, 0]])
    disp = np.linspace(0.5, 5.0, 200)
    static = np.interp(disp, [0, 1.0, 2.0, 3.0, 5.0], [0, 10.0, 20.0, 16.0, 12.0])
    load = np.where(disp >= 2.6, 1.03 * static, static)
    load[np.argmin(abs(disp - 2.0))] = 20.4
    s = report.against_static(rows, disp, load)
    assert s["static_peak_error"] == pytest.approx(0.02, rel=1e-12)
    assert s["static_propagation_rms"] == pytest.approx(0.03, rel=1e-9)


def _ringing(period=12.0, amplitude=0.05, n=3000, seed=1):
    """A synthetic run table: a DCB's static curve (load linear in the displacement up to the
    peak, where the first primary bond breaks and it falls 3%, then CBT's P ~ delta^-1/2), a small
    ring of the *period* [samples] before it and a ring of *amplitude* (of the peak) starting at
    the break, decaying over 10 periods, with noise. Returns (table, static load)."""
    rng = np.random.default_rng(seed)
    i = np.arange(n, dtype=float)
    disp = 2.0 * i / n
    broke = disp > 1.0
    static = np.where(broke, 0.97 * 50.0 / np.sqrt(np.maximum(disp, 1.0)), 50.0 * disp)
    ring = np.where(broke, amplitude * 50.0 * np.exp(-(i - n / 2) / (10 * period)), 0.004 * 50.0)
    load = static + ring * np.sin(2 * math.pi * (i - n / 2) / period) + rng.normal(0, 0.01, n)
    table = np.zeros((n, 12))
    table[:, 0], table[:, 1], table[:, 4] = disp, load, broke
    return table, static


@pytest.mark.parametrize("period", [7.5, 15.0, 40.0])
def test_ring_period_is_measured_from_the_load_before_the_first_primary_break(period):
    """report.ring_period: the period of a ring of 0.4% of the load before the first primary break
    (the rising load's quadratic trend removed) within 3%, whatever its length in samples."""
    table, _ = _ringing(period)
    assert report.ring_period(table) == pytest.approx(period, rel=0.03)


def test_a_load_without_a_ring_has_no_ring_period():
    """report.ring_period: a rising load with a cubic trend, steps (breaks of softening bonds) and
    noise but no ring has no spectral line, and no period (nan), so the load is not averaged."""
    rng = np.random.default_rng(2)
    n = 3000
    disp = np.linspace(0, 1.0, n)
    load = 50 * disp + 8 * disp ** 3 - 0.3 * np.cumsum(rng.random(n) < 0.003) + rng.normal(0, 0.01, n)
    table = np.zeros((n, 12))
    table[:, 0], table[:, 1] = disp, load
    assert math.isnan(report.ring_period(table))
    assert np.array_equal(report.averaged(load, report.ring_period(table)), report.smoothed(load))


def test_averaging_over_the_ring_leaves_the_static_peak():
    """report.averaged: a ring of 8% of the peak set off by the break (where the static load falls
    3%) puts the running median's peak 2% over the static one; the mean over RING_PERIODS periods
    leaves at most 1 / (pi RING_PERIODS) of the ring (the bound of a ring starting inside the
    window), against the static curve averaged alike (report.against_static's reference)."""
    table, static = _ringing(16.0, 0.08)
    period = report.ring_period(table)
    assert report.smoothed(table[:, 1]).max() / static.max() - 1 > 0.02
    ref = report.averaged(static, period).max()
    assert 0 < report.averaged(table[:, 1], period).max() / ref - 1 < 0.08 / (math.pi * report.RING_PERIODS)


def test_a_ringing_run_against_its_limit():
    """report.run_against_static: the synthetic run's first primary break at the limit's (+0.1%),
    its ring-averaged peak within the ring's bound over the limit's critical states (averaged
    alike), and a limit stiffened by 2% (a test's elastica) read 2% lower."""
    table, _ = _ringing(16.0, 0.08)
    d = np.r_[1.0, np.arange(1.01, 2.0, 0.01)]
    rows = np.column_stack([d, np.where(d > 1.0, 0.97 * 50.0 / np.sqrt(d), 50.0), np.zeros_like(d),
                            np.ones_like(d), np.zeros_like(d), np.zeros_like(d)])
    s = report.run_against_static(None, rows, table)
    assert s["crack_start_error"] == pytest.approx(0, abs=1e-3)
    assert 0 < s["static_peak_error"] < 0.08 / (math.pi * report.RING_PERIODS)
    stiff = report.against_static(rows, table[:, 0], report.averaged(table[:, 1], s["ring_period"]),
                                  s["ring_period"], np.full(len(table), 1.02))
    assert 1 + stiff["static_peak_error"] == pytest.approx((1 + s["static_peak_error"]) / 1.02, rel=1e-12)


@pytest.mark.slow
def test_the_ring_is_the_specimens_not_the_rates():
    """The ring a DCB slice's load shows before its first primary break has one period at two
    loading rates (within 5%): a mode of the specimen, which a slower loading does not take away
    (why report.averaged and the quasi-static checks average over it)."""
    periods = []
    for rate in (1.0, 0.5):
        p = dcb.params("paper", layers=2, model_width=1.62e-3, rate=rate, damping=0.2, target=2.6e-3,
                       interval=100, **{**SHORT, "model": "seven-bond"})
        test = dcb.DCB(p)
        rec = runner.Recorder(test, interval=p.interval, quiet=True)
        runner.run()
        periods.append(report.ring_period(rec.table))
    assert periods[0] > report.SMOOTHING_WINDOW
    assert periods[1] == pytest.approx(periods[0], rel=0.05)


@pytest.mark.parametrize("layers", [2, 4])
def test_tip_correction_puts_the_propagation_on_lefm(layers):
    """With every interface bond given eta G_c (``quasistatic.tip_energy_share``: Griffith's balance
    by the lattice's own compliance, nothing from LEFM), the static lattice's propagation branch
    is CBT's within 1.5% RMS at 2 and 4 layers: the arms bend as beams do and the critical states
    release G_c. Uncorrected, the first break of test 1 is 38% and 16% over CBT; corrected it
    comes below CBT by less than 6%, the interface's compliance lengthening the arms' root."""
    d = 1.62e-3 / layers
    t = dcb.DCB(dcb.params("paper", layers=layers, model_width=2 * d, tip_correction=True, **SHORT))
    assert 0.4 < t.eta < 0.9
    rows = quasistatic.crack_growth(t, breaks=3000, until=2.5 * t.theory["CBT"].peak[1])
    s = report.static_summary(t, rows)
    assert s["propagation_rms"] < 0.015
    assert -0.06 < s["first_primary_error"] < 0


def test_load_line_hinge_holds_the_slice_against_twist():
    """The load line of a hexagonal layer is every other row: in a two-row slice, one row, off the
    slice's centre. Free in y and in twist, the linear statics of the slice twists its arms by
    0.4-0.5 rad and shifts them sideways by 0.2-1.4 mm per mm of opening (this one and the fast
    DCB: nearly a mechanism, which a long DEM run turns into sliding of the arms after the peak).
    The hinge (the end section held in y and against twist, ``END_SECTION_HELD``) holds them:
    below 10 um sideways and 0.01 rad about x per mm (with only the pin, the middle layer's
    particles, held so: 22 um per mm)."""
    d = 0.81e-3
    test = dcb.DCB(dcb.params("paper", layers=2, model_width=2 * d, **SHORT))
    section = [int(i) for arm in ("load_upper", "load_lower") for i in test.lam.groups[arm]]
    assert all(set(O.bodies[i].state.blockedDOFs) == set(dcb.LOAD_LINE_HELD) for i in test.upper + test.lower)
    assert all(set(dcb.END_SECTION_HELD) <= set(O.bodies[i].state.blockedDOFs) for i in section)
    assert len(section) == 2 * len(test.upper + test.lower)  # two layers: the pin is one of them
    u, load, _ = quasistatic.opening(test)
    assert load > 0
    assert np.abs(u[:, 1]).max() < 1e-5
    assert np.abs(u[:, 3]).max() < 0.01


@pytest.mark.parametrize("bad", [dict(rate=0), dict(rate=-1.0), dict(target=float("nan")), dict(damping=1.0),
                                 dict(dt_safety=2.0), dict(dt_safety=1.35), dict(model_width=0.02), dict(interval=0),
                                 dict(a0=0.2), dict(layers=0), dict(GIc=-1.0), dict(model="two-bond"),
                                 dict(friction=-0.3), dict(model_rows=0), dict(model_rows=1000), dict(model_rows=1.5)])
def test_bad_parameters_name_the_field(bad):
    key = next(iter(bad))
    with pytest.raises(ValueError, match=key if key != "model" else "model"):
        dcb.DCB(dcb.params("fast", **bad))


def test_both_slice_widths_at_once_are_refused():
    with pytest.raises(ValueError, match="model_width.*model_rows"):
        dcb.DCB(dcb.params("paper", model_width=1e-3, model_rows=2))


@pytest.mark.parametrize("thickness, layers", [(3.24e-3, 3), (3.96e-3, 3), (3.0e-3, 2)])
def test_the_presets_slice_is_two_particle_rows_of_any_specimen(thickness, layers):
    """The ``fast`` slice is set in particle rows, so a thicker or thinner specimen (larger or
    smaller particles) still gets the two rows the seven-bond interface needs, and its forces are
    scaled by the specimen's width over the slice's."""
    t = dcb.DCB(dcb.params("fast", thickness=thickness, layers=layers, length=0.03, a0=0.01))
    d = thickness / 2 / layers
    ys = np.unique(np.round([b.state.pos[1] / d for b in O.bodies], 6))
    assert len(ys) == 2
    assert t.scale == pytest.approx(t.p.width / (2 * d), rel=1e-12)
    # a width the user gives replaces the preset's rows
    assert dcb.params("fast", model_width=4 * d).model_rows is None


def test_slow_down_switches_the_rate_at_its_displacement():
    """With slow_from, the load line moves at rate up to slow_from and at slow_rate after: the
    run to the target takes slow_from / rate + (target - slow_from) / slow_rate of time."""
    p = dcb.params("paper", layers=2, model_width=2 * 0.54e-3, length=0.03, a0=0.01, rate=0.5, damping=0.1,
                   target=0.6e-3, interval=50, slow_from=0.3e-3, slow_rate=0.25)
    t = dcb.DCB(p)
    runner.Recorder(t, interval=p.interval, quiet=True)
    runner.run()
    assert O.time == pytest.approx(0.3e-3 / 0.5 + 0.3e-3 / 0.25, rel=0.02)
    assert O.iter == pytest.approx(t.steps, rel=0.02)
    assert [O.bodies[i].state.vel[2] for i in t.upper] == pytest.approx([0.125] * len(t.upper))
    with pytest.raises(ValueError, match="slow_rate"):
        dcb.DCB(dcb.params("fast", slow_from=1e-3, slow_rate=0.0))
    with pytest.raises(ValueError, match="slow_rate"):
        dcb.DCB(dcb.params("fast", slow_rate=0.1))


def test_a_slice_too_narrow_for_its_arms_is_warned_about():
    """A 2-row slice of 6 layers is a third of an arm's thickness wide: its arms buckled sideways
    in DEM. The warning names the remedy; a 2-row slice of 3 layers (two thirds) passes quietly."""
    import warnings
    with pytest.warns(UserWarning, match="buckle sideways.*model_rows"):
        dcb.check_params(dcb.params("paper", layers=6, model_rows=2))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        dcb.check_params(dcb.params("paper", layers=3, model_rows=2))
