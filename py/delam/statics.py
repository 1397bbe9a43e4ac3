"""Linear statics of the bonded lattice: the small-displacement limit of what the DEM converges to.

Assembles the stiffness matrix of every intact bond in the scene, held as a ``ParallelBondPhys``
interaction or by a ``ParallelBondEngine`` (6 DOFs per particle: displacement and rotation), with the same kinematics as
``Law2_ScGeom_ParallelBondPhys_Brittle``: normal and shear springs acting on the relative
displacement at the contact point, and for roles with moments bending k_n I and twisting k_s J
springs on the relative rotation. Solving it gives the static response of a quasi-static DEM
run in seconds, so that the calibration can be checked on full-size specimens; ``UpdatedSolver``
solves a sequence of such matrices that differ in a few bonds (a break sequence) on one
factorisation.
"""
import math
from collections import namedtuple

import numpy as np
from scipy.linalg import lu_factor, lu_solve
from scipy.sparse import coo_matrix, diags
from scipy.sparse.linalg import splu, spsolve
from yade import O
from yade.wrapper import ParallelBondEngine

from delam import bondlaw, engines

#: One intact bond: particle ids, ParallelBondRole, normal (1 to 2) and contact point [m] as
#: numpy arrays, particle radii [m].
Bond = namedtuple("Bond", "id1 id2 role normal contact_point r1 r2")


def positions(ids=None):
    """Positions of the bodies [m], N x 3 (row = body id): of every body, or only of those in *ids*
    (the other rows zero)."""
    if ids is None:
        return np.array([tuple(b.state.pos) for b in O.bodies], float).reshape(-1, 3)
    pos = np.zeros((len(O.bodies), 3))
    ids = np.unique(np.asarray(ids, int))
    pos[ids] = [tuple(O.bodies[int(i)].state.pos) for i in ids]
    return pos


def bond_table(pos=None):
    """Every intact bond of the scene (interactions, then bond engines) as a dict of arrays:
    ``id1``, ``id2``, ``roles`` (the distinct ``ParallelBondRole`` objects) and ``role`` (each
    bond's index into them), ``n`` (normal from 1 to 2) and ``cp`` (contact point) [m] as M x 3,
    ``r1``, ``r2`` (particle radii) [m]. *pos*: the bodies' positions (``positions``) if known."""
    pos = positions() if pos is None else pos
    parts = []
    inter = [i for i in O.interactions if getattr(i.phys, "bonded", False)]
    if inter:
        roles, role = _distinct([i.phys.role for i in inter])
        parts.append(_joined(roles, [dict(id1=np.array([i.id1 for i in inter]), id2=np.array([i.id2 for i in inter]),
                                          role=role, n=np.array([tuple(i.geom.normal) for i in inter]),
                                          cp=np.array([tuple(i.geom.contactPoint) for i in inter]),
                                          r1=np.array([i.geom.refR1 for i in inter]),
                                          r2=np.array([i.geom.refR2 for i in inter]))]))
    for e in O.engines:
        if not isinstance(e, ParallelBondEngine):
            continue
        on = np.asarray(e.bonded) == 1
        id1, id2 = np.asarray(e.id1, int)[on], np.asarray(e.id2, int)[on]
        r1, r2 = np.asarray(e.radius1, float)[on], np.asarray(e.radius2, float)[on]
        parts.append(geometric_table(list(e.roles), np.asarray(e.role, int)[on], id1, id2, r1, r2, pos))
    return concatenated(*parts) if parts else _joined([], [])


def geometric_table(roles, role, id1, id2, r1, r2, pos):
    """A ``bond_table`` dict of the bonds between the particles *id1*, *id2* (radii *r1*, *r2* [m])
    with the roles *roles* (``role`` indexes them), their normals and contact points from the
    positions *pos* [m] (N x 3) as ScGeom has them: the contact point from particle 1 by its radius
    less half the overlap."""
    id1, id2 = np.asarray(id1, int), np.asarray(id2, int)
    r1, r2 = np.asarray(r1, float), np.asarray(r2, float)
    d = pos[id2] - pos[id1]
    dist = np.linalg.norm(d, axis=1)
    n = d / dist[:, None]
    cp = pos[id1] + (r1 - 0.5 * (r1 + r2 - dist))[:, None] * n
    return _joined(list(roles), [dict(id1=id1, id2=id2, role=np.asarray(role, int), n=n, cp=cp, r1=r1, r2=r2)])


