"""ctypes bindings of the C path planner (core/include/armctl/path.h).

The profile and planner structs are treated as opaque, suitably aligned
byte blocks whose sizes come from the C (armctl_path_*_sizeof); only the
plain-data request struct is mirrored here, and its size is checked against
the C's on first use. Nothing here computes anything: every number comes
from core/src/path.c and core/src/path_profiles.c.
"""
import ctypes

from armctl import _ffi
from armctl._ffi import CS as _CS, D as _D, I as _I, P as _P, S as _S, V as _V

# int step(void *user, double t, double out[3]): 0, or a negative status to fail
STEP_FN = ctypes.CFUNCTYPE(_I, ctypes.c_void_p, ctypes.c_double, _P)


class Request(ctypes.Structure):
    """Mirror of armctl_path_request."""
    _fields_ = [
        ("start_position", _D * 3),
        ("target_position", _D * 3),
        ("max_velocity", _D),
        ("start_velocity", _D),
        ("target_velocity", _D),
        ("max_angular_velocity", _D),
        ("orientation", _I),
        ("start_orientation", _D * 4),
        ("target_orientation", _D * 4),
        ("flags", ctypes.c_uint),
    ]


_PROTOS = {
    "armctl_path_sizeof": ([], _S),
    "armctl_path_pos_profile_sizeof": ([], _S),
    "armctl_path_vel_profile_sizeof": ([], _S),
    "armctl_path_request_sizeof": ([], _S),
    "armctl_path_err_arg": ([_V], _CS),
    "armctl_path_pos_err_arg": ([_V], _CS),
    "armctl_path_vel_err_arg": ([_V], _CS),
    "armctl_path_pos_linear": ([_V, _I], _I),
    "armctl_path_pos_sin": ([_V, _CS, _P, _I], _I),
    "armctl_path_pos_ellipse": ([_V, _D, _CS, _I], _I),
    "armctl_path_pos_points": ([_V, _P, _P, _I, _I], _I),
    "armctl_path_pos_user": ([_V, STEP_FN, _V, _I], _I),
    "armctl_path_pos_step": ([_V, _D, _P], _I),
    "armctl_path_vel_linear": ([_V, _D, _D], _I),
    "armctl_path_vel_gaussian": ([_V, _D, _D, _D], _I),
    "armctl_path_vel_shape": ([_V, _D], _D),
    "armctl_path_vel_shape_integral": ([_V, _D], _D),
    "armctl_path_vel_ramp_time": ([_V, _D, _D], _D),
    "armctl_path_vel_ramp_distance": ([_V, _D, _D], _D),
    "armctl_path_vel_ramp": ([_V, _D, _D, _P, _S, ctypes.POINTER(_I)], _I),
    "armctl_path_worksize": ([_V], _S),
    "armctl_path_init": ([_V, _V, _V, _CS, _V, _S], _I),
    "armctl_path_generate": ([_V, ctypes.POINTER(Request)], _I),
    "armctl_path_plan_rows": ([_V, ctypes.POINTER(Request), ctypes.POINTER(_I)], _I),
    "armctl_path_row_len": ([_V], _I),
    "armctl_path_n_timesteps": ([_V], _I),
    "armctl_path_time_to_converge": ([_V], _D),
    "armctl_path_row_time": ([_V, _I], _D),
    "armctl_path_cruise_velocity": ([_V], _D),
    "armctl_path_write_times": ([_V, _P, _S], _I),
    "armctl_path_sample": ([_V, _D, _P], _I),
    "armctl_path_sample_quat": ([_V, _D, _P], _I),
    "armctl_path_next": ([_V, _P], _I),
    "armctl_path_reset": ([_V], None),
    "armctl_path_write": ([_V, _P, _S], _I),
}

_C = _ffi.Binding(_PROTOS, structs={"armctl_path_request": Request})


def lib():
    """The path functions of libarmctl.so (prototypes set and Request's size
    checked on first use)."""
    return _C.lib


def const(name):
    """ARMCTL_PATH_<name> from the C (ORIENT_NONE, ORIENT_EULER, ORIENT_QUAT, ANGVEL_EULER_RATES)."""
    return _ffi.const("ARMCTL_PATH_" + name)


def block(nbytes):
    """Zeroed, 8-byte aligned memory of at least nbytes (a ctypes double array)."""
    return (ctypes.c_double * max(1, (int(nbytes) + 7) // 8))()


def addr(buf):
    """Address of a ctypes object, for c_void_p parameters."""
    return ctypes.addressof(buf)


def dptr(arr):
    """double* of a C-contiguous float64 numpy array."""
    return arr.ctypes.data_as(_P)


strerror = _ffi.strerror


def num(x, name):
    """float(x), or a ValueError naming the argument."""
    try:
        return float(x)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a number, got {x!r}") from None


def check(rc, arg, default_arg):
    """Raise ValueError naming the bad argument (the C's err_arg, else default_arg)."""
    if rc < 0:
        name = arg.decode() if arg else default_arg
        raise ValueError(f"{name}: {strerror(rc)}")
    return rc
