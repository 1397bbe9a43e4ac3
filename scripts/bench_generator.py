"""Time the packing generator on large specimens.

    scripts/yade-env yade -n -x scripts/bench_generator.py [target_particles ...]

For each target size, a seven-bond laminate of 3 layers per arm (d = 0.54 mm) is made
as long as needed at a width of 40 mm, and the wall time of ``delam.packing.generate``
(geometry in numpy, spheres and bonds in C++) is printed as a markdown table and
written to bench_generator.csv.
"""
import sys
import time

import numpy as np
from yade import O

from delam import packing

D = 0.54e-3
targets = [int(a) for a in sys.argv[1:]] or [100_000, 1_000_000]
rows = []
for n in targets:
    O.reset()
    width = 40e-3
    ny = int(np.floor((width - D) / (np.sqrt(3) / 2 * D))) + 1
    length = n / (6 * ny) * D
    t0 = time.perf_counter()
    lam = packing.generate(length=length, width=width, arm_thickness=3 * D, layers=3, a0=0.2 * length)
    wall = time.perf_counter() - t0
    rows.append((lam.n_particles, lam.n_bonds, wall))
    print(f"generated {lam.n_particles} particles, {lam.n_bonds} bonds in {wall:.1f} s", flush=True)
print("\n| particles | bonds | wall time (s) | particles/s |\n|---|---|---|---|")
for p, b, w in rows:
    print(f"| {p} | {b} | {w:.1f} | {p / w:.0f} |")
np.savetxt("bench_generator.csv", np.array(rows), delimiter=",", header="particles,bonds,wall_s", comments="")
