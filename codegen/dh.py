"""DH tables (TOML, schema in codegen/DH_FORMAT.md) -> equivalent MJCF text.

Body i of the MJCF is DH frame i exactly (xpos/xmat of body i = o_i, R_i), so
everything a user reads off the table (COM in link frame, EE offset from the
last frame) means the same in the MJCF. What it costs: in standard DH joint i
moves about z_{i-1}, the PARENT's z axis, so the joint in body i is written
with an axis and anchor expressed in body i's own frame:

    T0_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)     (pose at q = 0)
    Rz(q) T0_i = T0_i (T0_i^-1 Rz(q) T0_i)
    => hinge axis  = R0_i^T z         = (0, sin alpha_i, cos alpha_i)
       hinge pos   = -R0_i^T t0_i     = (-a_i, -d_i sin alpha_i, -d_i cos alpha_i)

and the same axis for a prismatic joint (Tz(q) T0_i = T0_i (T0_i^-1 Tz(q) T0_i)).
In modified (Craig) DH, T_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i),
joint i moves about body i's own z through its own origin: axis (0,0,1), pos 0.
theta (revolute) and d (prismatic) are the offsets at q = 0, so no joint `ref`
is needed. The axis/anchor are computed in closed form, not by inverting
matrices, so they carry no extra rounding.
"""
import math
import pathlib
import tomllib

import numpy as np

from . import mjcf_writer as W
from .rotations import quat_from_mat, rx as _rx, rz as _rz
from .errors import ModelError, check_name, read_text

_TOP_KEYS = {"name", "convention", "gravity", "rest", "base", "ee", "link"}
_LINK_KEYS = {"name", "joint", "type", "a", "alpha", "d", "theta", "limits", "effort",
              "velocity", "mass", "com", "inertia", "damping", "armature"}
_LINK_REQUIRED = ("a", "alpha", "d", "theta", "mass", "com", "inertia")
_POSE_KEYS = {"pos", "quat"}


class _Ctx:
    def __init__(self, path):
        self.path = path

    def err(self, where, msg):
        return ModelError("%s: %s: %s" % (self.path, where, msg))

    def number(self, v, where):
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.err(where, "expected a number, got %r" % (v,))
        if not math.isfinite(v):
            raise self.err(where, "expected a finite number, got %r" % (v,))
        return float(v)

    def vector(self, v, n, where):
        if not isinstance(v, list):
            raise self.err(where, "expected a list of %d numbers, got %r" % (n, v))
        if len(v) != n:
            raise self.err(where, "expected %d numbers, got %d" % (n, len(v)))
        return [self.number(x, "%s[%d]" % (where, i)) for i, x in enumerate(v)]

    def name(self, v, where):
        if not isinstance(v, str) or not v:
            raise self.err(where, "expected a non-empty string, got %r" % (v,))
        return check_name(self.path, where, v)

    def pose(self, tbl, where):
        if not isinstance(tbl, dict):
            raise self.err(where, "expected a table with pos and/or quat")
        extra = sorted(set(tbl) - _POSE_KEYS)
        if extra:
            raise self.err(where, "unknown key(s) %s (allowed: pos, quat)" % ", ".join(extra))
        pos = self.vector(tbl.get("pos", [0.0, 0.0, 0.0]), 3, where + ".pos")
        quat = self.vector(tbl.get("quat", [1.0, 0.0, 0.0, 0.0]), 4, where + ".quat")
        nq = math.sqrt(sum(x * x for x in quat))
        if nq < 1e-9:
            raise self.err(where + ".quat", "quaternion has zero norm")
        return pos, [x / nq for x in quat]


