"""LEFM and beam-theory references for the delamination tests (../shared/reference/lefm-references.md).

Simple beam theory (SBT) and corrected beam theory (CBT, crack length a + Delta with the
root-rotation correction of Hashemi, Kinloch and Williams). SI units: m, N, Pa, J/m^2.
"""
import math

import numpy as np


def root_rotation(E11, E22, G13, h):
    """Crack-length corrections (Delta_I, Delta_II) [m] for arm thickness *h* [m]."""
    gamma = 1.18 * math.sqrt(E11 * E22) / G13
    chi = math.sqrt(E11 / (11 * G13) * (3 - 2 * (gamma / (1 + gamma)) ** 2))
    return chi * h, 0.42 * chi * h



def foundation_decay_length(E11, E22, h, kn):
    """Length [m] over which a DCB arm's deflection ahead of the crack tip decays by e: 1 / lambda of
    the arm (thickness *h*, bending stiffness E11 h^3 / 12 per width) on an elastic foundation
    (Kanninen's augmented DCB), lambda^4 = 3 k / (E11 h^3). The foundation is the arm's transverse
    half-thickness (2 E22 / h per area) in series with the interface's half-spring (2 *kn*, kn in
    Pa/m): 1 / k = h / (2 E22) + 1 / (2 kn). Beyond a few decay lengths the ligament carries
    nothing the tip feels."""
    k = 1 / (h / (2 * E22) + 1 / (2 * kn))
    return (E11 * h ** 3 / (3 * k)) ** 0.25

class Reference:
    """What the three tests share: stiffness and initiation from compliance(a) and critical_load(a)."""

    @property
    def initial_stiffness(self):
        """Load-point stiffness at the pre-crack [N/m]."""
        return 1 / self.compliance(self.a0)

    @property
    def peak(self):
        """(P_c [N], delta_c [m]) at initiation."""
        p = self.critical_load(self.a0)
        return p, p * self.compliance(self.a0)


class DCB(Reference):
    """Double cantilever beam: arm thickness *h*, width *B*, pre-crack *a0* (from the load line)."""

    def __init__(self, E11, E22, G13, h, B, a0, GIc, corrected=True):
        self.E, self.h, self.B, self.a0, self.G = E11, h, B, a0, GIc
        self.delta_I = root_rotation(E11, E22, G13, h)[0] if corrected else 0.0

    def compliance(self, a):
        """Load-line compliance [m/N] for crack length *a* [m] (total opening of both arms)."""
        ae = a + self.delta_I
        return 8 * ae ** 3 / (self.E * self.B * self.h ** 3)

    def critical_load(self, a):
        """Load [N] at which G_I = G_IC for crack length *a* [m]."""
        ae = a + self.delta_I
        return self.B / ae * math.sqrt(self.G * self.E * self.h ** 3 / 12)

    def release_rates(self, P, a):
        """(G_I, G_II) [J/m^2] at load *P* [N] and crack length *a* [m]: G_I = 12 P^2 (a + Delta_I)^2 / (B^2 E h^3)."""
        return 12 * P ** 2 * (a + self.delta_I) ** 2 / (self.B ** 2 * self.E * self.h ** 3), 0.0


    def propagation_load(self, delta):
        """P [N] on the propagation branch at opening *delta* [m] (the same for SBT and CBT)."""
        return self.B * (self.E * self.h ** 3 * self.G ** 3 / 27) ** 0.25 / np.sqrt(delta)

    def crack_length(self, delta):
        """Crack length [m] on the propagation branch at opening *delta* [m] (a0 before the peak)."""
        delta = np.asarray(delta, float)
        # P = delta / C(a) and P = P_c(a): a_e^2 = delta E h^3 / (8 a_e^3) ... solved in closed form:
        ae = (np.maximum(delta, 1e-30) * self.E * self.h ** 3 / 8 * math.sqrt(12 / (self.G * self.E * self.h ** 3))
              ) ** 0.5
        a = ae - self.delta_I
        return np.maximum(a, self.a0)


