"""Scaling under MPI: time per step and memory per process of a DCB run in one process and split
along its length under ``yade.mpy`` (a master and W workers), and the model of its scaling that
these measurements give.

    scripts/yade-env yade -n -x scripts/bench_mpi.py [CASE] [STEPS] [RUNS]

CASE ``paper``: the paper's full-width DCB (L = 180 mm, 10 mm wide, 3 layers per arm,
seven-bond; default), or ``laminate``: the same lay-up 40 mm wide and as long as a
1,000,000-particle lattice needs. STEPS steps (default 2000) are timed after the split. RUNS
(default ``1,2,mpi2``): one process with 1 thread (``1``), with 2 threads (``2``), and a
master with W workers of one thread each (``mpiW``: ``mpirun -np W+1 --oversubscribe``), each a
child process running this script with ``--child``. Each builds the DCB as
``scripts/run_mpi.py`` does (``delam.mpi``: the processes build in turn, split, keep their
bonds) and loads it at the paper's rate.

Prints a table (per process: particles it integrates, copies of its neighbours' particles,
bonds, ms per step, of which in the exchange of states (waiting for the neighbours included),
states received per step, resident and peak memory) and the model; writes bench_mpi-CASE.md and bench_mpi-CASE.png
(time per step measured, and the model's speed-up to 512 processes) and bench_mpi-CASE.json (the
rows) in the working directory.

The model (needs runs ``1`` and ``mpi2``). A step of W workers takes t(W) = c t1 / W + t_x:
t1 the one-process, one-thread step; c what a worker's share of it costs over t1 / W (W times the
slowest worker's step without its exchange, over t1: the memory it shares with the other
worker, the subdomain's bookkeeping, its share larger than the mean); and t_x the exchange of the copies'
states of the slowest worker (the others wait for it), as ``mpi2`` measures it. On a cluster a message
crosses the network: t_x + 2 alpha + 2 q s / beta + 2 alpha log2(P) / n, two neighbours per slab,
q copies per boundary of s = 104 bytes each (pos, vel, angVel, ori), and the sum over all
processes every n = ``interval`` steps (the only collective: there is no barrier per step), at a
latency alpha = 2 us and a bandwidth beta = 5 GB/s (assumed: an InfiniBand-class network). The
master is one of the P processes (W = P - 1). Slabs along x need one particle diameter each at
least (a bond reaches the next column of particles), which caps W for a given length.
"""
import json
import math
import os
import subprocess
import sys
import time

import numpy as np

SCRIPT = os.path.abspath(sys.argv[0])  # YADE runs a script with its own __file__
STATE_BYTES = 13 * 8  # pos, vel, angVel (3 each), ori (4): what mpy sends per copy and step
ALPHA, BETA = 2e-6, 5e9  # assumed cluster network: latency [s], bandwidth [B/s]
D = 0.54e-3  # the paper's particle diameter, 3 layers in 1.62 mm [m]


def params(case):
    """DCB parameters of a case (module docstring)."""
    from delam import dcb, packing
    if case == "paper":
        return dcb.params("paper", interval=1000)
    if case == "laminate":
        width = 0.04
        nx, ny = packing.grid_size(1.0, width, D)
        return dcb.params("paper", width=width, length=1_000_000 / (6 * ny) * D, interval=1000)
    raise ValueError(f"CASE must be 'paper' or 'laminate', got {case!r}")


