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
  alloc CLOCK      a run with the tick-thread malloc counter preloaded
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
        bus.pump(2.5, lambda: bus.infos)
        info = bus.infos[-1] if bus.infos else None
        check("info_published", info is not None and info.arm_name == arm_name and info.ndof == arm.ndof
              and abs(info.gains.kp - 100) < 1e-12 and abs(info.gains.kv - 20) < 1e-12
              and abs(info.gains.null_damping_kv - 10) < 1e-12, info and (info.arm_name, info.gains.kp))
        q0 = bus.state.q
        x0, quat0 = H.ee_pose(arm, q0)
        xg, qg = goal_for(arm_name, x0, quat0)
        t0 = bus.state.utime
        tgt = bus.send("TARGET", H.task_target(xg, qg, dof=(1, 1, 1, 1, 1, 1)))
        ok = bus.wait_status(lambda s: s.mode == S.MODE_RUNNING and s.target_seq == tgt.seq and
                             s.error_pos < 1e-3 and s.error_orient < 0.01 and s.state_utime > t0, 60)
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
        # a PATH with orientation (SLERP), from where the arm is, back to the start orientation
        x1 = np.asarray(x0) + np.array([0.0, 0.05, 0.0])
        p = path_request(x0, x1, max_velocity=0.2)
        p.start_from_current = True
        p.ctrlr_dof = [True] * 6
        p.orient_repr = p.ORIENT_QUAT
        p.target_quat = list(quat0)
        p.max_angular_velocity = 1.0
        bus.send("PATH", p)
        ok = bus.wait_status(lambda s: s.path_seq == p.seq and s.path_steps > 0 and
                             s.path_step >= s.path_steps - 1 and s.error_pos < 1e-3 and s.error_orient < 0.01, 60)
        bus.pump(0.3)
        x, quat = H.ee_pose(arm, bus.state.q)
        FIG["orient_path_steps"] = bus.status().path_steps
        check("orient_path_followed", ok and np.linalg.norm(x - x1) < 1e-3 and H.quat_angle(quat, quat0) < 0.01,
              (bus.status().error_pos, bus.status().error_orient, H.quat_angle(quat, quat0)))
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



def counters(s):
    return {r: getattr(s, "rejected_" + r) for r in REASONS}


def wait_running_target(bus, arm, P, dof=(1, 1, 1, 0, 0, 0), step=(0.1, -0.2, -0.2)):
    """First STATUS with a state, then a task TARGET 0.3 m away; returns the target."""
    if not bus.wait_status(lambda s: s.state_seq >= 0, 20):
        return None
    x0, q0 = H.ee_pose(arm, bus.state.q)
    t = H.task_target(np.asarray(x0) + np.array(step), None, dof=dof)
    bus.send("TARGET", t)
    if not bus.wait_status(lambda s: s.mode == S.MODE_RUNNING and s.target_seq == t.seq, 10):
        check("target_accepted", False, bus.status())
        return None
    return t


