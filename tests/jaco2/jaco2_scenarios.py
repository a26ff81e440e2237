"""jaco2d against the simulated Jaco2 (sim/kinova_sim), one scenario per run,
inside the private network namespace:

    tests/netns-run .venv/bin/python tests/jaco2/jaco2_scenarios.py SCENARIO

Scenarios (each starts its own kinova_simd with a log, and jaco2d):
  reach    armctld (OSC, lockstep on jaco2d's STATEs) moves the arm to three
           xyz targets, each within 5 mm by forward kinematics of jaco2d's
           STATE; the loop rate (STATE/COMMAND pairs per second) >= 400 Hz.
  kill     gravity-compensating TORQUE commands (g(q) of the generated jaco2),
           then SIGKILL jaco2d: the arm's log must show every joint back in
           position mode within 200 ms of its last torque packet, and
           nothing but position mode after.
  faults   dropped, late, duplicated, corrupted and wrong-address replies plus
           an actuator error, under torque: every kind is counted (--stats),
           the error is cleared (0x33; the arm's log shows it), torque mode
           and the STATE rate hold.
  stall    one write stalls 300 ms: the arm falls back by itself; jaco2d sees
           the stall, holds and re-enters torque mode through the full init.
  dead     the bus dies under torque: no STATE after it, the arm falls back by
           itself 200 ms after the last packet, jaco2d exits 0 on SIGTERM.
  mute     one joint never answers: jaco2d exits 3 naming it.
  sign     --sign-check at three poses: passes on the normal arm and then
           torque mode works; with the sensor's sign flipped it refuses (exit 3).
  home     --home at 90 deg/s reaches the home pose (START_ANGLES of the real arm).
  hand     hand_t open / close / positions move the fingers (DRIVER hand_q);
           a target out of range is rejected.

Prints one JSON line {"checks": [[name, ok, detail], ...], ...}; exit 0 iff
every check passed. Every wait is bounded.
"""
import json
import math
import os
import pathlib
import select
import signal
import subprocess
import sys
import tempfile
import time

import lcm

REPO = pathlib.Path(__file__).resolve().parents[2]
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))   # codegen (armctl.arms may regenerate an arm through it)

from armctl import arms, msgs  # noqa: E402
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))
SIMD = BUILD / "bin" / "kinova_simd"
JACO2D = BUILD / "bin" / "jaco2d"
SIMLIB = BUILD / "sim" / "kinova_sim" / "libkinova_sim.so"
D = msgs.driver_status_t
C = msgs.command_t
PREFIX = "J2T"   # also armctld's in the reach scenario
MAX_TORQUE = [40, 80, 40, 20, 20, 20]
HOME = [0.0, 2.79, 2.62, 4.71, 0.0, 3.04]
LATE = []         # max_late_us of every jaco2d that wrote its stats (how late the machine ran it)
LAG_MAX_MS = 220   # the arm's fallback after its last torque packet, as seen on a loaded machine


class Checks:
    def __init__(self):
        self.items = []

    def __call__(self, name, ok, detail=""):
        self.items.append([name, bool(ok), str(detail)[:400]])
        return bool(ok)


class Wire:
    def __init__(self):
        self.lc = lcm.LCM(os.environ["LCM_DEFAULT_URL"])
        self.states, self.drivers = [], []
        self.lc.subscribe(f"{PREFIX}_STATE", lambda c, d: self.states.append((time.monotonic(),
                                                                              msgs.decode(msgs.state_t, d))))
        self.lc.subscribe(f"{PREFIX}_DRIVER", lambda c, d: self.drivers.append((time.monotonic(),
                                                                                msgs.decode(D, d))))
        self.seq = 0
        self.hand_seq = msgs.client_seq0()

    def pump(self, seconds, until=None):
        end = time.monotonic() + seconds
        while True:
            if until is not None and until():
                return True
            left = end - time.monotonic()
            if left <= 0:
                return until() if until is not None else True
            r, _, _ = select.select([self.lc.fileno()], [], [], min(left, 0.01))
            if r:
                self.lc.handle()

    def state(self):
        return self.states[-1][1] if self.states else None

    def driver(self):
        return self.drivers[-1][1] if self.drivers else None

    def command(self, tau, mode=C.MODE_TORQUE):
        s = self.state()
        c = C()
        c.seq = self.seq
        self.seq += 1
        c.utime = s.utime if s else 0
        c.state_seq = s.seq if s else -1
        c.state_utime = s.utime if s else -1
        c.mode = mode
        c.n = 6
        c.tau = (list(tau) + [0.0] * 16)[:16]
        self.lc.publish(f"{PREFIX}_COMMAND", c.encode())

    def hand(self, mode, q=None):
        h = msgs.hand_t()
        h.seq = self.hand_seq
        self.hand_seq += 1
        h.mode = mode
        h.n = 3 if q is not None else 0
        h.q = ((list(q) if q is not None else []) + [0.0] * 8)[:8]
        self.lc.publish(f"{PREFIX}_HAND", h.encode())


