"""A DCB run under yade.mpy (MPI subdomains along the specimen's length), or the same run in one
process; ``delam.mpi`` says how it is split and what is refused.

    scripts/yade-env mpirun -np 3 yade -n -x scripts/dcb_mpi.py     # the master and 2 workers
    scripts/yade-env yade -n -x scripts/dcb_mpi.py                  # one process, the same engines

The parameters are the DCB's (``delam.dcb``, yade-batch columns as for scripts/dcb.py, PRESET
default ``fast``) at a fixed rate: ``control`` is set False (the loading controller and the
quasi-static checks need the whole lattice in one process). As root, OpenMPI asks for
``OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1``. Outputs (written by the master):
OUT.csv, OUT-breaks.csv, OUT.png, OUT-summary.json (OUT default ``dcb_mpi``).
"""
from delam import dcb, mpi, runner

p, out = runner.params_from_table(dcb.DCBParams, lambda preset, **kw: dcb.params(preset, **{"control": False, **kw}),
                                  out="dcb_mpi")
test = mpi.build_in_turn(lambda: dcb.DCB(p))
mpi.run(test, out)
