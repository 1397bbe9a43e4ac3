"""ELS and FRMM: compliance against CBT, dynamics against statics, crack faces in contact."""
import pytest
from yade import O

from delam import els, runner

SHORT = dict(length=0.05, clamp=0.01, layers=2, model_width=2 * 0.7625e-3)


@pytest.mark.parametrize("test,cls", [("ELS", els.ELS), ("FRMM", els.FRMM)])
def test_full_size_compliance_between_sbt_and_cbt(test, cls):
    """The lattice's load-point stiffness (statics) lies between SBT and CBT, within 10% of CBT:
    the clamp of the model is rigid, CBT's root rotation assumes an elastic one."""
    t = cls(els.params(test, "fast", layers=2, model_width=2 * 0.7625e-3))
    _, load, _ = t._static_opening()
    k = load / 1e-3
    cbt, sbt = t.theory["CBT"].initial_stiffness, t.theory["SBT"].initial_stiffness
    assert cbt < k < sbt
    assert k == pytest.approx(cbt, rel=0.10)


def test_els_run_is_quasi_static_and_crack_faces_touch():
    p = els.params("ELS", "fast", a0=0.022, target=0.8e-3, interval=100, **SHORT)
    t = els.ELS(p)
    _, static_load, _ = t._static_opening()
    rec = runner.Recorder(t, interval=p.interval, quiet=True)
    runner.run()
    s = t.summary(rec.table, 0.0)
    assert s["stiffness"] == pytest.approx(static_load / 1e-3 / 1e3, rel=0.03)
    # the pre-crack faces are watched by the collider (candidate pairs exist) and do not
    # pass through each other: unbonded pairs never overlap by more than 0.1% of d
    candidates = [i for i in O.interactions.all(False) if not i.isReal]
    assert len(candidates) > 0
    assert all(i.geom.penetrationDepth < 1e-3 * t.d for i in O.interactions if not i.phys.bonded)
