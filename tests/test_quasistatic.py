"""Quasi-static crack growth of the lattice (sequential linear statics) against LEFM.

These check the lattice itself, without inertia: calibration, strength (Eq. 9), energy split
and the tip-energy correction together: an error in the interface energies moves the
initiation loads by about half of it (P ~ G^1/2) and the DCB's propagation branch by three
quarters (P ~ G^3/4)."""
import dataclasses
import math

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from yade import O

from delam import control, dcb, els, enf, quasistatic, report, runner, statics


@pytest.mark.slow
def test_dcb_quasi_static_growth_follows_cbt():
    """The fast DCB lattice (3 layers, seven-bond, tip correction): the peak load is CBT's within
    the lattice's converged error (doc/results.md), and the propagation branch follows CBT's
    within 2% RMS (the tip correction's balance is by the lattice's compliance, not by CBT)."""
    t = dcb.DCB(dcb.params("fast"))
    rows = quasistatic.crack_growth(t, breaks=400, until=5e-3)
    s = report.static_summary(t, rows)
    assert s["peak_load_error"] == pytest.approx(0, abs=0.06)
    assert s["first_primary_error"] == pytest.approx(0, abs=0.10)
    assert s["propagation_rms"] < 0.02
    # the crack advances: primary bonds keep breaking further from the load line
    x = rows[rows[:, 3] == 1, 2]
    assert x.max() > t.p.a0 * 1e3 + 5


@pytest.mark.parametrize("test,cls", [("ELS", els.ELS), ("FRMM", els.FRMM)])
@pytest.mark.slow
def test_full_size_els_frmm_initiation(test, cls):
    """Full-size ELS and FRMM slices with their fast presets' interface (the tip correction on):
    the first primary bond fails near the CBT peak load, the peak is CBT's, and the FRMM's broken
    bonds record the LEFM mode partition G_I/G_II = 4/3. The window is the refined lattice's
    (doc/results.md, "The tip-energy rule": the corrected mode II lattice, the same at every
    spacing, and the uncorrected one converging to it): up to 7% under CBT and little above it,
    so that interface energies 20% off (P ~ G^1/2: 10%) fall outside it."""
    t = cls(els.params(test, "fast"))
    p_c, d_c = t.theory["CBT"].peak
    rows = quasistatic.crack_growth(t, breaks=400, until=1.05 * d_c)
    s = report.static_summary(t, rows)
    assert -0.07 < s["first_primary_error"] < 0.04
    assert -0.07 < s["peak_load_error"] < 0.04
    if test == "FRMM":
        assert s["mode_mixity"] == pytest.approx(4 / 3, rel=0.15)
    else:
        assert s["mode_mixity"] < 0.1  # mode II


def _first_primary_error(test):
    """Load of the lattice's first primary break (quasi-static) against the CBT peak, - 1."""
    _, arr = statics.interface_bonds()
    first = next(b for b in quasistatic.break_sequence(test) if arr["primary"][b["bond"]])
    return first["load"] / test.theory["CBT"].peak[0] - 1


def _short_dcb(layers, **kw):
    return dcb.DCB(dcb.params("fast", length=0.06, a0=0.02, layers=layers, model_width=2 * 1.62e-3 / layers, **kw))


def _short_enf(layers, **kw):
    return enf.ENF(enf.params("fast", half_span=0.04, overhang=0.002, a0=0.03, layers=layers,
                              model_width=2 * 1.525e-3 / layers, **kw))


@pytest.mark.slow
@pytest.mark.parametrize("make,layers", [(_short_dcb, (3, 4)), (_short_enf, (2, 3))], ids=["DCB", "ENF"])
def test_tip_correction_takes_out_the_bond_spacing(make, layers):
    """The tip-energy share (``quasistatic.tip_energy_share``, one rule for every mode) is what the
    bond spacing takes from the lattice's critical states: with it the first primary break of the
    quasi-static lattice comes at the same load, within 1%, at two spacings, in mode I (DCB) and in
    mode II (ENF, whose softening bonds ahead of the tip break long before the first primary bond),
    though the share is measured on the crack's growth after that break. The same lattices
    uncorrected move by several per cent in mode I (asserted for the DCB)."""
    fine, coarse = (_first_primary_error(make(n)) for n in layers)
    assert fine == pytest.approx(coarse, abs=0.01)
    if make is _short_dcb:
        plain = [_first_primary_error(make(n, tip_correction=False)) for n in layers]
        assert plain[0] - plain[1] > 0.03


