"""A test's run under yade.mpy (MPI subdomains along the specimen's length), or the same run in
one process; ``delam.mpi`` says how it is split and what is refused.

    scripts/yade-env mpirun -np 3 yade -n -x scripts/run_mpi.py     # the master and 2 workers
    scripts/yade-env yade -n -x scripts/run_mpi.py                  # one process, the same engines

TEST (a yade-batch column, default ``DCB``): ``DCB``, ``ELS``, ``FRMM``, ``ENF`` or ``MMB``; the
other columns are that test's parameters (as for scripts/dcb.py, scripts/els.py, ..., PRESET
default ``fast``) at a fixed rate: ``control`` is set False (the loading controller and the
quasi-static checks need the whole lattice in one process). As root, OpenMPI asks for
``OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1``. Outputs (written by the master):
OUT.csv, OUT-breaks.csv, OUT.png, OUT-summary.json (OUT default ``TEST_mpi``, lower case).
"""
from delam import mpi, runner

name, cls, p, out = runner.test_from_table(defaults={"control": False})
test = mpi.build_in_turn(lambda: cls(p))
mpi.run(test, out or name.lower() + "_mpi")
