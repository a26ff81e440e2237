"""armctl.client and the armctl CLI against a real armctld + armsim (UR5,
lockstep), one scenario per run, inside tests/netns-run:

    tests/netns-run .venv/bin/python tests/client/client_scenarios.py SCENARIO [ARGS]

Prints one JSON line {"checks": [[name, ok, detail], ...], "figures": {...}}
and exits 0 iff every check passed; test_client.py asserts the set of check
names too, so a check that stopped running fails. Scenarios:

  calls       every Client call: its acknowledgement (STATUS / INFO seqs), its
              timeout (no daemon; a daemon that never acknowledges) and its
              error path (bad arguments before sending, daemon rejections);
              a second client started later is not rejected; supersession
  fault       wait_until_reached raises FaultError (STATE_STALE, named) when
              armsim is killed mid-move
  tmux        `armctl status` in a real terminal (tmux), two screen captures
              showing live values; piped it prints plain lines
  log DIR     lcm-logger records a reach and a path into DIR/run.lcmlog for
              test_client.py's `armctl plot` checks
"""
import json
import os
import pathlib
import signal
import subprocess
import sys
import threading
import time

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "tests" / "daemon"))
import harness as H   # noqa: E402  (armsim / armctld starters, bounded stops)

from armctl import arms, demo, msgs, transformations   # noqa: E402
from armctl.client import (Client, Controller, Fault, FaultError, Mode, Reason,   # noqa: E402
                           RejectedError, State, SupersededError)
from armctl.path_planners import position_profiles as pp, velocity_profiles as vp   # noqa: E402

CHECKS = []
FIG = {}
ARMCTL = str(pathlib.Path(sys.executable).parent / "armctl")


def check(name, ok, detail=""):
    CHECKS.append([name, bool(ok), str(detail)[:800]])
    return ok


def raises(exc, fn, *a, **kw):
    """(True, the exception) if fn raises exc, else (False, what happened)."""
    try:
        r = fn(*a, **kw)
    except exc as e:
        return True, e
    except Exception as e:   # the wrong exception is a failed check, with its text
        return False, f"{type(e).__name__}: {e}"
    return False, f"returned {r!r}"


def start(procs, prefix, sim_extra=(), d_extra=("--stale-ms", "2000")):
    # a stale timeout of 2 s (lockstep default 0.5 s): a loaded machine that pauses
    # armsim must not fault a scenario that is not about faults
    sim = H.armsim(procs, "ur5", prefix, "lockstep", sim_extra)
    d = H.armctld(procs, "ur5", prefix, "lockstep", d_extra)
    return sim, d


def wait_state(c):
    """The first STATUS with a state and not in HOLD (armctld may have started long
    enough before armsim to go stale), with no fault latched."""
    s = c.status(timeout=20)
    end = time.monotonic() + 20
    while (s.state_seq < 0 or s.mode == Mode.HOLD) and time.monotonic() < end:
        s = c.status(timeout=5)
    if s.fault != Fault.NONE:
        c.clear_fault()
        s = c.status()
    return s


