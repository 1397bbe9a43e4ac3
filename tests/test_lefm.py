"""The LEFM references against the published table (../shared/reference/lefm-references.md)."""
import math

import numpy as np
import pytest

from delam import lefm

DCB = dict(E11=130e9, E22=6.5e9, G13=2.7e9, h=1.62e-3, B=10e-3, a0=50e-3, GIc=643.0)
ELS = dict(E11=130e9, E22=8e9, G13=6e9, h=1.525e-3, B=24e-3, L=105e-3, a0=60e-3, GIIc=856.0)


def test_root_rotation():
    d1, d2 = lefm.root_rotation(130e9, 6.5e9, 2.7e9, 1.62e-3)
    assert d1 == pytest.approx(3.84e-3, rel=0.005) and d2 == pytest.approx(0.42 * d1)


def check_table_row(t, stiffness, pc, dc):
    """Initial stiffness [N/mm], peak load [N] and its displacement [mm] of a reference-table row, to 0.5%."""
    assert t.initial_stiffness / 1e3 == pytest.approx(stiffness, rel=0.005)
    p, d = t.peak
    assert p == pytest.approx(pc, rel=0.005) and d * 1e3 == pytest.approx(dc, rel=0.005)


@pytest.mark.parametrize("theory,stiffness,pc,dc", [("SBT", 5.53, 34.4, 6.23), ("CBT", 4.43, 32.0, 7.22)])
def test_dcb_table(theory, stiffness, pc, dc):
    t = lefm.DCB(**DCB, corrected=theory == "CBT")
    check_table_row(t, stiffness, pc, dc)
    assert t.propagation_load(4e-3) == pytest.approx(85.9 / math.sqrt(4.0), rel=0.005)
    a = t.crack_length(9e-3)  # on the branch: the load there is P_c of that crack length
    assert t.critical_load(a) == pytest.approx(t.propagation_load(9e-3), rel=1e-9)


@pytest.mark.parametrize("theory,stiffness,pc,dc", [("SBT", 12.26, 167.5, 13.67), ("CBT", 10.93, 164.5, 15.05)])
def test_els_table(theory, stiffness, pc, dc):
    check_table_row(lefm.ELS(**ELS, corrected=theory == "CBT"), stiffness, pc, dc)


@pytest.mark.parametrize("theory,pc,dc", [("SBT", 158.0, 12.82), ("CBT", 151.4, 14.14)])
def test_frmm_table(theory, pc, dc):
    g = 1.0  # N/mm: the table's P_c = c sqrt(G_c); with G_IC = G_IIC = G_c the criterion gives G = G_c
    args = {k: v for k, v in ELS.items() if k != "GIIc"}
    t = lefm.FRMM(**{**args, "a0": 45e-3}, GIc=g * 1e3, GIIc=g * 1e3, corrected=theory == "CBT")
    p, d = t.peak
    assert p == pytest.approx(pc, rel=0.005) and d * 1e3 == pytest.approx(dc, rel=0.005)
    gI, gII = t.release_rates(p, 45e-3)
    if theory == "SBT":
        assert gI / gII == pytest.approx(4 / 3, rel=1e-12)


def test_elastica_matches_the_published_large_deflection():
    """A uniform cantilever under a dead end load with P L^2 / EI = 1 deflects by 0.3017 L
    (Bisshopp and Drucker 1945), against 1/3 L by linear theory; a small load gives linear theory."""
    from delam import elastica
    assert elastica.linear_stiffness([(1.0, 1.0)]) == pytest.approx(3.0)
    assert elastica.tip_deflections([(1.0, 1.0)], [1.0])[0] == pytest.approx(0.3017, abs=2e-4)
    assert elastica.stiffening([(0.4, 1.0), (0.6, 4.0)], 1e-4) == pytest.approx(1.0, abs=1e-5)


@pytest.mark.parametrize("segments,deflection,name", [([(1.0, 1.0)], -1e-3, "deflection"),
                                                      ([(1.0, 1.0)], float("nan"), "deflection"),
                                                      ([(0.0, 1.0)], 1e-3, "segment length"),
                                                      ([(1.0, -2.0)], 1e-3, "segment EI")])
def test_elastica_bad_input_names_the_parameter(segments, deflection, name):
    from delam import elastica
    with pytest.raises(ValueError, match=name):
        elastica.stiffening(segments, deflection)