@pytest.mark.parametrize("kn", [1.2e12, 1.2e11], ids=["stiff", "soft"])
def test_the_tip_share_of_a_long_dcb_is_that_of_its_cut_ligament(kn, monkeypatch):
    """The tip-energy share is measured on the specimen cut to 10 decay lengths of ligament
    (``DCB.tip_specimen``): on the paper's 180 mm DCB (2-row slice), at the paper's interface and
    at a tenth of its stiffness (decay length 3.2 and 5.3 mm), it is the whole specimen's within
    0.5% (the measurement's own resolution: which of two nearly equal breaks comes first), while a
    cut at one decay length is off by more than 3% at the paper's."""
    p = dcb.params("accurate", length=0.18, a0=0.05, target=12e-3, kn=kn)
    cut = dcb.DCB(p)
    assert cut.tip_specimen().length < 0.6 * p.length
    whole = quasistatic.tip_energy_share(dcb.DCB(dataclasses.replace(p, tip_correction=False))).share
    assert cut.eta == pytest.approx(whole, rel=0.005)
    if kn == 1.2e12:
        monkeypatch.setattr(dcb, "TIP_LIGAMENT", 1.0)
        assert abs(dcb.DCB(p).eta / whole - 1) > 0.03


def _limit_path(rows):
    """The short DCB of *rows* rows across its width, corrected: its critical states' displacement-
    control curve (``TipShare.start``) and the primary breaks' states as the rule sees them."""
    t = dcb.DCB(dcb.params("fast", length=0.06, a0=0.02, layers=3, model_width=rows * 1.62e-3 / 3))
    start = t.tip.start
    area, first, last = quasistatic.tip_window(t, statics.interface_bonds()[1])
    k = np.flatnonzero(start[:, 3])[first:last + 1]  # the rule's cells
    every = np.c_[np.arange(len(k)), start[k, 1], start[k, 0] * 1e-3 / start[k, 1]]
    return quasistatic.displacement_control(start), start[k[0], 0], every, area, t.p.GIc


@pytest.mark.slow
def test_the_tip_share_makes_the_limit_the_same_at_any_model_width():
    """On 6 rows across the width a column of the crack front breaks at once, its later bonds at
    critical loads below the first's, which the lattice passes within the jump; the tip share
    measures G on the states the displacement-control path reaches (``path_release_rate``). So the
    corrected lattice's limit, the peaks of its curve after the first cell, is the 2-row slice's
    at the same openings within 0.7% on average: the share takes out what the model's width does
    to a break, as it takes out the spacing. G over every primary break's state instead (the rule
    before) reads these 6 rows' corrected states more than 1.5% under G_c, and that rule's share
    put their loads higher by half as much (P ~ G^(1/2) at a given state)."""
    (d2, p2), start2, _, _, _ = _limit_path(2)
    (d6, p6), start6, every, area, gc = _limit_path(6)
    x = np.linspace(max(start2, start6), min(d2[-1], d6[-1]), 50)
    assert np.interp(x, d6, p6).mean() / np.interp(x, d2, p2).mean() == pytest.approx(1.0, abs=0.007)
    assert quasistatic.path_release_rate(every, area) / gc < 0.985


def test_a_crack_that_jumps_over_the_tip_shares_cells_is_measured_to_the_next_state_on_its_path():
    """The ENF's crack starts unstably: of the primary breaks of the window's two cells, few come
    on the displacement-control path, and within one cell fewer than the two a release rate
    needs. The window then goes on to the next state on the path: over one cell the share is the
    one over the two that hold it (not an error, nor a sum over states the lattice never carries)."""
    t = enf.ENF(enf.params("fast", tip_correction=False))
    one, two = (quasistatic.tip_energy_share(t, cells=n).share for n in (1, 2))
    assert 0.5 < one < 1.0 and one == pytest.approx(two, rel=1e-12)