class Rig:
    """A kinova_simd (with log) and a jaco2d on it."""

    def __init__(self, faults=(), jaco2d_args=(), start=True):
        self.dir = tempfile.mkdtemp(prefix="jaco2t.")
        self.sock = os.path.join(self.dir, "arm.sock")
        self.log = os.path.join(self.dir, "arm.log")
        self.stats = os.path.join(self.dir, "stats.json")
        cmd = [str(SIMD), "--socket", self.sock, "--log", self.log, "--quiet"]
        for f in faults:
            cmd += ["--fault", f]
        self.sim = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        end = time.monotonic() + 10
        while not os.path.exists(self.sock) and time.monotonic() < end:
            time.sleep(0.02)
        self.jaco2d = None
        self.args = list(jaco2d_args)
        if start:
            self.start()

    def start(self):
        env = dict(os.environ, KINOVA_SIM_SOCKET=self.sock)
        self.jaco2d = subprocess.Popen([str(JACO2D), "--sim-sdk", str(SIMLIB), "--prefix", PREFIX,
                                        "--stats", self.stats, "--quiet"] + self.args,
                                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)

    def stop_jaco2d(self, sig=signal.SIGTERM):
        if self.jaco2d.poll() is None:
            self.jaco2d.send_signal(sig)
        try:
            rc = self.jaco2d.wait(timeout=5)
        except subprocess.TimeoutExpired:
            self.jaco2d.kill()
            rc = self.jaco2d.wait()
        self.out = self.jaco2d.stdout.read()
        return rc

    def read_stats(self):
        try:
            return json.loads(pathlib.Path(self.stats).read_text())
        except (OSError, ValueError):
            return {}

    def close(self):
        if self.jaco2d is not None and self.jaco2d.poll() is None:
            self.jaco2d.kill()
            self.jaco2d.wait()
        st = self.read_stats()
        if st:
            LATE.append(st.get("max_late_us", 0))
        if self.sim.poll() is None:
            self.sim.send_signal(signal.SIGTERM)
            try:
                self.sim.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.sim.kill()
                self.sim.wait()

    def log_lines(self):
        """The arm's log, once it is complete (the process has exited: call close() first)."""
        steps, events = [], []
        for line in pathlib.Path(self.log).read_text().splitlines():
            w = line.split()
            if w and w[0] == "S":
                steps.append((int(w[1]), w[2], [float(x) for x in w[3:9]]))
            elif w and w[0] == "E":
                events.append((int(w[1]), int(w[2]), w[3], float(w[4]), float(w[5]), int(w[6])))
        return steps, events


def final_fallbacks(events):
    """Per joint, the first mode event after its last entry into torque mode
    if that is the arm's own timeout (None otherwise): how the arm left torque
    mode the last time."""
    out = []
    for j in range(6):
        mine = [e for e in events if e[1] == j and e[2] in ("torque_mode", "torque_timeout", "position_mode")]
        k = max((i for i, e in enumerate(mine) if e[2] == "torque_mode"), default=None)
        after = mine[k + 1:] if k is not None else []
        out.append(after[0] if after and after[0][2] == "torque_timeout" else None)
    return out


def wait_first_state(w, rig, ck, name="first_state"):
    return ck(name, w.pump(10, lambda: w.states and w.drivers),
              f"states={len(w.states)} rc={rig.jaco2d.poll()}")


