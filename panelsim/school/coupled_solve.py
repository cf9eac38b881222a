"""The coupled Dirichlet system of a school (docs/method.md §7): cross-body blocks from the
far-field expansion of each body's panels, solved by GMRES preconditioned by each body's own
system (its D's inverse with its Kutta condition by Sherman-Morrison, as bem.solve_doublets).

Unknowns: the doublets of every body, block i = body i. Block row i:
  (D_i + d_ii v_i^T) mu_i + sum_{j != i} (D_ij + d_ij v_j^T) mu_j = rhs_i,
with v_j^T mu_j = mu_{N-1,j} - mu_{0,j} body j's Kutta condition and d_ij the potential of body
j's TE panel at body i's collocation points. The preconditioned operator is the identity plus
the bodies' mutual influence, so GMRES converges in a few iterations; if it does not within
MAX_ITERATIONS the dense system is solved instead (same answer).

Low-rank form (school_kernels.panel_expansion): a well-separated block is D_ij = G_ij V_j^T,
G_ij the (N_i, 2 p_j) powers of R_j / (Z - c_j) at body i's collocation points and V_j body
j's (N_j, 2 p_j) panel coefficients. Every block of one block row shares the vector
g = (V_0^T x_0, ..., V_{M-1}^T x_{M-1}, v_0^T x_0, ..., v_{M-1}^T x_{M-1}), so all cross blocks
and all TE panels of the school are ONE matrix G (sum N_i, sum 2 p_j + M) times g, and the
sources' potentials the same G times the bodies' source moments.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..flow.kernels import influence_matrices
from .kernels import (assemble_school, expansion_coefficients, gmres_expansion,
                             log_distance, pair_ratios, panel_expansion, rigid_placement,
                             school_placement, target_powers)

#: relative truncation error aimed at by the far-field expansion of a body's panels
FAR_FIELD_TOLERANCE = 1e-13
#: the expansion is used only if (body radius about its centroid) / (nearest target distance) is
#: below this (the terms fall as its power); closer, the exact panel kernels
FAR_FIELD_RATIO = 0.7
#: GMRES: relative residual and iteration limit before the dense fallback
GMRES_TOLERANCE = 1e-14
MAX_ITERATIONS = 60


def _centre(bx, bz):
    """Centroid of a closed body's nodes (the last repeats the first) and its radius, m."""
    cx, cz = bx[:-1].mean(), bz[:-1].mean()
    return cx, cz, float(np.sqrt(((bx - cx) ** 2 + (bz - cz) ** 2).max()))


def _terms(q):
    """Expansion terms for a distance ratio q < 1: q^p (1 - q)^-1 < FAR_FIELD_TOLERANCE."""
    return max(1, int(math.ceil(math.log(FAR_FIELD_TOLERANCE * (1.0 - q)) / math.log(q))))


class BodyExpansion:
    """What the coupled system needs of one body for the whole case (body frame).

    A rigid body's panels expanded about its centroid c with lengths scaled by its radius R
    have the coefficients A_n(theta) = w^n A_n(0), w = e^(i angle) the body's rotation
    (school_kernels.panel_expansion). So H_n = A_n(0)^T D^-1 / 2 pi, the expansion of D^-1 x,
    is computed once per case and a step's preconditioned products only rotate it.

    Parameters
    ----------
    bx, bz : (N+1,) body-frame panel nodes, m.
    D_inv : (N, N) inverse of the body's doublet influence D.
    """

    def __init__(self, bx, bz, D_inv):
        self.bx, self.bz = np.asarray(bx, dtype=float), np.asarray(bz, dtype=float)
        self.cx, self.cz, self.R = _centre(self.bx, self.bz)
        self.D_inv = D_inv
        self.p = _terms(FAR_FIELD_RATIO)      # the most terms a pair can ask for
        V = np.empty((self.bx.shape[0] - 1, 2 * self.p))
        panel_expansion(self.bx, self.bz, self.cx, self.cz, self.R, self.p,
                        np.zeros(V.shape[0]), V, np.zeros(2 * self.p))
        self.A = np.ascontiguousarray(V).view(np.complex128)   # (N, p) A_n(0) / 2 pi
        # rows (Re H_1, Im H_1, Re H_2, ...): a slice [:2p] times x is H x viewed as complex
        H = self.A.T @ D_inv
        self.H = np.ascontiguousarray(np.stack([H.real, H.imag], axis=1).reshape(2 * self.p, -1))
        self.kutta_row = D_inv[-1] - D_inv[0]        # v^T D^-1

    def rotation(self, bx, bz):
        """(cx, cz, w) of the placed body with nodes bx, bz, or None if it is not this body
        rigidly moved (then the expansion is recomputed for the step)."""
        cx, cz, w, dev = rigid_placement(bx, bz, self.bx - self.cx, self.bz - self.cz)
        return None if dev > 1e-10 * self.R else (cx, cz, w)