def parse(path):
    """The DH table at `path` as a dict of validated values; raises ModelError naming row and key."""
    path = pathlib.Path(path)
    cx = _Ctx(path)
    try:
        doc = tomllib.loads(read_text(path))
    except tomllib.TOMLDecodeError as e:
        raise ModelError("%s: not valid TOML: %s" % (path, e)) from None
    extra = sorted(set(doc) - _TOP_KEYS)
    if extra:
        raise cx.err("top level", "unknown key(s) %s (allowed: %s)"
                     % (", ".join(extra), ", ".join(sorted(_TOP_KEYS))))
    if "convention" not in doc:
        raise cx.err("top level", "missing key 'convention' (\"standard\" or \"modified\")")
    conv = doc["convention"]
    if conv not in ("standard", "modified"):
        raise cx.err("convention", "unknown convention %r (expected \"standard\" or \"modified\")" % (conv,))
    out = {"convention": conv}
    # the file name is not the model's to police: only a written name is checked
    out["name"] = cx.name(doc["name"], "name") if "name" in doc else path.name.split(".")[0]
    out["gravity"] = cx.vector(doc.get("gravity", [0.0, 0.0, -9.81]), 3, "gravity")
    out["base"] = cx.pose(doc.get("base", {}), "[base]")
    out["ee"] = cx.pose(doc.get("ee", {}), "[ee]")
    rows = doc.get("link")
    if rows is None:
        raise cx.err("top level", "missing [[link]] rows")
    if not isinstance(rows, list) or not rows or not all(isinstance(r, dict) for r in rows):
        raise cx.err("[[link]]", "expected one or more [[link]] tables")
    if len(rows) > 16:   # every row is a joint; refused here, before the bodies nest that deep
        raise cx.err("[[link]]", "%d rows; armctl supports at most ARMCTL_NMAX = 16 joints" % len(rows))
    links = []
    names, jnames = set(), set()
    for i, r in enumerate(rows, start=1):
        where = "[[link]] row %d" % i
        extra = sorted(set(r) - _LINK_KEYS)
        if extra:
            raise cx.err(where, "unknown key(s) %s (allowed: %s)"
                         % (", ".join(extra), ", ".join(sorted(_LINK_KEYS))))
        for k in _LINK_REQUIRED:
            if k not in r:
                raise cx.err(where, "missing key '%s'" % k)
        L = {}
        L["name"] = cx.name(r.get("name", "link%d" % i), where + " name")
        L["joint"] = cx.name(r.get("joint", "joint%d" % i), where + " joint")
        if L["name"] in names or L["name"] == "world":
            raise cx.err(where + " name", "duplicate or reserved link name %r" % L["name"])
        if L["joint"] in jnames:
            raise cx.err(where + " joint", "duplicate joint name %r" % L["joint"])
        names.add(L["name"])
        jnames.add(L["joint"])
        t = r.get("type", "revolute")
        if t not in ("revolute", "prismatic"):
            raise cx.err(where + " type", "unknown joint type %r (expected \"revolute\" or \"prismatic\")" % (t,))
        L["type"] = t
        for k in ("a", "alpha", "d", "theta", "mass"):
            L[k] = cx.number(r[k], "%s %s" % (where, k))
        if L["mass"] <= 0:
            raise cx.err(where + " mass", "mass must be > 0 (MuJoCo 2.2 rejects massless moving bodies), got %r" % L["mass"])
        L["com"] = cx.vector(r["com"], 3, where + " com")
        ii = cx.vector(r["inertia"], 6, where + " inertia")
        I = np.array([[ii[0], ii[3], ii[4]], [ii[3], ii[1], ii[5]], [ii[4], ii[5], ii[2]]])
        bad = W.inertia_problem(I)
        if bad:
            raise cx.err(where + " inertia", bad)
        L["inertia"] = I
        L["limits"] = None
        if "limits" in r:
            lo, hi = cx.vector(r["limits"], 2, where + " limits")
            if not lo < hi:
                raise cx.err(where + " limits", "lower limit %r must be below upper %r" % (lo, hi))
            L["limits"] = (lo, hi)
        for k in ("effort", "velocity"):
            L[k] = None
            if k in r:
                L[k] = cx.number(r[k], "%s %s" % (where, k))
                if L[k] <= 0:
                    raise cx.err("%s %s" % (where, k), "must be > 0, got %r" % L[k])
        for k in ("damping", "armature"):
            L[k] = cx.number(r.get(k, 0.0), "%s %s" % (where, k))
            if L[k] < 0:
                raise cx.err("%s %s" % (where, k), "must be >= 0, got %r" % L[k])
        links.append(L)
    out["links"] = links
    out["rest"] = None
    if "rest" in doc:
        out["rest"] = cx.vector(doc["rest"], len(links), "rest")
    return out


