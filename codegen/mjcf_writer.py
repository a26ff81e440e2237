"""The MJCF emitter shared by the URDF and DH converters.

Both converters build a small tree of plain dataclasses (Model, Body, Joint,
Inertial, Geom, Site) and hand it to `write()`, which prints MJCF that MuJoCo
2.2 loads and codegen parses. What it trades off: it supports only what a
serial-arm converter needs (hinge/slide joints, explicit inertials, motors,
sites, primitive visual geoms, one keyframe), in exchange for output that is
easy to check by eye and fully deterministic:

- numbers are printed with %.17g (exact round trip; -0 is printed as 0),
- attributes and elements always come in the same order, nothing depends on
  dict or set iteration, there is no timestamp,
- `<compiler angle="radian" inertiafromgeom="false">`: every body carries an
  explicit `<inertial>`, massless links get `mass="0" diaginertia="0 0 0"`,
  so MuJoCo never infers mass from geoms (codegen rejects that),
- converters give inertia tensors in the BODY frame; a diagonal tensor is
  written as `diaginertia` (exact), any other as its principal axes
  (`quat`) and moments (`diaginertia`) from numpy's eigh. Not `fullinertia`:
  MuJoCo 2.2 diagonalises that itself with relative errors up to ~1e-6
  (measured), and rejects `quat` next to it,
- visual geoms never collide (`contype="0" conaffinity="0"`) and, with
  inertiafromgeom false, carry no mass,
- one `<motor>` per joint, gear 1, named like its joint; `ctrlrange` = the
  torque (force) limit when there is one.
"""
from dataclasses import dataclass, field
from typing import List, Optional, Sequence, Tuple

import numpy as np

from .rotations import quat_from_mat


def num(x):
    """One number as %.17g text (negative zero printed as 0)."""
    x = float(x)
    if x == 0.0:
        x = 0.0
    return "%.17g" % x


def nums(xs):
    """Space-separated %.17g numbers."""
    return " ".join(num(x) for x in xs)


def inertia_problem(I):
    """Why MuJoCo 2.2 would reject the 3x3 inertia tensor I, or None if it is fine.

    Rejected: non-symmetric input, not positive definite, or principal moments
    breaking the triangle inequality A + B >= C (MuJoCo's own compile check).
    """
    I = np.asarray(I, dtype=float)
    if not np.all(np.isfinite(I)):
        return "inertia is not finite"
    ev = np.linalg.eigvalsh(0.5 * (I + I.T))
    if ev[0] <= 0:
        return "inertia is not positive definite (eigenvalues %s)" % nums(ev)
    tol = 1e-12 * ev[2]
    if ev[0] + ev[1] < ev[2] - tol:
        return ("inertia violates the triangle inequality A + B >= C of its "
                "principal moments (%s)" % nums(ev))
    return None


@dataclass
class Joint:
    """A hinge (revolute) or slide (prismatic) joint, axis/pos in its body frame."""
    name: str
    type: str                      # "hinge" | "slide"
    axis: Sequence[float]          # unit vector, body frame
    pos: Sequence[float] = (0.0, 0.0, 0.0)
    range: Optional[Tuple[float, float]] = None   # None = unlimited
    damping: float = 0.0
    armature: float = 0.0
    frictionloss: float = 0.0
    effort: Optional[float] = None     # torque/force limit -> motor ctrlrange
    velocity: Optional[float] = None   # velocity limit -> <custom><numeric>


@dataclass
class Inertial:
    """Mass, COM position and inertia tensor about the COM, all in the body frame."""
    mass: float
    pos: Sequence[float]
    inertia: np.ndarray            # 3x3, body-frame axes, about the COM


@dataclass
class Geom:
    """A visual-only primitive geom (never collides, no mass)."""
    type: str                      # "sphere" | "box" | "cylinder" | "capsule"
    size: Sequence[float]
    pos: Sequence[float] = (0.0, 0.0, 0.0)
    quat: Sequence[float] = (1.0, 0.0, 0.0, 0.0)
    fromto: Optional[Sequence[float]] = None
    name: Optional[str] = None


@dataclass
class Site:
    name: str
    pos: Sequence[float] = (0.0, 0.0, 0.0)
    quat: Sequence[float] = (1.0, 0.0, 0.0, 0.0)


@dataclass
class Body:
    """A body: pose relative to its parent body, its joints, mass and children."""
    name: str
    pos: Sequence[float] = (0.0, 0.0, 0.0)
    quat: Sequence[float] = (1.0, 0.0, 0.0, 0.0)
    joints: List[Joint] = field(default_factory=list)
    inertial: Optional[Inertial] = None   # None = massless (explicit mass 0)
    geoms: List[Geom] = field(default_factory=list)
    sites: List[Site] = field(default_factory=list)
    children: List["Body"] = field(default_factory=list)
    comment: Optional[str] = None


@dataclass
class Model:
    name: str
    header: List[str]              # lines of the top comment (source, tool, rules)
    bodies: List[Body]             # children of the world body
    gravity: Sequence[float] = (0.0, 0.0, -9.81)
    world_geoms: List[Geom] = field(default_factory=list)
    rest: Optional[Sequence[float]] = None   # keyframe "rest" qpos, joint order


def _is_identity_quat(q):
    return list(map(float, q)) == [1.0, 0.0, 0.0, 0.0]


def _is_zero(v):
    return all(float(x) == 0.0 for x in v)


