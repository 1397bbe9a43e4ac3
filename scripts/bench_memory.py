"""Memory of a large laminate: peak resident memory through generation, adoption by the bond
engine and STEPS steps, and the bytes each bond and particle takes.

    scripts/yade-env yade -n -x scripts/bench_memory.py [particles] [steps]

A seven-bond laminate of 3 layers per arm (the paper's d = 0.54 mm, 40 mm wide, as long as
needed for *particles*, default 1,000,000), every bond moved into a ``ParallelBondEngine``, the
upper arm's end pulled at 1 m/s for *steps* steps (default 1000). Prints a table (resident
memory after each stage, from /proc/self/status: VmRSS now, VmHWM the peak so far) and writes
bench_memory.md in the working directory. The engine's bytes per bond are counted from its
arrays; a particle's are what is resident beyond them and the interpreter, per particle, once
the interactions the engine took over are freed and handed back (malloc_trim).
"""
import sys
import time

from yade import O

from delam import engines, packing, runner
from delam.packing import Interface

PARTICLES = int(float(sys.argv[1])) if len(sys.argv) > 1 else 1_000_000
STEPS = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
D, WIDTH = 0.54e-3, 40e-3

#: Bytes per bond held by ParallelBondEngine: id1, id2, role, bonded (int); radius1, radius2,
#: initialPenetration (double); normal, shearForce, contact (3 doubles); rotation0 (quaternion);
#: local1, local2 (the chunk-buffer indices, int).
ENGINE_BYTES_PER_BOND = 4 * 4 + 3 * 8 + 3 * 24 + 32 + 2 * 4


class Stages(list):
    """The table's rows, each printed as it is measured (the run takes minutes at full size)."""

    def append(self, row):
        super().append(row)
        print(f"  {row[0]}: resident {row[1]:.0f} MB, peak {row[2]:.0f} MB, {row[3]:.1f} s", flush=True)


rows = Stages([("start (YADE and the plugin loaded)", *runner.resident_memory(), 0.0)])
t0 = time.time()
nx, ny = packing.grid_size(1.0, WIDTH, D)
length = PARTICLES / (6 * ny) * D  # 2 arms x 3 layers x ny rows x nx particles
lam = packing.generate(length=length, width=WIDTH, arm_thickness=3 * D, layers=3, a0=0.2 * length,
                       interface=Interface(model="seven-bond"), groups={"load": (0, D / 2, "upper")})
rows.append((f"generated: {lam.n_particles} particles, {lam.n_bonds} bonds as interactions", *runner.resident_memory(), time.time() - t0))
t0 = time.time()
engine = engines.install(lam.loop, damping=0.1, bond_engine=True, roles=list(lam.roles.values()))
runner.trim_memory()  # the freed interactions given back, so that the resident memory is what lives
rows.append((f"bonds adopted by ParallelBondEngine ({len(engine)})", *runner.resident_memory(), time.time() - t0))
for i in lam.groups["load"]:
    O.bodies[int(i)].state.blockedDOFs = "xyzXYZ"
    O.bodies[int(i)].state.vel = (0, 0, 1.0)
O.dt = packing.stable_dt(lam)
t0 = time.time()
O.run(STEPS, True)
wall = time.time() - t0
rows.append((f"after {STEPS} steps ({wall / STEPS * 1e3:.0f} ms per step, {O.numThreads} threads)", *runner.resident_memory(), wall))

now, peak = rows[-1][1], rows[-1][2]
per_particle = (now - rows[0][1]) * 2 ** 20 / lam.n_particles - ENGINE_BYTES_PER_BOND * lam.n_bonds / lam.n_particles
lines = ["| stage | resident (MB) | peak so far (MB) | wall (s) |", "|---|---|---|---|"]
lines += [f"| {name} | {rss:.0f} | {hwm:.0f} | {t:.1f} |" for name, rss, hwm, t in rows]
lines += ["", f"Bonds in the engine: {ENGINE_BYTES_PER_BOND} bytes each (its arrays). Particles: {per_particle:.0f} bytes "
              f"each, the rest of the resident memory after the run over {lam.n_particles} particles "
              f"(YADE's Body, State, Sphere and bound, the force container, the engine's gathered state). "
              f"Peak {peak:.0f} MB: while the bonds are interactions, before the engine adopts them, "
              f"{(rows[1][2] - rows[0][1]) * 2 ** 20 / lam.n_bonds:.0f} bytes per bond and particle share."]
print("\n".join(lines))
with open("bench_memory.md", "w") as f:
    f.write("\n".join(lines) + "\n")
