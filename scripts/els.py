"""ELS delamination test, against LEFM (delam.els).

    scripts/yade-env yade -n -x scripts/els.py
    scripts/yade-env yade-batch --log @.log scripts/els.table scripts/els.py

Paper's ELS (section 5): free length 105 mm from the clamp to the load line (a 20 mm
clamp beyond), width 24 mm, 2h = 3.05 mm, a0 = 60 mm, E1 = 130 GPa, E2 = 8 GPa, G = 6 GPa,
G_IIC = 856 J/m^2, interfacial strength 48 MPa (interface stiffness tau^2/(2 G_IIC)), seven-bond
A = 1, B = 8. Boundary conditions: the uncracked end clamped, the load line of both arms (a hinge)
pushed down together, the crack faces in frictional contact.

PRESET: ``fast`` (default: a two-row slice scaled to the width, the load line's speed set by the loading controller toward 5% from quasi-static
(delam.control), damping 0.3, to 17 mm), ``accurate`` (the same toward 2%) or ``paper`` (the
full width at 0.1 m/min). Any ELSParams field can
be a column of a yade-batch table. Outputs: OUT.csv, OUT-breaks.csv, OUT.png and a summary line.
"""
from delam import els

els.main("ELS")