def calls():
    arm = arms.load("ur5")
    procs = H.Procs()
    P = "UR5C"
    try:
        start(procs, P)
        # ---- timeouts with nothing there, before the daemon is up on another prefix
        nobody = Client("NOBODY")
        t0 = time.monotonic()
        ok = all(raises(TimeoutError, f, timeout=0.2)[0]
                 for f in (nobody.status, nobody.state, nobody.info, nobody.driver))
        check("read_timeouts", ok and time.monotonic() - t0 < 2.0, time.monotonic() - t0)
        ok, e = raises(TimeoutError, nobody.stop, timeout=0.3)
        check("no_daemon_request_timeout", ok and "NOBODY_STATUS" in str(e), e)
        nobody.close()

        c = Client(P.lower())   # the prefix is upper-cased like msgs.channel
        st = wait_state(c)
        check("status_fields", isinstance(st, msgs.status_t) and st.mode == Mode.IDLE and st.state_seq >= 0,
              (st.mode, st.state_seq))
        s = c.state()
        check("state_arrays", isinstance(s, State) and s.q.dtype == np.float64 and s.q.shape == (6,)
              and s.dq.shape == (6,) and s.tau.shape == (6,) and s.seq >= 0 and s.utime >= 0,
              (s.q.shape, s.seq))
        s2 = c.state()
        check("state_fresh", s2.seq > s.seq, (s.seq, s2.seq))
        info = c.info()
        check("info_fields", info.arm_name == "ur5" and info.ndof == 6 and "EE" in info.frame_names
              and abs(info.gains.kp - 100) < 1e-12, (info.arm_name, info.ndof))
        d = c.driver()
        check("driver_fields", d.clock == msgs.driver_status_t.CLOCK_LOCKSTEP and d.n == 6, d.clock)

        # ---- task target: ack, reached, independent FK
        ok, e = raises(RuntimeError, c.wait_until_reached, 1e-3, 1.0)
        check("wait_without_target", ok and "no target" in str(e), e)
        x0 = arm.Tx("EE", c.state().q)
        q0 = arm.quaternion("EE", c.state().q)
        xg = x0 + [0.1, -0.15, -0.1]
        qg = transformations.quaternion_multiply(transformations.quaternion_about_axis(0.3, [0, 0, 1]), q0)
        seq = c.send_target(xg, abg=qg)
        st = c.last_ack
        check("target_acked", st.target_seq == seq and seq > 1.6e15 and st.mode == Mode.RUNNING,
              (seq, st.target_seq, st.mode))
        t_wall = time.monotonic()
        err = c.wait_until_reached(1e-3, 20)
        FIG["reach_wall_s"] = round(time.monotonic() - t_wall, 3)
        end = time.monotonic() + 10   # the orientation settles a little after the position
        while c.status().error_orient > 0.01 and time.monotonic() < end:
            pass
        q = c.state().q
        ep = float(np.linalg.norm(arm.Tx("EE", q) - xg))
        check("target_reached", err <= 1e-3 and ep < 2e-3, (err, ep))
        check("target_orientation", transformations.quaternion_angle(arm.quaternion("EE", q), qg) < 0.012,
              transformations.quaternion_angle(arm.quaternion("EE", q), qg))
        # Euler angles under an axis code, another frame with an offset
        frame = "link6"   # the wrist body: the EE site's parent
        R = arm.T(frame, q)[:3, :3]
        abg = transformations.euler_from_matrix(R, axes="sxyz")
        pf = arm.Tx(frame, q, x=[0, 0, 0.05])
        seq = c.send_target(pf + [0, 0, 0.02], abg=abg, axes="sxyz", ref_frame=frame, offset=[0, 0, 0.05])
        err = c.wait_until_reached(1e-3, 20)
        q = c.state().q
        check("frame_offset_target", frame in info.frame_names and c.last_ack.target_seq == seq and
              np.linalg.norm(arm.Tx(frame, q, x=[0, 0, 0.05]) - (pf + [0, 0, 0.02])) < 2e-3,
              (frame, err))
        # errors before anything is sent
        bad = [raises(ValueError, c.send_target, [0, 0]),
               raises(ValueError, c.send_target, [0, 0, float("nan")]),
               raises(ValueError, c.send_target, xg, ctrlr_dof="xyzab"),
               raises(ValueError, c.send_target, xg, abg=[1, 0, 0, 0.5]),
               raises(ValueError, c.send_target, xg, axes="qxyz"),
               raises(KeyError, c.send_target, xg, ref_frame="no_such_frame")]
        check("target_bad_arguments", all(b[0] for b in bad), [str(b[1])[:60] for b in bad])
        n_before = c.status().target_seq
        # rejected by the daemon: an absurd position (RANGE)
        ok, e = raises(RejectedError, c.send_target, [200.0, 0, 0])
        check("target_rejected_range", ok and e.reason == Reason.RANGE and c.status().target_seq == n_before, e)
        c.send_target(arm.Tx("EE", c.state().q) + [0, 0.1, 0])   # ~1 s of simulated time away
        ok, e = raises(TimeoutError, c.wait_until_reached, 1e-3, 0.01)
        check("wait_timeout", ok and "not reached within 0.01 s" in str(e), e)
        c.wait_until_reached(1e-3, 20)

        # ---- paths with the planner's options
        x1 = arm.Tx("EE", c.state().q)
        seq = c.send_path(x1 + [0.0, 0.1, 0.05], 0.3, pos_profile=pp.Ellipse(horz_stretch=0.3, plane="xy"),
                          vel_profile=vp.Linear(dt=0.001, acceleration=1.0))
        ack = c.last_ack
        err = c.wait_until_reached(1e-3, 20)
        check("path_acked_reached", ack.path_seq == seq and ack.path_steps > 0 and err <= 1e-3
              and np.linalg.norm(arm.Tx("EE", c.state().q) - (x1 + [0, 0.1, 0.05])) < 2e-3,
              (ack.path_seq, ack.path_steps, err))
        x2 = arm.Tx("EE", c.state().q)
        seq = c.send_path(x1, 0.3, start_position=x2, pos_profile=pp.SinCurve(axes=["z"], cycles=[1, 1, 1]),
                          vel_profile=vp.Gaussian(dt=0.001, acceleration=1.0),
                          start_orientation=[0, 0, 0, ], target_orientation=[0, 0, 0.2], ctrlr_dof="xyz")
        check("path_sin_given_start", c.wait_until_reached(1e-3, 20) <= 1e-3 and c.last_ack.path_seq == seq, seq)
        seq = c.send_path(x2, 0.3, pos_profile=pp.FromPoints([0, 0.5, 1], [[0, 0.3, 1], [0, 0.7, 1], [0, 0.5, 1]]),
                          target_orientation=q0, max_angular_velocity=1.0)
        check("path_points_orientation", c.wait_until_reached(1e-3, 20) <= 1e-3, seq)
        bad = [raises(ValueError, c.send_path, x1, -1),
               raises(ValueError, c.send_path, x1, 0.3, pos_profile=pp.Callback(lambda t: [t, t, t])),
               raises(ValueError, c.send_path, x1, 0.3, start_velocity=0.5),     # above the cruise speed
               raises(ValueError, c.send_path, x1, 0.3, start_orientation=[0, 0, 0]),
               raises(ValueError, c.send_path, x1, 0.3, pos_profile="linear")]
        check("path_bad_arguments", all(b[0] for b in bad), [str(b[1])[:60] for b in bad])

        # ---- gains: partial changes from INFO's gains in effect
        g0 = c.info().gains
        seq = c.set_gains(kp=150, null_damping_kv=5)
        g1 = c.info().gains
        check("gains_acked", c.last_ack.gains_seq == seq and g1.seq == seq, (seq, g1.seq))
        check("gains_partial", g1.kp == 150 and g1.null_damping_kv == 5 and g1.ko == g0.ko and g1.kv == g0.kv
              and g1.joint_kp == g0.joint_kp and g1.rest_q == g0.rest_q, (g1.kp, g1.ko, g1.kv))
        bad = [raises(ValueError, c.set_gains, kq=1), raises(ValueError, c.set_gains, kp=-1),
               raises(ValueError, c.set_gains, rest_q=[0, 0])]
        check("gains_bad_arguments", all(b[0] for b in bad), [str(b[1])[:60] for b in bad])
        ok, e = raises(RejectedError, c.set_gains, use_vmax=True, vmax=[0, 0])
        check("gains_rejected", ok and c.info().gains.kp == 150, e)
        c.set_gains(kp=100, null_damping_kv=10)

        # ---- obstacles: acknowledged through INFO
        seq = c.set_obstacles([([1.0, 1.0, 1.0], 0.1), [1.5, -1.0, 0.2, 0.05]])
        o = c.info().obstacles
        check("obstacles_acked", o.seq == seq and o.n == 2 and o.center[1] == [1.5, -1.0, 0.2]
              and o.radius[0] == 0.1, (o.seq, o.n))
        seq = c.set_obstacles([])
        check("obstacles_cleared", c.info().obstacles.n == 0 and c.info().obstacles.seq == seq, seq)
        bad = [raises(ValueError, c.set_obstacles, [([0, 0, 0], 0)]),
               raises(ValueError, c.set_obstacles, [([0, 0, 0], 0.1)] * 17)]
        check("obstacles_bad_arguments", all(b[0] for b in bad), [str(b[1])[:60] for b in bad])

        # ---- control requests
        seq = c.stop()
        check("stop_acked", c.last_ack.control_seq == seq and c.status().mode == Mode.STOPPED, c.status().mode)
        seq = c.resume()
        check("resume_acked", c.last_ack.control_seq == seq and c.status().mode == Mode.RUNNING, c.status().mode)
        seq = c.clear_fault()
        check("clear_fault_acked", c.last_ack.control_seq == seq, seq)
        seq = c.reset_integrator()
        check("reset_integrator_acked", c.last_ack.control_seq == seq, seq)
        seq = c.switch_controller("joint")
        check("switch_joint_acked", c.last_ack.control_seq == seq and c.status().controller == Controller.JOINT,
              c.status().controller)
        ok, e = raises(RejectedError, c.send_target, x1)
        check("task_target_rejected_for_joint", ok and e.reason == Reason.INVALID, e)
        qj = np.array(info.q_rest[:6]) + [0.2, -0.1, 0.1, 0.1, -0.1, 0.2]
        seq = c.send_joint_target(qj)
        err = c.wait_until_reached(2e-3, 20)
        check("joint_target_reached", err <= 2e-3 and np.abs(c.state().q - qj).max() < 5e-3,
              (err, np.abs(c.state().q - qj).max()))
        bad = [raises(ValueError, c.send_joint_target, [0] * 5),
               raises(ValueError, c.send_joint_target, [100.0] + [0] * 5),
               raises(ValueError, c.switch_controller, "pid")]
        check("control_bad_arguments", all(b[0] for b in bad), [str(b[1])[:60] for b in bad])
        c.switch_controller("sliding")      # armctld runs Sliding since issue 11 landed
        check("switch_sliding_acked", c.status().controller == Controller.SLIDING, c.status().controller)
        c.switch_controller("osc")
        check("switch_osc_acked", c.status().controller == Controller.OSC, c.status().controller)

        # ---- a second client started after the first: its requests are newer
        x3 = arm.Tx("EE", c.state().q)
        c.send_target(x3 + [0, 0, 0.03])
        c2 = Client(P)
        seq2 = c2.send_target(x3 + [0, 0.03, 0])
        check("second_client_accepted", c2.last_ack.target_seq == seq2 and seq2 > c._seq["TARGET"], seq2)
        ok, e = raises(SupersededError, c.wait_until_reached, 1e-3, 5)
        check("superseded", ok, e)
        check("second_client_reaches", c2.wait_until_reached(1e-3, 20) <= 1e-3, "")
        # the first client, still sending, is older on that channel: dropped as order
        ok, e = raises(RejectedError, c.send_target, x3)
        check("first_client_now_order", ok and e.reason == Reason.ORDER, e)
        c2.close()
        c.close()

        # ---- a daemon that publishes STATUS and INFO but never acknowledges: every
        # request times out
        fake = FakeStatus("FAKE")
        cf = Client("FAKE")
        reqs = {"stop": lambda: cf.stop(timeout=0.3), "resume": lambda: cf.resume(timeout=0.3),
                "clear_fault": lambda: cf.clear_fault(timeout=0.3),
                "reset_integrator": lambda: cf.reset_integrator(timeout=0.3),
                "switch_controller": lambda: cf.switch_controller("joint", timeout=0.3),
                "send_target": lambda: cf.send_target([0.1, 0.2, 0.3], timeout=0.3),
                "send_joint_target": lambda: cf.send_joint_target([0.1] * 6, timeout=0.3),
                "send_path": lambda: cf.send_path([0.1, 0.2, 0.3], 0.3, timeout=0.3),
                "set_gains": lambda: cf.set_gains(kp=10, timeout=0.3),
                "set_obstacles": lambda: cf.set_obstacles([([1, 1, 1], 0.1)], timeout=0.3)}
        res = {k: raises(TimeoutError, f) for k, f in reqs.items()}
        check("unacknowledged_timeout", all(ok and "not acknowledged" in str(e) for ok, e in res.values()),
              {k: str(e)[:70] for k, (ok, e) in res.items()})
        cf.close()
        fake.close()
    finally:
        procs.close()


