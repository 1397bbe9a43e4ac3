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
from delam import dcb, els, enf, mmb, mpi, runner

TESTS = {"DCB": (dcb.DCB, dcb.params), "ENF": (enf.ENF, enf.params), "MMB": (mmb.MMB, mmb.params),
         "ELS": (els.ELS, lambda preset, **kw: els.params("ELS", preset, **kw)),
         "FRMM": (els.FRMM, lambda preset, **kw: els.params("FRMM", preset, **kw))}


def chosen():
    """The TEST column's name and its (test class, params function)."""
    from yade.params import table
    name = str(table.TEST).upper()
    if name not in TESTS:
        raise ValueError(f"TEST must be one of {sorted(TESTS)}, got {table.TEST!r}")
    return name, TESTS[name]


# MMBParams holds every field of the others: a column a test does not have is refused by its params
p, out = runner.params_from_table(mmb.MMBParams, lambda preset, **kw: chosen()[1][1](preset, **{"control": False, **kw}),
                                  out="", extra={"TEST": "DCB"})
name, (cls, _) = chosen()
test = mpi.build_in_turn(lambda: cls(p))
mpi.run(test, out or name.lower() + "_mpi")
