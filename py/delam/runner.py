"""Running a delamination test: recording, progress, CSV, plots and the summary line.

Shared by the DCB, ELS and FRMM scripts. A test object provides ``load()`` [N],
``displacement()`` [m], ``crack_lengths()`` (primary front, softening front) [m] and
``target`` [m] (the load-point displacement at which the run ends).
"""
import math
import time

import numpy as np
from yade import O
from yade.wrapper import PyRunner

from delam import breaks

COLUMNS = [("displacement", "mm"), ("load", "N"), ("crack_primary", "mm"), ("crack_softening", "mm"),
           ("broken_primary", "-"), ("broken_softening", "-"), ("kinetic", "J"), ("elastic", "J"),
           ("fracture", "J"), ("time", "s"), ("iter", "-")]


class Recorder:
    """Samples the test every *interval* steps (a PyRunner) and prints progress every *report* s."""

    def __init__(self, test, interval=500, report=20.0, quiet=False):
        self.test, self.interval, self.report, self.quiet = test, interval, report, quiet
        self.rows = []
        self.t0 = time.time()
        self.last_report = self.t0
        O.engines = O.engines + [PyRunner(command="delam_recorder.sample()", iterPeriod=interval, label="delamRecorder")]
        import builtins
        builtins.delam_recorder = self  # PyRunner commands run in YADE's __main__/builtins namespace

    def sample(self):
        """Record one row, print progress now and then, pause the run at the target."""
        t = self.test
        a1, a2 = t.crack_lengths()
        n1, n2 = t.broken_counts()
        energy = dict(O.energy.items()) if O.trackEnergy else {}
        kinetic = t.kinetic_energy()
        self.rows.append((t.displacement() * 1e3, t.load(), a1 * 1e3, a2 * 1e3, n1, n2, kinetic,
                          energy.get("bondElastic", math.nan) if O.trackEnergy else math.nan,
                          energy.get("bondFracture", 0.0) if O.trackEnergy else math.nan, O.time, O.iter))
        now = time.time()
        if not self.quiet and now - self.last_report >= self.report:
            frac = max(t.displacement() / t.target, 1e-9)
            eta = (now - self.t0) * (1 - frac) / frac
            print(f"  {100 * frac:5.1f}%  displacement {t.displacement() * 1e3:6.2f} mm  load {t.load():7.2f} N  "
                  f"crack {a1 * 1e3:6.1f} mm  ETA {eta:5.0f} s", flush=True)
            self.last_report = now
        if t.displacement() >= t.target:
            O.pause()

    @property
    def table(self):
        """The recorded rows as an array (columns: COLUMNS)."""
        return np.array(self.rows, float).reshape(-1, len(COLUMNS))

    def write_csv(self, path):
        """Write the recorded rows to *path* with a header naming units."""
        header = ",".join(f"{name}[{unit}]" for name, unit in COLUMNS)
        np.savetxt(path, self.table, delimiter=",", header=header, comments="", fmt="%.9g")
        return path


def run():
    """Run until a Recorder pauses at the test's target displacement; returns the wall time [s]."""
    t0 = time.time()
    O.run()
    O.wait()
    return time.time() - t0


def seconds_per_step(steps, repeats=3, warmup=20):
    """Seconds per step of the current scene: the best of *repeats* runs of *steps* steps after
    *warmup* steps (first-step allocations); the best, because the machines are shared and noisy."""
    O.run(warmup, True)
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        O.run(steps, True)
        best = min(best, (time.perf_counter() - t0) / steps)
    return best


def write_breaks(law, path):
    """The break record as CSV (only if breaks were recorded)."""
    return breaks.write_break_record(law, path) if law.recordBreaks else None


def params_from_table(params_class, make, default_preset="fast", out="run", extra=None):
    """Parameters of a test script from a yade-batch table line (or the defaults).

    Every field of the dataclass *params_class* can be a column, plus ``PRESET`` and ``OUT``
    (the output prefix) and the columns of *extra* (name: default, read afterwards from
    ``yade.params.table``). *make(preset, **overrides)* builds the parameters. Returns
    (params, output prefix)."""
    from dataclasses import fields
    from yade import utils
    names = [f.name for f in fields(params_class)]
    unset = -1  # a value no field takes: marks the columns the table did not give
    table = dict(PRESET=default_preset, OUT=out, **{n: unset for n in names})
    utils.readParamsFromTable(noTableOk=True, **table, **(extra or {}))
    from yade.params import table as given
    chosen = {n: getattr(given, n) for n in names if getattr(given, n) is not unset}
    return make(given.PRESET, **chosen), given.OUT
