"""Staged world-frame dynamics: the recursive algorithms as three shared per-arm stages.

What keeps compile time and code size near-linear past six joints. Straight-
line code is still what every stage is (constants folded, zero entries kept
as numbers), but it is cut at four boundaries into static helpers that all
public functions share, writing one caller-stack work array w:

  fk_      q  -> world body transforms X (12 per body: R row-major, p),
                joint axes Z, anchors A, motion axes' linear parts a x z (3 per joint)
  inertia_ X  -> world spatial inertia of each body and its composite (10 each)
                and each joint's composite force F_i = Ic_i S_i (6)
  twist_   dq -> twist before each joint W, body twists VB, axis rates Sdot,
                bias accelerations AB (6 each)
  coriolis_   -> world.py's Y_j, Z_j (6 each), what C and Cv share

Downstream (M, g, Cdq, C, Cv, osc_terms; T, J, dJ of large arms) reads w[k]
symbols: an entry that is a number at generation time stays a number (so the
zero structure of axis-aligned arms still folds); every slot is written all
the same, so table-driven helpers (frame_T_, jac_, djac_) can read whole
arrays. Trade-off: one store and load per boundary value and no common
subexpressions across a boundary, against one copy of each stage per arm
instead of one per function (gcc's time grows faster than linearly in a
function's length).
"""
from . import symbolic as sym
from .kinematics import Kinematics
from .program import ZERO, num, nvec
from .world import WorldDynamics


class _View:
    """What Kinematics.twists() and WorldDynamics read, over stage symbols."""


