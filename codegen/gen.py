"""Symbolic recursive algorithms on the IR -> a straight-line program.

The algorithms run once, symbolically, with every model constant folded in,
on inputs c_i = cos(q_i - ref_i), s_i = sin(q_i - ref_i), dq_i:
- world frame: forward kinematics in mj_kinematics' order, geometric
  Jacobians of every frame and their time derivatives (joint axes, anchors
  and the twists just before each joint);
- link frames (one per joint, origin at its anchor, so joint axes and
  inertias are numeric constants and DH-like geometry folds away): the
  composite-rigid-body algorithm for M, subtree first moments for g,
  recursive Newton-Euler (q'' = 0, no gravity) for C(q,dq)dq, and the
  Christoffel-consistent factorisation C = sum_b J_b^T (I_b dJ_b + B(I_b, v_b) J_b)
  with B = 1/2 [v x* I - I v x + (I v) xbar*], so that B + B^T = dI/dt,
  C dq = Cdq and dM/dt = C + C^T.
(World-frame M_world, g_world, Cdq_world are kept as an independent
cross-check; they are not emitted.)

Trade-off: instead of building whole-matrix expressions and running CSE on
them (which explodes), every non-trivial intermediate becomes a named
temporary (`Program.let`, hash-consed, so equal expressions share one
temporary). Numbers, symbols and number*symbol stay inline, so exact zeros
and constants still fold through (g of a planar arm is the constant 0), and
c_k^2 + s_k^2 is folded to 1 inside small sums. Per emitted function, only
the temporaries its outputs need are kept.
"""
import numpy as np

from . import symbolic as sym
from .errors import ModelError
from .rotations import quat2mat

ZERO = sym.Integer(0)
ONE = sym.Integer(1)


def num(v):
    """A float as a symengine number; exact 0 / +-1 become integers."""
    v = float(v)
    if v == 0.0:
        return ZERO
    if v == 1.0:
        return ONE
    if v == -1.0:
        return sym.Integer(-1)
    return sym.Float(v)


def snapf(x, tol=1e-14):
    """Round constants within `tol` of 0 or +-1 to exactly that, so that e.g. a
    90-degree rotation's 6e-17 entries fold away (an error far below MuJoCo's own)."""
    for v in (0.0, 1.0, -1.0):
        if abs(x - v) < tol:
            return v
    return x


def iszero(e):
    return e.is_Number and float(e) == 0.0


class Program:
    """An ordered list of temporaries t_k = expr (inputs are q_i, dq_i symbols)."""

    def __init__(self):
        self.defs = []          # [(symbol, expr)]
        self.index = {}         # symbol -> position in defs
        self.memo = {}          # expr -> symbol
        self.trig = {}          # s_k symbol -> c_k symbol

    def let(self, e):
        if self.trig and isinstance(e, sym.Add):
            e = self.pythagoras(e)
        if e.is_Number:
            return num(float(e))
        if e.is_Symbol:
            return e
        if isinstance(e, sym.Mul) and len(e.args) == 2 and e.args[0].is_Number and e.args[1].is_Symbol:
            return e
        s = self.memo.get(e)
        if s is None:
            s = sym.Symbol("t%d" % len(self.defs))
            self.index[s] = len(self.defs)
            self.defs.append((s, e))
            self.memo[e] = s
        return s

    def pythagoras(self, e):
        """Replace s_k^2 by 1 - c_k^2 inside a small sum, expanded, when that
        cancels terms (c^2 + s^2 = 1 is invisible to plain term collection)."""
        subs = {}
        for a in e.args:
            for f in (a.args if isinstance(a, sym.Mul) else (a,)):
                if isinstance(f, sym.Pow) and f.args[1] == 2 and f.args[0] in self.trig:
                    c = self.trig[f.args[0]]
                    subs[f] = 1 - c * c
        if not subs:
            return e
        e2 = sym.expand(e.subs(subs))
        return e2 if len(e2.args) < len(e.args) or e2.is_Number or e2.is_Symbol else e

    def named(self, name, e):
        """A temporary with a fixed name (trig inputs), never inlined."""
        s = self.memo.get(e)
        if s is None:
            s = sym.Symbol(name)
            self.index[s] = len(self.defs)
            self.defs.append((s, e))
            self.memo[e] = s
        return s

    def needed(self, exprs, exclude=()):
        """Sorted def indices needed by exprs, minus those in `exclude` (a set of indices)."""
        seen = set()
        stack = []
        for e in exprs:
            stack.extend(e.free_symbols)
        while stack:
            s = stack.pop()
            i = self.index.get(s)
            if i is None or i in seen:
                continue
            seen.add(i)
            stack.extend(self.defs[i][1].free_symbols)
        return sorted(seen - set(exclude))