class ELS(Reference):
    """End-loaded split (ISO 15114): free length *L* from the clamp to the load line, crack *a0*."""

    def __init__(self, E11, E22, G13, h, B, L, a0, GIIc, corrected=True):
        self.E, self.h, self.B, self.L, self.a0, self.G = E11, h, B, L, a0, GIIc
        d1, d2 = root_rotation(E11, E22, G13, h)
        self.delta_I, self.delta_II = (d1, d2) if corrected else (0.0, 0.0)

    def compliance(self, a):
        """Load-point compliance [m/N]."""
        return (3 * (a + self.delta_II) ** 3 + (self.L + 2 * self.delta_I) ** 3) / (2 * self.E * self.B * self.h ** 3)

    def critical_load(self, a):
        """Load [N] at which G_II = G_IIC, G_II = 9 P^2 (a + Delta_II)^2 / (4 B^2 E h^3)."""
        return 2 * self.B / (3 * (a + self.delta_II)) * math.sqrt(self.G * self.E * self.h ** 3)

    def release_rates(self, P, a):
        """(G_I, G_II) [J/m^2] at load *P* [N] and crack length *a* [m]."""
        return 0.0, 9 * P ** 2 * (a + self.delta_II) ** 2 / (4 * self.B ** 2 * self.E * self.h ** 3)



class ENF(Reference):
    """End-notched flexure (ASTM D7905): three-point bending over a span 2L, the crack *a0* from
    the support at the cracked end, the load at mid-span, the crack faces in frictionless contact.
    C = (3 (a + Delta_II)^3 + 2 L^3) / (8 E B h^3) at the load point and
    G_II = 9 P^2 (a + Delta_II)^2 / (16 B^2 E h^3) (Russell and Street; CBT with the mode II
    correction of Wang and Williams); growth is stable under displacement control for
    a / L > (1/3)^(1/3) = 0.693 (SBT)."""

    def __init__(self, E11, E22, G13, h, B, L, a0, GIIc, corrected=True):
        self.E, self.h, self.B, self.L, self.a0, self.G = E11, h, B, L, a0, GIIc
        self.delta_II = root_rotation(E11, E22, G13, h)[1] if corrected else 0.0

    def compliance(self, a):
        """Load-point compliance [m/N] for crack length *a* [m] from the support (a <= L)."""
        return (3 * (a + self.delta_II) ** 3 + 2 * self.L ** 3) / (8 * self.E * self.B * self.h ** 3)

    def critical_load(self, a):
        """Load [N] at which G_II = G_IIC, P = 4 B / (3 (a + Delta_II)) sqrt(G_IIC E h^3)."""
        return 4 * self.B / (3 * (a + self.delta_II)) * math.sqrt(self.G * self.E * self.h ** 3)

    def release_rates(self, P, a):
        """(G_I, G_II) [J/m^2] at load *P* [N] and crack length *a* [m]."""
        return 0.0, 9 * P ** 2 * (a + self.delta_II) ** 2 / (16 * self.B ** 2 * self.E * self.h ** 3)


def criterion(GIc, GIIc, kind="linear", alpha=1.0, eta=1.0):
    """The mixed-mode criterion of a crack as the ``ParallelBondRole`` whose failure index the
    bonds use (the same function, ``ParallelBondRole.failureIndex``): *kind* ``linear`` (Eq. 10),
    ``power`` (exponent *alpha*) or ``BK`` (exponent *eta*), toughnesses *GIc*, *GIIc* [J/m^2]."""
    from yade.wrapper import ParallelBondRole
    return ParallelBondRole(name="criterion", GIc=GIc, GIIc=GIIc, criterion=kind, alpha=alpha, eta=eta)


def critical_energy(crit, ratio):
    """Critical energy release rate G_c [J/m^2] of a crack at mode ratio *ratio* = G_II / G
    (scalar or array) under the criterion *crit* (``criterion``): the failure index is
    homogeneous of degree 1, so G_c = 1 / index(1 - ratio, ratio)."""
    ratio = np.atleast_1d(np.asarray(ratio, float))
    index = np.asarray(crit.failureIndex((1 - ratio).tolist(), ratio.tolist()))
    return 1 / index if index.size > 1 else float(1 / index[0])


