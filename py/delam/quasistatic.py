"""Quasi-static crack growth of a test's lattice by sequential linear statics, against LEFM.

``DCB.static_crack_growth`` breaks the interface bonds one at a time, each at the load at which
it fails first; this module turns its critical states into the load-displacement curve under
displacement control, compares it with CBT like ``DCB.summary`` does for a dynamic run, and plots
it. It is the zero-rate limit of the DEM run of the same lattice (no inertia, no crack-face
contact), found in minutes for specimens whose DEM runs take hours.
"""
import math

import numpy as np

from delam import lefm


def displacement_control(rows):
    """(displacement [mm], load [N]) of the critical states that set a new largest displacement:
    between two of them the load falls at once (the breaks in between are unstable)."""
    new = np.r_[True, rows[1:, 0] > np.maximum.accumulate(rows[:, 0])[:-1]]
    return rows[new, 0], rows[new, 1]


def summary(test, rows):
    """Peak load and displacement against CBT, and the RMS deviation from the CBT propagation
    branch for displacements from 1.3 x that at the peak, and the mode mixity sum G_I / sum G_II
    of the broken bonds, of ``static_crack_growth`` rows."""
    disp, load = displacement_control(rows)
    p_c = test.theory["CBT"].peak[0]
    first = rows[np.argmax(rows[:, 3] == 1)] if np.any(rows[:, 3] == 1) else [math.nan] * 4
    mixity = rows[:, 4].sum() / rows[:, 5].sum() if rows[:, 5].sum() > 0 else math.inf
    return dict(test.against_cbt(disp, load), mode_mixity=mixity, first_primary_load=first[1],
                first_primary_error=first[1] / p_c - 1, breaks=len(rows),
                crack_tip=rows[:, 2][rows[:, 3] == 1].max() if np.any(rows[:, 3] == 1) else math.nan)


def summary_line(test, s, wall):
    """One line: peak, its deviation from CBT, first primary break, propagation RMS, cost."""
    return (f"{test.name} quasi-static lattice: peak {s['peak_load']:.2f} N at {s['peak_displacement']:.2f} mm "
            f"(CBT: {100 * s['peak_load_error']:+.1f}% load, {100 * s['peak_displacement_error']:+.1f}% "
            f"displacement), first primary break at {100 * s['first_primary_error']:+.1f}% of the CBT peak, "
            f"propagation RMS {100 * s['propagation_rms']:.1f}%, G_I/G_II of the broken bonds "
            f"{s['mode_mixity']:.2f}, {s['breaks']} breaks, wall {wall:.0f} s, "
            f"{test.lam.n_particles} particles, {test.lam.n_bonds} bonds")


def write_csv(rows, path):
    """The critical states: displacement [mm], load [N], x of the broken bond [mm], primary [1/0],
    its G_I and G_II [J/m^2]."""
    np.savetxt(path, rows, delimiter=",", fmt="%.6g", comments="",
               header="displacement[mm],load[N],broken_bond_x[mm],primary[-],GI[J/m^2],GII[J/m^2]")


def plot(test, rows, path, dynamic=None):
    """PNG at *path*: the critical states, the displacement-control curve, SBT/CBT branches and,
    if given, a dynamic run's (displacement [mm], load [N]) arrays."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(rows[:, 0], rows[:, 1], ".", ms=2, color="0.6", label="critical states (each break)")
    disp, load = displacement_control(rows)
    ax.plot(np.r_[0, disp], np.r_[0, load], "-", color="C0", label="lattice, quasi-static (displacement control)")
    if dynamic is not None:
        ax.plot(*dynamic, "-", lw=0.8, color="C3", label="DEM run")
    for name, style in (("SBT", ":"), ("CBT", "--")):
        d, p, _ = lefm.branch(test.theory[name], test.p.length)
        ax.plot(d * 1e3, p, style, color="k", label=f"LEFM {name}")
    ax.set_xlim(0, rows[:, 0].max() * 1.05)
    ax.set_ylim(0, rows[:, 1].max() * 1.2)
    ax.set_xlabel(f"{test.displacement_name} [mm]")
    ax.set_ylabel("load [N]")
    ax.set_title(f"{test.name}: sequential linear statics of the lattice against LEFM")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
