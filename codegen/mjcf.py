"""MJCF text -> codegen IR (codegen/ir.py), resolving what MuJoCo 2.2's compiler resolves.

Supported: hinge and slide joints on the world -> EE chain; body, site and
inertial orientation as quat / axisangle / euler (compiler angle, eulerseq) /
xyaxes / zaxis; joint axis, pos, ref, range, limited, armature, damping;
<inertial> with diaginertia or fullinertia (diagonalised exactly as MuJoCo's
mju_eig3 does, for the COM frame; the full tensor is used for dynamics);
nested <default> classes and childclass; several joints per body; motor /
general actuators for torque limits; a keyframe for the rest posture.
Bodies off the chain are lumped rigidly into their chain parent at their
reference pose. Anything that would make the generated model silently differ
from MuJoCo's raises ModelError naming the file and the element.

Trade-off: this is a deliberately small re-reading of MJCF, not MuJoCo's
compiler; it refuses what it does not understand rather than guessing.
"""
import math
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from typing import List, Optional

from .ir import Arm, Body, Inertial, Joint, Site
from .rotations import eig3, mat2quat, matmul, matvec, qmul, qnorm, quat2mat, transpose, vadd
from .errors import MAX_DEPTH, ModelError, check_name, floats

# ---------------------------------------------------------------- the reader

_ACTUATOR_TAGS = ("general", "motor", "position", "velocity", "intvelocity", "damper",
                  "cylinder", "muscle", "adhesion")
_BODY_CHILDREN = ("body", "joint", "freejoint", "geom", "site", "inertial", "camera", "light")
_ORIENT = {"quat", "axisangle", "xyaxes", "zaxis", "euler"}
# Elements whose name / class / childclass attributes are checked (codegen/errors.py NAME_RULE).
_NAMED = ("body", "joint", "freejoint", "site", "default")
# MuJoCo 2.2's attributes of the elements codegen reads (it rejects anything else).
_ATTRS = {
    "body": {"name", "childclass", "pos", "mocap", "user"} | _ORIENT,
    "joint": {"name", "class", "type", "group", "pos", "axis", "springdamper", "limited", "solreflimit",
              "solimplimit", "solreffriction", "solimpfriction", "stiffness", "range", "margin", "ref",
              "springref", "armature", "damping", "frictionloss", "user"},
    "freejoint": {"name", "group"},
    "inertial": {"pos", "mass", "diaginertia", "fullinertia"} | _ORIENT,
    "site": {"name", "class", "type", "group", "pos", "material", "size", "fromto", "rgba", "user"} | _ORIENT,
}