def link_transform(convention, L, q=0.0):
    """4x4 pose of DH frame i in frame i-1 for row L at joint value q (numpy; for docs and tools)."""
    th = L["theta"] + (q if L["type"] == "revolute" else 0.0)
    d = L["d"] + (q if L["type"] == "prismatic" else 0.0)
    T = np.eye(4)
    if convention == "standard":
        T[:3, :3] = _rz(th) @ _rx(L["alpha"])
        T[:3, 3] = [L["a"] * math.cos(th), L["a"] * math.sin(th), d]
    else:
        T[:3, :3] = _rx(L["alpha"]) @ _rz(th)
        T[:3, 3] = _rx(L["alpha"]) @ np.array([0.0, 0.0, d]) + np.array([L["a"], 0.0, 0.0])
    return T


def to_model(path):
    """The mjcf_writer.Model equivalent to the DH table at `path`."""
    t = parse(path)
    conv = t["convention"]
    bodies = []
    for i, L in enumerate(t["links"]):
        T0 = link_transform(conv, L)
        sa, ca = math.sin(L["alpha"]), math.cos(L["alpha"])
        if conv == "standard":
            axis = (0.0, sa, ca)
            jpos = (-L["a"], -L["d"] * sa, -L["d"] * ca)
        else:
            axis = (0.0, 0.0, 1.0)
            jpos = (0.0, 0.0, 0.0)
        j = W.Joint(name=L["joint"], type="hinge" if L["type"] == "revolute" else "slide",
                    axis=axis, pos=jpos, range=L["limits"], damping=L["damping"],
                    armature=L["armature"], effort=L["effort"], velocity=L["velocity"])
        # a visual capsule from the parent frame's origin to this frame's origin
        prev_origin_local = -T0[:3, :3].T @ T0[:3, 3]
        geoms = []
        if np.linalg.norm(prev_origin_local) > 1e-9:
            geoms.append(W.Geom(type="capsule", size=(0.02,),
                                fromto=list(prev_origin_local) + [0.0, 0.0, 0.0]))
        b = W.Body(name=L["name"], pos=T0[:3, 3], quat=quat_from_mat(T0[:3, :3]),
                   joints=[j], inertial=W.Inertial(L["mass"], L["com"], L["inertia"]),
                   geoms=geoms,
                   comment="DH row %d (%s): a=%s alpha=%s d=%s theta=%s %s"
                   % (i + 1, conv, W.num(L["a"]), W.num(L["alpha"]), W.num(L["d"]),
                      W.num(L["theta"]), L["type"]))
        bodies.append(b)
    ee_pos, ee_quat = t["ee"]
    bodies[-1].sites.append(W.Site("EE", ee_pos, ee_quat))
    for parent, child in zip(bodies, bodies[1:]):
        parent.children.append(child)
    top = bodies[0]
    base_pos, base_quat = t["base"]
    if not (W._is_zero(base_pos) and W._is_identity_quat(base_quat)):
        top = W.Body(name="base", pos=base_pos, quat=base_quat, children=[bodies[0]],
                     comment="DH frame 0 (the [base] pose)")
    header = ["Generated by armctl codegen/dh.py from the DH table %s; do not edit." % pathlib.Path(path).name,
              "Body i is DH frame i (%s convention); site EE is the [ee] offset from the last frame."
              % conv,
              "Joint axis/pos are written in the moving body's frame (see codegen/DH_FORMAT.md)."]
    return W.Model(name=t["name"], header=header, bodies=[top], gravity=t["gravity"],
                   rest=t["rest"])


def to_mjcf(path):
    """MJCF text equivalent to the DH table (TOML) at `path`; raises ModelError."""
    return W.write(to_model(path))