def _comment(text):
    # "--" may not appear inside an XML comment
    return "<!-- " + str(text).replace("--", "- -") + " -->"


def _attr_escape(s):
    return (str(s).replace("&", "&amp;").replace('"', "&quot;")
            .replace("<", "&lt;").replace(">", "&gt;"))


def _pose_attrs(pos, quat):
    out = ""
    if not _is_zero(pos):
        out += ' pos="%s"' % nums(pos)
    if not _is_identity_quat(quat):
        out += ' quat="%s"' % nums(quat)
    return out


def _geom(g):
    a = '<geom'
    if g.name:
        a += ' name="%s"' % _attr_escape(g.name)
    a += ' type="%s" size="%s"' % (g.type, nums(g.size))
    if g.fromto is not None:
        a += ' fromto="%s"' % nums(g.fromto)
    else:
        a += _pose_attrs(g.pos, g.quat)
    return a + ' contype="0" conaffinity="0" rgba="0.6 0.6 0.65 1"/>'


def _inertial(inr):
    if inr is None:
        return '<inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>'
    I = np.asarray(inr.inertia, dtype=float)
    I = 0.5 * (I + I.T)
    s = '<inertial pos="%s"' % nums(inr.pos)
    if I[0, 1] == 0.0 and I[0, 2] == 0.0 and I[1, 2] == 0.0:
        return s + ' mass="%s" diaginertia="%s"/>' % (num(inr.mass), nums([I[0, 0], I[1, 1], I[2, 2]]))
    # principal axes computed here, not by MuJoCo: 2.2's fullinertia eigensolver
    # leaves relative errors up to ~1e-6 in the tensor; numpy's eigh ~1e-16
    ev, V = np.linalg.eigh(I)
    if np.linalg.det(V) < 0:
        V[:, 2] = -V[:, 2]
    return s + ' quat="%s" mass="%s" diaginertia="%s"/>' % (nums(quat_from_mat(V)), num(inr.mass), nums(ev))


def _joint(j):
    s = '<joint name="%s" type="%s"' % (_attr_escape(j.name), j.type)
    if not _is_zero(j.pos):
        s += ' pos="%s"' % nums(j.pos)
    s += ' axis="%s"' % nums(j.axis)
    if j.range is not None:
        s += ' limited="true" range="%s"' % nums(j.range)
    else:
        s += ' limited="false"'
    if j.damping:
        s += ' damping="%s"' % num(j.damping)
    if j.armature:
        s += ' armature="%s"' % num(j.armature)
    if j.frictionloss:
        s += ' frictionloss="%s"' % num(j.frictionloss)
    return s + '/>'


def _walk(b):
    yield b
    for c in b.children:
        yield from _walk(c)


def joints_in_order(model):
    """All joints of the model in MuJoCo's order (depth-first body order)."""
    out = []
    for top in model.bodies:
        for b in _walk(top):
            out.extend(b.joints)
    return out


def _body(b, depth, lines):
    ind = "  " * depth
    if b.comment:
        lines.append(ind + _comment(b.comment))
    lines.append(ind + '<body name="%s"%s>' % (_attr_escape(b.name), _pose_attrs(b.pos, b.quat)))
    inner = ind + "  "
    for j in b.joints:
        lines.append(inner + _joint(j))
    lines.append(inner + _inertial(b.inertial))
    for g in b.geoms:
        lines.append(inner + _geom(g))
    for s in b.sites:
        lines.append(inner + '<site name="%s"%s size="0.01"/>'
                     % (_attr_escape(s.name), _pose_attrs(s.pos, s.quat)))
    for c in b.children:
        _body(c, depth + 1, lines)
    lines.append(ind + '</body>')


def write(model):
    """MJCF text (str, ends with a newline) for `model`; byte-identical for equal input."""
    lines = []
    for h in model.header:
        lines.append(_comment(h))
    lines.append('<mujoco model="%s">' % _attr_escape(model.name))
    lines.append('  <compiler angle="radian" inertiafromgeom="false"/>')
    lines.append('  <option gravity="%s"/>' % nums(model.gravity))
    joints = joints_in_order(model)
    vel = [j for j in joints if j.velocity is not None]
    if vel:
        lines.append('  <custom>')
        lines.append('    ' + _comment("joint velocity limits from the source model "
                                       "(rad/s or m/s); not used by MuJoCo"))
        for j in vel:
            lines.append('    <numeric name="velocity_limit_%s" data="%s"/>'
                         % (_attr_escape(j.name), num(j.velocity)))
        lines.append('  </custom>')
    lines.append('  <worldbody>')
    for g in model.world_geoms:
        lines.append('    ' + _geom(g))
    for b in model.bodies:
        _body(b, 2, lines)
    lines.append('  </worldbody>')
    if joints:
        lines.append('  <actuator>')
        for j in joints:
            s = '    <motor name="%s" joint="%s" gear="1"' % (_attr_escape(j.name), _attr_escape(j.name))
            if j.effort is not None:
                s += ' ctrllimited="true" ctrlrange="%s"' % nums([-j.effort, j.effort])
            else:
                s += ' ctrllimited="false"'
            lines.append(s + '/>')
        lines.append('  </actuator>')
    if model.rest is not None:
        assert len(model.rest) == len(joints)
        lines.append('  <keyframe>')
        lines.append('    <key name="rest" qpos="%s"/>' % nums(model.rest))
        lines.append('  </keyframe>')
    lines.append('</mujoco>')
    return "\n".join(lines) + "\n"
