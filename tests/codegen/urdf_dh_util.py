"""Independent references for the URDF / DH converter tests.

Nothing here imports codegen: kinematics and dynamics are recomputed from the
source formats' own definitions so that a converter bug cannot cancel out.

- `urdf_chain(text)`: a minimal URDF reader (ElementTree) giving, per link,
  its parent, the joint origin, type and axis, mass, COM and inertia tensor.
- `urdf_fk(chain, q)`: URDF semantics, T_child = T_parent . T_origin . Motion(axis, q)
  with R(rpy) = Rz(y) Ry(p) Rx(r).
- `dh_fk(table, q)`: the DH formulas (standard T = Rz Tz Tx Rx, modified
  T = Rx Tx Rz Tz) straight from a TOML table.
- `mass_matrix(...)`, `gravity(...)`: M = sum_k m_k Jv_k^T Jv_k + Jw_k^T (R I R^T) Jw_k
  with geometric COM Jacobians, and g = -sum_k m_k Jv_k^T gvec.
- `random_urdf(seed)`, `random_dh(seed)`: seeded random arms in each format.
- `load_mj(...)`, `assert_dynamics_match(...)`, `same_dynamics(...)`: steps both
  test files take (load in MuJoCo without warnings; M and g against the above;
  two generated arms agree).
"""
import math
import xml.etree.ElementTree as ET

import numpy as np


# ---------------------------------------------------------------- rotations
def rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])


def rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def rpy(r, p, y):
    return rz(y) @ ry(p) @ rx(r)


def axis_angle(axis, q):
    """Rodrigues rotation about a unit axis."""
    k = np.asarray(axis, float)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(q) * K + (1 - math.cos(q)) * K @ K


def hom(R=None, p=None):
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = R
    if p is not None:
        T[:3, 3] = p
    return T