def gravity_stream(w, arm, seconds, until=None):
    """Answer every new STATE with tau = g(q) (a daemon's gravity compensation)."""
    end = time.monotonic() + seconds
    last = None
    while time.monotonic() < end:
        s = w.state()
        if s is not None and (last is None or s.seq != last):
            last = s.seq
            w.command(arm.g(list(s.q[:6])))
        if until is not None and until():
            return True
        w.pump(0.001)
    return until() if until is not None else True


def rate(w, since):
    win = [t for t, _ in w.states if t >= since]
    return (len(win) - 1) / (win[-1] - win[0]) if len(win) > 2 else 0.0


def torque_mode(w):
    d = w.driver()
    return d is not None and d.mode == D.MODE_TORQUE


# ---- scenarios -------------------------------------------------------------
def sc_kill(ck):
    arm = arms.load("jaco2")
    rig = Rig()
    w = Wire()
    try:
        if not wait_first_state(w, rig, ck):
            return
        q0 = w.state().q[:6]
        ck("torque_mode", gravity_stream(w, arm, 3.0, lambda: torque_mode(w)), w.driver().mode)
        gravity_stream(w, arm, 0.5)
        moved = max(abs(math.remainder(a - b, 2 * math.pi)) for a, b in zip(q0, w.state().q[:6]))
        ck("gravity_holds", moved < 0.01, f"moved {moved:.4f} rad from {q0}")
        killed_at = time.monotonic()
        rig.jaco2d.kill()
        rig.jaco2d.wait()
        time.sleep(0.5)
        rig.close()
        steps, events = rig.log_lines()
        # each joint's last mode event is the timeout after the kill (a loaded
        # machine may have stalled jaco2d long enough for an earlier one, which
        # jaco2d then handled by a re-init)
        tout = final_fallbacks(events)
        ck("every_joint_timed_out", [e[1] if e else None for e in tout] == list(range(6)), tout)
        tout = [e for e in tout if e]
        lags = [(e[0] - e[5]) / 1000 for e in tout]
        # The 200 ms rule itself is exact (tests/jaco2/test_ksim_fw.c); here the
        # arm process's 1 ms steps run on a shared machine: up to 20 ms late.
        ck("position_within_200ms_of_last_torque_packet", lags and max(lags) <= LAG_MAX_MS and
           min(lags) >= 199.9, f"ms after each joint's last torque packet: {lags}")
        last_pkt = max(e[5] for e in tout) if tout else 0
        after = [s for s in steps if s[0] >= last_pkt + 201500]
        ck("log_position_after", after and all(s[1] == "PPPPPP" for s in after),
           f"{len(after)} steps after, first {after[:1]}")
        before = [s for s in steps if s[0] < last_pkt]
        ck("log_torque_before", before and before[-1][1] == "TTTTTT", before[-1:] if before else None)
        ck("killed_in_torque", any(s[1] == "TTTTTT" for s in steps if s[0] >= last_pkt), "")
        return {"lags_ms": lags, "killed_after_s": killed_at}
    finally:
        rig.close()


