"""armctl.arms: generated arm dynamics from Python, in abr_control's spelling.

    arm = armctl.arms.load("ur5")              # a shipped arm (sim/models/ur5.xml)
    arm = armctl.arms.load("path/to/arm.xml")  # any model file codegen reads
    arm.Tx("EE", q), arm.J("EE", q), arm.M(q), arm.g(q), arm.Cdq(q, dq), ...

The maths is the generated C (codegen/); this module only validates input,
calls it through ctypes and shapes the results. Generated code is found or
built like this:
- a shipped name uses $ARMCTL_BUILD/arms/NAME/libNAME.so when its embedded
  content hash matches the current model file and generator (make keeps it
  current), else falls back to the cache;
- otherwise the arm is generated and compiled into the cache
  ($ARMCTL_CACHE or ~/.cache/armctl/arms, entry <key>-<name>, key = sha256
  of model file + generator sources). It is built in a private temporary directory and moved
  into place with an atomic rename, so concurrent loads are safe (the loser
  of the race uses the winner's copy);
- a cache entry is trusted only if its folder, library and checksum file
  are the current user's, are no symlinks and are not writable by group or
  others, the library is an ELF file whose sha256 is the one written with
  it, and, once loaded, its descriptor's name and source_hash are the
  entry's (issue 16). Anything else (a planted, foreign, truncated or
  half-deleted entry) is rebuilt and atomically replaces it.

Frame names: body frames by body name (MuJoCo xpos/xmat), "<body>:com" for
the centre-of-mass / principal-axis frame (xipos/ximat), "<joint>:anchor"
(xanchor, with the body's orientation), sites by name (site_xpos/site_xmat).

Differences from abr_control (see codegen/README.md): g HOLDS the arm
(+g; abr_control's g is subtracted), J of a body name is the body frame's
(abr_control's link names are COM frames: use "<body>:com"), quaternions
have w >= 0, everything is float64.
"""
import ctypes
import hashlib
import os
import pathlib
import shutil
import stat
import tempfile

import numpy as np

from . import _ffi, _lib

REPO = _lib.REPO
MODELS = REPO / "sim" / "models"

_dp = ctypes.POINTER(ctypes.c_double)
# The functions' double * arguments are declared void * (same ABI) and get the
# array's address as an int: a.ctypes.data is 1 us cheaper per argument than
# a.ctypes.data_as(POINTER(c_double)), which was a third of a call's cost.
_vp = _ffi.V
_TF = ctypes.CFUNCTYPE(ctypes.c_int, _vp, ctypes.c_int, _vp)
_JF = ctypes.CFUNCTYPE(ctypes.c_int, _vp, ctypes.c_int, _vp, _vp)
_DJF = ctypes.CFUNCTYPE(ctypes.c_int, _vp, _vp, ctypes.c_int, _vp, _vp)
_MF = ctypes.CFUNCTYPE(None, _vp, _vp)
_CF = ctypes.CFUNCTYPE(None, _vp, _vp, _vp)
_CVF = ctypes.CFUNCTYPE(None, _vp, _vp, _vp, _vp)
_OF = ctypes.CFUNCTYPE(ctypes.c_int, _vp, _vp, ctypes.c_int, _vp, _vp, _vp, _vp, _vp, _vp)


# ARMCTL_MODEL_ABI_VERSION of the core/include/armctl/model.h that _Model mirrors.
ABI_VERSION = 2


class ABIError(RuntimeError):
    """A generated arm library whose descriptor was built against another model.h."""