class _Reader:
    def __init__(self, text, source):
        self.source = str(source)
        try:
            self.root = ET.fromstring(text)
        except ET.ParseError as e:
            raise ModelError(f"{self.source}: not well-formed XML: {e}") from None
        if self.root.tag != "mujoco":
            raise ModelError(f"{self.source}: root element <{self.root.tag}> is not <mujoco>")
        for el in self.root.iter("include"):
            raise ModelError(f"{self.source}: <include file=\"{el.get('file', '')}\"> is not supported "
                             "(inline the included file)")
        comp = {}
        for el in self.root.findall("compiler"):
            comp.update(el.attrib)
        self.degree = comp.get("angle", "degree") == "degree"
        if comp.get("angle", "degree") not in ("degree", "radian"):
            raise ModelError(f"{self.source}: <compiler angle=\"{comp['angle']}\"> must be degree or radian")
        self.eulerseq = comp.get("eulerseq", "xyz")
        if len(self.eulerseq) != 3 or any(c not in "xyzXYZ" for c in self.eulerseq):
            raise ModelError(f"{self.source}: <compiler eulerseq=\"{self.eulerseq}\"> is invalid")
        self.inertiafromgeom = comp.get("inertiafromgeom", "auto")
        self.autolimits = comp.get("autolimits", "false") == "true"   # MuJoCo 2.2.2 default
        if comp.get("coordinate", "local") != "local":
            raise ModelError(f"{self.source}: <compiler coordinate=\"{comp['coordinate']}\"> is not supported "
                             "(only local coordinates)")
        for bad in ("settotalmass", "boundmass", "boundinertia", "balanceinertia", "fusestatic"):
            if bad in comp and comp[bad] not in ("0", "false", "-1"):
                raise ModelError(f"{self.source}: <compiler {bad}=\"{comp[bad]}\"> is not supported "
                                 "(it changes masses or bodies behind the model's back)")
        self.gravity = (0.0, 0.0, -9.81)
        for el in self.root.findall("option"):
            if "gravity" in el.attrib:
                self.gravity = self.floats(el, "gravity", 3, el.attrib)
            for fl in el.findall("flag"):
                if fl.get("gravity") == "disable":
                    self.gravity = (0.0, 0.0, 0.0)
        # default classes: name -> (parent name or None, {tag: attrib})
        self.classes = {}
        for d in self.root.findall("default"):
            self._read_default(d, None, top=True)
        if "main" not in self.classes:
            self.classes["main"] = (None, {})

    # -- helpers
    def where(self, el, attrs=None):
        a = el.attrib if attrs is None else attrs
        nm = a.get("name")
        label = ' name="%s"' % nm if nm else ""
        return f"<{el.tag}{label}>"

    def fail(self, el, msg):
        raise ModelError(f"{self.source}: {self.where(el)}: {msg}")

    def floats(self, el, key, n, attrs):
        v, why = floats(attrs[key], n)
        if why:
            self.fail(el, f"attribute {key}=\"{attrs[key]}\": {why}")
        return v

    def num(self, el, key, attrs, default):
        """The first number of attribute `key` (default if absent); ModelError if not numeric."""
        if key not in attrs:
            return default
        v = self.floats(el, key, None, attrs)
        if not v:
            self.fail(el, f"attribute {key}=\"{attrs[key]}\" needs a number")
        return v[0]

    def check_attrs(self, el):
        allowed = _ATTRS.get(el.tag)
        if allowed is None:
            return
        for k in el.attrib:
            if k not in allowed:
                self.fail(el, f"unknown attribute \"{k}\" (MuJoCo 2.2 rejects it too)")

    def check_names(self, el):
        """Every name-like attribute that can reach C or armctl's frame names (codegen/errors.py)."""
        for attr in ("name", "class", "childclass"):
            if attr in el.attrib and el.tag in _NAMED:
                check_name(self.source, "<%s>" % el.tag, el.attrib[attr], attr)

    def _read_default(self, d, parent, top=False):
        name = d.get("class", "main" if top else None)
        if name is None:
            self.fail(d, "nested <default> needs a class attribute")
        self.check_names(d)
        tags = {}
        for ch in d:
            if ch.tag == "default":
                continue
            self.check_attrs(ch)
            if ch.tag in _ACTUATOR_TAGS:
                tags.setdefault("actuator", {}).update(ch.attrib)
            else:
                tags.setdefault(ch.tag, {}).update(ch.attrib)
        self.classes[name] = (parent, tags)
        for ch in d.findall("default"):
            self._read_default(ch, name)

    def attrs(self, el, cls):
        """Element attributes with its default class chain applied."""
        c = el.get("class", cls)
        if c not in self.classes:
            self.fail(el, f"unknown default class \"{c}\"")
        chain = []
        while c is not None:
            chain.append(c)
            c = self.classes[c][0]
        tag = "actuator" if el.tag in _ACTUATOR_TAGS else el.tag
        out = {}
        for c in reversed(chain):
            out.update(self.classes[c][1].get(tag, {}))
        out.update(el.attrib)
        return out

    def angle(self, v):
        return v * math.pi / 180.0 if self.degree else v

    def orientation(self, el, a):
        """Unit quaternion from whichever orientation attribute is present."""
        forms = [k for k in ("quat", "axisangle", "euler", "xyaxes", "zaxis") if k in a]
        own = [k for k in forms if k in el.attrib]
        if len(own) > 1:
            self.fail(el, f"more than one orientation attribute ({', '.join(own)})")
        if own:
            forms = own
        if not forms:
            return (1.0, 0.0, 0.0, 0.0)
        f = forms[0]
        if f == "quat":
            q = self.floats(el, f, 4, a)
            if math.sqrt(sum(x * x for x in q)) < 1e-10:
                self.fail(el, "quat has zero norm")
            return qnorm(q)
        if f == "axisangle":
            v = self.floats(el, f, 4, a)
            n = math.sqrt(sum(x * x for x in v[:3]))
            if n < 1e-10:
                self.fail(el, "axisangle axis has zero norm")
            ang = self.angle(v[3])
            s = math.sin(ang / 2) / n
            return qnorm((math.cos(ang / 2), v[0] * s, v[1] * s, v[2] * s))
        if f == "euler":
            e = self.floats(el, f, 3, a)
            q = (1.0, 0.0, 0.0, 0.0)
            for i, ch in enumerate(self.eulerseq):
                ang = self.angle(e[i])
                tmp = [math.cos(ang / 2), 0.0, 0.0, 0.0]
                tmp[1 + "xyz".index(ch.lower())] = math.sin(ang / 2)
                q = qmul(q, tmp) if ch.islower() else qmul(tmp, q)
            return qnorm(q)
        if f == "xyaxes":
            v = self.floats(el, f, 6, a)
            x = list(v[:3])
            nx = math.sqrt(sum(t * t for t in x))
            if nx < 1e-10:
                self.fail(el, "xyaxes x axis has zero norm")
            x = [t / nx for t in x]
            y = list(v[3:])
            d = sum(x[i] * y[i] for i in range(3))
            y = [y[i] - x[i] * d for i in range(3)]
            ny = math.sqrt(sum(t * t for t in y))
            if ny < 1e-10:
                self.fail(el, "xyaxes y axis is parallel to x")
            y = [t / ny for t in y]
            z = [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]]
            R = [[x[0], y[0], z[0]], [x[1], y[1], z[1]], [x[2], y[2], z[2]]]
            return mat2quat(R)
        v = self.floats(el, "zaxis", 3, a)
        n = math.sqrt(sum(t * t for t in v))
        if n < 1e-10:
            self.fail(el, "zaxis has zero norm")
        z = [t / n for t in v]
        axis = [-z[1], z[0], 0.0]          # (0,0,1) x z
        s = math.sqrt(axis[0] ** 2 + axis[1] ** 2)
        if s < 1e-10:
            axis = [1.0, 0.0, 0.0]
        else:
            axis = [t / s for t in axis]
        ang = math.atan2(s, z[2])
        return qnorm((math.cos(ang / 2), axis[0] * math.sin(ang / 2), axis[1] * math.sin(ang / 2),
                      axis[2] * math.sin(ang / 2)))


