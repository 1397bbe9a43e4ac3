"""Running a delamination test: recording, progress, the run itself and its output files.

Shared by the DCB, ELS and FRMM scripts. A test object provides ``load()`` [N],
``displacement()`` [m], ``crack_lengths()`` (primary front, softening front) [m],
``broken_counts()``, ``kinetic_energy()`` [J], ``target`` [m] (the load-point displacement at
which the run ends) and ``add_runner`` (``delam.dcb.DCB``). Reports are ``delam.report``'s.
"""
import json
import math
import os
import signal
import threading
import time

import numpy as np
from yade import O

from delam import breaks, engines, report

COLUMNS = [("displacement", "mm"), ("load", "N"), ("crack_primary", "mm"), ("crack_softening", "mm"),
           ("broken_primary", "-"), ("broken_softening", "-"), ("kinetic", "J"), ("elastic", "J"),
           ("fracture", "J"), ("time", "s"), ("iter", "-"), ("rate", "m/s")]


def resident_memory():
    """(resident now, peak resident) [MB] of this process, from /proc/self/status (VmRSS, VmHWM)."""
    with open("/proc/self/status") as f:
        fields = dict(line.split(":", 1) for line in f if line.startswith(("VmRSS", "VmHWM")))
    return tuple(int(fields[k].split()[0]) / 1024 for k in ("VmRSS", "VmHWM"))


def trim_memory():
    """Hand the memory freed (interactions the bond engine took over, erased bodies) back to the
    system (glibc's malloc_trim), so that the resident memory is what lives."""
    import ctypes
    ctypes.CDLL("libc.so.6").malloc_trim(0)


def progress_line(t0, frac0, displacement, target, load, crack):
    """A run's progress: the fraction of its *target* [m] reached by *displacement* [m], *load*
    [N], *crack* [m], and the time left at the pace since *t0* [s] (when it was at *frac0*)."""
    frac = max(displacement / target, 1e-9)
    eta = (time.time() - t0) * (1 - frac) / max(frac - frac0, 1e-9)
    return (f"  {100 * frac:5.1f}%  displacement {displacement * 1e3:6.2f} mm  load {load:7.2f} N  "
            f"crack {crack * 1e3:6.1f} mm  ETA {eta:5.0f} s")


def at_target(test):
    """Whether *test*'s load point has reached its target displacement: where a Recorder pauses the
    run (so a check due there is the last)."""
    return test.displacement() >= test.target


class Recorder:
    """Samples the test every *interval* steps (a PyRunner) and prints progress every *report* s."""

    def __init__(self, test, interval=500, report=20.0, quiet=False):
        self.test, self.interval, self.report, self.quiet = test, interval, report, quiet
        self.rows = []
        self.hooks = []  # called after each row, before the pause at the target (QuasiStaticCheck)
        self.paused_in = None  # the step in which it paused the run
        global _latest
        _latest = self
        self.t0, self.frac0 = time.time(), 0.0  # when and at which fraction of the target this run started
        self.last_report = self.t0
        test.add_runner(self.sample, interval, "delamRecorder")

    def sample(self):
        """Record one row, print progress now and then, pause the run at the target."""
        t = self.test
        a1, a2 = t.crack_lengths()
        n1, n2 = t.broken_counts()
        energy = dict(O.energy.items()) if O.trackEnergy else {}
        kinetic = t.kinetic_energy()
        self.rows.append((t.displacement() * 1e3, t.load(), a1 * 1e3, a2 * 1e3, n1, n2, kinetic,
                          energy.get("bondElastic", math.nan) if O.trackEnergy else math.nan,
                          energy.get("bondFracture", 0.0) if O.trackEnergy else math.nan, O.time, O.iter,
                          getattr(t, "rate", math.nan)))
        now = time.time()
        if not self.quiet and now - self.last_report >= self.report:
            print(progress_line(self.t0, self.frac0, t.displacement(), t.target, t.load(), a1), flush=True)
            self.last_report = now
        for hook in self.hooks:
            hook()
        if at_target(t):
            self.paused_in = O.iter
            O.pause()

    @property
    def table(self):
        """The recorded rows as an array (columns: COLUMNS)."""
        return np.array(self.rows, float).reshape(-1, len(COLUMNS))

    def write_csv(self, path):
        """Write the recorded rows to *path* with a header naming units."""
        return write_table(self.table, path)


