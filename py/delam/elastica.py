"""Large deflection of a cantilever under a dead end load (Euler's elastica), the reference for
the geometric stiffening of the ELS and FRMM arms beyond linear beam theory.

The beam is a list of segments (length [m], bending stiffness EI [N m^2]) from the loaded end
to the clamp; with s the arc length from the loaded end, theta the slope and X the horizontal
distance from the load, EI theta' = P X, X' = cos(theta), Z' = sin(theta), theta = 0 at the
clamp. Shear compliance is left out: it is linear and does not stiffen.
"""
import math

import numpy as np

from delam.calibration import check_positive


def _integrate(segments, load, theta0, steps):
    """Slope at the clamp and tip deflection [m] for end loads *load* [N] and tip slopes *theta0*
    (arrays), by fourth-order Runge-Kutta along each segment."""
    theta, x, z = theta0.copy(), np.zeros_like(load), np.zeros_like(load)
    for length, ei in segments:
        ds = length / steps
        for _ in range(steps):
            k1 = (load * x / ei, np.cos(theta), np.sin(theta))
            t2, x2 = theta + 0.5 * ds * k1[0], x + 0.5 * ds * k1[1]
            k2 = (load * x2 / ei, np.cos(t2), np.sin(t2))
            t3, x3 = theta + 0.5 * ds * k2[0], x + 0.5 * ds * k2[1]
            k3 = (load * x3 / ei, np.cos(t3), np.sin(t3))
            t4, x4 = theta + ds * k3[0], x + ds * k3[1]
            k4 = (load * x4 / ei, np.cos(t4), np.sin(t4))
            theta = theta + ds / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            x = x + ds / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
            z = z + ds / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2])
    return theta, z


def tip_deflections(segments, loads, steps=200):
    """Tip deflections [m] under the end loads *loads* [N]: for each, the tip slope that makes
    the slope vanish at the clamp, by bisection."""
    load = np.asarray(loads, float)
    lo, hi = np.full_like(load, -math.pi / 2), np.zeros_like(load)
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        theta_clamp, _ = _integrate(segments, load, mid, steps)
        hi, lo = np.where(theta_clamp > 0, mid, hi), np.where(theta_clamp > 0, lo, mid)
    return -_integrate(segments, load, 0.5 * (lo + hi), steps)[1]  # z < 0: the tip goes down


def linear_stiffness(segments):
    """End-load stiffness [N/m] of linear (Euler-Bernoulli) beam theory: 1/k = int s^2/EI ds."""
    s, compliance = 0.0, 0.0
    for length, ei in segments:
        check_positive("segment length", length)
        check_positive("segment EI", ei)
        compliance += ((s + length) ** 3 - s ** 3) / (3 * ei)
        s += length
    return 1 / compliance


def stiffening(segments, deflection):
    """Secant stiffness at the tip *deflection* [m] over the linear stiffness, P / (k delta)."""
    check_positive("deflection", deflection)
    k = linear_stiffness(segments)
    loads = k * deflection * np.linspace(0.9, 1.3, 9)
    deltas = tip_deflections(segments, loads)
    return float(np.interp(deflection, deltas, loads) / (k * deflection))