def malformed():
    """Every channel the daemon reads, every way a message can be wrong."""
    arm = H.arms.load("ur5")
    procs = H.Procs()
    P = "MAL"
    try:
        start_pair(procs, "ur5", P, "lockstep")
        bus = H.Bus(P, keep_commands=False)
        t = wait_running_target(bus, arm, P)
        if not check("running", t is not None and bus.status().mode == S.MODE_RUNNING, bus.status()):
            return
        goal = np.array(t.position)
        st0 = bus.status()
        tick0 = st0.transition_tick
        before = counters(st0)
        expect = {r: 0 for r in REASONS}
        rnd = random.Random(13)

        def inject(kind, data, reason):
            bus.raw(kind, data)
            expect[reason] += 1

        def bad_fp(msg):
            data = bytearray(msg.encode())
            data[0] ^= 0x55
            return bytes(data)

        valid = {}
        # ---- STATE (the daemon's newest state is armsim's; these are all invalid)
        s = msgs.state_t()
        s.seq, s.utime, s.n = 10 ** 9, 10 ** 12, 6
        s.q, s.dq, s.tau = [0.0] * 16, [0.0] * 16, [0.0] * 16
        enc = s.encode()
        inject("STATE", bytes(rnd.getrandbits(8) for _ in range(len(enc))), "fingerprint")
        inject("STATE", bytes(rnd.getrandbits(8) for _ in range(5)), "size")
        inject("STATE", enc[:-3], "size")
        inject("STATE", enc + b"\0", "size")
        inject("STATE", bad_fp(s), "fingerprint")
        inject("STATE", msgs.control_t().encode(), "fingerprint")
        for field, val, reason in (("q", float("nan"), "nonfinite"), ("dq", float("inf"), "nonfinite"),
                                   ("q", 1e6, "range"), ("n", 5, "joint_count"), ("n", 0, "joint_count")):
            m = msgs.decode(msgs.state_t, enc)
            if field == "n":
                m.n = val
            else:
                getattr(m, field)[2] = val
            inject("STATE", m.encode(), reason)
        old = msgs.decode(msgs.state_t, enc)
        old.seq, old.utime = 0, 0          # goes back, within the stale timeout
        old.q = list(bus.state.q)
        inject("STATE", old.encode(), "order")
        # ---- TARGET
        tt = H.task_target(goal)
        inject("TARGET", bytes(rnd.getrandbits(8) for _ in range(len(tt.encode()))), "fingerprint")
        inject("TARGET", tt.encode()[:40], "size")
        inject("TARGET", bad_fp(tt), "fingerprint")
        for mod, reason in ((lambda m: m.position.__setitem__(0, float("nan")), "nonfinite"),
                            (lambda m: m.position.__setitem__(1, 1e6), "range"),
                            (lambda m: setattr(m, "kind", 9), "invalid"),
                            (lambda m: setattr(m, "ctrlr_dof", [False] * 6), "invalid"),
                            (lambda m: setattr(m, "ref_frame", 500), "range")):
            m = H.task_target(goal)
            mod(m)
            m.seq = bus.next_seq("TARGET")
            inject("TARGET", m.encode(), reason)
        jt = H.joint_target([0.0] * 6)      # a joint target for OSC: invalid
        jt.seq = bus.next_seq("TARGET")
        inject("TARGET", jt.encode(), "invalid")
        jt = H.joint_target([0.0] * 5)
        jt.seq = bus.next_seq("TARGET")
        inject("TARGET", jt.encode(), "joint_count")
        m = H.task_target(goal)
        m.seq = 1                           # older than every client seq
        inject("TARGET", m.encode(), "order")
        # ---- PATH (a valid one first, to the same goal, so its seq is the last accepted)
        p = path_request(goal, goal + np.array([1e-4, 0, 0]), 0.1)
        p.start_from_current = True
        bus.send("PATH", p)
        valid["PATH"] = p.seq
        inject("PATH", bytes(rnd.getrandbits(8) for _ in range(300)), "fingerprint")  # checked before the size
        inject("PATH", bad_fp(p), "fingerprint")
        for mod, reason in ((lambda m: m.target_position.__setitem__(0, float("inf")), "nonfinite"),
                            (lambda m: m.target_position.__setitem__(0, 1e7), "range"),
                            (lambda m: setattr(m, "max_velocity", -1.0), "range"),
                            (lambda m: setattr(m, "pos_profile", 42), "invalid")):
            m = path_request(goal, goal, 0.1)
            m.start_from_current = True
            mod(m)
            m.seq = bus.next_seq("PATH")
            inject("PATH", m.encode(), reason)
        m = path_request(goal, goal, 0.1)
        m.seq = p.seq                       # not newer than the last accepted
        inject("PATH", m.encode(), "order")
        # ---- GAINS (valid copy of the defaults first)
        bus.pump(2.5, lambda: bus.infos)
        g = bus.infos[-1].gains
        g.seq = 0
        bus.send("GAINS", g)
        valid["GAINS"] = g.seq
        genc = g.encode()
        inject("GAINS", genc[:-1], "size")
        inject("GAINS", bad_fp(g), "fingerprint")
        for field, val, reason in (("kp", float("nan"), "nonfinite"), ("kv", -1.0, "range"),
                                   ("kp", 1e12, "range"), ("n", 4, "joint_count")):
            m = msgs.decode(msgs.gains_t, genc)
            setattr(m, field, val)
            m.seq = bus.next_seq("GAINS")
            inject("GAINS", m.encode(), reason)
        m = msgs.decode(msgs.gains_t, genc)
        inject("GAINS", m.encode(), "order")   # same seq as the accepted one
        # ---- CONTROL
        c = H.control(msgs.control_t.OP_RESET_INTEGRATOR)
        bus.send("CONTROL", c)
        inject("CONTROL", b"\x01\x02", "size")
        inject("CONTROL", bad_fp(c), "fingerprint")
        for op, ctl, reason in ((0, 0, "invalid"), (99, 0, "invalid"), (4, 17, "invalid"),
                                (4, -1, "invalid")):
            m = H.control(op, ctl)
            m.seq = bus.next_seq("CONTROL")
            inject("CONTROL", m.encode(), reason)
        m = H.control(msgs.control_t.OP_STOP)
        m.seq = c.seq                           # an old STOP must not stop the arm
        inject("CONTROL", m.encode(), "order")
        # ---- OBSTACLES
        o = msgs.obstacles_t()
        o.n, o.center, o.radius = 1, [[0.5, 0.5, 0.5]] + [[0.0] * 3] * 15, [0.1] + [0.0] * 15
        bus.send("OBSTACLES", o)
        inject("OBSTACLES", o.encode()[:-8], "size")
        inject("OBSTACLES", bad_fp(o), "fingerprint")
        for mod, reason in ((lambda m: m.center[0].__setitem__(0, float("nan")), "nonfinite"),
                            (lambda m: m.radius.__setitem__(0, -1.0), "range"),
                            (lambda m: setattr(m, "n", 17), "range")):
            m = msgs.decode(msgs.obstacles_t, o.encode())
            m.center = [list(x) for x in m.center]
            mod(m)
            m.seq = bus.next_seq("OBSTACLES")
            inject("OBSTACLES", m.encode(), reason)
        m = msgs.decode(msgs.obstacles_t, o.encode())
        inject("OBSTACLES", m.encode(), "order")
        total = sum(expect.values())
        ok = bus.wait_status(lambda s: sum(counters(s).values()) - sum(before.values()) >= total, 10)
        bus.pump(0.3)
        st = bus.status()
        got = {r: counters(st)[r] - before[r] for r in REASONS}
        FIG["malformed_sent"] = total
        for r in REASONS:
            check("counted_" + r, got[r] == expect[r], f"got {got[r]} expected {expect[r]}")
        modes = {s.mode for _, s in bus.statuses if s.seq >= st0.seq}
        check("no_mode_change", modes == {S.MODE_RUNNING} and st.transition_tick == tick0,
              (modes, st.transition_tick, tick0))
        check("valid_ones_accepted", st.path_seq == valid["PATH"] and st.gains_seq == valid["GAINS"]
              and st.control_seq == c.seq, (st.path_seq, st.gains_seq, st.control_seq))
        check("last_reject_channel", st.last_reject_channel == S.CHANNEL_OBSTACLES and
              st.last_reject_reason == S.REASON_ORDER, (st.last_reject_channel, st.last_reject_reason))
        ok = bus.wait_status(lambda s: s.error_pos < 1e-3 and s.path_step >= s.path_steps - 1, 30)
        x, _ = H.ee_pose(arm, bus.state.q)
        check("still_reaches", ok and np.linalg.norm(x - goal) < 1.2e-3, (bus.status().error_pos,
                                                                            np.linalg.norm(x - goal)))
        bus.pump(2.5, lambda: bus.infos and bus.infos[-1].obstacles.seq == o.seq)
        check("obstacles_in_info", bus.infos and bus.infos[-1].obstacles.seq == o.seq and
              bus.infos[-1].obstacles.n == 1, bus.infos and bus.infos[-1].obstacles.seq)
        check("daemon_alive", procs.procs[1].poll() is None, procs.procs[1].poll())
    finally:
        procs.close()


def torque_steps(cmds):
    """Largest |tau_k - tau_{k-1}| over consecutive TORQUE commands."""
    worst = 0.0
    for (_, a), (_, b) in zip(cmds, cmds[1:]):
        if a.mode == b.mode == msgs.command_t.MODE_TORQUE and b.seq == a.seq + 1:
            worst = max(worst, max(abs(x - y) for x, y in zip(a.tau[:a.n], b.tau[:b.n])))
    return worst


