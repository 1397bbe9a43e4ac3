"""Cost of a bond per step on the paper's full DCB lattice, beside YADE's CohesionMoment, in one run.

    scripts/yade-env yade -n -x scripts/bench_law.py [steps]

Builds the paper's DCB (L = 180 mm, width 10 mm, 3 representative layers per arm, seven-bond
interface: 41,958 particles) with ``delam.packing`` and times, on that identical set of
particles and bonds, with no collider and the load points opening at 0.1 m/s:

1. ``Law2_ScGeom6D_CohFrictPhys_CohesionMoment`` (YADE's cohesive law with moments, CohFrictMat),
2. ``Law2_ScGeom_ParallelBondPhys_Brittle`` in the InteractionLoop (one interaction per bond),
3. ``ParallelBondEngine`` (all bonds in one loop over contiguous arrays).

Each is run with 1 and with 2 OpenMP threads (a child yade per thread count), the best of three
runs of *steps* steps each. Prints a markdown
table of the whole step's cost per bond (ns; with 1 thread also in the process's CPU time, which
a shared machine inflates less), the ratio to CohesionMoment and the 2-thread efficiency, and the engine's time split (``yade.timing``); writes bench_law.csv and
bench_law.png in the working directory.
"""
import sys

import numpy as np
from yade import O, utils

from delam import bench

STEPS = int(sys.argv[1]) if len(sys.argv) > 1 else 200
VARIANTS = ("CohesionMoment", "law functor", "ParallelBondEngine")


def dcb_lattice():
    """The paper's DCB; returns (test, bond pairs)."""
    from delam import dcb
    test = dcb.DCB(dcb.params("paper", fast_bonds=False))
    pairs = np.array([(i.id1, i.id2) for i in O.interactions], int)
    return test, pairs


def cohesion_moment(test, pairs):
    """The same particles and bonds with YADE's cohesive law as the issue's peer script sets it up
    (../shared/peer/yade_cohfrict_dcb_lattice.py: CohFrictMat with moments, incremental form),
    bonds created in (id1, id2) order."""
    import math
    from yade.wrapper import (CohFrictMat, ForceResetter, Ig2_Sphere_Sphere_ScGeom6D, InteractionLoop,
                              Ip2_CohFrictMat_CohFrictMat_CohFrictPhys,
                              Law2_ScGeom6D_CohFrictPhys_CohesionMoment, NewtonIntegrator)
    state = [(tuple(b.state.pos), b.shape.radius, b.state.blockedDOFs, tuple(b.state.vel)) for b in O.bodies]
    dt = O.dt
    O.reset()
    mat = O.materials.append(CohFrictMat(young=130e9, poisson=0.3, density=1600, frictionAngle=math.radians(30),
                                         isCohesive=True, normalCohesion=1e12, shearCohesion=1e12, fragile=True,
                                         momentRotationLaw=True, alphaKr=2.0, alphaKtw=2.0, etaRoll=-1,
                                         etaTwist=-1))
    O.bodies.append([utils.sphere(pos, r, material=mat) for pos, r, _, _ in state])
    for b, (_, _, blocked, vel) in zip(O.bodies, state):
        b.state.blockedDOFs, b.state.vel = blocked, vel
    ip2 = Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True, setCohesionOnNewContacts=False)
    O.engines = [ForceResetter(),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D()], [ip2],
                                 [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True)]),
                 NewtonIntegrator(damping=0.0)]
    for i, j in sorted((min(a, b), max(a, b)) for a, b in pairs):
        utils.createInteraction(int(i), int(j))
    O.dt = dt


def timed():
    """(wall, CPU) seconds per step (``runner.step_times``)."""
    from delam.runner import step_times
    return step_times(STEPS)


def engine_split():
    """Share of the step [%] per engine class, from yade.timing (``bench.engine_times``)."""
    times, _ = bench.engine_times(STEPS // 2 or 1)
    total = sum(times.values()) or 1
    return {name: 100.0 * t / total for name, t in times.items()}


def worker():
    out = {"threads": O.numThreads}
    test, pairs = dcb_lattice()
    out["particles"], out["bonds"] = len(O.bodies), len(pairs)
    out["law functor"] = timed()
    test, pairs = dcb_lattice()
    test.install_engines(fast_bonds=True)
    out["ParallelBondEngine"] = timed()
    out["split"] = engine_split()
    cohesion_moment(test, pairs)
    out["CohesionMoment"] = timed()
    bench.hand_back(out)


def main():
    one, two = bench.in_children([str(STEPS)])
    n = one["bonds"]
    print(f"\nPaper DCB lattice: {one['particles']} particles, {n} bonds, {STEPS} steps, whole step per bond\n")
    print("| bonds computed by | 1 thread: ns/bond/step | 1 thread, CPU time | vs CohesionMoment | 2 threads: "
          "ns/bond/step | vs CohesionMoment | 2-thread efficiency |")
    print("|---|---|---|---|---|---|---|")
    rows = []
    for v in VARIANTS:
        (w1, c1), (w2, _) = one[v], two[v]
        t1, cpu1, t2 = w1 / n * 1e9, c1 / n * 1e9, w2 / n * 1e9
        r1, r2 = w1 / one["CohesionMoment"][0], w2 / two["CohesionMoment"][0]
        eff = w1 / (2 * w2)
        rows.append((t1, t2, r1, r2, eff, cpu1))
        print(f"| {v} | {t1:.0f} | {cpu1:.0f} | {r1:.2f} | {t2:.0f} | {r2:.2f} | {100 * eff:.0f}% |")
    print("\nParallelBondEngine scene, share of the step (1 thread / 2 threads): " + ", ".join(
        f"{k} {one['split'][k]:.0f}%/{two['split'].get(k, 0):.0f}%" for k in one["split"]))
    np.savetxt("bench_law.csv", np.array(rows), delimiter=",", fmt="%.4g",
               header="ns_per_bond_1thread,ns_per_bond_2threads,ratio_1thread,ratio_2threads,efficiency_2threads,"
                      "cpu_ns_per_bond_1thread"
                      "  (rows: " + "; ".join(VARIANTS) + ")")
    bench.bar_plot("bench_law.png", VARIANTS, [r[0] for r in rows], [r[1] for r in rows],
                   "whole step per bond (ns)", f"Paper DCB lattice, {n} bonds")


if bench.is_child():
    worker()
else:
    main()
