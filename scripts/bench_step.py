"""Where the main job's step goes: each engine's time per step on its scene, 1 and 2 threads.

    scripts/yade-env yade -n -x scripts/bench_step.py [steps] [warm-up steps]

Builds the main job's scene (``dcb.params("fast")``: its lattice, engines and the runners that
``runner.attach`` gives a run: recorder, loading controller, quasi-static check), runs
*warm-up* steps (default 2,000: the loading controller has started, no bond has broken) and then
times *steps* steps (default 20,000) with ``O.timingEnabled``, in a child yade with 1 and one with
2 OpenMP threads. Prints a markdown table (microseconds per step by engine, the whole step's wall
time, the 2-thread speed-up) and writes bench_step.md and bench_step.png in the working directory.
To compare two builds, run it from each checkout in turn, alternating: only ratios measured in
one sitting compare (the machine is noisy).
"""
import sys

from delam import bench

STEPS = int(sys.argv[1]) if len(sys.argv) > 1 else 20000
WARM = int(sys.argv[2]) if len(sys.argv) > 2 else 2000


def worker():
    from yade import O
    from delam import dcb, runner
    runner.attach(dcb.DCB(dcb.params("fast")), "bench_step_run", quiet=True, checkpoint=0)  # its runners
    O.run(WARM, True)
    if O.iter < WARM:
        raise RuntimeError(f"warm-up steps: the main job reached its target at step {O.iter}, before {WARM}")
    split, wall = bench.engine_times(STEPS)
    out = dict(threads=O.numThreads, particles=len(O.bodies), wall=wall, split=split)
    bench.hand_back(out)


def main():
    one, two = bench.in_children([str(STEPS), str(WARM)])
    names = sorted(one["split"], key=lambda k: -one["split"][k])
    lines = [f"Main job's scene ({one['particles']} particles), {STEPS} steps after {WARM}, us per step\n",
             "| engine | 1 thread | 2 threads | speed-up |", "|---|---|---|---|"]
    for k in names:
        a, b = one["split"][k], two["split"].get(k, 0.0)
        lines.append(f"| {k} | {a:.1f} | {b:.1f} | {a / b if b else float('nan'):.2f}x |")
    lines.append(f"| whole step (wall) | {one['wall']:.1f} | {two['wall']:.1f} | {one['wall'] / two['wall']:.2f}x |")
    text = "\n".join(lines) + "\n"
    print("\n" + text)
    with open("bench_step.md", "w") as f:
        f.write(text)
    shown = [k for k in names if one["split"][k] >= 0.01 * one["wall"]]
    bench.bar_plot("bench_step.png", shown, [one["split"][k] for k in shown],
                   [two["split"].get(k, 0.0) for k in shown], "us per step",
                   f"Main job's step by engine (whole step {one['wall']:.0f} / {two['wall']:.0f} us)")


if bench.is_child():
    worker()
else:
    main()
