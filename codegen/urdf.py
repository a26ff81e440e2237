"""URDF -> equivalent MJCF text (mapping rules: codegen/URDF.md).

Every URDF link becomes an MJCF body of the same name whose frame IS the link
frame, so frames keep their meaning: a joint's `origin` is the child body's
pos/quat, its axis is written in the child body frame at the body origin
(URDF puts the joint frame at the child link frame). Fixed joints become
bodies without joints (MuJoCo welds them), not merged links, so tool0-like
frames survive. What it trades off: only tree-shaped arms made of revolute,
continuous, prismatic and fixed joints; meshes and collision shapes are not
converted (visual boxes, cylinders and spheres are, as non-colliding geoms).
"""
import math
import pathlib
import xml.etree.ElementTree as ET

import numpy as np

from . import mjcf_writer as W
from .rotations import quat_from_mat, rpy_matrix
from .errors import MAX_DEPTH, ModelError, check_name, floats, read_text

EE_NAMES = ("EE", "ee_link", "tool0")   # first existing link wins, else the deepest leaf


class _Ctx:
    def __init__(self, path):
        self.path = path

    def err(self, where, msg):
        return ModelError("%s: %s: %s" % (self.path, where, msg))

    def attr(self, el, name, where, default=None, required=False):
        v = el.get(name)
        if v is None:
            if required:
                raise self.err(where, "missing required attribute '%s'" % name)
            return default
        return v

    def floats(self, text, n, where):
        v, why = floats(text, n)
        if why:
            raise self.err(where, why)
        return list(v)

    def float_attr(self, el, name, where, default=None, required=False):
        v = self.attr(el, name, where, required=required)
        if v is None:
            return default
        return self.floats(v, 1, "%s attribute '%s'" % (where, name))[0]

    def origin(self, parent_el, where):
        """(xyz, R) of an optional <origin> child (identity if absent)."""
        o = parent_el.find("origin")
        if o is None:
            return np.zeros(3), np.eye(3)
        w = where + " <origin>"
        xyz = self.floats(o.get("xyz", "0 0 0"), 3, w + " xyz")
        rpy = self.floats(o.get("rpy", "0 0 0"), 3, w + " rpy")
        return np.array(xyz), rpy_matrix(rpy)


