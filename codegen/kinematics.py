"""World-frame kinematics of one arm, symbolically: forward kinematics in
mj_kinematics' order, every frame (bodies, COMs, joint anchors, sites), the
joint axes, anchors and twists, and each frame's geometric Jacobian and its
time derivative. Inputs: c_i = cos(q_i - ref_i), s_i = sin(q_i - ref_i) (or
d_i = q_i - ref_i for a slide), dq_i.
"""
import numpy as np

from . import symbolic as sym
from .errors import ModelError
from .program import ZERO, Program, VOps, crm, nmat, num, nvec, rot, snapf
from .rotations import quat2mat

EYE = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
FOLD_FROM = 7   # joints: from here a body's constant rotation is folded into its first hinge


def _snapm(R):
    """A numeric rotation rounded as nmat rounds it (what the symbolic frames use)."""
    return [[snapf(float(x)) for x in row] for row in R]


class Kinematics:
    """Frames, joint axes/anchors and (after twists()) twists of one arm, as expressions over
    a fresh Program. The caller decides when twists() runs: temporaries are numbered in
    creation order (gen.Model)."""

    def __init__(self, arm):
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
        self.frame_local = []              # per frame: numeric (R, p) in its body's frame (anchors: identity)
        k = 0
        # Arms of up to 6 joints keep the original FK arithmetic bit for bit (their T, J, M...
        # are what the controllers' oracle tests were tuned on); longer ones fold (FOLD_FROM).
        fold = n >= FOLD_FROM
        for bi, b in enumerate(arm.bodies):
            # The body's own constant pose (Cq, t) is applied lazily: a first hinge folds it
            # into its rotation (R Cq rot(axis) = R G, G's entries numeric + numeric c + numeric s),
            # one 3x3 product per body instead of two.
            Cq = np.array(quat2mat(b.quat), dtype=float)
            t = np.array(b.pos, dtype=float)
            pending = True
            for j in b.joints:
                if pending and j.kind == "hinge" and fold:
                    ax, jp = np.array(j.axis, dtype=float), np.array(j.pos, dtype=float)
                    z = V.mv(R, nvec(Cq @ ax))
                    a = V.add(pw, V.mv(R, nvec(t + Cq @ jp)))
                    ang = self.q[k] - num(j.ref)
                    c = p.named("c%d" % k, sym.cos(ang))
                    s = p.named("s%d" % k, sym.sin(ang))
                    p.trig[s] = c
                    K0 = Cq @ np.outer(ax, ax)
                    Kc = Cq - K0
                    Ks = Cq @ np.array([[0.0, -ax[2], ax[1]], [ax[2], 0.0, -ax[0]], [-ax[1], ax[0], 0.0]])
                    G = [[p.let(num(snapf(K0[r][cc])) + num(snapf(Kc[r][cc])) * c + num(snapf(Ks[r][cc])) * s)
                          for cc in range(3)] for r in range(3)]
                    R = V.mm(R, G)
                    pw = V.sub(a, V.mv(R, nvec(j.pos)))
                    pending = False
                    self.jz.append(z)
                    self.ja.append(a)
                    self.jbody.append(bi)
                    k += 1
                    continue
                if pending:
                    pw = V.add(pw, V.mv(R, nvec(t)))
                    R = V.mm(R, nmat(Cq))
                    pending = False
                z = V.mv(R, nvec(j.axis))
                a = V.add(V.mv(R, nvec(j.pos)), pw)
                if j.kind == "hinge":
                    ang = self.q[k] - num(j.ref)
                    c = p.named("c%d" % k, sym.cos(ang))
                    s = p.named("s%d" % k, sym.sin(ang))
                    p.trig[s] = c
                    R = V.mm(R, rot(j.axis, c, s))
                    pw = V.sub(a, V.mv(R, nvec(j.pos)))
                else:
                    d = p.named("d%d" % k, self.q[k] - num(j.ref))
                    pw = V.add(pw, V.scale(z, d))
                self.jz.append(z)
                self.ja.append(a)
                self.jbody.append(bi)
                k += 1
            if pending:
                pw = V.add(pw, V.mv(R, nvec(t)))
                R = V.mm(R, nmat(Cq))
            self.bR.append(R)
            self.bp.append(pw)
        self.first_moving = self.jbody[0]

        # ---- frames: body, COM, joint anchors, sites (chain bodies only)
        k = 0
        for bi, b in enumerate(arm.bodies):
            R, pb = self.bR[bi], self.bp[bi]
            self.frames.append((b.name, 0, bi, R, pb, b.name))
            self.frame_joint.append(None)
            self.frame_local.append((_snapm(EYE), (0.0, 0.0, 0.0)))
            if b.inertial is not None:
                ci = b.inertial
                self.frames.append((b.name + ":com", 1, bi, V.mm(R, nmat(quat2mat(ci.quat))),
                                    V.add(pb, V.mv(R, nvec(ci.pos))), b.name))
                self.frame_joint.append(None)
                self.frame_local.append((_snapm(quat2mat(ci.quat)), tuple(snapf(x) for x in ci.pos)))
            for j in b.joints:
                self.frames.append((j.name + ":anchor", 2, bi, R, self.ja[k], j.name))
                self.frame_joint.append(k)
                self.frame_local.append((_snapm(EYE), (0.0, 0.0, 0.0)))
                k += 1
            for s in b.sites:
                self.frames.append((s.name, 3, bi, V.mm(R, nmat(quat2mat(s.quat))),
                                    V.add(pb, V.mv(R, nvec(s.pos))), s.name))
                self.frame_joint.append(None)
                self.frame_local.append((_snapm(quat2mat(s.quat)), tuple(snapf(x) for x in s.pos)))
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

    def twists(self):
        """Twists (w; v at the world origin) just before each joint acts (Vj) and of each
        body (Vb), their rates at q'' = 0 (Ab) and d/dt of each motion axis (Sdot)."""
        V = self.V
        z3 = nvec((0, 0, 0))
        vel = (z3, z3)
        acc = (z3, z3)
        self.Sdot = []
        self.Vb, self.Ab = [], []
        self.Vj = []
        k = 0
        for b in self.arm.bodies:
            for _ in b.joints:
                self.Vj.append(vel)
                sd = crm(V, vel, self.S[k])
                self.Sdot.append(sd)
                acc = (V.add(acc[0], V.scale(sd[0], self.dq[k])), V.add(acc[1], V.scale(sd[1], self.dq[k])))
                vel = (V.add(vel[0], V.scale(self.S[k][0], self.dq[k])),
                       V.add(vel[1], V.scale(self.S[k][1], self.dq[k])))
                k += 1
            self.Vb.append(vel)
            self.Ab.append(acc)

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
