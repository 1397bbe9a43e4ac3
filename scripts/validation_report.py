"""The validation table: DEM runs of a yade-batch table against CBT and against their lattice's
quasi-static limit, each specimen at ``fast`` and ``accurate``.

    cd RUNS   # where the runs were made, then:
    scripts/yade-env yade-batch -j 2 --log @.log -l 11-18 scripts/validation.table scripts/dcb.py
    scripts/yade-env yade-batch -j 2 --log qs_@.log -l 11-13,17 scripts/validation.table scripts/quasistatic.py
    scripts/yade-env yade -n -x scripts/validation_report.py [scripts/validation.table]

A specimen is a table line at ``fast`` (its OUT gives the quasi-static limit's OUT-static.csv,
which ``accurate`` shares: the same lattice) and, if any, the line with the same columns at
``accurate``. Each run's OUT.csv gives its curve; OUT-summary.json (or, for runs made before
it, the summary line in the yade-batch log DESCRIPTION.log) its steps and wall time. Prints a
Markdown table: peak and propagation RMS against CBT and against the quasi-static limit
(the load averaged over the run's ring, ``report.averaged``, and the limit's peak alike), the
displacement of the first primary break against the limit's, displacement at peak, steps, wall time; writes validation.csv and validation.png (every curve
normalised by its CBT initiation load and displacement, beside CBT's) in the working directory.
"""
import ast
import json
import math
import os
import re
import sys

import numpy as np
from yade import utils

from delam import dcb, quasistatic, report

HERE = os.path.dirname(os.path.abspath(sys.argv[0]))
TABLE = next((a for a in sys.argv[1:] if a.endswith(".table")), os.path.join(HERE, "validation.table"))
PRESETS = ("fast", "accurate")


def lines(path):
    """{line number: (description, preset, overrides, OUT)} of a yade-batch table of scripts/dcb.py."""
    out = {}
    for n, cols in utils.TableParamReader(path).paramDict().items():
        cols = dict(cols)
        desc, preset, prefix = cols.pop("description"), ast.literal_eval(cols.pop("PRESET")), ast.literal_eval(cols.pop("OUT"))
        if preset not in PRESETS:
            raise ValueError(f"{path}:{n}: PRESET must be one of {PRESETS} for the validation table, got {preset!r}")
        out[n] = (desc, preset, {k: eval(v, {"__builtins__": {}}) for k, v in cols.items()}, prefix)
    return out


def cost(prefix, desc):
    """(steps, wall [s]) of a run: its OUT-summary.json, else its summary line in DESCRIPTION.log."""
    if os.path.exists(prefix + "-summary.json"):
        with open(prefix + "-summary.json") as f:
            s = json.load(f)
        return int(s["steps"]), float(s["wall"])
    with open(desc + ".log") as f:
        m = re.search(r"summary: .* wall (\d+) s, (\d+) steps", f.read())
    if not m:
        raise ValueError(f"{desc}.log has no summary line: the run {prefix} did not finish")
    return int(m.group(2)), float(m.group(1))


def evaluate(p, cbt, prefix, desc, rows):
    """The run's figures against *cbt* (its ``dcb.dcb_theory``) and against the quasi-static *rows*
    (``report.run_against_static``; a DCB's limit needs no geometric stiffening)."""
    table = np.loadtxt(prefix + ".csv", delimiter=",", skiprows=1, ndmin=2)
    static = report.run_against_static(None, rows, table)
    disp, load = table[:, 0], report.averaged(table[:, 1], static["ring_period"])
    steps, wall = cost(prefix, desc)
    return dict(report.against_theory(cbt, p.length, disp, load, static["ring_period"]), **static, steps=steps, wall=wall,
                curve=(disp, load))


