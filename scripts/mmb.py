"""MMB delamination test (mixed mode, ASTM D6671), against LEFM (delam.mmb).

    scripts/yade-env yade -n -x scripts/mmb.py
    scripts/yade-env yade-batch --log @.log scripts/mmb.table scripts/mmb.py

AS4/PEEK (E1 = 122.7 GPa, E2 = 10.1 GPa, G12 = 5.5 GPa, G_IC = 969 J/m^2, G_IIC = 1719 J/m^2,
B-K criterion eta = 2.284), 25.4 mm wide, 2h = 3.12 mm, half-span L = 51 mm, a0 = 34 mm from
the hinge; the lever length c from the requested mode ratio RATIO = G_II/G (default 0.5) by the
standard's formula. PRESET: ``fast`` (default: a two-row slice scaled to the width, the lever's
load point's speed set by the loading controller toward 5% from quasi-static (delam.control),
damping 0.2, the tip-energy correction), ``accurate`` (the same toward 2%) or ``paper`` (0.1
m/min, full width). Any MMBParams field can be a column of a yade-batch table. Outputs: OUT.csv,
OUT-breaks.csv, OUT.png, a summary line and the mode ratio: requested, CBT's, and that the
broken interface bonds released.
"""
from delam import mmb

mmb.main()