def write_table(table, path):
    """Write a run's rows (columns: COLUMNS) to *path* as CSV with a header naming units; returns *path*."""
    header = ",".join(f"{name}[{unit}]" for name, unit in COLUMNS)
    np.savetxt(path, table, delimiter=",", header=header, comments="", fmt="%.9g")
    return path


class QuasiStaticCheck:
    """The run's own estimate of its distance from quasi-static (``quasistatic.distance``: its
    load against the load of linear statics of the lattice with the bonds broken so far, at the
    same displacement), made a few times: once just past the peak (the first sample,
    once a primary bond has broken, whose load, the median of the last samples over
    ``report.SMOOTHING_WINDOW`` (the curve's own smoothing), is *drop* below
    its running maximum: softening bonds break before the peak and make smaller dips) and at
    *after* evenly spaced displacements from there to the target. The load checked is averaged
    over the ring the breaks set off (``window``, ``averaged_load``), as the reported curve is
    (``report.averaged``): a slower loading would not take the ring away, so the controller must
    not learn from it. A check due while a primary bond broke within that window averages over
    the samples since that break if they span a period of the ring, and else waits for that (at
    most four windows, and a fifth of the way left to the target): the mean would mix crack
    states, and the distance would depend on where in a crack jump the sample fell. Once the check
    past the peak has come due it stays due until it is made: a noisy load (an unstable crack's)
    may rise back over the drop while it waits, and a wait begun again at each rise would never
    end. Where the run shows no ring (``report.ring_period`` nan) the load is the last
    ``report.SMOOTHING_WINDOW`` samples' median, after at most one window's wait. Each check costs
    one static solution, and a few more on one factorisation where the run's crack may have run
    ahead of the limit's (``quasistatic.distance``). ``rows`` holds them (COLUMNS, UNITS);
    ``summary`` reduces them."""

    COLUMNS = ("displacement", "load", "static", "failure_index", "restored", "reference", "distance")
    UNITS = ("mm", "N", "N", "-", "-", "N", "-")

    def __init__(self, test, recorder, drop=0.02, after=4, controller=None):
        self.test, self.recorder, self.drop, self.after = test, recorder, drop, after
        self.controller = controller  # a delam.control.LoadingController that learns from each check
        self.rows, self.highest, self.waited = [], 0.0, 0  # waited: samples a due check has waited
        self.past_peak = False  # the check just past the peak has come due (it stays due until made)
        self.wait_from = None  # displacement where the due check's wait began [mm]
        self.singular = 0  # checks left out: the statics of their crack state had a mechanism
        self.next = self.step = None  # displacement of the next check and the spacing of the later ones [mm]
        self._period = None  # the ring's period [samples], kept once its record is complete (window)
        # on the recorder's samples, before its pause at the target: a PyRunner after it could run
        # after the run has returned (the pause ends the step while the caller goes on)
        recorder.hooks.append(self.sample)

    def window(self):
        """Samples the check averages the load over: ``report.RING_PERIODS`` periods of the run's
        ring (``report.ring_period`` of the record so far), at least ``report.SMOOTHING_WINDOW``.
        Once a primary bond has broken the record it is measured on is complete, and the period
        is kept (a check may ask at every sample while it waits)."""
        rows = self.recorder.rows
        period = self._period
        if period is None:
            period = report.ring_period(self.recorder.table) if rows else math.nan
            if rows and rows[-1][4] > 0:
                self._period = period
        if not math.isfinite(period):
            return report.SMOOTHING_WINDOW
        return max(report.SMOOTHING_WINDOW, int(round(report.RING_PERIODS * period)))

    def averaged_load(self, window):
        """The load [N] of the last *window* samples as the run carries it quasi-statically, at the
        current displacement: their running median's mean (``report.averaged``), scaled by the
        displacement now over the samples' mean displacement (the crack state's load is linear in
        it), so that the statics of this displacement compare with it. Without a ring (*window*
        not longer than ``report.SMOOTHING_WINDOW``) the median of the last *window* samples."""
        if window <= report.SMOOTHING_WINDOW:
            return float(np.median([r[1] for r in self.recorder.rows[-window:]]))
        rows = np.array(self.recorder.rows[-(window + report.SMOOTHING_WINDOW):], float)
        disp, load = rows[-window:, 0], report.smoothed(rows[:, 1])[-window:]
        return float(load.mean() * self.test.displacement() * 1e3 / disp.mean())

    def sample(self):
        """Check now if the run is just past its peak or at the next check's displacement, or
        make the controller's confirming check (``LoadingController.confirm_due``: no row; it
        waits for a window as a check does) (the Recorder calls it after each row)."""
        rows, median = self.recorder.rows, report.SMOOTHING_WINDOW
        if len(rows) < median:
            return
        load = self.averaged_load(median)  # the median of the last SMOOTHING_WINDOW samples
        d = self.test.displacement() * 1e3
        self.highest = max(self.highest, load)
        self.past_peak = self.next is None and (
            self.past_peak or (load < (1 - self.drop) * self.highest and self.test.broken_counts()[0] > 0))
        due = self.past_peak or (self.next is not None and d >= self.next - 1e-9 and len(self.rows) <= self.after)
        # the controller's check that confirms a rise of its coefficient: no row, it only calibrates
        confirm = not due and self.controller is not None and self.controller.confirm_due()
        if not (due or confirm):
            self.waited = 0
            return
        # A primary break within the window: its mean would mix the loads before and after it,
        # while the statics see the crack after it. Average over the samples since the last one
        # if they span a period of the ring at least (its mean is then the static state's); else
        # wait for that, up to 4 windows (a fast-growing crack), then take the whole window.
        # Without a ring (no period measured) the window is the median's: wait up to one window
        # for one without a primary break, then check on the median.
        # At the target the recorder pauses the run after this sample: a check due there cannot wait.
        # Nor past a fifth of the way left to the target: where the ring is slow against the
        # sampling (an FRMM's), four windows can span the crack's whole growth.
        window, last = min(self.window(), len(rows)), at_target(self.test)
        if self.waited == 0:
            self.wait_from = d
        patient = not last and d - self.wait_from < (self.test.target * 1e3 - self.wait_from) / (self.after + 1)
        if window <= median:
            if rows[-window][4] != rows[-1][4] and self.waited < window and patient:
                self.waited += 1
                return
        else:
            least = max(median, window // report.RING_PERIODS)
            same = next((k for k in range(1, window + 1) if rows[-k][4] != rows[-1][4]), window + 1) - 1
            if same < least and self.waited < 4 * window and patient:
                self.waited += 1
                return
            if same >= least:
                window = same
        self.waited = 0
        if confirm:
            self.measure(self.averaged_load(window), window)
            return
        if not self.check(self.averaged_load(window), window):
            return  # the statics of this crack state is singular: retried at the next sample
        if self.next is None:
            self.step = (self.test.target * 1e3 - d) / self.after
            self.next = d + self.step
        else:
            self.next += self.step

    def check(self, load, window):
        """One check at the current state, the run's *load* [N] (averaged over the last *window*
        samples) against its statics: a row; False (no row) if the statics of this crack state has
        a mechanism (``quasistatic.distance``)."""
        out = self.measure(load, window)
        if not math.isfinite(out["distance"]):
            self.singular += 1
            return False
        self.rows.append(tuple(float(out[c]) for c in self.COLUMNS))
        return True

    def measure(self, load=None, window=None):
        """``distance_now`` (*load*, *window*); the controller, if any, calibrates on it."""
        if window is None:
            window = min(self.window(), len(self.recorder.rows))
        out = self.distance_now(load, window)
        if self.controller is not None:
            self.controller.calibrate(out, window * self.recorder.interval)
        return out

    def distance_now(self, load=None, window=None):
        """``quasistatic.distance`` now, for *load* [N] averaged over the last *window* samples
        (``averaged_load`` over ``window()`` samples if None), without a row and without
        calibrating: what the controller's hold at the crack's start asks to tell whether the
        crack has caught up with its statics."""
        from delam import quasistatic
        rows = self.recorder.rows
        if window is None:
            window = min(self.window(), len(rows))
        if load is None:
            if window < 1:
                return dict(distance=math.nan, failure_index=math.nan)
            load = self.averaged_load(window)
        span = rows[-1][0] - rows[-window][0] if len(rows) >= window > 0 else 0.0  # displacement averaged over [mm]
        with engines.timed("checks"):
            return quasistatic.distance(self.test, load, span)

    def state(self):
        """What a checkpoint keeps."""
        return dict(rows=self.rows, highest=self.highest, next=self.next, step=self.step, waited=self.waited,
                    past_peak=self.past_peak, wait_from=self.wait_from,
                    singular=self.singular)

    def restore(self, state):
        """Continue from a checkpoint's *state* (``state``)."""
        # rows of a checkpoint made before the columns restored and reference: those unknown
        self.rows = [tuple(r) if len(r) == len(self.COLUMNS) else tuple(r[:4]) + (math.nan, math.nan, r[-1])
                     for r in state["rows"]]
        self.highest, self.next, self.step = state["highest"], state["next"], state["step"]
        self.waited, self.singular = state.get("waited", 0), state.get("singular", 0)
        self.past_peak, self.wait_from = state.get("past_peak", False), state.get("wait_from")

    def summary(self):
        """dict: ``quasi_static_peak`` (the distance just past the peak, nan if the load never fell),
        ``quasi_static_rms`` (RMS of the later checks' distances) and ``quasi_static_max`` (the
        largest distance in magnitude) [-], ``quasi_static_checks`` (how many) and
        ``quasi_static_singular`` (checks left out: their crack state's statics had a mechanism)."""
        dist = np.array([r[-1] for r in self.rows])
        return dict(quasi_static_peak=dist[0] if len(dist) else math.nan,
                    quasi_static_rms=math.sqrt(np.mean(dist[1:] ** 2)) if len(dist) > 1 else math.nan,
                    quasi_static_max=dist[np.argmax(np.abs(dist))] if len(dist) else math.nan,
                    quasi_static_checks=len(dist), quasi_static_singular=self.singular)

    def write_csv(self, path):
        """Write the checks' rows to *path* (COLUMNS, with units in the header); returns *path*."""
        header = ",".join(f"{c}[{u}]" for c, u in zip(self.COLUMNS, self.UNITS))
        np.savetxt(path, np.array(self.rows, float).reshape(-1, len(self.COLUMNS)), delimiter=",",
                   header=header, comments="", fmt="%.9g")
        return path


_latest = None  # the latest Recorder made (run's default)


class Interrupted(Exception):
    """A run stopped by a signal (``signum``: SIGINT or SIGTERM), paused at the end of a step."""

    def __init__(self, signum):
        super().__init__(f"run stopped by signal {signal.Signals(signum).name}")
        self.signum = signum


def run(recorder=None):
    """Check the engines (``delam.engines.check_engines``), then run until a Recorder pauses at the
    test's target displacement; returns the wall time [s]. A SIGINT or SIGTERM meanwhile pauses
    the run and raises ``Interrupted`` (the previous handlers are back afterwards).

    YADE's pause ends the loop after the current step, but ``O.wait`` returns as soon as the pause
    is asked for: the rest of that step (engines after the caller) may still be running. So this
    returns only once the step of the pause has ended: that of *recorder*'s pause
    (``Recorder.paused_in``; the latest Recorder made if None), or for a signal the step that was
    running (up to 10 s)."""
    engines.check_engines()
    recorder = recorder or _latest
    if recorder is not None:
        recorder.paused_in = None
    t0 = time.time()
    caught = []

    def stop(signum, frame):
        caught.append((signum, O.iter))
        O.pause()

    main = threading.current_thread() is threading.main_thread()
    previous = {s: signal.signal(s, stop) for s in (signal.SIGINT, signal.SIGTERM)} if main else {}
    try:
        O.run()
        while O.running and not caught:
            time.sleep(0.05)  # in Python, so that the handlers run
        O.wait()
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
    if caught:
        _step_ended(caught[0][1], timeout=10.0)
        raise Interrupted(caught[0][0])
    if recorder is not None and recorder.paused_in is not None:
        _step_ended(recorder.paused_in)
    return time.time() - t0


def _step_ended(step, timeout=None):
    """Wait until the scene has moved past *step* (O.iter > step), or *timeout* seconds passed
    (a pause asked between two steps ends none)."""
    t0 = time.time()
    while O.iter <= step and (timeout is None or time.time() - t0 < timeout):
        time.sleep(0.001)


#: Parameters a resumed run may change: how far it goes.
RESUMABLE_CHANGES = ("target",)


#: The lists of objects in the scene's classes (a dispatcher's functors, the bond engine's roles,
#: a property); their other lists hold numbers.
_OBJECT_LISTS = ("functors", "roles")


def scene_layout():
    """{class name: its attribute names} for every class of the current scene's engines (and their
    functors), materials, particles' shapes and states and the interactions' geometry and physics.
    A binary scene file stores the attributes in this order without their names, so a plugin
    whose classes have gained or lost an attribute since a checkpoint was written cannot read it
    (``Checkpoint.load`` compares the layouts first). Hidden attributes (``Attr::hidden``) are
    not listed: a change to one shows only when the scene file fails to load."""
    from yade import wrapper
    layout, seen = {}, set()

    def visit(obj):
        name = type(obj).__name__
        if name in seen:
            return
        seen.add(name)
        fresh = type(obj)().dict()
        layout[name] = list(fresh)
        for key in _OBJECT_LISTS:
            for item in getattr(obj, key, None) or []:
                visit(item)
        for key, value in fresh.items():
            # only what may hold an object: reading a bond engine's array copies millions of numbers
            if key not in _OBJECT_LISTS and (value is None or isinstance(value, wrapper.Serializable)):
                item = getattr(obj, key)
                if item is not None:
                    visit(item)

    for obj in list(O.engines) + list(O.materials):
        visit(obj)
    for b in O.bodies:
        if b is not None:
            visit(b.shape), visit(b.state)
    for i in O.interactions:
        visit(i.geom), visit(i.phys)
        break
    return layout


def _layout_changes(saved):
    """The classes of a checkpoint's layout (``scene_layout``) this build does not have, or has
    with other attributes, as text; empty if the build can read the checkpoint's scene file."""
    from yade import wrapper
    changes = []
    for name, keys in sorted(saved.items()):
        cls = getattr(wrapper, name, None)
        if cls is None:
            changes.append(f"{name} (not in this build)")
            continue
        now = list(cls().dict())
        if now != keys:
            added, removed = [k for k in now if k not in keys], [k for k in keys if k not in now]
            what = ", ".join([f"+{k}" for k in added] + [f"-{k}" for k in removed]) or "attributes reordered"
            changes.append(f"{name} ({what})")
    return changes


class Checkpoint:
    """Saves a run every *every* seconds of wall time so that it can be resumed (``resume``):
    PREFIX-checkpoint.bin.gz, the scene (particles, bonds and the bond engine's arrays, break
    record, engines, time step and time; binary, so that every double is kept), and
    PREFIX-checkpoint.json, the Python side (the recorder's rows, the test's own state such as
    the MMB lever's rotation rate) and the scene's class layout (``scene_layout``, checked before
    loading). Both are written by one PyRunner call, between two steps."""

    def __init__(self, test, recorder, prefix, every=300.0, check=None, controller=None):
        self.test, self.recorder, self.prefix, self.check = test, recorder, prefix, check
        self.controller = controller
        if every:
            test.add_runner(self.save, None, "delamCheckpoint", real_period=every)

    @property
    def paths(self):
        """(scene file, Python-state file)."""
        return self.prefix + "-checkpoint.bin.gz", self.prefix + "-checkpoint.json"

    def save(self):
        """Write both files now (a temporary name first, so that a crash leaves the last good pair)."""
        from dataclasses import asdict
        scene, state = self.paths
        O.save(scene + ".tmp.bin.gz")
        with open(state + ".tmp", "w") as f:
            json.dump(dict(iter=O.iter, rows=self.recorder.rows, test=self.test.checkpoint_state(),
                           tip_share=getattr(self.test, "eta", 1.0), tip_start=report.tip_start(self.test).tolist(),
                           params=asdict(self.test.p), check=self.check.state() if self.check else None,
                           controller=self.controller.state() if self.controller else None,
                           layout=scene_layout()), f)
        os.replace(scene + ".tmp.bin.gz", scene)
        os.replace(state + ".tmp", state)

    @staticmethod
    def saved_tip_share(prefix):
        """The ``quasistatic.TipShare`` of PREFIX's checkpoint, None if there is none."""
        from delam import quasistatic
        saved = Checkpoint.saved(prefix)
        if "tip_share" not in saved:
            return None
        start = np.array(saved.get("tip_start", []), float).reshape(-1, 6)
        return quasistatic.TipShare(float(saved["tip_share"]), start)

    @staticmethod
    def saved(prefix):
        """The Python-state dict of PREFIX's checkpoint (``save``), {} if there is none."""
        path = prefix + "-checkpoint.json"
        if not os.path.exists(path):
            return {}
        with open(path) as f:
            return json.load(f)

    def remove(self):
        """Delete the pair (the run it was for has finished)."""
        for path in self.paths:
            if os.path.exists(path):
                os.remove(path)

    def load(self):
        """Replace the scene by the saved one and restore the recorder's rows and the test's state;
        the test must have been built with the same parameters (its particles and groups are the
        file's)."""
        scene, state = self.paths
        from dataclasses import asdict
        with open(state) as f:
            saved = json.load(f)
        now = json.loads(json.dumps(asdict(self.test.p)))  # as the file holds them (tuples become lists)
        # a parameter added since the checkpoint was made had its default then
        default = json.loads(json.dumps(asdict(type(self.test.p)())))
        changed = sorted(k for k in set(now) | set(saved["params"])
                         if k not in RESUMABLE_CHANGES and now.get(k) != saved["params"].get(k, default.get(k)))
        if changed:
            raise ValueError(f"checkpoint: {state} was made with other parameters: {', '.join(changed)} "
                             "(only the target may change on resuming)")
        changes = _layout_changes(saved.get("layout", {}))
        if changes:
            raise ValueError(f"checkpoint: {scene} was written by a build of the plugin whose classes differ from "
                             f"this one's: {'; '.join(changes)} (attributes this build has +, the file's -); "
                             "resume it with the checkout that wrote it, or start the run again")
        try:
            O.load(scene)
        except (RuntimeError, MemoryError) as err:  # a layout it cannot read: "unregistered class", a size misread
            raise ValueError(f"checkpoint: {scene} cannot be read by this build of the plugin "
                             f"({type(err).__name__}: {err}); resume it "
                             "with the checkout that wrote it, or start the run again") from err
        if O.iter != saved["iter"]:
            raise ValueError(f"checkpoint: {scene} is at step {O.iter}, {state} at step {saved['iter']} (not a pair)")
        self.recorder.rows = [tuple(r) for r in saved["rows"]]
        self.recorder.t0, self.recorder.frac0 = time.time(), self.test.displacement() / self.test.target
        self.test.restore_state(saved["test"])
        if self.check is not None and saved.get("check"):
            self.check.restore(saved["check"])
        if self.controller is not None and saved.get("controller"):
            self.controller.restore(saved["controller"])
        self.test.rebind()


def step_times(steps, repeats=3, warmup=20):
    """(wall, CPU) seconds per step of the current scene, each the best of *repeats* runs of *steps*
    steps after *warmup* steps (first-step allocations); the best, because the machines are shared
    and noisy. The process's CPU time is, with one thread, the wall time of an idle machine, and on
    a shared one it does not count the time other processes had the core."""
    O.run(warmup, True)
    wall = cpu = math.inf
    for _ in range(repeats):
        w, c = time.perf_counter(), time.process_time()
        O.run(steps, True)
        wall, cpu = min(wall, (time.perf_counter() - w) / steps), min(cpu, (time.process_time() - c) / steps)
    return wall, cpu


def seconds_per_step(steps, repeats=3, warmup=20):
    """Wall seconds per step of the current scene (``step_times``)."""
    return step_times(steps, repeats, warmup)[0]


def run_test(p, test_class, prefix, quiet=False, checkpoint=300.0, resume=False):
    """Build *test_class* (``delam.dcb.DCB`` or a subclass) with parameters *p*, run it to its
    target and write PREFIX.csv, PREFIX-breaks.csv, PREFIX-quasistatic.csv, PREFIX.png and
    PREFIX-summary.json (``write_summary``); returns
    (test, table, the ``delam.report.summary`` dict with the ``QuasiStaticCheck`` summary). *checkpoint*: seconds of wall time between checkpoints
    (``Checkpoint``; 0: none); *resume*: continue from PREFIX's checkpoint instead of the start.
    On SIGINT or SIGTERM the outputs of what was done and a checkpoint are written, and the
    process exits with status 128 + the signal's number; a run that reaches its target deletes
    its checkpoint."""
    t0 = time.time()
    engines.reset_wall()
    # resuming: the scene file holds the bonds' energies, the tip share need not be measured again
    test = test_class(p, Checkpoint.saved_tip_share(prefix) if resume else None)
    rec, check, controller, ckpt = attach(test, prefix, quiet, checkpoint)
    if resume:
        ckpt.load()
        if not quiet:
            print(f"{test.name}: resumed from {ckpt.paths[0]} at step {O.iter}, "
                  f"{test.displacement() * 1e3:.3f} mm", flush=True)
    elif not quiet:
        steps = (f"the load line's speed controlled toward {100 * p.tolerance:g}% from quasi-static, from {p.rate:g} m/s"
                 if controller else f"{test.steps:.3g} steps")
        print(f"{test.name}: {test.lam.n_particles} particles, {test.lam.n_bonds} bonds, dt = {O.dt:.3g} s, "
              f"{steps} to {p.target * 1e3:g} mm", flush=True)
    built, first, tip = time.time() - t0, O.iter, engines.timed_parts()[0].get("tip share", 0.0)
    engines.reset_wall()
    try:
        run(rec)
    except Interrupted as stop:
        ckpt.save()
        write_outputs(test, rec, prefix, check, controller)
        print(f"{test.name}: {stop} at step {O.iter}, {test.displacement() * 1e3:.3f} mm; wrote {prefix}.csv, "
              f"{prefix}-breaks.csv, {prefix}.png and the checkpoint {ckpt.paths[0]} (run again with --resume to continue)",
              flush=True)
        raise SystemExit(128 + stop.signum)
    wall = time.time() - t0
    parts = wall_parts(built, tip, wall - built, O.iter - first)
    table = write_outputs(test, rec, prefix, check, controller)
    ckpt.remove()  # finished: nothing to resume
    summary = dict(report.summary(test, table, wall, O.iter), wall_parts=parts, **check.summary())
    summary.update(controller.summary() if controller else dict(controlled=False))
    write_summary(summary, prefix + "-summary.json")
    return test, table, summary


#: The names ``wall_parts`` gives the parts ``engines.timed`` measures (PyRunner labels and others).
PART_NAMES = {"delamRecorder": "recorder", "delamLoadingController": "controller", "delamCheckpoint": "checkpoints",
              "delamVTK": "VTK", "delamSlowDown": "slow-down"}


def wall_parts(built, tip, running, steps):
    """Where a run's wall time went, as a dict of seconds: ``build`` (*built*: the lattice, its tip
    share, the engines), ``tip share`` (*tip*: its break sequence, part of the build; 0 on a
    resume), ``steps`` (of the *running* time, what the engines took: the rest after
    the timed parts), ``steps_run`` (*steps* in this process) and the parts ``engines.timed``
    measured since the run's start (``checks``: the quasi-static checks, the hold's included;
    ``loading frequency``: the controller's updates of omega; each PyRunner under ``PART_NAMES``),
    with ``calls`` (how many of each)."""
    wall, calls = engines.timed_parts()
    named = {PART_NAMES.get(k, k): v for k, v in wall.items()}
    return dict(build=built, **{"tip share": tip}, steps=running - sum(wall.values()), steps_run=steps, **named,
                calls={PART_NAMES.get(k, k): v for k, v in calls.items()})


def write_summary(summary, path):
    """The run's summary dict (``run_test``) as JSON at *path*, for reports over many runs."""
    with open(path, "w") as f:
        json.dump({k: (float(v) if isinstance(v, (np.floating, np.integer)) else v) for k, v in summary.items()},
                  f, indent=1, default=str)
    return path


def attach(test, prefix, quiet=False, checkpoint=300.0):
    """What a run of *test* records and does beside the physics, in this order: its ``Recorder``,
    the ``delam.control.LoadingController`` if its parameters ask for ``control``, the
    ``QuasiStaticCheck`` (which calibrates the controller; its first calibration when the
    interface nears failure) and the ``Checkpoint`` (every *checkpoint* s, 0: none). Returns
    (recorder, check, controller or None, checkpoint)."""
    p = test.p
    rec = Recorder(test, interval=p.interval, quiet=quiet)
    controller = None
    if getattr(p, "control", False):
        from delam.control import LoadingController
        controller = LoadingController(test, p.tolerance, hold=getattr(p, "hold", True))
    check = QuasiStaticCheck(test, rec, controller=controller)
    if controller is not None:
        controller.on_check.append(lambda: check.measure(test.load(), report.SMOOTHING_WINDOW))
        controller.hold_check = check.distance_now
    return rec, check, controller, Checkpoint(test, rec, prefix, checkpoint, check, controller)


def write_outputs(test, rec, prefix, check=None, controller=None):
    """PREFIX.csv (the recorder's rows), PREFIX-breaks.csv, PREFIX-quasistatic.csv (the
    ``QuasiStaticCheck`` rows, if given), PREFIX-control.csv (the ``LoadingController``'s, if
    given) and PREFIX.png of what was run; returns the table."""
    table = rec.table
    rec.write_csv(prefix + ".csv")
    if check is not None:
        check.write_csv(prefix + "-quasistatic.csv")
    if controller is not None:
        controller.write_csv(prefix + "-control.csv")
    write_breaks(test.lam.law, prefix + "-breaks.csv")
    report.plot(test, table, prefix + ".png")
    return table


def write_breaks(law, path):
    """The break record as CSV (only if breaks were recorded)."""
    return breaks.write_break_record(law, path) if law.recordBreaks else None


def params_from_table(params_class, make, default_preset="fast", out="run", extra=None):
    """Parameters of a test script from a yade-batch table line (or the defaults).

    Every field of the dataclass *params_class* can be a column, plus ``PRESET`` and ``OUT``
    (the output prefix), ``RESUME`` and the columns of *extra* (name: default, read afterwards from
    ``yade.params.table``). *make(preset, **overrides)* builds the parameters. Returns
    (params, output prefix)."""
    from dataclasses import fields
    from yade import utils
    names = [f.name for f in fields(params_class)]
    unset = -1  # a value no field takes: marks the columns the table did not give
    table = dict(PRESET=default_preset, OUT=out, RESUME=False, **{n: unset for n in names})
    utils.readParamsFromTable(noTableOk=True, **table, **(extra or {}))
    from yade.params import table as given
    chosen = {n: getattr(given, n) for n in names if getattr(given, n) is not unset}
    return make(given.PRESET, **chosen), given.OUT


def tests():
    """Every test by its TEST name: (parameters function ``(preset, **overrides)``, scene class)."""
    from delam import dcb, els, enf, mmb
    return {"DCB": (dcb.params, dcb.DCB), "ELS": (lambda preset="fast", **kw: els.params("ELS", preset, **kw), els.ELS),
            "FRMM": (lambda preset="fast", **kw: els.params("FRMM", preset, **kw), els.FRMM),
            "ENF": (enf.params, enf.ENF), "MMB": (mmb.params, mmb.MMB)}


def test_from_table(default_test="DCB", out="", extra=None, defaults=None):
    """(TEST name, scene class, parameters, output prefix) of the test a yade-batch line names in
    its TEST column (*default_test* if none), its parameters from the other columns
    (``params_from_table``; MMBParams holds every test's fields, and a column the named test does
    not have is refused by its parameters function) over *defaults* (a dict of fields). *extra*:
    more columns, as for ``params_from_table``."""
    from delam import mmb
    registry = tests()

    def make(preset="fast", **overrides):
        from yade.params import table
        if table.TEST not in registry:
            raise ValueError(f"TEST must be one of {sorted(registry)}, got {table.TEST!r}")
        return registry[table.TEST][0](preset, **{**(defaults or {}), **overrides})

    p, out = params_from_table(mmb.MMBParams, make, out=out, extra={"TEST": default_test, **(extra or {})})
    from yade.params import table
    return table.TEST, registry[table.TEST][1], p, out


def resume_requested():
    """Whether a script's run continues from its checkpoint (``Checkpoint``): ``--resume`` on the
    script's command line (``yade -n -x scripts/dcb.py --resume``) or a RESUME column set to True."""
    import sys
    from yade.params import table
    return "--resume" in sys.argv[1:] or bool(getattr(table, "RESUME", False))
