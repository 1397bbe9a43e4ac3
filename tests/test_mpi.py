"""The bond engine and the tests under yade.mpy (``delam.mpi``): a master and two workers, the
specimen split along its length, give the serial run's breaks in the same order and its curve,
for the DCB and for the ELS, whose pre-crack faces touch (a collider on one worker)."""
import json
import os
import subprocess

import numpy as np
import pytest

from delam import breaks, mpi

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "scripts", "run_mpi.py")
# a short DCB whose crack grows across the middle of its length, where two workers meet
LINE = dict(TEST="'DCB'", PRESET="'paper'", length=0.03, a0=0.013, layers=2, model_width=2 * 0.54e-3, rate=1.0,
            damping=0.2, target=3.0e-3, interval=100)
# a short ELS past its peak: the crack grows from the contact zone's worker into the other's
ELS_LINE = dict(TEST="'ELS'", PRESET="'fast'", length=0.05, clamp=0.01, layers=2, model_width=2 * 0.7625e-3,
                a0=0.022, rate=1.0, damping=0.2, target=3.0e-3, interval=100)

# a short MMB: with three workers its hinge is on the first, its saddle on the second (delam.mpi.decompose)
MMB_LINE = dict(TEST="'MMB'", PRESET="'fast'", half_span=0.04, overhang=0.002, a0=0.025, layers=2,
                model_width=2 * 0.78e-3, tip_correction=False, ratio=0.5, rate=1.0, damping=0.2, target=2.0e-3,
                interval=100)


