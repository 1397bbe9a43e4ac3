"""MMB (mixed-mode bending, ASTM D6671): the standard's LEFM against its own parts and the
energy release, the lever as a constraint in the statics and in the DEM run, and bad input."""
import numpy as np
import pytest
from yade import O

from delam import lefm, mmb, quasistatic, runner
from scenetest import run_against_statics

#: AS4/PEEK as the MMB's defaults, on the standard's usual half-span (SI).
MAT = dict(E11=122.7e9, E22=10.1e9, G13=5.5e9, h=1.56e-3, B=25.4e-3)
L, A0 = 0.051, 0.034
#: A short MMB of 2 layers per arm in a 2-row slice (a0/L = 0.625), no tip correction.
SHORT = dict(half_span=0.04, overhang=0.002, a0=0.025, layers=2, model_width=2 * 0.78e-3, tip_correction=False)


def bk():
    return lefm.criterion(969.0, 1719.0, "BK", eta=2.284)


@pytest.mark.parametrize("ratio", [0.1, 0.2, 0.5, 0.8, 0.95])
@pytest.mark.parametrize("a", [0.02, A0, 0.045])
def test_lever_length_gives_the_requested_mode_ratio(ratio, a):
    """The standard's c(ratio) put into the standard's G_I and G_II gives the ratio back; the
    critical load puts the criterion's index at 1."""
    d1, d2 = lefm.root_rotation(MAT["E11"], MAT["E22"], MAT["G13"], MAT["h"])
    c = lefm.lever_length(ratio, a, L, d1, d2)
    t = lefm.MMB(**MAT, L=L, c=c, a0=a, crit=bk())
    assert t.mode_ratio(a) == pytest.approx(ratio, abs=1e-12)
    gI, gII = t.release_rates(t.critical_load(a), a)
    assert bk().failureIndex([gI], [gII])[0] == pytest.approx(1.0, rel=1e-12)
    assert gI + gII == pytest.approx(lefm.critical_energy(bk(), ratio), rel=1e-12)


@pytest.mark.parametrize("c", [L / 3, 0.03, 0.05, 0.1])
def test_mmb_is_a_dcb_plus_an_enf_and_releases_what_its_compliance_says(c):
    """C_MMB = C_DCB ((3c - L)/4L)^2 + C_ENF ((c + L)/L)^2 with the DCB's and the ENF's own classes
    (Reeder and Crews' superposition), and G_I + G_II = P^2/(2B) dC/da (Irwin-Kies) to 1e-6."""
    t = lefm.MMB(**MAT, L=L, c=c, a0=A0, crit=bk())
    dcb = lefm.DCB(*MAT.values(), a0=A0, GIc=969.0)
    enf = lefm.ENF(*MAT.values(), L=L, a0=A0, GIIc=1719.0)
    expected = dcb.compliance(A0) * ((3 * c - L) / (4 * L)) ** 2 + enf.compliance(A0) * ((c + L) / L) ** 2
    assert t.compliance(A0) == pytest.approx(expected, rel=1e-12)
    P, da = 100.0, 1e-6
    dC = (t.compliance(A0 + da) - t.compliance(A0 - da)) / (2 * da)
    assert sum(t.release_rates(P, A0)) == pytest.approx(P ** 2 / (2 * MAT["B"]) * dC, rel=1e-6)
    if c == L / 3:
        assert t.mode_ratio(A0) == pytest.approx(1.0)  # the lever's shortest length: pure mode II


@pytest.mark.parametrize("ratio", [0.0, 1.0, -0.2, float("nan"), 0.02])
def test_impossible_mode_ratios_are_refused(ratio):
    with pytest.raises(ValueError, match="ratio"):
        lefm.lever_length(ratio, A0, L, *lefm.root_rotation(MAT["E11"], MAT["E22"], MAT["G13"], MAT["h"]))