def concatenated(*tables):
    """The bonds of several ``bond_table`` dicts (or ``interface_bonds`` arrays) in one, in order:
    each array joined, the role lists appended and each table's role indices shifted to them."""
    out, roles = {}, []
    keys = [k for k in tables[0] if k != "roles"]
    for t in tables:
        t = dict(t, role=np.asarray(t["role"], int) + len(roles))
        roles = roles + list(t["roles"])
        for k in keys:
            out.setdefault(k, []).append(np.asarray(t[k]))
    out = {k: np.concatenate(v) for k, v in out.items()}
    out["role"] = out["role"].astype(int)
    out["roles"] = roles
    return out


def _distinct(objects):
    """The distinct objects of the list *objects* by identity, in the order they first appear, and
    each entry's index into them (an int array). The list keeps them alive while their ids are
    compared: each access to a bond's role may wrap it anew, and a freed wrapper's id is reused."""
    distinct, index = [], {}
    for o in objects:
        if id(o) not in index:
            index[id(o)] = len(distinct)
            distinct.append(o)
    return distinct, np.array([index[id(o)] for o in objects], int)


def _joined(roles, parts):
    keys = dict(id1=(0,), id2=(0,), role=(0,), n=(0, 3), cp=(0, 3), r1=(0,), r2=(0,))
    out = {k: (np.concatenate([p[k] for p in parts]) if parts else np.zeros(shape)) for k, shape in keys.items()}
    for k in ("id1", "id2", "role"):
        out[k] = out[k].astype(int)
    out["roles"] = roles
    return out


def selected(table, rows):
    """The rows *rows* (an index or bool array) of a ``bond_table`` dict (or ``interface_bonds``
    arrays), its roles kept."""
    return dict({k: v[rows] for k, v in table.items() if k != "roles"}, roles=table["roles"])


def table_of(bonds):
    """The ``bond_table`` dict of a sequence of ``Bond``."""
    bonds = list(bonds)
    roles, role = _distinct([b.role for b in bonds])
    if not bonds:
        return _joined(roles, [])
    return _joined(roles, [dict(id1=np.array([b.id1 for b in bonds]), id2=np.array([b.id2 for b in bonds]), role=role,
                                n=np.array([np.asarray(b.normal, float) for b in bonds]),
                                cp=np.array([np.asarray(b.contact_point, float) for b in bonds]),
                                r1=np.array([b.r1 for b in bonds], float), r2=np.array([b.r2 for b in bonds], float))])


def bonds_of(table, rows=None):
    """The ``Bond`` tuples of the rows *rows* (all if None) of a ``bond_table`` dict."""
    rows = range(len(table["id1"])) if rows is None else rows
    return [Bond(int(table["id1"][j]), int(table["id2"][j]), table["roles"][table["role"][j]], table["n"][j],
                 table["cp"][j], float(table["r1"][j]), float(table["r2"][j])) for j in rows]


def _skew(v):
    """The cross-product matrices of the rows of *v* (M x 3): M x 3 x 3, skew(v) w = v x w."""
    s = np.zeros(v.shape[:-1] + (3, 3))
    s[..., 0, 1], s[..., 0, 2], s[..., 1, 2] = -v[..., 2], v[..., 1], -v[..., 0]
    s[..., 1, 0], s[..., 2, 0], s[..., 2, 1] = v[..., 2], -v[..., 1], v[..., 0]
    return s


