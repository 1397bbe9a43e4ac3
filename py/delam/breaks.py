"""The break record (ParallelBondBreakRecord) of the law functor or the bond engine as numpy arrays."""

import numpy as np

#: Columns of the record: ParallelBondBreakRecord attribute -> unit.
COLUMNS = {
    "iter": "-",
    "time": "s",
    "pos": "m",
    "normal": "-",
    "ids": "-",
    "role": "-",
    "GI": "J/m^2",
    "GII": "J/m^2",
    "energy": "J",
}


def break_record(law):
    """Return the breaks recorded by *law* as a dict of numpy arrays.

    *law* is a ``Law2_ScGeom_ParallelBondPhys_Brittle`` or a ``ParallelBondEngine``
    whose ``recordBreaks`` was set, or their ``breaks`` record itself. Keys are those of ``COLUMNS``: ``pos``, ``normal`` (n x 3) and
    ``ids`` (n x 2) are 2-D; the others 1-D. Rows are sorted by iteration and
    particle ids, so that runs with several threads compare row by row.
    """
    record = getattr(law, "breaks", law)
    rec = {}
    for key in COLUMNS:
        values = getattr(record, key)
        if key in ("pos", "normal"):
            rec[key] = np.array([tuple(v) for v in values], dtype=float).reshape(-1, 3)
        elif key == "ids":
            rec[key] = np.array([tuple(v) for v in values], dtype=int).reshape(-1, 2)
        elif key in ("iter", "role"):
            rec[key] = np.array(values, dtype=int)
        else:
            rec[key] = np.array(values, dtype=float)
    return sorted_record(rec)


def sorted_record(rec):
    """A break record (``break_record``'s dict) with its rows sorted by iteration and particle ids."""
    order = np.lexsort((rec["ids"][:, 1], rec["ids"][:, 0], rec["iter"]))
    return {key: value[order] for key, value in rec.items()}


def write_break_record(law, path):
    """Write the break record of *law* to *path* as CSV with a header naming units."""
    return write_record(break_record(law), path)


def write_record(rec, path):
    """Write a break record (``break_record``'s dict) to *path* as CSV with a header naming units."""
    header = ["iter", "time[s]", "x[m]", "y[m]", "z[m]", "nx", "ny", "nz", "id1", "id2",
              "role", "GI[J/m^2]", "GII[J/m^2]", "energy[J]"]
    table = np.column_stack([rec["iter"], rec["time"], rec["pos"], rec["normal"], rec["ids"],
                             rec["role"], rec["GI"], rec["GII"], rec["energy"]])
    np.savetxt(path, table, delimiter=",", header=",".join(header), comments="",
               fmt=["%d", "%.12g", "%.9g", "%.9g", "%.9g", "%.9g", "%.9g", "%.9g", "%d", "%d",
                    "%d", "%.12g", "%.12g", "%.12g"])
    return path


def read_break_csv(path):
    """The break record written by ``write_break_record``, as a dict of numpy arrays (``role``,
    ``GI``, ``GII``, ``energy``, ``iter``, ``time``; ``pos``, ``normal``, ``ids`` n x 3 / n x 2)."""
    t = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2).reshape(-1, 14)
    return dict(iter=t[:, 0].astype(int), time=t[:, 1], pos=t[:, 2:5], normal=t[:, 5:8], ids=t[:, 8:10].astype(int),
                role=t[:, 10].astype(int), GI=t[:, 11], GII=t[:, 12], energy=t[:, 13])


def released_ratio(rec, primary_only=False):
    """G_II / (G_I + G_II) released by the broken interface bonds of *rec* (``break_record``,
    ``read_break_csv``), or by its primary bonds only (nan if none broke)."""
    from delam.packing import ROLE_IDS
    roles = [ROLE_IDS["primary"]] + ([] if primary_only else [ROLE_IDS["softening"]])
    sel = np.isin(np.asarray(rec["role"], int), roles)
    gI, gII = np.asarray(rec["GI"])[sel].sum(), np.asarray(rec["GII"])[sel].sum()
    return float(gII / (gI + gII)) if gI + gII > 0 else float("nan")