@pytest.mark.parametrize("make", [_short_dcb, _short_enf], ids=["DCB", "ENF"])
def test_the_tip_shares_break_sequence_is_the_corrected_lattices_limit(make, monkeypatch):
    """The critical states the tip share was measured on (``TipShare.start``: the sequence at
    eta = 1, every load and displacement times sqrt(eta)) are the corrected lattice's own: its break
    sequence breaks the same bonds in the same order at the same loads and displacements, in mode
    I and in mode II (whose crack faces press). So a run's summary has its peak against the
    limit's at no extra cost (``report.start_against_static``): a curve 5% over the limit's (ring
    averaged alike) reads +5%, and a curve whose peak lies past those states reads nothing."""
    monkeypatch.setattr(dcb, "TIP_LIGAMENT", 1e3)  # measured on this very lattice, not cut
    t = make(3)
    assert t.tip_specimen() is t.p
    start = t.tip.start
    rows = quasistatic.crack_growth(t, breaks=len(start), until=math.inf)
    assert np.count_nonzero(start[:, 3]) > 3 and len(rows) == len(start)
    assert np.array_equal(rows[:, 2:4], start[:, 2:4])
    assert np.allclose(rows[:, :2], start[:, :2], rtol=1e-6, atol=0)
    assert np.allclose(rows[:, 4:].sum(0), start[:, 4:].sum(0), rtol=1e-6)
    s_disp, _ = quasistatic.displacement_control(start)
    disp = np.linspace(0, s_disp[-1], 400)
    run = 1.05 * report.averaged(report.static_curve(start, disp), 7.0)
    assert report.start_against_static(t, disp, run, 7.0) == pytest.approx(0.05, abs=1e-9)
    later = np.r_[run, run.max() * 1.1]  # its peak beyond the last state
    assert math.isnan(report.start_against_static(t, np.r_[disp, 1.2 * s_disp[-1]], later, 7.0))


class _Direct:
    """A direct solve of every state, in place of ``statics.UpdatedSolver``."""

    def __init__(self, held, mechanism=None):
        self.held, self.mechanism = held, mechanism

    def solve(self, k, u, f=None):
        return statics.solve(k, self.held, u, f, self.mechanism)


def _counted(made):
    """``statics.UpdatedSolver`` that appends each solver it makes to *made*."""

    class Counted(statics.UpdatedSolver):
        def __init__(self, *args, **kw):
            super().__init__(*args, **kw)
            made.append(self)

    return Counted


@pytest.mark.parametrize("make", [_short_dcb, _short_enf], ids=["DCB", "ENF"])
def test_the_break_sequence_on_one_factorisation_is_that_of_direct_solves(make, monkeypatch):
    """``statics.UpdatedSolver`` (one factorisation for the break sequence, each break a low-rank
    change): the same bonds break in the same order as with a direct solve of every state, at the
    same loads to 1e-7 (the lattice's ill-conditioning, not the identity's error, sets the
    rounding), in mode I and in mode II with its pressed crack faces, and it refactorises rarely."""
    test = make(3, tip_correction=False)
    made = []
    Counted = _counted(made)

    runs = {}
    for name, solver in (("updated", Counted), ("direct", _Direct)):
        monkeypatch.setattr(statics, "UpdatedSolver", solver)
        runs[name] = quasistatic.crack_growth(test, breaks=30, until=math.inf)
    updated, direct = runs["updated"], runs["direct"]
    assert len(updated) == len(direct) == 30
    assert np.array_equal(updated[:, 2:4], direct[:, 2:4])  # the bond broken (its x, whether primary)
    np.testing.assert_allclose(updated[:, :2], direct[:, :2], rtol=1e-7)
    assert made[0].factorisations <= 10


@pytest.mark.slow
def test_a_wide_lattice_keeps_its_break_sequence_on_one_factorisation(monkeypatch):
    """The tip share of the main job's lattice four rows wide (its bonds still interactions): the
    identity's refined solutions reach a direct solve's residual on the factorised A0, but measured
    through the unscaled product K (T x) they stalled above its bound (the rounding of a
    near-mechanism's mode, which both solutions carry) and refactorised at many breaks
    (doc/benchmarks.md). Measured on A0 they stay on one factorisation, with the bonds, loads and
    share of direct solves."""
    made = []
    Counted = _counted(made)

    tips = {}
    for name, solver in (("updated", Counted), ("direct", _Direct)):
        monkeypatch.setattr(statics, "UpdatedSolver", solver)
        tips[name] = dcb.DCB(dcb.params("fast", model_rows=4)).tip
    updated, direct = tips["updated"].start, tips["direct"].start
    assert len(updated) == len(direct) > 100
    assert np.array_equal(updated[:, 2:4], direct[:, 2:4])  # the bond broken (its x, whether primary)
    np.testing.assert_allclose(updated[:, :2], direct[:, :2], rtol=1e-7)
    assert tips["updated"].share == pytest.approx(tips["direct"].share, rel=1e-7)
    assert len(made) == 1 and made[0].factorisations <= 2