def bond_matrices(table, pos=None):
    """(DOF indices M x 12, stiffness matrices M x 12 x 12 [N/m, N, N m]) of the bonds of a
    ``bond_table`` dict: normal k_n A and shear k_s A springs on the relative displacement at the
    contact point, and for roles with moments bending k_n I and twisting k_s J springs on the
    relative rotation (the law functor's kinematics, linearised)."""
    id1, id2, n, cp = table["id1"], table["id2"], table["n"], table["cp"]
    pos = positions(np.r_[id1, id2]) if pos is None else pos
    m = len(id1)
    eye = np.eye(3)
    nn = n[:, :, None] * n[:, None, :]
    k = np.zeros((m, 12, 12))
    # relative displacement at the contact point: u2 + th2 x b2 - u1 - th1 x b1 = B (u1, th1, u2, th2)
    b = np.zeros((m, 3, 12))
    b[:, :, 0:3], b[:, :, 6:9] = -eye, eye
    b[:, :, 3:6], b[:, :, 9:12] = _skew(cp - pos[id1]), -_skew(cp - pos[id2])
    for role, sel in bondlaw.grouped(table["roles"], table["role"]):
        sec = bondlaw.section(role, table["r1"][sel], table["r2"][sel])
        area = sec["area"][:, None, None]
        spring = role.kn * area * nn[sel] + role.ks * area * (eye - nn[sel])
        k[sel] = np.einsum("mai,maj->mij", b[sel], np.einsum("mab,mbj->maj", spring, b[sel]))
        if role.moments:  # on the relative rotation th2 - th1
            inertia, polar = sec["inertia"][:, None, None], sec["polar"][:, None, None]
            rot = role.kn * inertia * (eye - nn[sel]) + role.ks * polar * nn[sel]
            ks = k[sel]
            ks[:, 3:6, 3:6] += rot
            ks[:, 9:12, 9:12] += rot
            ks[:, 3:6, 9:12] -= rot
            ks[:, 9:12, 3:6] -= rot
            k[sel] = ks
    dofs = np.concatenate([6 * id1[:, None] + np.arange(6), 6 * id2[:, None] + np.arange(6)], axis=1)
    return dofs, k


def assemble(bonds, sign=1.0, pos=None):
    """Sparse 6N x 6N matrix of the *bonds* (a sequence of ``Bond`` or a ``bond_table`` dict), times
    *sign*."""
    table = bonds if isinstance(bonds, dict) else table_of(bonds)
    n_dof = 6 * len(O.bodies)
    if not len(table["id1"]):
        return coo_matrix((n_dof, n_dof)).tocsr()
    dofs, k = bond_matrices(table, pos)
    rows = np.broadcast_to(dofs[:, :, None], k.shape).ravel()
    cols = np.broadcast_to(dofs[:, None, :], k.shape).ravel()
    return coo_matrix((sign * k.ravel(), (rows, cols)), shape=(n_dof, n_dof)).tocsr()


def stiffness_matrix(skip=()):
    """Sparse 6N x 6N stiffness matrix of the intact bonds [N/m, N, N m], leaving out the
    bonds between the particle pairs in *skip*."""
    pos = positions()
    table = bond_table(pos)
    if len(skip):
        skip = np.sort(np.asarray(list(skip), int).reshape(-1, 2), axis=1)
        pairs = np.sort(np.c_[table["id1"], table["id2"]], axis=1)
        n = max(int(pairs.max(initial=0)), int(skip.max())) + 1
        keep = ~np.isin(pairs[:, 0] * n + pairs[:, 1], skip[:, 0] * n + skip[:, 1])
        table = dict(table, **{k: v[keep] for k, v in table.items() if k != "roles"})
    return assemble(table, pos=pos)


def solve(k, held, u, f=None, mechanism=None):
    """Solve K u = f for the free DOFs, with the DOFs *held* (bool array) kept at their values in
    *u*; *f* the applied nodal forces (zero if None). *mechanism*: None, or (dofs, weights) of
    held DOFs that move by u[dofs] + weights q with one more unknown q, free of external force
    along it (a weightless lever linking them). Returns u (the same array, filled in)."""
    free = ~held
    if mechanism is None:
        rhs = -k[free][:, held] @ u[held]
        if f is not None:
            rhs = rhs + f[free]
        u[free] = spsolve(k[free][:, free].tocsc(), rhs)
        return u
    # u = u_p + T x, x = (free DOFs, q): the reduced system T^T K T x = T^T (f - K u_p)
    t = _reduction(held, mechanism, len(u))
    u_p = np.where(held, u, 0.0)
    rhs = -(t.T @ (k @ u_p))
    if f is not None:
        rhs = rhs + t.T @ f
    x = spsolve((t.T @ k @ t).tocsc(), rhs)
    u[:] = u_p + t @ x
    return u