def _inertial(cx, link_el, lname):
    """mjcf_writer.Inertial of a link's <inertial> (tensor rotated into the link frame), or None."""
    el = link_el.find("inertial")
    if el is None:
        return None
    where = "link '%s' <inertial>" % lname
    pos, R = cx.origin(el, where)
    m_el = el.find("mass")
    if m_el is None:
        raise cx.err(where, "missing <mass>")
    mass = cx.float_attr(m_el, "value", where + " <mass>", required=True)
    i_el = el.find("inertia")
    if i_el is None:
        raise cx.err(where, "missing <inertia>")
    v = {k: cx.float_attr(i_el, k, where + " <inertia>", required=True)
         for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
    I = np.array([[v["ixx"], v["ixy"], v["ixz"]],
                  [v["ixy"], v["iyy"], v["iyz"]],
                  [v["ixz"], v["iyz"], v["izz"]]])
    if mass < 0:
        raise cx.err(where + " <mass>", "negative mass %r" % mass)
    if mass == 0 and not I.any():
        return None   # an explicitly massless link
    if mass == 0:
        raise cx.err(where + " <mass>", "mass 0 with a non-zero inertia")
    bad = W.inertia_problem(I)
    if bad:
        raise cx.err(where + " <inertia>", bad)
    # MuJoCo 2.2 forbids quat with fullinertia: rotate the tensor into the link frame
    I_link = I if np.array_equal(R, np.eye(3)) else R @ I @ R.T
    return W.Inertial(mass, pos, I_link)


def _visual_geoms(cx, link_el, lname):
    geoms = []
    for k, vis in enumerate(link_el.findall("visual")):
        where = "link '%s' <visual> %d" % (lname, k + 1)
        pos, R = cx.origin(vis, where)
        g = vis.find("geometry")
        if g is None or len(g) == 0:
            raise cx.err(where, "missing <geometry>")
        shape = g[0]
        w = where + " <%s>" % shape.tag
        if shape.tag == "box":
            size = [0.5 * x for x in cx.floats(cx.attr(shape, "size", w, required=True), 3, w + " size")]
            gtype = "box"
        elif shape.tag == "cylinder":
            size = [cx.float_attr(shape, "radius", w, required=True),
                    0.5 * cx.float_attr(shape, "length", w, required=True)]
            gtype = "cylinder"
        elif shape.tag == "sphere":
            size = [cx.float_attr(shape, "radius", w, required=True)]
            gtype = "sphere"
        else:
            continue   # meshes (and anything else) are not converted
        geoms.append(W.Geom(type=gtype, size=size, pos=pos, quat=quat_from_mat(R)))
    return geoms


def parse(path, ee=None):
    """Parse and check the URDF at `path`; returns (robot name, links, joints, root, ee link)."""
    path = pathlib.Path(path)
    cx = _Ctx(path)
    try:
        root_el = ET.fromstring(read_text(path))
    except ET.ParseError as e:
        raise ModelError("%s: not well-formed XML: %s" % (path, e)) from None
    if root_el.tag != "robot":
        raise cx.err("<%s>" % root_el.tag, "the root element must be <robot>")
    name = root_el.get("name") or path.name.split(".")[0]
    if root_el.get("name") is not None:
        check_name(path, "<robot>", name)
    links = {}
    for el in root_el.findall("link"):
        ln = check_name(path, "<link>", cx.attr(el, "name", "<link>", required=True))
        if ln in links:
            raise cx.err("link '%s'" % ln, "duplicate link name")
        links[ln] = el
    if not links:
        raise cx.err("<robot>", "no <link> elements")
    joints = {}
    parent_of = {}    # child link -> joint name
    children = {ln: [] for ln in links}   # parent link -> [joint names], document order
    for el in root_el.findall("joint"):
        jn = check_name(path, "<joint>", cx.attr(el, "name", "<joint>", required=True))
        where = "joint '%s'" % jn
        if jn in joints:
            raise cx.err(where, "duplicate joint name")
        jt = cx.attr(el, "type", where, required=True)
        if jt in ("floating", "planar"):
            raise cx.err(where, "%s joints are not supported (serial arms only: revolute, "
                         "continuous, prismatic, fixed)" % jt)
        if jt not in ("revolute", "continuous", "prismatic", "fixed"):
            raise cx.err(where, "unknown joint type %r" % jt)
        if el.find("mimic") is not None:
            raise cx.err(where + " <mimic>", "mimic joints are not supported (no coupled joints in armctl's q)")
        ends = {}
        for tag in ("parent", "child"):
            e = el.find(tag)
            if e is None:
                raise cx.err(where, "missing <%s>" % tag)
            ln = cx.attr(e, "link", "%s <%s>" % (where, tag), required=True)
            if ln not in links:
                raise cx.err("%s <%s>" % (where, tag), "link %r does not exist" % ln)
            ends[tag] = ln
        if ends["child"] in parent_of:
            raise cx.err(where, "link %r already has parent joint %r: two parents (closed loop) "
                         "are not supported" % (ends["child"], parent_of[ends["child"]]))
        if ends["child"] == ends["parent"]:
            raise cx.err(where, "parent and child are the same link %r" % ends["child"])
        parent_of[ends["child"]] = jn
        children[ends["parent"]].append(jn)
        joints[jn] = {"el": el, "type": jt, "parent": ends["parent"], "child": ends["child"]}
    roots = [ln for ln in links if ln not in parent_of]
    if len(roots) != 1:
        if not roots:
            raise cx.err("<robot>", "no root link: the joints form a closed loop")
        raise cx.err("<robot>", "multiple root links %s (one tree expected)" % ", ".join(roots))
    root = roots[0]
    # reachability: a link with a parent that is not reached from the root sits on a loop
    seen, stack, depth = {root}, [root], {root: 0}
    while stack:
        ln = stack.pop()
        for jn in children[ln]:
            c = joints[jn]["child"]
            seen.add(c)
            depth[c] = depth[ln] + 1
            if depth[c] > MAX_DEPTH:
                raise cx.err("link '%s'" % c, "links nested more than %d deep (codegen's limit)" % MAX_DEPTH)
            stack.append(c)
    unreached = [ln for ln in links if ln not in seen]
    if unreached:
        raise cx.err("link '%s'" % unreached[0], "not connected to the root %r: the joints form a "
                     "closed loop" % root)
    for ln in links:
        if ln == "world" and ln != root:
            raise cx.err("link 'world'", "only the root link may be named 'world' (MuJoCo's world body)")
    if "EE" in links:
        # armctl frames share one namespace: link EE becomes the site EE (no body)
        w = "link 'EE'"
        if "EE" == root or joints[parent_of["EE"]]["type"] != "fixed" or children["EE"]:
            raise cx.err(w, "a link named EE becomes the EE site, so it must be a leaf on a "
                         "fixed joint")
        inr = links["EE"].find("inertial")
        m_el = inr.find("mass") if inr is not None else None
        if m_el is not None and cx.float_attr(m_el, "value", w + " <inertial> <mass>", default=0.0) != 0.0:
            raise cx.err(w, "a link named EE becomes the EE site, so it must be massless")
        if ee is not None and ee != "EE":
            raise cx.err("EE", "end-effector link %r given, but link 'EE' exists (it is the EE site)" % ee)
    if ee is not None:
        if ee not in links:
            raise cx.err("EE", "link %r does not exist" % ee)
        ee_link = ee
    else:
        ee_link = next((n for n in EE_NAMES if n in links), None)
        if ee_link is None:
            leaves = [ln for ln in links if not children[ln]]
            deepest = max(depth[ln] for ln in leaves)
            cands = [ln for ln in leaves if depth[ln] == deepest]
            if len(cands) > 1:
                raise cx.err("EE", "no link named %s and several deepest leaf links %s: "
                             "name the end-effector link 'EE'" % ("/".join(EE_NAMES), ", ".join(cands)))
            ee_link = cands[0]
    # the chain root -> EE must move
    ln, moving = ee_link, 0
    while ln != root:
        j = joints[parent_of[ln]]
        moving += j["type"] != "fixed"
        ln = j["parent"]
    if moving == 0:
        raise cx.err("EE", "no moving joint between the root link %r and the end-effector link %r"
                     % (root, ee_link))
    return name, links, joints, children, root, ee_link, cx


def _joint(cx, jn, j):
    el, jt = j["el"], j["type"]
    where = "joint '%s'" % jn
    if jt == "fixed":
        return None
    ax_el = el.find("axis")
    axis = [1.0, 0.0, 0.0]
    if ax_el is not None:
        axis = cx.floats(cx.attr(ax_el, "xyz", where + " <axis>", required=True), 3, where + " <axis> xyz")
    nrm = math.sqrt(sum(a * a for a in axis))
    if nrm < 1e-12:
        raise cx.err(where + " <axis>", "axis has zero length")
    axis = [a / nrm for a in axis]
    rng, effort, velocity = None, None, None
    lim = el.find("limit")
    w = where + " <limit>"
    if lim is not None:
        effort = cx.float_attr(lim, "effort", w, required=True)
        velocity = cx.float_attr(lim, "velocity", w, required=True)
        if effort <= 0:
            raise cx.err(w + " effort", "must be > 0, got %r" % effort)
        if velocity <= 0:
            raise cx.err(w + " velocity", "must be > 0, got %r" % velocity)
        lo = cx.float_attr(lim, "lower", w)
        hi = cx.float_attr(lim, "upper", w)
        if jt != "continuous" and (lo is not None or hi is not None):
            lo = 0.0 if lo is None else lo
            hi = 0.0 if hi is None else hi
            if not lo < hi:
                raise cx.err(w, "lower %r must be below upper %r" % (lo, hi))
            rng = (lo, hi)
    elif jt in ("revolute", "prismatic"):
        raise cx.err(where, "missing <limit> (required for %s joints by the URDF spec)" % jt)
    damping, friction = 0.0, 0.0
    dyn = el.find("dynamics")
    if dyn is not None:
        damping = cx.float_attr(dyn, "damping", where + " <dynamics>", default=0.0)
        friction = cx.float_attr(dyn, "friction", where + " <dynamics>", default=0.0)
        if damping < 0 or friction < 0:
            raise cx.err(where + " <dynamics>", "damping and friction must be >= 0")
    return W.Joint(name=jn, type="slide" if jt == "prismatic" else "hinge", axis=axis,
                   range=rng, damping=damping, frictionloss=friction, effort=effort,
                   velocity=velocity)


def _moving_mass(body):
    """Mass MuJoCo counts for a moving body: its own plus that of bodies welded to it."""
    m = body.inertial.mass if body.inertial is not None else 0.0
    for c in body.children:
        if not c.joints:
            m += _moving_mass(c)
    return m


def to_model(path, ee=None):
    """The mjcf_writer.Model equivalent to the URDF at `path` (EE link `ee` or the default rule)."""
    name, links, joints, children, root, ee_link, cx = parse(path, ee)

    def build(jn):
        j = joints[jn]
        ln = j["child"]
        pos, R = cx.origin(j["el"], "joint '%s'" % jn)
        if ln == "EE":
            return W.Site("EE", pos, quat_from_mat(R))
        jt = _joint(cx, jn, j)
        body = W.Body(name=ln, pos=pos, quat=quat_from_mat(R),
                      joints=[jt] if jt is not None else [],
                      inertial=_inertial(cx, links[ln], ln),
                      geoms=_visual_geoms(cx, links[ln], ln),
                      comment="link '%s' via %s joint '%s'" % (ln, j["type"], jn))
        for c in children[ln]:
            b = build(c)
            (body.sites if isinstance(b, W.Site) else body.children).append(b)
        if ln == ee_link:
            body.sites.append(W.Site("EE"))
        if body.joints and _moving_mass(body) <= 0:
            raise cx.err("link '%s'" % ln, "has no mass but moves on joint '%s' (and no link "
                         "fixed to it has mass): MuJoCo 2.2 rejects massless moving bodies; "
                         "give it an <inertial>" % jn)
        return body

    bodies = [build(jn) for jn in children[root]]
    assert not any(isinstance(b, W.Site) for b in bodies)   # parse() made EE move
    header = ["Generated by armctl codegen/urdf.py from the URDF %s; do not edit."
              % pathlib.Path(path).name,
              "Body = URDF link (same frame); fixed joints are bodies without joints; "
              "root link %r = world; %s." % (root, "link 'EE' is the site EE" if ee_link == "EE"
                                                else "site EE at link %r" % ee_link),
              "Inertia tensors are rotated into the link frame (see codegen/URDF.md)."]
    if links[root].find("inertial") is not None:
        header.append("The root link's <inertial> is fixed to the world and has been dropped.")
    return W.Model(name=name, header=header, bodies=bodies,
                   world_geoms=_visual_geoms(cx, links[root], root))


def to_mjcf(path, ee=None):
    """MJCF text equivalent to the URDF at `path`; raises ModelError naming file and element."""
    return W.write(to_model(path, ee))