def _spring_chain(n, spread, cut, seed=1):
    """Stiffness matrix of a chain of n DOFs with springs to the next and the next but one, their
    stiffnesses spread log-uniformly over 10^+-*spread*, with every fifth of the first *cut*
    next-but-one springs removed."""
    rng = np.random.default_rng(seed)
    pairs = [(i, i + step) for step in (1, 2) for i in range(n - step)]
    k = 10 ** rng.uniform(-spread, spread, len(pairs))
    second = [m for m, (i, j) in enumerate(pairs) if j - i == 2]
    keep = np.ones(len(pairs), bool)
    keep[second[:5 * cut:5]] = False
    i, j = np.array(pairs).T[:, keep]
    k = k[keep]
    return coo_matrix((np.r_[k, k, -k, -k], (np.r_[i, j, i, j], np.r_[i, j, j, i])), shape=(n, n)).tocsr()


def test_the_identity_is_held_to_what_a_direct_solve_attains():
    """On a lattice whose direct solve's own residual lies above ``UpdatedSolver``'s *rtol* (a
    wide one; here a chain whose springs span eight decades) a sequence of low-rank changes still
    runs on one factorisation, its solutions those of direct solves to the conditioning's
    rounding: the identity is held to the direct solve's residual, not to an *rtol* no solution
    reaches (which refactorised at every change)."""
    n = 400
    held = np.zeros(n, bool)
    held[[0, n - 1]] = True
    u0 = np.zeros(n)
    u0[-1] = 1.0
    solver = statics.UpdatedSolver(held, rtol=1e-12)
    for cut in range(40):
        k = _spring_chain(n, 4, cut)
        u = solver.solve(k, u0.copy())
        direct = statics.solve(k, held, u0.copy())
        np.testing.assert_allclose(u, direct, rtol=0, atol=1e-6 * np.abs(direct).max())
    assert solver.attainable > 1e-12  # the case: above rtol
    assert solver.factorisations == 1


def test_a_check_due_at_the_target_does_not_wait():
    """``runner.QuasiStaticCheck``: a check due while a primary break is in its window waits for a
    window without one, but not the last, due at the target: the recorder pauses the run after
    that sample, and a wait would lose the check."""
    from types import SimpleNamespace
    at = [0.0]  # the load-point displacement [m]
    test = SimpleNamespace(displacement=lambda: at[0], target=1e-3, broken_counts=lambda: (5, 0))
    recorder = SimpleNamespace(rows=[], hooks=[])
    check = runner.QuasiStaticCheck(test, recorder, after=4)
    made = []
    check.check = lambda load, window: made.append(at[0]) or True
    check.window = lambda: report.SMOOTHING_WINDOW  # no ring measured
    check.rows, check.next, check.step = [()] * 2, 0.75, 0.25  # two checks made; the next at 0.75 mm

    def sample(mm, primary):
        at[0] = mm * 1e-3
        recorder.rows.append((mm, 10.0, 0, 0, primary) + (0,) * 7)
        check.sample()

    for k in range(report.SMOOTHING_WINDOW):
        sample(0.7 + 0.001 * k, 4)
    sample(0.75, 5)  # due, with a primary break in the window: it waits
    assert made == []
    for k in range(report.SMOOTHING_WINDOW):
        sample(0.751 + 0.001 * k, 5)
    assert made == [pytest.approx(0.75e-3, abs=2e-5)]
    check.rows = [()] * 3
    sample(0.99, 5)
    sample(1.0, 6)  # at the target, a primary break in the window: it checks now
    assert made[1:] == [pytest.approx(1e-3)]


