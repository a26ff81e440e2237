"""Link-frame dynamics of one arm, symbolically, on top of its Kinematics.

One link per joint, frame right after that joint (origin at its anchor, axis
constant), so joint axes and inertias are numeric constants and DH-like
geometry folds away: the composite-rigid-body algorithm for M, subtree first
moments for g, recursive Newton-Euler (q'' = 0, no gravity) for C(q,dq)dq,
and the Christoffel-consistent factorisation
C = sum_b J_b^T (I_b dJ_b + B(I_b, v_b) J_b) with
B = 1/2 [v x* I - I v x + (I v) xbar*], so that B + B^T = dI/dt,
C dq = Cdq and dM/dt = C + C^T. (The world-frame formulation, world.py, and
the staged one are compared with these in tests/codegen/test_codegen_smoke.py.)
"""
import numpy as np

from . import symbolic as sym
from .program import ZERO, crf, crm, imul, nmat, num, nvec, rot, sdot
from .rotations import quat2mat


class LinkDynamics:
    """M, g, Cdq (and C if with_derivs) of a Kinematics, over its Program."""

    def __init__(self, kin, with_derivs=True):
        """M, g, Cdq in link frames: one link per joint, frame right after that joint
        (origin at its anchor, axis constant: S = (axis, 0) hinge, (0, axis) slide).
        Between links only constant rotations/offsets and the joint's own motion
        appear, and every inertia is a numeric constant, so much folds away."""
        V, p, arm, n = self.V, self.p, self.arm, self.n = kin.V, kin.p, kin.arm, kin.n
        self.with_derivs = with_derivs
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
                c = p.named("c%d" % k, sym.cos(kin.q[k] - num(jt.ref)))
                sn = p.named("s%d" % k, sym.sin(kin.q[k] - num(jt.ref)))
                P.append(V.mm(Cs, rot(jt.axis, c, sn)))
                r.append(ts)
            else:
                d = p.named("d%d" % k, kin.q[k] - num(jt.ref))
                P.append(Cs)
                r.append(V.add(ts, V.scale(V.mv(Cs, nvec(jt.axis)), d)))
        # numeric link inertias (m, h, I about the link origin, link coords)
        links = [[0.0, np.zeros(3), np.zeros((3, 3))] for _ in range(n)]
        for bi, b in enumerate(arm.bodies):
            if bi < kin.first_moving or b.mass == 0.0:
                continue
            k = max(j for j in range(n) if kin.jbody[j] <= bi)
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
            F = imul(V, comp[i], S[i])
            Mm[i][i] = sdot(p, S[i], F)
            for j in range(i - 1, -1, -1):
                F = force_up(j + 1, F)
                Mm[i][j] = Mm[j][i] = sdot(p, S[j], F)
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
            gg.append(p.let(-sdot(p, S[k], W)))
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
            vel = (V.add(w2, V.scale(S[k][0], kin.dq[k])), V.add(v2, V.scale(S[k][1], kin.dq[k])))
            vels.append(vel)
            cr = crm(V, vel, S[k])
            acc2 = (V.add(aw2, V.scale(cr[0], kin.dq[k])), V.add(av2, V.scale(cr[1], kin.dq[k])))
            if Ilink[k] is None:
                fs.append(None)
                continue
            f1 = imul(V, Ilink[k], acc2)
            f2 = crf(V, vel, imul(V, Ilink[k], vel))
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
                cq[k] = sdot(p, S[k], F)
        self.M, self.g, self.Cdq = Mm, gg, cq
        self.C = self._local_coriolis(force_up, PT) if self.with_derivs else None

    def _local_coriolis(self, force_up, PT):
        """Christoffel C in link frames: C_ij = S_i . sum_{k >= max(i,j)} (I_k Sdot_j + B(I_k, v_k) S_j),
        S_j and Sdot_j = v_j x S_j carried down the chain by motion transforms, the
        sums carried up by force transforms; B = 1/2 [v x* I - I v x + (I v) xbar*]."""
        V, p, n = self.V, self.p, self.n
        P, r, S, Il, vl = self.L_P, self.L_r, self.L_S, self.L_I, self.L_v
        half = num(0.5)
        Iv = [None if Il[k] is None else imul(V, Il[k], vl[k]) for k in range(n)]

        def motion_down(k, m):
            w, v = m
            return (V.mv(PT(k), w), V.mv(PT(k), V.add(v, V.cross(w, r[k]))))

        C = [[ZERO] * n for _ in range(n)]
        for j in range(n):
            sj, sdj = S[j], crm(V, vl[j], S[j])
            ys = [None] * n
            for k in range(j, n):
                if k > j:
                    sj, sdj = motion_down(k, sj), motion_down(k, sdj)
                if Il[k] is None:
                    continue
                a = imul(V, Il[k], sdj)
                t1 = crf(V, vl[k], imul(V, Il[k], sj))
                t2 = imul(V, Il[k], crm(V, vl[k], sj))
                t3 = crf(V, sj, Iv[k])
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
                    C[i][j] = sdot(p, S[i], Y[i])
            F = Y[j]
            if F is None:
                continue
            for i in range(j - 1, -1, -1):
                F = force_up(i + 1, F)
                C[i][j] = sdot(p, S[i], F)
        return C
