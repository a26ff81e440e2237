"""mj22: Debian's MuJoCo 2.2 (libmujoco.so.2.2.2) from Python through ctypes.

Test-side reference only: the tests compare armctl against what MuJoCo 2.2
itself computes for the same MJCF file. PyPI's `mujoco` wheels are newer
versions and are never used.

Struct offsets are not hard-coded: a tiny C shim (`mj22shim.c`, compiled
against the installed headers) looks fields up by name through MuJoCo's own
X-macros. The shim is taken from `$ARMCTL_BUILD/tests/support/libmj22shim.so`
when make has built it and it is newer than the source, otherwise compiled on
the fly into a per-user cache directory.

Every test imports it as `import mj22` (tests/conftest.py puts tests/support
on sys.path).

API (all arrays are fresh numpy copies; frames in world coordinates; matrices
row-major as MuJoCo stores them):

    m = Model("sim/models/ur5.xml")     # raises MjError on a load error
    m.warnings                          # compiler warnings text from loading ("" = none)
    m.nq, m.nv, m.nu, m.nbody, m.njnt, m.nsite, m.ngeom, m.nkey
    m.names("body"|"joint"|"geom"|"site"|"actuator"|"key")   # list, by id
    m.id(kind, name)                    # mj_name2id, KeyError if absent
    m.forward(q, dq=None)               # qpos=q, qvel=dq (or 0), ctrl=0, mj_forward
    m.xpos(body) m.xmat(body)           # body frame  (3,), (3,3)
    m.xipos(body) m.ximat(body)         # COM / principal-axis frame
    m.xanchor(joint) m.xaxis(joint)     # joint anchor and axis in world
    m.site_xpos(site) m.site_xmat(site)
    m.jac(body, point)                  # (6, nv) [jacp; jacr], point in world coords
    m.jac_site(site)                    # (6, nv) at the site origin
    m.fullM()                           # (nv, nv) from mj_fullM
    m.qfrc_bias()                       # (nv,)  (g at dq = 0; g + C dq otherwise)
    m.ncon                              # contacts after the last forward
    m.contacts()                        # [(geom1_name, geom2_name), ...]
    m.key_qpos(name)                    # (nq,)
    m.qposadr(joint) m.dofadr(joint)    # index helpers
    m.arm_dofs(body)                    # dof ids on the path world -> body, in order
    m.field(name)                       # any mjModel/mjData array field, (nr, nc)
    m.body_mass(body), m.jnt_range(joint), m.actuator_ctrlrange(act), ...

`body`, `joint`, `site` arguments accept a name or an integer id.
"""
import ctypes
import hashlib
import os
import subprocess
import tempfile

import numpy as np

_HERE = os.path.dirname(os.path.abspath(__file__))
_SHIM_SRC = os.path.join(_HERE, "mj22shim.c")

_OBJ = {"body": 1, "xbody": 2, "joint": 3, "dof": 4, "geom": 5, "site": 6,
        "camera": 7, "light": 8, "mesh": 9, "material": 13, "tendon": 17,
        "actuator": 18, "sensor": 19, "key": 23}
_COUNT = {"body": "nbody", "xbody": "nbody", "joint": "njnt", "dof": "nv",
          "geom": "ngeom", "site": "nsite", "camera": "ncam", "light": "nlight",
          "mesh": "nmesh", "material": "nmat", "tendon": "ntendon",
          "actuator": "nu", "sensor": "nsensor", "key": "nkey"}
_KIND_CTYPE = {0: ctypes.c_double, 1: ctypes.c_int, 2: ctypes.c_float,
               3: ctypes.c_ubyte, 4: ctypes.c_char}

WARNINGS = ["INERTIA", "CONTACTFULL", "CNSTRFULL", "VGEOMFULL", "BADQPOS",
            "BADQVEL", "BADQACC", "BADCTRL"]


class MjError(RuntimeError):
    """A model failed to load or a name/field does not exist."""


_libs = {}


