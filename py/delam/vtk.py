"""VTK (ParaView) output of the bonds held by a ParallelBondEngine."""
import numpy as np
from yade import O


def write_bonds(engine, path):
    """Write the engine's bonds as lines between particle centres to *path* (legacy VTK
    polydata), with cell data ``role`` (ParallelBondRole.id), ``bonded`` (1 intact, 0 crack-face
    contact) and ``normalForce`` [N, tension positive]. Returns *path*."""
    state = np.asarray(engine.bonded, int)
    keep = state >= 0
    ids = np.column_stack([engine.id1, engine.id2])[keep]
    used, local = np.unique(ids, return_inverse=True)
    local = local.reshape(-1, 2)
    pos = np.array([tuple(O.bodies[int(i)].state.pos) for i in used], float).reshape(-1, 3)
    role_ids = np.array([r.id for r in engine.roles], int)
    roles = role_ids[np.asarray(engine.role, int)[keep]] if len(role_ids) else np.zeros(0, int)
    force = np.asarray(engine.normalForce, float)[keep]
    with open(path, "w") as f:
        f.write("# vtk DataFile Version 3.0\nparallel bonds\nASCII\nDATASET POLYDATA\n")
        f.write(f"POINTS {len(pos)} double\n")
        np.savetxt(f, pos, fmt="%.9g")
        f.write(f"LINES {len(local)} {3 * len(local)}\n")
        np.savetxt(f, np.column_stack([np.full(len(local), 2), local]), fmt="%d")
        f.write(f"CELL_DATA {len(local)}\n")
        for name, values, fmt in (("role", roles, "%d"), ("bonded", state[keep], "%d"),
                                  ("normalForce", force, "%.9g")):
            f.write(f"SCALARS {name} {'int' if fmt == '%d' else 'double'} 1\nLOOKUP_TABLE default\n")
            np.savetxt(f, values, fmt=fmt)
    return path