class FakeStatus:
    """A STATUS and INFO publisher (10 Hz) that acknowledges nothing."""

    def __init__(self, prefix):
        import lcm
        self.lc = lcm.LCM()
        self.prefix = prefix
        self.stop = False
        self.t = threading.Thread(target=self.run, daemon=True)
        self.t.start()

    def run(self):
        s = msgs.status_t()
        s.target_seq = s.path_seq = s.gains_seq = s.control_seq = -1
        s.state_seq = 1
        info = msgs.arm_info_t()
        info.arm_name, info.model_path, info.model_hash = "fake", "", ""
        info.ndof = 6
        info.joint_names, info.frame_names = [""] * 16, ["EE"] + [""] * 95
        info.nframes, info.ee_frame = 1, 0
        info.gains.n, info.gains.seq, info.obstacles.seq = 6, -1, -1
        while not self.stop:
            s.seq += 1
            info.seq += 1
            self.lc.publish(self.prefix + "_STATUS", s.encode())
            self.lc.publish(self.prefix + "_INFO", info.encode())
            time.sleep(0.1)

    def close(self):
        self.stop = True
        self.t.join(1)


def fault():
    arm = arms.load("ur5")
    procs = H.Procs()
    P = "UR5F"
    try:
        sim, _ = start(procs, P, d_extra=())   # the default stale timeout, 0.5 s in lockstep
        c = Client(P)
        wait_state(c)
        x0 = arm.Tx("EE", c.state().q)
        c.send_path(x0 + [0.0, -0.3, -0.2], 0.05)   # ~7 s of simulated time: still moving at the kill
        killer = threading.Timer(0.15, lambda: sim.send_signal(signal.SIGKILL))
        killer.start()
        t0 = time.monotonic()
        ok, e = raises(FaultError, c.wait_until_reached, 1e-3, 20)
        FIG["fault_after_s"] = round(time.monotonic() - t0, 3)
        check("fault_raised", ok, e)
        if ok:
            check("fault_named", e.fault == Fault.STATE_STALE and e.fault.name == "STATE_STALE"
                  and e.fault_status == 0 and e.fault_status.name == "ARMCTL_OK" and "STATE_STALE" in str(e),
                  (e.fault, e.fault_status, str(e)))
            check("fault_status_attached", e.status.mode == Mode.HOLD, e.status.mode)
        # a fresh armsim: HOLD recovers by itself (stale), the fault stays latched until clear_fault
        H.armsim(procs, "ur5", P, "lockstep")
        ok = False
        end = time.monotonic() + 20
        while time.monotonic() < end and not ok:
            s = c.status(timeout=2)
            ok = s.mode != Mode.HOLD and s.state_seq >= 0
        check("recovers_after_restart", ok and c.status().fault == Fault.STATE_STALE, c.status().mode)
        c.clear_fault()
        check("clear_fault_clears", c.status().fault == Fault.NONE, c.status().fault)
        c.close()
    finally:
        procs.close()