def _reduction(held, mechanism, n_dof):
    """T (n_dof x n) with u = u_p + T x: the free DOFs, and with a *mechanism* (dofs, weights) one
    more column moving those held DOFs by their weights (``solve``)."""
    index = np.flatnonzero(~held)
    n = len(index)
    if mechanism is None:
        return coo_matrix((np.ones(n), (index, np.arange(n))), shape=(n_dof, n)).tocsr()
    dofs, weights = np.asarray(mechanism[0], int), np.asarray(mechanism[1], float)
    if not np.all(held[dofs]):
        raise ValueError("mechanism: its DOFs must be held (they move with q only)")
    return coo_matrix((np.r_[np.ones(n), weights], (np.r_[index, dofs], np.r_[np.arange(n), np.full(len(dofs), n)])),
                      shape=(n_dof, n + 1)).tocsr()


#: How far above the residual of a direct solve on its factorisation (``UpdatedSolver.attainable``)
#: a solution by the identity may end [-]: within a digit of it.
ATTAINABLE = 10.0

#: The factor by which each refinement of ``UpdatedSolver`` must reduce the residual to go on [-].
CONVERGING = 0.5

#: The residual at which ``UpdatedSolver`` takes a refined solution that has stopped converging [-]
#: (how far such solutions' failure indices lie from a direct solve's: doc/benchmarks.md, "The
#: share's break sequence on wide slices").
SUFFICIENT = 1e-10

#: Memory the dense columns Z of ``UpdatedSolver`` may take [bytes]: a few hundred DOFs of a
#: 100,000-DOF lattice, so that a break sequence refactorises every few dozen breaks.
Z_BYTES = 1e9