def _is_true(v, has_range, autolimits):
    if v == "true":
        return True
    if v == "false":
        return False
    return autolimits and has_range


@dataclass
class _Node:
    """One body of the MJCF tree (id 0 = the worldbody), in MuJoCo's preorder."""
    el: ET.Element
    id: int
    parent: Optional[int]
    cls: str                   # the default class its own children take (childclass applied)
    children: List[int] = field(default_factory=list)
    joints: List[tuple] = field(default_factory=list)   # (element, attributes, type, qpos address)
    sites: List[tuple] = field(default_factory=list)    # (element, attributes)

    @property
    def name(self):
        return self.el.get("name") or f"body{self.id}"


_NQ = {"hinge": 1, "slide": 1, "ball": 4, "free": 7}


def _tree(r, world):
    """Pass 1: every body in MuJoCo's preorder with its joints (qpos addresses) and sites,
    iteratively (a deep file must not exhaust Python's stack). Returns (nodes, nq)."""
    for ch in world.iter():
        r.check_attrs(ch)
        r.check_names(ch)
    nodes, nq = [], 0
    stack = [(world, "main", None, 0)]
    while stack:
        el, cls, parent, depth = stack.pop()
        if depth > MAX_DEPTH:
            r.fail(el, f"bodies nested more than {MAX_DEPTH} deep (codegen's limit)")
        inner = el.get("childclass", cls) if el.tag == "body" else cls
        if inner is not None and inner not in r.classes:
            r.fail(el, f"unknown childclass \"{inner}\"")
        n = _Node(el, len(nodes), parent, inner)
        nodes.append(n)
        if parent is not None:
            nodes[parent].children.append(n.id)
        for ch in el:
            if ch.tag in ("joint", "freejoint"):
                a = r.attrs(ch, inner) if ch.tag == "joint" else dict(ch.attrib)
                jt = "free" if ch.tag == "freejoint" else a.get("type", "hinge")
                if jt not in _NQ:
                    r.fail(ch, f"unknown joint type \"{jt}\"")
                n.joints.append((ch, a, jt, nq))
                nq += _NQ[jt]
            elif ch.tag == "site":
                n.sites.append((ch, r.attrs(ch, inner)))
        stack.extend((ch, inner, n.id, depth + 1) for ch in reversed(el.findall("body")))
    return nodes, nq