def control():
    arm = H.arms.load("ur5")
    procs = H.Procs()
    P = "CTL"
    rate_max = 2000.0
    try:
        sim, d = start_pair(procs, "ur5", P, "lockstep", d_extra=["--tau-rate-max", str(rate_max)])
        bus = H.Bus(P)
        t = wait_running_target(bus, arm, P)
        check("running", t is not None and bus.status().mode == S.MODE_RUNNING, bus.status())
        bus.pump(0.5)
        c = bus.send("CONTROL", H.control(msgs.control_t.OP_STOP))
        ok = bus.wait_status(lambda s: s.mode == S.MODE_STOPPED and s.control_seq == c.seq, 5)
        check("stop_stopped", ok, bus.status().mode)
        n0 = len(bus.commands)
        bus.pump(0.3)
        after = [m for _, m in bus.commands[n0 + 2:]]
        check("stop_hold_commands", len(after) > 10 and all(m.mode == msgs.command_t.MODE_HOLD for m in after),
              len(after))
        c = bus.send("CONTROL", H.control(msgs.control_t.OP_RESUME))
        ok = bus.wait_status(lambda s: s.mode == S.MODE_RUNNING and s.control_seq == c.seq, 5)
        check("resume_running", ok and bus.status().prev_mode == S.MODE_STOPPED, bus.status().mode)
        ok = bus.wait_status(lambda s: s.error_pos < 1e-3, 30)
        check("resume_reaches", ok, bus.status().error_pos)
        # switch OSC -> joint: the joint controller holds where the arm is
        n_switch = len(bus.commands)
        c = bus.send("CONTROL", H.control(msgs.control_t.OP_SWITCH_CONTROLLER, msgs.control_t.CONTROLLER_JOINT))
        ok = bus.wait_status(lambda s: s.controller == msgs.control_t.CONTROLLER_JOINT and s.control_seq == c.seq, 5)
        check("switch_joint", ok and bus.status().mode == S.MODE_RUNNING, bus.status().controller)
        bus.pump(0.3)
        rej0 = bus.status().rejected_invalid
        bus.send("TARGET", H.task_target(t.position))        # task target for Joint: invalid
        q_now = np.array(bus.state.q[:6])
        qg = q_now + np.where(q_now > 0, -0.15, 0.15)      # towards 0: inside every joint's range
        jt = bus.send("TARGET", H.joint_target(qg))
        ok = bus.wait_status(lambda s: s.target_seq == jt.seq and s.error_joint < 0.01, 30)
        check("joint_target_reached", ok, bus.status().error_joint)
        check("task_target_invalid_for_joint", bus.status().rejected_invalid == rej0 + 1,
              bus.status().rejected_invalid - rej0)
        def joint_err():   # Joint wraps its error
            return np.max(np.abs((np.array(bus.state.q[:6]) - qg + np.pi) % (2 * np.pi) - np.pi))
        # the newest STATE this process has read can lag the one STATUS spoke of
        # (a loaded machine; lockstep runs at several kHz): give it up to 5 s
        t_end = time.monotonic() + 5
        while joint_err() >= 0.01 and time.monotonic() < t_end:
            bus.pump(0.05)
        check("joint_fk", joint_err() < 0.01, bus.state.q)
        c = bus.send("CONTROL", H.control(msgs.control_t.OP_SWITCH_CONTROLLER, msgs.control_t.CONTROLLER_OSC))
        ok = bus.wait_status(lambda s: s.controller == msgs.control_t.CONTROLLER_OSC and s.control_seq == c.seq, 5)
        bus.pump(0.5)
        check("switch_osc_holds", ok and bus.status().mode == S.MODE_RUNNING and bus.status().error_pos < 5e-3,
              bus.status().error_pos)
        worst = torque_steps(bus.commands[n_switch:])
        FIG["switch_max_torque_step"] = round(worst, 4)
        check("switch_torque_step_limited", worst <= rate_max * 1e-3 + 1e-9, worst)
        check("torque_changes", worst > 0, worst)
        # floating: no target at all
        c = bus.send("CONTROL", H.control(msgs.control_t.OP_SWITCH_CONTROLLER,
                                          msgs.control_t.CONTROLLER_FLOATING))
        ok = bus.wait_status(lambda s: s.controller == 0 and s.mode == S.MODE_IDLE, 5)
        check("switch_floating_idle", ok, bus.status().mode)
        rej0 = bus.status().rejected_invalid
        bus.send("TARGET", H.task_target(t.position))
        bus.send("TARGET", H.joint_target(qg))
        ok = bus.wait_status(lambda s: s.rejected_invalid == rej0 + 2, 5)
        check("floating_rejects_targets", ok and bus.status().mode == S.MODE_IDLE, bus.status().rejected_invalid)
        check("all_torques_limited", torque_steps(bus.commands) <= rate_max * 1e-3 + 1e-9, torque_steps(bus.commands))
        tau_max = np.array(arm.tau_max)
        check("all_torques_saturated_finite", all(
            all(math.isfinite(x) for x in m.tau) and np.all(np.abs(m.tau[:6]) <= tau_max + 1e-9)
            for _, m in bus.commands), "")
        # lockstep watchdog: no state at all (simulator killed) -> HOLD on wall time
        c = bus.send("CONTROL", H.control(msgs.control_t.OP_SWITCH_CONTROLLER, msgs.control_t.CONTROLLER_OSC))
        bus.wait_status(lambda s: s.control_seq == c.seq, 5)
        procs.stop(sim, signal.SIGKILL)
        ok = bus.wait_status(lambda s: s.mode == S.MODE_HOLD, 5)
        st = bus.status()
        FIG["lockstep_stale_age_us"] = st.transition_state_age_us
        check("lockstep_stale_hold", ok and st.fault == S.FAULT_STATE_STALE and
              500000 <= st.transition_state_age_us <= 500000 + 3 * 1000 + 20000, st.transition_state_age_us)
        # SIGTERM: a final HOLD command and STATUS, exit 0
        n0, s0 = len(bus.commands), len(bus.statuses)
        rc = procs.stop(d)
        bus.pump(0.5)
        last = bus.commands[-1][1] if len(bus.commands) > n0 else None
        check("sigterm_final_hold", rc == 0 and last is not None and last.mode == msgs.command_t.MODE_HOLD and
              bus.status().mode == S.MODE_HOLD and len(bus.statuses) > s0, (rc, last and last.mode))
    finally:
        procs.close()