class _Model(ctypes.Structure):
    """Mirror of armctl_model (core/include/armctl/model.h), one row per field in
    the header's order; its size is checked against the C's sizeof(armctl_model)
    before the first arm is read (_check_mirrors). Bump ABI_VERSION with the header's."""
    _fields_ = [
        # ---- armctl_model fields, in model.h order --------------------------
        ("abi_version", ctypes.c_int),     # ARMCTL_MODEL_ABI_VERSION it was built against
        ("struct_size", ctypes.c_int),     # its sizeof(armctl_model)
        ("name", ctypes.c_char_p),
        ("source", ctypes.c_char_p),
        ("source_hash", ctypes.c_char_p),
        ("ndof", ctypes.c_int),
        ("nframes", ctypes.c_int),
        ("ee_frame", ctypes.c_int),
        ("frame_names", ctypes.POINTER(ctypes.c_char_p)),
        ("frame_kinds", ctypes.POINTER(ctypes.c_int)),
        ("joint_names", ctypes.POINTER(ctypes.c_char_p)),
        ("joint_types", ctypes.POINTER(ctypes.c_int)),
        ("joint_limited", ctypes.POINTER(ctypes.c_int)),
        ("q_min", _dp),
        ("q_max", _dp),
        ("tau_max", _dp),
        ("q_rest", _dp),
        ("armature", _dp),
        ("damping", _dp),
        ("gravity", ctypes.c_double * 3),
        ("T", _TF),
        ("J", _JF),
        ("dJ", _DJF),
        ("M", _MF),
        ("g", _MF),
        ("C", _CF),
        ("Cdq", _CF),
        ("Cv", _CVF),
        ("osc_terms", _OF),
        # ---- end of armctl_model --------------------------------------------
    ]


# Mirrors of model.h's enums: the name of each value, in value order.
KINDS = ("body", "com", "joint", "site")   # ARMCTL_FRAME_BODY ... ARMCTL_FRAME_SITE
JOINT_TYPES = ("hinge", "slide")           # ARMCTL_JOINT_HINGE, ARMCTL_JOINT_SLIDE
_checked = []


def _check_mirrors():
    """_Model's size and the two enum mirrors against the C, once, before any
    descriptor is read. An arm can be used from the cache with no core build
    ($ARMCTL_BUILD without libarmctl.so); then there is no C to compare with
    here, and the tests' check (tests/python/test_ffi.py) is what holds."""
    if _checked or not _lib.built():
        return
    _ffi.check_struct("armctl_model", _Model)
    if _ffi.const("ARMCTL_MODEL_ABI_VERSION") != ABI_VERSION:
        raise ABIError("armctl.arms mirrors model.h ABI version %d, the core was built with %d"
                       % (ABI_VERSION, _ffi.const("ARMCTL_MODEL_ABI_VERSION")))
    _ffi.check_enum("ARMCTL_FRAME_", KINDS)
    _ffi.check_enum("ARMCTL_JOINT_", JOINT_TYPES)
    _checked.append(True)


def _codegen():
    # imported on first use (SymPy is slow to import); codegen is the armctl-codegen
    # package (pyproject.toml at the repo root), installed editable by `make deps`
    import codegen.build
    return codegen.build


def cache_root():
    env = os.environ.get("ARMCTL_CACHE")
    if env:
        return pathlib.Path(env)
    return pathlib.Path.home() / ".cache" / "armctl" / "arms"


def _abi_problem(d):
    """Why descriptor d was not built against the model.h _Model mirrors, or None.
    Reads only the first two fields, which every ABI version keeps in place."""
    if d.abi_version != ABI_VERSION or d.struct_size != ctypes.sizeof(_Model):
        return ("descriptor ABI version %d, size %d bytes; this armctl expects version %d, %d bytes "
                "(built against another core/include/armctl/model.h: regenerate the arm)"
                % (d.abi_version, d.struct_size, ABI_VERSION, ctypes.sizeof(_Model)))
    return None


def _read_hash(so, name):
    _check_mirrors()
    try:
        lib = ctypes.CDLL(str(so))
        d = _Model.in_dll(lib, name + "_model")
    except (OSError, ValueError):  # not loadable, or no NAME_model in it
        return None, None
    if _abi_problem(d):           # stale build: regenerate into the cache instead
        return None, None
    return lib, d.source_hash.decode()


def _locate(path, name, ee, build_first):
    """(ctypes lib, content key) of the compiled arm for model file `path`."""
    cb = _codegen()
    key = cb.source_key(path)
    if ee != "EE":
        key = hashlib.sha256((key + "\0ee=" + ee).encode()).hexdigest()
    if build_first and ee == "EE":
        so = _lib.build_dir() / "arms" / name / ("lib%s.so" % name)
        if so.exists():
            lib, h = _read_hash(so, name)
            if h == key:
                return lib, key
    root = cache_root()
    # The arm name is part of the entry: two files with the same bytes but
    # different names (so different C prefixes) must not share one entry.
    final = root / ("%s-%s" % (key, name))
    so = final / ("lib%s.so" % name)
    wrong_arm = False
    if _entry_trusted(final, so):
        lib = ctypes.CDLL(str(so))
        if _descriptor_matches(lib, name, key):
            return lib, key
        wrong_arm = True
    return _build_entry(cb, path, name, ee, key, root, final, wrong_arm), key


