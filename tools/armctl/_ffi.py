"""The one way tools/armctl binds C: a prototype table per module, struct sizes
checked against the C, constants read from the C.

    from armctl import _ffi
    from armctl._ffi import P, I, D

    _C = _ffi.Binding({                        # name: ([argtypes], restype)
        "armctl_la_chol": ([P, I, P], I),
    }, structs={"armctl_path_request": Request})   # ctypes mirror, size-checked
    _C.lib.armctl_la_chol(...)                 # libarmctl.so, on first use
    _ffi.const("ARMCTL_NMAX")                  # any name in core/include/armctl/consts.h
    _ffi.check(rc, "A")                        # rc < 0 -> ValueError("A: ARMCTL_...: ...")

A Binding loads nothing until `.lib` is first used (importing armctl needs no
build). Its functions are private to it (`CDLL[name]`, not the CDLL's shared
attributes), so two modules may declare one C function differently (arms.py
passes addresses as void *, linalg.py typed pointers). A struct mirror whose
size differs from the C's `sizeof` fails the first use with RuntimeError:
add the C's field to the mirror.

The constants (status codes, ARMCTL_NMAX, path enums, struct sizes) come from
libarmctl's table `armctl_consts()`; status codes are listed once, in
core/include/armctl/xmacro.h. Message constants (reject reasons, channels,
modes, faults) are not here: they are lcmtypes/status_t.lcm's, read from the
generated armlcm types (armctl.msgs).
"""
import ctypes
import types

import numpy as np

from armctl import _lib

P = ctypes.POINTER(ctypes.c_double)   # double *
V = ctypes.c_void_p                   # void * (opaque blocks, or an address)
I = ctypes.c_int
U = ctypes.c_uint
D = ctypes.c_double
S = ctypes.c_size_t
CS = ctypes.c_char_p
IP = ctypes.POINTER(ctypes.c_int)


class _Const(ctypes.Structure):
    """Mirror of armctl_const (core/include/armctl/consts.h)."""
    _fields_ = [("name", ctypes.c_char_p), ("value", ctypes.c_long)]


_consts = None


def consts():
    """{name: value} of every constant in libarmctl's table (read once)."""
    global _consts
    if _consts is None:
        f = _lib.lib()["armctl_consts"]
        f.argtypes, f.restype = [IP], ctypes.POINTER(_Const)
        n = I(0)
        table = f(ctypes.byref(n))
        _consts = {table[i].name.decode(): table[i].value for i in range(n.value)}
    return _consts


def const(name):
    """The C constant `name` ("ARMCTL_EINVAL", "sizeof(armctl_model)", ...); KeyError if
    libarmctl does not export it (add it to core/src/consts.c)."""
    return consts()[name]


def check_struct(cname, mirror):
    """RuntimeError unless ctypes.sizeof(mirror) == the C's sizeof(cname)."""
    want = const("sizeof(%s)" % cname)
    if ctypes.sizeof(mirror) != want:
        raise RuntimeError("armctl: %s is %d bytes in C but %d in its ctypes mirror %s; "
                           "bring the mirror in step with the header"
                           % (cname, want, ctypes.sizeof(mirror), mirror.__qualname__))


def check_enum(prefix, names):
    """RuntimeError unless the C constant prefix + NAME (upper case) is i for the
    i-th of names (a Python mirror of a C enum, by value)."""
    for i, n in enumerate(names):
        if const(prefix + n.upper()) != i:
            raise RuntimeError("armctl: %s%s is %d in C, not %d as its Python mirror says"
                               % (prefix, n.upper(), const(prefix + n.upper()), i))


class Binding:
    """A module's C functions: `protos` {name: ([argtypes], restype)} set on
    libarmctl.so (or the CDLL `loader()` returns) on first use of `.lib`, after
    every struct in `structs` {C type name: ctypes mirror} is size-checked."""

    def __init__(self, protos, structs=None, loader=_lib.lib):
        self._protos = dict(protos)
        self._structs = dict(structs or {})
        self._loader = loader
        self._ns = None

    @property
    def lib(self):
        if self._ns is None:
            for cname, mirror in self._structs.items():
                check_struct(cname, mirror)
            L = self._loader()
            fns = {}
            for name, (args, res) in self._protos.items():
                f = L[name]
                f.argtypes, f.restype = args, res
                fns[name] = f
            self._ns = types.SimpleNamespace(**fns)
        return self._ns


_core = Binding({"armctl_strerror": ([I], CS)})


def strerror(rc):
    """armctl_strerror(rc) as str."""
    return _core.lib.armctl_strerror(rc).decode()


def check(rc, what):
    """Raise ValueError "what: ARMCTL_...: ..." if rc < 0 (what: the argument at
    fault); return rc otherwise."""
    if rc < 0:
        raise ValueError(f"{what}: {strerror(rc)}")
    return rc


def arr(x, shape=None, name="argument"):
    """x as a C-contiguous float64 array (a copy the C may read), optionally
    shape-checked; ValueErrors name the argument."""
    try:
        a = np.ascontiguousarray(np.asarray(x, dtype=np.float64))
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be numbers, got {x!r}") from None
    if shape is not None and a.shape != shape:
        raise ValueError(f"{name}: expected shape {shape}, got {a.shape}")
    return a


def ptr(a):
    """double * into a C-contiguous float64 numpy array (a must outlive the call)."""
    return a.ctypes.data_as(P)