def sliding(arm_name, *extra):
    """--controller sliding, lockstep, default gains: a 0.3 m position target (Cartesian mode)
    and a joint target (joint-space mode), each within 3 s simulated; what Sliding cannot use
    is rejected."""
    arm = H.arms.load(arm_name)
    procs = H.Procs()
    P = arm_name.upper() + "SL"
    C = msgs.control_t
    try:
        start_pair(procs, arm_name, P, "lockstep", d_extra=["--controller", "sliding"] + list(extra))
        bus = H.Bus(P, keep_commands=False)
        ok = bus.wait_status(lambda s: s.state_seq >= 0, 20)
        if not check("status_first", ok, "no STATUS with a state"):
            return
        bus.pump(2.5, lambda: bus.infos)
        info = bus.infos[-1] if bus.infos else None
        check("info_sliding_gains", info is not None and info.controller == C.CONTROLLER_SLIDING and
              info.gains.sliding_kd == 160 and info.gains.sliding_lambda == 5,
              info and (info.controller, info.gains.sliding_kd, info.gains.sliding_lambda))
        x0, _ = H.ee_pose(arm, bus.state.q)
        goal = np.asarray(x0) + np.array([0.1, -0.2, -0.2])
        rej0 = bus.status().rejected_invalid
        bus.send("TARGET", H.task_target(goal, H.rotz(H.ee_pose(arm, bus.state.q)[1], 0.3),
                                         dof=(1, 1, 1, 1, 1, 1)))   # orientation: not Sliding's
        ok = bus.wait_status(lambda s: s.rejected_invalid == rej0 + 1, 5)
        check("orientation_target_invalid", ok and bus.status().mode == S.MODE_IDLE, bus.status().rejected_invalid)
        t0 = bus.state.utime
        tgt = bus.send("TARGET", H.task_target(goal))
        ok = bus.wait_status(lambda s: s.mode == S.MODE_RUNNING and s.target_seq == tgt.seq and
                             s.error_pos < 1e-3 and s.state_utime > t0, 60)
        st = bus.status()
        FIG["task_reach_sim_s"] = round((st.state_utime - t0) * 1e-6, 3)
        check("task_reached_within_3s", ok and (st.state_utime - t0) * 1e-6 <= 3.0,
              f"{(st.state_utime - t0) * 1e-6:.3f} s, error_pos {st.error_pos}")
        bus.pump(0.3)
        ep = float(np.linalg.norm(H.ee_pose(arm, bus.state.q)[0] - goal))
        FIG["task_fk_error_mm"] = round(ep * 1e3, 4)
        check("task_fk", ep < 1e-3, ep)
        # joint space: 0.3 rad on every joint, towards 0 (inside every range)
        q_now = np.array(bus.state.q[:arm.ndof])
        qg = q_now + np.where(q_now > 0, -0.3, 0.3)
        t0 = bus.state.utime
        jt = bus.send("TARGET", H.joint_target(qg))
        ok = bus.wait_status(lambda s: s.target_seq == jt.seq and s.error_joint < 1e-3 and s.state_utime > t0, 60)
        st = bus.status()
        FIG["joint_reach_sim_s"] = round((st.state_utime - t0) * 1e-6, 3)
        check("joint_reached_within_3s", ok and (st.state_utime - t0) * 1e-6 <= 3.0,
              f"{(st.state_utime - t0) * 1e-6:.3f} s, error_joint {st.error_joint}")
        bus.pump(0.3)
        eq = float(np.max(np.abs(np.array(bus.state.q[:arm.ndof]) - qg)))
        FIG["joint_error_rad"] = round(eq, 6)
        check("joint_state", eq < 1e-3, eq)
        # a position-only PATH back towards the start, followed by Sliding's Cartesian mode
        xs = H.ee_pose(arm, bus.state.q)[0]
        p = path_request(xs, x0, max_velocity=0.3)
        p.start_from_current = True
        bus.send("PATH", p)
        devs = []
        ok = bus.wait_status(lambda s: s.path_seq == p.seq and s.path_steps > 0, 5)
        end = time.monotonic() + 30
        while ok and time.monotonic() < end:
            n0 = len(bus.statuses)
            bus.pump(0.1)
            devs += [st.error_pos for _, st in bus.statuses[n0:] if st.path_steps > 0]
            st = bus.status()
            if st.path_step >= st.path_steps - 1 and st.error_pos < 1e-3:
                break
        st = bus.status()
        FIG["path_max_deviation_mm"] = round(max(devs) * 1e3, 3) if devs else None
        check("path_followed", ok and st.path_step >= st.path_steps - 1 and st.error_pos < 1e-3 and devs and
              max(devs) < 0.01 and np.linalg.norm(H.ee_pose(arm, bus.state.q)[0] - x0) < 1e-3,
              (st.path_step, st.path_steps, st.error_pos, devs[:5]))
        # GAINS carry Sliding's gains: a complete set from INFO with kd and lambda changed
        g = bus.infos[-1].gains
        g.seq, g.sliding_kd, g.sliding_lambda = 0, 80.0, 8.0
        g = bus.send("GAINS", g)
        ok = bus.pump(3, lambda: bus.infos and bus.infos[-1].gains.seq == g.seq and
                      bus.status().gains_seq == g.seq)
        gi = bus.infos[-1].gains
        check("gains_set_sliding", ok and gi.sliding_kd == 80.0 and gi.sliding_lambda == 8.0 and
              bus.status().gains_seq == g.seq, (gi.seq, gi.sliding_kd, gi.sliding_lambda))
        x1 = H.ee_pose(arm, bus.state.q)[0] + np.array([0.0, 0.05, 0.05])
        tgt = bus.send("TARGET", H.task_target(x1))
        ok = bus.wait_status(lambda s: s.target_seq == tgt.seq and s.error_pos < 1e-3, 30)
        check("reaches_with_new_gains", ok, bus.status().error_pos)
        st = bus.status()
        check("no_faults", st.fault == S.FAULT_NONE and st.mode == S.MODE_RUNNING, (st.fault, st.mode))
    finally:
        procs.close()


def slideswitch():
    """UR5, lockstep: OSC -> Sliding -> OSC, each switch while the arm moves: the new controller
    holds where the arm is, and no torque step exceeds the rate limit (which binds)."""
    arm = H.arms.load("ur5")
    procs = H.Procs()
    P = "SLSW"
    C = msgs.control_t
    rate_max = 2000.0
    try:
        start_pair(procs, "ur5", P, "lockstep", d_extra=["--tau-rate-max", str(rate_max)])
        bus = H.Bus(P)
        t = wait_running_target(bus, arm, P)
        if not check("running", t is not None, bus.status()):
            return
        bus.wait_status(lambda s: s.ee_speed > 0.05, 10)
        n_switch = len(bus.commands)
        c = bus.send("CONTROL", H.control(C.OP_SWITCH_CONTROLLER, C.CONTROLLER_SLIDING))
        ok = bus.wait_status(lambda s: s.controller == C.CONTROLLER_SLIDING and s.control_seq == c.seq, 5)
        speed = bus.status().ee_speed
        FIG["speed_at_switch_to_sliding"] = round(speed, 3)
        check("switch_sliding_while_moving", ok and bus.status().mode == S.MODE_RUNNING and speed > 0.02, speed)
        ok = bus.wait_status(lambda s: s.ee_speed < 1e-3 and s.error_joint < 0.05, 20)
        check("sliding_holds", ok, (bus.status().ee_speed, bus.status().error_joint))
        x0, _ = H.ee_pose(arm, bus.state.q)
        goal = np.asarray(x0) + np.array([-0.1, 0.2, 0.2])
        tgt = bus.send("TARGET", H.task_target(goal))
        bus.wait_status(lambda s: s.target_seq == tgt.seq and s.ee_speed > 0.05, 10)
        c = bus.send("CONTROL", H.control(C.OP_SWITCH_CONTROLLER, C.CONTROLLER_OSC))
        ok = bus.wait_status(lambda s: s.controller == C.CONTROLLER_OSC and s.control_seq == c.seq, 5)
        speed = bus.status().ee_speed
        FIG["speed_at_switch_to_osc"] = round(speed, 3)
        check("switch_osc_while_moving", ok and bus.status().mode == S.MODE_RUNNING and speed > 0.02, speed)
        ok = bus.wait_status(lambda s: s.ee_speed < 1e-3 and s.error_pos < 5e-3, 20)
        check("osc_holds", ok, (bus.status().ee_speed, bus.status().error_pos))
        worst = torque_steps(bus.commands[n_switch:])
        FIG["max_torque_step"] = round(worst, 4)
        check("torque_step_limited", worst <= rate_max * 1e-3 + 1e-9, worst)
        check("rate_limit_binds", worst > 0.99 * rate_max * 1e-3, worst)
        check("no_faults", bus.status().fault == S.FAULT_NONE, bus.status().fault)
    finally:
        procs.close()