# ---- cache trust (issue 16 defects 1 and 2) ---------------------------------

def _private(p):
    """p (lstat) is the current user's, no symlink, not writable by group or others."""
    st = os.lstat(p)
    return (not stat.S_ISLNK(st.st_mode) and st.st_uid == os.getuid()
            and not st.st_mode & (stat.S_IWGRP | stat.S_IWOTH))


def _checksum_file(so):
    return so.with_name(so.name + ".sha256")


def _entry_trusted(entry, so):
    """Whether cache entry `entry` may be loaded at all (before dlopen, which is
    where a planted library runs and a truncated one dies with SIGBUS)."""
    try:
        if not all(_private(p) for p in (entry, so, _checksum_file(so))):
            return False
        data = so.read_bytes()
        return data[:4] == b"\x7fELF" and \
            hashlib.sha256(data).hexdigest() == _checksum_file(so).read_text().strip()
    except (OSError, UnicodeDecodeError):
        return False


def _descriptor_matches(lib, name, key):
    """The loaded library is the entry's arm: descriptor NAME_model with this
    name and source_hash (the key), built against the model.h this module
    mirrors (abi_version / struct_size; the mirror itself is checked against
    the C by _check_mirrors)."""
    _check_mirrors()
    try:
        d = _Model.in_dll(lib, name + "_model")
    except ValueError:
        return False
    return _abi_problem(d) is None and d.name == name.encode() and d.source_hash == key.encode()


def _build_entry(cb, path, name, ee, key, root, final, wrong_arm=False):
    """Generate the arm into a private folder, write its checksum, move the
    folder into place as `final`, replacing an untrusted or broken entry
    atomically (the old one is renamed aside first; wrong_arm: `final` is
    trusted but holds another arm), then load it and check its descriptor.
    Returns the loaded library (the cached one, or the private copy when the
    bad entry cannot be replaced)."""
    root.mkdir(parents=True, exist_ok=True)
    tmp = pathlib.Path(tempfile.mkdtemp(prefix=".tmp-" + name + "-", dir=root))
    os.chmod(tmp, 0o755)
    so_name = "lib%s.so" % name
    try:
        cb.generate(path, name, tmp, ee=ee, shared=True, progress=False, key=key)
        so = tmp / so_name
        _checksum_file(so).write_text(hashlib.sha256(so.read_bytes()).hexdigest() + "\n")
        os.chmod(so, 0o755)   # whatever the umask: _entry_trusted wants them private
        os.chmod(_checksum_file(so), 0o644)
        lib = None
        if wrong_arm:
            # this process has dlopen()ed the bad library under final's path, and
            # dlopen would hand that back for the path: load from the private one
            lib = ctypes.CDLL(str(so))
        use = final / so_name
        try:
            os.rename(tmp, final)
        except OSError:
            # a trusted entry there now is a concurrent winner's copy, unless it is the bad one
            if wrong_arm or not _entry_trusted(final, use):
                if not _replace_entry(tmp, final):
                    use = so   # not replaceable: this process uses its private copy
        if lib is None:
            lib = ctypes.CDLL(str(use))
        if not _descriptor_matches(lib, name, key):
            raise RuntimeError("armctl.arms: the library built for %s does not carry its name %s "
                               "and key %s" % (path, name, key))
        return lib
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)


def _replace_entry(tmp, final):
    """Move the bad entry `final` aside and `tmp` into its place (each step a
    rename, so the entry name never shows a half-written folder). False if
    that is not possible (say a sticky cache root and a foreign entry): the
    arm is then used uncached."""
    aside = final.with_name(".bad-%s-%d-%s" % (final.name, os.getpid(), os.urandom(4).hex()))
    try:
        os.rename(final, aside)
    except OSError:
        return False
    try:
        os.rename(tmp, final)
    except OSError:
        pass   # another process put its own new copy there first
    shutil.rmtree(aside, ignore_errors=True)
    return True


