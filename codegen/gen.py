"""Symbolic recursive algorithms on the IR -> the programs emit.py prints, per function.

The algorithms run once, symbolically, with every model constant folded in,
over one shared program.Program (equal subexpressions become one temporary):
kinematics.py (world frame: FK, frames, joint axes, anchors and twists, J and
dJ of every frame) and, for the dynamics, one of three formulations:

- "link" (dynamics.py): link frames, every inertia and joint axis a numeric
  constant; the smallest code for short chains, but M needs a transform per
  pair (O(n^2)) and C one per triple (O(n^3));
- "world" (world.py): world frame, ~45 more multiplications per body, but
  every pair term is one 6-element dot product, so the code grows ~n;
- "staged" (staged.py): world.py cut into four shared stage helpers (FK,
  inertias, twists, Coriolis parts), so each public function holds only its own remainder:
  what keeps gcc's time and the code size near-linear past six joints.

T, J and dJ are "chain" (progressive straight-line code per frame) or
"staged" (the FK stage plus a frame table and column loops); osc_terms is
"world" (straight-line, what is fastest while it fits the instruction cache)
or "loop" (cloop.py: the same world-frame algorithms as C loops over constant
tables, ~5 KiB of code at any n). `choose()` picks
per function and size from the measurements in tools/bench/README.md
(bench-scaling); dynamics.py's link-frame M, g, Cdq and C remain the
independent check of the others (tests/codegen). Everything is built inside
symbolic.building(), so SymPy and symengine give the same expressions.
"""
from . import symbolic as sym
from .dynamics import LinkDynamics
from .kinematics import Kinematics
from .staged import Staged
from .world import WorldDynamics

FUNCTIONS = ("T", "J", "dJ", "M", "g", "Cdq", "C", "Cv", "osc_terms")
STAGED_FROM = 7    # joints: at and above, every function but osc_terms is staged
LOOP_FROM = 10     # joints: at and above, osc_terms is cloop.py's loops (tools/bench/README.md)


def op_count(prog, exprs):
    """Arithmetic operations of exprs and every temporary they need (a function's cost proxy)."""
    def count(e):
        if e.is_Number or e.is_Symbol:
            return 0
        a = e.args
        return max(len(a) - 1, 1) + sum(count(x) for x in a)
    return sum(count(prog.defs[i][1]) for i in prog.needed(exprs)) + sum(count(e) for e in exprs)


def choose(n):
    """{function: formulation} for an arm of n joints (see the module comment and the
    measurements behind the thresholds in tools/bench/README.md, bench-scaling)."""
    if n < STAGED_FROM:
        return {"T": "chain", "J": "chain", "dJ": "chain", "M": "link", "g": "link", "Cdq": "link",
                "C": "world", "Cv": "world", "osc_terms": "world"}
    out = {f: "staged" for f in FUNCTIONS}
    out["osc_terms"] = "loop" if n >= LOOP_FROM else "world"
    return out


class Model(Kinematics):
    """Kinematics plus the dynamics of one arm (what emit.Emitter prints)."""

    def __init__(self, arm, with_derivs=True, choice=None):
        with sym.building():
            super().__init__(arm)
            self.twists()
            self.fn = dict(choice or choose(arm.ndof))
            if not with_derivs:
                self.fn.pop("dJ", None)
                self.fn.pop("C", None)
            self.v = [sym.Symbol("v_%d" % i) for i in range(self.n)]
            straight = self.fn["osc_terms"] == "world"
            if straight or "world" in self.fn.values():
                self.wd = WorldDynamics(self)
            else:
                self.wd = None
            if straight or "link" in self.fn.values():
                self.link = LinkDynamics(self, with_derivs and self.fn.get("C") == "link")
            else:
                self.link = None
            # The straight-line osc_terms: link- or world-frame dynamics, whichever has fewer
            # operations for this arm (axis-aligned DH arms such as ur5, panda, iiwa14 fold far
            # more in link frames; random axes do not). A long arm that folds that well takes
            # link-frame M, g, Cdq too (they are then small), instead of the staged ones.
            self.osc_dyn = self.wd
            if straight and self.link is not None:
                def cost(d):
                    ee = self.frames[self.ee_frame]
                    outs = [x for row in d.M for x in row] + list(d.g) + list(d.Cdq) + \
                        [x for row in ee[3] for x in row] + list(ee[4]) + \
                        [x for row in self.jacobian(self.ee_frame) for x in row]
                    return op_count(self.p, outs)
                if cost(self.link) < cost(self.wd):
                    self.osc_dyn = self.link
                    if choice is None:
                        for f in ("M", "g", "Cdq"):
                            self.fn[f] = "link"
            self.st = Staged(self) if "staged" in self.fn.values() else None
            pick = {"link": self.link, "world": self.wd, "staged": self.st and self.st.dyn}
            self.M = pick[self.fn["M"]].M
            self.g = pick[self.fn["g"]].g
            self.Cdq = pick[self.fn["Cdq"]].Cdq
            self.C = None
            if with_derivs:
                self.C = self.link.C if self.fn["C"] == "link" else pick[self.fn["C"]].coriolis()
            self.Cv = pick[self.fn["Cv"]].cv(self.v)
        self.with_derivs = with_derivs
        self.stages_used = set()
        need = {"T": ["fk"], "J": ["fk"], "dJ": ["fk", "twist"], "M": ["fk", "inertia"], "g": ["fk", "inertia"],
                "Cdq": ["fk", "inertia", "twist"], "C": ["fk", "inertia", "twist", "coriolis"],
                "Cv": ["fk", "inertia", "twist", "coriolis"], "osc_terms": ["fk", "inertia", "twist"]}
        for f, how in self.fn.items():
            if how == "staged":
                self.stages_used |= set(need[f])
        self.stages_of = need