def seg_clearance(arm, q, sphere):
    """Closest approach of the arm's link segments (joint anchors in chain order, then EE: the
    segments AvoidObstacles acts on) to the sphere's surface, m (< 0: inside), from the
    generated T of armctl.arms."""
    q = np.asarray(q)[:arm.ndof]
    pts = [arm.T(j + ":anchor", q)[:3, 3] for j in arm.joint_names] + [arm.T("EE", q)[:3, 3]]
    c, r = np.asarray(sphere[:3]), sphere[3]
    best = 1e300
    for p1, p2 in zip(pts, pts[1:]):
        d = p2 - p1
        dd = float(d @ d)
        t = 0.0 if dd == 0 else min(1.0, max(0.0, float((c - p1) @ d) / dd))
        best = min(best, float(np.linalg.norm(c - (p1 + t * d))) - r)
    return best


def obstacle_run(procs, arm, P, goal, sphere, send, seconds, d_extra=()):
    """One lockstep OSC reach from armsim's start to goal, the clearance to sphere watched on
    every STATE; send: sphere sent as OBSTACLES first. Returns (bus, clearances)."""
    import lcm
    start_pair(procs, arm.name, P, "lockstep", d_extra=d_extra)
    # a 4 MB socket buffer (net.core.rmem_max here): a Python client behind a lockstep run
    # otherwise loses states in the kernel
    bus = H.Bus(P, lc=lcm.LCM(os.environ["LCM_DEFAULT_URL"] + "&recv_buf_size=4194304"), keep_commands=False)
    # kept raw (decoding and FK after the run) and queued without LCM's default cap of 30
    # messages per subscription, so a client behind a lockstep run loses none
    raw = []
    bus.lc.subscribe(P + "_STATE", lambda ch, data: raw.append(data)).set_queue_capacity(1 << 20)
    if not bus.wait_status(lambda s: s.state_seq >= 0, 20):
        return bus, []
    if send:
        o = msgs.obstacles_t()
        o.n = 1
        o.center = [list(sphere[:3])] + [[0.0] * 3] * 15
        o.radius = [sphere[3]] + [0.0] * 15
        bus.send("OBSTACLES", o)
        bus.pump(2.5, lambda: bus.infos and bus.infos[-1].obstacles.seq == o.seq)
    k0 = len(raw)
    t0 = msgs.decode(msgs.state_t, raw[-1]).utime   # the raw queue's own time, not the Bus's
    bus.send("TARGET", H.task_target(goal))
    # until the raw queue itself is past the end (the Bus's own STATE queue may run ahead)
    bus.pump(120, lambda: len(raw) > k0 and msgs.decode(msgs.state_t, raw[-1]).utime - t0 >= seconds * 1e6)
    states = {}
    for data in raw[k0:]:
        s = msgs.decode(msgs.state_t, data)
        states[s.seq] = s
    seqs = sorted(k for k in states if states[k].utime >= t0)
    FIG[P + "_states_seen"] = len(seqs)
    FIG[P + "_states_run"] = seqs[-1] - seqs[0] + 1 if seqs else 0   # = seen: none missed
    FIG[P + "_span_s"] = (states[seqs[-1]].utime - t0) * 1e-6 if seqs else 0
    return bus, [seg_clearance(arm, states[k].q, sphere) for k in seqs]


def obstacles():
    """UR5, lockstep, OSC with the daemon's default gains: a 5 cm sphere at the middle of the
    EE's straight way to a 0.3 m target. Without OBSTACLES a link segment passes through it;
    with them every segment stays out of it (every STATE armsim published, through the
    generated T) and the EE still gets within 1 cm of the target in 3 s. The field's range is
    --obstacle-threshold 0.08 m: at abr_control's 0.2 the target itself lies in the field
    (0.10 m from the surface), whose equilibrium is then 11 cm short of it (measured)."""
    arm = H.arms.load("ur5")
    x0 = None
    procs = H.Procs()
    try:
        # where armsim starts (its rest posture), for the goal and the sphere
        x0 = H.ee_pose(arm, arm.q_rest)[0]
        goal = np.asarray(x0) + np.array([0.1, -0.2, -0.2])
        sphere = list(0.5 * (np.asarray(x0) + goal)) + [0.05]
        bus, clear = obstacle_run(procs, arm, "OBS0", goal, sphere, False, 3.0)
        FIG["plain_deepest_inside_m"] = round(-min(clear), 4) if clear else None
        check("plain_run_enters_sphere", FIG["OBS0_span_s"] >= 3.0 and clear and min(clear) < -0.01,
              clear and min(clear))
        x = H.ee_pose(arm, bus.state.q)[0]
        check("plain_run_reaches", np.linalg.norm(x - goal) < 1e-3, np.linalg.norm(x - goal))
        procs.close()
        procs = H.Procs()
        bus, clear = obstacle_run(procs, arm, "OBS1", goal, sphere, True, 3.0,
                                  d_extra=["--obstacle-threshold", "0.08"])
        info = bus.infos[-1] if bus.infos else None
        check("obstacles_in_info", info is not None and info.obstacles.n == 1 and
              abs(info.obstacles.radius[0] - 0.05) < 1e-12, info and info.obstacles.n)
        FIG["avoid_closest_clearance_m"] = round(min(clear), 4) if clear else None
        FIG["avoid_states"] = len(clear)
        check("avoid_every_state_checked", FIG["OBS1_span_s"] >= 3.0 and
              len(clear) == FIG["OBS1_states_run"], (len(clear), FIG["OBS1_states_run"], FIG["OBS1_span_s"]))
        check("avoid_segments_outside", clear and min(clear) > 0, clear and min(clear))
        x = H.ee_pose(arm, bus.state.q)[0]
        err = float(np.linalg.norm(x - goal))
        FIG["avoid_ee_error_after_3s_m"] = round(err, 4)
        check("avoid_gets_near", err < 0.01, err)
        st = bus.status()
        check("avoid_no_faults", st.fault == S.FAULT_NONE and st.mode == S.MODE_RUNNING, (st.fault, st.mode))
    finally:
        procs.close()


