"""Long runs survive: a run resumed from its checkpoint gives the same curve and the same breaks
as one that was never stopped, and SIGINT/SIGTERM stop a run with its outputs written; a run
tells where its wall time went."""
import gzip
import json
import os
import signal
import threading
import time

import numpy as np
import pytest
from yade import O

from delam import breaks, dcb, engines, mmb, report, runner

#: A short one-bond DCB slice of 2 layers whose crack grows within the run (about 40,000 steps).
SMALL = dict(length=0.06, a0=0.02, model="one-bond", layers=2, model_width=2 * 0.81e-3, rate=1.0,
             damping=0.2, target=2.4e-3, interval=100, fast_bonds=True)


def _run(p, cls, prefix, steps=None, resume=False):
    """Build the test, optionally resume it, run it (*steps* steps, or to its target); returns
    (test, recorder, checkpoint); the checkpoint's ``check`` is the run's QuasiStaticCheck."""
    t = cls(p)
    rec, _, _, ckpt = runner.attach(t, prefix, quiet=True, checkpoint=0)
    if resume:
        ckpt.load()
    if steps is None:
        runner.run(rec)
    else:
        O.run(steps, True)
    return t, rec, ckpt


@pytest.mark.slow
@pytest.mark.parametrize("case", ["DCB", "DCB-controlled", "MMB"])
def test_resumed_run_gives_the_uninterrupted_curve_and_breaks(case, tmp_path):
    """Stopped halfway (checkpoint), rebuilt in a fresh scene and resumed: every recorded row and
    every break (step, bond, release rates) equal to the uninterrupted run's, to the last bit.
    The MMB (crack faces under a collider, the lever's own state) is checked over its elastic
    loading: the lever's rotation rate lives in the checkpoint's JSON. The controlled DCB's speed
    and the controller's state (its rows, its measured coefficient) come back too."""
    if case.startswith("DCB"):
        p, cls = dcb.params("paper", **SMALL, control=case == "DCB-controlled"), dcb.DCB
    else:
        p = mmb.params("fast", ratio=0.5, half_span=0.04, overhang=0.002, a0=0.025, layers=2,
                       model_width=2 * 0.78e-3, tip_correction=False, target=0.3e-3, interval=100)
        cls = mmb.MMB
    prefix = str(tmp_path / "run")
    t, rec, ck = _run(p, cls, prefix)
    whole, whole_breaks, steps, checks = rec.table, breaks.break_record(t.lam.law), O.iter, ck.check.rows
    controlled = ck.controller.rows if ck.controller else None
    assert case == "MMB" or len(checks) >= 2  # past the peak, and later
    assert case == "MMB" or len(whole_breaks["iter"]) > 5
    half = (steps // 2) // p.interval * p.interval
    _, _, ckpt = _run(p, cls, prefix, steps=half)
    ckpt.save()
    assert O.iter == half
    t2, rec2, ck2 = _run(p, cls, prefix, resume=True)
    assert O.iter == steps
    assert np.array_equal(rec2.table, whole, equal_nan=True)  # the energy columns are nan (not tracked)
    assert ck2.check.rows == checks
    assert controlled is None or np.array_equal(ck2.controller.rows, controlled, equal_nan=True)  # (no hold check: nan)
    resumed = breaks.break_record(t2.lam.law)
    for key in ("iter", "ids", "GI", "GII", "energy"):
        assert np.array_equal(resumed[key], whole_breaks[key]), key


def test_a_resumed_run_takes_its_tip_share_from_the_checkpoint(tmp_path, monkeypatch):
    """Resuming (``runner.run_test(resume=True)``) does not measure the tip-energy share again (on
    the paper's full-width DCB that is a 23-minute break sequence): the checkpoint holds it, the
    scene file the bonds' energies scaled by it, and the resumed run's summary reports it; the
    critical states it was measured on come back with it (``quasistatic.TipShare.start``)."""
    from delam import quasistatic
    p = dcb.params("paper", **dict(SMALL, target=0.6e-3), tip_correction=True)
    prefix = str(tmp_path / "run")
    t, _, ckpt = _run(p, dcb.DCB, prefix, steps=1000)
    assert 0.3 < t.eta < 1
    ckpt.save()
    assert runner.Checkpoint.saved(prefix)["tip_share"] == t.eta

    def measured(*args, **kw):
        raise AssertionError("the tip share was measured again")

    monkeypatch.setattr(quasistatic, "tip_energy_share", measured)
    t2, _, summary = runner.run_test(p, dcb.DCB, prefix, quiet=True, checkpoint=0, resume=True)
    assert t2.eta == t.eta and summary["tip_share"] == t.eta
    assert len(t.tip.start) > 0 and np.array_equal(t2.tip.start, t.tip.start)  # the limit's start too
    assert summary["steps"] > 1000


def test_a_checkpoint_pair_from_two_runs_is_refused(tmp_path):
    """The scene file and the JSON must come from one save."""
    p = dcb.params("paper", **SMALL)
    prefix = str(tmp_path / "run")
    _, _, ckpt = _run(p, dcb.DCB, prefix, steps=200)
    ckpt.save()
    scene, _ = ckpt.paths
    os.replace(scene, scene + ".keep")
    O.run(100, True)
    ckpt.save()
    os.replace(scene + ".keep", scene)  # the scene of step 200 beside the state of step 300
    t = dcb.DCB(p)
    with pytest.raises(ValueError, match="checkpoint"):
        runner.Checkpoint(t, runner.Recorder(t, quiet=True), prefix, every=0).load()


def test_resuming_with_other_parameters_is_refused_naming_them(tmp_path):
    """A checkpoint continues the run it was made for: other parameters (but the target) are refused."""
    p = dcb.params("paper", **SMALL)
    prefix = str(tmp_path / "run")
    _, _, ckpt = _run(p, dcb.DCB, prefix, steps=200)
    ckpt.save()
    t = dcb.DCB(dcb.params("paper", **{**SMALL, "rate": 0.5, "target": 3e-3}))
    with pytest.raises(ValueError, match="rate"):
        runner.Checkpoint(t, runner.Recorder(t, quiet=True), prefix, every=0).load()
    t = dcb.DCB(dcb.params("paper", **{**SMALL, "target": 3e-3}))  # further: allowed
    runner.Checkpoint(t, runner.Recorder(t, quiet=True), prefix, every=0).load()
    assert O.iter == 200
    # a checkpoint made before a parameter existed: it had the parameter's default, so a run at the
    # default resumes it and one at another value is refused, naming it
    state = prefix + "-checkpoint.json"
    with open(state) as f:
        saved = json.load(f)
    del saved["params"]["hold"]
    with open(state, "w") as f:
        json.dump(saved, f)
    t = dcb.DCB(dcb.params("paper", **{**SMALL, "hold": False}))
    with pytest.raises(ValueError, match="hold"):
        runner.Checkpoint(t, runner.Recorder(t, quiet=True), prefix, every=0).load()
    t = dcb.DCB(dcb.params("paper", **SMALL))
    runner.Checkpoint(t, runner.Recorder(t, quiet=True), prefix, every=0).load()
    assert O.iter == 200


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_signal_stops_the_run_and_writes_what_was_done(signum, tmp_path):
    """A signal during run_test pauses the run; the CSV, the breaks CSV, the PNG and a checkpoint
    are written, and the process would exit with 128 + the signal's number."""
    p = dcb.params("paper", **{**SMALL, "target": 1.0})  # far: only the signal ends it
    prefix = str(tmp_path / "stopped")
    threading.Timer(3.0, os.kill, (os.getpid(), signum)).start()
    with pytest.raises(SystemExit) as stop:
        runner.run_test(p, dcb.DCB, prefix, quiet=True, checkpoint=0)
    assert stop.value.code == 128 + signum
    assert O.iter > 0 and not O.running
    table = np.loadtxt(prefix + ".csv", delimiter=",", skiprows=1, ndmin=2)
    iters = table[:, 10]  # every sample up to the stop, one each interval (the stop may fall between two)
    assert iters[0] == p.interval and np.all(np.diff(iters) == p.interval)
    assert O.iter - p.interval <= iters[-1] <= O.iter
    for suffix in ("-breaks.csv", ".png", "-checkpoint.bin.gz", "-checkpoint.json"):
        assert os.path.getsize(prefix + suffix) > 0
    assert signal.getsignal(signum) is not None  # the previous handler is back


def test_a_finished_run_leaves_no_checkpoint(tmp_path, monkeypatch):
    """run_test saves checkpoints while it runs (here every 0.3 s of wall time) and deletes them at
    the target."""
    saves = []
    save = runner.Checkpoint.save
    monkeypatch.setattr(runner.Checkpoint, "save", lambda self: (saves.append(O.iter), save(self)))
    p = dcb.params("paper", **{**SMALL, "target": 0.8e-3})
    prefix = str(tmp_path / "done")
    runner.run_test(p, dcb.DCB, prefix, quiet=True, checkpoint=0.3)
    assert len(saves) >= 1
    assert os.path.exists(prefix + ".csv")
    assert not os.path.exists(prefix + "-checkpoint.bin.gz") and not os.path.exists(prefix + "-checkpoint.json")
    # and its summary, for reports over many runs: the steps it made and the curve's own peak
    with open(prefix + "-summary.json") as f:
        s = json.load(f)
    table = np.loadtxt(prefix + ".csv", delimiter=",", skiprows=1, ndmin=2)
    assert s["steps"] == O.iter
    peak = report.averaged(table[:, 1], report.ring_period(table)).max()
    assert s["peak_load"] == pytest.approx(peak, rel=1e-8)  # the CSV has 9 digits
    # and where its wall time went: every save counted, the steps the rest (test_control: the checks)
    parts = s["wall_parts"]
    assert parts["calls"]["checkpoints"] == len(saves)
    assert parts["steps_run"] == O.iter
    assert 0 < parts["steps"] < s["wall"] - parts["build"]
    assert parts["recorder"] > 0
    assert f"steps {parts['steps']:.1f} s at " in report.summary_line(s)


def test_a_part_timed_inside_another_counts_as_its_own():
    """``engines.timed``: a block's wall time less the blocks timed inside it, which count under
    their own names (a check made in the recorder's call is the check's, not the recorder's)."""
    engines.reset_wall()
    with engines.timed("outer"):
        time.sleep(0.05)
        with engines.timed("inner"):
            time.sleep(0.1)
        with engines.timed("inner"):
            time.sleep(0.1)
    wall, calls = engines.timed_parts()
    assert wall["outer"] == pytest.approx(0.05, abs=0.03)
    assert wall["inner"] == pytest.approx(0.2, abs=0.03)
    assert calls == dict(outer=1, inner=2)



def test_a_checkpoint_from_a_build_with_other_classes_is_refused_naming_them(tmp_path):
    """A scene file stores its objects' attributes in order without their names: one written by a
    build whose classes had other attributes cannot be read (YADE reports only 'unregistered
    class', or worse, reads shifted values). The checkpoint keeps the layout and the load names
    the class and the attribute before touching the scene."""
    p = dcb.params("paper", **SMALL)
    prefix = str(tmp_path / "run")
    _, _, ckpt = _run(p, dcb.DCB, prefix, steps=100)
    ckpt.save()
    layout = runner.scene_layout()
    assert {"ParallelBondEngine", "LatticeIntegrator", "ParallelBondMat"} <= set(layout)
    assert "massScale" in layout["LatticeIntegrator"]
    state = prefix + "-checkpoint.json"
    with open(state) as f:
        saved = json.load(f)
    saved["layout"]["LatticeIntegrator"].remove("massScale")  # as written before mass scaling existed
    saved["layout"]["GoneEngine"] = ["dead"]
    with open(state, "w") as f:
        json.dump(saved, f)
    O.run(50, True)
    t = dcb.DCB(p)
    with pytest.raises(ValueError, match=r"LatticeIntegrator \(\+massScale\).*GoneEngine|GoneEngine.*LatticeIntegrator \(\+massScale\)"):
        runner.Checkpoint(t, runner.Recorder(t, quiet=True), prefix, every=0).load()
    assert O.iter == 0  # the fresh scene, untouched
    # a layout the JSON cannot show (a hidden attribute): the scene file itself fails, named
    ckpt.save()
    scene = prefix + "-checkpoint.bin.gz"
    with gzip.open(scene) as f:
        data = f.read()
    with gzip.open(scene, "wb") as f:
        f.write(data[:300] + bytes(8) + data[300:])  # as an attribute more near the start would
    t = dcb.DCB(p)
    with pytest.raises(ValueError, match="cannot be read by this build"):
        runner.Checkpoint(t, runner.Recorder(t, quiet=True), prefix, every=0).load()