def load(name_or_path, ee="EE"):
    """An Arm for a shipped arm name (sim/models/NAME.xml) or any model file path.
    ee: the end effector, an MJCF site or a URDF link (codegen.sources.to_mjcf)."""
    s = str(name_or_path)
    p = pathlib.Path(s)
    if not p.is_file() and (MODELS / (s + ".xml")).exists() and os.sep not in s:
        path = MODELS / (s + ".xml")
        name = s
        build_first = True
    else:
        if not p.is_file():
            raise FileNotFoundError("armctl.arms.load: %s is neither a shipped arm (%s) nor a file"
                                    % (s, ", ".join(sorted(x.stem for x in MODELS.glob("*.xml")))))
        path = p.resolve()
        name = _codegen().default_name(p)
        build_first = path.parent == MODELS.resolve() and path.suffix == ".xml"
    lib, key = _locate(path, name, ee, build_first)
    return Arm(lib, name, str(path), _codegen().sources.ee_site(path, ee))


def _vec(x, n, what):
    """x as a contiguous float64 vector of n finite numbers, else ValueError naming what is wrong."""
    a = np.ascontiguousarray(np.asarray(x, dtype=np.float64).reshape(-1))
    if a.size != n:
        raise ValueError("%s has %d elements, the arm needs %d" % (what, a.size, n))
    if not np.isfinite(a).all():
        raise ValueError("%s has non-finite entries at %s: %s" % (what, np.flatnonzero(~np.isfinite(a)).tolist(), a))
    return a


def _ptr(a):
    """Address of a contiguous float64 array, for the void * arguments above (a must outlive the call)."""
    return a.ctypes.data