def stale():
    """Realtime: armsim killed and restarted, then the daemon killed."""
    arm = H.arms.load("ur5")
    procs = H.Procs()
    P = "STL"
    stale_ms, rate = 50, 1000
    try:
        sim, d = start_pair(procs, "ur5", P, "realtime",
                            d_extra=["--stale-ms", str(stale_ms), "--rate", str(rate)])
        bus = H.Bus(P)
        t = wait_running_target(bus, arm, P)
        check("running", t is not None and bus.status().mode == S.MODE_RUNNING, bus.status())
        # realtime statistics over a few seconds (overruns and lost states reported, not asserted zero)
        n0, s0 = len(bus.commands), bus.status()
        w0 = time.monotonic()
        bus.pump(10.0)
        s1 = bus.status()
        cmds = [m for _, m in bus.commands[n0:]]
        seqs = [m.state_seq for m in cmds]
        gaps = sum(max(0, b - a - 1) for a, b in zip(seqs, seqs[1:]))
        FIG["rt_ticks"] = s1.ticks - s0.ticks
        FIG["rt_overruns"] = s1.overruns
        FIG["rt_states_unanswered"] = gaps   # two free-running 1 kHz loops beat
        FIG["rt_compute_median_us"] = round(s1.compute_median_us, 2)
        FIG["rt_jitter_median_us"] = round(s1.jitter_median_us, 2)
        FIG["rt_jitter_max_us"] = round(s1.jitter_max_us, 2)
        FIG["rt_period_mean_us"] = round(s1.period_mean_us, 2)
        dt = time.monotonic() - w0
        # deadlines missed by an overrun are skipped, not run late: fewer ticks on a loaded machine
        check("rt_tick_rate", 0.6 * rate < (s1.ticks - s0.ticks) / dt < 1.05 * rate,
              ((s1.ticks - s0.ticks) / dt, s1.overruns - s0.overruns))
        # the mean tick interval: never shorter than the period (less wake-up jitter);
        # longer by the deadlines skipped, as far as rt_tick_rate allows (0.6 x rate)
        check("rt_stats_consistent", s1.period_us == 1e6 / rate
              and s1.period_us - 100 < s1.period_mean_us < s1.period_us / 0.6
              and 0 < s1.compute_median_us <= s1.compute_max_us and s1.jitter_median_us <= s1.jitter_max_us
              and s1.stats_window_ticks == 1024 and 0 <= s1.overruns <= s1.ticks,
              dict(period_us=s1.period_us, period_mean_us=s1.period_mean_us, compute_median_us=s1.compute_median_us,
                   compute_max_us=s1.compute_max_us, jitter_median_us=s1.jitter_median_us,
                   jitter_max_us=s1.jitter_max_us, window=s1.stats_window_ticks, overruns=s1.overruns,
                   ticks=s1.ticks))
        check("rt_commands_answer_states", len(cmds) > 0.5 * (s1.ticks - s0.ticks) and
              all(b >= a for a, b in zip(seqs, seqs[1:])), (len(cmds), gaps))
        # kill the simulator: stale -> HOLD
        procs.stop(sim, signal.SIGKILL)
        ok = bus.wait_status(lambda s: s.mode == S.MODE_HOLD, 5)
        st = bus.status()
        age = st.transition_state_age_us
        FIG["stale_transition_age_us"] = age
        check("stale_hold", ok and st.fault == S.FAULT_STATE_STALE, (st.mode, st.fault))
        check("stale_age_window", stale_ms * 1000 <= age <= stale_ms * 1000 + 3 * 1e6 / rate, age)
        n0 = len(bus.commands)
        bus.pump(0.2)
        check("hold_commands", len(bus.commands) > n0 and
              all(m.mode == msgs.command_t.MODE_HOLD for _, m in bus.commands[n0:]), len(bus.commands) - n0)
        # restart: a new session (seq and utime from 0), RUNNING again by itself
        sim = H.armsim(procs, "ur5", P, "realtime")
        ok = bus.wait_status(lambda s: s.mode == S.MODE_RUNNING, 10)
        st = bus.status()
        check("restart_running", ok and st.prev_mode == S.MODE_HOLD, st.mode)
        check("fault_latched", st.fault == S.FAULT_STATE_STALE, st.fault)
        check("new_session_accepted", st.state_seq < 5000, st.state_seq)
        ok = bus.wait_status(lambda s: s.error_pos < 1e-3, 20)
        check("reaches_after_restart", ok, bus.status().error_pos)
        c = bus.send("CONTROL", H.control(msgs.control_t.OP_CLEAR_FAULT))
        ok = bus.wait_status(lambda s: s.control_seq == c.seq, 5)
        check("clear_fault", ok and bus.status().fault == S.FAULT_NONE and bus.status().mode == S.MODE_RUNNING,
              bus.status().fault)
        # kill the daemon: armsim's watchdog trips
        bus.pump(0.5)
        trips0 = bus.drivers[-1][1].watchdog_trips
        wd = bus.drivers[-1][1].watchdog_us
        kill_t = time.monotonic()
        procs.stop(d, signal.SIGKILL)
        ok = bus.pump(3, lambda: bus.drivers and bus.drivers[-1][1].watchdog_trips > trips0)
        dr = bus.drivers[-1][1]
        delay = dr.last_trip_wall_us * 1e-6 - kill_t
        FIG["driver_trip_after_kill_ms"] = round(delay * 1e3, 2)
        check("driver_watchdog_trip", ok and dr.mode == msgs.driver_status_t.MODE_SAFE and
              dr.safe_cause == msgs.driver_status_t.CAUSE_WATCHDOG, (dr.mode, dr.safe_cause))
        check("driver_trip_time", wd * 1e-6 - 0.01 <= delay <= wd * 1e-6 + 0.05, delay)
    finally:
        procs.close()


def userarm():
    """A model file neither armsim nor armctld was built with."""
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="armctld-user-"))
    procs = H.Procs()
    try:
        src = (H.REPO / "sim" / "models" / "ur5.xml").read_text()
        assert 'mass="2.275"' in src
        model = tmp / "ur5mod.xml"
        model.write_text(src.replace('mass="2.275"', 'mass="2.6"'))
        env = {"ARMCTL_CACHE": str(tmp / "cache")}
        os.environ.update(env)
        arm = H.arms.load(str(model))
        P = "UMOD"
        sim = H.armsim(procs, str(model), P, "lockstep")
        d = H.armctld(procs, str(model), P, "lockstep", env=env)
        bus = H.Bus(P, keep_commands=False)
        ok = bus.pump(60, lambda: bus.infos)
        info = bus.infos[-1] if bus.infos else None
        ref = H.arms.load("ur5")
        check("info_user_model", ok and info.arm_name == "ur5mod" and
              info.model_path == model.name and info.model_hash == arm.source_hash != ref.source_hash,
              info and (info.arm_name, info.model_path, info.model_hash, arm.source_hash, ref.source_hash))
        t = wait_running_target(bus, arm, P)
        ok = t is not None and bus.wait_status(lambda s: s.error_pos < 1e-3 and s.target_seq == t.seq, 30)
        x, _ = H.ee_pose(arm, bus.state.q)
        check("user_arm_reaches", ok and np.linalg.norm(x - np.array(t.position)) < 1e-3, bus.status())
        # the daemon really runs the perturbed model: gravity torque differs from ur5's
        g_user, g_ref = arm.g(bus.state.q[:6]), ref.g(bus.state.q[:6])
        check("model_differs", np.max(np.abs(g_user - g_ref)) > 0.1, np.max(np.abs(g_user - g_ref)))
    finally:
        procs.close()
        shutil.rmtree(tmp, ignore_errors=True)