def tmux():
    procs = H.Procs()
    P = "UR5T"
    sock = f"armctl-test-{os.getpid()}"
    try:
        start(procs, P)
        c = Client(P)
        wait_state(c)
        x = np.array(c.status().x)
        c.send_target(x + [0.05, 0.05, -0.05])
        tm = ["tmux", "-L", sock]
        subprocess.run(tm + ["new-session", "-d", "-x", "150", "-y", "30",
                             f"{ARMCTL} status {P} --interval 0.1"], check=True, timeout=10,
                       env=dict(os.environ, TERM="xterm"))
        def capture():
            return subprocess.run(tm + ["capture-pane", "-p"], capture_output=True, text=True,
                                  timeout=10).stdout
        screen1 = ""
        end = time.monotonic() + 10
        while time.monotonic() < end and "driver      LOCKSTEP" not in screen1:
            time.sleep(0.3)
            screen1 = capture()
        time.sleep(0.6)
        screen2 = capture()
        FIG["screen"] = screen2.splitlines()
        lines = screen2.splitlines()
        check("tmux_one_screen", lines and lines[0].startswith(f"armctl status {P}") and len(lines) <= 30,
              lines[:2])
        check("tmux_mode_running", any(l.startswith("mode        RUNNING") and "controller OSC" in l
                                       for l in lines), lines[1:3])
        check("tmux_sections", all(any(l.startswith(k) for l in lines) for k in
                                   ("fault       NONE", "errors      pos", "loop        ticks",
                                    "rejected    size 0", "driver      LOCKSTEP TORQUE", "watchdog")), lines)

        def state_seq(text):
            for l in text.splitlines():
                if l.startswith("state       seq "):
                    return int(l.split()[2])
            return -1
        check("tmux_live", 0 <= state_seq(screen1) < state_seq(screen2), (state_seq(screen1), state_seq(screen2)))
        check("tmux_redraws_in_place", screen2.count(f"armctl status {P}") == 1, screen2.count("armctl status"))
        subprocess.run(tm + ["kill-server"], timeout=10)
        p = subprocess.run([ARMCTL, "status", P, "--count", "3", "--interval", "0.1"], capture_output=True,
                           text=True, timeout=20)
        out = p.stdout.splitlines()
        check("piped_plain_lines", p.returncode == 0 and len(out) == 3 and
              all(l.startswith(f"prefix={P} mode=RUNNING") and "\x1b" not in l for l in out), out)
        p = subprocess.run([ARMCTL, "status", "NOPE", "--count", "1", "--interval", "0.1"], capture_output=True,
                           text=True, timeout=20)
        check("piped_no_daemon", p.returncode == 1 and "status=none" in p.stdout, p.stdout)
        c.close()
    finally:
        subprocess.run(["tmux", "-L", sock, "kill-server"], capture_output=True, timeout=10)
        procs.close()


