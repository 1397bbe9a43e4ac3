"""Ply packing generator: two arms of hexagonal representative layers and their interface.

Coordinates: x along the fibres from the loaded end (x = 0) to x = length, y across
the width, z through the thickness from the bottom face; the delamination plane is
z = arm thickness. Lengths in m, moduli in Pa, stiffness per unit area in Pa/m,
fracture energies in J/m^2.
"""
import math
from dataclasses import dataclass, field

import numpy as np
from yade import O
from yade.wrapper import LatticeBuilder, ParallelBondMat, ParallelBondRole

from delam import bondlaw, engines, split
from delam.calibration import check_non_negative, check_positive, ply_stiffness

SQRT3 = math.sqrt(3.0)
#: groupMask bits: every particle, lower arm, upper arm; named groups take the next bits.
MASK_ALL, MASK_LOWER, MASK_UPPER = 1, 2, 4
#: ParallelBondRole.id of each role (break records store these).
ROLE_IDS = {"fibre": 1, "matrix": 2, "thickness": 3, "primary": 4, "softening": 5}
INTERFACE_MODELS = ("one-bond", "seven-bond")


@dataclass(frozen=True)
class Ply:
    """Elastic constants of the unidirectional ply: E1 (fibre), E2 = E3, G12 = G13 [Pa], density [kg/m^3]."""
    E1: float = 130e9
    E2: float = 6.5e9
    G12: float = 2.7e9
    density: float = 1550.0


@dataclass(frozen=True)
class Interface:
    """Interlaminar interface.

    *model*: ``one-bond`` (each particle bonded to its mirror) or ``seven-bond`` (to its mirror,
    the primary bond, and to the mirror's in-plane neighbours, the softening bonds).
    *kn*, *ks*: stiffness per unit area of every interface bond [Pa/m] (*ks* defaults to *kn*).
    *GIc*, *GIIc*: fracture energies of the interface [J/m^2] (*GIIc* defaults to *GIc*).
    *A*, *B*: power law G_1 = A (L_i/L_1)^B G_i of the seven-bond energy split (Eq. 12).
    *split*: ``energy`` (default) gives the softening bonds the fracture energies for which pure
    opening and pure sliding release 6 G_i per particle (``delam.split.corrected``); ``paper``
    gives them G_i itself (Eqs. 11-12 as published).
    *friction*: Coulomb friction coefficient of crack faces that touch after their bonds broke
    (and over the pre-crack) [-].
    *criterion*, *alpha*, *eta*: the interface bonds' mixed-mode criterion
    (``ParallelBondRole.criterion``: ``linear``, Eq. 10; ``power`` with exponent *alpha*; ``BK``
    with exponent *eta*) [-].
    """
    model: str = "seven-bond"
    kn: float = 1.2e12
    ks: float = None
    GIc: float = 643.0
    GIIc: float = None
    A: float = 4.0
    B: float = 8.0
    split: str = "energy"
    friction: float = 0.3
    criterion: str = "linear"
    alpha: float = 1.0
    eta: float = 1.0


CRITERIA = ("linear", "power", "BK")


@dataclass
class Laminate:
    """What ``generate`` built: particle diameter d [m], particles per row nx, rows ny, layers per
    arm, particle ids, groups (index arrays) and their groupMask bits, bond roles and counts, the
    particle pairs of the breakable roles' bonds (``breakable_pairs``: role name -> M x 2 ids, to
    tell a broken bond's role), the ply's bond stiffnesses (``delam.calibration.PlyStiffness``)
    and the bond law's InteractionLoop, Ip2 and Law2 functors."""
    d: float
    nx: int
    ny: int
    layers: int
    ids: np.ndarray = None
    groups: dict = field(default_factory=dict)
    masks: dict = field(default_factory=dict)
    roles: dict = field(default_factory=dict)
    bond_counts: dict = field(default_factory=dict)
    breakable_pairs: dict = field(default_factory=dict)
    stiffness: object = None
    loop: object = None
    ip2: object = None
    law: object = None

    @property
    def n_particles(self):
        """Number of particles."""
        return len(self.ids)

    @property
    def n_bonds(self):
        """Number of bonds of all roles."""
        return sum(self.bond_counts.values())




