"""The break record of Law2_ScGeom_ParallelBondPhys_Brittle as numpy arrays."""

import numpy as np

#: Columns of the record: name -> (law attribute, unit).
COLUMNS = {
    "iter": ("breakIter", "-"),
    "time": ("breakTime", "s"),
    "pos": ("breakPos", "m"),
    "normal": ("breakNormal", "-"),
    "ids": ("breakIds", "-"),
    "role": ("breakRole", "-"),
    "GI": ("breakGI", "J/m^2"),
    "GII": ("breakGII", "J/m^2"),
    "energy": ("breakEnergy", "J"),
}


def break_record(law):
    """Return the breaks recorded by *law* as a dict of numpy arrays.

    *law* is a ``Law2_ScGeom_ParallelBondPhys_Brittle`` whose ``recordBreaks``
    was set. Keys are those of ``COLUMNS``: ``pos``, ``normal`` (n x 3) and
    ``ids`` (n x 2) are 2-D; the others 1-D. Rows are sorted by iteration and
    particle ids, so that runs with several threads compare row by row.
    """
    rec = {}
    for key, (attr, _unit) in COLUMNS.items():
        values = getattr(law, attr)
        if key in ("pos", "normal"):
            rec[key] = np.array([tuple(v) for v in values], dtype=float).reshape(-1, 3)
        elif key == "ids":
            rec[key] = np.array([tuple(v) for v in values], dtype=int).reshape(-1, 2)
        elif key in ("iter", "role"):
            rec[key] = np.array(values, dtype=int)
        else:
            rec[key] = np.array(values, dtype=float)
    order = np.lexsort((rec["ids"][:, 1], rec["ids"][:, 0], rec["iter"]))
    return {key: value[order] for key, value in rec.items()}


def write_break_record(law, path):
    """Write the break record of *law* to *path* as CSV with a header naming units."""
    rec = break_record(law)
    header = ["iter", "time[s]", "x[m]", "y[m]", "z[m]", "nx", "ny", "nz", "id1", "id2",
              "role", "GI[J/m^2]", "GII[J/m^2]", "energy[J]"]
    table = np.column_stack([rec["iter"], rec["time"], rec["pos"], rec["normal"], rec["ids"],
                             rec["role"], rec["GI"], rec["GII"], rec["energy"]])
    np.savetxt(path, table, delimiter=",", header=",".join(header), comments="",
               fmt=["%d", "%.12g", "%.9g", "%.9g", "%.9g", "%.9g", "%.9g", "%.9g", "%d", "%d",
                    "%d", "%.12g", "%.12g", "%.12g"])
    return path
