"""Reporting a test's results: against LEFM, summaries, one-line summaries and plots.

For a DEM run (the table of ``delam.runner.Recorder``, columns ``delam.runner.COLUMNS``) and for
the quasi-static critical states of ``delam.quasistatic.crack_growth``. The test object gives
its LEFM curves (``theory``: ``SBT`` and ``CBT``, ``delam.lefm``), its name and parameters.
"""
import math

import numpy as np
from scipy.ndimage import median_filter, uniform_filter1d

from delam import lefm, quasistatic

#: Largest ratio of the free particles' kinetic energy to the strain energy before the first break
#: (``kinetic_ratio``) for which a run counts as quasi-static: tests/test_stability.py checks it on
#: density-scaled runs; doc/benchmarks.md has the ratio of every case of the accuracy bench.
QUASI_STATIC_RATIO = 0.02


#: Samples of the running median that smooths the load (``smoothed``, ``runner.QuasiStaticCheck``).
SMOOTHING_WINDOW = 9


#: Periods of the load's ring (``ring_period``) that ``averaged`` takes its running mean over. A
#: ring that starts inside the window is averaged over part of it only: what it leaves is at most
#: 1 / (pi RING_PERIODS) of its amplitude.
RING_PERIODS = 2


def smoothed(load, window=SMOOTHING_WINDOW):
    """Running median of the load over *window* samples (edges repeated): removes the one-sample
    spikes of the stress waves each brittle break sends to the load points, keeps the curve."""
    return median_filter(np.asarray(load, float), size=window, mode="nearest")