# ---- vector helpers (lists of expressions), every result let()-bound

class VOps:
    def __init__(self, prog):
        self.p = prog

    def L(self, v):
        return [self.p.let(x) for x in v]

    def add(self, a, b):
        return self.L([x + y for x, y in zip(a, b)])

    def sub(self, a, b):
        return self.L([x - y for x, y in zip(a, b)])

    def scale(self, a, s):
        return self.L([x * s for x in a])

    def cross(self, a, b):
        return self.L([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])

    def dot(self, a, b):
        return self.p.let(sum((x * y for x, y in zip(a, b)), ZERO))

    def mv(self, R, v):
        return self.L([sum((R[i][k] * v[k] for k in range(3)), ZERO) for i in range(3)])

    def mm(self, A, B):
        return [self.L([sum((A[i][k] * B[k][j] for k in range(3)), ZERO) for j in range(3)]) for i in range(3)]


def nmat(R):
    return [[num(snapf(x)) for x in row] for row in R]


def nvec(v):
    return [num(snapf(x)) for x in v]


def _rot(axis, c, s):
    """Rotation by angle (c = cos, s = sin) about a numeric unit axis."""
    x, y, z = [num(a) for a in axis]
    C = ONE - c
    return [[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
            [x * y * C + z * s, c + y * y * C, y * z * C - x * s],
            [x * z * C - y * s, y * z * C + x * s, c + z * z * C]]


class Model:
    """All symbolic quantities of one arm, as expressions over a shared Program."""

    def __init__(self, arm, with_derivs=True):
        with sym.building():
            self._build(arm, with_derivs)

    def _build(self, arm, with_derivs):
        self.arm = arm
        p = self.p = Program()
        V = self.V = VOps(p)
        n = self.n = arm.ndof
        self.q = [sym.Symbol("q_%d" % i) for i in range(n)]
        self.dq = [sym.Symbol("dq_%d" % i) for i in range(n)]
        self.off = [sym.Symbol("o_%d" % i) for i in range(3)]

        # ---- forward kinematics, MuJoCo's mj_kinematics order
        R = nmat([[1, 0, 0], [0, 1, 0], [0, 0, 1]])
        pw = nvec((0, 0, 0))
        self.bR, self.bp = [], []          # per body: world rotation, position
        self.jz, self.ja, self.jbody = [], [], []   # per joint: world axis, anchor, chain body index
        self.frames = []                   # (name, kind, body index, R, p, mj object name)
        self.frame_joint = []              # per frame: joint index for anchor frames, else None
        k = 0
        for bi, b in enumerate(arm.bodies):
            pw = V.add(pw, V.mv(R, nvec(b.pos)))
            R = V.mm(R, nmat(quat2mat(b.quat)))
            for j in b.joints:
                z = V.mv(R, nvec(j.axis))
                a = V.add(V.mv(R, nvec(j.pos)), pw)
                if j.kind == "hinge":
                    ang = self.q[k] - num(j.ref)
                    c = p.named("c%d" % k, sym.cos(ang))
                    s = p.named("s%d" % k, sym.sin(ang))
                    p.trig[s] = c
                    R = V.mm(R, _rot(j.axis, c, s))
                    pw = V.sub(a, V.mv(R, nvec(j.pos)))
                else:
                    d = p.named("d%d" % k, self.q[k] - num(j.ref))
                    pw = V.add(pw, V.scale(z, d))
                self.jz.append(z)
                self.ja.append(a)
                self.jbody.append(bi)
                k += 1
            self.bR.append(R)
            self.bp.append(pw)
        self.first_moving = self.jbody[0]

        # ---- frames: body, COM, joint anchors, sites (chain bodies only)
        k = 0
        for bi, b in enumerate(arm.bodies):
            R, pb = self.bR[bi], self.bp[bi]
            self.frames.append((b.name, 0, bi, R, pb, b.name))
            self.frame_joint.append(None)
            if b.inertial is not None:
                ci = b.inertial
                self.frames.append((b.name + ":com", 1, bi, V.mm(R, nmat(quat2mat(ci.quat))),
                                    V.add(pb, V.mv(R, nvec(ci.pos))), b.name))
                self.frame_joint.append(None)
            for j in b.joints:
                self.frames.append((j.name + ":anchor", 2, bi, R, self.ja[k], j.name))
                self.frame_joint.append(k)
                k += 1
            for s in b.sites:
                self.frames.append((s.name, 3, bi, V.mm(R, nmat(quat2mat(s.quat))),
                                    V.add(pb, V.mv(R, nvec(s.pos))), s.name))
                self.frame_joint.append(None)
        names = [f[0] for f in self.frames]
        if len(set(names)) != len(names):
            dup = sorted({x for x in names if names.count(x) > 1})
            raise ModelError(f"{arm.source}: frame names collide: {', '.join(dup)} "
                             "(bodies and sites share one namespace in armctl; rename one)")
        self.ee_frame = names.index(arm.ee_site)

        # ---- joint motion axes (world, about the origin)
        self.S = []
        for j, jt in enumerate(arm.joints):
            z = self.jz[j]
            if jt.kind == "hinge":
                self.S.append((z, V.cross(self.ja[j], z)))
            else:
                self.S.append((nvec((0, 0, 0)), z))

        # ---- per-body world inertia about the origin: (m, h = m c, I_O)
        self.inert = []
        for bi, b in enumerate(arm.bodies):
            if bi < self.first_moving or b.mass == 0.0:
                self.inert.append(None)
                continue
            m = num(b.mass)
            R = self.bR[bi]
            c = V.add(self.bp[bi], V.mv(R, nvec(b.com)))
            h = V.scale(c, m)
            Ib = nmat(b.inertia)
            IR = V.mm(R, Ib)
            RT = [[R[j][i] for j in range(3)] for i in range(3)]
            Iw = V.mm(IR, RT)
            cc = V.dot(c, c)
            IO = [[p.let(Iw[i][jj] + m * ((cc if i == jj else ZERO) - c[i] * c[jj])) for jj in range(3)]
                  for i in range(3)]
            self.inert.append((m, h, IO))

        # composites from the tip
        nb = len(arm.bodies)
        self.comp = [None] * nb
        acc = None
        for bi in range(nb - 1, -1, -1):
            x = self.inert[bi]
            if x is not None:
                if acc is None:
                    acc = x
                else:
                    acc = (p.let(acc[0] + x[0]), V.add(acc[1], x[1]),
                           [V.add(acc[2][i], x[2][i]) for i in range(3)])
            self.comp[bi] = acc

        self.with_derivs = with_derivs
        self._mass_matrix()
        self._gravity()
        self._rnea()
        # M, g, Cdq are emitted from the cheaper link-frame versions (constant,
        # sparse inertias and axes); the world-frame ones above stay for C and dJ.
        self.M_world, self.g_world, self.Cdq_world = self.M, self.g, self.Cdq
        self._local_dynamics()

    def _local_dynamics(self):
        """M, g, Cdq in link frames: one link per joint, frame right after that joint
        (origin at its anchor, axis constant: S = (axis, 0) hinge, (0, axis) slide).
        Between links only constant rotations/offsets and the joint's own motion
        appear, and every inertia is a numeric constant, so much folds away."""
        V, p, arm, n = self.V, self.p, self.arm, self.n
        # numeric FK at the reference pose: link frames Q, o and body frames Rb, pb
        R = np.eye(3)
        pw = np.zeros(3)
        Q, o, Rb, pb = [], [], [], []
        for b in arm.bodies:
            pw = pw + R @ np.array(b.pos)
            R = R @ np.array(quat2mat(b.quat))
            for j in b.joints:
                Q.append(R.copy())
                o.append(R @ np.array(j.pos) + pw)
            Rb.append(R.copy())
            pb.append(pw.copy())

        def cst(M):
            return nmat(np.asarray(M).tolist())

        P, r = [], []
        for k, jt in enumerate(arm.joints):
            Qp = np.eye(3) if k == 0 else Q[k - 1]
            op = np.zeros(3) if k == 0 else o[k - 1]
            Ck = Qp.T @ Q[k]
            tk = Qp.T @ (o[k] - op)
            Cs = cst(Ck)
            ts = nvec(tk.tolist())
            if jt.kind == "hinge":
                c = p.named("c%d" % k, sym.cos(self.q[k] - num(jt.ref)))
                sn = p.named("s%d" % k, sym.sin(self.q[k] - num(jt.ref)))
                P.append(V.mm(Cs, _rot(jt.axis, c, sn)))
                r.append(ts)
            else:
                d = p.named("d%d" % k, self.q[k] - num(jt.ref))
                P.append(Cs)
                r.append(V.add(ts, V.scale(V.mv(Cs, nvec(jt.axis)), d)))
        # numeric link inertias (m, h, I about the link origin, link coords)
        links = [[0.0, np.zeros(3), np.zeros((3, 3))] for _ in range(n)]
        for bi, b in enumerate(arm.bodies):
            if bi < self.first_moving or b.mass == 0.0:
                continue
            k = max(j for j in range(n) if self.jbody[j] <= bi)
            G = Q[k].T @ Rb[bi]
            c = Q[k].T @ (pb[bi] - o[k]) + G @ np.array(b.com)
            Ic = G @ np.array(b.inertia) @ G.T
            L = links[k]
            L[0] += b.mass
            L[1] = L[1] + b.mass * c
            L[2] = L[2] + Ic + b.mass * (np.dot(c, c) * np.eye(3) - np.outer(c, c))
        Ilink = []
        for m_, h_, I_ in links:
            if m_ == 0.0:
                Ilink.append(None)
            else:
                Ilink.append((num(m_), nvec(h_.tolist()), cst(I_)))
        S = [((nvec(j.axis), nvec((0, 0, 0))) if j.kind == "hinge" else (nvec((0, 0, 0)), nvec(j.axis)))
             for j in arm.joints]

        def PT(k):
            return [[P[k][jj][ii] for jj in range(3)] for ii in range(3)]

        def force_up(k, F):
            """Force (n, f) in link k coords -> link k-1 coords."""
            f2 = V.mv(P[k], F[1])
            n2 = V.add(V.mv(P[k], F[0]), V.cross(r[k], f2))
            return (n2, f2)

        # composites, tip to base
        comp = [None] * n
        acc = None
        for k in range(n - 1, -1, -1):
            if acc is not None:
                m_, h_, I_ = acc
                hy = V.mv(P[k + 1], h_)
                PI = V.mm(P[k + 1], I_)
                PIP = V.mm(PI, PT(k + 1))
                rr = V.dot(r[k + 1], r[k + 1])
                rh = V.dot(r[k + 1], hy)
                rk = r[k + 1]
                I2 = [[p.let(PIP[a][bb] + m_ * ((rr if a == bb else ZERO) - rk[a] * rk[bb])
                             + (2 * rh if a == bb else ZERO) - rk[a] * hy[bb] - hy[a] * rk[bb])
                       for bb in range(3)] for a in range(3)]
                acc = (m_, V.add(V.scale(rk, m_), hy), I2)
            if Ilink[k] is not None:
                acc = Ilink[k] if acc is None else (p.let(acc[0] + Ilink[k][0]), V.add(acc[1], Ilink[k][1]),
                                                    [V.add(acc[2][a], Ilink[k][2][a]) for a in range(3)])
            comp[k] = acc
        # M
        Mm = [[ZERO] * n for _ in range(n)]
        for i in range(n):
            if comp[i] is None:
                continue
            F = self.Imul(comp[i], S[i])
            Mm[i][i] = self.sdot(S[i], F)
            for j in range(i - 1, -1, -1):
                F = force_up(j + 1, F)
                Mm[i][j] = Mm[j][i] = self.sdot(S[j], F)
        # g: gravity in link coords
        gl = nvec(arm.gravity)
        gg = []
        for k in range(n):
            gl = V.mv(PT(k), gl)
            if comp[k] is None:
                gg.append(ZERO)
                continue
            m_, h_, _ = comp[k]
            W = (V.cross(h_, gl), V.scale(gl, m_))
            gg.append(p.let(-self.sdot(S[k], W)))
        # Cdq: link-frame RNEA
        z3 = nvec((0, 0, 0))
        vel, acc2 = (z3, z3), (z3, z3)
        fs = []
        vels = []
        for k in range(n):
            w, v = vel
            w2 = V.mv(PT(k), w)
            v2 = V.mv(PT(k), V.add(v, V.cross(w, r[k])))
            aw, av = acc2
            aw2 = V.mv(PT(k), aw)
            av2 = V.mv(PT(k), V.add(av, V.cross(aw, r[k])))
            vel = (V.add(w2, V.scale(S[k][0], self.dq[k])), V.add(v2, V.scale(S[k][1], self.dq[k])))
            vels.append(vel)
            cr = self.crm(vel, S[k])
            acc2 = (V.add(aw2, V.scale(cr[0], self.dq[k])), V.add(av2, V.scale(cr[1], self.dq[k])))
            if Ilink[k] is None:
                fs.append(None)
                continue
            f1 = self.Imul(Ilink[k], acc2)
            f2 = self.crf(vel, self.Imul(Ilink[k], vel))
            fs.append((V.add(f1[0], f2[0]), V.add(f1[1], f2[1])))
        self.L_P, self.L_r, self.L_S, self.L_I, self.L_v = P, r, S, Ilink, vels
        cq = [ZERO] * n
        F = None
        for k in range(n - 1, -1, -1):
            if F is not None:
                F = force_up(k + 1, F)
            if fs[k] is not None:
                F = fs[k] if F is None else (V.add(F[0], fs[k][0]), V.add(F[1], fs[k][1]))
            if F is not None:
                cq[k] = self.sdot(S[k], F)
        self.M, self.g, self.Cdq = Mm, gg, cq
        if self.with_derivs:
            self.C = self._local_coriolis(force_up, PT)

    def _local_coriolis(self, force_up, PT):
        """Christoffel C in link frames: C_ij = S_i . sum_{k >= max(i,j)} (I_k Sdot_j + B(I_k, v_k) S_j),
        S_j and Sdot_j = v_j x S_j carried down the chain by motion transforms, the
        sums carried up by force transforms; B = 1/2 [v x* I - I v x + (I v) xbar*]."""
        V, p, n = self.V, self.p, self.n
        P, r, S, Il, vl = self.L_P, self.L_r, self.L_S, self.L_I, self.L_v
        half = num(0.5)
        Iv = [None if Il[k] is None else self.Imul(Il[k], vl[k]) for k in range(n)]

        def motion_down(k, m):
            w, v = m
            return (V.mv(PT(k), w), V.mv(PT(k), V.add(v, V.cross(w, r[k]))))

        C = [[ZERO] * n for _ in range(n)]
        for j in range(n):
            sj, sdj = S[j], self.crm(vl[j], S[j])
            ys = [None] * n
            for k in range(j, n):
                if k > j:
                    sj, sdj = motion_down(k, sj), motion_down(k, sdj)
                if Il[k] is None:
                    continue
                a = self.Imul(Il[k], sdj)
                t1 = self.crf(vl[k], self.Imul(Il[k], sj))
                t2 = self.Imul(Il[k], self.crm(vl[k], sj))
                t3 = self.crf(sj, Iv[k])
                ys[k] = tuple([p.let(a[u][i] + half * (t1[u][i] - t2[u][i] + t3[u][i])) for i in range(3)]
                              for u in range(2))
            acc = None
            Y = [None] * n
            for k in range(n - 1, j - 1, -1):
                if acc is not None:
                    acc = force_up(k + 1, acc)
                if ys[k] is not None:
                    acc = ys[k] if acc is None else (V.add(acc[0], ys[k][0]), V.add(acc[1], ys[k][1]))
                Y[k] = acc
            for i in range(j, n):
                if Y[i] is not None:
                    C[i][j] = self.sdot(S[i], Y[i])
            F = Y[j]
            if F is None:
                continue
            for i in range(j - 1, -1, -1):
                F = force_up(i + 1, F)
                C[i][j] = self.sdot(S[i], F)
        return C

    # spatial helpers
    def Imul(self, I, v):
        """Spatial inertia (m, h, I_O) times motion (w, v) -> force (n, f)."""
        V = self.V
        m, h, IO = I
        w, vv = v
        n = V.add(V.mv(IO, w), V.cross(h, vv))
        f = V.sub(V.scale(vv, m), V.cross(h, w))
        return (n, f)

    def crm(self, a, b):
        V = self.V
        return (V.cross(a[0], b[0]), V.add(V.cross(a[0], b[1]), V.cross(a[1], b[0])))

    def crf(self, a, f):
        V = self.V
        return (V.add(V.cross(a[0], f[0]), V.cross(a[1], f[1])), V.cross(a[0], f[1]))

    def sdot(self, m, f):
        return self.p.let(sum((x * y for x, y in zip(m[0] + m[1], f[0] + f[1])), ZERO))

    def _mass_matrix(self):
        n = self.n
        M = [[ZERO] * n for _ in range(n)]
        for i in range(n):
            Ic = self.comp[self.jbody[i]]
            if Ic is None:
                continue
            F = self.Imul(Ic, self.S[i])
            for j in range(i + 1):
                M[i][j] = M[j][i] = self.sdot(self.S[j], F)
        self.M = M

    def _gravity(self):
        V = self.V
        gv = nvec(self.arm.gravity)
        g = []
        for i in range(self.n):
            Ic = self.comp[self.jbody[i]]
            if Ic is None:
                g.append(ZERO)
                continue
            m, h, _ = Ic
            W = (V.cross(h, gv), V.scale(gv, m))
            g.append(self.p.let(-self.sdot(self.S[i], W)))
        self.g = g

    def _rnea(self):
        """Cdq via RNEA (q'' = 0, gravity off), body twists/accelerations in world at the origin."""
        V, p = self.V, self.p
        n = self.n
        z3 = nvec((0, 0, 0))
        vel = (z3, z3)
        acc = (z3, z3)
        self.Sdot = []           # d/dt S_j
        self.Vb, self.Ab = [], []
        self.Vj = []             # twist just before joint j acts
        k = 0
        for bi, b in enumerate(self.arm.bodies):
            for _ in b.joints:
                self.Vj.append(vel)
                sd = self.crm(vel, self.S[k])
                self.Sdot.append(sd)
                acc = (V.add(acc[0], V.scale(sd[0], self.dq[k])), V.add(acc[1], V.scale(sd[1], self.dq[k])))
                vel = (V.add(vel[0], V.scale(self.S[k][0], self.dq[k])),
                       V.add(vel[1], V.scale(self.S[k][1], self.dq[k])))
                k += 1
            self.Vb.append(vel)
            self.Ab.append(acc)
        nb = len(self.arm.bodies)
        F = None
        Fc = [None] * nb
        for bi in range(nb - 1, -1, -1):
            I = self.inert[bi]
            if I is not None:
                f1 = self.Imul(I, self.Ab[bi])
                f2 = self.crf(self.Vb[bi], self.Imul(I, self.Vb[bi]))
                fb = (V.add(f1[0], f2[0]), V.add(f1[1], f2[1]))
                F = fb if F is None else (V.add(F[0], fb[0]), V.add(F[1], fb[1]))
            Fc[bi] = F
        self.Cdq = [ZERO if Fc[self.jbody[i]] is None else self.sdot(self.S[i], Fc[self.jbody[i]])
                    for i in range(n)]

    # ---- per frame: Jacobian of the frame origin and its time derivative
    def jacobian(self, fi):
        V = self.V
        name, kind, bi, R, pt, _ = self.frames[fi]
        n = self.n
        Jv = [[ZERO] * n for _ in range(3)]
        Jw = [[ZERO] * n for _ in range(3)]
        for j in range(n):
            if self.jbody[j] > bi:
                break
            z = self.jz[j]
            if self.arm.joints[j].kind == "hinge":
                v = V.cross(z, V.sub(pt, self.ja[j]))
                for r in range(3):
                    Jv[r][j] = v[r]
                    Jw[r][j] = z[r]
            else:
                for r in range(3):
                    Jv[r][j] = z[r]
        return Jv + Jw

    def jacobian_dot(self, fi):
        """d/dt of jacobian(fi) along dq. J is that of the body-fixed point at the frame
        origin (as mj_jac); the origin itself moves with its body, except a joint
        anchor, which MuJoCo computes before its own (and later) joints act."""
        V = self.V
        name, kind, bi, R, pt, _ = self.frames[fi]
        n = self.n
        jf = self.frame_joint[fi]
        vb = self.Vb[bi] if jf is None else self.Vj[jf]
        ptdot = V.add(vb[1], V.cross(vb[0], pt))      # velocity of the point
        dJv = [[ZERO] * n for _ in range(3)]
        dJw = [[ZERO] * n for _ in range(3)]
        for j in range(n):
            if self.jbody[j] > bi:
                break
            z = self.jz[j]
            wj, vj = self.Vj[j]
            zdot = V.cross(wj, z)
            if self.arm.joints[j].kind == "hinge":
                adot = V.add(vj, V.cross(wj, self.ja[j]))
                d = V.add(V.cross(zdot, V.sub(pt, self.ja[j])), V.cross(z, V.sub(ptdot, adot)))
                for r in range(3):
                    dJv[r][j] = d[r]
                    dJw[r][j] = zdot[r]
            else:
                for r in range(3):
                    dJv[r][j] = zdot[r]
        return dJv + dJw