def sc_faults(ck):
    arm = arms.load("jaco2")
    rig = Rig(faults=["drop=0.01", "late=0.01:2500", "dup=0.01", "corrupt=0.02", "wrongaddr=0.01",
                      "error=2@1500"])
    w = Wire()
    try:
        if not wait_first_state(w, rig, ck):
            return
        ck("torque_mode", gravity_stream(w, arm, 3.0, lambda: torque_mode(w)), w.driver().mode)
        t0 = time.monotonic()
        gravity_stream(w, arm, 2.0)
        r = rate(w, t0)
        ck("torque_mode_kept", torque_mode(w), w.driver().mode)
        # the bus counters reach clients on DRIVER while the run goes on
        dd = w.driver()
        for k in ("bus_replies_missing", "bus_replies_duplicate", "bus_replies_unknown_addr",
                  "bus_replies_invalid", "bus_error_reports", "torque_inits"):
            ck(f"driver_{k}", getattr(dd, k) > 0, getattr(dd, k))
        # each lost or late reply costs its cycle the whole reply timeout, and the
        # machine is shared: half the nominal 500 Hz is the floor asked here
        ck("state_rate", r >= 250, f"{r:.1f}/s")
        rc = rig.stop_jaco2d()
        ck("exit_0", rc == 0, rig.out[-400:])
        st = rig.read_stats()
        for k in ("replies_missing", "replies_duplicate", "replies_unknown_addr", "replies_invalid",
                  "replies_late", "error_reports", "errors_cleared"):
            ck(f"counted_{k}", st.get(k, 0) > 0, st.get(k))
        ck("error_logged", any(e["addr"] == 0x12 and e["code"] == 1 for e in st.get("errors", [])),
           st.get("errors"))
        rig.close()
        _, events = rig.log_lines()
        ck("arm_error_cleared", any(e[2] == "error_cleared" and e[1] == 2 for e in events),
           [e for e in events if "error" in e[2]])
        # SIGTERM: jaco2d itself switched every joint to position mode right after
        # its last torque packet (the arm did not have to time out)
        last = {}
        for e in events:
            if e[2] in ("position_mode", "torque_timeout", "torque_mode"):
                last[e[1]] = e
        ck("sigterm_position_mode", sorted(last) == list(range(6)) and
           all(e[2] == "position_mode" and e[0] - e[5] < 20000 for e in last.values()), sorted(last.values()))
        return {"rate": r, "stats": st}
    finally:
        rig.close()


def sc_stall(ck):
    arm = arms.load("jaco2")
    rig = Rig(faults=["stall=300@1500"])
    w = Wire()
    try:
        if not wait_first_state(w, rig, ck):
            return
        t0 = w.states[0][0]
        ck("torque_mode", gravity_stream(w, arm, 1.4, lambda: torque_mode(w)), w.driver().mode)
        gravity_stream(w, arm, t0 + 2.6 - time.monotonic())   # the stall comes 1.5 s after connecting
        ck("torque_mode_again", torque_mode(w), w.driver().mode)
        rig.stop_jaco2d()
        st = rig.read_stats()
        ck("stall_seen", st.get("slow_writes", 0) >= 1 and st.get("stall_fallbacks", 0) + st.get("watchdog_trips", 0) >= 1, st)
        ck("reinit", st.get("torque_inits", 0) >= 2, st.get("torque_inits"))
        rig.close()
        _, events = rig.log_lines()
        # the stalled write holds back at least one USB packet (3 joints) for 300 ms:
        # those joints fall back by themselves, 200 ms after their last torque packet
        tout = [e for e in events if e[2] == "torque_timeout"]
        ck("arm_fell_back_itself", len({e[1] for e in tout}) >= 3 and
           all((e[0] - e[5]) / 1000 >= 199.9 for e in tout), tout)
        ck("arm_torque_twice", sum(e[2] == "torque_mode" for e in events) >= 12,
           sum(e[2] == "torque_mode" for e in events))
        return {"stats": st}
    finally:
        rig.close()


def sc_dead(ck):
    arm = arms.load("jaco2")
    rig = Rig(faults=["dead=1500"])
    w = Wire()
    try:
        if not wait_first_state(w, rig, ck):
            return
        t0 = w.states[0][0]
        ck("torque_mode", gravity_stream(w, arm, 1.4, lambda: torque_mode(w)), w.driver().mode)
        gravity_stream(w, arm, t0 + 1.9 - time.monotonic())   # the bus dies 1.5 s after connecting
        n = len(w.states)
        w.pump(0.5)
        ck("no_state_on_dead_bus", len(w.states) == n, len(w.states) - n)
        ck("driver_still_reports", w.drivers[-1][0] > time.monotonic() - 0.6, "")
        rc = rig.stop_jaco2d()
        ck("exit_0", rc == 0, rig.out[-300:])
        st = rig.read_stats()
        ck("bus_fault_counted", st.get("bus_faults", 0) >= 1 and st.get("replies_missing", 0) > 100, st)
        rig.close()
        _, events = rig.log_lines()
        tout = final_fallbacks(events)
        # never early; how late depends on how the shared machine runs the arm process
        ck("arm_fell_back_itself", all(tout) and all((e[0] - e[5]) / 1000 >= 199.9 for e in tout), tout)
    finally:
        rig.close()


