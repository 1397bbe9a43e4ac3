"""A run's quasi-static checks against its own DEM brought to rest in the same crack state.

    scripts/yade-env yade -n -x scripts/rest_check.py ELS           # or DCB, FRMM, ENF, MMB
    scripts/yade-env yade-batch -j 1 --log @.log scripts/rest_check.table scripts/rest_check.py

Runs the test named by TEST (the same columns as its own script, ``fast`` by default) to its
target, then holds it there (``delam.quasistatic.rest``: the load line stopped, no bond let
break, the particles damped until the load no longer changes). At rest the DEM carries the load
its crack state carries quasi-statically at that displacement, with its geometry as it is. Printed
beside it: the run's last check (its load averaged over the ring, the check's static load and
distance, ``quasistatic.distance``: linear statics about the deformed positions), the same
statics about the initial positions times the test's elastica (how the summary's limit is
stiffened, ``report.limit_stiffening``), the run's distance from its rest state, and the
failure index (Eq. 10) at rest as the statics give it (the F of the check's crack-lag term: the
largest over every interface bond, the softening bonds' included) and the crack front's as the
DEM's own bonds compute it (one step at rest with the fracture energies restored,
``control.front_index``). One markdown table row per run; OUT-rest.json holds the
numbers. ``scripts/rest_check_short.table``: the short ELS of the tests with and without
crack-face friction.
"""
import json
import sys

import numpy as np

from yade import O

from delam import control, quasistatic, runner, statics

from_argv = next((a for a in sys.argv[1:] if a in runner.tests()), "ELS")
name, cls, p, out = runner.test_from_table(from_argv)
out = out or name.lower() + "_rest"


class Held(cls):
    """The test, its initial positions kept (for the statics about them)."""

    def __init__(self, p, tip_share=None):
        super().__init__(p, tip_share)
        self.initial_positions = statics.positions()


test, _, summary = runner.run_test(p, Held, prefix=out, quiet=True, checkpoint=0)
rows = np.loadtxt(out + "-quasistatic.csv", delimiter=",", skiprows=1, ndmin=2)
last = dict(zip(runner.QuasiStaticCheck.COLUMNS, rows[-1])) if len(rows) else None
at = quasistatic.rest(test)
deformed = quasistatic.distance(test, at["load"])
initial = quasistatic.distance(test, at["load"], pos=test.initial_positions)  # times the whole elastica
g = quasistatic.geometric_stiffening(test, at["displacement"])
# the DEM's own failure index of the crack front in this state, its fracture energies restored: one step at rest (the
# bonds compute it; one that reaches 1 breaks in that step, its index counted), after everything else was read
O.run(1, True)
dem_index = control.front_index(test)
result = dict(test=name, steps=summary["steps"], rest=at, static_deformed=deformed["static"],
              static_initial=initial["static"], stiffening=g, last_check=last,
              failure_index_deformed=deformed["failure_index"], failure_index_initial=initial["failure_index"],
              failure_index_dem=dem_index)
with open(out + "-rest.json", "w") as f:
    json.dump(result, f, indent=1, default=float)
pct = lambda a, b: f"{100 * (a / b - 1):+.1f}%"
print("| test | at [mm] | rest load [N] | check's statics (deformed) vs rest | initial x elastica vs rest "
      "| elastica | run's averaged load vs rest | run's last check "
      "| largest index: statics (every interface bond) / DEM (front) |")
print("|---|---|---|---|---|---|---|---|---|")
run_vs = pct(last["load"], at["load"]) if last and abs(last["displacement"] - at["displacement"]) < 1e-3 else "n/a"
checked = f"{100 * last['distance']:+.1f}%" if last else "n/a"
print(f"| {name} | {at['displacement']:.3f} | {at['load']:.2f} | {pct(deformed['static'], at['load'])} "
      f"| {pct(initial['static'], at['load'])} | {g:.4f} | {run_vs} | {checked} "
      f"| {deformed['failure_index']:.3f} / {dem_index:.3f} |")
print(f"wrote {out}-rest.json ({at['steps']} steps to rest)")