def test_the_check_past_the_peak_is_made_though_the_load_rises_back_while_it_waits():
    """``runner.QuasiStaticCheck``: the check just past the peak, due once the load falls *drop*
    below its highest with a primary bond broken, waits while primary bonds break in its window,
    at most one window without a ring. An unstable crack's load rises back over the drop in that
    time (as an ELS's does): the check stays due, and is made within the window's wait."""
    from types import SimpleNamespace
    at, load, primary = [0.0], [10.0], [0]
    test = SimpleNamespace(displacement=lambda: at[0], target=1e-3, broken_counts=lambda: (primary[0], 0))
    recorder = SimpleNamespace(rows=[], hooks=[])
    check = runner.QuasiStaticCheck(test, recorder, drop=0.02, after=4)
    made = []
    check.check = lambda load, window: made.append(at[0]) or True
    check.window = lambda: report.SMOOTHING_WINDOW  # no ring measured
    check.averaged_load = lambda window: load[0]

    def sample(mm, p, broken):
        at[0], load[0], primary[0] = mm * 1e-3, p, broken
        recorder.rows.append((mm, p, 0, 0, broken) + (0,) * 7)
        check.sample()

    for k in range(3 * report.SMOOTHING_WINDOW):
        sample(0.001 * k, 10.0, 0)  # the peak: 10 N, no primary bond broken
    first = 0.1
    for k in range(4 * report.SMOOTHING_WINDOW):  # past it: a primary bond breaks at every sample,
        sample(first + 0.001 * k, 9.0 if k % 2 == 0 else 9.9, k + 1)  # the load 10% and 1% under the peak
    assert len(made) == 1
    assert made[0] <= (first + 0.001 * (report.SMOOTHING_WINDOW + 1)) * 1e-3


def test_a_check_waits_at_most_a_fifth_of_the_way_left():
    """``runner.QuasiStaticCheck``: a due check waits up to four windows of the ring for one
    without a primary break, but not past a fifth of the way left to the target: where the ring
    is slow against the sampling (an FRMM's), four windows would span the crack's whole growth
    and the check would come at the target."""
    from types import SimpleNamespace
    at, primary = [0.0], [0]
    test = SimpleNamespace(displacement=lambda: at[0], target=1e-3, broken_counts=lambda: (primary[0], 0))
    recorder = SimpleNamespace(rows=[], hooks=[])
    check = runner.QuasiStaticCheck(test, recorder, after=4)
    made = []
    check.check = lambda load, window: made.append(at[0]) or True
    check.window = lambda: 200  # a ring of 100 samples a period
    check.averaged_load = lambda window: 10.0

    def sample(mm, broken):
        at[0], primary[0] = mm * 1e-3, broken
        recorder.rows.append((mm, 10.0, 0, 0, broken) + (0,) * 7)
        check.sample()

    for k in range(300):
        sample(0.0001 * k, 1)
    check.rows, check.next, check.step = [()], 0.1, 0.225  # the next check due at 0.1 mm
    for k in range(900):  # a primary bond breaks at every sample, 1 um apart
        sample(0.1 + 0.001 * k, k + 2)
        if made:
            break
    assert made == [pytest.approx((0.1 + 0.9 / 5) * 1e-3, abs=2e-6)]


def test_displacement_control_path():
    """Critical states that do not open further than an earlier one are unstable breaks: the
    displacement-control curve keeps only the states that set a new largest displacement."""
    rows = np.array([[1.0, 10, 0, 0, 0, 0], [0.9, 9, 0, 0, 0, 0], [1.2, 11, 0, 1, 0, 0], [1.1, 9, 0, 1, 0, 0],
                     [1.5, 8, 0, 1, 0, 0]])
    d, p = quasistatic.displacement_control(rows)
    assert d.tolist() == [1.0, 1.2, 1.5] and p.tolist() == [10, 11, 8]