def _mujoco():
    if "mj" not in _libs:
        lib = ctypes.CDLL("libmujoco.so.2.2.2", mode=ctypes.RTLD_GLOBAL)
        P, I, D = ctypes.c_void_p, ctypes.c_int, ctypes.POINTER(ctypes.c_double)
        lib.mj_makeData.restype = P
        lib.mj_makeData.argtypes = [P]
        lib.mj_deleteData.argtypes = [P]
        lib.mj_deleteModel.argtypes = [P]
        lib.mj_forward.argtypes = [P, P]
        lib.mj_name2id.restype = I
        lib.mj_name2id.argtypes = [P, I, ctypes.c_char_p]
        lib.mj_id2name.restype = ctypes.c_char_p
        lib.mj_id2name.argtypes = [P, I, I]
        lib.mj_fullM.argtypes = [P, D, D]
        lib.mj_jac.argtypes = [P, P, D, D, D, I]
        lib.mj_version.restype = I
        _libs["mj"] = lib
    return _libs["mj"]


def _shim_path():
    """Path of a shim .so that is up to date with mj22shim.c, compiling one if needed."""
    build = os.environ.get("ARMCTL_BUILD")
    if build:
        made = os.path.join(build, "tests", "support", "libmj22shim.so")
        if os.path.exists(made) and os.path.getmtime(made) >= os.path.getmtime(_SHIM_SRC):
            return made
    with open(_SHIM_SRC, "rb") as f:
        digest = hashlib.sha256(f.read()).hexdigest()[:16]
    cache = os.path.join(tempfile.gettempdir(), "mj22shim-%d" % os.getuid())
    os.makedirs(cache, exist_ok=True)
    out = os.path.join(cache, "libmj22shim-%s.so" % digest)
    if not os.path.exists(out):
        tmp = out + ".%d.tmp" % os.getpid()
        subprocess.run(["cc", "-std=c99", "-O2", "-fPIC", "-shared", "-o", tmp,
                        _SHIM_SRC, "-lmujoco"], check=True)
        os.replace(tmp, out)  # atomic: concurrent builders cannot see a half file
    return out


def _shim():
    if "shim" not in _libs:
        _mujoco()
        lib = ctypes.CDLL(_shim_path())
        P, I = ctypes.c_void_p, ctypes.c_int
        lib.mj22_load.restype = P
        lib.mj22_load.argtypes = [ctypes.c_char_p, ctypes.c_char_p, I]
        lib.mj22_last_warnings.restype = ctypes.c_char_p
        lib.mj22_size.restype = I
        lib.mj22_size.argtypes = [P, ctypes.c_char_p]
        lib.mj22_field.restype = I
        lib.mj22_field.argtypes = [P, P, ctypes.c_char_p, ctypes.POINTER(I),
                                   ctypes.POINTER(I), ctypes.POINTER(I), ctypes.POINTER(P)]
        lib.mj22_warning_count.restype = I
        lib.mj22_warning_count.argtypes = [P, I]
        lib.mj22_contact_geoms.restype = I
        lib.mj22_contact_geoms.argtypes = [P, I, ctypes.POINTER(I)]
        _libs["shim"] = lib
    return _libs["shim"]


def version():
    """mj_version() of the loaded library (222 for Debian's 2.2.2)."""
    return _mujoco().mj_version()


def _dptr(a):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