def test_enf_references_are_beam_theory_and_irwin_kies():
    """ENF: with no crack the compliance is the simply supported beam's, (2L)^3 / (48 E I) with
    I = B (2h)^3 / 12; G_II at the critical load is G_IIC by the Irwin-Kies relation
    G = P^2 / (2B) dC/da; growth is stable under displacement control above a/L = (1/3)^(1/3)."""
    E, h, B, L = 130e9, 1.525e-3, 0.024, 0.05
    t = lefm.ENF(E, 8e9, 6e9, h, B, L, 0.0375, 856.0, corrected=False)
    assert t.compliance(0.0) == pytest.approx((2 * L) ** 3 / (48 * E * B * (2 * h) ** 3 / 12), rel=1e-12)
    for a in (0.02, 0.0375, 0.045):
        p, da = t.critical_load(a), 1e-7
        g = p ** 2 / (2 * B) * (t.compliance(a + da) - t.compliance(a - da)) / (2 * da)
        assert g == pytest.approx(856.0, rel=1e-6)

    def ddelta(a):
        return (t.critical_load(a + 1e-7) * t.compliance(a + 1e-7) - t.critical_load(a) * t.compliance(a)) / 1e-7

    limit = (1 / 3) ** (1 / 3) * L
    assert ddelta(0.98 * limit) < 0 < ddelta(1.02 * limit)
    corrected = lefm.ENF(E, 8e9, 6e9, h, B, L, 0.0375, 856.0)
    assert corrected.delta_II == pytest.approx(0.42 * lefm.root_rotation(E, 8e9, 6e9, h)[0], rel=1e-12)


def test_the_displacement_control_curve_is_the_initiation_line_then_the_branch():
    """``lefm.displacement_control_load``: before the peak the initiation line delta / C(a0), its
    largest load CBT's P_c, on a stable branch (the DCB) the propagation load, and where the branch
    snaps back (an ELS with a0 = 0.3 L) a fall at the peak displacement to the longer crack's line."""
    t = lefm.DCB(**DCB)
    p_c, d_c = t.peak
    delta = np.linspace(0.0, 3 * d_c, 3001)
    load = lefm.displacement_control_load(t, delta, 0.15)
    before = delta < d_c
    np.testing.assert_allclose(load[before], delta[before] / t.compliance(t.a0), rtol=1e-12)
    assert load.max() == pytest.approx(p_c, rel=2e-3)
    after = delta > 1.2 * d_c
    np.testing.assert_allclose(load[after], lefm.propagation_load_at(t, delta[after], 0.15), rtol=3e-3)
    short = lefm.ELS(**dict(ELS, a0=0.3 * ELS["L"]))
    p_c, d_c = short.peak
    assert lefm.displacement_control_load(short, [0.999 * d_c], ELS["L"])[0] == pytest.approx(0.999 * p_c, rel=1e-9)
    assert lefm.displacement_control_load(short, [1.001 * d_c], ELS["L"])[0] < 0.9 * p_c


def test_a_ring_averaged_peak_is_measured_against_lefm_averaged_alike():
    """A run 5% over CBT with a ring on it, averaged over its ring (two periods), is 5% over CBT
    averaged alike, whether its ring's measured period is 10 or 150 samples: the window rounds
    off the theory's sharp peak as much as the run's. Against CBT's own peak the same run reads
    differently by more than 2% at the two windows."""
    from delam import report
    t = lefm.DCB(**DCB)
    disp = np.linspace(0.0, 2.5 * t.peak[1], 2000) * 1e3  # mm
    base = 1.05 * lefm.displacement_control_load(t, disp * 1e-3, 0.15)
    seen, plain = [], []
    for period in (10.0, 150.0):
        ring = 0.02 * t.peak[0] * np.sin(2 * np.pi * np.arange(len(disp)) / period)
        load = report.averaged(base + ring, period)
        seen.append(report.against_theory(t, 0.15, disp, load, period)["peak_load_error"])
        plain.append(report.against_theory(t, 0.15, disp, load)["peak_load_error"])
    assert seen == pytest.approx([0.05, 0.05], abs=0.003)
    assert abs(plain[0] - plain[1]) > 0.02
