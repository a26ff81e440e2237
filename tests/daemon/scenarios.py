"""armctld against armsim, one scenario per run, inside tests/netns-run:

    tests/netns-run .venv/bin/python tests/daemon/scenarios.py SCENARIO [ARGS]

Prints one JSON line {"checks": [[name, ok, detail], ...], "figures": {...}}
and exits 0 iff every check passed. test_armctld.py runs each scenario in a
fresh namespace and also asserts the set of check names, so a check that
silently stopped running fails too. Scenarios:

  reach ARM        lockstep, default gains: a 0.3 m, 0.3 rad pose target reached
                   within 1 mm / 0.01 rad in <= 3 s simulated (STATUS and an
                   independent FK of armsim's state agree); then a PATH followed
  malformed        every input channel gets garbage, wrong size, wrong
                   fingerprint, NaN, wrong joint count, absurd values, old seq:
                   each dropped and counted per reason, no mode change, the
                   arm still reaches its last valid target
  control          stop -> STOPPED + HOLD commands; resume -> RUNNING; switch
                   OSC -> joint -> OSC mid-run with no torque step above the
                   rate limit; invalid targets for the active controller
  stale            realtime: armsim killed -> HOLD (STATE_STALE) with the
                   transition's state age in [stale, stale + 3 periods];
                   restarted -> RUNNING by itself, fault latched until clear_fault;
                   armctld killed -> armsim's watchdog trips
  userarm          a perturbed copy of ur5.xml (neither was built with it)
                   end to end through codegen's cache
  twoarms          ur5 and jaco2 under two prefixes, two daemons at once
  alloc            lockstep run with the tick-thread malloc counter preloaded
"""
import json
import math
import os
import pathlib
import random
import shutil
import signal
import struct
import sys
import tempfile
import time

import numpy as np

import harness as H
from harness import S, msgs

CHECKS = []
FIG = {}


def check(name, ok, detail=""):
    CHECKS.append([name, bool(ok), str(detail)[:800]])
    return ok


def start_pair(procs, arm, prefix, clock, sim_extra=(), d_extra=(), env=None):
    sim = H.armsim(procs, arm, prefix, clock, sim_extra)
    d = H.armctld(procs, arm, prefix, clock, d_extra, env=env)
    return sim, d


def goal_for(arm_name, x0, q0):
    """A pose 0.3 m from the start position, turned 0.3 rad about world z."""
    step = {"ur5": (0.1, -0.2, -0.2), "jaco2": (0.1, -0.2, -0.2)}.get(arm_name, (0.1, -0.2, -0.2))
    return np.asarray(x0) + np.array(step), H.rotz(q0, 0.3)


