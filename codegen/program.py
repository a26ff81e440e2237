"""The symbolic toolkit of codegen: a straight-line program of hash-consed temporaries,
3-vector/3x3 helpers over it, and spatial (6-D) algebra.

Trade-off: instead of building whole-matrix expressions and running CSE on
them (which explodes), every non-trivial intermediate becomes a named
temporary (`Program.let`, hash-consed, so equal expressions share one
temporary). Numbers, symbols and number*symbol stay inline, so exact zeros
and constants still fold through (g of a planar arm is the constant 0), and
c_k^2 + s_k^2 is folded to 1 inside small sums. Per emitted function, only
the temporaries its outputs need are kept (`Program.needed`). Temporaries are
numbered in creation order, so the order in which kinematics.py and
dynamics.py build things is part of the generated text.
"""
from . import symbolic as sym

ZERO = sym.Integer(0)
ONE = sym.Integer(1)


def num(v):
    """A float as an engine number (symbolic.Float, exact); 0 and +-1 become integers."""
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


def rot(axis, c, s):
    """Rotation by angle (c = cos, s = sin) about a numeric unit axis."""
    x, y, z = [num(a) for a in axis]
    C = ONE - c
    return [[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
            [x * y * C + z * s, c + y * y * C, y * z * C - x * s],
            [x * z * C - y * s, y * z * C + x * s, c + z * z * C]]


# ---- spatial algebra: motions (w, v) and forces (n, f) as pairs of 3-vectors

def imul(V, I, v):
    """Spatial inertia (m, h, I_O) times motion (w, v) -> force (n, f)."""
    m, h, IO = I
    w, vv = v
    n = V.add(V.mv(IO, w), V.cross(h, vv))
    f = V.sub(V.scale(vv, m), V.cross(h, w))
    return (n, f)


def crm(V, a, b):
    """Motion cross product a x b."""
    return (V.cross(a[0], b[0]), V.add(V.cross(a[0], b[1]), V.cross(a[1], b[0])))


def crf(V, a, f):
    """Force cross product a x* f."""
    return (V.add(V.cross(a[0], f[0]), V.cross(a[1], f[1])), V.cross(a[0], f[1]))


def sdot(p, m, f):
    """Motion . force, as one temporary."""
    return p.let(sum((x * y for x, y in zip(m[0] + m[1], f[0] + f[1])), ZERO))