def grid_size(length, width, d):
    """(nx, ny): particles per row and rows per layer for a specimen of *length* x *width* [m]."""
    return int(round(length / d)), int(math.floor((width - d) / (SQRT3 / 2 * d) + 1e-9)) + 1


def _grid(nx, ny, nz):
    return np.arange(nx * ny * nz).reshape(nz, ny, nx)


def _in_plane_pairs(idx):
    """Undirected in-plane neighbour pairs of a (ny, nx) index array: fibre pairs and matrix pairs."""
    fibre = np.stack([idx[:, :-1].ravel(), idx[:, 1:].ravel()], 1)
    matrix = []
    for j in range(idx.shape[0] - 1):
        a, b = idx[j], idx[j + 1]
        matrix.append(np.stack([a, b], 1))          # partner straight up the next row
        if j % 2 == 0:                              # even rows: the next row is shifted +d/2
            matrix.append(np.stack([a[1:], b[:-1]], 1))
        else:
            matrix.append(np.stack([a[:-1], b[1:]], 1))
    matrix = np.concatenate(matrix) if matrix else np.zeros((0, 2), int)
    return fibre, matrix


def check_criterion(criterion, alpha, eta, prefix=""):
    """Raise ValueError naming the parameter (after *prefix*) unless *criterion* is one of
    ``CRITERIA`` and its exponents *alpha*, *eta* are finite and > 0."""
    if criterion not in CRITERIA:
        raise ValueError(f"{prefix}criterion must be one of {CRITERIA}, got {criterion!r}")
    check_positive(prefix + "alpha", alpha)
    check_positive(prefix + "eta", eta)


def _check_inputs(length, width, arm_thickness, layers, a0, ply, interface):
    for name, value in (("length", length), ("width", width), ("arm_thickness", arm_thickness)):
        check_positive(name, value)
    if not isinstance(layers, (int, np.integer)) or layers < 1:
        raise ValueError(f"layers must be an integer >= 1, got {layers!r}")
    if not (isinstance(a0, (int, float)) and math.isfinite(a0) and 0 <= a0 < length):
        raise ValueError(f"a0 must lie in [0, length) = [0, {length}), got {a0!r}")
    d = arm_thickness / layers
    if width < d or length < 2 * d:
        raise ValueError(f"width ({width}) and length ({length}) must hold at least one row of particles "
                         f"of diameter d = arm_thickness / layers = {d}")
    for name in ("E1", "E2", "G12", "density"):
        check_positive(f"ply.{name}", getattr(ply, name))
    if interface.model not in INTERFACE_MODELS:
        raise ValueError(f"interface.model must be one of {INTERFACE_MODELS}, got {interface.model!r}")
    check_positive("interface.kn", interface.kn)
    check_positive("interface.GIc", interface.GIc)
    for name in ("ks", "GIIc"):
        if getattr(interface, name) is not None:
            check_positive(f"interface.{name}", getattr(interface, name))
    check_positive("interface.A", interface.A)
    if not math.isfinite(interface.B):
        raise ValueError(f"interface.B must be finite, got {interface.B!r}")
    if interface.split not in ("energy", "paper"):
        raise ValueError(f"interface.split must be 'energy' or 'paper', got {interface.split!r}")
    check_non_negative("interface.friction", interface.friction)
    check_criterion(interface.criterion, interface.alpha, interface.eta, prefix="interface.")
    return d


