"""ENF delamination test (mode II, ASTM D7905), against LEFM (delam.enf).

    scripts/yade-env yade -n -x scripts/enf.py
    scripts/yade-env yade-batch --log @.log scripts/enf.table scripts/enf.py

Three-point bending over a span 2L = 100 mm with 5 mm overhangs, the paper's ELS ply and
interface (2h = 3.05 mm, E1 = 130 GPa, E2 = 8 GPa, G = 6 GPa, G_IIC = 856 J/m^2, 48 MPa), width
24 mm, a0 = 37.5 mm from the roller support (a0/L = 0.75, stable growth: delam.enf), crack faces
in frictional contact. PRESET: ``fast`` (default: a two-row slice scaled to the width, the load line's speed set by the loading controller toward 5% from quasi-static
(delam.control), damping 0.3, to 4 mm), ``accurate`` (the same toward 2%) or ``paper`` (0.1
m/min, full width). Any ENFParams field can be a column
of a yade-batch table. Outputs: OUT.csv, OUT-breaks.csv, OUT.png and a summary line.
"""
from delam import enf

enf.main()