def test_the_statics_hold_the_lever_in_equilibrium_near_cbt():
    """The lattice's linear statics with the lever's free rotation: the lever pulls the hinge and
    pushes the saddle in the ratio c / (c + L) (its moment balance about the saddle), the load is
    work-conjugate to the load point's travel (1/2 P delta = the strain energy), and the
    stiffness lies within 12% of CBT (two coarse layers are more compliant)."""
    t = mmb.MMB(mmb.params("fast", ratio=0.5, **SHORT))
    u, load, energy = quasistatic.opening(t)
    k = quasistatic.statics.stiffness_matrix()
    _, f = quasistatic.solve(t, k, t.static_contacts())
    t_h = sum(f[6 * i + 2] for i in t.upper)
    t_s = -sum(f[6 * i + 2] for i in t.saddle)
    assert t_h / t_s == pytest.approx(t.lever / (t.lever + t.free_length), rel=1e-9)
    assert 0.5 * load / t.scale * 1e-3 == pytest.approx(energy, rel=1e-9)
    travel = t.w_h * np.mean(u[t.upper, 2]) - t.w_s * np.mean(u[t.saddle, 2])
    assert travel == pytest.approx(1e-3, rel=1e-12)
    assert load / 1e-3 == pytest.approx(t.theory["CBT"].initial_stiffness, rel=0.12)


@pytest.mark.slow
def test_dem_lever_follows_the_statics():
    """A short DEM run: the lever's rotation, integrated each step, finds the statics' stiffness
    within 2% and its moment balance within 2%; the run stays quasi-static."""
    t = mmb.MMB(mmb.params("fast", ratio=0.5, **SHORT, target=0.4e-3, rate=0.2))
    k_dem, k_static = run_against_statics(t)
    assert k_dem == pytest.approx(k_static, rel=0.02)
    t_h, t_s = t._lever_forces()
    assert t_h / t_s == pytest.approx(t.w_h / t.w_s, rel=0.02)
    assert t.kinetic_energy() < 0.02 * 0.5 * t.load() / t.scale * t.displacement()


def test_slow_down_moves_the_lever_load_point_at_the_slow_rate():
    """``slow_from``/``slow_rate`` on the MMB: past slow_from the load point travels at slow_rate
    (its travel against time, within 1%), the lever's rotation leaving the travel as it is."""
    p = mmb.params("fast", ratio=0.5, **SHORT, rate=0.2, slow_from=0.04e-3, slow_rate=0.05, target=0.1e-3,
                   interval=50, control=False)
    t = mmb.MMB(p)
    rec = runner.Recorder(t, interval=p.interval, quiet=True)
    runner.run()
    table = rec.table
    late = table[:, 0] > 0.06
    slope = np.polyfit(table[late, 9], table[late, 0] * 1e-3, 1)[0]  # m/s
    assert slope == pytest.approx(0.05, rel=0.01)
    assert t.rate == pytest.approx(0.05)


@pytest.mark.slow
@pytest.mark.parametrize("ratio", [0.2, 0.5, 0.8])
def test_quasi_static_mmb_fails_near_cbt_at_the_requested_mode_ratio(ratio):
    """Sequential linear statics of the short MMB with the tip-energy correction, to 1.2 x CBT's
    initiation: the load peaks within 10% of CBT's, and the broken primary bonds (whose normal is
    the crack plane's) release G_II/G within 0.06 of the requested ratio (two coarse layers; the
    full specimen's runs: doc/results.md)."""
    t = mmb.MMB(mmb.params("fast", ratio=ratio, **{**SHORT, "tip_correction": True}))
    rows = quasistatic.crack_growth(t, breaks=400, until=1.2 * t.theory["CBT"].peak[1])
    disp, load = quasistatic.displacement_control(rows)
    assert load.max() == pytest.approx(t.theory["CBT"].peak[0], rel=0.10)
    primary = rows[:, 3] == 1
    assert np.any(primary)
    released = rows[primary, 5].sum() / (rows[primary, 4].sum() + rows[primary, 5].sum())
    assert released == pytest.approx(ratio, abs=0.06)


@pytest.mark.parametrize("bad,name", [(dict(ratio=0.0), "ratio"), (dict(ratio=1.0), "ratio"),
                                      (dict(ratio=float("nan")), "ratio"), (dict(lever=0.005), "lever"),
                                      (dict(lever=-1.0), "lever"), (dict(a0=0.04), "a0"),
                                      (dict(lever_mass=0.0), "lever_mass"), (dict(length=0.05), "length"),
                                      (dict(criterion="quadratic"), "criterion"), (dict(eta=-1.0), "eta")])
def test_bad_input_is_refused_naming_the_parameter(bad, name):
    with pytest.raises(ValueError, match=name):
        mmb.MMB(mmb.params("fast", **{**SHORT, **bad}))
    assert len(O.bodies) == 0  # refused before the scene is built