def generate(length, width, arm_thickness, layers=3, a0=0.0, ply=Ply(), interface=Interface(),
             groups=None, interlayer_stiffness=None, arms=2):
    """Build the laminate in the current (empty) scene and return a ``Laminate``.

    Particles of diameter d = arm_thickness / layers sit in 2*layers hexagonal layers; layer k
    at z = (k + 1/2) d, rows at y spacing d sqrt(3)/2 centred in the width, row j at
    x = d/4 + i d + (j mod 2) d/2 (i = 0 .. nx-1, nx = round(length/d)), so that each particle
    of the upper arm's lowest layer sits on its mirror in the lower arm's top layer.

    Bonds: ``fibre`` (along x), ``matrix`` (the other in-plane neighbours), ``thickness``
    (matrix bonds through the thickness inside an arm), and across the delamination plane
    ``primary`` (to the mirror) and, for the seven-bond model, ``softening`` (to the mirror's
    in-plane neighbours, length sqrt(2) d). No interface bond with an end over the pre-crack
    (x < *a0*) is made.

    Intra-ply stiffnesses follow from *ply* (``delam.calibration``), for the volume each particle
    represents (length/nx x width/ny x d), and the particle density is scaled so that each
    particle carries that volume's mass. *interlayer_stiffness* [Pa/m], if given, sets the
    thickness bonds' k_n = k_s directly with bond radius multiplier 1 (the paper's calibration).

    Interface bonds have a bond radius multiplier that makes the bond area equal to the
    interface area per particle, so that *interface.kn* and the fracture energies act per unit
    area of interface. Seven-bond: a lower particle away from the edges has 6 softening bonds
    and G_c = G_1 + 6 G_i (Eqs. 11-12, mode I and mode II alike). A particle at an edge of the
    specimen has m < 6; its softening bonds then take G_i' = 6 G_i / m, so that every
    particle's share of interface still releases G_c per unit area while the primary bonds
    stay uniform. At the pre-crack front the bonds that would span the pre-crack are crack,
    not a missing share: the front's remaining softening bonds keep the regular value. With
    ``interface.split = 'energy'`` (default) G_i are the corrected softening energies of
    ``delam.split.corrected``.

    *groups*: ``{name: (xmin, xmax, arm)}`` with arm ``'lower'``, ``'upper'`` or ``'both'``;
    particles with xmin <= x <= xmax in that arm form the group (index array in
    ``Laminate.groups[name]``, groupMask bit in ``Laminate.masks[name]``).

    *arms* = 1 builds the lower arm alone (a plain ply stack, e.g. the calibration cantilever);
    no interface is made then.

    The scene's engines are ``delam.engines.install(Laminate.loop)``: bonds as interactions, no
    damping; a test sets its own (damping, bond engine, collider, runners) with ``install``.
    """
    if len(O.bodies):
        raise ValueError("generate needs an empty scene (O.reset() first)")
    d = _check_inputs(length, width, arm_thickness, layers, a0, ply, interface)
    if arms not in (1, 2):
        raise ValueError(f"arms must be 1 or 2, got {arms!r}")
    groups = groups or {}
    for name, spec in groups.items():
        if len(spec) != 3 or spec[2] not in ("lower", "upper", "both") or not spec[0] <= spec[1]:
            raise ValueError(f"groups[{name!r}] must be (xmin, xmax, 'lower'|'upper'|'both'), got {spec!r}")
    if interlayer_stiffness is not None:
        check_positive("interlayer_stiffness", interlayer_stiffness)

    row = SQRT3 / 2 * d
    nx, ny = grid_size(length, width, d)
    nz = arms * layers
    idx = _grid(nx, ny, nz)
    kk, jj, ii = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
    x = d / 4 + ii * d + (jj % 2) * d / 2
    y = (width - (ny - 1) * row) / 2 + jj * row
    z = (kk + 0.5) * d
    pos = np.stack([x.ravel(), y.ravel(), z.ravel()], 1)
    upper = (kk.ravel() >= layers)

    # Masks and groups.
    masks = np.where(upper, MASK_ALL | MASK_UPPER, MASK_ALL | MASK_LOWER)
    lam = Laminate(d=d, nx=nx, ny=ny, layers=layers)
    lam.masks = {"lower": MASK_LOWER, "upper": MASK_UPPER}
    for bit, (name, (xmin, xmax, arm)) in enumerate(groups.items()):
        sel = (pos[:, 0] >= xmin) & (pos[:, 0] <= xmax)
        if arm != "both":
            sel &= upper if arm == "upper" else ~upper
        lam.masks[name] = 8 << bit
        masks[sel] |= lam.masks[name]
        lam.groups[name] = np.nonzero(sel)[0]
    lam.groups["lower"], lam.groups["upper"] = np.nonzero(~upper)[0], np.nonzero(upper)[0]

    # Volume each particle stands for, and the stiffnesses that give the ply's moduli.
    volume = (length / nx) * (width / ny) * d
    stiff = ply_stiffness(ply.E1, ply.E2, ply.G12, d, volume_per_area=volume / d ** 2)
    lam.stiffness = stiff
    r = d / 2
    mat = O.materials[O.materials.append(ParallelBondMat(young=ply.E2, poisson=0.3,
                                                         frictionAngle=math.atan(interface.friction),
                                                         density=ply.density * volume / (math.pi * d ** 3 / 6),
                                                         label="ply"))]
    lam.loop, lam.ip2, lam.law = engines.bond_loop(moments=True)
    engines.install(lam.loop)  # LatticeBuilder makes the bonds with this loop's functors

    def role(name, k_n, k_s, multiplier=1.0, moments=False, GIc=math.inf, GIIc=math.inf, label=None):
        """ParallelBondRole from per-bond stiffnesses k_n, k_s [N/m]; unbreakable without energies."""
        area = bond_area(multiplier, r)
        breakable = math.isfinite(GIc) or math.isfinite(GIIc)
        mixed = dict(criterion=interface.criterion, alpha=interface.alpha, eta=interface.eta) if breakable else {}
        return ParallelBondRole(name=label or name, id=ROLE_IDS[name], kn=k_n / area, ks=k_s / area,
                                GIc=GIc, GIIc=GIIc, breakable=breakable, radiusMultiplier=multiplier,
                                moments=moments, **mixed)

    if interlayer_stiffness is None:
        thickness_role = role("thickness", stiff.thickness_n, stiff.thickness_s)
    else:
        area = bond_area(1.0, r)
        thickness_role = role("thickness", interlayer_stiffness * area, interlayer_stiffness * area)
    lam.roles = {"fibre": role("fibre", stiff.fibre_n, stiff.fibre_s, stiff.fibre_radius_multiplier, moments=True),
                 "matrix": role("matrix", stiff.matrix_n, stiff.matrix_s),
                 "thickness": thickness_role}

    # Intra-ply bonds, layer by layer.
    bonds = {"fibre": [], "matrix": [], "thickness": []}
    for k in range(nz):
        fibre, matrix = _in_plane_pairs(idx[k])
        bonds["fibre"].append(fibre)
        bonds["matrix"].append(matrix)
    for k in [k for k in range(nz - 1) if k != layers - 1]:
        bonds["thickness"].append(np.stack([idx[k].ravel(), idx[k + 1].ravel()], 1))
    bonds = {name: np.concatenate(v) if v else np.zeros((0, 2), int) for name, v in bonds.items()}

    # Interface bonds across z = arm_thickness, none over the pre-crack.
    if arms == 1:
        return _create(lam, pos, masks, r, mat, bonds)
    low, up = idx[layers - 1], idx[layers]
    ks = interface.ks if interface.ks is not None else interface.kn
    gIIc = interface.GIIc if interface.GIIc is not None else interface.GIc
    a_p = volume / d                       # interface area per particle
    mult = math.sqrt(a_p / bond_area(1.0, r))  # the bond area scales with the multiplier squared
    primary = np.stack([low.ravel(), up.ravel()], 1)
    primary = primary[pos[primary[:, 0], 0] >= a0]
    if interface.model == "one-bond":
        lam.roles["primary"] = role("primary", interface.kn * a_p, ks * a_p, mult, GIc=interface.GIc, GIIc=gIIc)
        bonds["primary"] = primary
    else:
        if interface.split == "paper":
            g1, gi = split.paper(interface.GIc, interface.A, interface.B)
            g1s, gis = split.paper(gIIc, interface.A, interface.B)
        else:
            g1, g1s, gi, gis = split.corrected(interface.GIc, gIIc, interface.A, interface.B, interface.kn, ks)
        lam.roles["primary"] = role("primary", interface.kn * a_p, ks * a_p, mult, GIc=g1, GIIc=g1s)
        lf, lm = _in_plane_pairs(low)
        uf, um = _in_plane_pairs(up)
        lower_pairs = np.concatenate([lf, lm])
        upper_pairs = np.concatenate([uf, um])
        soft = np.concatenate([np.stack([lower_pairs[:, 0], upper_pairs[:, 1]], 1),
                               np.stack([lower_pairs[:, 1], upper_pairs[:, 0]], 1)])
        # A cell at the specimen's edge has m < 6 softening bonds and gives each 6/m of its
        # share, so that its area still releases G_c. Counted before the pre-crack is cut: the
        # bonds a front cell loses to it span the crack, whose area releases nothing.
        count = np.bincount(soft[:, 0], minlength=len(pos))[soft[:, 0]]
        intact = np.minimum(pos[soft[:, 0], 0], pos[soft[:, 1], 0]) >= a0
        soft, count = soft[intact], count[intact]
        for m in np.unique(count):
            name = "softening" if m == 6 else f"softening{m}"
            lam.roles[name] = role("softening", interface.kn * a_p, ks * a_p, mult, GIc=6 * gi / m,
                                   GIIc=6 * gis / m, label=name)
            bonds[name] = soft[count == m]
        bonds["primary"] = primary

    return _create(lam, pos, masks, r, mat, bonds)