def quat_mat(q):
    w, x, y, z = np.asarray(q, float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


# ---------------------------------------------------------------- URDF
def urdf_chain(text):
    """Links of a URDF in parent-before-child order: list of dicts
    {name, parent (index or -1 for the root's children), joint, type, T0 (4x4), axis,
     mass, com, I (3x3 link frame about COM)}; the root link itself is not listed."""
    root = ET.fromstring(text)

    def floats(s, n):
        v = [float(x) for x in s.split()]
        assert len(v) == n
        return v

    def origin(el):
        o = el.find("origin")
        if o is None:
            return np.eye(4)
        return hom(rpy(*floats(o.get("rpy", "0 0 0"), 3)), floats(o.get("xyz", "0 0 0"), 3))

    links = {l.get("name"): l for l in root.findall("link")}
    joints = root.findall("joint")
    child_of = {j.find("child").get("link"): j for j in joints}
    base = [n for n in links if n not in child_of]
    assert len(base) == 1
    out, index = [], {base[0]: -1}
    frontier = [base[0]]
    while frontier:
        p = frontier.pop(0)
        for j in joints:
            if j.find("parent").get("link") != p:
                continue
            c = j.find("child").get("link")
            ax = j.find("axis")
            axis = np.array(floats(ax.get("xyz"), 3) if ax is not None else [1.0, 0, 0])
            L = {"name": c, "parent": index[p], "joint": j.get("name"), "type": j.get("type"),
                 "T0": origin(j), "axis": axis / np.linalg.norm(axis),
                 "mass": 0.0, "com": np.zeros(3), "I": np.zeros((3, 3))}
            inr = links[c].find("inertial")
            if inr is not None:
                To = origin(inr)
                i = {k: float(inr.find("inertia").get(k)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
                I = np.array([[i["ixx"], i["ixy"], i["ixz"]], [i["ixy"], i["iyy"], i["iyz"]],
                              [i["ixz"], i["iyz"], i["izz"]]])
                L["mass"] = float(inr.find("mass").get("value"))
                L["com"] = To[:3, 3]
                L["I"] = To[:3, :3] @ I @ To[:3, :3].T
            index[c] = len(out)
            out.append(L)
            frontier.append(c)
    return out


def moving(chain):
    """Indices of the links whose parent joint moves (their order = q order)."""
    return [k for k, L in enumerate(chain) if L["type"] != "fixed"]


def urdf_fk(chain, q):
    """World pose (4x4) of every link, plus per moving joint (world axis, world anchor, type)."""
    q = list(q)
    Ts, joints, qi = [], [], 0
    for L in chain:
        Tp = np.eye(4) if L["parent"] < 0 else Ts[L["parent"]]
        Tj = Tp @ L["T0"]   # joint frame = child link frame at q = 0
        if L["type"] in ("revolute", "continuous"):
            joints.append((Tj[:3, :3] @ L["axis"], Tj[:3, 3], "revolute"))
            M = hom(axis_angle(L["axis"], q[qi]))
            qi += 1
        elif L["type"] == "prismatic":
            joints.append((Tj[:3, :3] @ L["axis"], Tj[:3, 3], "prismatic"))
            M = hom(p=L["axis"] * q[qi])
            qi += 1
        else:
            M = np.eye(4)
        Ts.append(Tj @ M)
    assert qi == len(q)
    return Ts, joints


def urdf_ancestors(chain):
    """For each link, the q indices of the moving joints on its path from the root."""
    qidx, qi = {}, 0
    for k, L in enumerate(chain):
        if L["type"] != "fixed":
            qidx[k] = qi
            qi += 1
    out = []
    for k, L in enumerate(chain):
        a = set(out[L["parent"]]) if L["parent"] >= 0 else set()
        if k in qidx:
            a.add(qidx[k])
        out.append(sorted(a))
    return out


# ---------------------------------------------------------------- DH
def dh_fk(table, q):
    """World pose of every DH frame 1..n (4x4 list), the EE pose, and per joint
    (world axis, world anchor, type): standard -> z_{i-1} through o_{i-1}; modified -> z_i through o_i."""
    conv = table["convention"]
    base = table.get("base", {})
    T = hom(quat_mat(base.get("quat", [1, 0, 0, 0])), base.get("pos", [0, 0, 0]))
    Ts, joints = [], []
    for L, qi in zip(table["link"], q):
        typ = L.get("type", "revolute")
        th = L["theta"] + (qi if typ == "revolute" else 0.0)
        d = L["d"] + (qi if typ == "prismatic" else 0.0)
        if conv == "standard":
            joints.append((T[:3, 2].copy(), T[:3, 3].copy(), typ))
            T = T @ hom(rz(th)) @ hom(p=[0, 0, d]) @ hom(p=[L["a"], 0, 0]) @ hom(rx(L["alpha"]))
        else:
            T = T @ hom(rx(L["alpha"])) @ hom(p=[L["a"], 0, 0]) @ hom(rz(th)) @ hom(p=[0, 0, d])
            joints.append((T[:3, 2].copy(), T[:3, 3].copy(), typ))
        Ts.append(T)
    ee = table.get("ee", {})
    Tee = T @ hom(quat_mat(ee.get("quat", [1, 0, 0, 0])), ee.get("pos", [0, 0, 0]))
    return Ts, Tee, joints


def dh_links(table):
    """(mass, com, I) per DH link, I as the 3x3 tensor in the link frame."""
    out = []
    for L in table["link"]:
        i = L["inertia"]
        I = np.array([[i[0], i[3], i[4]], [i[3], i[1], i[5]], [i[4], i[5], i[2]]])
        out.append((L["mass"], np.array(L["com"], float), I))
    return out


# ---------------------------------------------------------------- dynamics
def com_jacobian(T, com, joints, dofs, n):
    """(6, n) geometric Jacobian of a COM rigidly attached to frame T, moved by `dofs`."""
    c = T[:3, :3] @ com + T[:3, 3]
    J = np.zeros((6, n))
    for j in dofs:
        z, o, typ = joints[j]
        if typ == "prismatic":
            J[:3, j] = z
        else:
            J[:3, j] = np.cross(z, c - o)
            J[3:, j] = z
    return J


def mass_matrix(frames, bodies, joints, dofs_of, n):
    """M from frames (4x4 per link), bodies [(m, com, I_link)], joints, dofs per link."""
    M = np.zeros((n, n))
    for T, (m, com, I), dofs in zip(frames, bodies, dofs_of):
        if m == 0:
            continue
        J = com_jacobian(T, com, joints, dofs, n)
        R = T[:3, :3]
        M += m * J[:3].T @ J[:3] + J[3:].T @ (R @ I @ R.T) @ J[3:]
    return M


def gravity(frames, bodies, joints, dofs_of, n, gvec):
    """Torque that holds the arm still: g = -sum m Jv^T gvec (= MuJoCo qfrc_bias at dq = 0)."""
    g = np.zeros(n)
    for T, (m, com, I), dofs in zip(frames, bodies, dofs_of):
        if m:
            g -= m * com_jacobian(T, com, joints, dofs, n)[:3].T @ np.asarray(gvec)
    return g


# ---------------------------------------------------------------- MuJoCo side
def load_mj(tmp_path, text, name="model.xml"):
    """Write MJCF text to tmp_path/name and load it in MuJoCo 2.2 (no warnings allowed)."""
    import mj22   # tests/python's ctypes helper (on sys.path via tests/codegen/conftest.py)
    p = tmp_path / name
    p.write_text(text)
    m = mj22.Model(str(p))
    assert m.warnings == ""
    return m


def assert_dynamics_match(m, frames, bodies, joints, dofs_of, n, gvec):
    """MuJoCo's M (mj_fullM) and qfrc_bias (at the last forward, dq = 0) equal the
    COM-Jacobian M and g above to 1e-12 relative to their largest entry."""
    M = mass_matrix(frames, bodies, joints, dofs_of, n)
    np.testing.assert_allclose(m.fullM(), M, rtol=0, atol=1e-12 * np.abs(M).max())
    g = gravity(frames, bodies, joints, dofs_of, n, gvec)
    np.testing.assert_allclose(m.qfrc_bias(), g, rtol=0, atol=1e-12 * max(1.0, np.abs(g).max()))


def same_dynamics(a, b, n, rng, frames, n_states=10):
    """Two generated arms (armctl.arms objects) agree: T and J of `frames`, M, g and
    Cdq at random states, to 1e-10 (relative to the largest entry for M, g, Cdq)."""
    for _ in range(n_states):
        q = rng.uniform(-np.pi, np.pi, n)
        dq = rng.normal(0, 2, n)
        for f in frames:
            np.testing.assert_allclose(a.T(f, q), b.T(f, q), rtol=0, atol=1e-10)
            np.testing.assert_allclose(a.J(f, q), b.J(f, q), rtol=0, atol=1e-10)
        for fn, args in (("M", (q,)), ("g", (q,)), ("Cdq", (q, dq))):
            ra, rb = getattr(a, fn)(*args), getattr(b, fn)(*args)
            np.testing.assert_allclose(ra, rb, rtol=0, atol=1e-10 * max(1.0, np.abs(rb).max()))


# ---------------------------------------------------------------- random arms
def random_inertia(rng, full=True):
    """A random inertia tensor that is positive definite and obeys the triangle inequality
    (built from a positive second-moment distribution); diagonal unless `full`."""
    s = rng.uniform(0.01, 0.2, 3) ** 2          # second moments along principal axes
    ev = np.array([s[1] + s[2], s[0] + s[2], s[0] + s[1]]) * rng.uniform(0.5, 3.0)
    if not full:
        return np.diag(ev)
    A = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    return A @ np.diag(ev) @ A.T


def _f(x):
    return "%.17g" % x


def _fv(v):
    return " ".join(_f(x) for x in v)


def random_urdf(seed):
    """(URDF text, ndof) of a random serial arm with a fixed side branch and a tool frame.

    Covers: revolute, continuous, prismatic, fixed joints in the chain; random
    origin xyz/rpy; random unnormalised axes; default axis (absent <axis>);
    inertials with origin rpy and full tensors; massless visual-only links
    (fixed to a link with mass); a fixed side link with mass; the EE as link 'EE'.
    """
    rng = np.random.default_rng(seed)
    n = 2 + seed % 6
    lines = ['<robot name="rand%d">' % seed, '  <link name="base"/>']
    parent = "base"
    dof = 0
    k = 0
    while dof < n:
        k += 1
        name = "l%d" % k
        mass = rng.uniform(0.2, 3.0)
        I = random_inertia(rng, full=bool(rng.integers(0, 2)))
        irpy = rng.uniform(-math.pi, math.pi, 3) if rng.random() < 0.7 else np.zeros(3)
        # inertia is given in the inertial frame: I_frame = R^T I_link R
        R = rpy(*irpy)
        If = R.T @ I @ R
        lines += ['  <link name="%s">' % name,
                  '    <inertial><origin xyz="%s" rpy="%s"/><mass value="%s"/>'
                  % (_fv(rng.uniform(-0.2, 0.2, 3)), _fv(irpy), _f(mass)),
                  '      <inertia ixx="%s" ixy="%s" ixz="%s" iyy="%s" iyz="%s" izz="%s"/></inertial>'
                  % (_f(If[0, 0]), _f(If[0, 1]), _f(If[0, 2]), _f(If[1, 1]), _f(If[1, 2]), _f(If[2, 2])),
                  '    <visual><geometry><box size="0.1 0.05 0.05"/></geometry></visual>',
                  '  </link>']
        jt = ["revolute", "continuous", "prismatic", "revolute"][int(rng.integers(0, 4))]
        if k == 2 and n > 2:
            jt = "fixed"
        lines.append('  <joint name="j%d" type="%s"><parent link="%s"/><child link="%s"/>'
                     % (k, jt, parent, name))
        lines.append('    <origin xyz="%s" rpy="%s"/>'
                     % (_fv(rng.uniform(-0.4, 0.4, 3)), _fv(rng.uniform(-math.pi, math.pi, 3))))
        if jt != "fixed":
            if rng.random() < 0.8:
                lines.append('    <axis xyz="%s"/>' % _fv(rng.normal(size=3) * rng.uniform(0.5, 2)))
            if jt in ("revolute", "prismatic"):
                lines.append('    <limit lower="-1.5" upper="2" effort="%s" velocity="2"/>'
                             % _f(rng.uniform(5, 50)))
            else:
                lines.append('    <limit effort="10" velocity="3"/>')
            dof += 1
        lines.append('  </joint>')
        parent = name
    # a massless visual-only link fixed in the middle, and a massive fixed side link
    lines += ['  <link name="marker"><visual><geometry><sphere radius="0.02"/></geometry></visual></link>',
              '  <joint name="marker_fixed" type="fixed"><parent link="l1"/><child link="marker"/>',
              '    <origin xyz="0.1 0 0" rpy="0.3 0 0"/></joint>',
              '  <link name="side"><inertial><mass value="0.5"/>'
              '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>',
              '  <joint name="side_fixed" type="fixed"><parent link="l1"/><child link="side"/>',
              '    <origin xyz="0 0.1 0" rpy="0 0.4 0"/></joint>',
              '  <link name="EE"/>',
              '  <joint name="ee_fixed" type="fixed"><parent link="%s"/><child link="EE"/>' % parent,
              '    <origin xyz="%s" rpy="%s"/></joint>' % (_fv(rng.uniform(-0.1, 0.1, 3)),
                                                           _fv(rng.uniform(-1, 1, 3))),
              '</robot>']
    return "\n".join(lines) + "\n", n


def random_dh(seed, convention):
    """(TOML text, table dict) of a random DH arm: mixed revolute/prismatic rows,
    full inertias, random base and EE pose, limits, efforts."""
    rng = np.random.default_rng(1000 + seed)
    n = 2 + seed % 6
    rows, table_rows = [], []
    for i in range(n):
        typ = "prismatic" if rng.random() < 0.25 else "revolute"
        I = random_inertia(rng, full=bool(rng.integers(0, 2)))
        L = {"type": typ, "a": rng.uniform(-0.5, 0.5), "alpha": rng.uniform(-math.pi, math.pi),
             "d": rng.uniform(-0.3, 0.3), "theta": rng.uniform(-math.pi, math.pi),
             "mass": rng.uniform(0.2, 4.0), "com": list(rng.uniform(-0.2, 0.2, 3)),
             "inertia": [I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]]}
        table_rows.append(L)
        rows += ["[[link]]", 'type = "%s"' % typ]
        for k in ("a", "alpha", "d", "theta", "mass"):
            rows.append("%s = %s" % (k, repr(float(L[k]))))
        for k in ("com", "inertia"):
            rows.append("%s = [%s]" % (k, ", ".join(repr(float(x)) for x in L[k])))
        rows += ["limits = [-2.0, 2.5]", "effort = %s" % repr(float(rng.uniform(5, 100))), ""]
    bq = rng.normal(size=4)
    eq = rng.normal(size=4)
    table = {"convention": convention, "link": table_rows,
             "base": {"pos": list(rng.uniform(-0.3, 0.3, 3)), "quat": list(bq)},
             "ee": {"pos": list(rng.uniform(-0.1, 0.1, 3)), "quat": list(eq)},
             "gravity": list(rng.normal(size=3) * 5)}
    head = ['name = "randdh%d"' % seed, 'convention = "%s"' % convention,
            "gravity = [%s]" % ", ".join(repr(float(x)) for x in table["gravity"]),
            "rest = [%s]" % ", ".join(["0.1"] * n), ""]
    for sec in ("base", "ee"):
        head += ["[%s]" % sec,
                 "pos = [%s]" % ", ".join(repr(float(x)) for x in table[sec]["pos"]),
                 "quat = [%s]" % ", ".join(repr(float(x)) for x in table[sec]["quat"]), ""]
    return "\n".join(head + rows), table
