"""Quasi-static crack growth of a DCB, ELS or FRMM lattice by sequential linear statics.

    scripts/yade-env yade -n -x scripts/quasistatic.py DCB     # or ELS, FRMM; 'fast' preset
    scripts/yade-env yade-batch -j 1 --log @.log scripts/quasistatic.table scripts/quasistatic.py

The test's lattice is built as for its DEM script (same parameters, same yade-batch columns,
plus TEST and BREAKS, the largest number of bonds broken); then the interface bonds are broken one at a
time, each at the load where Eq. 10 first reaches 1 (``DCB.static_crack_growth``), up to the
target displacement. No inertia and no crack-face contact: the limit of the DEM run as its rate
goes to zero. Outputs: OUT-static.csv (every critical state), OUT-static.png (the curve
against SBT and CBT LEFM) and a summary line (peak, first primary break and propagation RMS
against CBT).
"""
import sys
import time
import warnings

from delam import dcb, els, quasistatic, runner

TESTS = {"DCB": (dcb.DCBParams, dcb.params, dcb.DCB), "ELS": (els.ELSParams, None, els.ELS),
         "FRMM": (els.ELSParams, None, els.FRMM)}
from_argv = next((a for a in sys.argv[1:] if a in TESTS), "DCB")
# TEST (a table column, else the command line) selects the parameters, so it is read first
runner.params_from_table(dcb.DCBParams, lambda preset, **kw: None, extra=dict(TEST=from_argv, BREAKS=3000))
from yade.params import table  # noqa: E402

if table.TEST not in TESTS:
    raise ValueError(f"TEST must be one of {sorted(TESTS)}, got {table.TEST!r}")
params_class, make, cls = TESTS[table.TEST]
make = make or (lambda preset="fast", **kw: els.params(table.TEST, preset, **kw))
with warnings.catch_warnings():  # the second read of the same table line
    warnings.simplefilter("ignore", UserWarning)
    p, out = runner.params_from_table(params_class, make, out=table.TEST.lower(),
                                      extra=dict(TEST=from_argv, BREAKS=3000))
t0 = time.time()
test = cls(p)
rows = test.static_crack_growth(breaks=table.BREAKS)
wall = time.time() - t0
s = quasistatic.summary(test, rows)
quasistatic.write_csv(rows, out + "-static.csv")
quasistatic.plot(test, rows, out + "-static.png")
print(quasistatic.summary_line(test, s, wall))
print(f"wrote {out}-static.csv, {out}-static.png")
