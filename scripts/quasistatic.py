"""Quasi-static crack growth of a DCB, ELS, FRMM, ENF or MMB lattice by sequential linear statics.

    scripts/yade-env yade -n -x scripts/quasistatic.py DCB     # or ELS, FRMM, ENF, MMB; 'fast' preset
    scripts/yade-env yade-batch -j 1 --log @.log scripts/quasistatic.table scripts/quasistatic.py

The test's lattice is built as for its DEM script (same parameters, same yade-batch columns,
plus TEST and BREAKS, the largest number of bonds broken); then the interface bonds are broken one at a
time, each at the load where Eq. 10 first reaches 1 (``delam.quasistatic.crack_growth``), up to the
target displacement. No inertia and no crack-face contact: the limit of the DEM run as its rate
goes to zero. Outputs: OUT-static.csv (every critical state), OUT-static.png (the curve
against SBT and CBT LEFM) and a summary line (peak, first primary break and propagation RMS
against CBT). With RUN (a column, or ``RUN=prefix`` on the command line), a DEM run of the same
lattice, its PREFIX.csv, is compared with the limit (``report.run_against_static``: the run's
load averaged over its ring, the limit alike and stiffened by the test's elastica) and drawn in
OUT-static.png.
"""
import sys
import time

import numpy as np

from delam import quasistatic, report, runner

from_argv = next((a for a in sys.argv[1:] if a in runner.tests()), "DCB")
name, cls, p, out = runner.test_from_table(from_argv, extra=dict(BREAKS=3000, RUN=""))
from yade.params import table  # noqa: E402

run = next((a[4:] for a in sys.argv[1:] if a.startswith("RUN=")), table.RUN)

out = out or name.lower()
t0 = time.time()
test = cls(p)
rows = quasistatic.crack_growth(test, breaks=table.BREAKS)
wall = time.time() - t0
s = report.static_summary(test, rows)
report.write_static_csv(rows, out + "-static.csv")
dynamic = np.loadtxt(run + ".csv", delimiter=",", skiprows=1, ndmin=2) if run else None
report.static_plot(test, rows, out + "-static.png", None if dynamic is None else (dynamic[:, 0], dynamic[:, 1]))
print(report.static_summary_line(test, s, wall))
if dynamic is not None:
    print(report.run_against_static_line(test, report.run_against_static(test, rows, dynamic)))
print(f"wrote {out}-static.csv, {out}-static.png")