def child(case, steps):
    """One run (this process one of mpirun's, or alone): its rows, printed by the master."""
    from yade import O
    from delam import dcb, mpi, runner
    rank, size = mpi.processes()
    test = mpi.build_in_turn(lambda: dcb.DCB(params(case)))
    comm, sub = mpi.prepare(test, quiet=True)
    t0 = time.time()
    mpi.split(comm, test)
    split = time.time() - t0
    received, neighbours = 0, 0
    if comm is not None:  # the neighbours whose copies this process takes (delam.mpi.Exchange)
        mpi._exchange.seconds = 0.0
        received = sum(len(O.subD.mirrorIntersections[k]) for k in mpi._exchange.sources)
        neighbours = len(mpi._exchange.sources)
    held = [b for b in O.bodies if b is not None and not b.isSubdomain]
    own = len(held) if comm is None else sum(1 for b in held if b.subdomain == rank)
    t0 = time.time()
    O.run(steps, True)
    wall = time.time() - t0
    exchange = (mpi._exchange.seconds if comm is not None else 0.0) / steps
    rss, hwm = runner.resident_memory()
    row = dict(rank=rank, processes=size, threads=O.numThreads, particles=test.lam.n_particles,
               all_bonds=test.lam.n_bonds, own=own, copies=len(held) - own, bonds=len(mpi.engine()),
               ms_per_step=wall / steps * 1e3, exchange_ms=exchange * 1e3, received=received, neighbours=neighbours,
               split_s=split,
               rss_mb=rss, peak_mb=hwm, steps=steps, interval=test.p.interval)
    rows = comm.gather(row, root=0) if comm is not None else [row]
    if rank == 0:
        print("BENCH-ROWS " + json.dumps(rows), flush=True)


def launch(case, steps, kind):
    """Run one child (kind '1', '2': threads of one process; 'mpiW': a master and W workers); its rows."""
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_btl="self,vader",
               OMPI_MCA_mpi_yield_when_idle="1")
    child_args = ["-n", "-x", SCRIPT, "--child", case, str(steps)]
    if kind.startswith("mpi"):
        cmd = ["mpirun", "-np", str(int(kind[3:]) + 1), "--oversubscribe", "yade", "-j", "1"] + child_args
    else:
        cmd = ["yade", "-j", kind] + child_args
    print(f"  running: {' '.join(cmd[:cmd.index('-x')])} ...", flush=True)
    t0 = time.time()
    done = subprocess.run(cmd, env=env, capture_output=True, text=True)
    lines = [ln for ln in done.stdout.splitlines() if ln.startswith("BENCH-ROWS ")]
    if done.returncode != 0 or not lines:
        raise RuntimeError(f"{' '.join(cmd)} failed ({done.returncode}):\n{done.stdout[-2000:]}\n{done.stderr[-2000:]}")
    print(f"  done in {time.time() - t0:.0f} s", flush=True)
    return json.loads(lines[-1][len("BENCH-ROWS "):])


def model(runs, columns):
    """The model's parameters (module docstring) from the runs '1' and 'mpi2', and the modelled
    time per step [s] of P processes on a cluster for the case's lattice."""
    t1 = runs["1"][0]["ms_per_step"] * 1e-3
    two = [r for r in runs["mpi2"] if r["rank"] > 0]
    slowest = max(two, key=lambda r: r["ms_per_step"] - r["exchange_ms"])  # the one the others wait for
    t2 = max(r["ms_per_step"] for r in two) * 1e-3
    t_x = slowest["exchange_ms"] * 1e-3
    c = len(two) * (slowest["ms_per_step"] - slowest["exchange_ms"]) * 1e-3 / t1
    q = max(r["received"] / max(r["neighbours"], 1) for r in two)  # copies per boundary
    interval = runs["1"][0]["interval"]

    def step(p):
        w = min(p - 1, columns)
        return c * t1 / w + t_x + 2 * ALPHA + 2 * q * STATE_BYTES / BETA + 2 * ALPHA * math.log2(p) / interval

    return dict(t1=t1, t2=t2, t_x=t_x, c=c, q=q, max_workers=columns), step