def _chain(nodes, ee, src):
    """Pass 2: body ids from the world to the body carrying site `ee` (world excluded)."""
    ee_node = None
    for n in nodes:
        for el, a in n.sites:
            if a.get("name") == ee:
                ee_node = n
    if ee_node is None:
        raise ModelError(f"{src}: no <site name=\"{ee}\"> (the end effector; choose another with --ee)")
    if ee_node.id == 0:
        raise ModelError(f"{src}: <site name=\"{ee}\"> is on the worldbody; the EE must be on a moving body")
    ids = []
    i = ee_node.id
    while i != 0:
        ids.append(i)
        i = nodes[i].parent
    return ids[::-1]


def _torque_limits(r, nodes):
    """Pass 3: {joint name: symmetric torque limit} summed over the actuators on each joint."""
    jnames = {a["name"] for n in nodes for _, a, _, _ in n.joints if a.get("name")}
    tau = {}
    act = r.root.find("actuator")
    for el in (act if act is not None else []):
        if el.tag not in _ACTUATOR_TAGS:
            continue
        a = r.attrs(el, "main")
        jn = a.get("joint") or a.get("jointinparent")
        if jn is None:
            continue
        if jn not in jnames:
            r.fail(el, f"actuator on unknown joint \"{jn}\"")
        lim = float("inf")
        if "forcerange" in a and _is_true(a.get("forcelimited"), True, r.autolimits):
            fr = r.floats(el, "forcerange", 2, a)
            lim = max(abs(fr[0]), abs(fr[1]))
        # force = gain * gear * ctrl bounds the torque only for a fixed gain without bias
        # (motor; general with its default gaintype/biastype); position, velocity, ... servos
        # add a state-dependent bias, so only their forcerange bounds them.
        affine = el.tag == "general" and (a.get("gaintype", "fixed") != "fixed" or
                                          a.get("biastype", "none") != "none")
        if el.tag in ("motor", "general") and not affine and "ctrlrange" in a and \
                _is_true(a.get("ctrllimited"), True, r.autolimits):
            cr = r.floats(el, "ctrlrange", 2, a)
            gear = r.num(el, "gear", a, 1.0)
            gain = r.num(el, "gainprm", a, 1.0) if el.tag == "general" else 1.0
            lim = min(lim, max(abs(cr[0]), abs(cr[1])) * abs(gear) * abs(gain))
        tau[jn] = tau.get(jn, 0.0) + lim
    return tau


def _check_children(r, n):
    for ch in n.el:
        if ch.tag not in _BODY_CHILDREN:
            r.fail(ch, f"element <{ch.tag}> inside body \"{n.name}\" is not supported")