@pytest.mark.slow
def test_the_runs_distance_from_quasi_static_vanishes_as_its_rate_falls(tmp_path):
    """runner.QuasiStaticCheck: the load against the quasi-static load of the run's own crack state
    (linear statics with its broken bonds; where that state is past critical, F > 1, the load at
    which it became critical; where its crack ran ahead, the state with its last advances undone,
    ``quasistatic.distance``). Opened slowly (0.1 m/s, damped) a small DCB stays
    within 3% of it past the peak and 3% RMS after; ten times faster it is more than twice that
    from it past the peak (its crack runs ahead: it carries less than its limit), and only that
    run's summary warns."""
    from delam import report, runner
    d = 1.08e-3 / 2
    out = {}
    for rate in (0.1, 1.0):
        p = dcb.params("paper", layers=2, model_width=2 * d, length=0.03, a0=0.01, rate=rate, damping=0.2,
                       target=1.5e-3, interval=100)
        _, _, s = runner.run_test(p, dcb.DCB, prefix=str(tmp_path / f"r{rate}"), quiet=True, checkpoint=0)
        rows = np.loadtxt(tmp_path / f"r{rate}-quasistatic.csv", delimiter=",", skiprows=1, ndmin=2)
        assert len(rows) == s["quasi_static_checks"] >= 4
        assert rows[0, 0] == pytest.approx(s["peak_displacement"], rel=0.1)  # just past the peak
        # where the crack lags (F > 1) the distance is against the load at which its state became
        # critical, static / sqrt(F); where it may be ahead (F < 1), against the statics of its state
        # with its last advances undone (restored bonds), which carries more
        load, static, index, restored, reference, dist = rows[:, 1:].T
        assert np.allclose(dist, load / reference - 1, rtol=1e-12)
        lag = index > 1
        assert np.allclose(reference[lag], static[lag] / np.sqrt(index[lag]), rtol=1e-8)  # the CSV keeps 9 digits
        assert np.all(restored[lag] == 0) and np.all(reference[~lag & (restored == 0)] == static[~lag & (restored == 0)])
        if rate < 1:  # the restored bonds carry more; at 1 m/s a broken bond's faces may press, and its
            # crack-face spring (stiffer in compression than the bond) is gone once it is restored
            assert np.all(reference[restored > 0] > static[restored > 0])
        assert np.all(reference > 0)
        out[rate] = s
    slow, fast = out[0.1], out[1.0]
    # after the peak each of this 2-layer lattice's breaks is a large jump, and the slow run's checks
    # there move with the rounding of one sum (the CHANGELOG of 2026-12-22)
    assert abs(slow["quasi_static_peak"]) < 0.03 and slow["quasi_static_rms"] < 0.03
    assert abs(fast["quasi_static_peak"]) > 2 * abs(slow["quasi_static_peak"])
    assert "WARNING" in report.summary_line(fast) and "WARNING" not in report.summary_line(slow)


def test_a_crack_that_lags_is_measured_against_the_load_at_which_it_became_critical(monkeypatch):
    """A lattice at 1.2 times the opening of its first break with no bond broken (a run whose
    crack lags), carrying the static load of its crack state: the distance against that load
    would be 0, but the failure index there is 1.44, the state became critical at 1/1.2 of the
    load, and the run is 20% from quasi-static (``quasistatic.distance``). The opening is set as
    the run's displacement; the lattice's geometry is that of the start (linear statics)."""
    t = _short_dcb(2)
    first = next(quasistatic.break_sequence(t))["scale"]  # mm of opening at the first break
    d = 1.2 * first
    monkeypatch.setattr(t, "displacement", lambda: d * 1e-3)
    per_mm = quasistatic.opening(t)[1]
    out = quasistatic.distance(t, per_mm * d)
    assert out["static"] == pytest.approx(per_mm * d, rel=1e-9)
    assert out["failure_index"] == pytest.approx(1.44, rel=1e-9)
    assert out["distance"] == pytest.approx(0.2, rel=1e-9)


def test_the_statics_of_a_check_are_stiffened_as_the_beam_by_its_elastica(monkeypatch):
    """A short ELS (2 layers, L = 50 mm), its scene undeformed, asked about 4 mm of deflection with
    no bond broken, carrying its linear static load times its elastica's stiffening
    (``ELS.geometric_stiffening``, more than 1% there): the positions carry none of that
    deflection, so the check's static load is the linear one times that factor (in a run, whose
    positions carry it, the factor is 1: the test below), and the distance is
    then only the crack's lag (the state became critical at 1/sqrt(F) of that load, the test
    above); a DCB's static load (no elastica) is the linear one."""
    t = els.ELS(els.params("ELS", "fast", length=0.05, clamp=0.01, layers=2, model_width=2 * 0.7625e-3, a0=0.022))
    d = 4.0  # mm
    monkeypatch.setattr(t, "displacement", lambda: d * 1e-3)
    g = t.geometric_stiffening(d * 1e-3)
    assert g > 1.01
    per_mm = quasistatic.opening(t)[1]
    out = quasistatic.distance(t, per_mm * d * g)
    assert out["static"] == pytest.approx(per_mm * d * g, rel=1e-9)
    assert out["failure_index"] > 1 and out["distance"] == pytest.approx(math.sqrt(out["failure_index"]) - 1, rel=1e-9)