class Arm:
    """One generated arm. Methods take q (and dq) of length ndof; frames by name.

    Wrong lengths and NaN/Inf entries in q, dq or x raise ValueError (a Python
    caller is never in the control loop, so failing early beats NaN results);
    an unknown frame name raises KeyError listing the frames."""

    def __init__(self, lib, name, source, ee="EE"):
        _check_mirrors()
        self._lib = lib
        self._d = _Model.in_dll(lib, name + "_model")
        d = self._d
        bad = _abi_problem(d)
        if bad:
            raise ABIError("armctl.arms: %s: %s_model: %s" % (getattr(lib, "_name", lib), name, bad))
        n = self.ndof = d.ndof
        self.name = name
        self.source = source
        self.ee_site = ee
        self.frames = [d.frame_names[i].decode() for i in range(d.nframes)]
        self.frame_kinds = [KINDS[d.frame_kinds[i]] for i in range(d.nframes)]
        self._fid = {f: i for i, f in enumerate(self.frames)}
        self.ee_frame = self.frames[d.ee_frame]
        self.joint_names = [d.joint_names[i].decode() for i in range(n)]
        self.joint_types = [JOINT_TYPES[d.joint_types[i]] for i in range(n)]
        self.joint_limited = np.array([bool(d.joint_limited[i]) for i in range(n)])
        self.q_min = np.array([d.q_min[i] for i in range(n)])
        self.q_max = np.array([d.q_max[i] for i in range(n)])
        self.tau_max = np.array([d.tau_max[i] for i in range(n)])
        self.q_rest = np.array([d.q_rest[i] for i in range(n)])
        self.armature = np.array([d.armature[i] for i in range(n)])
        self.damping = np.array([d.damping[i] for i in range(n)])
        self.gravity = np.array(list(d.gravity))
        self.source_hash = d.source_hash.decode()
        self.has_derivatives = bool(d.dJ) and bool(d.C)

    def __repr__(self):
        return "<armctl arm %s: %d dof, %d frames>" % (self.name, self.ndof, len(self.frames))

    def frame_id(self, name):
        try:
            return self._fid[name]
        except KeyError:
            raise KeyError("%r is not a frame of %s; frames: %s" % (name, self.name, ", ".join(self.frames))) \
                from None

    def _q(self, q):
        return _vec(q, self.ndof, "q")

    def _dq(self, dq):
        return _vec(dq, self.ndof, "dq")

    def _off(self, x):
        return None if x is None else _vec(x, 3, "x (offset)")

    # ---- kinematics
    def T(self, name, q):
        """World <- frame homogeneous transform (4 x 4)."""
        f = self.frame_id(name)
        q = self._q(q)
        out = np.zeros((4, 4))
        self._d.T(_ptr(q), f, _ptr(out))
        return out

    def Tx(self, name, q, x=None):
        """World position of the frame origin, or of point x given in frame coordinates."""
        T = self.T(name, q)
        if x is None:
            return T[:3, 3].copy()
        x = self._off(x)
        return T[:3, :3] @ x + T[:3, 3]

    def R(self, name, q):
        """World <- frame rotation (3 x 3)."""
        return self.T(name, q)[:3, :3].copy()

    def quaternion(self, name, q):
        """Orientation of the frame as a unit quaternion [w x y z], w >= 0."""
        from . import transformations  # the C core's armctl_rot_mat_to_quat: one implementation
        return transformations.quaternion_from_matrix(np.ascontiguousarray(self.R(name, q)))

    def J(self, name, q, x=None):
        """Geometric Jacobian (6 x ndof, rows vx vy vz wx wy wz) of the frame origin or point x."""
        f = self.frame_id(name)
        q = self._q(q)
        x = self._off(x)
        out = np.zeros((6, self.ndof))
        self._d.J(_ptr(q), f, None if x is None else _ptr(x), _ptr(out))
        return out

    def dJ(self, name, q, dq, x=None):
        """Time derivative of J(name, q, x) along dq (6 x ndof)."""
        if not self._d.dJ:
            raise NotImplementedError("%s was generated without dJ" % self.name)
        f = self.frame_id(name)
        q, dq, x = self._q(q), self._dq(dq), self._off(x)
        out = np.zeros((6, self.ndof))
        self._d.dJ(_ptr(q), _ptr(dq), f, None if x is None else _ptr(x), _ptr(out))
        return out

    # ---- dynamics
    def M(self, q):
        """Joint-space inertia (ndof x ndof), without armature."""
        q = self._q(q)
        out = np.zeros((self.ndof, self.ndof))
        self._d.M(_ptr(q), _ptr(out))
        return out

    def g(self, q):
        """Torque that HOLDS the arm against gravity (+g; abr_control's g has the other sign)."""
        q = self._q(q)
        out = np.zeros(self.ndof)
        self._d.g(_ptr(q), _ptr(out))
        return out

    def Cdq(self, q, dq):
        """Coriolis and centripetal torque C(q, dq) dq."""
        q, dq = self._q(q), self._dq(dq)
        out = np.zeros(self.ndof)
        self._d.Cdq(_ptr(q), _ptr(dq), _ptr(out))
        return out

    def C(self, q, dq):
        """Coriolis matrix in Christoffel form (C dq = Cdq, dM/dt - 2C skew-symmetric)."""
        if not self._d.C:
            raise NotImplementedError("%s was generated without C" % self.name)
        q, dq = self._q(q), self._dq(dq)
        out = np.zeros((self.ndof, self.ndof))
        self._d.C(_ptr(q), _ptr(dq), _ptr(out))
        return out

    def Cv(self, q, dq, v):
        """C(q, dq) v without forming C (= Cdq at v = dq)."""
        q, dq, v = self._q(q), self._dq(dq), self._dq(v)
        out = np.zeros(self.ndof)
        self._d.Cv(_ptr(q), _ptr(dq), _ptr(v), _ptr(out))
        return out

    def osc_terms(self, name, q, dq, x=None):
        """(T, J, M, g, Cdq) of one frame in one fused call."""
        f = self.frame_id(name)
        q, dq, x = self._q(q), self._dq(dq), self._off(x)
        n = self.ndof
        T, J, M, g, c = np.zeros((4, 4)), np.zeros((6, n)), np.zeros((n, n)), np.zeros(n), np.zeros(n)
        self._d.osc_terms(_ptr(q), _ptr(dq), f, None if x is None else _ptr(x),
                          _ptr(T), _ptr(J), _ptr(M), _ptr(g), _ptr(c))
        return T, J, M, g, c

    def osc_terms_into(self, frame_id, q, dq, T, J, M, g, cdq):
        """osc_terms of frame id frame_id (frame_id(name); no offset) into
        caller-owned float64 C-contiguous arrays allocated once: q, dq, g, cdq
        of ndof, T of 16, J of 6 ndof, M of ndof^2 (T..cdq may be None).
        Unchecked, for a loop that calls it thousands of times a second with
        values it knows are finite (the pygame plant's integrator): a wrong
        size or dtype is the caller's bug, as in C."""
        a = lambda x: None if x is None else x.ctypes.data
        self._d.osc_terms(q.ctypes.data, dq.ctypes.data, frame_id, None, a(T), a(J), a(M), a(g), a(cdq))