def ring_period(table):
    """Period [samples] of the ring in a run's load (a ``runner.Recorder`` table), measured in the
    run: the strongest spectral line of the load's deviation from a quadratic trend in time over
    the later half of the loading before the first primary break, at least three cycles long.

    Each brittle break sets the specimen ringing about its new static state, its load points held
    by the displacement control: the energy the break releases, not the loading rate, sets the
    ring's amplitude, so a slower loading does not take it away. Its period is the specimen's
    (the same at any rate), and the breaks of softening bonds before the peak already show it.
    nan if that record is shorter than 4 ``SMOOTHING_WINDOW``, or if the strongest line is the
    band's edge (a spectrum falling from its longest periods is the trend's remnant, not a ring)."""
    before = np.flatnonzero(table[:, 4] == 0)
    if len(before) < 4 * SMOOTHING_WINDOW:
        return math.nan
    sel = before[len(before) // 2:]
    t, y = np.arange(len(sel), dtype=float), table[sel, 1]
    dev = y - np.polyval(np.polyfit(t, y, 2), t)
    amp = np.abs(np.fft.rfft(dev * np.hanning(len(dev))))
    cycles = np.arange(len(amp), dtype=float)  # cycles over the record
    ok = np.flatnonzero(cycles >= 3)
    if len(ok) < 3:
        return math.nan
    k = ok[np.argmax(amp[ok])]
    if k in (ok[0], ok[-1]):  # strongest at the band's edge: the trend's remnant, no line (no ring)
        return math.nan
    return len(dev) / cycles[k]


def averaged(load, period):
    """A run's *load* [N] (one per sample) as the specimen carries it quasi-statically: the running
    median (``smoothed``), then the running mean over ``RING_PERIODS`` periods of its ring (*period*
    [samples], ``ring_period``), which averages the ring about the static state out. The median
    alone where the period is nan or the mean's window not longer than the median's."""
    load = smoothed(load)
    if not math.isfinite(period) or RING_PERIODS * period <= SMOOTHING_WINDOW:
        return load
    return uniform_filter1d(load, size=int(round(RING_PERIODS * period)), mode="nearest")


def static_curve(rows, disp):
    """The load [N] of the quasi-static limit (``quasistatic.crack_growth`` *rows*) at the
    load-point displacements *disp* [mm] under displacement control: linear in the displacement,
    at the compliance of the crack state that holds there (the next critical state's), and
    falling at each critical displacement; beyond the last state, at its compliance."""
    s_disp, s_load = quasistatic.displacement_control(rows)
    state = np.minimum(np.searchsorted(s_disp, disp), len(s_disp) - 1)
    return np.asarray(disp, float) * s_load[state] / s_disp[state]


def against_theory(theory, a_max, disp, load, period=math.nan):
    """Peak load [N] and displacement [mm] of the curve (*disp* [mm], *load* [N]), their
    deviations from the peak of an LEFM *theory* (``delam.lefm``, crack growing to *a_max* [m]),
    and the RMS deviation from its propagation branch for displacements from 1.3 x that at the
    peak (nan if the curve ends before).

    Where the run's load was ``averaged`` over its ring's *period* [samples], the peak load is
    measured against the theory's displacement-control curve (``lefm.displacement_control_load``)
    sampled at the run's samples and averaged alike, as ``against_static`` measures it against the
    limit: the mean rounds off the theory's sharp peak as much as the run's, and the window, which
    each run measures for itself, drops out."""
    k = int(np.argmax(load))
    p_peak, d_peak = load[k], disp[k]
    p_c, d_c = theory.peak
    if math.isfinite(period):
        p_c = averaged(lefm.displacement_control_load(theory, np.asarray(disp, float) * 1e-3, a_max), period).max()
    prop = disp >= 1.3 * d_peak
    ref = lefm.propagation_load_at(theory, disp[prop] * 1e-3, a_max)
    ok = np.isfinite(ref)
    rms = math.sqrt(np.mean((load[prop][ok] / ref[ok] - 1) ** 2)) if np.any(ok) else math.nan
    return dict(peak_load=p_peak, peak_displacement=d_peak, peak_load_error=p_peak / p_c - 1,
                peak_displacement_error=d_peak / (d_c * 1e3) - 1, propagation_rms=rms)


def limit_stiffening(test, disp):
    """The factor on the linear quasi-static limit's load at the load-point displacements *disp*
    [mm] (``quasistatic.geometric_stiffening``, interpolated over 41 displacements)."""
    disp = np.asarray(disp, float)
    at = np.linspace(0.0, max(float(disp.max()), 1e-9), 41)
    return np.interp(disp, at, [quasistatic.geometric_stiffening(test, d) for d in at])


def against_static(rows, disp, load, period=math.nan, stiffening=None):
    """A run's curve (*disp* [mm], *load* [N], as ``against_theory`` takes it) against its
    lattice's quasi-static limit, the ``quasistatic.crack_growth`` *rows*: the peak's deviation
    from the limit's peak, and the RMS deviation from the limit's displacement-control curve
    (interpolated between its critical states) for displacements from 1.3 x that at the run's
    peak up to the limit's last state (nan if the curve ends before).

    Where the run's load was ``averaged`` over its ring's *period* [samples], the limit's peak is
    that of its own ``static_curve`` sampled at the run's samples and averaged alike: the mean
    also rounds off the limit's sharp peak, and only the difference the run's inertia makes is
    left. The median-only curve of the run (nan *period*) is compared with the limit's peak.
    *stiffening*: a factor on the limit's load at each of the run's samples (``limit_stiffening``),
    or None (ones)."""
    s_disp, s_load = quasistatic.displacement_control(rows)
    g = np.ones(len(disp)) if stiffening is None else np.asarray(stiffening, float)
    k = int(np.argmax(load))
    prop = (disp >= 1.3 * disp[k]) & (disp <= s_disp[-1])
    ref = np.interp(disp[prop], s_disp, s_load) * g[prop]
    rms = math.sqrt(np.mean((load[prop] / ref - 1) ** 2)) if np.any(prop) else math.nan
    if math.isfinite(period):
        peak = averaged(static_curve(rows, disp) * g, period).max()
    else:
        peak = (s_load * np.interp(s_disp, disp, g)).max()
    return dict(static_peak_error=load[k] / peak - 1, static_propagation_rms=rms)


def run_against_static(test, rows, table):
    """A DEM run of *test* (its ``runner.Recorder`` *table*) against the lattice's quasi-static
    limit (``crack_growth`` *rows*): ``against_static`` of its ring-averaged load, the limit
    stiffened as the test's beam (``limit_stiffening``; not if *test* is None), with
    ``crack_start_error`` (the displacement of its first primary break over the limit's, less 1)
    and ``ring_period``."""
    period = ring_period(table)
    disp = table[:, 0]
    g = None if test is None else limit_stiffening(test, disp)
    out = against_static(rows, disp, averaged(table[:, 1], period), period, g)
    broke, first = np.flatnonzero(table[:, 4] > 0), np.flatnonzero(rows[:, 3] > 0)
    start = disp[broke[0]] / rows[first[0], 0] - 1 if len(broke) and len(first) else math.nan
    return dict(out, crack_start_error=start, ring_period=period)


def run_against_static_line(test, s):
    """One line of ``run_against_static``'s dict *s*."""
    return (f"{test.name} run against its quasi-static limit: peak {100 * s['static_peak_error']:+.1f}% (load "
            f"averaged over its ring, {s['ring_period']:.1f} samples, and the limit alike), propagation RMS "
            + (f"{100 * s['static_propagation_rms']:.1f}%" if math.isfinite(s["static_propagation_rms"])
               else "n/a (the run ends before 1.3 x its peak displacement)")
            + ", first primary break at "
            f"{100 * s['crack_start_error']:+.1f}% of the limit's displacement")


def tip_start(test):
    """The critical states of the lattice's quasi-static limit that the tip-energy share was
    measured on (``quasistatic.TipShare.start``: ``crack_growth`` rows from its first break to a
    few cells past its first primary break); no rows where the share was not measured."""
    tip = getattr(test, "tip", None)
    return np.asarray(tip.start if tip is not None else np.zeros((0, 6)), float)


def start_against_static(test, disp, load, period=math.nan):
    """A run's peak against its lattice's quasi-static limit at no extra cost: ``against_static``
    of the curve (*disp* [mm], *load* [N], ring-averaged over *period* samples as ``summary``
    takes it) with the limit's first critical states, those the tip-energy share was measured on
    (``tip_start``), stiffened as the test's beam (``limit_stiffening``). The limit's peak must lie
    inside those states (it falls after it) and the run's peak before their last displacement;
    nan otherwise, and without the tip-energy correction."""
    rows = tip_start(test)
    if len(rows) < 2:
        return math.nan
    s_disp, s_load = quasistatic.displacement_control(rows)
    k = int(np.argmax(load))
    if int(np.argmax(s_load)) == len(s_load) - 1 or disp[k] > s_disp[-1]:
        return math.nan
    inside = disp <= s_disp[-1]
    g = limit_stiffening(test, disp[inside])
    return against_static(rows, disp[inside], load[inside], period, g)["static_peak_error"]


def against_cbt(test, disp, load, period=math.nan):
    """``against_theory`` with the CBT of *test*: the curve's peak and propagation branch (the peak
    against CBT's averaged alike where the load was averaged over a ring's *period* [samples])."""
    return against_theory(test.theory["CBT"], test.crack_limit, disp, load, period)


def kinetic_ratio(test, table):
    """Largest kinetic energy of the particles (less the load points' own motion) over the strain
    energy 1/2 P delta of the model (P the running median), over the loading from 30% of the
    displacement of the first break up to it: below QUASI_STATIC_RATIO the loading is quasi-static."""
    from yade import O
    own = sum(0.5 * O.bodies[i].state.mass * O.bodies[i].state.vel[2] ** 2 for i in test.loaded)
    disp, broken = table[:, 0] * 1e-3, table[:, 4] + table[:, 5]
    load = smoothed(table[:, 1]) / test.scale
    before = broken == 0
    first = disp[before].max() if np.any(before) else 0.0
    sel = before & (disp >= 0.3 * first) & (load * disp > 0)
    return float(np.max((table[sel, 6] - own) / (0.5 * load[sel] * disp[sel]))) if np.any(sel) else math.nan


def summary(test, table, wall, steps):
    """Peak (of the ring-averaged load, ``averaged``), initial stiffness and propagation-branch RMS
    against CBT, the kinetic ratio, *wall* time [s], *steps* and the model's size, as a dict, with
    the ring's period (``ring_period``, in samples and ``ring_seconds`` [s]) and the peak of the
    running median alone (``peak_unaveraged`` [N]): what the ring adds to it, and the peak against
    the lattice's quasi-static limit where the tip share's break sequence holds the limit's peak
    (``start_static_peak_error``, ``start_against_static``; nan elsewhere)."""
    period = ring_period(table)
    disp, load = table[:, 0], averaged(table[:, 1], period)
    s = against_cbt(test, disp, load, period)
    d_peak = s["peak_displacement"]
    early = (disp > 0.05 * d_peak) & (disp < 0.5 * d_peak)
    stiff = np.polyfit(disp[early], load[early], 1)[0] if np.count_nonzero(early) > 2 else math.nan
    return dict(s, stiffness=stiff, stiffness_error=stiff / (test.theory["CBT"].initial_stiffness / 1e3) - 1,
                start_static_peak_error=start_against_static(test, disp, load, period),
                kinetic_ratio=kinetic_ratio(test, table), wall=wall, steps=steps,
                particles=test.lam.n_particles, bonds=test.lam.n_bonds, name=test.name,
                tolerance=getattr(test.p, "tolerance", None), tip_share=getattr(test, "eta", 1.0),
                ring_period=period, ring_seconds=period * float(np.median(np.diff(table[:, 9]))),
                peak_unaveraged=float(smoothed(table[:, 1]).max()))


def _rms_text(rms):
    """The propagation RMS in percent, or why there is none."""
    return (f"{100 * rms:.1f}%" if math.isfinite(rms)
            else "n/a (no LEFM propagation branch beyond 1.3 x the peak displacement)")


def summary_line(s):
    """One line: peak, its deviation from CBT, stiffness, propagation RMS, wall time, steps, sizes."""
    rms = _rms_text(s["propagation_rms"])
    return (f"{s.get('name', 'DCB')} summary: peak {s['peak_load']:.2f} N at {s['peak_displacement']:.2f} mm "
            f"(CBT: {100 * s['peak_load_error']:+.1f}% load, {100 * s['peak_displacement_error']:+.1f}% displacement), "
            f"initial stiffness {s['stiffness']:.2f} N/mm ({100 * s['stiffness_error']:+.1f}%), "
            f"propagation RMS {rms}, wall {s['wall']:.0f} s{wall_text(s)}, {s['steps']} steps, "
            f"{s['particles']} particles, {s['bonds']} bonds" + ring_text(s) + tip_text(s.get("tip_share", 1.0))
            + start_text(s) + control_text(s) + quasi_static_text(s) + start_warning(s))


def _seconds(t):
    """*t* [s] for a summary line: whole seconds from 10 s, tenths below."""
    return f"{t:.0f} s" if t >= 10 else f"{t:.1f} s"


def wall_text(s):
    """Where the wall time went (``delam.runner.wall_parts``), for the summary line: the build, the
    steps (and per step), then the timed parts, largest first, with how many checks and updates
    of the loading frequency; empty where the summary has no parts."""
    parts = s.get("wall_parts")
    if not parts:
        return ""
    calls = parts.get("calls", {})
    steps = parts.get("steps_run", 0)
    tip = parts.get("tip share", 0.0)
    items = [f"build {_seconds(parts['build'])}" + (f" (tip share {_seconds(tip)})" if tip else ""),
             f"steps {_seconds(parts['steps'])}" + (f" at {1e3 * parts['steps'] / steps:.3g} ms" if steps else "")]
    timed = sorted(((k, v) for k, v in parts.items() if k not in ("build", "tip share", "steps", "steps_run", "calls")),
                   key=lambda kv: -kv[1])
    items += [f"{k} {_seconds(v)}" + (f" ({calls[k]})" if k in ("checks", "loading frequency") and k in calls else "")
              for k, v in timed]
    return " [" + ", ".join(items) + "]"


def ring_text(s):
    """The ring's part of a summary line (``ring_period``): its period and the peak the running
    median alone gives; empty where no period was measured."""
    if not math.isfinite(s.get("ring_period", math.nan)):
        return ""
    return (f", load averaged over {RING_PERIODS} periods of its ring ({s['ring_period']:.1f} samples, "
            f"{1e3 * s['ring_seconds']:.3g} ms; peak without: {s['peak_unaveraged']:.2f} N)")


def tip_text(eta):
    """The tip-energy correction's part of a summary line: the share eta of G_c the interface
    bonds were given (``quasistatic.tip_energy_share``); empty without the correction."""
    return f", interface energies x {eta:.4f} (tip correction)" if eta != 1.0 else ""


def start_text(s):
    """The peak against the limit's first critical states (``start_against_static``) for the summary
    line; empty where it was not measured (``start_warning`` warns)."""
    error = s.get("start_static_peak_error", math.nan)
    if not math.isfinite(error):
        return ""
    return f"; peak {100 * error:+.1f}% over the quasi-static limit's, from the tip share's break sequence"


def start_warning(s):
    """A warning line (after the summary line) where ``start_text``'s reading is beyond the run's
    tolerance; empty otherwise."""
    error, tol = s.get("start_static_peak_error", math.nan), s.get("tolerance")
    if tol is None or not abs(error) > tol:
        return ""
    return (f"\nWARNING: the peak strays {_beyond(error, tol)} from the lattice's quasi-static peak, beyond its "
            f"tolerance {100 * tol:.0f}%: " + _advice(s) + " for a quasi-static peak")


def control_text(s):
    """The loading controller's part of the summary line (``delam.control``); empty for a fixed rate."""
    if not s.get("controlled"):
        return ""
    text = (f"; speed controlled, {s['rate_min']:.3g} to {s['rate_max']:.3g} m/s (distance from quasi-static "
            f"{s['coefficient']:.2f} x v / (omega delta), measured)")
    if math.isfinite(s.get("fixed_steps", math.nan)):
        text += (f", {s['rate_near']:.3g} m/s near failure: a fixed rate at it would take "
                 f"{s['fixed_steps']:.0f} steps ({s['steps'] / s['fixed_steps']:.2f} of them run)")
    if math.isfinite(s.get("hold_steps", math.nan)):
        text += f"; held {s['hold_steps']:.0f} steps at the crack's start"
        why = {"quiet": "a period without a primary break", "caught up": "its crack caught up with its statics",
               "cap": "the longest hold"}.get(s.get("hold_end"))
        if why:
            text += f" (to {why})"
    return text


def quasi_static_text(s):
    """The run's distance from quasi-static (``runner.QuasiStaticCheck``) for the summary line, and
    a warning when it exceeds the test's tolerance (``s['tolerance']``); empty without checks."""
    if not s.get("quasi_static_checks"):
        return ""
    text = (f"; against the statics of its crack state, where it ran ahead the limit's ("
            f"{s['quasi_static_checks']} checks): {100 * s['quasi_static_peak']:+.1f}% past the peak, "
            f"after it RMS " + (f"{100 * s['quasi_static_rms']:.1f}%" if math.isfinite(s["quasi_static_rms"]) else "n/a")
            + (f", {s['quasi_static_singular']} left out (singular statics)" if s.get("quasi_static_singular") else ""))
    worst, tol = s["quasi_static_max"], s.get("tolerance")
    if tol is not None and abs(worst) > tol:
        text += (f"\nWARNING: the run strays {_beyond(worst, tol)} from quasi-static, beyond its tolerance "
                 f"{100 * tol:.0f}%: " + _advice(s) + " for a quasi-static result")
    return text


def _beyond(value, tol):
    """*value* [-] in percent with its sign, with the digits that show it beyond *tol* [-] ("+2.0%"
    would look within 2%)."""
    digits = 2 if round(100 * abs(value), 1) <= round(100 * tol, 1) else 1
    return f"{100 * value:+.{digits}f}%"


def _advice(s):
    """What a run of summary *s* that missed its tolerance should change."""
    return "lower the tolerance" if s.get("controlled") else "open it more slowly (rate)"


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot(test, table, path):
    """Write the load-displacement and crack-length plots of a run with the LEFM curves and, where
    the tip share was measured, the lattice's quasi-static limit as far as its break sequence went
    (``tip_start``), to *path* (PNG); returns *path*."""
    plt = _pyplot()
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    ax1.plot(table[:, 0], table[:, 1], "C3-", lw=0.5, alpha=0.4)
    ax1.plot(table[:, 0], averaged(table[:, 1], ring_period(table)), "C3-", lw=1.4,
             label=f"DEM ({test.p.model}, {test.p.layers} layers), averaged over its ring")
    dmax = max(test.target, table[-1, 0] * 1e-3)
    for name, style in (("SBT", "k:"), ("CBT", "k--")):
        dd, pp, _ = lefm.branch(test.theory[name], test.crack_limit)
        keep = dd <= 1.05 * dmax
        ax1.plot(dd[keep] * 1e3, pp[keep], style, label=f"LEFM {name}")
    start = tip_start(test)
    if len(start) > 1:  # the lattice's own quasi-static limit, as far as the tip share's break sequence went
        s_disp, s_load = quasistatic.displacement_control(start)
        ax1.plot(np.r_[0, s_disp], np.r_[0, s_load * limit_stiffening(test, s_disp)], "C0-", lw=1.0,
                 label="quasi-static limit of the lattice (its start)")
    ax1.set_xlabel(f"{test.displacement_name} (mm)")
    ax1.set_ylabel(f"load (N), width {test.p.width * 1e3:g} mm")
    ax1.set_title(f"{test.name}: load against load-point displacement")
    ax1.legend()
    ax2.plot(table[:, 0], table[:, 2], "C0-", label="primary-bond front")
    if test.n_soft:
        ax2.plot(table[:, 0], table[:, 3], "C0--", label="softening-bond front")
    dd, _, aa = lefm.branch(test.theory["CBT"], test.crack_limit)
    keep = dd <= 1.05 * dmax
    ax2.plot(np.r_[0, dd[keep]] * 1e3, np.r_[aa[0], aa[keep]] * 1e3, "k--", label="LEFM CBT")
    ax2.set_xlabel(f"{test.displacement_name} (mm)")
    ax2.set_ylabel("crack length from the load line (mm)")
    ax2.set_title(f"{test.name}: crack growth")
    ax2.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


# --- the quasi-static limit (delam.quasistatic.crack_growth rows) ----------------------------
def static_summary(test, rows):
    """Peak load and displacement against CBT, the RMS deviation from the CBT propagation branch
    for displacements from 1.3 x that at the peak, the mode mixity sum G_I / sum G_II of the
    broken bonds and the ratio G_II / G of the primary ones, of ``crack_growth`` rows."""
    disp, load = quasistatic.displacement_control(rows)
    p_c = test.theory["CBT"].peak[0]
    first = rows[np.argmax(rows[:, 3] == 1)] if np.any(rows[:, 3] == 1) else [math.nan] * 4
    mixity = rows[:, 4].sum() / rows[:, 5].sum() if rows[:, 5].sum() > 0 else math.inf
    primary = rows[:, 3] == 1
    released = rows[primary, 4].sum() + rows[primary, 5].sum()
    return dict(against_cbt(test, disp, load), mode_mixity=mixity, first_primary_load=first[1],
                primary_ratio=rows[primary, 5].sum() / released if released > 0 else math.nan,
                first_primary_error=first[1] / p_c - 1, breaks=len(rows),
                crack_tip=rows[:, 2][rows[:, 3] == 1].max() if np.any(rows[:, 3] == 1) else math.nan)


def static_summary_line(test, s, wall):
    """One line: peak, its deviation from CBT, first primary break, propagation RMS, cost."""
    return (f"{test.name} quasi-static lattice: peak {s['peak_load']:.2f} N at {s['peak_displacement']:.2f} mm "
            f"(CBT: {100 * s['peak_load_error']:+.1f}% load, {100 * s['peak_displacement_error']:+.1f}% "
            f"displacement), first primary break at {100 * s['first_primary_error']:+.1f}% of the CBT peak, "
            f"propagation RMS {_rms_text(s['propagation_rms'])}, G_I/G_II of the broken bonds "
            f"{s['mode_mixity']:.2f} (G_II/G of the primary bonds {s['primary_ratio']:.3f}), "
            f"{s['breaks']} breaks, wall {wall:.0f} s, "
            f"{test.lam.n_particles} particles, {test.lam.n_bonds} bonds" + tip_text(test.eta))


def write_static_csv(rows, path):
    """The critical states: displacement [mm], load [N], x of the broken bond [mm], primary [1/0],
    its G_I and G_II [J/m^2]."""
    np.savetxt(path, rows, delimiter=",", fmt="%.6g", comments="",
               header="displacement[mm],load[N],broken_bond_x[mm],primary[-],GI[J/m^2],GII[J/m^2]")
    return path


def static_plot(test, rows, path, dynamic=None):
    """PNG at *path*: the critical states, the displacement-control curve, SBT/CBT branches and,
    if given, a dynamic run's (displacement [mm], load [N]) arrays."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(rows[:, 0], rows[:, 1], ".", ms=2, color="0.6", label="critical states (each break)")
    disp, load = quasistatic.displacement_control(rows)
    ax.plot(np.r_[0, disp], np.r_[0, load], "-", color="C0", label="lattice, quasi-static (displacement control)")
    if dynamic is not None:
        ax.plot(*dynamic, "-", lw=0.8, color="C3", label="DEM run")
    for name, style in (("SBT", ":"), ("CBT", "--")):
        d, p, _ = lefm.branch(test.theory[name], test.crack_limit)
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
    return path