@pytest.mark.slow
def test_a_check_s_statics_carry_what_the_dem_carries_at_rest(tmp_path):
    """A short ELS (2 layers, L = 50 mm; ``tests/test_control.py``'s) run past its peak at
    `fast`, its crack grown, then held: the load line stopped, no bond let break (the
    interface's energies a million times larger), the particles damped to rest. At rest the DEM
    carries the load its crack state carries quasi-statically at that displacement, with the
    beam's rotations as they are: the check's static load (``quasistatic.distance``, linear
    statics about the positions now) is within 0.75% of it. With the elastica's factor applied
    on top of the deformed statics (counted twice) it read above that bound. The statics' failure
    index (the largest over the interface, the check's crack-lag F) is within 1.5% of the DEM's
    own index of the crack front at rest (on the paper's ELS, whose beam turns further, the
    statics' reads higher, set by a softening bond: doc/results.md, "A rise that acts at once")."""
    p = els.params("ELS", "fast", length=0.05, clamp=0.01, layers=2, model_width=2 * 0.7625e-3, a0=0.022,
                   interval=100, tolerance=0.04, target=3.2e-3)
    test, _, _ = runner.run_test(p, els.ELS, prefix=str(tmp_path / "els"), quiet=True, checkpoint=0)
    assert test.broken_counts()[0] > 4  # the crack has grown
    energies, broken = [(r.GIc, r.GIIc) for r in test.lam.roles.values()], test.broken_counts()
    at = quasistatic.rest(test)
    rest = at["load"]
    assert at["kinetic"] < 1e-9 * rest * at["displacement"] * 1e-3  # at rest
    assert [(r.GIc, r.GIIc) for r in test.lam.roles.values()] == energies  # restored
    assert test.broken_counts() == broken  # in the run's crack state
    check = quasistatic.distance(test, rest)
    assert quasistatic.geometric_stiffening(test, check["displacement"]) > 1.005  # the factor would matter
    assert check["static"] == pytest.approx(rest, rel=0.0075)
    # the largest failure index (Eq. 10) of this state by the statics (the check's crack-lag F, every interface bond)
    # against the DEM's own crack front's in one step at rest: on this short arm's small rotations they agree
    O.run(1, True)
    assert check["failure_index"] == pytest.approx(control.front_index(test), rel=0.015)


@pytest.mark.parametrize("kw,name", [(dict(damping=1.0), "damping"), (dict(damping=math.nan), "damping"),
                                     (dict(steps=0), "steps"), (dict(steps=10, max_steps=5), "steps"),
                                     (dict(steps=math.nan), "steps"),
                                     (dict(tol=0.0), "tol")])
def test_rest_refuses_settings_that_cannot_bring_a_scene_to_rest(kw, name):
    """``quasistatic.rest`` names the bad setting before it touches the scene."""
    t = dcb.DCB(dcb.params("fast", length=0.03, a0=0.01, layers=2, model_width=1.62e-3))
    velocity = tuple(O.bodies[t.loaded[0]].state.vel)
    with pytest.raises(ValueError, match=name):
        quasistatic.rest(t, **kw)
    assert tuple(O.bodies[t.loaded[0]].state.vel) == velocity and t.rate > 0


