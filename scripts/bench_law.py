"""Cost of the parallel-bond law per bond per step, beside YADE's CohesionMoment, in one run.

    scripts/yade-env yade -n -x scripts/bench_law.py [nx ny nz steps threads]

Builds the same simple-cubic bonded block for each law (bonds between face
neighbours only, no collider, bottom face fixed, top face pulled slowly so that
every bond is loaded and none breaks), times a number of steps and prints a
markdown table of ns per bond per step. Writes bench_law.csv and bench_law.png
in the working directory.
"""
import sys
import time

import matplotlib
import numpy as np
from yade import O, utils
from yade.wrapper import (CohFrictMat, ForceResetter, Ig2_Sphere_Sphere_ScGeom,
                          Ig2_Sphere_Sphere_ScGeom6D, InteractionLoop,
                          Ip2_CohFrictMat_CohFrictMat_CohFrictPhys,
                          Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys,
                          Law2_ScGeom6D_CohFrictPhys_CohesionMoment,
                          Law2_ScGeom_ParallelBondPhys_Brittle, NewtonIntegrator, ParallelBondMat,
                          ParallelBondRole)

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

args = [int(a) for a in sys.argv[1:]]
NX, NY, NZ, STEPS = (args + [40, 20, 14, 300][len(args):])[:4]
R = 0.27e-3


def lattice_pairs():
    idx = np.arange(NX * NY * NZ).reshape(NX, NY, NZ)
    pairs = [np.stack([idx[:-1].ravel(), idx[1:].ravel()], 1),
             np.stack([idx[:, :-1].ravel(), idx[:, 1:].ravel()], 1),
             np.stack([idx[:, :, :-1].ravel(), idx[:, :, 1:].ravel()], 1)]
    return np.concatenate(pairs)


def build(material, ig2, ip2, law):
    O.reset()
    mat = O.materials.append(material)
    g = np.stack(np.meshgrid(np.arange(NX), np.arange(NY), np.arange(NZ), indexing="ij"), -1).reshape(-1, 3)
    O.bodies.append([utils.sphere(tuple(2 * R * p), R, material=mat) for p in g])
    O.engines = [ForceResetter(), InteractionLoop([ig2], [ip2], [law]), NewtonIntegrator(damping=0.2)]
    for i, j in lattice_pairs():
        utils.createInteraction(int(i), int(j))
    for b in O.bodies:
        z = round(b.state.pos[2] / (2 * R))
        if z == 0:
            b.state.blockedDOFs = "xyzXYZ"
        elif z == NZ - 1:
            b.state.blockedDOFs = "xyzXYZ"
            b.state.vel = (0, 0, 1e-3)
    O.dt = 2e-9
    return O.interactions.countReal()


def ours(moments):
    role = ParallelBondRole(kn=1.2e15, ks=0.5e15, GIc=float("inf"), GIIc=float("inf"),
                            breakable=False, moments=moments)
    ig2 = (Ig2_Sphere_Sphere_ScGeom6D if moments else Ig2_Sphere_Sphere_ScGeom)(avoidGranularRatcheting=False)
    ip2 = Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys(bondRole=role)
    n = build(ParallelBondMat(young=130e9, poisson=0.3, density=1550), ig2, ip2,
              Law2_ScGeom_ParallelBondPhys_Brittle())
    ip2.bondRole = None
    return n


def cohesion_moment():
    mat = CohFrictMat(young=130e9, poisson=0.3, density=1550, normalCohesion=1e12, shearCohesion=1e12,
                      momentRotationLaw=True, isCohesive=True)
    ip2 = Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionOnNewContacts=True)
    n = build(mat, Ig2_Sphere_Sphere_ScGeom6D(), ip2, Law2_ScGeom6D_CohFrictPhys_CohesionMoment())
    ip2.setCohesionOnNewContacts = False
    return n


def timed(n_bonds):
    O.run(20, True)  # warm-up: first-step allocations
    t0 = time.perf_counter()
    O.run(STEPS, True)
    wall = time.perf_counter() - t0
    return wall / STEPS / n_bonds * 1e9, wall / STEPS


rows = []
for name, setup in [("Law2_ScGeom6D_CohFrictPhys_CohesionMoment (moments)", cohesion_moment),
                    ("Law2_ScGeom_ParallelBondPhys_Brittle, moments", lambda: ours(True)),
                    ("Law2_ScGeom_ParallelBondPhys_Brittle, no moments", lambda: ours(False))]:
    n = setup()
    ns, per_step = timed(n)
    rows.append((name, O.bodies.__len__(), n, per_step, ns))

ref = rows[0][4]
print(f"\n{NX}x{NY}x{NZ} simple-cubic block, {STEPS} steps, OpenMP threads: {O.numThreads}\n")
print("| law | particles | bonds | s/step | ns/bond/step | vs CohesionMoment |")
print("|---|---|---|---|---|---|")
for name, nb, n, per_step, ns in rows:
    print(f"| {name} | {nb} | {n} | {per_step:.4f} | {ns:.0f} | {ns / ref:.2f} |")
np.savetxt("bench_law.csv", np.array([[r[1], r[2], r[3], r[4]] for r in rows]), delimiter=",",
           header="particles,bonds,s_per_step,ns_per_bond_step  (rows: " + "; ".join(r[0] for r in rows) + ")")
fig, ax = plt.subplots(figsize=(7, 3))
ax.barh([r[0] for r in rows], [r[4] for r in rows])
ax.set_xlabel("time per bond per step (ns)")
ax.set_title(f"Bond law cost, {rows[0][2]} bonds, {O.numThreads} thread(s)")
fig.tight_layout()
fig.savefig("bench_law.png", dpi=120)