def report(case, steps, rows_by_kind):
    """The table, the model, bench_mpi-CASE.md and .png."""
    lines = [f"Case `{case}`, {steps} steps after the split, one run each.", "",
             "| run | process | particles integrated | copies | bonds held | ms per step | exchange ms per step | "
             "states received per step | resident MB | peak MB |", "|---|---|---|---|---|---|---|---|---|---|"]
    names = {"1": "1 process, 1 thread", "2": "1 process, 2 threads"}
    for kind, rows in rows_by_kind.items():
        for r in rows:
            name = names.get(kind, f"master + {r['processes'] - 1} workers")
            who = "alone" if r["processes"] == 1 else ("master" if r["rank"] == 0 else f"worker {r['rank']}")
            lines.append(f"| {name} | {who} | {r['own']:,} | {r['copies']:,} | {r['bonds']:,} | {r['ms_per_step']:.2f} | "
                         f"{r['exchange_ms']:.2f} | {r['received']:,} | {r['rss_mb']:.0f} | {r['peak_mb']:.0f} |")
    any_row = next(iter(rows_by_kind.values()))[0]
    lines += ["", f"Lattice: {any_row['particles']:,} particles, {any_row['all_bonds']:,} bonds."]
    if {"1", "mpi2"} <= set(rows_by_kind):
        p = params(case)
        columns = int(p.length / (p.thickness / (2 * p.layers)))  # particle diameters along the length
        m, step = model(rows_by_kind, columns)
        lines += ["", f"Model (module docstring), from these runs: t1 = {m['t1'] * 1e3:.2f} ms; 2 workers "
                      f"{m['t2'] * 1e3:.2f} ms per step, so c = {m['c']:.2f} and t_x = {m['t_x'] * 1e3:.2f} ms; "
                      f"q = {m['q']:.0f} copies per boundary; at most {m['max_workers']} slabs.", "",
                  "| processes P | workers | modelled ms per step | speed-up over 1 process, 1 thread | exchange share |",
                  "|---|---|---|---|---|"]
        for procs in (3, 8, 64, 512):
            t = step(procs)
            lines.append(f"| {procs} | {min(procs - 1, m['max_workers'])} | {t * 1e3:.3f} | {m['t1'] / t:.1f} | "
                         f"{1 - m['c'] * m['t1'] / min(procs - 1, m['max_workers']) / t:.0%} |")
        _plot(case, rows_by_kind, m, step)
    text = "\n".join(lines)
    with open(f"bench_mpi-{case}.json", "w") as f:
        json.dump(rows_by_kind, f)
    print(text)
    with open(f"bench_mpi-{case}.md", "w") as f:
        f.write(text + "\n")


def _plot(case, rows_by_kind, m, step):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    labels = [{"1": "1 thread", "2": "2 threads"}.get(k, f"{k[3:]} worker(s)") for k in rows_by_kind]
    a.bar(labels, [max(r["ms_per_step"] for r in rows) for rows in rows_by_kind.values()], color="tab:blue")
    a.set_ylabel("ms per step (slowest process)")
    a.set_title(f"{case}: measured on 2 cores")
    procs = [2 ** k for k in range(1, 10)]
    b.loglog(procs, [m["t1"] / step(p) for p in procs], "o-", label="model, cluster network")
    b.loglog(procs, [p - 1 for p in procs], "k:", label="ideal (P - 1 workers)")
    for k, rows in rows_by_kind.items():
        if k.startswith("mpi"):
            b.loglog([len(rows)], [m["t1"] / (max(r["ms_per_step"] for r in rows) * 1e-3)], "rs")
    b.plot([], [], "rs", label="measured here (2 cores)")
    b.set_xlabel("processes P (master and workers)")
    b.set_ylabel("speed-up over 1 process, 1 thread")
    b.legend()
    fig.tight_layout()
    fig.savefig(f"bench_mpi-{case}.png", dpi=120)


if "--child" in sys.argv:
    at = sys.argv.index("--child")
    child(sys.argv[at + 1], int(sys.argv[at + 2]))
else:
    args = sys.argv[1:]
    CASE = args[0] if args else "paper"
    STEPS = int(float(args[1])) if len(args) > 1 else 2000
    RUNS = args[2].split(",") if len(args) > 2 else ["1", "2", "mpi2"]
    params(CASE)  # a wrong case fails here, before any run
    bad = [k for k in RUNS if k not in ("1", "2") and not (k.startswith("mpi") and k[3:].isdigit() and int(k[3:]) >= 1)]
    if STEPS < 1 or bad:
        raise ValueError(f"STEPS must be >= 1 and RUNS from 1, 2, mpi1, mpi2, ...: got {STEPS}, {bad}")
    print(f"bench_mpi: {CASE}, {STEPS} steps, runs {RUNS}", flush=True)
    report(CASE, STEPS, {kind: launch(CASE, STEPS, kind) for kind in RUNS})
