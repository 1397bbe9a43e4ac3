"""Intra-ply bond stiffnesses from the ply's elastic constants (doc/calibration.md).

The lattice is a stack of hexagonal layers (fibre direction x, rows along x at
spacing d, row spacing d*sqrt(3)/2, layers at spacing d). Each particle owns one
fibre bond (x), two in-plane matrix bonds (+-60 deg) and one through-thickness
matrix bond (z). Equating the strain energy of the bonds under a homogeneous
strain with that of the orthotropic continuum (the average strain energy
method), with particle rotations free to relax, gives the bond stiffnesses
below. Stiffnesses are per bond [N/m]; ``volume_per_area`` c = V/d^2 [m] is the
volume a particle represents divided by d^2.
"""
import math
from dataclasses import dataclass


@dataclass(frozen=True)
class PlyStiffness:
    """Per-bond normal/shear stiffnesses [N/m] and the fibre-bond radius multiplier [-]."""
    fibre_n: float
    fibre_s: float
    matrix_n: float
    matrix_s: float
    thickness_n: float
    thickness_s: float
    fibre_radius_multiplier: float


def check_positive(name, value):
    """Raise ValueError naming *name* unless *value* is a finite number > 0."""
    try:
        ok = math.isfinite(value) and value > 0
    except TypeError:
        ok = False
    if not ok:
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return float(value)


def check_non_negative(name, value):
    """Raise ValueError naming *name* unless *value* is a finite number >= 0."""
    try:
        ok = math.isfinite(value) and value >= 0
    except TypeError:
        ok = False
    if not ok:
        raise ValueError(f"{name} must be a finite number >= 0, got {value!r}")
    return float(value)


def ply_stiffness(E1, E2, G12, d, volume_per_area=None):
    """Bond stiffnesses reproducing E1, E2 = E3 and G12 = G13 of a transversely isotropic ply.

    *E1*, *E2*, *G12* in Pa, *d* particle diameter in m. Needs E2/4 < G12 < E2
    (the range a hexagonal lattice with rotating particles can reach). Poisson's
    ratios of the lattice are zero; G23 follows (``effective_moduli``).
    """
    for name, value in (("E1", E1), ("E2", E2), ("G12", G12), ("d", d)):
        check_positive(name, value)
    c = volume_per_area if volume_per_area is not None else math.sqrt(3) / 2 * d
    check_positive("volume_per_area", c)
    if not E2 / 4 < G12 < E2:
        raise ValueError(f"G12 = {G12:g} Pa is outside (E2/4, E2) = ({E2 / 4:g}, {E2:g}) Pa, "
                         "which the hexagonal lattice cannot represent")
    km = 2 / 3 * c * E2                  # C22 = E2 with k_n = k_s: no Poisson coupling
    kf = c * E1 - km / 2                 # C11 = E1 (matrix bonds carry part of x)
    if kf <= 0:
        raise ValueError("E1 must exceed E2/3 for the lattice calibration")
    g = 4 * c * G12 - 1.5 * km           # in-plane shear, particles rotating about z
    kfs = 2 * km * g / (4.5 * km - g)
    a = kfs + km / 2                     # x-z shear: in series with the thickness bonds
    kzs = a * c * G12 / (a - c * G12)
    kz = c * E2                          # E3 = E2
    # A fibre bond is a prism of the ply of height d: its moment term supplies the
    # layer's own bending stiffness (d^2/12 per area), a circular bond R_b^2/4.
    lam = 2 / math.sqrt(3) * math.sqrt(1 + km / (2 * kf))
    return PlyStiffness(kf, kfs, km, km, kz, kzs, lam)


def effective_moduli(s, volume_per_area):
    """Moduli [Pa] of the lattice with stiffnesses *s*: E1, E2, E3, G12, G13, G23 (rotations relaxed)."""
    c = volume_per_area
    km, kms = s.matrix_n, s.matrix_s
    c11 = (s.fibre_n + km / 8 + 3 * kms / 8) / c
    c22 = (9 * km / 8 + 3 * kms / 8) / c
    c12 = 3 / 8 * (km - kms) / c
    e1 = c11 - c12 ** 2 / c22
    e2 = c22 - c12 ** 2 / c11
    e3 = s.thickness_n / c
    g12 = (4.5 * s.fibre_s * kms / (s.fibre_s + 2 * kms) + 1.5 * km) / (4 * c)
    a = s.fibre_s + kms / 2
    g13 = a * s.thickness_s / (a + s.thickness_s) / c
    a23 = 1.5 * kms
    g23 = a23 * s.thickness_s / (a23 + s.thickness_s) / c
    return dict(E1=e1, E2=e2, E3=e3, G12=g12, G13=g13, G23=g23)
