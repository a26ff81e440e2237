"""ctypes bindings of the C controllers (core/include/armctl/osc.h,
nullspace.h, joint.h).

The controller structs are opaque, 8-byte aligned byte blocks whose sizes
come from the C (armctl_*_sizeof); only the plain-data configuration structs
are mirrored here, and their sizes are checked against the C's on first use.
Nothing here computes anything: every torque comes from core/src/osc.c,
nullspace.c, joint_ctrl.c and floating.c.
"""
import ctypes

from armctl import _lib

_V = ctypes.c_void_p
_I = ctypes.c_int
_D = ctypes.c_double
_S = ctypes.c_size_t
_CS = ctypes.c_char_p
_DP = ctypes.POINTER(ctypes.c_double)

OSC_NULL_MAX = 8
EINVAL, ENONFINITE, ESINGULAR, ESIZE = -1, -2, -3, -4


class OscConfig(ctypes.Structure):
    """Mirror of armctl_osc_config."""
    _fields_ = [
        ("kp", _D), ("ko", _D), ("kv", _D), ("ki", _D),
        ("use_vmax", _I), ("vmax", _D * 2),
        ("ctrlr_dof", _I * 6),
        ("use_g", _I), ("use_C", _I), ("orientation_algorithm", _I), ("use_armature", _I),
        ("n_null", _I), ("null_controllers", _V * OSC_NULL_MAX),
    ]


class JointConfig(ctypes.Structure):
    """Mirror of armctl_joint_config."""
    _fields_ = [("kp", _D), ("kv", _D), ("account_for_gravity", _I), ("use_armature", _I)]


class FloatingConfig(ctypes.Structure):
    """Mirror of armctl_floating_config."""
    _fields_ = [("dynamic", _I), ("task_space", _I), ("use_armature", _I)]


_PROTOS = {
    "armctl_strerror": ([_I], _CS),
    "armctl_osc_sizeof": ([], _S),
    "armctl_osc_config_sizeof": ([], _S),
    "armctl_osc_config_default": ([ctypes.POINTER(OscConfig)], None),
    "armctl_osc_worksize": ([_V], _S),
    "armctl_osc_init": ([_V, _V, ctypes.POINTER(OscConfig), _V, _S], _I),
    # q, dq, target, target_vel, frame, offset, u: double * passed as addresses
    "armctl_osc_generate": ([_V, _V, _V, _V, _V, _I, _V, _V], _I),
    "armctl_osc_training_signal": ([_V], _DP),
    "armctl_osc_reset_integrator": ([_V], None),
    "armctl_osc_err_arg": ([_V], _CS),
    "armctl_null_sizeof": ([], _S),
    "armctl_null_damping_init": ([_V, _V, _D, _I], _I),
    "armctl_null_resting_init": ([_V, _V, _V, _V, _D, _D, _I], _I),
    "armctl_null_work": ([_V], _S),
    "armctl_null_generate": ([_V, _V, _V, _V, _V, _V], _I),
    "armctl_null_err_arg": ([_V], _CS),
    "armctl_joint_sizeof": ([], _S),
    "armctl_joint_config_sizeof": ([], _S),
    "armctl_joint_config_default": ([ctypes.POINTER(JointConfig)], None),
    "armctl_joint_worksize": ([_V], _S),
    "armctl_joint_init": ([_V, _V, ctypes.POINTER(JointConfig), _V, _S], _I),
    "armctl_joint_generate": ([_V, _V, _V, _V, _V, _V], _I),
    "armctl_joint_err_arg": ([_V], _CS),
    "armctl_floating_sizeof": ([], _S),
    "armctl_floating_config_sizeof": ([], _S),
    "armctl_floating_config_default": ([ctypes.POINTER(FloatingConfig)], None),
    "armctl_floating_worksize": ([_V], _S),
    "armctl_floating_init": ([_V, _V, ctypes.POINTER(FloatingConfig), _V, _S], _I),
    "armctl_floating_generate": ([_V, _V, _V, _V], _I),
    "armctl_floating_err_arg": ([_V], _CS),
}

_lib_ready = None


def lib():
    """libarmctl.so with the controller prototypes set and the mirrored structs checked (once)."""
    global _lib_ready
    if _lib_ready is None:
        L = _lib.lib()
        for name, (args, res) in _PROTOS.items():
            f = getattr(L, name)
            f.argtypes = args
            f.restype = res
        for cname, py in (("osc_config", OscConfig), ("joint_config", JointConfig),
                          ("floating_config", FloatingConfig)):
            if getattr(L, "armctl_%s_sizeof" % cname)() != ctypes.sizeof(py):
                raise RuntimeError("armctl: armctl_%s layout differs from _cctrl.%s" % (cname, py.__name__))
        _lib_ready = L
    return _lib_ready


def block(nbytes):
    """Zeroed, 8-byte aligned memory of at least nbytes (a ctypes double array)."""
    return (ctypes.c_double * max(1, (int(nbytes) + 7) // 8))()


def addr(buf):
    return ctypes.addressof(buf)


def model_addr(arm):
    """Address of an armctl.arms.Arm's armctl_model descriptor."""
    return ctypes.addressof(arm._d)


def strerror(rc):
    return lib().armctl_strerror(rc).decode()


def check(rc, arg, default_arg):
    """Raise ValueError naming the bad argument (the C's err_arg, else default_arg)."""
    if rc < 0:
        name = arg.decode() if arg else default_arg
        raise ValueError("%s: %s" % (name, strerror(rc)))
    return rc
