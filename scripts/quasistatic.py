"""Quasi-static crack growth of a DCB, ELS, FRMM, ENF or MMB lattice by sequential linear statics.

    scripts/yade-env yade -n -x scripts/quasistatic.py DCB     # or ELS, FRMM, ENF, MMB; 'fast' preset
    scripts/yade-env yade-batch -j 1 --log @.log scripts/quasistatic.table scripts/quasistatic.py

The test's lattice is built as for its DEM script (same parameters, same yade-batch columns,
plus TEST and BREAKS, the largest number of bonds broken); then the interface bonds are broken one at a
time, each at the load where Eq. 10 first reaches 1 (``delam.quasistatic.crack_growth``), up to the
target displacement. No inertia and no crack-face contact: the limit of the DEM run as its rate
goes to zero. Outputs: OUT-static.csv (every critical state), OUT-static.png (the curve
against SBT and CBT LEFM) and a summary line (peak, first primary break and propagation RMS
against CBT).
"""
import sys
import time

from delam import quasistatic, report, runner

from_argv = next((a for a in sys.argv[1:] if a in runner.tests()), "DCB")
name, cls, p, out = runner.test_from_table(from_argv, extra=dict(BREAKS=3000))
from yade.params import table  # noqa: E402

out = out or name.lower()
t0 = time.time()
test = cls(p)
rows = quasistatic.crack_growth(test, breaks=table.BREAKS)
wall = time.time() - t0
s = report.static_summary(test, rows)
report.write_static_csv(rows, out + "-static.csv")
report.static_plot(test, rows, out + "-static.png")
print(report.static_summary_line(test, s, wall))
print(f"wrote {out}-static.csv, {out}-static.png")