def _create(lam, pos, masks, radius, mat, bonds):
    """Spheres and bonds into the scene, in C++."""
    builder = LatticeBuilder()
    first = builder.addSpheres(pos.ravel().tolist(), radius, mat, masks.tolist())
    lam.ids = np.arange(first, first + len(pos))
    for name, pairs in bonds.items():
        builder.addBonds((pairs[:, 0] + first).tolist(), (pairs[:, 1] + first).tolist(), lam.roles[name])
        lam.bond_counts[name] = len(pairs)
        if lam.roles[name].breakable:
            lam.breakable_pairs[name] = pairs + first
    return lam


def bond_area(multiplier, r):
    """Area [m^2] of a bond with radius multiplier *multiplier* between particles of radius *r* [m]
    (``ParallelBondRole.section``)."""
    return float(bondlaw.section(ParallelBondRole(radiusMultiplier=multiplier), r, r)["area"][0])


def stable_dt(lam, safety=0.6):
    """A time step [s] below the critical one of the lattice: *safety* x sqrt(m / k) over
    translation and rotation, k the sum of the bond stiffnesses a particle can have. By
    Gershgorin's bound the highest frequency is at most sqrt(2 k / m), so the critical step
    2/omega_max is at least sqrt(2 m / k): the default step is 0.6/sqrt(2) = 42% of that bound."""
    b = O.bodies[int(lam.ids[0])]
    m, inertia, r = b.state.mass, b.state.inertia[0], b.shape.radius
    k_t, k_r = 0.0, 0.0
    per_particle = {"fibre": 2, "matrix": 4, "thickness": 2}
    for name, role in lam.roles.items():
        n = per_particle.get(name, 7 if name != "primary" else 1)
        sec = bondlaw.section(role, r, r)
        area = sec["area"][0]
        k_t += n * max(role.kn, role.ks) * area
        k_r += n * role.ks * area * r * r
        if role.moments:
            k_r += n * role.kn * sec["inertia"][0]
    return safety * min(math.sqrt(m / k_t), math.sqrt(inertia / k_r))