class UpdatedSolver:
    """``solve`` for a sequence of stiffness matrices that differ from a first one, K0, in a few DOFs
    (the quasi-static break sequence: bonds removed, crack-face springs added), with the same
    *held* DOFs and *mechanism*: K0's reduced matrix A0 is factorised once (SuperLU) and each K =
    K0 + Delta solved by the Woodbury identity on the set S of DOFs where Delta is not zero,
    x = y - Z (1 + D Q^T Z)^-1 D Q^T y with y = A0^-1 r, Z = A0^-1 Q, Q = T^T P_S and D = Delta[S, S]
    (no inverse of D, which a bond's rank-deficient matrix does not have); the columns of Z are kept
    per DOF.

    A lattice's stiffness matrix is ill-conditioned (translations against rotations, beams'
    bending), and the identity loses digits a direct solve keeps. So the unknowns are scaled by
    the diagonal of A0 (each diagonal entry 1), and the solution refined (x += the identity applied
    to r - A x) until its residual |r - A x| / |r| (maximum norms, scaled unknowns; A x as
    A0 x + T^T Delta T x, A0 the matrix factorised: the product K (T x) in the unscaled DOFs
    rounds a near-mechanism's mode of x, which both solutions carry alike, to a residual far above
    a direct solve's, and failed sound solutions) is below
    *rtol* or below ``ATTAINABLE`` times the residual of the direct solve on K0's factorisation
    (``attainable``), at most *refinements* times and while each refinement takes the residual
    under ``CONVERGING`` times the last (the norm of x is not in it, so a near-mechanism's mode in
    x cannot hide it; near a mechanism the identity converges slowly, and one solve per
    refinement is still far cheaper than a factorisation). A
    solution whose refinement stops converging is taken if its residual is below ``SUFFICIENT``
    (on a wide lattice the refinement stops far above a direct solve's residual: a floor set by
    the lattice's conditioning). A direct solve's residual is near the machine's epsilon on a
    small lattice; on a wide one (more DOFs, a wider spread of stiffness) it lies
    above *rtol*, which alone would then reject every identity, as no direct solve could pass it
    either. K becomes the new K0 (a direct solve, refactorised) when that fails (a K near a
    mechanism), when S grows past
    *max_rank* DOFs or the dense Z past ``Z_BYTES``. The columns of Z are kept in one array in the
    order their DOFs first changed, and S is taken in that order (a DOF whose change has gone, its
    rows of D zero, stays in it), so that the identity reads Z as a view, without copying it. The
    result is that of a direct solve to the lattice's conditioning."""

    def __init__(self, held, mechanism=None, max_rank=600, rtol=1e-12, refinements=30):
        self.held, self.mechanism, self.rtol, self.refinements = np.asarray(held, bool), mechanism, rtol, refinements
        self.t = _reduction(self.held, mechanism, len(self.held))
        self.max_rank = max(12, min(max_rank, int(Z_BYTES / 8 / max(self.t.shape[1], 1))))
        self.k0 = None
        self.scaled = False
        self.factorisations = 0  # how many times a K0 was factorised [-]
        self.residual = math.nan  # |r - A x| / |r| of the last solution by the identity [-]
        self.attainable = 0.0  # |r - A x| / |r| of the direct solve on the last factorisation [-]

    def _rebase(self, k):
        self.k0 = k.tocsr(copy=True)
        a = (self.t.T @ self.k0 @ self.t).tocsc()
        if not self.scaled:  # once: the cached columns of Z are in these units
            diag = a.diagonal()
            scale = 1 / np.sqrt(np.where(diag > 0, diag, 1.0))
            self.t = (self.t @ diags(scale)).tocsr()
            a = (diags(scale) @ a @ diags(scale)).tocsc()
            self.scaled = True
        self.a0 = a.tocsr()  # the residual's A0, in the scaled unknowns
        self.lu = splu(a)
        self.z = np.empty((a.shape[0], 0))  # the columns of Z, in the order of zdofs (capacity grows)
        self.zdofs = []  # the DOFs of the columns of Z, in the order they first changed
        self.zcolumn = {}  # DOF -> its column in z
        self.factorisations += 1

    def solve(self, k, u, f=None):
        """``solve(k, held, u, f, mechanism)`` with the solver's held DOFs and mechanism: u (the
        same array, filled in)."""
        k = k.tocsr()
        u_p = np.where(self.held, u, 0.0)
        load = -(k @ u_p) if f is None else f - k @ u_p
        x = self._updated(k, self.t.T @ load) if self.k0 is not None else None
        if x is None:
            try:
                self._rebase(k)
            except RuntimeError:  # singular: solved directly, as it gives it (nan), and the next K starts afresh
                self.k0 = None
                return solve(k, self.held, u, f, self.mechanism)
            rhs = self.t.T @ load
            x = self.lu.solve(rhs)
            self.attainable = self._residual(None, rhs, x)[0]
        u[:] = u_p + self.t @ x
        return u

    def _updated(self, k, rhs):
        """x by the Woodbury identity on K0's factorisation, refined, or None where it does not reach
        *rtol*."""
        delta = (k - self.k0).tocsr()
        delta.eliminate_zeros()
        s = np.flatnonzero(np.diff(delta.indptr))
        s = s[np.diff(self.t.indptr)[s] > 0]  # held DOFs outside the mechanism do not enter A
        new = [d for d in s if d not in self.zcolumn]
        if len(new) + len(self.zdofs) > self.max_rank:  # S is zdofs and new
            return None
        if new:
            m = len(self.zdofs)
            if m + len(new) > self.z.shape[1]:  # room for the next ones too: a copy now and then, not per state
                grown = np.empty((self.z.shape[0], min(self.max_rank, 2 * (m + len(new)))))
                grown[:, :m] = self.z[:, :m]
                self.z = grown
            self.z[:, m:m + len(new)] = self.lu.solve(self.t[new].T.toarray())
            self.zcolumn.update((d, m + i) for i, d in enumerate(new))
            self.zdofs += new
        s = np.array(self.zdofs, int)
        if len(s):
            z = self.z[:, :len(s)]
            qt = self.t[s]
            d = delta[s][:, s].toarray()
            capacitance = lu_factor(np.eye(len(s)) + d @ (qt @ z), check_finite=False)

            def apply(r):
                y = self.lu.solve(r)
                return y - z @ lu_solve(capacitance, d @ (qt @ y), check_finite=False)
        else:
            apply = self.lu.solve
        x, last = apply(rhs), math.inf
        for _ in range(self.refinements + 1):
            if not np.all(np.isfinite(x)):
                return None
            self.residual, res = self._residual(delta, rhs, x)
            if self.residual <= max(self.rtol, ATTAINABLE * self.attainable):
                return x
            if self.residual > CONVERGING * last:  # no longer converging
                return x if self.residual <= SUFFICIENT else None
            last = self.residual
            x = x + apply(res)
        return None

    def _residual(self, delta, rhs, x):
        """(|rhs - A x| / |rhs| in maximum norms, rhs - A x), in the scaled unknowns, for A = T^T (K0 +
        *delta*) T (*delta* None: K0's A0)."""
        ax = self.a0 @ x
        if delta is not None and delta.nnz:
            ax = ax + self.t.T @ (delta @ (self.t @ x))
        res = rhs - ax
        scale = np.abs(rhs).max()
        return (np.abs(res).max() / scale if scale else 0.0), res