class MixedMode(Reference):
    """A mixed-mode test whose release rates are (G_I, G_II) = P^2 (g_I(a), g_II(a)): it fails at
    the load where the criterion's index of (G_I, G_II) reaches 1 (``criterion``)."""

    def mode_ratio(self, a):
        """G_II / G [-] at crack length *a* [m] (independent of the load)."""
        gI, gII = self.release_rates(1.0, a)
        return gII / (gI + gII)

    def critical_load(self, a):
        """Load [N] at which the criterion's failure index reaches 1 (index ~ G ~ P^2)."""
        gI, gII = self.release_rates(1.0, a)
        return 1 / math.sqrt(self.criterion.failureIndex([gI], [gII])[0])


class FRMM(MixedMode):
    """Fixed-ratio mixed mode (upper arm loaded), Williams' global partition; the criterion
    *crit* (``criterion``; the linear one of *GIc*, *GIIc* if None)."""

    def __init__(self, E11, E22, G13, h, B, L, a0, GIc, GIIc, corrected=True, crit=None):
        self.E, self.h, self.B, self.L, self.a0, self.GIc, self.GIIc = E11, h, B, L, a0, GIc, GIIc
        d1, d2 = root_rotation(E11, E22, G13, h)
        self.delta_I, self.delta_II = (d1, d2) if corrected else (0.0, 0.0)
        self.criterion = crit if crit is not None else criterion(GIc, GIIc)

    def compliance(self, a):
        """Load-point compliance [m/N]."""
        return (4 * (a + self.delta_I) ** 3 + 3 * (a + self.delta_II) ** 3
                + (self.L + 2 * self.delta_I) ** 3) / (2 * self.E * self.B * self.h ** 3)

    def release_rates(self, P, a):
        """(G_I, G_II) [J/m^2] at load *P* [N] and crack length *a* [m]."""
        ebh = self.B ** 2 * self.E * self.h ** 3
        return (3 * P ** 2 * (a + self.delta_I) ** 2 / ebh, 9 * P ** 2 * (a + self.delta_II) ** 2 / (4 * ebh))


class MMB(MixedMode):
    """Mixed-mode bending (ASTM D6671): the specimen on supports a span 2L apart, the lever pulling
    the upper arm up at the cracked end (the hinge, above the support there) and pushing it down at
    mid-span (the saddle), loaded by P at its end, *c* beyond the saddle. The lever decomposes
    into a DCB load P (3c - L) / (4L) and an ENF load P (c + L) / L (Reeder and Crews), so with
    the corrections of the DCB and the ENF (``root_rotation``):

        G_I  = 3 P^2 (3c - L)^2 (a + Delta_I)^2 / (4 B^2 E h^3 L^2),
        G_II = 9 P^2 (c + L)^2 (a + Delta_II)^2 / (16 B^2 E h^3 L^2),
        C    = [8 (a + Delta_I)^3 (3c - L)^2 + (6 (a + Delta_II)^3 + 4 L^3) (c + L)^2] / (16 L^2 E B h^3)

    (C at the lever's load point); *crit* the criterion (``criterion``). Needs c >= L/3 (below,
    the arms would press together over the crack: G_I < 0)."""

    def __init__(self, E11, E22, G13, h, B, L, c, a0, crit, corrected=True):
        if c < L / 3:
            raise ValueError(f"c ({c}) must be at least L/3 = {L / 3} (pure mode II)")
        self.E, self.h, self.B, self.L, self.c, self.a0, self.criterion = E11, h, B, L, c, a0, crit
        d1, d2 = root_rotation(E11, E22, G13, h)
        self.delta_I, self.delta_II = (d1, d2) if corrected else (0.0, 0.0)

    def compliance(self, a):
        """Compliance [m/N] at the lever's load point for crack length *a* [m] (a <= L)."""
        L, c = self.L, self.c
        return ((8 * (a + self.delta_I) ** 3 * (3 * c - L) ** 2 + (6 * (a + self.delta_II) ** 3 + 4 * L ** 3) * (c + L) ** 2)
                / (16 * L ** 2 * self.E * self.B * self.h ** 3))

    def release_rates(self, P, a):
        """(G_I, G_II) [J/m^2] at the lever load *P* [N] and crack length *a* [m]."""
        L, c, ebh = self.L, self.c, self.B ** 2 * self.E * self.h ** 3 * self.L ** 2
        return (3 * P ** 2 * (3 * c - L) ** 2 * (a + self.delta_I) ** 2 / (4 * ebh),
                9 * P ** 2 * (c + L) ** 2 * (a + self.delta_II) ** 2 / (16 * ebh))