def _record(arm, P, path):
    """One recording: armsim + armctld (lockstep), lcm-logger, a reach and a path.
    Returns (logger rc, caught up, errors, counts of TARGET and PATH in the log)."""
    procs = H.Procs()
    try:
        # as armctl.demo records: the lockstep pair niced below the logger, the
        # logger with a large socket buffer, and stopped only once it caught up
        # (under load it lost the PATH from its socket backlog, CI-like run)
        for p in start(procs, P):
            os.setpriority(os.PRIO_PROCESS, p.pid, 5)
        lg = procs.start(["/usr/bin/lcm-logger", "-q", "--force", "-c", f"{P}_.*"] + demo.logger_url_args()
                         + [str(path)])
        c = Client(P)
        wait_state(c)
        # lcm-logger is recording once its file holds data (lockstep STATEs flow
        # from the start); a fixed sleep lost the TARGET on a loaded CI machine
        t_end = time.monotonic() + 10
        while not (path.exists() and path.stat().st_size > 0) and time.monotonic() < t_end:
            time.sleep(0.05)
        time.sleep(0.2)
        x0 = arm.Tx("EE", c.state().q)
        c.send_target(x0 + [0.1, 0.0, -0.1])
        e1 = c.wait_until_reached(1e-3, 20)
        c.send_path(x0 + [0.0, -0.2, 0.0], 0.3, target_orientation=[0, 0, 0.3], axes="sxyz",
                    max_angular_velocity=1.0)
        e2 = c.wait_until_reached(1e-3, 20)
        last = c.status().state_utime
        c.close()
        caught_up = demo.wait_logged(path, f"{P}_STATE", last, 15.0)
        rc = procs.stop(lg, signal.SIGINT)
    finally:
        procs.close()
    import lcm
    n = {"TARGET": 0, "PATH": 0}
    for ev in lcm.EventLog(str(path), "r"):
        kind = ev.channel[len(P) + 1:]
        if kind in n:
            n[kind] += 1
    return rc, caught_up, (e1, e2), n