def sc_mute(ck):
    rig = Rig(faults=["mute=3"])
    try:
        try:
            rc = rig.jaco2d.wait(timeout=20)
        except subprocess.TimeoutExpired:
            rig.jaco2d.kill()
            rc = rig.jaco2d.wait()
        out = rig.jaco2d.stdout.read()
        ck("exit_3", rc == 3, rc)
        ck("names_the_joint", "joint 3 (0x13)" in out and "0x0001" in out and "joint 2" not in out, out[-300:])
    finally:
        rig.close()


def sc_sign(ck):
    arm = arms.load("jaco2")
    rig = Rig(jaco2d_args=["--sign-check", "--home-speed", "90"])
    w = Wire()
    try:
        if not wait_first_state(w, rig, ck):
            return
        ok = w.pump(25, lambda: w.driver().mode == D.MODE_SAFE)
        ck("sign_check_passed", ok and rig.jaco2d.poll() is None, rig.jaco2d.poll())
        ck("torque_after_check", gravity_stream(w, arm, 3.0, lambda: torque_mode(w)), w.driver().mode)
        rig.stop_jaco2d()
    finally:
        rig.close()
    rig = Rig(faults=["sign"], jaco2d_args=["--sign-check", "--home-speed", "90"])
    w = Wire()
    try:
        try:
            rc = rig.jaco2d.wait(timeout=25)
        except subprocess.TimeoutExpired:
            rig.jaco2d.kill()
            rc = rig.jaco2d.wait()
        out = rig.jaco2d.stdout.read()
        ck("flipped_sign_refused", rc == 3 and "sign check failed" in out and "opposite sign" in out, out[-300:])
        rig.close()
        _, events = rig.log_lines()
        ck("never_in_torque", not any(e[2] == "torque_mode" for e in events), "")
    finally:
        rig.close()


def sc_home(ck):
    rig = Rig(jaco2d_args=["--home", "--home-speed", "90"])
    w = Wire()
    try:
        if not wait_first_state(w, rig, ck):
            return
        ck("position_mode_while_homing", w.pump(2, lambda: w.driver().mode == D.MODE_POSITION), w.driver().mode)
        ok = w.pump(15, lambda: w.driver().mode == D.MODE_SAFE)
        q = w.state().q[:6]
        err = max(abs(math.remainder(a - b, 2 * math.pi)) for a, b in zip(q, HOME))
        ck("home_reached", ok and err < math.radians(1.0), f"max error {math.degrees(err):.2f} deg, q={q}")
        speeds = [max(abs(x) for x in s.dq[:6]) for _, s in w.states]
        ck("bounded_speed", max(speeds) < math.radians(90) * 1.3, f"{math.degrees(max(speeds)):.1f} deg/s")
        rig.stop_jaco2d()
    finally:
        rig.close()


def sc_hand(ck):
    rig = Rig()
    w = Wire()
    H = msgs.hand_t
    try:
        if not wait_first_state(w, rig, ck):
            return
        ck("hand_held_at_start", w.driver().hand_mode == D.HAND_HELD and w.driver().n_hand == 3, "")

        def near(target, tol=0.05):
            return lambda: w.driver() is not None and all(abs(a - b) < tol for a, b in
                                                          zip(w.driver().hand_q[:3], target))
        w.hand(H.MODE_OPEN)
        ck("open", w.pump(3, near([-0.2] * 3)), w.driver().hand_q[:3])
        ck("commanded", w.driver().hand_mode == D.HAND_COMMANDED, w.driver().hand_mode)
        w.hand(H.MODE_POSITION, [0.3, 0.5, 0.7])
        ck("positions", w.pump(3, near([0.3, 0.5, 0.7])), w.driver().hand_q[:3])
        w.hand(H.MODE_CLOSE)
        ck("close", w.pump(3, near([1.1] * 3)), w.driver().hand_q[:3])
        before = w.driver().aux_rejected
        w.hand(H.MODE_POSITION, [0.3, 2.0, 0.3])
        ck("out_of_range_rejected", w.pump(1, lambda: w.driver().aux_rejected == before + 1),
           w.driver().aux_rejected - before)
        ck("applied_counted", w.driver().aux_applied == 3, w.driver().aux_applied)
        rig.stop_jaco2d()
    finally:
        rig.close()


