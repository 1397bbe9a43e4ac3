"""What the benchmark scripts share: a child yade per OpenMP thread count, and their bar plot.

A benchmark script runs itself again in a child ``yade -j N`` for each thread count
(``in_children``); the child, told by the environment (``is_child``), measures and hands its
results back as one JSON line (``hand_back``)."""
import json
import os
import subprocess
import sys
import time

_CHILD = "DELAM_BENCH_WORKER"
_TAG = "BENCH "


def is_child():
    """Whether this process is a benchmark's child (it measures; the parent reports)."""
    return bool(os.environ.get(_CHILD))


def hand_back(results):
    """Give the parent this child's *results* (a JSON-serialisable dict)."""
    print(_TAG + json.dumps(results), flush=True)


def in_children(args, threads=(1, 2)):
    """Run the calling script with *args* (strings) in a child yade per entry of *threads*; return
    the children's results in that order. Exits with the child's output if one fails."""
    results = []
    for n in threads:
        cmd = ["yade", "-j", str(n), "-n", "-x", sys.argv[0], *args]
        run = subprocess.run(cmd, env={**os.environ, _CHILD: "1"}, capture_output=True, text=True)
        line = [ln for ln in run.stdout.splitlines() if ln.startswith(_TAG)]
        if run.returncode or not line:
            sys.exit(f"bench child with {n} thread(s) failed:\n{run.stdout[-2000:]}\n{run.stderr[-2000:]}")
        results.append(json.loads(line[0][len(_TAG):]))
    return results


def engine_times(steps):
    """Run *steps* steps of the current scene with ``O.timingEnabled`` and return (each engine
    class's time per step [us], engines of one class summed; the whole step's wall time [us]).
    Raises RuntimeError if the scene stopped before *steps* steps (a run that reached its target
    pauses itself): its times would not be of those steps."""
    from yade import O
    start = O.iter
    O.timingEnabled = True
    for e in O.engines:
        e.execTime = 0
    t0 = time.perf_counter()
    O.run(steps, True)
    wall = time.perf_counter() - t0
    O.timingEnabled = False
    if O.iter - start != steps:
        raise RuntimeError(f"steps: the scene ran {O.iter - start} of the {steps} steps asked for (it stopped at "
                           f"step {O.iter}); ask for fewer")
    times = {}
    for e in O.engines:
        times[type(e).__name__] = times.get(type(e).__name__, 0.0) + e.execTime * 1e-3 / steps  # ns -> us
    return times, wall / steps * 1e6


def bar_plot(path, labels, one, two, xlabel, title):
    """Horizontal bars of *one* (1 thread) beside *two* (2 threads) for each of *labels*, to *path*."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    fig, ax = plt.subplots(figsize=(7.5, 3))
    y = np.arange(len(labels))
    ax.barh(y - 0.2, one, 0.4, label="1 thread")
    ax.barh(y + 0.2, two, 0.4, label="2 threads")
    ax.set_yticks(y, labels)
    ax.set_xlabel(xlabel)
    ax.set_title(title)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