def test_a_crack_that_ran_ahead_is_measured_against_the_state_the_limit_stops_at(monkeypatch):
    """A short DCB's quasi-static break sequence (``break_sequence``: each state's critical opening,
    the scale) cut at three primary breaks p0 < p1 < p2, and an opening d between the scales of
    states p0 and p1 (both below p2's): quasi-statically the crack stands at state p1 there (the
    first state whose scale exceeds d). A run whose crack has run on to state p2 (its breaks in
    that order, one per step) and carries p1's static load is at quasi-static: undoing its last
    crack advance (p1 to p2) leaves a sub-critical state, the one before (p0) is critical, so the
    distance is against p1's load and vanishes, where p2's own statics would put it above. A run
    at state p1 is measured against its own statics: undoing its advance makes it critical. Just
    below p1's scale, within the span its load was averaged over, the limit's jump to p2 cannot be
    told from the run's: a run at p2 carrying p2's load is then at quasi-static too."""
    import itertools
    from delam import breaks
    t = dcb.DCB(dcb.params("fast", length=0.06, a0=0.02, layers=2, model_width=1.62e-3, fast_bonds=False))
    _, arr = statics.interface_bonds()
    seq = list(itertools.islice(quasistatic.break_sequence(t), 80))
    scale = np.array([b["scale"] for b in seq])
    primary = [n for n, b in enumerate(seq) if arr["primary"][b["bond"]]]
    p0, p1, p2 = next((a, b, c) for a, b, c in zip(primary, primary[1:], primary[2:])
                      if scale[:b].max() < min(scale[b], scale[c]) and scale[a] == scale[:b].max())
    d = 0.5 * (scale[p0] + min(scale[p1], scale[p2]))
    monkeypatch.setattr(t, "displacement", lambda: d * 1e-3)
    pairs = np.c_[arr["id1"], arr["id2"]][[b["bond"] for b in seq]]
    load_of = lambda n: seq[n]["load"] / seq[n]["scale"] * d  # state n's static load at d [N]

    def broken(n):  # the scene and its break record with the first n bonds of the sequence broken
        for k, (i, j) in enumerate(pairs):
            O.interactions[int(i), int(j)].phys.bonded = k >= n
        monkeypatch.setattr(breaks, "break_record", lambda law: dict(ids=pairs[:n], iter=np.arange(n)))

    def run_at(n):
        broken(n)
        return quasistatic.distance(t, load_of(p1))

    ahead = run_at(p2)
    assert ahead["static"] == pytest.approx(load_of(p2), rel=1e-6) and ahead["static"] < load_of(p1)
    assert ahead["failure_index"] < 1 and ahead["restored"] == p2 - p1
    assert ahead["reference"] == pytest.approx(load_of(p1), rel=1e-6)
    assert abs(ahead["distance"]) < 1e-6
    own = run_at(p1)
    assert own["restored"] == 0 and own["reference"] == own["static"] == pytest.approx(load_of(p1), rel=1e-6)
    d = scale[p1] * (1 - 1e-4)
    broken(p2)
    sharp = quasistatic.distance(t, load_of(p2))
    assert sharp["restored"] == p2 - p1 and sharp["distance"] == pytest.approx(load_of(p2) / load_of(p1) - 1, rel=1e-5)
    assert sharp["distance"] < -0.01
    blurred = quasistatic.distance(t, load_of(p2), span=0.01 * d)
    assert blurred["restored"] == 0 and abs(blurred["distance"]) < 1e-6


@pytest.mark.parametrize("value", [0.0, -0.01, 1.0, math.nan])
def test_a_tolerance_that_cannot_work_is_refused(value):
    with pytest.raises(ValueError, match="tolerance"):
        dcb.DCB(dcb.params("fast", tolerance=value))


@pytest.mark.parametrize("worst,shown", [(0.0204, "+2.04%"), (-0.035, "-3.5%"), (0.02, None)])
def test_the_warning_shows_a_distance_beyond_the_tolerance_as_beyond_it(worst, shown):
    """The summary's warnings (``report.quasi_static_text`` for the checks, ``report.start_warning``
    for the peak against the limit's start) come only beyond the tolerance (2% here), and a
    distance just beyond it is not printed as the tolerance itself ("+2.0%")."""
    s = dict(quasi_static_checks=3, quasi_static_peak=worst, quasi_static_rms=0.01, quasi_static_max=worst,
             tolerance=0.02, controlled=True)
    text = report.quasi_static_text(s)
    if shown is None:
        assert "WARNING" not in text
    else:
        assert f"WARNING: the run strays {shown} from quasi-static" in text
    # the peak against the limit's start (report.start_text, its warning start_warning) alike
    start = dict(start_static_peak_error=worst, tolerance=0.02, controlled=True)
    assert report.start_text(start) == f"; peak {100 * worst:+.1f}% over the quasi-static limit's, from the tip share's break sequence"
    text = report.start_warning(start)
    assert ("WARNING" in text) == (shown is not None)
    if shown is not None:
        assert f"WARNING: the peak strays {shown} from the lattice's quasi-static peak" in text
