"""ELS and FRMM: compliance against CBT, dynamics against statics, crack faces in contact."""
import numpy as np
import pytest
from yade import O

from delam import els, quasistatic, report, runner

SHORT = dict(length=0.05, clamp=0.01, layers=2, model_width=2 * 0.7625e-3)


@pytest.mark.parametrize("test,cls", [("ELS", els.ELS), ("FRMM", els.FRMM)])
def test_full_size_compliance_between_sbt_and_cbt(test, cls):
    """The lattice's load-point stiffness (statics) lies between SBT and CBT, within 10% of CBT:
    the clamp of the model is rigid, CBT's root rotation assumes an elastic one."""
    t = cls(els.params(test, "fast", layers=2, model_width=2 * 0.7625e-3))
    _, load, _ = quasistatic.opening(t)
    k = load / 1e-3
    cbt, sbt = t.theory["CBT"].initial_stiffness, t.theory["SBT"].initial_stiffness
    assert cbt < k < sbt
    assert k == pytest.approx(cbt, rel=0.10)


@pytest.mark.slow
def test_els_run_is_quasi_static_and_crack_faces_touch():
    p = els.params("ELS", "fast", a0=0.022, target=0.8e-3, interval=100, rate=0.2, **SHORT)
    t = els.ELS(p)
    _, static_load, _ = quasistatic.opening(t)
    rec = runner.Recorder(t, interval=p.interval, quiet=True)
    runner.run()
    s = report.summary(t, rec.table, 0.0, O.iter)
    assert s["stiffness"] == pytest.approx(static_load / 1e-3 / 1e3, rel=0.03)
    # the pre-crack faces are watched by the collider (candidate pairs exist) and do not
    # pass through each other: unbonded pairs never overlap by more than 0.1% of d
    candidates = [i for i in O.interactions.all(False) if not i.isReal]
    assert len(candidates) > 0
    assert all(i.geom.penetrationDepth < 1e-3 * t.d for i in O.interactions if not i.phys.bonded)


@pytest.mark.slow
def test_hinge_turns_freely_at_large_deflection():
    """Unbreakable short ELS pushed to 13% of its free length: the DEM's secant stiffness over
    the lattice's linear statics is the elastica's geometric stiffening, within 1.5%.
    The hinge is one particle per row in the arm's middle layer; with the whole end section held
    at one z (it cannot turn without stretching) the slice stiffens by several times the
    elastica's (doc/results.md), and a law whose bond kinematics were not objective would
    stiffen or soften too."""
    layers = 2
    d = 1.525e-3 / layers
    p = els.params("ELS", "fast", length=0.05, clamp=0.01, a0=0.023, layers=layers, model_width=2 * d,
                   GIc=1e12, GIIc=1e12, rate=1.0, interval=200)
    t = els.ELS(els.replace(p, target=0.13 * (p.length - p.clamp)))
    _, load, _ = quasistatic.opening(t)
    rec = runner.Recorder(t, interval=p.interval, quiet=True)
    runner.run()
    disp, force = rec.table[:, 0] * 1e-3, rec.table[:, 1]
    late = disp > 0.9 * t.target
    dem = np.mean(force[late] / (load / 1e-3 * disp[late]))
    theory = t.geometric_stiffening(0.95 * t.target)
    assert theory > 1.015
    assert dem == pytest.approx(theory, abs=0.015)


@pytest.mark.parametrize("margin", [-1e-3, float("nan"), "5 mm"])
def test_bad_contact_margin_names_the_field(margin):
    with pytest.raises(ValueError, match="contact_margin"):
        els.ELS(els.params("ELS", "fast", contact_margin=margin))