class CoupledSystem:
    """The school's coupled system at one instant, in the form its products need.

    Parameters
    ----------
    D : list of (N_i, N_i) doublet influence of each body on itself (body frame == any frame).
    expansions : list of :class:`BodyExpansion` (one per body, made once per case).
    cx, cz : list of (N_i,) collocation points, m.
    bx, bz : list of (N_i+1,) panel nodes, m.
    sigma : list of (N_i,) source strengths, m/s.
    te : list of (te_x, te_z, tip_x, tip_z), each body's trailing-edge panel, m.
    cache : optional dict kept by the caller between steps: the packed per-case rows of the
        expansions are reused while the numbers of terms do not change.

    Attributes
    ----------
    phi_sources : (sum N_i,) potential of the OTHER bodies' sources at each body's
        collocation points, m^2/s (the body's own is S_i sigma_i).
    d_self : list of (N_i,) the own TE panel's potential at the collocation points.
    """

    def __init__(self, D, expansions, cx, cz, bx, bz, sigma, te, cache=None):
        M = len(D)
        self.M = M
        cache = {} if cache is None else cache
        sizes = [d.shape[0] for d in D]
        self.D = D
        cx_all, cz_all = np.concatenate(cx), np.concatenate(cz)
        bx_all, bz_all = np.concatenate(bx), np.concatenate(bz)
        case = _case_arrays(expansions, sizes, cache)
        self.off = off = case["off"]
        ntot = int(off[-1])
        xc, zc, w, dev, q = rigid_placement_school(bx_all, bz_all, case, cx_all, cz_all)
        exps = list(expansions)
        rigid = bool(np.all(dev <= 1e-10 * case["R"]))
        if not rigid:        # a body not rigidly moved: expanded as placed for this step
            for j in np.flatnonzero(dev > 1e-10 * case["R"]):
                exps[j] = BodyExpansion(bx[j], bz[j], expansions[j].D_inv)
                xc[j], zc[j], w[j] = exps[j].cx, exps[j].cz, 1.0 + 0j
            case = _case_arrays(exps, sizes, {})
            q = pair_ratios(cx_all, cz_all, off, xc, zc, case["R"])
        self.D_inv = [e.D_inv for e in exps]
        # each pair: exact kernels when close, else the expansion of body j with p_j terms
        off_diagonal = ~np.eye(M, dtype=np.bool_)
        expand = (q < FAR_FIELD_RATIO) & off_diagonal
        # body j's terms: those of its largest expanded ratio (_terms grows with q)
        q_max = np.where(expand, q, 0.0).max(axis=0)
        p = [_terms(qj) if qj > 0.0 else 0 for qj in q_max]
        self.p = p
        self.col = np.concatenate([[0], np.cumsum([2 * pj for pj in p])]).astype(np.int64)
        k0 = int(self.col[-1])
        self.k0 = k0
        # per-step buffers, reused while the numbers of terms do not change
        bufs = cache.get("buffers")
        if bufs is None or bufs[0] != (tuple(p), ntot):
            bufs = ((tuple(p), ntot), np.empty((ntot, k0 + M)), np.empty(k0 + M),
                    np.empty(ntot), np.empty(ntot), np.empty(M),
                    np.empty(k0 // 2, dtype=np.complex128), np.empty(k0 // 2, dtype=np.complex128))
            cache["buffers"] = bufs
        G, src, d_self, qv, den, omega, coef = bufs[1:]
        phi = np.zeros(ntot)
        sigma_all = np.concatenate(sigma)
        self.dense = {}
        for i, j in zip(*np.nonzero(off_diagonal & ~expand)):
            S, Dij = influence_matrices(cx[i], cz[i], bx[j], bz[j])
            self.dense[int(i), int(j)] = Dij
            phi[off[i]:off[i + 1]] += S @ sigma[j]
        assemble_school(cx_all, cz_all, off, bx_all, bz_all, case["n_off"], sigma_all,
                        np.array(te, dtype=float), xc, zc, case["R"], w,
                        np.array(p, dtype=np.int64), self.col, expand, case["A"],
                        case["a_off"], case["p_max"], case["D_inv"], case["d_off"], G, phi,
                        src, d_self, qv, den, omega, coef)
        self.phi_sources = phi
        self.G = G
        # the preconditioner: (D_i + d_ii v^T)^-1 = D_i^-1 - q_i v^T D_i^-1 / (1 + v^T q_i)
        self.d_self = [d_self[off[i]:off[i + 1]] for i in range(M)]
        self.q = [qv[off[i]:off[i + 1]] for i in range(M)]
        self.den = [float(d) for d in den]
        # per body: the Sherman-Morrison part of the expansion of P x, packed for
        # school_kernels.expansion_coefficients
        self._h_off = self.col
        key = (tuple(p), tuple(id(e) for e in exps)) if rigid else None
        if key is not None and cache.get("key") == key:
            self._H, self._kutta = cache["H"], cache["kutta"]
        else:
            n_max = max(sizes)
            self._H = np.zeros((k0, n_max))
            self._kutta = np.zeros((M, n_max))
            for j, e in enumerate(exps):
                self._H[self.col[j]:self.col[j + 1], :sizes[j]] = e.H[:2 * p[j]]
                self._kutta[j, :sizes[j]] = e.kutta_row
            if key is not None:
                cache.update(key=key, H=self._H, kutta=self._kutta)
        self._omega, self._b = omega, coef
        self._exp = [(e, omega[self.col[j] // 2:self.col[j] // 2 + p[j]])
                     for j, e in enumerate(exps)]
        self._p = np.array(p, dtype=np.int64)
        self._den = den
        self._qv = qv
        self._d_inv, self._d_off = case["D_inv"], case["d_off"]
        self._g = np.zeros(k0 + M)

    def precondition(self, r):
        """Each body's own system solved: the block-diagonal inverse applied to r."""
        out = np.empty_like(r)
        block_precondition(r, self.off, self._d_inv, self._d_off, self._qv, self._den, out)
        return out

    def preconditioned(self, v):
        """(A P) v = v + (off-diagonal blocks)(P v): the diagonal blocks times their own
        inverse are the identity; the off-diagonal ones need only g(P v), the expansion
        coefficients and Kutta differences of P v, from the per-case H_n rotated."""
        g = self._g
        expansion_coefficients(v, self.off, self._H, self._h_off, self._p, self.col,
                               self._omega, self._b, self._kutta, self._den, g)
        off = self.off
        w = self.G @ g
        w += v
        for (i, j), Dij in self.dense.items():
            w[off[i]:off[i + 1]] += Dij @ self.precondition_block(j, v[off[j]:off[j + 1]])
        return w

    def precondition_block(self, j, r):
        """Body j's own system solved for r."""
        y = self.D_inv[j] @ r
        return y - self.q[j] * ((y[-1] - y[0]) / self.den[j])

    def matrix(self):
        """The whole (sum N_i)^2 operator as a dense array (the fallback, and for tests)."""
        off, M = self.off, self.M
        n = int(off[-1])
        Vfull = np.zeros((n, self.G.shape[1]))
        for j, (e, omega) in enumerate(self._exp):
            A = e.A[:, :self.p[j]] * omega          # this step's A_n / 2 pi
            Vfull[off[j]:off[j + 1], self.col[j]:self.col[j + 1]] = A.view(np.float64)
            Vfull[off[j + 1] - 1, self.k0 + j] += 1.0
            Vfull[off[j], self.k0 + j] -= 1.0
        A = self.G @ Vfull.T
        for i in range(M):
            blk = slice(off[i], off[i + 1])
            A[blk, blk] += self.D[i]
            A[blk, off[i + 1] - 1] += self.d_self[i]
            A[blk, off[i]] -= self.d_self[i]
        for (i, j), Dij in self.dense.items():
            A[off[i]:off[i + 1], off[j]:off[j + 1]] += Dij
        return A

    def solve(self, rhs):
        """Doublets of every body (list of (N_i,)) for the stacked right-hand sides."""
        b = np.concatenate(rhs)
        if self.dense:
            y = _gmres(self.preconditioned, b)
        else:    # the same iteration compiled (school_kernels.gmres_expansion)
            y, ok = gmres_expansion(b, self.G, self.off, self._H, self._h_off, self._p,
                                    self.col, self._omega, self._b, self._kutta, self._den,
                                    GMRES_TOLERANCE, MAX_ITERATIONS)
            y = y if ok else None
        if y is None:
            x = np.linalg.solve(self.matrix(), b)
        else:
            x = self.precondition(y)
        return [x[self.off[i]:self.off[i + 1]].copy() for i in range(self.M)]



@njit(cache=True)
def block_precondition(r, off, D_inv, d_off, q, den, out):
    """out = P r, every body's own system with its Kutta condition solved
    (:meth:`CoupledSystem.precondition`, one call): y_i = D_i^-1 r_i, then the
    Sherman-Morrison correction y_i - q_i (y_N - y_1) / den_i. D_inv: flat inverses, body i's
    (N_i, N_i) at d_off[i] (_case_arrays)."""
    for i in range(off.shape[0] - 1):
        a, b = off[i], off[i + 1]
        n = b - a
        y = np.dot(D_inv[d_off[i]:d_off[i] + n * n].reshape((n, n)), r[a:b])
        c = (y[n - 1] - y[0]) / den[i]
        for k in range(n):
            out[a + k] = y[k] - q[a + k] * c


def _case_arrays(expansions, sizes, cache):
    """The bodies' per-case arrays stacked for school_kernels.assemble_school (cached by the
    expansions' identities)."""
    key = tuple(id(e) for e in expansions)
    arr = cache.get("case")
    if arr is not None and arr["key"] == key:
        return arr
    p_max = max(e.p for e in expansions)
    A = [np.pad(e.A, ((0, 0), (0, p_max - e.A.shape[1]))).ravel() for e in expansions]
    arr = dict(key=key, off=_offsets(sizes), n_off=_offsets([e.bx.shape[0] for e in expansions]),
               rx0=np.concatenate([e.bx - e.cx for e in expansions]),
               rz0=np.concatenate([e.bz - e.cz for e in expansions]),
               R=np.array([e.R for e in expansions]), p_max=p_max, A=np.concatenate(A),
               a_off=_offsets([a.shape[0] for a in A]),
               D_inv=np.concatenate([np.ascontiguousarray(e.D_inv).ravel() for e in expansions]),
               d_off=_offsets([n * n for n in sizes]))
    cache["case"] = arr
    return arr


def _offsets(sizes):
    return np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)


def rigid_placement_school(bx, bz, case, cx, cz):
    """school_kernels.school_placement with the per-case arrays of :func:`_case_arrays`."""
    return school_placement(bx, bz, case["n_off"], case["rx0"], case["rz0"], case["R"], cx, cz,
                            case["off"])

def cross_influence(cx, cz, bx, bz, sigma):
    """D_ij (dense) and the source potential S_ij sigma of a body's panels (nodes bx, bz) at
    another body's collocation points (the expansion when well separated, exact kernels
    otherwise), as the coupled system uses them."""
    xc, zc, R = _centre(bx, bz)
    q = R / np.sqrt(((cx - xc) ** 2 + (cz - zc) ** 2).min())
    if q >= FAR_FIELD_RATIO:
        S, D = influence_matrices(cx, cz, bx, bz)
        return D, S @ sigma
    p = _terms(q)
    V = np.empty((bx.shape[0] - 1, 2 * p))
    src = np.zeros(2 * p)
    total = panel_expansion(bx, bz, xc, zc, R, p, sigma, V, src)
    G = np.zeros((cx.shape[0], 2 * p))
    target_powers(cx, cz, xc, zc, R, p, G, 0, 0)
    phi = G @ src
    log_distance(cx, cz, xc, zc, total, phi, 0)
    return G @ V.T, phi


def _gmres(operator, b):
    """GMRES (Saad & Schultz 1986) with Givens rotations for
    operator(y) = b, the operator being the right-preconditioned A P; y (x = P y), or None if it
    does not reach GMRES_TOLERANCE in MAX_ITERATIONS."""
    beta = float(np.linalg.norm(b))
    if beta == 0.0:
        return np.zeros_like(b)
    m = MAX_ITERATIONS
    V = np.empty((m + 1, b.shape[0]))
    H = np.zeros((m + 1, m))
    cs, sn = np.zeros(m), np.zeros(m)
    g = np.zeros(m + 1)
    g[0] = beta
    V[0] = b / beta
    for k in range(m):
        w = operator(V[k])
        # classical Gram-Schmidt twice (as stable as modified GS, Giraud et al. 2005), in
        # matrix-vector products
        Vk = V[:k + 1]
        h = Vk @ w
        w -= h @ Vk
        h2 = Vk @ w
        w -= h2 @ Vk
        H[:k + 1, k] = h + h2
        nrm = float(np.linalg.norm(w))
        H[k + 1, k] = nrm
        for i in range(k):       # the previous rotations on the new column
            h = cs[i] * H[i, k] + sn[i] * H[i + 1, k]
            H[i + 1, k] = -sn[i] * H[i, k] + cs[i] * H[i + 1, k]
            H[i, k] = h
        r = math.hypot(H[k, k], H[k + 1, k])
        cs[k], sn[k] = H[k, k] / r, H[k + 1, k] / r
        H[k, k], H[k + 1, k] = r, 0.0
        g[k + 1] = -sn[k] * g[k]
        g[k] = cs[k] * g[k]
        if abs(g[k + 1]) < GMRES_TOLERANCE * beta or nrm == 0.0:
            y = np.linalg.solve(np.triu(H[:k + 1, :k + 1]), g[:k + 1])
            return y @ V[:k + 1]
        V[k + 1] = w / nrm
    return None