def _triangle(r, iel, d):
    if d[0] + d[1] < d[2] or d[0] + d[2] < d[1] or d[1] + d[2] < d[0]:
        r.fail(iel, f"inertia {d[0]:g} {d[1]:g} {d[2]:g} violates the triangle inequality A + B >= C "
               "(MuJoCo 2.2 rejects it)")
    if min(d) < 0:
        r.fail(iel, "negative inertia")


def _inertial(r, n, moving):
    """(Inertial or None, full tensor about COM in body frame) of one body's own inertia."""
    el = n.el
    iel = el.find("inertial")
    has_geom = el.find("geom") is not None
    if r.inertiafromgeom == "true" and moving:
        r.fail(el, "compiler inertiafromgeom=\"true\" makes MuJoCo compute the mass of body "
               f"\"{n.name}\" from its geoms; give every moving body an <inertial> and "
               "set inertiafromgeom=\"auto\" or \"false\"")
    if iel is None:
        if has_geom and r.inertiafromgeom != "false":
            if moving:
                r.fail(el, f"body \"{n.name}\" has no <inertial>, so MuJoCo would infer its mass "
                       "from its geoms, which codegen does not do; add an <inertial> (or set "
                       "<compiler inertiafromgeom=\"false\">)")
            return None, None
        return Inertial(0.0, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0)), [[0.0] * 3 for _ in range(3)]
    a = dict(iel.attrib)
    if "pos" not in a:
        r.fail(iel, "needs pos")
    if "mass" not in a:
        r.fail(iel, "needs mass")
    pos = r.floats(iel, "pos", 3, a)
    mass = r.num(iel, "mass", a, 0.0)
    if mass < 0:
        r.fail(iel, "negative mass")
    q = r.orientation(iel, a)
    if "fullinertia" in a:
        if "diaginertia" in a:
            r.fail(iel, "has both diaginertia and fullinertia")
        if any(k in a for k in _ORIENT):
            r.fail(iel, "fullinertia with an orientation (quat/euler/...) is rejected by MuJoCo 2.2; "
                   "give the tensor in body coordinates")
        f = r.floats(iel, "fullinertia", 6, a)
        full = [[f[0], f[3], f[4]], [f[3], f[1], f[5]], [f[4], f[5], f[2]]]
        ev, eq = eig3(full)
        if ev[2] <= 0:
            r.fail(iel, "fullinertia is not positive definite")
        _triangle(r, iel, ev)
        # Dynamics use the tensor MuJoCo itself integrates: its principal
        # moments in its principal frame. mju_eig3 stops once a Jacobi rotation
        # is below ~1.4e-6 rad, so this differs from `full` by up to ~1e-7
        # relative; matching the simulator is what keeps sim and control equal.
        iq = qnorm(qmul(q, eq))
        Rq = quat2mat(iq)
        D = [[ev[0], 0, 0], [0, ev[1], 0], [0, 0, ev[2]]]
        tensor = matmul(matmul(Rq, D), transpose(Rq))
        return Inertial(mass, pos, iq, tuple(ev)), tensor
    if "diaginertia" not in a:
        r.fail(iel, "needs diaginertia or fullinertia")
    dg = r.floats(iel, "diaginertia", 3, a)
    _triangle(r, iel, dg)
    Rq = quat2mat(q)
    D = [[dg[0], 0, 0], [0, dg[1], 0], [0, 0, dg[2]]]
    return Inertial(mass, pos, q, dg), matmul(matmul(Rq, D), transpose(Rq))