def _hold(n_dof, fixed):
    held = np.zeros(n_dof, bool)
    for a in range(6):
        held[6 * np.asarray(fixed, int) + a] = True
    return held


def prescribed_displacement_reaction(fixed, moved, displacement):
    """Static solve with particles *fixed* (all 6 DOFs held) and particles *moved* by the vector
    *displacement* [m]: only its non-zero components are held (as a velocity imposed along one
    axis in the DEM), the other translations and the rotations are free, as for every other particle.

    Returns (reaction force on the moved particles [N] as a 3-vector, displacement field N x 6).
    """
    k = stiffness_matrix()
    held, u = _hold(k.shape[0], fixed), np.zeros(k.shape[0])
    moved = np.asarray(moved, int)
    for a in range(3):
        if displacement[a] != 0:
            held[6 * moved + a] = True
            u[6 * moved + a] = displacement[a]
    force = k @ solve(k, held, u)
    reaction = np.array([force[6 * moved + a].sum() for a in range(3)])
    return reaction, u.reshape(-1, 6)


def load_response(fixed, loaded, total_force):
    """Static solve with particles *fixed* (all 6 DOFs held) and the force vector *total_force* [N]
    shared equally by the particles *loaded*; returns (mean displacement of the loaded particles [m]
    as a 3-vector, displacement field N x 6)."""
    k = stiffness_matrix()
    held, u, f = _hold(k.shape[0], fixed), np.zeros(k.shape[0]), np.zeros(k.shape[0])
    loaded = np.asarray(loaded, int)
    for a in range(3):
        f[6 * loaded + a] = total_force[a] / len(loaded)
    u = solve(k, held, u, f).reshape(-1, 6)
    return u[loaded, :3].mean(axis=0), u


def interface_bonds():
    """The intact interface bonds (``Bond``, roles named primary and softening*) and, as a dict of
    arrays, their ids, normals, contact points [m], radii [m], roles (``roles``, the distinct
    ``ParallelBondRole`` objects, and ``role``, each bond's index into them), bond areas [m^2],
    whether primary, and the arms [m] from each particle's centre to the contact point
    (``interface_response`` takes it)."""
    pos = positions()
    arr = interface_arrays(bond_table(pos), pos)
    return bonds_of(arr), arr


def interface_arrays(table, pos):
    """The interface bonds of the ``bond_table`` dict *table* (roles named primary and
    softening*) as ``interface_bonds`` gives their arrays, with the positions *pos* [m]."""
    names = [r.name for r in table["roles"]]
    interface = np.array([nm.startswith(("primary", "softening")) for nm in names], bool)
    sel = interface[table["role"]] if len(names) else np.zeros(0, bool)
    _, first = np.unique(table["role"][sel], return_index=True)
    used = table["role"][sel][np.sort(first)]  # in the order of their first bond
    remap = np.full(len(names), -1)
    remap[used] = np.arange(len(used))
    arr = {k: v[sel] for k, v in table.items() if k != "roles"}
    arr["roles"], arr["role"] = [table["roles"][k] for k in used], remap[arr["role"]]
    arr["primary"] = np.array([names[k].startswith("primary") for k in used], bool)[arr["role"]] if len(used) \
        else np.zeros(0, bool)
    arr["area"] = np.zeros(len(arr["id1"]))
    for role, sel in bondlaw.grouped(arr["roles"], arr["role"]):
        arr["area"][sel] = bondlaw.section(role, arr["r1"][sel], arr["r2"][sel])["area"]
    arr["arm1"], arr["arm2"] = arr["cp"] - pos[arr["id1"]], arr["cp"] - pos[arr["id2"]]
    return arr