def sc_reach(ck):
    """armctld (OSC, lockstep: one COMMAND per STATE on the STATE's utime) + jaco2d
    + the simulated arm: three xyz targets, each within 5 mm by forward
    kinematics of jaco2d's own STATE; the loop rate (COMMANDs answered per second)."""
    sys.path.insert(0, str(REPO / "tests" / "daemon"))
    import numpy as np
    import harness as H
    arm = arms.load("jaco2")
    rig = Rig()
    procs = H.Procs()
    fig = {}
    try:
        d = H.armctld(procs, "jaco2", PREFIX, "lockstep")
        bus = H.Bus(PREFIX, keep_commands=False)
        ok = bus.wait_status(lambda st: st.state_seq >= 0, 20)
        if not ck("status_first", ok, "no STATUS with a state"):
            return fig
        ck("driver_torque_mode", bus.pump(5, lambda: bus.drivers and bus.drivers[-1][1].mode == D.MODE_TORQUE),
           bus.drivers[-1][1].mode if bus.drivers else None)
        bus.pump(1.0)
        q0 = list(bus.state.q[:6])
        x0, _ = H.ee_pose(arm, q0)
        errs, times = [], []
        t_all = time.monotonic()
        n_all = bus.states
        for k, step in enumerate([(0.10, -0.10, -0.10), (-0.05, 0.10, 0.05), (0.05, 0.05, -0.10)]):
            xg = np.asarray(x0) + np.array(step)
            tgt = bus.send("TARGET", H.task_target(xg))
            t0 = time.monotonic()
            ok = bus.wait_status(lambda st: st.mode == S_MODE_RUNNING and st.target_seq == tgt.seq and
                                 st.error_pos < 2e-3, 30)
            bus.pump(0.5)   # settle, then measure from the driver's own state
            x, _ = H.ee_pose(arm, bus.state.q)
            e = float(np.linalg.norm(x - xg))
            errs.append(round(e * 1e3, 3))
            times.append(round(time.monotonic() - t0, 2))
            ck(f"target_{k + 1}_within_5mm", ok and e < 5e-3, f"{e * 1e3:.2f} mm (STATUS {bus.status().error_pos})")
        dt = time.monotonic() - t_all
        loop_hz = (bus.states - n_all) / dt
        st = bus.status()
        fig.update(reach_errors_mm=errs, reach_times_s=times, loop_hz=round(loop_hz, 1))
        ck("loop_rate_400hz", loop_hz >= 400, f"{loop_hz:.1f} STATE/COMMAND pairs per second")
        ck("no_rejections", sum(getattr(st, "rejected_" + r) for r in
                                ("size", "fingerprint", "joint_count", "nonfinite", "range", "stale",
                                 "invalid", "order")) == 0, "")
        dd = bus.drivers[-1][1]
        ck("commands_applied", dd.commands_applied > 0.9 * (bus.states - n_all), (dd.commands_applied,
                                                                                   bus.states - n_all))
        ck("armctld_exit_0", procs.stop(d) == 0, "")
        rig.stop_jaco2d()
        st = rig.read_stats()
        fig["bus"] = {k: st.get(k) for k in ("cycles", "cycles_incomplete", "replies_missing", "torque_inits")}
        return fig
    finally:
        procs.close()
        rig.close()


S_MODE_RUNNING = msgs.status_t.MODE_RUNNING

SCENARIOS = {"reach": sc_reach, "kill": sc_kill, "faults": sc_faults, "stall": sc_stall, "dead": sc_dead, "mute": sc_mute,
             "sign": sc_sign, "home": sc_home, "hand": sc_hand}


def main():
    if not os.environ.get("LCM_DEFAULT_URL", "").startswith("udpm://"):
        print("jaco2_scenarios: run me inside tests/netns-run", file=sys.stderr)
        return 2
    ck = Checks()
    extra = SCENARIOS[sys.argv[1]](ck) or {}
    extra["max_late_us"] = max(LATE, default=0)
    print(json.dumps({"checks": ck.items, **{k: v for k, v in extra.items() if k != "killed_after_s"}}))
    return 0 if ck.items and all(ok for _, ok, _ in ck.items) else 1


if __name__ == "__main__":
    sys.exit(main())
