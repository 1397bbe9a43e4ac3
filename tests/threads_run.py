"""Helper of tests/test_stability.py: a small DCB that cracks, saved to the .npz given as argument,
with a dot product long enough that a threaded BLAS would split it (the statics' sums).

    yade -j THREADS -n -x tests/threads_run.py OUT.npz
"""
import sys

import numpy as np
from yade import O

import delam
from delam import dcb

D = 1.08e-3 / 2
test = dcb.DCB(dcb.params("paper", layers=2, model_width=2 * D, length=0.03, a0=0.01, rate=1.0, damping=0.2))
O.run(30000, True)
rec = delam.break_record(test.lam.law)
x, y = (np.random.default_rng(seed).standard_normal(1_000_000) for seed in (1, 2))
np.savez(sys.argv[1], pos=np.array([tuple(b.state.pos) for b in O.bodies]), iter=rec["iter"], ids=rec["ids"],
         dot=np.array([x @ y]))