class Staged:
    """Slots of the work array (self.slots[k] = (stage, expr)) and the world dynamics over them."""

    def __init__(self, kin):
        self.k = kin
        self.p, self.V = kin.p, kin.V
        self.slots = []
        self.start = {}
        arm, n = kin.arm, kin.n
        nb = len(arm.bodies)
        v = _View()
        v.arm, v.n, v.p, v.V, v.dq, v.jbody = arm, n, kin.p, kin.V, kin.dq, kin.jbody
        v.first_moving = kin.first_moving
        # stage 1: FK
        X = self._bound("fk", "X", [x for bi in range(nb) for x in
                                     [e for row in kin.bR[bi] for e in row] + list(kin.bp[bi])])
        Z = self._bound("fk", "Z", [x for j in range(n) for x in kin.jz[j]])
        A = self._bound("fk", "A", [x for j in range(n) for x in kin.ja[j]])
        Sv = self._bound("fk", "Sv", [x for j in range(n) for x in kin.S[j][1]])
        v.bR = [[X[12 * bi + 3 * r: 12 * bi + 3 * r + 3] for r in range(3)] for bi in range(nb)]
        v.bp = [X[12 * bi + 9: 12 * bi + 12] for bi in range(nb)]
        v.jz = [Z[3 * j: 3 * j + 3] for j in range(n)]
        v.ja = [A[3 * j: 3 * j + 3] for j in range(n)]
        z3 = nvec((0, 0, 0))
        v.S = [((v.jz[j] if jt.kind == "hinge" else z3), Sv[3 * j: 3 * j + 3]) for j, jt in enumerate(arm.joints)]
        self.view = v
        # stage 2: inertias (WorldDynamics computes them over the FK symbols), then bound
        wd = WorldDynamics(v, stop_after_inertia=True)
        inert = self._bound_inertias("inertia", "I", wd.inert)
        comp = self._bound_inertias("inertia", "Ic", wd.comp)
        wd.comp = comp
        F = self._bound_spatial("inertia", "F", wd.forces())
        # stage 3: twists over the FK symbols, then bound
        Kinematics.twists(v)
        W = self._bound("twist", "W", [x for j in range(n) for x in list(v.Vj[j][0]) + list(v.Vj[j][1])])
        VB = self._bound("twist", "VB", [x for bi in range(nb) for x in list(v.Vb[bi][0]) + list(v.Vb[bi][1])])
        SD = self._bound("twist", "Sdot", [x for j in range(n) for x in list(v.Sdot[j][0]) + list(v.Sdot[j][1])])
        AB = self._bound("twist", "AB", [x for bi in range(nb) for x in list(v.Ab[bi][0]) + list(v.Ab[bi][1])])
        six = lambda L, i: (L[6 * i: 6 * i + 3], L[6 * i + 3: 6 * i + 6])  # noqa: E731
        v.Vj = [six(W, j) for j in range(n)]
        v.Vb = [six(VB, bi) for bi in range(nb)]
        v.Sdot = [six(SD, j) for j in range(n)]
        v.Ab = [six(AB, bi) for bi in range(nb)]
        self.dyn = WorldDynamics(v, inert=inert, comp=comp, F=F)
        # stage 4: the Coriolis parts Y_j, Z_j (world.py) that C and Cv share
        Y, Z = self.dyn._coriolis_parts()
        self.dyn._YZ = (self._bound_spatial("coriolis", "CY", Y), self._bound_spatial("coriolis", "CZ", Z))
        self.size = len(self.slots)

    def _bound(self, stage, name, exprs, mark=True):
        """Give every expr a slot of stage `stage`; returns the downstream view (numbers kept).
        mark: record where slot group `name` starts (the wrappers below do it themselves)."""
        if mark:
            self.start[name] = len(self.slots)
        out = []
        for e in exprs:
            k = len(self.slots)
            self.slots.append((stage, e))
            out.append(e if e.is_Number else sym.Symbol("w_%d" % k))
        return out

    def _bound_spatial(self, stage, name, lst):
        """Slots for a list of spatial vectors ((3), (3)) or None (no slots)."""
        self.start[name] = len(self.slots)
        out = []
        for x in lst:
            if x is None:
                out.append(None)
                continue
            b = self._bound(stage, name, list(x[0]) + list(x[1]), mark=False)
            out.append((b[:3], b[3:]))
        return out

    def _bound_inertias(self, stage, name, lst):
        """Slots for (m, h, I_O) per body (m, 3, upper triangle 6); None stays None (no slots)."""
        self.start[name] = len(self.slots)
        out = []
        for x in lst:
            if x is None:
                out.append(None)
                continue
            m, h, IO = x
            flat = [m] + list(h) + [IO[0][0], IO[0][1], IO[0][2], IO[1][1], IO[1][2], IO[2][2]]
            b = self._bound(stage, name, flat, mark=False)
            I3 = [[b[4], b[5], b[6]], [b[5], b[7], b[8]], [b[6], b[8], b[9]]]
            out.append((b[0], b[1:4], I3))
        return out

    def stage_outputs(self, stage):
        """[(slot, expr)] of one stage, in slot order."""
        return [(k, e) for k, (s, e) in enumerate(self.slots) if s == stage]

    def frame(self, fi):
        """(R, p) of frame fi over the FK symbols (its body's transform times the constant offset;
        an anchor frame's position is its joint's anchor)."""
        kin, V, v = self.k, self.V, self.view
        bi = kin.frames[fi][2]
        Rl, pl = kin.frame_local[fi]
        R = V.mm(v.bR[bi], [[num(x) for x in row] for row in Rl])
        jf = kin.frame_joint[fi]
        pt = v.ja[jf] if jf is not None else V.add(v.bp[bi], V.mv(v.bR[bi], [num(x) for x in pl]))
        return R, pt

    def jacobian(self, fi, pt):
        """6 x n geometric Jacobian of world point pt (frame fi's chain prefix), over FK symbols."""
        kin, V, v, n = self.k, self.V, self.view, self.k.n
        bi = kin.frames[fi][2]
        Jv = [[ZERO] * n for _ in range(3)]
        Jw = [[ZERO] * n for _ in range(3)]
        for j in range(n):
            if kin.jbody[j] > bi:
                break
            z = v.jz[j]
            if kin.arm.joints[j].kind == "hinge":
                c = V.cross(z, V.sub(pt, v.ja[j]))
                for r in range(3):
                    Jv[r][j], Jw[r][j] = c[r], z[r]
            else:
                for r in range(3):
                    Jv[r][j] = z[r]
        return Jv + Jw

