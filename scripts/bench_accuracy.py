"""What accuracy costs in time: the DCB over a ladder of the knobs that trade one for the other.

    scripts/yade-env yade -n -x scripts/bench_accuracy.py [jobs]
    scripts/yade-env yade -n -x scripts/bench_accuracy.py report   # the table again from bench_accuracy/

Every case is the ``fast`` DCB geometry (the paper's material, 3 layers per arm, seven-bond interface,
L = 100 mm, a0 = 30 mm, a two-row slice, with the tip-energy correction), the two presets (their
speed set by the loading controller, ``delam.control``), their former fixed rates, and a
ladder with one knob changed from its base (a fixed rate, time-step safety 0.6):
opening rate, local damping, density (mass) scaling, time-step safety factor, representative
layers, model width. A slow, damped run is the converged reference; the same with 4 layers is the
convergence in layers. Each case runs in its own
yade (*jobs* at a time, default 2, one thread each) and is compared with the reference and with CBT
LEFM: peak load, propagation-branch RMS (from 1.3 x the reference's peak displacement to the end;
the load smoothed over the same time, ``SMOOTHING``, in every case),
largest kinetic-to-strain energy ratio before the first break (``delam.report.kinetic_ratio``;
below ``report.QUASI_STATIC_RATIO`` the loading is quasi-static). Writes bench_accuracy.md, .csv and .png
(error against wall time, Pareto front marked) in the working directory; the cases' CSVs, plots and
summaries go to bench_accuracy/.
"""
import json
import math
import os
import subprocess
import sys
import time

import numpy as np

#: name -> overrides of the ``fast`` preset. ``reference`` first: the others are compared with it.
#: The ladder changes one knob at a time from LADDER (the fast geometry at 1 m/s, time-step safety 0.6).
LADDER = dict(dt_safety=0.6, rate=1.0, control=False)
CASES = {
    "reference (0.25 m/s)": dict(LADDER, rate=0.25),
    "fast preset (controlled, 5%, dt safety 1.2)": {},
    "accurate preset (controlled, 2%, dt safety 1.2)": dict(tolerance=0.02),
    "fixed 0.5 m/s, dt safety 0.9 (the former fast preset)": dict(control=False, rate=0.5, dt_safety=0.9),
    "fixed 0.3 m/s, dt safety 0.9 (the former accurate preset)": dict(control=False, rate=0.3, dt_safety=0.9),
    "ladder base (1 m/s)": dict(LADDER),
    "rate 0.5 m/s": dict(LADDER, rate=0.5),
    "rate 2 m/s": dict(LADDER, rate=2.0),
    "rate 3 m/s": dict(LADDER, rate=3.0),
    "damping 0": dict(LADDER, damping=0.0),
    "damping 0.4": dict(LADDER, damping=0.4),
    "density x4": dict(LADDER, density_scaling=4.0),
    "density x4, 0.5 m/s": dict(LADDER, density_scaling=4.0, rate=0.5),
    "dt safety 0.3": dict(LADDER, dt_safety=0.3),
    "2 layers": dict(LADDER, layers=2),
    "4 layers": dict(LADDER, layers=4),
    "4 layers, 0.25 m/s": dict(LADDER, layers=4, rate=0.25),
    "4-row slice": dict(LADDER, model_width=4 * 0.54e-3),
}
REFERENCE = next(iter(CASES))
OUT = "bench_accuracy"


def worker(name, overrides):
    """Run one case; print its summary as JSON and write its table to OUT/<index>.csv."""
    from delam import dcb, runner
    os.makedirs(OUT, exist_ok=True)
    p = dcb.params("fast", **overrides)
    prefix = os.path.join(OUT, f"case{list(CASES).index(name)}")
    test, table, s = runner.run_test(p, dcb.DCB, prefix=prefix, quiet=True)
    s = {k: (v if not isinstance(v, float) or math.isfinite(v) else None) for k, v in s.items()}
    with open(prefix + ".json", "w") as f:
        json.dump(dict(s, case=name), f)
    print("CASE " + json.dumps(dict(s, case=name)), flush=True)


#: Running-median window [s] for every case's load, in the specimen's own time: the same for knobs
#: that change only the time between samples (time step, rate), sqrt(s) times longer with the mass
#: scaled by s (its vibrations are that much slower). The summary line's window is a number of
#: samples, a time that changes with the time step, which would make the time step look like a knob.
SMOOTHING = 100e-6


def smoothed_curve(name, path):
    """(displacement [mm], load [N] as a running median over SMOOTHING) of a case's CSV."""
    from delam import dcb, report
    from delam.runner import COLUMNS
    t = np.loadtxt(path, delimiter=",", skiprows=1)
    time_column = [column for column, _ in COLUMNS].index("time")
    span = SMOOTHING * math.sqrt(dcb.params("fast", **CASES[name]).density_scaling)
    window = max(1, round(span / np.median(np.diff(t[:, time_column])))) | 1
    return t[:, 0], report.smoothed(t[:, 1], window)


def against_cbt(name, csv):
    """(peak error, propagation RMS) of a case's smoothed curve against its CBT LEFM."""
    from delam import dcb, report
    p = dcb.params("fast", **CASES[name])
    s = report.against_theory(dcb.dcb_theory(p, corrected=True), p.length, *smoothed_curve(name, csv))
    return s["peak_load_error"], s["propagation_rms"]


