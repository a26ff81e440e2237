"""Symbolic recursive algorithms on the IR -> one straight-line program per arm.

The algorithms run once, symbolically, with every model constant folded in:
kinematics.py (world frame: FK, frames, joint axes, anchors and twists, J and
dJ of every frame) and dynamics.py (link frames: M, g, Cdq and the
Christoffel C, what is emitted), over one shared program.Program, so equal
subexpressions become one temporary. world.py's world-frame M, g, Cdq are an
independent cross-check for the tests. Everything is built inside
symbolic.building(), so SymPy and symengine give the same expressions.
"""
from . import symbolic as sym
from . import world
from .dynamics import LinkDynamics
from .kinematics import Kinematics


class Model(Kinematics):
    """Kinematics plus link-frame dynamics of one arm (what emit.Emitter prints), and the
    world-frame M_world, g_world, Cdq_world the tests check them against."""

    def __init__(self, arm, with_derivs=True):
        with sym.building():
            super().__init__(arm)
            # The world-frame pass is only read by a test, but it stays here, in this
            # order: temporaries are numbered (and sums ordered) by creation, so dropping
            # it would rename temporaries and reorder sums in every generated file (last-bit
            # changes). Its cost: ~10-15% of SymPy's model time (jaco2 0.65 -> 0.55 s).
            self.M_world, self.g_world = world.mass_gravity(self)
            self.twists()
            self.Cdq_world = world.coriolis(self)
            d = LinkDynamics(self, with_derivs)
        self.with_derivs = with_derivs
        self.M, self.g, self.Cdq, self.C = d.M, d.g, d.Cdq, d.C
