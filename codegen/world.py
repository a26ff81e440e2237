"""World-frame recursive dynamics of one arm, symbolically: what stays small past six joints.

Every body inertia is rotated into world axes about the world origin once
(m, h = m c, I_O: 10 numbers), so composites are plain sums and joint i's
composite force F_i = Ic_i S_i is one spatial product; then every pair term is
a 6-element dot product with no transform in between:

    M_ij = S_j . F_i                                         (j <= i)
    g_i  = -S_i . (hc_i x gravity, mc_i gravity)
    Cdq  = RNEA with q'' = 0 on the world twists (Kinematics.twists)
    C_ij = S_i . Y_j                          (i <= j)   Christoffel form,
         = Sdot_j . F_i + S_j . Z_i           (i >  j)   as dynamics.py's C
    (Cv)_i = S_i . sum_{j>=i} Y_j v_j + F_i . sum_{j<i} Sdot_j v_j + Z_i . sum_{j<i} S_j v_j

with Y_j = Ic_j Sdot_j + (D_j + X_j)/2, Z_i = (D_i - X_i)/2, D_m = dIc_m/dt S_m,
X_m = S_m x* hc_m, hc = composite momentum sum I_k v_k and dI/dt = v x* I - I v x
(symmetric; parametrised like an inertia with mass 0: (0, dh/dt, dI_O/dt)).
The derivation: dynamics.py's C_ij = S_i . sum_{k >= max(i,j)} (I_k Sdot_j +
B(I_k, v_k) S_j), B(I, v) u = 1/2 [v x* I u - I (v x u) + u x* I v]; the sums
over k are composites, and for i > j the symmetry of Ic and dIc/dt and
m . (u x* f) = -(u x m) . f move everything onto joint i.

Trade-off against dynamics.py (link frames): a world inertia costs ~45
multiplications per body that link frames fold into constants, but M and C
need no chain of transforms per pair (O(n^2) dot products instead of O(n^2)
transforms for M and O(n^3) for C), so the code grows ~n where it grew n^2..n^3.
"""
from .program import ZERO, crf, imul, nmat, num, nvec, sdot


def _sadd(V, a, b):
    """Sum of two spatial vectors (either may be None = 0)."""
    if a is None:
        return b
    if b is None:
        return a
    return (V.add(a[0], b[0]), V.add(a[1], b[1]))


def _sscale(V, a, s):
    return (V.scale(a[0], s), V.scale(a[1], s))