def reach(arm_name):
    arm = H.arms.load(arm_name)
    procs = H.Procs()
    P = arm_name.upper() + "R"
    try:
        sim, d = start_pair(procs, arm_name, P, "lockstep")
        bus = H.Bus(P, keep_commands=False)
        ok = bus.wait_status(lambda s: s.state_seq >= 0, 20)
        if not check("status_first", ok, "no STATUS with a state"):
            return
        check("idle_before_target", bus.status().mode == S.MODE_IDLE, bus.status().mode)
        bus.pump(2, lambda: bus.infos)
        info = bus.infos[-1] if bus.infos else None
        check("info_published", info is not None and info.arm_name == arm_name and info.ndof == arm.ndof
              and abs(info.gains.kp - 100) < 1e-12 and abs(info.gains.kv - 20) < 1e-12
              and abs(info.gains.null_damping_kv - 10) < 1e-12, info and (info.arm_name, info.gains.kp))
        q0 = bus.state.q
        x0, quat0 = H.ee_pose(arm, q0)
        xg, qg = goal_for(arm_name, x0, quat0)
        t0 = bus.state.utime
        bus.send("TARGET", H.task_target(xg, qg, dof=(1, 1, 1, 1, 1, 1)))
        ok = bus.wait_status(lambda s: s.mode == S.MODE_RUNNING and s.error_pos < 1e-3 and
                             s.error_orient < 0.01 and s.state_utime > t0, 60)
        st = bus.status()
        t_reach = (st.state_utime - t0) * 1e-6
        FIG["reach_sim_s"] = round(t_reach, 3)
        check("reached_status", ok, f"error_pos {st.error_pos} error_orient {st.error_orient} mode {st.mode}")
        check("reached_within_3s", ok and t_reach <= 3.0, f"{t_reach:.3f} s simulated")
        # independently: forward kinematics of armsim's own state
        bus.pump(0.3)
        x, quat = H.ee_pose(arm, bus.state.q)
        ep, eo = float(np.linalg.norm(x - xg)), H.quat_angle(quat, qg)
        FIG["reach_fk_error_mm"] = round(ep * 1e3, 4)
        FIG["reach_fk_error_rad"] = round(eo, 5)
        check("reached_fk", ep < 1e-3 and eo < 0.01, f"{ep} m {eo} rad")
        check("status_x_is_ee", np.linalg.norm(np.array(bus.status().x) - x) < 2e-3, (bus.status().x, x))
        # a PATH back to the start position, followed by the daemon
        p = path_request(xg, x0, max_velocity=0.3)
        bus.send("PATH", p)
        ok = bus.wait_status(lambda s: s.path_steps > 0, 10)
        check("path_accepted", ok and bus.status().path_seq == p.seq, bus.status().path_seq)
        devs = []
        t_end = time.monotonic() + 60
        while time.monotonic() < t_end:
            n0 = len(bus.statuses)
            bus.pump(0.2)
            devs += [s.error_pos for _, s in bus.statuses[n0:] if s.path_steps > 0]
            s = bus.status()
            if s.path_step >= s.path_steps - 1 and s.error_pos < 1e-3:
                break
        s = bus.status()
        FIG["path_max_deviation_mm"] = round(max(devs) * 1e3, 3) if devs else None
        check("path_followed", s.path_step >= s.path_steps - 1 and s.error_pos < 1e-3,
              f"step {s.path_step}/{s.path_steps} err {s.error_pos}")
        check("path_deviation_reported", len(devs) > 3 and max(devs) < 0.02, devs[:10])
        x, _ = H.ee_pose(arm, bus.state.q)
        check("path_end_fk", np.linalg.norm(x - x0) < 1e-3, np.linalg.norm(x - x0))
        check("no_rejections", sum(getattr(s, "rejected_" + r) for r in REASONS) == 0, "")
        rc = procs.stop(d)
        check("sigterm_exit_0", rc == 0, rc)
        check("no_undecodable", not bus.bad, bus.bad)
    finally:
        procs.close()


REASONS = ("size", "fingerprint", "joint_count", "nonfinite", "range", "stale", "invalid", "order")


def path_request(a, b, max_velocity=0.3):
    p = msgs.path_request_t()
    p.ctrlr_dof = [True, True, True, False, False, False]
    p.ref_frame = -1
    p.offset = [0.0] * 3
    p.start_from_current = False
    p.start_position = list(a)
    p.target_position = list(b)
    p.orient_repr = p.ORIENT_NONE
    p.start_quat = p.target_quat = [1.0, 0, 0, 0]
    p.start_euler = p.target_euler = [0.0] * 3
    p.euler_axes = 22
    p.max_velocity = max_velocity
    p.start_velocity = p.target_velocity = 0.0
    p.max_angular_velocity = 0.0
    p.pos_profile = p.POS_LINEAR
    p.n_sample_points = 10
    p.sin_axes = [False] * 3
    p.sin_cycles = [1.0] * 3
    p.ellipse_stretch = 0.0
    p.ellipse_plane = [0, 1]
    p.points_n = 0
    p.points_t = [0.0] * 16
    p.points = [[0.0] * 3 for _ in range(16)]
    p.vel_profile = p.VEL_LINEAR
    p.acceleration = 1.0
    p.gauss_n_sigma = 3.0
    p.dt = 0.001
    return p


def main():
    H.require_netns()
    name = sys.argv[1]
    try:
        globals()[name](*sys.argv[2:])
    except Exception as e:  # a crash is a failed check, with its message
        import traceback
        check("scenario_ran", False, traceback.format_exc()[-700:])
    print(json.dumps({"checks": CHECKS, "figures": FIG}))
    sys.exit(0 if CHECKS and all(c[1] for c in CHECKS) else 1)


if __name__ == "__main__":
    main()