def _joints(r, n, tau):
    """The ir.Joints of chain body n, resolved (units, defaults, limits, actuator torque limit)."""
    joints = []
    for jel, ja, jt, qa in n.joints:
        if jt in ("ball", "free"):
            r.fail(jel, f"{jt} joint in the arm chain (body \"{n.name}\") is not supported; "
                   "only hinge and slide joints")
        jname = ja.get("name") or f"joint{qa}"
        axis = r.floats(jel, "axis", 3, ja) if "axis" in ja else (0.0, 0.0, 1.0)
        na = math.sqrt(sum(x * x for x in axis))
        if na < 1e-10:
            r.fail(jel, "axis has zero norm")
        axis = tuple(x / na for x in axis)
        jpos = r.floats(jel, "pos", 3, ja) if "pos" in ja else (0.0, 0.0, 0.0)
        ref = r.num(jel, "ref", ja, 0.0)
        rng = r.floats(jel, "range", 2, ja) if "range" in ja else (0.0, 0.0)
        if jt == "hinge":
            ref = r.angle(ref)
            rng = (r.angle(rng[0]), r.angle(rng[1]))
        if "range" in ja and ja.get("limited", "auto") == "auto" and not r.autolimits:
            r.fail(jel, "has range but not limited (MuJoCo 2.2 rejects this too); set limited "
                   "or <compiler autolimits=\"true\">")
        limited = _is_true(ja.get("limited"), "range" in ja, r.autolimits)
        if limited and rng[0] >= rng[1]:
            r.fail(jel, "limited joint needs range lo < hi")
        if r.num(jel, "stiffness", ja, 0.0) != 0:
            r.fail(jel, f"stiffness=\"{ja['stiffness']}\" on a chain joint is not supported "
                   "(a spring is not part of M, g or C)")
        joints.append(Joint(jname, jt, axis, jpos, ref, limited, rng,
                            r.num(jel, "armature", ja, 0.0), r.num(jel, "damping", ja, 0.0),
                            tau.get(jname, float("inf"))))
    return joints


def _lump(r, nodes, n, chain_set, moving, own):
    """Pass 4b: chain body n's dynamics with every off-chain subtree below it merged in rigidly
    at its reference pose. own = (mass, com, tensor) of n itself; returns (mass, com, tensor,
    names of the lumped bodies in preorder)."""
    parts = [own]
    lumped = []
    I3 = [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]]
    stack = [(cid, I3, (0.0, 0.0, 0.0)) for cid in reversed(n.children) if cid not in chain_set]
    while stack:
        cid, R, t = stack.pop()
        c = nodes[cid]
        _check_children(r, c)
        ca = dict(c.el.attrib)
        cpos = r.floats(c.el, "pos", 3, ca) if "pos" in ca else (0.0, 0.0, 0.0)
        R2 = matmul(R, quat2mat(r.orientation(c.el, ca)))
        t2 = vadd(t, matvec(R, cpos))
        ci, ct = _inertial(r, c, moving)
        lumped.append(c.name)
        if ci is not None and ci.mass > 0:
            parts.append((ci.mass, vadd(t2, matvec(R2, ci.pos)), matmul(matmul(R2, ct), transpose(R2))))
        stack.extend((g, R2, t2) for g in reversed(c.children))
    mass, com, Ic = own
    if len(parts) > 1:
        mt = sum(p[0] for p in parts)
        if mt > 0:
            ct = tuple(sum(p[0] * p[1][i] for p in parts) / mt for i in range(3))
            Itot = [[0.0] * 3 for _ in range(3)]
            for m_, c_, I_ in parts:
                d = [c_[i] - ct[i] for i in range(3)]
                dd = sum(x * x for x in d)
                for i in range(3):
                    for j in range(3):
                        Itot[i][j] += I_[i][j] + m_ * ((dd if i == j else 0.0) - d[i] * d[j])
            mass, com, Ic = mt, ct, Itot
    return mass, com, Ic, lumped


def _sites(r, n):
    sites = []
    for sel, sa in n.sites:
        if not sa.get("name"):
            continue
        if "fromto" in sa:
            r.fail(sel, "site fromto is not supported (give pos and an orientation)")
        spos = r.floats(sel, "pos", 3, sa) if "pos" in sa else (0.0, 0.0, 0.0)
        sites.append(Site(sa["name"], spos, r.orientation(sel, sa)))
    return sites