def lever_length(ratio, a, L, delta_I=0.0, delta_II=0.0):
    """The MMB lever length c [m] that gives the mode ratio *ratio* = G_II / G at crack length *a*
    [m] on the half-span *L* [m] (ASTM D6671): c = L (12 beta^2 + 3 alpha + 8 beta sqrt(3 alpha)) /
    (36 beta^2 - 3 alpha), alpha = (1 - ratio) / ratio, beta = (a + Delta_I) / (a + Delta_II)."""
    if not 0 < ratio < 1:
        raise ValueError(f"ratio (G_II/G) must lie in (0, 1), got {ratio!r}")
    alpha, beta = (1 - ratio) / ratio, (a + delta_I) / (a + delta_II)
    if 36 * beta ** 2 <= 3 * alpha:
        raise ValueError(f"ratio (G_II/G = {ratio}) is too close to mode I for a lever: it must exceed "
                         f"{1 / (1 + 12 * beta ** 2):.4f} at this crack length")
    return L * (12 * beta ** 2 + 3 * alpha + 8 * beta * math.sqrt(3 * alpha)) / (36 * beta ** 2 - 3 * alpha)


def branch(theory, a_max, n=400):
    """LEFM load-displacement curve of any of the tests above: the initiation line up to the peak,
    then propagation at G = G_c, parametric in the crack length. Returns (delta [m], P [N], a [m])."""
    p_c, d_c = theory.peak
    a = np.linspace(theory.a0, a_max, n)
    p = np.array([theory.critical_load(x) for x in a])
    delta = p * np.array([theory.compliance(x) for x in a])
    return (np.r_[0.0, delta], np.r_[0.0, p], np.r_[theory.a0, a])


def displacement_control_load(theory, delta, a_max, n=400):
    """LEFM load [N] at load-point displacements *delta* [m] under displacement control: P = delta
    / C(a) at the crack length a that the displacement has grown the crack to from a0 (up to
    *a_max* [m]): the crack passes every length whose critical displacement delta_c(a) it has
    reached, the initiation line before the peak. Where the branch snaps back (an unstable crack,
    as the ELS's short one) the crack jumps at once to the first length whose delta_c is higher
    and the load falls there, as the lattice's limit does (``quasistatic.displacement_control``);
    between the *n* lengths computed, C is linear in delta."""
    a = np.linspace(theory.a0, a_max, n)
    c = np.array([theory.compliance(x) for x in a])
    reached = np.maximum.accumulate(np.array([theory.critical_load(x) for x in a]) * c)
    last = np.r_[reached[1:] > reached[:-1], True]  # the longest crack of each displacement
    delta = np.asarray(delta, float)
    return delta / np.interp(delta, reached[last], c[last], left=c[0])


def propagation_load_at(theory, delta, a_max):
    """LEFM load [N] on the propagation branch at load-point displacements *delta* [m]
    (NaN where the branch does not reach, or before the peak)."""
    d, p, _ = branch(theory, a_max)
    d, p = d[1:], p[1:]
    rising = np.r_[True, np.diff(d) > 0]
    keep = np.logical_and.accumulate(rising)  # stable part: delta grows with a
    return np.interp(delta, d[keep], p[keep], left=np.nan, right=np.nan)
