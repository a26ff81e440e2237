"""armctl.controllers as a Python API: abr_control's signatures, errors that
name the argument, and torques bit-identical to calling the C directly."""
import ctypes
import inspect

import numpy as np
import pytest

import armctl.arms
import armctl.controllers as ac
from ctrlcases import params
from armctl.controllers import _cctrl


def test_signatures_are_abr_controls():
    E = inspect.Parameter.empty
    assert params(ac.OSC.__init__) == [("arm", E), ("kp", 1), ("ko", None), ("kv", None), ("ki", 0),
                                       ("vmax", None), ("ctrlr_dof", None), ("null_controllers", None),
                                       ("use_g", True), ("use_C", False), ("orientation_algorithm", 0)]
    assert params(ac.OSC.generate) == [("q", E), ("dq", E), ("target", E), ("target_velocity", None),
                                       ("ref_frame", "EE"), ("xyz_offset", None)]
    assert params(ac.Joint.__init__) == [("arm", E), ("kp", 1), ("kv", None), ("quaternions", None),
                                         ("account_for_gravity", True)]
    assert params(ac.Joint.generate) == [("q", E), ("dq", E), ("target", E), ("target_velocity", None)]
    assert params(ac.Floating.__init__) == [("arm", E), ("dynamic", False), ("task_space", False)]
    assert params(ac.Floating.generate) == [("q", E), ("dq", None)]
    assert params(ac.Damping.__init__) == [("arm", E), ("kv", E)]
    assert params(ac.RestingConfig.__init__) == [("arm", E), ("rest_angles", E), ("kp", 1), ("kv", None)]
    assert params(ac.Damping.generate) == [("q", E), ("dq", E)]


def _raw_osc(arm, cfg_fields, nulls=()):
    """An OSC built and run through the C entry points alone (no armctl.controllers logic)."""
    L = _cctrl.lib()
    cfg = _cctrl.OscConfig()
    L.armctl_osc_config_default(ctypes.byref(cfg))
    for k, v in cfg_fields.items():
        if k in ("ctrlr_dof", "vmax"):
            for i, x in enumerate(v):
                getattr(cfg, k)[i] = x
        else:
            setattr(cfg, k, v)
    cfg.n_null = len(nulls)
    for i, c in enumerate(nulls):
        cfg.null_controllers[i] = ctypes.addressof(c)
    blk = _cctrl.block(L.armctl_osc_sizeof())
    mem = _cctrl.block(L.armctl_osc_worksize(ctypes.addressof(arm._d)))
    assert L.armctl_osc_init(ctypes.addressof(blk), ctypes.addressof(arm._d), ctypes.byref(cfg),
                             ctypes.addressof(mem), ctypes.sizeof(mem)) == 0
    return L, blk, mem


def test_python_is_bit_identical_to_c(ur5):
    rng = np.random.default_rng(4)
    L = _cctrl.lib()
    m = ctypes.addressof(ur5._d)
    damp = _cctrl.block(L.armctl_null_sizeof())
    assert L.armctl_null_damping_init(ctypes.addressof(damp), m, 3.0, 1) == 0
    py = ac.OSC(ur5, kp=120, ko=80, ki=0.1, vmax=[0.4, 1.1], ctrlr_dof=[True] * 6,
                null_controllers=[ac.Damping(ur5, 3.0)], use_C=True, orientation_algorithm=1)
    _, blk, mem = _raw_osc(ur5, dict(kp=120, ko=80, ki=0.1, use_vmax=1, vmax=[0.4, 1.1], ctrlr_dof=[1] * 6,
                                     use_C=1, orientation_algorithm=1), [damp])
    off = np.array([0.01, 0.0, 0.05])
    for k in range(20):
        q, dq = rng.uniform(-3, 3, 6), rng.normal(0, 1, 6)
        tgt, tv = rng.uniform(-1, 1, 6), (rng.normal(0, 1, 6) if k % 2 else None)
        frame = "EE" if k % 3 else "link6"
        u_py = py.generate(q, dq, tgt, target_velocity=tv, ref_frame=frame, xyz_offset=off)
        u_c = np.zeros(6)
        rc = L.armctl_osc_generate(ctypes.addressof(blk), q.ctypes.data, dq.ctypes.data, tgt.ctypes.data,
                                   None if tv is None else tv.ctypes.data, ur5.frame_id(frame),
                                   off.ctypes.data, u_c.ctypes.data)
        assert rc == 0
        assert u_py.tobytes() == u_c.tobytes()
        ts = np.ctypeslib.as_array(L.armctl_osc_training_signal(ctypes.addressof(blk)), (6,))
        assert py.training_signal.tobytes() == ts.tobytes()
    # Joint and Floating through the C directly
    jc = _cctrl.JointConfig()
    L.armctl_joint_config_default(ctypes.byref(jc))
    jc.kp, jc.kv = 30.0, 4.0
    jb = _cctrl.block(L.armctl_joint_sizeof())
    jm = _cctrl.block(L.armctl_joint_worksize(m))
    assert L.armctl_joint_init(ctypes.addressof(jb), m, ctypes.byref(jc), ctypes.addressof(jm),
                               ctypes.sizeof(jm)) == 0
    q, dq, t = rng.uniform(-3, 3, 6), rng.normal(0, 1, 6), rng.uniform(-3, 3, 6)
    u_c = np.zeros(6)
    assert L.armctl_joint_generate(ctypes.addressof(jb), q.ctypes.data, dq.ctypes.data, t.ctypes.data,
                                   None, u_c.ctypes.data) == 0
    assert ac.Joint(ur5, kp=30, kv=4).generate(q, dq, t).tobytes() == u_c.tobytes()


