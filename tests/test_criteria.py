"""Mixed-mode criteria of ParallelBondRole (linear Eq. 10, power law, Benzeggagh-Kenane), in the
law functor and in the bond engine alike, against their closed forms."""
import math

import numpy as np
import pytest

import delam
from bondtest import GIC, GIIC, KN, KS, pair, role
from delam import bondlaw, bondpair

CRITERIA = [dict(criterion="linear"), dict(criterion="power", alpha=2.0), dict(criterion="power", alpha=0.7),
            dict(criterion="BK", eta=2.0), dict(criterion="BK", eta=1.0)]


def closed_form(gI, gII, criterion, alpha=1.0, eta=1.0):
    """The criterion's failure index (1 on the envelope), written here independently of the plugin."""
    if criterion == "linear":
        return gI / GIC + gII / GIIC
    if criterion == "power":
        return ((gI / GIC) ** alpha + (gII / GIIC) ** alpha) ** (1 / alpha)
    g = gI + gII
    return g / (GIC + (GIIC - GIC) * (gII / g) ** eta)


@pytest.mark.parametrize("fast", [False, True], ids=["law functor", "engine"])
@pytest.mark.parametrize("kw", CRITERIA, ids=lambda kw: "-".join(str(v) for v in kw.values()))
def test_last_intact_state_lies_on_the_envelope(kw, fast):
    """13 directions from pure opening to pure shear: the last intact state's failure index is 1
    to 1e-6, and the release rates the break record holds satisfy the closed form of the criterion."""
    for phi in np.linspace(0, 0.5 * math.pi, 13):
        from yade import O
        O.reset()
        r = role(**kw)
        law, n = pair(r)
        if fast:
            delam.fast_bonds(law)
        direction = (math.cos(phi), math.sin(phi), 0)
        u_lin = math.sqrt(2 / (KN * math.cos(phi) ** 2 / GIC + KS * math.sin(phi) ** 2 / GIIC))
        last, (sigma, tau) = _load(direction, u_lin, law, fast)
        assert 1 - 1e-6 < last < 1, (phi, last)
        # the last intact state on the envelope, by the closed form from its tractions
        gI, gII = max(sigma, 0) ** 2 / (2 * KN), tau ** 2 / (2 * KS)
        assert closed_form(gI, gII, **kw) == pytest.approx(1, abs=1e-6)
        rec = delam.break_record(law)
        assert len(rec["iter"]) == 1
        index = closed_form(rec["GI"][0], rec["GII"][0], **kw)
        assert 1 <= index < 1 + 1e-6, (phi, index)


def _load(direction, u_lin, law, fast):
    """Load the pair to its break (bondpair.load_until_break), the bond in the law functor's
    interaction or in the engine; (last index, tractions)."""
    return bondpair.load_until_break(1, direction, u_lin, _engine_state if fast else lambda: _law_state(law))


def _law_state(law):
    """bondpair.intact_state, and the law functor's own report of the index of the role's bonds."""
    state = bondpair.intact_state()
    if state is not None:
        role_id = bondpair.bond(0, 1).phys.role.id
        assert law.maxFailureIndexByRoleId[role_id] == pytest.approx(state[0], rel=1e-9)
    return state


def _engine_state():
    """As bondpair.intact_state for a bond held by the engine: the index from the engine's own
    forces (normal from the particles' positions, shear force stored), or None once it broke."""
    from yade import O
    engine = O.engines[1]
    if engine.countIntact() == 0:
        return None
    r = engine.roles[0]
    p1, p2 = O.bodies[0].state.pos, O.bodies[1].state.pos
    r1, r2 = engine.radius1[0], engine.radius2[0]
    opening = engine.initialPenetration[0] - (r1 + r2 - (p2 - p1).norm())
    fn = bondlaw.normal_force(r, opening, r1, r2)[0]
    res = bondlaw.response(r, fn, engine.shearForce[0].norm(), r1, r2)
    assert engine.maxFailureIndex == pytest.approx(res["failureIndex"][0], rel=1e-9)  # the engine's own report
    return res["failureIndex"][0], (res["sigma"][0], res["tau"][0])


def test_power_law_with_exponent_one_is_eq_10():
    g = dict(fn=[3e6, 1e6, 0.0], fs=[0.0, 2e6, 4e6], r1=[5.0], r2=[5.0])
    a = bondlaw.response(role(), g["fn"], g["fs"], g["r1"], g["r2"])["failureIndex"]
    b = bondlaw.response(role(criterion="power", alpha=1.0), g["fn"], g["fs"], g["r1"], g["r2"])["failureIndex"]
    assert np.allclose(a, b, rtol=1e-14)


@pytest.mark.parametrize("attr,value", [("alpha", 0.0), ("alpha", -1.0), ("alpha", float("nan")), ("alpha", float("inf")),
                                        ("eta", 0.0), ("eta", float("nan")), ("criterion", "quadratic")])
def test_bad_criteria_are_refused_naming_the_parameter(attr, value):
    with pytest.raises(ValueError, match=attr):
        role(**{attr: value})
    r = role(criterion="power", alpha=2.0)
    with pytest.raises(ValueError, match=attr):
        setattr(r, attr, value)
    assert (r.criterion, r.alpha, r.eta) == ("power", 2.0, 1.0)  # unchanged by the refused assignment


def test_bk_needs_finite_toughnesses():
    with pytest.raises(ValueError, match="BK"):
        role(criterion="BK", GIIc=float("inf"))


@pytest.mark.parametrize("kw", CRITERIA, ids=lambda kw: "-".join(str(v) for v in kw.values()))
def test_critical_energy_of_a_crack_is_the_criterion(kw):
    """lefm.critical_energy (the bonds' own failure index, used by the mixed-mode LEFM references)
    puts the criterion's closed form at 1 for mode ratios from 0 to 1, and gives G_Ic and G_IIc at the ends."""
    from delam import lefm
    crit = lefm.criterion(GIC, GIIC, kw["criterion"], kw.get("alpha", 1.0), kw.get("eta", 1.0))
    psi = np.linspace(0, 1, 11)
    gc = lefm.critical_energy(crit, psi)
    np.testing.assert_allclose([closed_form((1 - s) * g, s * g, **kw) for s, g in zip(psi, gc)], 1.0, rtol=1e-12)
    assert gc[0] == pytest.approx(GIC) and gc[-1] == pytest.approx(GIIC)
