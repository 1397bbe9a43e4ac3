"""DCB (mode I) delamination test, against LEFM.

    scripts/yade-env yade -n -x scripts/dcb.py                              # 'fast' preset (main job)
    scripts/yade-env yade-batch --log @.log scripts/dcb.table scripts/dcb.py  # parametric study

Specimen and material are the paper's (section 4): L = 180 mm, width 10 mm, 2h = 3.24 mm,
a0 = 50 mm, E1 = 130 GPa, E2 = 6.5 GPa, G12 = 2.7 GPa, G_IC = 643 J/m^2, seven-bond interface
A = 4, B = 8, interface stiffness 1200 GPa/m, three representative layers per arm.
Boundary conditions (delam.dcb): the load line of each arm (its middle layer's particles at
x = d/4, the hinge's pin) is pulled apart along z, free to slide in x and to turn about y; the
end section is held in y and against twist (the standard's hinges); the far end is free.

PRESET selects a named set (delam.dcb.PRESETS): ``fast`` (default) keeps the paper's material,
layers and interface on a shorter specimen (L = 100 mm, a0 = 30 mm) sliced to two particle rows
(forces scaled to the 10 mm width), its load line's speed set by the loading controller toward 5%
from quasi-static (delam.control), with local damping 0.2 and the tip-energy correction
(doc/tutorial.md); ``accurate`` is the same toward 2%; ``paper`` is the paper's full specimen at 0.1 m/s (the run's
step count is printed at its start). Any DCBParams field can
be a column of a yade-batch table (Python literals, SI units). Outputs, in the working
directory: OUT.csv (the curve), OUT-breaks.csv (every bond break), OUT.png (load-opening
with SBT and CBT LEFM, crack length), and a summary line.
"""
from delam import dcb, report, runner

p, out = runner.params_from_table(dcb.DCBParams, dcb.params, out="dcb")
test, curve, summary = runner.run_test(p, dcb.DCB, prefix=out, resume=runner.resume_requested())
print(report.summary_line(summary))
print(f"wrote {out}.csv, {out}-breaks.csv, {out}.png")
