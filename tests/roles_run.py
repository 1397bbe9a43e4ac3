"""Helper of tests/test_stability.py: bonds whose role was made in Python, destroyed by the
InteractionLoop's OpenMP threads (the sequence that aborted with "PyThreadState_Get: the function
must be called with the GIL held" on 2 threads before ParallelBondPhys kept such releases for later).

    yade -j 2 -n -x tests/roles_run.py
"""
import os
import sys

from yade import O

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import test_engine  # noqa: E402

test_engine.test_adopt_leaves_the_bonds_a_collider_can_see()
O.reset()
test_engine.test_engine_reproduces_the_law_through_break_and_crack_face_friction()
O.reset()
print("ROLES-RUN-OK")