def test_errors_name_the_argument(ur5):
    o = ac.OSC(ur5)
    q, dq, t = ur5.q_rest, np.zeros(6), np.zeros(6)
    for bad, name in [((q[:5], dq, t), "q"), ((q, dq[:2], t), "dq"), ((q, dq, t[:3]), "target"),
                      ((np.r_[np.nan, q[1:]], dq, t), "q"), ((q, np.full(6, np.inf), t), "dq"),
                      ((q, dq, np.r_[t[:5], np.nan]), "target")]:
        with pytest.raises(ValueError, match="^" + name):
            o.generate(*bad)
    with pytest.raises(ValueError, match="^target_velocity"):
        o.generate(q, dq, t, target_velocity=[np.nan] * 6)
    with pytest.raises(ValueError, match="^xyz_offset"):
        o.generate(q, dq, t, xyz_offset=[0, 0])
    with pytest.raises(KeyError, match="frames: .*link6"):
        o.generate(q, dq, t, ref_frame="hand")
    for kw, name in [(dict(kp="a"), "kp"), (dict(kp=-1), "kp"), (dict(kp=float("nan")), "kp"),
                     (dict(ko=0, vmax=[1, 1]), "ko"), (dict(vmax=[1]), "vmax"),
                     (dict(ctrlr_dof=[True] * 5), "ctrlr_dof"), (dict(ctrlr_dof=[False] * 6), "ctrlr_dof"),
                     (dict(orientation_algorithm=2), "orientation_algorithm"),
                     (dict(null_controllers=["x"]), "null_controllers")]:
        with pytest.raises(ValueError, match="^" + name):
            ac.OSC(ur5, **kw)
    three = armctl.arms.load("threejoint")
    with pytest.raises(ValueError, match="^ctrlr_dof"):
        ac.OSC(three, ctrlr_dof=[True, True, True, True, False, False])
    with pytest.raises(ValueError, match="^null_controllers"):
        ac.OSC(ur5, null_controllers=[ac.Damping(three, 1)])
    with pytest.raises(ValueError, match="^quaternions"):
        ac.Joint(ur5, quaternions=[True] + [False] * 5)
    ac.Joint(ur5, quaternions=[False] * 6)
    with pytest.raises(ValueError, match="^dq"):
        ac.Floating(ur5, dynamic=True).generate(q)
    with pytest.raises(ValueError, match="^kv"):
        ac.Damping(ur5, -1)
    with pytest.raises(ValueError, match="^rest_angles"):
        ac.RestingConfig(ur5, [0] * 5)
    with pytest.raises(ValueError, match="^arm"):
        ac.OSC("ur5")


def test_shapes_defaults_and_integrator(ur5):
    o = ac.OSC(ur5, kp=50, ki=0.2)
    assert o.ko == 50 and o.kv == 10.0 and list(o.ctrlr_dof) == [True, True, True, False, False, False]
    q, dq = ur5.q_rest, np.zeros(6)
    t = np.r_[ur5.Tx("EE", q) + [0.05, 0, 0], 0, 0, 0]
    u1 = o.generate(q, dq, t)
    u2 = o.generate(q, dq, t)
    assert u1.shape == (6,) and u1.dtype == np.float64
    assert not np.array_equal(u1, u2)  # the integral grew
    o.reset_integrator()
    assert np.array_equal(o.generate(q, dq, t), u1)
    assert ac.Floating(ur5).generate(q).tobytes() == ur5.g(q).tobytes()
    r = ac.RestingConfig(ur5, [None, 0.1, None, None, None, None], kp=4)
    assert r.kv == 2.0 and r.generate(q, dq).shape == (6,)