class WorldDynamics:
    """M, g, Cdq (and, on request, C and Cv) of a Kinematics after twists(), over its Program."""

    def __init__(self, kin, inert=None, comp=None, stop_after_inertia=False, F=None):
        """inert, comp (and F): per-body inertias, composites (and F_i) already computed
        (staged.py), else computed here; stop_after_inertia: only those (staged.py's stage)."""
        self.F = F
        self.k = kin
        V, p, arm, n = kin.V, kin.p, kin.arm, kin.n
        self.V, self.p, self.n = V, p, n
        if inert is None:
            self._inertias()
        else:
            self.inert, self.comp = inert, comp
        if stop_after_inertia:
            return
        self._mass_gravity()
        self.Cdq = self._rnea()

    def _inertias(self):
        kin, V, p, arm = self.k, self.V, self.p, self.k.arm
        nb = len(arm.bodies)
        # per body: world inertia about the origin (m, h = m c, I_O)
        self.inert = []
        for bi, b in enumerate(arm.bodies):
            if bi < kin.first_moving or b.mass == 0.0:
                self.inert.append(None)
                continue
            m = num(b.mass)
            R = kin.bR[bi]
            c = V.add(kin.bp[bi], V.mv(R, nvec(b.com)))
            h = V.scale(c, m)
            IR = V.mm(R, nmat(b.inertia))
            # R I R^T is symmetric: build the upper triangle once
            Iw = [[None] * 3 for _ in range(3)]
            for i in range(3):
                for j in range(i, 3):
                    Iw[i][j] = Iw[j][i] = p.let(sum((IR[i][k] * R[j][k] for k in range(3)), ZERO))
            cc = V.dot(c, c)
            IO = [[None] * 3 for _ in range(3)]
            for i in range(3):
                for j in range(i, 3):
                    IO[i][j] = IO[j][i] = p.let(Iw[i][j] + m * ((cc if i == j else ZERO) - c[i] * c[j]))
            self.inert.append((m, h, IO))
        # composites from the tip, per body
        self.comp = [None] * nb
        acc = None
        for bi in range(nb - 1, -1, -1):
            x = self.inert[bi]
            if x is not None:
                acc = x if acc is None else (p.let(acc[0] + x[0]), V.add(acc[1], x[1]),
                                             [V.add(acc[2][i], x[2][i]) for i in range(3)])
            self.comp[bi] = acc

    def _mass_gravity(self):
        kin, V, p, arm, n = self.k, self.V, self.p, self.k.arm, self.n
        S = kin.S
        # F_i = Ic_i S_i, M_ij = S_j . F_i
        if self.F is None:
            self.F = self.forces()
        M = [[ZERO] * n for _ in range(n)]
        for i in range(n):
            if self.F[i] is None:
                continue
            for j in range(i + 1):
                M[i][j] = M[j][i] = sdot(p, S[j], self.F[i])
        gv = nvec(arm.gravity)
        g = []
        for i in range(n):
            Ic = self.comp[kin.jbody[i]]
            if Ic is None:
                g.append(ZERO)
                continue
            m, h, _ = Ic
            W = (V.cross(h, gv), V.scale(gv, m))
            g.append(p.let(-sdot(p, S[i], W)))
        self.M, self.g = M, g

    def forces(self):
        """F_i = Ic_i S_i (force; None where nothing moves below joint i)."""
        kin = self.k
        return [None if self.comp[kin.jbody[i]] is None else imul(self.V, self.comp[kin.jbody[i]], kin.S[i])
                for i in range(self.n)]

    def _rnea(self):
        """Cdq: world RNEA, q'' = 0, no gravity, body twists Vb and bias accelerations Ab."""
        k, V, p = self.k, self.V, self.p
        nb = len(k.arm.bodies)
        F = None
        Fc = [None] * nb
        for bi in range(nb - 1, -1, -1):
            I = self.inert[bi]
            if I is not None:
                f1 = imul(V, I, k.Ab[bi])
                f2 = crf(V, k.Vb[bi], imul(V, I, k.Vb[bi]))
                F = _sadd(V, F, (V.add(f1[0], f2[0]), V.add(f1[1], f2[1])))
            Fc[bi] = F
        return [ZERO if Fc[k.jbody[i]] is None else sdot(p, k.S[i], Fc[k.jbody[i]]) for i in range(self.n)]

    def _coriolis_parts(self):
        """Per joint Y_j, Z_j (forces) of the module comment; None where nothing moves below."""
        if hasattr(self, "_YZ"):
            return self._YZ
        k, V, p, n = self.k, self.V, self.p, self.n
        nb = len(k.arm.bodies)
        half = num(0.5)
        # per body: momentum I v and dI/dt = (0, w x h + m u, A + A^T - (u h^T + h u^T) + 2 (u.h) E),
        # A = [w]x I_O (the top blocks of v x* I - I v x)
        hc, dIc = [None] * nb, [None] * nb
        acc_h, acc_d = None, None
        for bi in range(nb - 1, -1, -1):
            I = self.inert[bi]
            if I is not None:
                m, h, IO = I
                w, u = k.Vb[bi]
                mom = imul(V, I, k.Vb[bi])
                hd = V.add(V.cross(w, h), V.scale(u, m))
                cols = [V.cross(w, [IO[0][j], IO[1][j], IO[2][j]]) for j in range(3)]   # A[:, j]
                uh = V.dot(u, h)
                Id = [[None] * 3 for _ in range(3)]
                for i in range(3):
                    for j in range(i, 3):
                        e = cols[j][i] + cols[i][j] - u[i] * h[j] - h[i] * u[j]
                        Id[i][j] = Id[j][i] = p.let(e + 2 * uh if i == j else e)
                acc_h = _sadd(V, acc_h, mom)
                acc_d = (hd, Id) if acc_d is None else (V.add(acc_d[0], hd),
                                                        [V.add(acc_d[1][i], Id[i]) for i in range(3)])
            hc[bi], dIc[bi] = acc_h, acc_d
        Y, Z = [None] * n, [None] * n
        for j in range(n):
            bj = k.jbody[j]
            if self.comp[bj] is None:
                continue
            Sj = k.S[j]
            D = imul(V, (ZERO, dIc[bj][0], dIc[bj][1]), Sj)
            X = crf(V, Sj, hc[bj])
            a = imul(V, self.comp[bj], k.Sdot[j])
            Y[j] = tuple([p.let(a[u][i] + half * (D[u][i] + X[u][i])) for i in range(3)] for u in range(2))
            Z[j] = tuple([p.let(half * (D[u][i] - X[u][i])) for i in range(3)] for u in range(2))
        self._YZ = (Y, Z)
        return self._YZ

    def coriolis(self):
        """C (n x n), Christoffel form."""
        k, p, n = self.k, self.p, self.n
        Y, Z = self._coriolis_parts()
        C = [[ZERO] * n for _ in range(n)]
        for j in range(n):
            for i in range(n):
                if i <= j:
                    if Y[j] is not None:
                        C[i][j] = sdot(p, k.S[i], Y[j])
                elif self.F[i] is not None:
                    C[i][j] = p.let(sdot(p, k.Sdot[j], self.F[i]) + sdot(p, k.S[j], Z[i]))
        return C

    def cv(self, v):
        """C(q, dq) v (n), v a list of symbols: O(n) prefix/suffix sums, C never formed."""
        k, V, p, n = self.k, self.V, self.p, self.n
        Y, Z = self._coriolis_parts()
        U = [None] * n
        acc = None
        for j in range(n - 1, -1, -1):
            if Y[j] is not None:
                acc = _sadd(V, acc, _sscale(V, Y[j], v[j]))
            U[j] = acc
        out = []
        P = Q = None     # sum_{j<i} Sdot_j v_j, sum_{j<i} S_j v_j
        for i in range(n):
            e = ZERO
            if U[i] is not None:
                e = sdot(p, k.S[i], U[i])
            if self.F[i] is not None and P is not None:
                e = e + sdot(p, P, self.F[i]) + sdot(p, Q, Z[i])
            out.append(p.let(e))
            P = _sadd(V, P, _sscale(V, k.Sdot[i], v[i]))
            Q = _sadd(V, Q, _sscale(V, k.S[i], v[i]))
        return out