def twoarms():
    procs = H.Procs()
    try:
        arms_ = {"A": "ur5", "B": "jaco2"}
        for P, a in arms_.items():
            start_pair(procs, a, "TWO" + P, "lockstep")
        import lcm
        lc = lcm.LCM()
        buses = {P: H.Bus("TWO" + P, lc=lc, keep_commands=False) for P in arms_}
        models = {P: H.arms.load(a) for P, a in arms_.items()}
        end = time.monotonic() + 20
        while time.monotonic() < end and not all(b.status() and b.status().state_seq >= 0 for b in buses.values()):
            buses["A"].pump(0.05)
        goals = {}
        for P, b in buses.items():
            x0, _ = H.ee_pose(models[P], b.state.q)
            goals[P] = x0 + np.array([0.1, -0.2, -0.2])
            b.send("TARGET", H.task_target(goals[P]))
        end = time.monotonic() + 40
        done = lambda: all(b.status().mode == S.MODE_RUNNING and b.status().error_pos < 1e-3 for b in buses.values())
        while time.monotonic() < end and not done():
            buses["A"].pump(0.05)
        for P, b in buses.items():
            x, _ = H.ee_pose(models[P], b.state.q)
            check("reached_" + arms_[P], np.linalg.norm(x - goals[P]) < 1e-3 and b.status().error_pos < 1e-3,
                  (b.status().error_pos, np.linalg.norm(x - goals[P])))
            check("own_prefix_" + arms_[P], b.infos and b.infos[-1].arm_name == arms_[P], "")
    finally:
        procs.close()


def alloc(clock, auth=""):
    """The tick thread allocates nothing after start-up (LD_PRELOAD counter), in either clock;
    `alloc CLOCK auth`: with every process authenticating (--key; tests/daemon/test_auth_attack.py)."""
    arm = H.arms.load("ur5")
    procs = H.Procs()
    P = "ALC"
    out = tempfile.mktemp(prefix="tick-alloc-")
    so = str(H.BUILD / "tests" / "daemon" / "libtick_alloc.so")
    key = []
    if auth:
        kdir = tempfile.mkdtemp(prefix="alloc-key-")
        H.A.keygen(os.path.join(kdir, "key"))
        key = ["--key", os.path.join(kdir, "key")]
        FIG["auth"] = True
    try:
        d = H.armctld(procs, "ur5", P, clock, ["--obstacle-gain", "1"] + key,
                      env={"LD_PRELOAD": so, "TICK_ALLOC_OUT": out, "TICK_ALLOC_SKIP": "50"})
        bus = H.Bus(P, keep_commands=False, auth=H.A.Auth.from_file(key[1]) if key else None)
        bus.pump(10, lambda: bus.status() is not None)

        def every_channel(goal, ctl_seq_ops):
            bus.send("TARGET", H.task_target(goal))
            pr = path_request(goal, goal, 0.2)
            pr.start_from_current = True
            pr.pos_profile, pr.n_sample_points = pr.POS_SIN_CURVE, 1000
            pr.sin_axes = [True, False, False]
            bus.send("PATH", pr)
            bus.pump(2.5, lambda: bus.infos)
            g = bus.infos[-1].gains
            g.seq = 0
            bus.send("GAINS", g)
            for op, ctl in ctl_seq_ops:
                bus.send("CONTROL", H.control(op, ctl))
            o = msgs.obstacles_t()
            bus.send("OBSTACLES", o)
            bus.raw("TARGET", b"junk")
            bus.raw("STATE", b"junk")
        # before any state, one message per channel too (liblcm caches each channel
        # name on first sight; udpm does that on its receive thread, but the
        # window should not depend on which thread sees a name first)
        every_channel([0.3, 0.0, 0.5], [(msgs.control_t.OP_RESET_INTEGRATOR, 0)])
        bus.pump(0.3)
        H.armsim(procs, "ur5", P, clock, key)
        bus.wait_status(lambda s: s.state_seq > 200, 20)
        x0, _ = H.ee_pose(arm, bus.state.q)
        # the counted window: every kind of input, planning, a switch and back, stop/resume
        C = msgs.control_t
        every_channel(x0 + np.array([0.1, -0.2, -0.2]),
                      [(C.OP_SWITCH_CONTROLLER, C.CONTROLLER_JOINT), (C.OP_SWITCH_CONTROLLER, C.CONTROLLER_OSC),
                       (C.OP_STOP, 0), (C.OP_RESUME, 0), (C.OP_CLEAR_FAULT, 0)])
        # a small sphere 0.15 m beside the EE, inside the field's range (AvoidObstacles runs its
        # whole step) but off the way, in a weak field (--obstacle-gain 1: at the default 20 this
        # wall-clock-paced sequence lets the field swing the UR5's free, light wrist to its
        # limits now and then, a HOLD this allocation scenario is not about); then Sliding on
        # both kinds of target, then the list cleared and OSC back for the final reach
        goal = x0 + np.array([0.1, -0.2, -0.2])
        o = msgs.obstacles_t()
        o.n, o.center, o.radius = 1, [list(x0 + np.array([0.0, 0.0, 0.15]))] + [[0.0] * 3] * 15, [0.01] + [0.0] * 15
        bus.send("TARGET", H.task_target(goal))
        bus.send("OBSTACLES", o)
        bus.pump(0.4)
        bus.send("CONTROL", H.control(C.OP_SWITCH_CONTROLLER, C.CONTROLLER_SLIDING))
        bus.send("TARGET", H.task_target(x0))
        bus.pump(0.3)
        bus.send("TARGET", H.joint_target(arm.q_rest))
        bus.pump(0.3)
        bus.send("CONTROL", H.control(C.OP_SWITCH_CONTROLLER, C.CONTROLLER_OSC))
        bus.send("OBSTACLES", msgs.obstacles_t())
        bus.send("TARGET", H.task_target(goal))
        bus.wait_status(lambda s: s.error_pos < 1e-3 and s.mode == S.MODE_RUNNING, 30)
        bus.pump(1.2)   # an INFO at 1 Hz in the window too
        st = bus.status()
        rc = procs.stop(d)
        text = pathlib.Path(out).read_text() if os.path.exists(out) else ""
        fields = dict(kv.split("=") for kv in text.split())
        FIG.update({"alloc_" + k: int(v) for k, v in fields.items()})
        check("alloc_report", rc == 0 and fields and int(fields["window_commands"]) > 1000, (rc, text))
        FIG["clock"] = clock
        check("alloc_window_zero", fields and int(fields["window_allocs"]) == 0, text)
        check("alloc_interposer_counts", fields and int(fields["main_allocs"]) > 0, text)
        junk = st.rejected_auth if auth else st.rejected_size   # with a key junk fails its MAC first
        check("alloc_run_did_work", st.ticks > 1000 and junk >= 2 and st.error_pos < 1e-3 and
              (not auth or (st.rejected_auth == junk and st.rejected_size == 0)),
              (st.ticks, st.rejected_size, st.rejected_auth, st.error_pos, st.mode, st.controller,
               st.target_seq, st.fault))
    finally:
        procs.close()
        if os.path.exists(out):
            os.unlink(out)
        if key:
            shutil.rmtree(os.path.dirname(key[1]), ignore_errors=True)



