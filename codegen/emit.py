"""Straight-line C99 from a gen.Model: the arm's header, source and descriptor.

Output is deterministic (fixed emission order, terms sorted by their printed
text, no timestamps), uses only <math.h> and armctl/model.h, and keeps no
state: every temporary is a `const double` local. Constants are printed with
%.17g. Each function computes only the temporaries its outputs need; T/J/dJ
dispatch on the frame id with one `if (frame == k)` block per frame.
"""
import collections
import math
import re
import sys
import textwrap
import time

from . import cloop, ctemplate
from . import symbolic as sym
from .emit_staged import StagedEmit


VERSION = "armctl-codegen 1.0"


# Printed as is by ctext(); everything else becomes an octal escape.
_CTEXT_SAFE = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789 _.,:;=+-()[]<>#%&'!~@^|{}$")


def ctext(s):
    """`s` as text that is safe both inside a C comment and inside a C string literal,
    and that a string literal decodes back to s's UTF-8 bytes: every byte outside a
    small safe set becomes a three-digit octal escape. So no `*/`, `/*`, quote,
    backslash-newline, trigraph (`??/`) or newline can survive. Every model-derived
    string that reaches C (names, the model path, notes) goes through here; names are
    already limited by codegen/errors.py's NAME_RULE, so this is the second line."""
    return "".join(chr(b) if chr(b) in _CTEXT_SAFE else "\\%03o" % b for b in str(s).encode("utf-8"))


def cstr(s):
    """A C string literal holding `s` (see ctext)."""
    return '"' + ctext(s) + '"'


def fnum(v):
    v = float(v)
    if v == math.inf:
        return "HUGE_VAL"
    if v == -math.inf:
        return "(-HUGE_VAL)"
    s = "%.17g" % v
    if not any(ch in s for ch in ".en"):
        s += ".0"
    return s


class Printer:
    def __init__(self):
        self.cache = {}

    def sym(self, s):
        n = s.name
        if n.startswith("q_"):
            return "q[%s]" % n[2:]
        if n.startswith("dq_"):
            return "dq[%s]" % n[3:]
        if n.startswith("o_"):
            return "offset[%s]" % n[2:]
        if n.startswith("v_"):
            return "v[%s]" % n[2:]
        if n.startswith("w_"):
            return "w[%s]" % n[2:]
        return n

    def __call__(self, e):
        if e.is_Number:
            v = float(e)
            return fnum(v) if v >= 0 else "(" + fnum(v) + ")"
        if e.is_Symbol:
            return self.sym(e)
        if isinstance(e, sym.Add):
            return self.add_text(self.terms(e))
        if isinstance(e, sym.Mul):
            neg, body = self.term(e)
            return ("-" if neg else "") + body
        if isinstance(e, sym.Pow):
            b, x = e.args
            if x.is_Integer:
                k = int(x)
                bs = self.atom(b)
                if k == 2:
                    return "(%s*%s)" % (bs, bs)
                if k == 3:
                    return "(%s*%s*%s)" % (bs, bs, bs)
                if k == -1:
                    return "(1.0/%s)" % bs
                if k == -2:
                    return "(1.0/(%s*%s))" % (bs, bs)
            return "pow(%s, %s)" % (self(b), self(x))
        if isinstance(e, (sym.cos, sym.sin)):
            neg, body = self.trig(e)
            return ("-" if neg else "") + body
        raise TypeError("cannot print %r" % (e,))

    def terms(self, e):
        """The (negative?, text) terms of a sum (a single term if e is not one), in print order:
        sorted by text, the constant (None, value) last."""
        ts = [self.term(a) for a in e.args] if isinstance(e, sym.Add) else [self.term(e)]
        return sorted(ts, key=lambda t: (t[0] is None, t[1]))

    def add_text(self, terms):
        out = ""
        for i, (neg, body) in enumerate(terms):
            if neg is None:       # the constant
                v = body
                if i == 0:
                    out += fnum(v) if v >= 0 else "-" + fnum(-v)
                else:
                    out += (" + " + fnum(v)) if v >= 0 else (" - " + fnum(-v))
                continue
            if i == 0:
                out += ("-" if neg else "") + body
            else:
                out += (" - " if neg else " + ") + body
        return out

    def trig(self, e):
        """(negative?, text) of cos(x) or sin(x) in ONE form whatever the engine made of it:
        SymPy and symengine normalise the sign inside differently (cos(q - r) against
        cos(-q + r), sin(q - r) against -sin(-q + r)). x is printed with its first term
        positive, by cos(-x) = cos(x) and sin(-x) = -sin(x), which hold exactly in IEEE
        arithmetic (fl(a - b) = -fl(b - a), and libm's sin is odd)."""
        ts = self.terms(e.args[0])
        flip = bool(ts[0][0])          # the first term is a negative product
        if flip:
            ts = [(None, -b) if neg is None else (not neg, b) for neg, b in ts]
        fn = "cos" if isinstance(e, sym.cos) else "sin"
        return (flip and fn == "sin"), "%s(%s)" % (fn, self.add_text(ts))

    def atom(self, e):
        if isinstance(e, sym.Add):
            return "(" + self(e) + ")"
        if e.is_Number and float(e) < 0:
            return "(" + fnum(float(e)) + ")"
        return self(e)

    def term(self, e):
        """(negative?, text) of a product; (None, value) for a number."""
        if e.is_Number:
            return (None, float(e))
        if isinstance(e, sym.Mul):
            coef = 1.0
            facs = []
            for a in e.args:
                if a.is_Number:
                    coef *= float(a)
                elif isinstance(a, (sym.cos, sym.sin)):
                    neg, txt = self.trig(a)
                    coef = -coef if neg else coef
                    facs.append(txt)
                else:
                    facs.append(self.atom(a))
            facs.sort()
            neg = coef < 0
            c = abs(coef)
            body = "*".join(facs)
            if c != 1.0:
                body = fnum(c) + "*" + body
            return (neg, body)
        if isinstance(e, (sym.cos, sym.sin)):
            return self.trig(e)
        return (False, self.atom(e))