def against_reference(name, case_csv, ref_csv):
    """(peak error, propagation RMS) of a case against the reference run."""
    d, p = smoothed_curve(name, case_csv)
    dr, pr = smoothed_curve(REFERENCE, ref_csv)
    k = int(np.argmax(pr))
    peak = p.max() / pr[k] - 1
    sel = (d >= 1.3 * dr[k]) & (d <= min(d[-1], dr[-1]))
    rms = math.sqrt(np.mean((p[sel] / np.interp(d[sel], dr, pr) - 1) ** 2)) if np.any(sel) else math.nan
    return peak, rms


def pareto(points):
    """Indices of the points (time, error) that no other point beats in both."""
    return [i for i, (t, e) in enumerate(points)
            if not any(t2 <= t and e2 <= e and (t2, e2) != (t, e) for t2, e2 in points)]


def expected_cost(overrides):
    """Relative cost of a case (steps x particles: particles grow with the layers, steps with
    the layers as the time step shrinks), to start the longest first."""
    from delam import dcb
    p = dcb.params("fast", **overrides)
    return p.layers ** 3 / p.rate / p.dt_safety / p.density_scaling ** 0.5 * dcb.model_width(p)


def main(jobs):
    os.makedirs(OUT, exist_ok=True)
    names = list(CASES)
    running, queue = [], sorted(names, key=lambda n: -expected_cost(CASES[n]))  # longest first
    t0 = time.time()
    while queue or running:
        while queue and len(running) < jobs:
            name = queue.pop(0)
            env = {**os.environ, "DELAM_ACCURACY_CASE": name}
            running.append((name, subprocess.Popen(["yade", "-j", "1", "-n", "-x", sys.argv[0]], env=env,
                                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)))
        time.sleep(1)
        for name, proc in list(running):
            if proc.poll() is None:
                continue
            running.remove((name, proc))
            out, err = proc.communicate()
            line = [ln for ln in out.splitlines() if ln.startswith("CASE ")]
            if proc.returncode or not line:
                sys.exit(f"case {name!r} failed:\n{out[-2000:]}\n{err[-2000:]}")
            print(f"  done: {name} ({json.loads(line[0][5:])['wall']:.0f} s; {time.time() - t0:.0f} s in all)",
                  flush=True)
    report()


def report():
    """The table, CSV and plot from the cases' files in OUT/."""
    ref_csv = os.path.join(OUT, "case0.csv")
    rows = []
    for k, name in enumerate(CASES):
        with open(os.path.join(OUT, f"case{k}.json")) as f:
            s = json.load(f)
        csv = os.path.join(OUT, f"case{k}.csv")
        peak_ref, rms_ref = against_reference(name, csv, ref_csv)
        peak_cbt, rms_cbt = against_cbt(name, csv)
        rows.append(dict(case=name, wall=s["wall"], steps=s["steps"], particles=s["particles"], bonds=s["bonds"],
                         peak_vs_ref=peak_ref, rms_vs_ref=rms_ref, peak_vs_cbt=peak_cbt,
                         rms_vs_cbt=rms_cbt, kinetic_ratio=s["kinetic_ratio"]))
    write(rows)


def write(rows):
    def pct(v, sign="+"):
        return "n/a" if v is None or not math.isfinite(v) else f"{100 * v:{sign}.1f}%"

    lines = ["| case | wall (s) | steps | particles | bonds | peak vs ref | prop. RMS vs ref | peak vs CBT "
             "| prop. RMS vs CBT | max KE/strain |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['case']} | {r['wall']:.0f} | {r['steps']} | {r['particles']} | {r['bonds']} | "
                     f"{pct(r['peak_vs_ref'])} | {pct(r['rms_vs_ref'], '')} | {pct(r['peak_vs_cbt'])} | "
                     f"{pct(r['rms_vs_cbt'], '')} | {pct(r['kinetic_ratio'], '')} |")
    text = "\n".join(lines)
    print("\n" + text)
    with open(OUT + ".md", "w") as f:
        f.write(text + "\n")
    keys = list(rows[0])
    with open(OUT + ".csv", "w") as f:
        f.write(",".join(keys) + "\n")
        for r in rows:
            f.write(",".join(str(r[k]) for k in keys) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 5))
    pts = [(r["wall"], max(abs(r["peak_vs_ref"]), r["rms_vs_ref"])) for r in rows[1:]]
    front = pareto(pts)
    for i, ((t, e), r) in enumerate(zip(pts, rows[1:])):
        ax.plot(t, 100 * e, "o", color="C3" if i in front else "C0")
        ax.annotate(r["case"], (t, 100 * e), fontsize=7, xytext=(3, 3), textcoords="offset points")
    ft = sorted(pts[i] for i in front)
    ax.plot([t for t, _ in ft], [100 * e for _, e in ft], "C3--", label="Pareto front")
    ax.set_xscale("log")
    ax.set_xlabel("wall time (s), one core")
    ax.set_ylabel("error against the reference run (%): max(|peak|, propagation RMS)")
    ax.set_title(f"DCB accuracy against time (reference: {rows[0]['case']}, {rows[0]['wall']:.0f} s)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(OUT + ".png", dpi=120)


if os.environ.get("DELAM_ACCURACY_CASE"):
    worker(os.environ["DELAM_ACCURACY_CASE"], CASES[os.environ["DELAM_ACCURACY_CASE"]])
elif sys.argv[1:] == ["report"]:
    report()
else:
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 2)
