"""FRMM delamination test, against LEFM (delam.els).

    scripts/yade-env yade -n -x scripts/frmm.py
    scripts/yade-env yade-batch --log @.log scripts/frmm.table scripts/frmm.py

Paper's FRMM (section 6): ELS material and geometry with a0 = 45 mm, G_c = G_IC = G_IIC,
bond strength 48 MPa (60 MPa is the paper's variant: set kn = 60e6**2/(2*856)), seven-bond
A = 1, B = 2. Boundary conditions: the uncracked end clamped, the load line of the upper arm (a hinge)
pulled up, the lower arm free, the crack faces in frictional contact. The summary adds the
mode mixity G_I/G_II that the broken interface bonds recorded (LEFM: 4/3).

PRESET: ``fast`` (default: a two-row slice scaled to the width, the load line's speed set by the loading controller toward 5% from quasi-static
(delam.control), damping 0.3, to 17 mm), ``accurate`` (the same toward 2%) or ``paper`` (the
full width at 0.1 m/min). Any ELSParams field can be a column of a
yade-batch table. Outputs: OUT.csv, OUT-breaks.csv, OUT.png and a summary line.
"""
from delam import els

els.main("FRMM")