class FakePlant:
    """The test as the driver: publishes STATEs and collects the COMMANDs
    answering them (raw bytes too), so the daemon's lockstep rules and its
    fault handling can be driven state by state."""

    def __init__(self, bus, n):
        self.bus, self.n = bus, n
        self.raw = []
        bus.lc.subscribe(bus.p + "_COMMAND", lambda ch, data: self.raw.append(bytes(data)))

    def state(self, seq, utime, q, dq=None):
        s = msgs.state_t()
        s.seq, s.utime, s.n = seq, utime, self.n
        s.q = list(q) + [0.0] * (16 - self.n)
        s.dq = (list(dq) if dq is not None else [0.0] * self.n) + [0.0] * (16 - self.n)
        s.tau = [0.0] * 16
        return s

    def ask(self, s, timeout=2.0):
        """Publish s, return (command_t, raw bytes) answering it, or (None, None)."""
        k = len(self.raw)
        self.bus.raw("STATE", s.encode())
        for _ in range(2):
            self.bus.pump(timeout, lambda: any(msgs.decode(msgs.command_t, r).state_seq == s.seq
                                               for r in self.raw[k:]))
            for r in self.raw[k:]:
                c = msgs.decode(msgs.command_t, r)
                if c.state_seq == s.seq and c.state_utime == s.utime:
                    return c, r
        return None, None


def faults():
    """Lockstep rules and the faults that need clear_fault, with the test as the plant (jaco2:
    joints 1 and 2 are limited)."""
    arm = H.arms.load("jaco2")
    procs = H.Procs()
    P = "FLT"
    recovery, ramp = 20, 10
    try:
        d = H.armctld(procs, "jaco2", P, "lockstep", ["--recovery-ticks", str(recovery), "--ramp-ticks", str(ramp),
                                                   "--stale-ms", "1000"])
        bus = H.Bus(P, keep_commands=False)
        plant = FakePlant(bus, arm.ndof)
        bus.pump(10, lambda: bus.status() is not None)
        q = np.array(arm.q_rest)
        seq, ut = 0, 0
        c, r = plant.ask(plant.state(seq, ut, q))
        check("one_command_per_state", c is not None and c.mode == msgs.command_t.MODE_TORQUE, c)
        # a duplicate (same seq and utime) is answered with the very same bytes
        k = len(plant.raw)
        c2, r2 = plant.ask(plant.state(seq, ut, q))
        check("duplicate_same_bytes", r2 == r and len(plant.raw) == k + 1, (c2 and c2.seq, c and c.seq))
        for i in range(30):
            seq += 1; ut += 1000
            c, r = plant.ask(plant.state(seq, ut, q))
        g = arm.g(q)
        check("idle_gravity_compensation", c is not None and np.max(np.abs(np.array(c.tau[:6]) - g)) < 1e-6,
              (c and c.tau[:6], g))
        # q past a joint limit by less than the margin: no fault; by more: HOLD, latched
        lo = arm.q_min[1]
        seq += 1; ut += 1000
        qa = q.copy(); qa[1] = lo - 0.03
        c, _ = plant.ask(plant.state(seq, ut, qa))
        check("within_margin_no_fault", c is not None and c.mode == msgs.command_t.MODE_TORQUE and
              bus.status().fault == S.FAULT_NONE, c and c.mode)
        seq += 1; ut += 1000
        qa[1] = lo - 0.08
        c, _ = plant.ask(plant.state(seq, ut, qa))
        ok = bus.wait_status(lambda s: s.mode == S.MODE_HOLD, 3)
        check("out_of_limits_hold", ok and c is not None and c.mode == msgs.command_t.MODE_HOLD and
              bus.status().fault == S.FAULT_STATE_OUT_OF_LIMITS, (c and c.mode, bus.status().fault))
        for i in range(3 * recovery):
            seq += 1; ut += 1000
            c, _ = plant.ask(plant.state(seq, ut, q))
        check("needs_clear_fault", c is not None and c.mode == msgs.command_t.MODE_HOLD and
              bus.status().mode == S.MODE_HOLD, c and c.mode)
        cl = bus.send("CONTROL", H.control(msgs.control_t.OP_CLEAR_FAULT))
        bus.wait_status(lambda s: s.control_seq == cl.seq, 3)
        modes, taus = [], []
        for i in range(recovery + ramp + 5):
            seq += 1; ut += 1000
            c, _ = plant.ask(plant.state(seq, ut, q))
            modes.append(c.mode if c else None)
            taus.append(np.array(c.tau[:6]) if c else None)
        first = modes.index(msgs.command_t.MODE_TORQUE) if msgs.command_t.MODE_TORQUE in modes else -1
        check("recovers_after_n_fresh_ticks", first == recovery - 1, (first, modes[:recovery + 2]))
        # ramp: the k-th torque after HOLD is k/ramp of the full gravity torque
        ramp_ok = first >= 0 and all(np.max(np.abs(taus[first + k] - g * (k + 1) / ramp)) < 1e-6
                                     for k in range(ramp)) and np.max(np.abs(taus[first + ramp] - g)) < 1e-6
        check("torque_ramped_in", ramp_ok, [float(np.max(np.abs(t))) if t is not None else None
                                            for t in taus[max(first, 0):first + ramp + 1]])
        st = bus.status()
        check("fault_cleared", st.fault == S.FAULT_NONE and st.mode == S.MODE_IDLE, (st.fault, st.mode))
        # sessions: seq back within the stale timeout -> order; after it -> a new session
        rej = st.rejected_order
        c, _ = plant.ask(plant.state(0, 0, q), timeout=0.2)
        bus.pump(0.1)
        check("restart_too_soon_order", c is None and bus.status().rejected_order == rej + 1,
              bus.status().rejected_order - rej)
        bus.pump(1.2)   # > --stale-ms without an accepted state: HOLD (stale), then a new session
        check("stale_without_states", bus.status().mode == S.MODE_HOLD and bus.status().fault == S.FAULT_STATE_STALE,
              bus.status().mode)
        seq, ut = 0, 0
        c, _ = plant.ask(plant.state(seq, ut, q))
        ok = bus.wait_status(lambda s: 0 <= s.state_seq < 5, 2)
        check("new_session_accepted", c is not None and c.state_seq == 0 and ok, bus.status().state_seq)
        for i in range(recovery + 2):
            seq += 1; ut += 1000
            c, _ = plant.ask(plant.state(seq, ut, q))
        check("stale_recovers_by_itself", c is not None and c.mode == msgs.command_t.MODE_TORQUE and
              bus.status().fault == S.FAULT_STATE_STALE, (c and c.mode, bus.status().fault))
    finally:
        procs.close()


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