def log(outdir):
    """A log for armctl plot: one TARGET, one PATH and the run between them. lcm-logger
    is a UDP multicast receiver: on a starved CPU it can lose a message from its socket
    buffer, which no test can prevent, so a recording that lacks the TARGET or the PATH
    is made again (at most 3 times; the attempts are reported)."""
    arm = arms.load("ur5")
    path = pathlib.Path(outdir) / "run.lcmlog"
    for attempt in range(1, 4):
        rc, caught_up, (e1, e2), n = _record(arm, "UR5L", path)
        FIG.update(log_attempts=attempt, log_caught_up=caught_up, log_counts=n,
                   log_bytes=path.stat().st_size if path.exists() else 0)
        if n == {"TARGET": 1, "PATH": 1}:
            break
    check("log_recorded", rc == 0 and caught_up and FIG["log_bytes"] > 10000 and e1 <= 1e-3 and e2 <= 1e-3
          and n == {"TARGET": 1, "PATH": 1}, (rc, FIG))


SCENARIOS = {"calls": calls, "fault": fault, "tmux": tmux, "log": log}

if __name__ == "__main__":
    H.require_netns()
    name = sys.argv[1]
    try:
        SCENARIOS[name](*sys.argv[2:])
    except Exception as e:   # a crash is a failed check, reported with the rest
        import traceback
        check("scenario_completed", False, traceback.format_exc()[-700:])
    print(json.dumps({"checks": CHECKS, "figures": FIG}))
    sys.exit(0 if all(c[1] for c in CHECKS) else 1)