def _run(tmp_path, processes, line=LINE):
    """Run scripts/run_mpi.py on the table *line* in *processes* processes; its outputs."""
    table = tmp_path / "mpi.table"
    out = f"np{processes}"
    table.write_text(" ".join(list(line) + ["OUT"]) + "\n" + " ".join(str(v) for v in line.values()) + f" '{out}'\n")
    env = dict(os.environ, YADE_BATCH=f"{table}:2", OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_btl="self,vader", OMPI_MCA_mpi_yield_when_idle="1", OMP_NUM_THREADS="1")
    cmd = ["yade", "-n", "-x", SCRIPT]
    if processes > 1:
        cmd = ["mpirun", "-np", str(processes), "--oversubscribe"] + cmd
    done = subprocess.run(cmd, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    curve = np.loadtxt(tmp_path / f"{out}.csv", delimiter=",", skiprows=1, ndmin=2)
    return curve, breaks.read_break_csv(tmp_path / f"{out}-breaks.csv"), json.loads((tmp_path / f"{out}-summary.json").read_text())


def _assert_same_run(serial_curve, serial_breaks, curve, rec):
    """Same breaks (step, particles, role) in the same order, the same curve to rounding."""
    for key in ("iter", "ids", "role"):
        assert np.array_equal(rec[key], serial_breaks[key]), key
    for key in ("GI", "GII", "energy", "pos"):
        np.testing.assert_allclose(rec[key], serial_breaks[key], rtol=1e-9, atol=1e-12)
    assert curve.shape == serial_curve.shape
    np.testing.assert_allclose(curve[:, :6], serial_curve[:, :6], rtol=1e-9, atol=1e-12)  # opening, load, cracks, counts
    np.testing.assert_allclose(curve[:, 6], serial_curve[:, 6], rtol=1e-9, atol=1e-15)  # kinetic energy, summed


@pytest.mark.slow
def test_master_and_two_workers_give_the_serial_runs_breaks_and_curve(tmp_path):
    """Same breaks (step, particles, role) in the same order and the same load-opening curve to
    rounding, with bonds across the two workers' boundary among those that broke (the crack grew
    through it): a bond computed on both sides is decided alike, and counted once."""
    serial_curve, serial_breaks, serial = _run(tmp_path, 1)
    curve, rec, s = _run(tmp_path, 3)
    assert s["processes"] == 3 and serial["processes"] == 1
    assert len(serial_breaks["iter"]) > 20 and s["crossing_breaks"] > 0
    # each process holds its share: none on the master, the bonds across the boundary on both workers
    assert s["bonds_held"][0] == 0 and sum(s["bonds_held"]) == s["bonds"] + s["crossing_bonds"]
    assert serial["bonds_held"] == [serial["bonds"]]
    _assert_same_run(serial_curve, serial_breaks, curve, rec)


@pytest.mark.slow
def test_els_with_touching_crack_faces_gives_the_serial_run(tmp_path):
    """The ELS's crack faces touch and slide (a collider over the pre-crack and its margin, and
    bonds there left to the law): the decomposition keeps that zone in one worker, whose
    collider and InteractionLoop compute it as in one process, and the run is the serial run
    to rounding, past the peak, with breaks on both workers."""
    serial_curve, serial_breaks, serial = _run(tmp_path, 1, ELS_LINE)
    curve, rec, s = _run(tmp_path, 3, ELS_LINE)
    assert s["processes"] == 3 and len(serial_breaks["iter"]) > 20
    assert serial_curve[-1, 1] < 0.9 * serial["peak_load"]  # past the peak: the crack grew
    assert s["crossing_breaks"] > 0 and sum(s["bonds_held"]) < s["bonds"] + s["crossing_bonds"]  # some are the law's
    _assert_same_run(serial_curve, serial_breaks, curve, rec)


@pytest.mark.slow
def test_mmb_lever_gathers_its_forces_from_both_workers(tmp_path):
    """With three workers the MMB's lever moves its hinge (on the first worker) and its saddle
    (on the second) from their forces, summed among the workers, and the middle worker takes
    copies from two neighbours: the run is the serial run to rounding, with breaks."""
    serial_curve, serial_breaks, serial = _run(tmp_path, 1, MMB_LINE)
    curve, rec, s = _run(tmp_path, 4, MMB_LINE)
    assert s["processes"] == 4 and len(serial_breaks["iter"]) > 5
    _assert_same_run(serial_curve, serial_breaks, curve, rec)


def test_decomposition_is_slabs_of_equal_work():
    """Slabs along x with equal numbers of particles (or of work, given), particles at one x in
    one slab."""
    x = np.repeat(np.arange(12.0), 3)
    sub = mpi.decompose(x, 3)
    assert sorted(np.bincount(sub)[1:]) == [12, 12, 12]
    assert all(len(set(sub[x == v])) == 1 for v in np.unique(x))
    assert np.all(np.diff(sub[np.argsort(x, kind="stable")]) >= 0)
    w = np.where(x < 6, 3.0, 1.0)  # the first half's particles 3 times the work: 12 of the 36 in slab 1
    assert np.bincount(mpi.decompose(x, 2, weights=w))[1:].tolist() == [12, 24]
    with pytest.raises(ValueError, match="weights"):
        mpi.decompose(x, 2, weights=-w)
    with pytest.raises(ValueError, match="workers"):
        mpi.decompose(x, 0)


def test_decomposition_keeps_a_range_in_one_slab():
    """A range no boundary may cut (the crack faces' contact zone) lies in one slab, which ends
    past it; the particles beyond are shared out equally among the other slabs."""
    x = np.repeat(np.arange(12.0), 3)
    assert mpi.decompose(x, 3, together=(1.0, 2.0)).tolist() == mpi.decompose(x, 3).tolist()  # not cut anyway
    sub = mpi.decompose(x, 3, together=(2.0, 5.0))  # the first slab would end at x = 3
    assert len(set(sub[(x >= 2) & (x <= 5)])) == 1 and sub[x == 5][0] == 1
    assert np.bincount(sub)[1:].tolist() == [18, 9, 9]
    with pytest.raises(ValueError, match="one subdomain"):
        mpi.decompose(x, 3, together=(0.0, 10.0))


def test_what_needs_the_whole_lattice_is_refused_naming_it():
    """The loading controller needs the whole lattice in one process, the law functor's bonds and
    selective mass scaling are not split: refused under MPI, by name."""
    from delam import dcb
    t = dcb.DCB(dcb.params("paper", layers=2, model_width=2 * 0.54e-3, length=0.03, a0=0.01, control=True))
    with pytest.raises(ValueError, match="control"):
        mpi.check(t)
    t = dcb.DCB(dcb.params("paper", layers=2, model_width=2 * 0.54e-3, length=0.03, a0=0.01, fast_bonds=False))
    with pytest.raises(ValueError, match="fast_bonds"):
        mpi.check(t)
    from delam import engines
    t = dcb.DCB(dcb.params("paper", layers=2, model_width=2 * 0.54e-3, length=0.03, a0=0.01))
    t.controllers = [engines.runner(lambda: None, 1, "delamTestController")]  # reads forces MPI cannot gather
    with pytest.raises(ValueError, match="forces_z"):
        mpi.check(t)
    t = dcb.DCB(dcb.params("paper", layers=2, model_width=2 * 0.54e-3, length=0.03, a0=0.01, mass_scaling=4.0))
    with pytest.raises(ValueError, match="mass_scaling"):  # the processes' sums take each body's one mass
        mpi.check(t)


def _half_elsewhere(keep, steps=40000):
    """A small DCB whose particles beyond mid-length belong to subdomain 1 (integrated by no one
    here, as a neighbour's on a worker); the engine keeps its share (``keepComputed``) or every
    bond. Positions after *steps* steps, the break record, the engine and the subdomains."""
    from yade import O
    from delam import dcb
    p = dcb.params("paper", layers=2, model_width=2 * 0.54e-3, length=0.03, a0=0.01, rate=1.0, damping=0.2,
                   interval=100)
    test = dcb.DCB(p)
    x = np.array([b.state.pos[0] for b in O.bodies])
    sub = (x > np.median(x)).astype(int)
    for b, k in zip(O.bodies, sub):
        b.subdomain = int(k)
    test.engine.compactDropped, test.engine.recordBreaks = False, True
    dropped = test.engine.keepComputed() if keep else 0
    O.run(steps, True)
    return np.array([tuple(b.state.pos) for b in O.bodies]), breaks.break_record(test.engine), test.engine, sub, dropped


def test_a_process_keeps_its_share_of_the_bonds_and_their_sums():
    """``ParallelBondEngine.keepComputed`` keeps exactly the bonds with a particle integrated
    here, and the run is the same to the last digit as with every bond held: each bond stays in
    its chunk, so each particle's forces are summed in the same grouping."""
    pos_all, rec_all, e_all, sub, _ = _half_elsewhere(False)
    id1, id2 = np.asarray(e_all.id1), np.asarray(e_all.id2)
    share = int(np.count_nonzero((sub[id1] == 0) | (sub[id2] == 0)))
    pos, rec, e, _, dropped = _half_elsewhere(True)
    assert 0 < share < len(id1) and len(e.id1) == share and dropped == len(id1) - share
    assert np.all((sub[np.asarray(e.id1)] == 0) | (sub[np.asarray(e.id2)] == 0))
    assert len(rec_all["iter"]) > 0 and np.array_equal(rec["iter"], rec_all["iter"])
    assert np.array_equal(rec["ids"], rec_all["ids"])
    assert np.array_equal(pos, pos_all)