class Model:
    """One mjModel plus one mjData, loaded from an MJCF file."""

    def __init__(self, path):
        self._mj = _mujoco()
        self._sh = _shim()
        self.path = os.path.abspath(path)
        err = ctypes.create_string_buffer(1000)
        m = self._sh.mj22_load(self.path.encode(), err, len(err))
        if not m:
            raise MjError("%s: %s" % (path, err.value.decode(errors="replace")))
        self.warnings = self._sh.mj22_last_warnings().decode(errors="replace")
        if err.value:  # mj_loadXML also reports warnings in err
            self.warnings += err.value.decode(errors="replace")
        self._m = ctypes.c_void_p(m)
        self._d = ctypes.c_void_p(self._mj.mj_makeData(self._m))
        self._views = {}
        self._ids = {}
        for n in ("nq", "nv", "nu", "nbody", "njnt", "nsite", "ngeom", "nkey"):
            setattr(self, n, self.size(n))

    def __del__(self):
        try:
            self._mj.mj_deleteData(self._d)
            self._mj.mj_deleteModel(self._m)
        except Exception:
            pass

    # ---- raw access -----------------------------------------------------
    def size(self, name):
        """An int size field of mjModel (nq, nv, nbody, nM, ...)."""
        v = self._sh.mj22_size(self._m, name.encode())
        if v < 0:
            raise MjError("no mjModel size " + name)
        return v

    def _view(self, name):
        """numpy view (no copy) of an mjModel/mjData array field, shape (nr, nc).

        MuJoCo allocates every array once per mjModel/mjData, so the address
        found by the shim stays valid for this object's lifetime; the views
        are cached, which keeps per-call overhead to a dict lookup."""
        v = self._views.get(name)
        if v is not None:
            return v
        k, r, c, p = ctypes.c_int(), ctypes.c_int(), ctypes.c_int(), ctypes.c_void_p()
        if self._sh.mj22_field(self._m, self._d, name.encode(), ctypes.byref(k),
                               ctypes.byref(r), ctypes.byref(c), ctypes.byref(p)) != 0:
            raise MjError("no mjModel/mjData field " + name)
        if k.value not in _KIND_CTYPE:
            raise MjError("field %s has a struct type" % name)
        n = r.value * c.value
        if k.value == 4:
            v = bytes((ctypes.c_char * n).from_address(p.value)) if n else b""
            return v  # names etc.: not cached as a view, copied each time
        if n == 0:
            v = np.zeros((r.value, c.value))
        else:
            arr = (_KIND_CTYPE[k.value] * n).from_address(p.value)
            v = np.ctypeslib.as_array(arr).reshape(r.value, c.value)
        self._views[name] = v
        return v

    def field(self, name):
        """Copy of the mjModel or mjData array field `name`, shape (nr, nc)
        (bytes for char fields such as `names`)."""
        v = self._view(name)
        return v if isinstance(v, bytes) else v.copy()

    def _set(self, name, values):
        """Write values into an mjtNum array field (qpos, qvel, ctrl, ...)."""
        v = self._view(name)
        vals = np.asarray(values, dtype=float)
        if vals.size != v.size:
            raise ValueError("%s needs %d values, got %d" % (name, v.size, vals.size))
        v.reshape(-1)[:] = vals.reshape(-1)

    # ---- names and ids --------------------------------------------------
    def names(self, kind):
        """Names of all objects of a kind, indexed by id (None for unnamed)."""
        out = []
        for i in range(self.size(_COUNT[kind])):
            s = self._mj.mj_id2name(self._m, _OBJ[kind], i)
            out.append(s.decode() if s is not None else None)
        return out

    def id(self, kind, name):
        """Integer id of a named object (an int passes through)."""
        if isinstance(name, (int, np.integer)):
            return int(name)
        i = self._ids.get((kind, name))
        if i is None:
            i = self._mj.mj_name2id(self._m, _OBJ[kind], name.encode())
            if i < 0:
                raise KeyError("%s %r not in %s" % (kind, name, self.path))
            self._ids[(kind, name)] = i
        return i

    # ---- computation ----------------------------------------------------
    def forward(self, q, dq=None):
        """qpos = q (nq), qvel = dq (nv; zero if None), ctrl = 0, then mj_forward."""
        self._set("qpos", q)
        if dq is None:
            self._view("qvel")[:] = 0
        else:
            self._set("qvel", dq)
        if self.nu:
            self._view("ctrl")[:] = 0
        self._mj.mj_forward(self._m, self._d)
        return self

    @property
    def ncon(self):
        return int(self.field("ncon")[0, 0])

    def contacts(self):
        """(geom1, geom2) names (or ids when unnamed) of every active contact."""
        gn = self.names("geom")
        out = []
        g = (ctypes.c_int * 2)()
        for k in range(self.ncon):
            self._sh.mj22_contact_geoms(self._d, k, g)
            out.append(tuple(gn[i] if gn[i] is not None else i for i in g))
        return out

    def warning_counts(self):
        """{warning name: count} of MuJoCo runtime warnings raised on the data."""
        return {w: self._sh.mj22_warning_count(self._d, i) for i, w in enumerate(WARNINGS)}

    def _row(self, fname, kind, obj, shape):
        return self._view(fname)[self.id(kind, obj)].reshape(shape).copy()

    def xpos(self, body):
        return self._row("xpos", "body", body, (3,))

    def xmat(self, body):
        return self._row("xmat", "body", body, (3, 3))

    def xquat(self, body):
        return self._row("xquat", "body", body, (4,))

    def xipos(self, body):
        return self._row("xipos", "body", body, (3,))

    def ximat(self, body):
        return self._row("ximat", "body", body, (3, 3))

    def xanchor(self, joint):
        return self._row("xanchor", "joint", joint, (3,))

    def xaxis(self, joint):
        return self._row("xaxis", "joint", joint, (3,))

    def site_xpos(self, site):
        return self._row("site_xpos", "site", site, (3,))

    def site_xmat(self, site):
        return self._row("site_xmat", "site", site, (3, 3))

    def jac(self, body, point):
        """(6, nv) Jacobian [jacp; jacr] of a world-frame point moving with `body`."""
        if not hasattr(self, "_jbuf"):
            self._jbuf = np.zeros((6, self.nv))
            self._jpt = np.zeros(3)
            self._jptr = (_dptr(self._jbuf), _dptr(self._jbuf[3:]), _dptr(self._jpt))
        self._jpt[:] = point
        jp, jr, pt = self._jptr
        self._mj.mj_jac(self._m, self._d, jp, jr, pt, self.id("body", body))
        return self._jbuf.copy()

    def jac_site(self, site):
        """(6, nv) Jacobian at a site's origin."""
        s = self.id("site", site)
        return self.jac(int(self._view("site_bodyid")[s, 0]), self._view("site_xpos")[s])

    def fullM(self):
        """(nv, nv) joint-space inertia from mj_fullM (includes dof_armature)."""
        M = np.zeros((self.nv, self.nv))
        self._mj.mj_fullM(self._m, _dptr(M), _dptr(self._view("qM")))
        return M

    def qfrc_bias(self):
        return self._view("qfrc_bias").ravel().copy()

    # ---- model data helpers ----------------------------------------------
    def key_qpos(self, name):
        return self.field("key_qpos")[self.id("key", name)].copy()

    def qposadr(self, joint):
        return int(self.field("jnt_qposadr")[self.id("joint", joint), 0])

    def dofadr(self, joint):
        return int(self.field("jnt_dofadr")[self.id("joint", joint), 0])

    def body_parent(self, body):
        return int(self.field("body_parentid")[self.id("body", body), 0])

    def chain(self, body):
        """Body ids from the first body below the world down to `body`."""
        b, out = self.id("body", body), []
        while b > 0:
            out.append(b)
            b = self.body_parent(b)
        return out[::-1]

    def arm_dofs(self, body):
        """dof ids of the joints on the path world -> body, in chain order."""
        jb = self.field("jnt_bodyid").ravel()
        dofs = []
        for b in self.chain(body):
            for j in np.flatnonzero(jb == b):
                dofs.append(self.dofadr(int(j)))
        return dofs

    def body_mass(self, body):
        return float(self.field("body_mass")[self.id("body", body), 0])

    def jnt_range(self, joint):
        return self.field("jnt_range")[self.id("joint", joint)]

    def jnt_limited(self, joint):
        return bool(self.field("jnt_limited")[self.id("joint", joint), 0])

    def actuator_ctrlrange(self, act):
        return self.field("actuator_ctrlrange")[self.id("actuator", act)]

    def actuator_forcerange(self, act):
        return self.field("actuator_forcerange")[self.id("actuator", act)]

    def actuator_joint(self, act):
        """Name of the joint an actuator drives."""
        j = int(self.field("actuator_trnid")[self.id("actuator", act), 0])
        return self.names("joint")[j]