def main():
    table = lines(TABLE)
    fast = {n: v for n, v in table.items() if v[1] == "fast"}
    records = []
    for n, (desc, _, overrides, prefix) in sorted(fast.items()):
        if not os.path.exists(prefix + "-static.csv"):
            print(f"{desc}: no {prefix}-static.csv (scripts/quasistatic.py on line {n}), left out")
            continue
        rows = np.loadtxt(prefix + "-static.csv", delimiter=",", skiprows=1, ndmin=2)
        p = dcb.params("fast", **overrides)
        cbt = dcb.dcb_theory(p, corrected=True)  # the same for both presets: the specimen's
        static = report.against_theory(cbt, p.length, *quasistatic.displacement_control(rows))
        records.append(dict(static, specimen=desc, preset="quasi-static", steps=math.nan, wall=math.nan,
                            static_peak_error=0.0, static_propagation_rms=0.0, crack_start_error=0.0,
                            ring_period=math.nan, cbt=cbt))
        for desc2, preset, overrides2, prefix2 in (v for _, v in sorted(table.items())):
            if overrides2 != overrides or not os.path.exists(prefix2 + ".csv"):
                continue
            records.append(dict(evaluate(dcb.params(preset, **overrides), cbt, prefix2, desc2, rows),
                                specimen=desc, preset=preset, cbt=cbt))
    print_table(records)
    write_csv(records, "validation.csv")
    plot(records, "validation.png")
    print("wrote validation.csv, validation.png")


def pct(x):
    """A signed fraction in percent, or n/a."""
    return "n/a" if not math.isfinite(x) else f"{100 * x:+.1f}%"


def rms(x):
    """An RMS fraction in percent, or n/a."""
    return "n/a" if not math.isfinite(x) else f"{100 * x:.1f}%"


def print_table(records):
    """The Markdown table of the records (one row per quasi-static limit and run)."""
    print("| specimen | run | peak vs CBT | propagation RMS vs CBT | peak vs quasi-static | propagation RMS vs "
          "quasi-static | crack start vs quasi-static | displacement at peak | steps | wall |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in records:
        qs = r["preset"] == "quasi-static"
        print(f"| {r['specimen']} | {r['preset']} | {pct(r['peak_load_error'])} | {rms(r['propagation_rms'])} | "
              + ("" if qs else f"{pct(r['static_peak_error'])}") + " | "
              + ("" if qs else f"{rms(r['static_propagation_rms'])}") + " | "
              + ("" if qs else f"{pct(r['crack_start_error'])}") + " | "
              f"{r['peak_displacement']:.2f} mm ({pct(r['peak_displacement_error'])}) | "
              + ("" if qs else f"{r['steps']:,}") + " | " + ("" if qs else f"{r['wall'] / 60:.1f} min") + " |")


def write_csv(records, path):
    """The records' figures as CSV at *path* (fractions, N, mm, s); returns *path*."""
    keys = ("specimen", "preset", "peak_load", "peak_load_error", "propagation_rms", "static_peak_error",
            "static_propagation_rms", "crack_start_error", "ring_period", "peak_displacement",
            "peak_displacement_error", "steps", "wall")
    with open(path, "w") as f:
        f.write(",".join(keys) + "\n")
        for r in records:
            f.write(",".join(str(r[k]) for k in keys) + "\n")
    return path


def plot(records, path):
    """Every run's curve as P / P_c against delta / delta_c (CBT's initiation), beside CBT's branch."""
    plt = report._pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    specimens = list(dict.fromkeys(r["specimen"] for r in records))
    styles = {"fast": "-", "accurate": "--"}
    for r in records:
        if r["preset"] == "quasi-static":
            continue
        p_c, d_c = r["cbt"].peak
        disp, load = r["curve"]
        ax.plot(disp / (d_c * 1e3), load / p_c, styles[r["preset"]], lw=1,
                color=f"C{specimens.index(r['specimen'])}", label=f"{r['specimen']} {r['preset']}")
    x = np.linspace(0, 3, 301)
    ax.plot(x, np.where(x < 1, x, 1 / np.sqrt(np.maximum(x, 1))), "k:", lw=1,
            label="CBT (normalised: P / P_c = sqrt(delta_c / delta) past the peak)")
    ax.set_xlim(0, 3)
    ax.set_ylim(0, 1.3)
    ax.set_xlabel("opening / CBT initiation opening [-]")
    ax.set_ylabel("load / CBT initiation load [-]")
    ax.set_title("Published DCB specimens: DEM runs against CBT")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


main()
