"""Symbolic recursive algorithms on the IR -> one straight-line program per arm.

The algorithms run once, symbolically, with every model constant folded in:
kinematics.py (world frame: FK, frames, joint axes, anchors and twists, J and
dJ of every frame) and dynamics.py (link frames: M, g, Cdq and the
Christoffel C, what is emitted), over one shared program.Program, so equal
subexpressions become one temporary (tests/codegen/world_dynamics.py holds the
world-frame M, g, Cdq the tests check them against). Everything is built inside
symbolic.building(), so SymPy and symengine give the same expressions.
"""
from . import symbolic as sym
from .dynamics import LinkDynamics
from .kinematics import Kinematics


class Model(Kinematics):
    """Kinematics plus link-frame dynamics of one arm (what emit.Emitter prints)."""

    def __init__(self, arm, with_derivs=True):
        with sym.building():
            super().__init__(arm)
            self.twists()
            d = LinkDynamics(self, with_derivs)
        self.with_derivs = with_derivs
        self.M, self.g, self.Cdq, self.C = d.M, d.g, d.Cdq, d.C