def interface_response(arr, u):
    """The response of the bonds *arr* (``interface_bonds``) to the displacements *u* (N x 6), from
    the relative displacement at their contact points: a dict of arrays ``dn`` (normal opening)
    [m], ``ds`` (sliding) [m] and, from the bond law (``delam.bondlaw.response``), ``GI``, ``GII``
    [J/m^2], ``failureIndex`` (left side of Eq. 10) [-] and ``storedEnergy`` [J]."""
    id1, id2 = arr["id1"], arr["id2"]
    du = u[id2, :3] + np.cross(u[id2, 3:], arr["arm2"]) - u[id1, :3] - np.cross(u[id1, 3:], arr["arm1"])
    dn = np.einsum("ij,ij->i", du, arr["n"])
    ds = np.sqrt(np.maximum(np.einsum("ij,ij->i", du, du) - dn * dn, 0.0))
    out = dict(dn=dn, ds=ds, **{k: np.zeros(len(dn)) for k in ("GI", "GII", "failureIndex", "storedEnergy")})
    for role, sel in bondlaw.grouped(arr["roles"], arr["role"]):
        r1, r2 = arr["r1"][sel], arr["r2"][sel]
        area = arr["area"][sel]
        fn = bondlaw.normal_force(role, dn[sel], r1, r2)
        res = bondlaw.response(role, fn, role.ks * area * ds[sel], r1, r2)
        for key in ("GI", "GII", "failureIndex", "storedEnergy"):
            out[key][sel] = res[key]
    return out


def mass_scale():
    """The translational inertia per global axis as a multiple of each body's mass [-]: the scene's
    ``LatticeIntegrator.massScale`` (selective mass scaling), (1, 1, 1) without one."""
    integrator = engines.integrator(required=False)
    return np.array(tuple(integrator.massScale)) if integrator is not None else np.ones(3)


def dof_masses():
    """(n, 6) array of the bodies' inertia per DOF as the integrator moves them: the mass times
    ``mass_scale`` along x, y, z [kg], the moments of inertia (``State.inertia``) [kg m^2]; zero
    rows for erased ids: the mass matrix of the lattice's frequencies (``highest_frequency``,
    ``gershgorin_step``)."""
    masses = np.zeros((len(O.bodies), 6))
    scale = mass_scale()
    for b in O.bodies:
        masses[b.id, :3] = b.state.mass * scale
        masses[b.id, 3:] = tuple(b.state.inertia)
    return masses


def _scaled(k, mass):
    """M^-1/2 K M^-1/2 over the DOFs the bonds reach and the bodies' inertia moves, and those DOFs."""
    free = np.flatnonzero((k.diagonal() > 0) & (mass > 0))
    scale = diags(1 / np.sqrt(mass[free]))
    return scale @ k[free][:, free] @ scale, free


def gershgorin_step(masses=None, k=None):
    """A lower bound [s] of the critical step 2 / omega_max of leap-frog on the scene's bonded
    lattice: 2 / sqrt(r), r the largest row sum of |M^-1/2 K M^-1/2| (Gershgorin), K the intact
    bonds' stiffness (*k*, ``stiffness_matrix`` if None), M the (n, 6) *masses* (``dof_masses`` if
    None). One sparse product: it compares the steps two mass distributions allow (``delam.dcb``
    scales the presets' step by it under selective mass scaling)."""
    k = stiffness_matrix() if k is None else k
    mass = (dof_masses() if masses is None else np.asarray(masses, float)).ravel()
    a, _ = _scaled(k, mass)
    return float(2 / math.sqrt(abs(a).sum(axis=1).max()))


def highest_frequency():
    """The highest angular frequency omega_max [rad/s] of the scene's bonded lattice: the largest
    eigenvalue of M^-1/2 K M^-1/2 over the DOFs its intact bonds reach (Lanczos, ``eigsh``), K the
    bonds' stiffness matrix (``stiffness_matrix``), M the inertia per DOF as the integrator moves
    the particles (``dof_masses``). Leap-frog without damping is stable for O.dt < 2 / omega_max."""
    from scipy.sparse.linalg import eigsh
    a, _ = _scaled(stiffness_matrix(), dof_masses().ravel())
    return float(np.sqrt(eigsh(a, k=1, which="LA", return_eigenvectors=False, tol=1e-8)[0]))