class Emitter(StagedEmit):
    def __init__(self, model, name, source, sha, lumped_note, key=None):
        self.key = key or sha
        self.m = model
        self.name = name
        self.source = source
        self.sha = sha
        self.pr = Printer()
        self.lumped_note = lumped_note

    # -- the public functions: one table, printed as definitions (.c) and prototypes (.h)
    def api(self):
        """{suffix: (contract comment lines, C declaration)} of every public function."""
        N, n, nf = self.name, self.m.n, len(self.m.frames)
        q = "const double *q"
        dq = "const double *dq"
        bad = "0, or -1 (outputs untouched) if frame is not in 0..%d." % (nf - 1)
        fns = [
            ("T", "int", [q, "int frame", "double *T /* 4 x 4 */"],
             ["World <- frame homogeneous transform at joint positions q (%d: rad, m for slides)," % n,
              "4 x 4 row-major, metres. " + bad]),
            ("J", "int", [q, "int frame", "const double *offset /* 3 or NULL */", "double *J /* 6 x %d */" % n],
             ["Geometric Jacobian of the point `offset` (frame coordinates, m; NULL = frame origin),",
              "6 x %d row-major: rows vx vy vz wx wy wz, world axes." % n, bad]),
            ("M", "void", [q, "double *M /* %d x %d */" % (n, n)],
             ["Joint-space inertia at q, %d x %d row-major, symmetric (kg m^2; kg for slides), no armature."
              % (n, n)]),
            ("g", "void", [q, "double *g /* %d */" % n],
             ["Torque (N m; N for slides) that HOLDS the arm against gravity at q: +g, = MuJoCo's",
              "qfrc_bias at dq = 0 (abr_control's g has the opposite sign)."]),
            ("Cdq", "void", [q, dq, "double *c /* %d */" % n],
             ["Coriolis and centripetal torque C(q, dq) dq at joint velocities dq (rad/s, m/s),",
              "= MuJoCo's qfrc_bias(q, dq) - g(q)."]),
            ("Cv", "void", [q, dq, "const double *v /* %d */" % n, "double *cv /* %d */" % n],
             ["C(q, dq) v for any v (%d), without forming C: O(n) work; Cv(q, dq, dq) = Cdq." % n]),
        ]
        if self.m.with_derivs:
            fns += [
                ("dJ", "int", [q, dq, "int frame", "const double *offset /* 3 or NULL */",
                               "double *dJ /* 6 x %d */" % n],
                 ["Time derivative of J(q, frame, offset) along dq, 6 x %d, laid out as J." % n, bad]),
                ("C", "void", [q, dq, "double *C /* %d x %d */" % (n, n)],
                 ["Coriolis matrix in Christoffel form, %d x %d row-major: C dq = Cdq and" % (n, n),
                  "dM/dt - 2C is skew-symmetric."]),
            ]
        fns.append(("osc_terms", "int", [q, dq, "int frame", "const double *offset /* 3 or NULL */",
                                         "double *T /* 4 x 4 */", "double *J /* 6 x %d */" % n,
                                         "double *M /* %d x %d */" % (n, n), "double *g /* %d */" % n,
                                         "double *cdq /* %d */" % n],
                    ["One OSC step with shared subexpressions: T of the frame itself (offset not applied),",
                     "J of the point offset, M, g, cdq = Cdq, each as above; any output may be NULL.", bad]))
        out = {}
        for suffix, ret, params, doc in fns:
            decl = "%s %s_%s(" % (ret, N, suffix)
            lines = []
            for k, prm in enumerate(params):
                piece = prm + (", " if k + 1 < len(params) else ")")
                if len(decl) + len(piece.rstrip()) > 100:
                    lines.append(decl.rstrip())
                    decl = "    "
                decl += piece
            lines.append(decl)
            comment = ["/* " + doc[0]] + [" * " + x for x in doc[1:]]
            comment[-1] += " */"
            out[suffix] = (comment, lines)
        return out

    def head(self, suffix):
        """Contract comment and declaration lines that open function `suffix` in the .c."""
        comment, decl = self.api()[suffix]
        return comment + decl

    # -- a block of temporaries
    def defs(self, idx, indent):
        p = self.m.p
        out = []
        for i in idx:
            s, e = p.defs[i]
            out.append("%sconst double %s = %s;" % (indent, s.name, self.pr(e)))
        return out

    def void_unused(self, L):
        """Add `(void)x;` after temporaries no other line of the function reads."""
        cnt = collections.Counter(re.findall(r"\b[tcsd]\d+\b", "\n".join(L)))
        out = []
        for line in L:
            out.append(line)
            mm = re.match(r"^(\s*)const double ([tcsd]\d+) = ", line)
            if mm and cnt[mm.group(2)] == 1:
                out.append("%s(void)%s;" % (mm.group(1), mm.group(2)))
        return out

    def assign(self, arr, vals, indent):
        return ["%s%s[%d] = %s;" % (indent, arr, k, self.pr(v)) for k, v in enumerate(vals)]

    def block(self, outs, indent, exclude=()):
        idx = self.m.p.needed(outs, exclude)
        return idx, self.defs(idx, indent)

    # -- per-frame outputs
    def frame_T(self, fi):
        _, _, _, R, pt, _ = self.m.frames[fi]
        z, o = sym.Integer(0), sym.Integer(1)
        return [R[0][0], R[0][1], R[0][2], pt[0], R[1][0], R[1][1], R[1][2], pt[1],
                R[2][0], R[2][1], R[2][2], pt[2], z, z, z, o]

    def frame_R(self, fi):
        R = self.m.frames[fi][3]
        return [R[i][j] for i in range(3) for j in range(3)]

    def flatten(self, J):
        return [x for row in J for x in row]

    def emit(self, progress=True):
        """(C source, header) text."""
        with sym.building():
            return self._emit(progress)

    def _emit(self, progress):
        m = self.m
        c = ctemplate.source_head(self.name, VERSION, ctext(self.source), self.sha, [j.kind for j in m.arm.joints])
        fn = m.fn
        if "staged" in (fn.get("T"), fn.get("J"), fn.get("dJ")) or fn["osc_terms"] == "loop":
            c += self.frame_table()     # (static: emitted only where a function uses it)
        c += self.stage_helpers()

        def dyn(name, arr, outs, params):
            if fn[name] == "staged":
                return lambda: self.st_simple(name, arr, outs, params, m.stages_of[name])
            return lambda: self.simple(name, arr, outs, params)

        # Order matters: the chain dJ adds temporaries to the shared Program as it goes.
        parts = [("T", self.st_T if fn["T"] == "staged" else self.gen_T),
                 ("J", self.st_J if fn["J"] == "staged" else self.gen_J),
                 ("M", dyn("M", "M", self.flatten(m.M), ["q"])),
                 ("g", dyn("g", "g", m.g, ["q"])),
                 ("Cdq", dyn("Cdq", "c", m.Cdq, ["q", "dq"])),
                 ("Cv", dyn("Cv", "cv", m.Cv, ["q", "dq", "v"]))]
        if m.with_derivs:
            parts += [("dJ", self.st_dJ if fn["dJ"] == "staged" else self.gen_dJ),
                      ("C", dyn("C", "C", self.flatten(m.C), ["q", "dq"]))]
        osc = {"staged": self.st_osc, "world": self.gen_osc, "loop": self.loop_osc}[fn["osc_terms"]]
        parts.append(("osc_terms", osc))
        for label, f in parts:
            t0 = time.time()
            c += f()
            if progress:
                sys.stderr.write("codegen: %s %-10s %6.2f s (%s)\n" % (self.name, label, time.time() - t0, fn[label]))
        c += self.descriptor()
        return "\n".join(c) + "\n", self.header()

    def loop_osc(self):
        """osc_terms as compact loops over constant tables (cloop.py)."""
        N = self.name
        L = cloop.loop_source(N, self.m.arm, len(self.m.frames), fnum)
        return L + self.head("osc_terms") + ["{", "    return %s_losc_(q, dq, frame, offset, T, J, M, g, cdq);" % N,
                                             "}", ""]

    @staticmethod
    def zero_one():
        return sym.Integer(0), sym.Integer(1)

    def rvec(self, fi, ind):
        """r = R offset, the offset in world axes; constant 0 and +-1 entries folded
        (the C compiler may not fold 0.0 * x itself: x could be Inf or NaN)."""
        return self.rvec_of(self.frame_R(fi), ind)

    def rvec_of(self, R, ind):
        """rvec for a rotation given as 9 expressions (row-major)."""
        out = ["%sdouble r[3];" % ind]
        for i in range(3):
            terms = []
            for k in range(3):
                e = self.pr(R[3 * i + k])
                if e in ("0.0", "-0.0"):
                    continue
                terms.append({"1.0": "offset[%d]", "-1.0": "-offset[%d]"}.get(e, "(" + e + ")*offset[%d]") % k)
            out.append("%sr[%d] = %s;" % (ind, i, " + ".join(terms) if terms else "0.0"))
        return out

    def chain(self, head, base_of, frame_block, arrays=0):
        """Progressive straight-line code: the chain's shared temporaries body by
        body, each frame's own outputs in an `if (frame == k)` block right after
        its body, so a frame computes only the prefix of the chain it needs."""
        m, n, nf = self.m, self.m.n, len(self.m.frames)
        L = list(head) + ["    if (frame < 0 || frame >= %d)" % nf, "        return -1;"]
        if arrays:
            L.append("    double Z[%d] = {0.0}, A[%d] = {0.0}%s;" % (3 * n, 3 * n, (", W[%d] = {0.0}" % (6 * n)) if arrays == 2 else ""))
        defined = set()
        for bi in range(len(m.arm.bodies)):
            idx = m.p.needed(base_of(bi), defined)
            L += self.defs(idx, "    ")
            defined |= set(idx)
            if arrays:
                for j in range(n):
                    if m.jbody[j] == bi:
                        L += ["    Z[%d] = %s;" % (3 * j + r, self.pr(m.jz[j][r])) for r in range(3)]
                        L += ["    A[%d] = %s;" % (3 * j + r, self.pr(m.ja[j][r])) for r in range(3)]
                        if arrays == 2:
                            tw = list(m.Vj[j][0]) + list(m.Vj[j][1])
                            L += ["    W[%d] = %s;" % (6 * j + r, self.pr(tw[r])) for r in range(6)]
            for fi in range(nf):
                if m.frames[fi][2] != bi:
                    continue
                L.append("    if (frame == %d) { /* %s */" % (fi, ctext(m.frames[fi][0])))
                L += frame_block(fi, defined)
                L += ["        return 0;", "    }"]
        L += ["    return -1;", "}", ""]
        return self.void_unused(L)

    def base_fk(self, bi):
        m = self.m
        R, pb = m.bR[bi], m.bp[bi]
        return [x for row in R for x in row] + list(pb)

    def base_J(self, bi):
        m = self.m
        out = self.base_fk(bi)
        for j in range(m.n):
            if m.jbody[j] == bi:
                out += list(m.jz[j]) + list(m.ja[j])
        return out

    def base_dJ(self, bi):
        m = self.m
        out = self.base_J(bi)
        for j in range(m.n):
            if m.jbody[j] == bi:
                out += list(m.Vj[j][0]) + list(m.Vj[j][1])
        return out + list(m.Vb[bi][0]) + list(m.Vb[bi][1])

    def blk_T(self, fi, defined):
        outs = self.frame_T(fi)
        _, d = self.block(outs, "        ", defined)
        return d + self.assign("T", outs, "        ")

    def nj_of(self, fi):
        m, n = self.m, self.m.n
        bi = m.frames[fi][2]
        return sum(1 for j in range(n) if m.jbody[j] <= bi)

    def blk_J(self, fi, defined):
        m, N = self.m, self.name
        if fi == m.ee_frame:
            outs = self.flatten(m.jacobian(fi))
            idx, d = self.block(outs, "        ", defined)
            L = d + self.assign("J", outs, "        ")
        else:
            pt = list(m.frames[fi][4])
            idx, d = self.block(pt, "        ", defined)
            L = d + ["        const double p[3] = {%s};" % ", ".join(self.pr(x) for x in pt),
                     "        %s_jac_(Z, A, p, %d, J);" % (N, self.nj_of(fi))]
        L += ["        if (offset) {"]
        _, d2 = self.block(self.frame_R(fi), "            ", defined | set(idx))
        return L + d2 + self.rvec(fi, "            ") + ["            %s_shift_(J, r);" % N, "        }"]

    def blk_dJ(self, fi, defined):
        m, N, n = self.m, self.name, self.m.n
        pt = list(m.frames[fi][4])
        jf = m.frame_joint[fi]
        tw = m.Vb[m.frames[fi][2]] if jf is None else m.Vj[jf]
        pd = m.V.add(tw[1], m.V.cross(tw[0], pt))
        idx, d = self.block(pt + pd, "        ", defined)
        L = d + ["        const double p[3] = {%s};" % ", ".join(self.pr(x) for x in pt),
                 "        const double pd[3] = {%s};" % ", ".join(self.pr(x) for x in pd),
                 "        %s_djac_(Z, A, W, p, pd, %d, dJ);" % (N, self.nj_of(fi))]
        L += ["        if (offset) {"]
        jw = self.flatten(m.jacobian(fi)[3:])
        _, d2 = self.block(self.frame_R(fi) + jw, "            ", defined | set(idx))
        L += d2 + ["            double jw[%d];" % (3 * n)] + self.assign("jw", jw, "            ")
        return L + self.rvec(fi, "            ") + ["            %s_dshift_(dJ, jw, dq, r);" % N, "        }"]

    def gen_T(self):
        return self.chain(self.head("T") + ["{", "    (void)q;"], self.base_fk, self.blk_T)

    def gen_J(self):
        return self.chain(self.head("J") + ["{", "    (void)q;"], self.base_J, self.blk_J, 1)

    def gen_dJ(self):
        return self.chain(self.head("dJ") + ["{", "    (void)q;", "    (void)dq;"], self.base_dJ, self.blk_dJ, 2)

    def simple(self, fname, arr, outs, params):
        L = self.head(fname) + ["{"]
        L += ["    (void)%s;" % x for x in params]
        _, d = self.block(outs, "    ")
        return L + d + self.assign(arr, outs, "    ") + ["}", ""]

    def frame_table(self):
        """Static tables and the helper osc_terms uses for frames other than EE: each frame is
        its body's world transform (X, 12 per chain body) times a constant offset, an anchor
        frame takes its position from A (MuJoCo's xanchor, before its own joint acts)."""
        m, N, nf = self.m, self.name, len(self.m.frames)
        body, joint, off, nj = [], [], [], []
        for fi, f in enumerate(m.frames):
            bi = f[2]
            body.append(str(bi))
            jf = m.frame_joint[fi]
            joint.append(str(-1 if jf is None else jf))
            nj.append(str(self.nj_of(fi)))
            Rl, pl = m.frame_local[fi]
            off.append(", ".join(fnum(x) for x in [v for row in Rl for v in row] + list(pl)))
        return ctemplate.frame_table(N, nf, body, joint, nj, off)

    def gen_osc(self):
        m, N, n, nf = self.m, self.name, self.m.n, len(self.m.frames)
        nb = len(m.arm.bodies)
        L = self.head("osc_terms") + ["{", "    (void)q;", "    (void)dq;",
             "    if (frame < 0 || frame >= %d)" % nf, "        return -1;"]
        wd = m.osc_dyn   # link- or world-frame, whichever is cheaper for this arm (gen.py)
        Mflat = self.flatten(wd.M)
        base = Mflat + list(wd.g)
        idx, d = self.block(base, "    ")
        L += d
        L += ["    if (M) {"] + self.assign("M", Mflat, "        ") + ["    }"]
        L += ["    if (g) {"] + self.assign("g", wd.g, "        ") + ["    }"]
        _, d2 = self.block(wd.Cdq, "        ", idx)
        L += ["    if (cdq) {"] + d2 + self.assign("cdq", wd.Cdq, "        ") + ["    }"]
        # T and J equal the separate T and J bit for bit (the controllers' oracle tests
        # compare a C OSC, which uses osc_terms, with one built on J): chain T/J (short arms):
        # the same per-frame expressions; staged T/J: the same FK values and frame table.
        if m.fn.get("T") == "chain":
            return self.void_unused(L + self.osc_frames_chain(idx))
        L += self.ee_block(idx, "    ", "(T || J) && ", True, True) + ["    else if (T || J) {"]
        L += ["        double Z[%d], A[%d], X[%d], Tf[16];" % (3 * n, 3 * n, 12 * nb)]
        za = [x for j in range(n) for x in list(m.jz[j]) + list(m.ja[j])]
        xs = [x for bi in range(nb) for x in self.base_fk(bi)]
        _, dz = self.block(za + xs, "        ", idx)
        L += dz
        for j in range(n):
            L += ["        Z[%d] = %s;" % (3 * j + r, self.pr(m.jz[j][r])) for r in range(3)]
            L += ["        A[%d] = %s;" % (3 * j + r, self.pr(m.ja[j][r])) for r in range(3)]
        L += ["        X[%d] = %s;" % (k, self.pr(x)) for k, x in enumerate(xs)]
        L += ["        %s_frame_T_(X, A, frame, Tf);" % N,
              "        if (T) {", "            int k;", "            for (k = 0; k < 16; ++k)",
              "                T[k] = Tf[k];", "        }",
              "        if (J) {", "            const double p[3] = {Tf[3], Tf[7], Tf[11]};",
              "            %s_jac_(Z, A, p, %s_fnj_[frame], J);" % (N, N),
              "            if (offset) {", "                double r[3];", "                int i;",
              "                for (i = 0; i < 3; ++i)",
              "                    r[i] = Tf[4 * i] * offset[0] + Tf[4 * i + 1] * offset[1] + Tf[4 * i + 2] * offset[2];",
              "                %s_shift_(J, r);" % N, "            }", "        }", "    }",
              "    return 0;", "}", ""]
        return self.void_unused(L)

    def ee_block(self, idx, ind, cond, want_T, want_J):
        """The EE's T and/or J folded from the kinematics (the staged T and J print the same
        block, so they and osc_terms agree bit for bit): `if (<cond>frame == EE) { ... }`."""
        m, N = self.m, self.name
        fi = m.ee_frame
        To = self.frame_T(fi) if want_T else []
        Jo = self.flatten(m.jacobian(fi)) if want_J else []
        Ro = self.frame_R(fi) if want_J and not want_T else []   # the offset's rotation
        _, d = self.block(To + Jo + Ro, ind + "    ", idx)
        L = ["%sif (%sframe == %d) { /* %s, folded */" % (ind, cond, fi, ctext(m.frames[fi][0]))] + d
        i2, i3, i4 = ind + "    ", ind + "        ", ind + "            "
        if want_T:
            L += ["%sif (T) {" % i2] + self.assign("T", To, i3) + ["%s}" % i2]
        if want_J:
            L += ["%sif (J) {" % i2] + self.assign("J", Jo, i3)
            L += ["%sif (offset) {" % i3] + self.rvec(fi, i4) + ["%s%s_shift_(J, r);" % (i4, N), "%s}" % i3,
                                                                 "%s}" % i2]
        return L + ["%s}" % ind]

    def osc_frames_chain(self, idx):
        """osc_terms' T and J with one block per frame, as the chain T and J compute them."""
        m, N, n, nf = self.m, self.name, self.m.n, len(self.m.frames)
        L = ["    if (T || J) {", "        double Z[%d] = {0.0}, A[%d] = {0.0};" % (3 * n, 3 * n)]
        za = [x for j in range(n) for x in list(m.jz[j]) + list(m.ja[j])]
        idxz, dz = self.block(za, "        ", idx)
        L += dz
        idx = sorted(set(idx) | set(idxz))
        for j in range(n):
            L += ["        Z[%d] = %s;" % (3 * j + r, self.pr(m.jz[j][r])) for r in range(3)]
            L += ["        A[%d] = %s;" % (3 * j + r, self.pr(m.ja[j][r])) for r in range(3)]
        for fi in range(nf):
            To = self.frame_T(fi)
            ee = fi == m.ee_frame
            Jo = self.flatten(m.jacobian(fi)) if ee else []
            _, d3 = self.block(To + Jo, "            ", idx)
            L.append("        if (frame == %d) { /* %s */" % (fi, ctext(m.frames[fi][0])))
            L += d3
            L += ["            if (T) {"] + self.assign("T", To, "                ") + ["            }"]
            L += ["            if (J) {"]
            if ee:
                L += self.assign("J", Jo, "                ")
            else:
                L += ["                const double p[3] = {%s};" % ", ".join(self.pr(x) for x in To[3:12:4]),
                      "                %s_jac_(Z, A, p, %d, J);" % (N, self.nj_of(fi))]
            L += ["                if (offset) {"] + self.rvec(fi, "                    ")
            L += ["                    %s_shift_(J, r);" % N, "                }", "            }", "        }"]
        return L + ["    }", "    return 0;", "}", ""]

    def descriptor(self):
        m, N, arm = self.m, self.name, self.m.arm
        js = arm.joints
        n = m.n

        def arr(ctype, nm, vals):
            return "static const %s %s_%s_[%d] = {%s};" % (ctype, N, nm, len(vals), ", ".join(vals))

        L = [arr("char *const", "frame_names", [cstr(f[0]) for f in m.frames]),
             arr("int", "frame_kinds", [str(f[1]) for f in m.frames]),
             arr("char *const", "joint_names", [cstr(j.name) for j in js]),
             arr("int", "joint_types", ["0" if j.kind == "hinge" else "1" for j in js]),
             arr("int", "joint_limited", ["1" if j.limited else "0" for j in js]),
             arr("double", "q_min", [fnum(j.range[0] if j.limited else -math.inf) for j in js]),
             arr("double", "q_max", [fnum(j.range[1] if j.limited else math.inf) for j in js]),
             arr("double", "tau_max", [fnum(j.tau_max) for j in js]),
             arr("double", "q_rest", [fnum(x) for x in arm.q_rest]),
             arr("double", "armature", [fnum(j.armature) for j in js]),
             arr("double", "damping", [fnum(j.damping) for j in js]),
             "",
             "/* Designated initializers: a field moved in armctl/model.h cannot miswire this. */",
             "const armctl_model %s_model = {" % N,
             "    .abi_version = ARMCTL_MODEL_ABI_VERSION,",
             "    .struct_size = (int)sizeof(armctl_model),",
             "    .name = %s," % cstr(N),
             "    .source = %s," % cstr(self.source),
             "    .source_hash = %s," % cstr(self.key),
             "    .ndof = %d, .nframes = %d, .ee_frame = %d," % (n, len(m.frames), m.ee_frame),
             "    .frame_names = %s_frame_names_, .frame_kinds = %s_frame_kinds_," % (N, N),
             "    .joint_names = %s_joint_names_, .joint_types = %s_joint_types_," % (N, N),
             "    .joint_limited = %s_joint_limited_," % N,
             "    .q_min = %s_q_min_, .q_max = %s_q_max_, .tau_max = %s_tau_max_," % (N, N, N),
             "    .q_rest = %s_q_rest_, .armature = %s_armature_, .damping = %s_damping_," % (N, N, N),
             "    .gravity = {%s}," % ", ".join(fnum(x) for x in arm.gravity),
             "    .T = %s_T, .J = %s_J, .dJ = %s," % (N, N, (N + "_dJ") if m.with_derivs else "0"),
             "    .M = %s_M, .g = %s_g, .C = %s, .Cdq = %s_Cdq, .Cv = %s_Cv," % (
                 N, N, (N + "_C") if m.with_derivs else "0", N, N),
             "    .osc_terms = %s_osc_terms" % N,
             "};", ""]
        return L

    def header(self):
        m, N, arm = self.m, self.name, self.m.arm
        n = m.n
        G = N.upper()
        L = ["/* %s: arm model generated by %s. Do not edit." % (N, VERSION),
             " * Model: %s (sha256 %s)." % (ctext(self.source), self.sha),
             " * Content key (model + generator, = %s_model.source_hash): %s." % (N, self.key),
             " * Chain world -> EE site \"%s\": %d joints (%s)." % (ctext(arm.ee_site), n,
                                                                 ", ".join(ctext(j.name) for j in arm.joints)),
             " *",
             " * Frames (id name kind): body frames = MuJoCo xpos/xmat, \"<body>:com\" = xipos/ximat,",
             " * \"<joint>:anchor\" = xanchor with the body's orientation, sites by name = site_xpos/xmat."]
        kinds = ("body", "com", "joint", "site")
        for fi, f in enumerate(m.frames):
            L.append(" *   %2d %-28s %s" % (fi, ctext(f[0]), kinds[f[1]]))
        L.append(" *")
        for line in self.lumped_note:
            L += [" * " + w for w in textwrap.wrap(ctext(line), 96, subsequent_indent="  ",
                                                   break_on_hyphens=False, break_long_words=False)]
        L += [" *",
              " * g is the torque that HOLDS the arm (+g, MuJoCo qfrc_bias at dq = 0);",
              " * abr_control's g has the opposite sign. Armature and damping are not in M. */",
              "#ifndef ARMCTL_ARM_%s_H" % G, "#define ARMCTL_ARM_%s_H" % G, "",
              '#include "armctl/model.h"', "",
              "#define %s_NDOF %d" % (G, n), "#define %s_NFRAMES %d" % (G, len(m.frames)),
              "#define %s_EE_FRAME %d" % (G, m.ee_frame), "",
              "/* Descriptor: name, sizes, frame table, limits, rest posture and the functions below. */",
              "extern const armctl_model %s_model;" % N, ""]
        for comment, decl in self.api().values():
            L += comment + decl[:-1] + [decl[-1] + ";", ""]
        L += ["#endif", ""]
        return "\n".join(L)