def _bodies(r, nodes, chain_ids, tau):
    """Pass 4: the ir.Bodies of the chain, world -> EE, with their side branches lumped in."""
    chain_set = set(chain_ids)
    bodies = []
    moving = False
    for nid in chain_ids:
        n = nodes[nid]
        el = n.el
        _check_children(r, n)
        a = dict(el.attrib)
        if a.get("mocap") == "true":
            r.fail(el, "a mocap body in the arm chain is not supported (its pose is not a function of q)")
        pos = r.floats(el, "pos", 3, a) if "pos" in a else (0.0, 0.0, 0.0)
        quat = r.orientation(el, a)
        joints = _joints(r, n, tau)
        moving = moving or bool(joints)
        inert, tensor = _inertial(r, n, moving)
        own = (inert.mass if inert else 0.0, inert.pos if inert else (0.0, 0.0, 0.0),
               tensor if tensor else [[0.0] * 3 for _ in range(3)])
        mass, com, Ic, lumped = _lump(r, nodes, n, chain_set, moving, own)
        bodies.append(Body(n.name, nid, pos, quat, joints, inert, mass, com, Ic, _sites(r, n), lumped))
    return bodies


def _check_constraints(r, bodies):
    """Pass 5: tendons and equality constraints must not touch the chain."""
    chain_joint_names = {j.name for b in bodies for j in b.joints}
    chain_body_names = {b.name for b in bodies}
    for sec in ("tendon", "equality"):
        s = r.root.find(sec)
        if s is None:
            continue
        for el in s.iter():
            for key in ("joint", "joint1", "joint2"):
                if el.get(key) in chain_joint_names:
                    r.fail(el, f"<{sec}> element touches chain joint \"{el.get(key)}\"; "
                           "constraints and tendons on the arm are not supported")
            for key in ("body1", "body2"):
                if el.get(key) in chain_body_names:
                    r.fail(el, f"<{sec}> element touches chain body \"{el.get(key)}\"; not supported")


def _rest(r, nodes, chain_ids, joints, nq):
    """Pass 6: the rest posture, keyframe "rest" (or "home", or the first), else qpos0 (= ref)."""
    jadr = [qa for nid in chain_ids for _, _, _, qa in nodes[nid].joints]
    q_rest = [j.ref for j in joints]
    kf = r.root.find("keyframe")
    if kf is not None:
        keys = kf.findall("key")
        pick = None
        for want in ("rest", "home"):
            for k in keys:
                if k.get("name") == want and pick is None:
                    pick = k
        if pick is None and keys:
            pick = keys[0]
        if pick is not None and "qpos" in pick.attrib:
            qp = r.floats(pick, "qpos", None, pick.attrib)
            if len(qp) != nq:
                r.fail(pick, f"qpos has {len(qp)} numbers, the model has nq = {nq}")
            q_rest = [qp[a] for a in jadr]
    return q_rest


def parse(text, source, ee="EE", name=None):
    """Parse MJCF `text` (read from `source`) into an ir.Arm ending at site `ee`."""
    r = _Reader(text, source)
    src = r.source
    world = r.root.find("worldbody")
    if world is None:
        raise ModelError(f"{src}: no <worldbody>")
    nodes, nq = _tree(r, world)
    chain_ids = _chain(nodes, ee, src)
    tau = _torque_limits(r, nodes)
    bodies = _bodies(r, nodes, chain_ids, tau)
    _check_constraints(r, bodies)
    joints = [j for b in bodies for j in b.joints]
    q_rest = _rest(r, nodes, chain_ids, joints, nq)

    if len(set(j.name for j in joints)) != len(joints):
        raise ModelError(f"{src}: duplicate joint names in the chain")
    model = r.root.get("model", "arm")
    if name is None:
        name = re.sub(r"\W", "_", model)
    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]{0,63}", name):
        raise ModelError(f"{src}: arm name {name!r} is not a C identifier of at most 64 characters")
    if not joints:
        raise ModelError(f"{src}: no joints between the world and site \"{ee}\"")
    if len(joints) > 16:
        raise ModelError(f"{src}: {len(joints)} joints between the world and site \"{ee}\"; "
                         "armctl supports at most ARMCTL_NMAX = 16")
    return Arm(name, src, model, bodies, ee, tuple(r.gravity), q_rest)
