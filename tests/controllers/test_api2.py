"""Sliding, AvoidJointLimits and AvoidObstacles as a Python API: abr_control's
signatures, errors that name the argument, the avoiders accepted by OSC,
torques bit-identical to calling the C directly."""
import ctypes
import inspect

import numpy as np
import pytest

import armctl.controllers as ac
from ctrlcases import params
from armctl.controllers import _cctrl, _sliding


def test_signatures_are_abr_controls():
    E = inspect.Parameter.empty
    assert params(ac.Sliding.__init__) == [("arm", E), ("kd", 160.0), ("lamb", 30.0), ("cartesian", True)]
    assert params(ac.Sliding.generate) == [("q", E), ("dq", E), ("target", E), ("target_velocity", 0),
                                           ("target_acc", 0), ("ref_frame", "EE"), ("offset", None)]
    assert params(ac.AvoidJointLimits.__init__) == [("arm", E), ("min_joint_angles", None),
                                                    ("max_joint_angles", None), ("max_torque", None),
                                                    ("cross_zero", None), ("gradient", None)]
    assert params(ac.AvoidObstacles.__init__) == [("arm", E), ("obstacles", None), ("threshold", 0.2),
                                                  ("gain", 1), ("maximum", 500)]
    assert params(ac.AvoidObstacles.set_obstacles) == [("obstacles", E)]
    assert {"Sliding", "AvoidJointLimits", "AvoidObstacles"} <= set(ac.__all__)


def test_sliding_bit_identical_to_c(ur5):
    rng = np.random.default_rng(11)
    L = _sliding._lib()
    m = ctypes.addressof(ur5._d)
    for cart in (1, 0):
        cfg = _sliding.SlidingConfig()
        L.armctl_sliding_config_default(ctypes.byref(cfg))
        cfg.kd, cfg.lamb, cfg.cartesian = 90.0, 12.0, cart
        blk, mem = _cctrl.block(L.armctl_sliding_sizeof()), _cctrl.block(L.armctl_sliding_worksize(m))
        assert L.armctl_sliding_init(ctypes.addressof(blk), m, ctypes.byref(cfg), ctypes.addressof(mem),
                                     ctypes.sizeof(mem)) == 0
        py = ac.Sliding(ur5, kd=90, lamb=12, cartesian=bool(cart))
        k = 3 if cart else 6
        for _ in range(10):
            q, dq, t = rng.uniform(-3, 3, 6), rng.normal(0, 1, 6), rng.uniform(-1, 1, k)
            tv, ta = rng.normal(0, 1, k), rng.normal(0, 1, k)
            u_py = py.generate(q, dq, t, target_velocity=tv, target_acc=ta, ref_frame="EE", offset=[0, 0, 0.05])
            off = np.array([0, 0, 0.05])
            u_c = np.zeros(6)
            assert L.armctl_sliding_generate(ctypes.addressof(blk), q.ctypes.data, dq.ctypes.data, t.ctypes.data,
                                             tv.ctypes.data, ta.ctypes.data, ur5.frame_id("EE"),
                                             off.ctypes.data, u_c.ctypes.data) == 0
            assert u_py.tobytes() == u_c.tobytes()
            s = np.ctypeslib.as_array(L.armctl_sliding_s(ctypes.addressof(blk)), (6,))
            assert py.s.tobytes() == s.tobytes()
        # scalar velocities broadcast; 0 is "none"
        q, dq, t = ur5.q_rest, np.ones(6), rng.uniform(-1, 1, k)
        assert np.array_equal(py.generate(q, dq, t, 0.3, 0), py.generate(q, dq, t, [0.3] * k, [0] * k))


def test_errors_name_the_argument(ur5):
    q, dq = ur5.q_rest, np.zeros(6)
    s = ac.Sliding(ur5)
    for args, kw, name in [((q[:5], dq, [0, 0, 0]), {}, "q"), ((q, dq, [0, 0]), {}, "target"),
                           ((q, dq, [0, 0, np.nan]), {}, "target"),
                           ((q, dq, [0, 0, 0]), dict(target_velocity=[1, 2]), "target_velocity"),
                           ((q, dq, [0, 0, 0]), dict(target_acc=np.inf), "target_acc"),
                           ((q, dq, [0, 0, 0]), dict(offset=[0, np.nan, 0]), "offset")]:
        with pytest.raises(ValueError, match="^" + name):
            s.generate(*args, **kw)
    with pytest.raises(KeyError, match="frames: "):
        s.generate(q, dq, [0, 0, 0], ref_frame="hand")
    assert ac.Sliding(ur5, cartesian=False).generate(q, dq, q, ref_frame="ignored").shape == (6,)
    for kw, name in [(dict(kd=-1), "kd"), (dict(lamb=np.nan), "lamb"), (dict(kd="x"), "kd")]:
        with pytest.raises(ValueError, match="^" + name):
            ac.Sliding(ur5, **kw)
    for kw, name in [(dict(min_joint_angles=[0] * 5), "min_joint_angles"),
                     (dict(max_joint_angles=[np.inf] * 6), "max_joint_angles"),
                     (dict(max_torque=-1), "max_torque"), (dict(cross_zero=[2] * 6), "cross_zero"),
                     (dict(gradient=[True] * 5), "gradient"),
                     (dict(min_joint_angles=[1] * 6, max_joint_angles=[0] * 6), "max_joint_angles")]:
        with pytest.raises(ValueError, match="^" + name):
            ac.AvoidJointLimits(ur5, **kw)
    for kw, name in [(dict(threshold=0), "threshold"), (dict(gain=np.inf), "gain"), (dict(maximum=-1), "maximum"),
                     (dict(obstacles=[[0, 0, 0]]), "obstacles"), (dict(obstacles=[[0, 0, 0, -1]]), "obstacles"),
                     (dict(obstacles=np.zeros((17, 4))), "obstacles")]:
        with pytest.raises(ValueError, match="^" + name):
            ac.AvoidObstacles(ur5, **kw)


def test_avoiders_in_osc_and_alone(ur5):
    q, dq = ur5.q_rest.copy(), np.zeros(6)
    lo = list(q + 0.1)  # every joint below its lower limit: +max_torque each
    lo[2] = None
    lim = ac.AvoidJointLimits(ur5, min_joint_angles=lo, max_joint_angles=[np.nan] * 6, max_torque=3)
    assert lo[0] == q[0] + 0.1  # not shifted in place
    assert np.array_equal(lim.generate(q), [3, 3, 0, 3, 3, 3])
    obs = ac.AvoidObstacles(ur5)
    assert np.array_equal(obs.generate(q), np.zeros(6))
    obs.set_obstacles([list(ur5.Tx("EE", q) + [0.03, 0, 0]) + [0.01]])
    assert np.abs(obs.generate(q, dq)).max() > 0
    tgt = np.r_[ur5.Tx("EE", q), 0, 0, 0]
    base = ac.OSC(ur5, kp=50).generate(q, dq, tgt)
    u = ac.OSC(ur5, kp=50, null_controllers=[lim, obs]).generate(q, dq, tgt)
    assert u.shape == (6,) and not np.array_equal(u, base)
