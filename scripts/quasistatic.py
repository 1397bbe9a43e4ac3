"""Quasi-static crack growth of a DCB, ELS or FRMM lattice by sequential linear statics.

    scripts/yade-env yade -n -x scripts/quasistatic.py DCB     # or ELS, FRMM; 'fast' preset
    scripts/yade-env yade-batch --log @.log scripts/quasistatic.table scripts/quasistatic.py

The test's lattice is built as for its DEM script (same parameters, same yade-batch columns,
plus BREAKS, the largest number of bonds broken); then the interface bonds are broken one at a
time, each at the load where Eq. 10 first reaches 1 (``DCB.static_crack_growth``), up to the
target displacement. No inertia and no crack-face contact: the limit of the DEM run as its rate
goes to zero. Outputs: OUT-static.csv (every critical state), OUT-static.png (the curve
against SBT and CBT LEFM) and a summary line (peak, first primary break and propagation RMS
against CBT).
"""
import sys
import time

from delam import dcb, els, quasistatic, runner

test_name = next((a for a in sys.argv[1:] if a in ("DCB", "ELS", "FRMM")), "DCB")
if test_name == "DCB":
    params_class, make, cls = dcb.DCBParams, dcb.params, dcb.DCB
else:
    params_class, cls = els.ELSParams, els.ELS if test_name == "ELS" else els.FRMM
    make = lambda preset="fast", **kw: els.params(test_name, preset, **kw)  # noqa: E731
p, out = runner.params_from_table(params_class, make, out=test_name.lower(), extra=dict(BREAKS=3000))
from yade.params import table  # noqa: E402
t0 = time.time()
test = cls(p)
rows = test.static_crack_growth(breaks=table.BREAKS)
wall = time.time() - t0
s = quasistatic.summary(test, rows)
quasistatic.write_csv(rows, out + "-static.csv")
quasistatic.plot(test, rows, out + "-static.png")
print(quasistatic.summary_line(test, s, wall))
print(f"wrote {out}-static.csv, {out}-static.png")
