"""DCB (mode I) delamination test, against LEFM.

    scripts/yade-env yade -n -x scripts/dcb.py                    # the 'fast' preset (main job)
    scripts/yade-env yade-batch scripts/dcb.table scripts/dcb.py  # parametric study

Specimen and material are the paper's (section 4): L = 180 mm, width 10 mm, 2h = 3.24 mm,
a0 = 50 mm, E1 = 130 GPa, E2 = 6.5 GPa, G12 = 2.7 GPa, G_IC = 643 J/m^2, seven-bond interface
A = 4, B = 8, interface stiffness 1200 GPa/m, three representative layers per arm.
Boundary conditions (delam.dcb): the first column of particles of each arm is pulled apart
along z, free to slide and rotate (the standard's hinges); the far end is free.

PRESET selects a named set (delam.dcb.PRESETS): ``fast`` (default) simulates a slice two
particle rows wide whose forces are scaled to the 10 mm width, opened at 1.5 m/s with local
damping 0.2; ``paper`` is the full 10 mm width at the paper's 0.1 m/s (about 5.5 million
steps: days on this machine). Any DCBParams field can be set from a yade-batch table or
below. Outputs, in the working directory: dcb.csv (the curve), dcb-breaks.csv (every bond
break), dcb.png (load-opening with SBT and CBT LEFM, crack length), and a summary line.
"""
from dataclasses import fields

from yade import utils

from delam import dcb

defaults = {f.name: getattr(dcb.params("paper"), f.name) for f in fields(dcb.DCBParams)}
table = dict(PRESET="fast", OUT="dcb")
table.update({k: (v if v is not None else -1) for k, v in defaults.items()})
utils.readParamsFromTable(noTableOk=True, **table)
from yade.params import table as given  # noqa: E402

chosen = {k: getattr(given, k) for k in defaults if getattr(given, k) != table[k]}
chosen = {k: (None if v == -1 and defaults[k] is None else v) for k, v in chosen.items()}
p = dcb.params(given.PRESET, **chosen)
test, curve, summary = dcb.run_dcb(p, prefix=given.OUT)
print(dcb.summary_line(summary))
print(f"wrote {given.OUT}.csv, {given.OUT}-breaks.csv, {given.OUT}.png")
