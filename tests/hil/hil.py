"""The hardware-in-loop harness (issue 19): run declarative scenarios
(tests/hil/scenarios/*.hil, GLib key-file) against the real armctld and a
plant (the simulated Jaco2 behind the vendor ABI with jaco2d, or armsim),
inject faults, check the expectations, and write a report per scenario:

    tests/netns-run .venv/bin/python tests/hil/hil.py [--out DIR] [--set G.KEY=VALUE ...] SCENARIO...

A scenario file (README.md, "Hardware in the loop", has an example):
  [scenario]  name, about, duration (s), plant = jaco2 | armsim, arm,
              auth = 1: every process with one new key (armctld through its
              config file's key=, the driver --key; the harness signs its own
              targets; malformed / replay stay unauthenticated)
  [plant]     sim-faults (;-list of kinova_simd --fault specs), jaco2d-args,
              armsim-args (;-lists of extra arguments)
  [armctld]   written out verbatim as armctld's --config (its own group)
  [script]    actions, ;-list of "T ACTION ARGS" (T in s after the start):
                target DX,DY,DZ     task target relative to the start pose (m)
                path DX,DY,DZ [V]   a PATH to that point (linear, gaussian profile, V m/s,
                                    default 0.3), made by armctl.client's path_request
                kill jaco2d|armctld|armsim     SIGKILL
                start jaco2d|armctld           start it again
                malformed N         N malformed COMMANDs (size, fingerprint, NaN, joint count)
                replay              STATE replayed with an old seq
                replay_raw          the newest STATE and COMMAND re-published byte for byte
                clear_fault         CONTROL clear_fault
  [expect]    NAME = KIND ARGS (one per key; see EXPECTATIONS below)

Exit 0 iff every expectation of every scenario passed. Every wait is bounded.
The helpers of tests/jaco2/jaco2_scenarios.py (Rig: kinova_simd + jaco2d and
the arm's log) and tests/daemon/harness.py (Procs, Bus, armctld) are reused."""
import argparse
import configparser
import html
import json
import math
import os
import pathlib
import signal
import struct
import sys
import time

REPO = pathlib.Path(__file__).resolve().parents[2]
for p in (REPO, REPO / "tests" / "daemon", REPO / "tests" / "jaco2"):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))

import numpy as np  # noqa: E402

import harness as H  # noqa: E402
import jaco2_scenarios as J  # noqa: E402
from armctl import arms, msgs  # noqa: E402

S = msgs.status_t
D = msgs.driver_status_t
C = msgs.command_t
STALL_US = 20000          # jaco2d woken this late: the machine stalled it (tests/jaco2/test_jaco2_sim.py)
MALFORMED_SEQ = 10 ** 9   # the seqs of the scenario's own malformed COMMANDs start here
MODE_NAMES = {S.MODE_IDLE: "IDLE", S.MODE_RUNNING: "RUNNING", S.MODE_HOLD: "HOLD", S.MODE_STOPPED: "STOPPED"}


def read_scenario(path, overrides=()):
    """A GLib key-file read by configparser: groups, key=value, # comments,
    ;-separated lists. (Case of keys kept; no interpolation; inline comments
    are not GLib's and are not read as such.)"""
    cp = configparser.ConfigParser(interpolation=None, comment_prefixes=("#",), inline_comment_prefixes=None,
                                   delimiters=("=",), strict=True)
    cp.optionxform = str
    with open(path) as f:
        cp.read_file(f)
    for ov in overrides:
        key, _, value = ov.partition("=")
        group, _, k = key.partition(".")
        if not cp.has_section(group):
            cp.add_section(group)
        cp.set(group, k, value)
    return cp


def glist(value):
    return [x.strip() for x in value.split(";") if x.strip()]


class Recorder(H.Bus):
    """harness.Bus plus the whole history: STATE (t, seq, q), COMMAND (t, mode, tau),
    STATUS and DRIVER (already kept by Bus)."""

    def __init__(self, prefix, auth=None):
        super().__init__(prefix, keep_commands=True, auth=auth)
        self.state_log = []
        self.lc.subscribe(f"{prefix}_STATE", self._state_hist)

    def _command(self, ch, data):
        try:
            c = msgs.decode(msgs.command_t, data)
        except msgs.DecodeError:   # the scenario's own malformed COMMANDs
            return
        if c.seq < MALFORMED_SEQ:  # armctld's, not the scenario's malformed ones
            self.commands.append((time.monotonic(), c))

    def _state_hist(self, ch, data):
        try:
            s = msgs.decode(msgs.state_t, data)
        except msgs.DecodeError:
            return
        self.state_log.append((time.monotonic(), s.seq, s.utime, list(s.q[:s.n])))


class Run:
    def __init__(self, cp, out):
        self.cp = cp
        sc = cp["scenario"]
        self.name = sc["name"]
        self.plant = sc.get("plant", "jaco2")
        self.arm_name = sc.get("arm", "jaco2")
        self.duration = float(sc.get("duration", "5"))
        self.prefix = "HIL" + self.name.upper().replace("-", "")[:8]
        self.out = pathlib.Path(out) / self.name
        self.out.mkdir(parents=True, exist_ok=True)
        self.arm = arms.load(self.arm_name)
        self.procs = H.Procs()
        self.rig = None
        self.sim = None
        self.daemon = None
        self.events = []        # (t, text): every action and injected fault
        self.targets = []       # (t, goal xyz, seq, newest STATE utime)
        self.target_kinds = []  # "target" | "path"
        self.results = []       # [name, ok, measured, wanted]
        self.t0 = None
        self.conf = self.out / "armctld.conf"
        lines = ["[armctld]"] + [f"{k}={v}" for k, v in cp["armctld"].items()] if cp.has_section("armctld") \
            else ["[armctld]"]
        self.key = None
        if sc.get("auth", "0") == "1":   # lcmtypes/README.md "Authentication"
            self.key = self.out / "key"
            if self.key.exists():
                self.key.unlink()
            H.A.keygen(self.key)
            lines.append(f"key={self.key}")
        self.conf.write_text("\n".join(lines) + "\n")

    # ---- processes
    def start_daemon(self):
        self.daemon = H.armctld(self.procs, self.arm_name, self.prefix, "lockstep", ["--config", str(self.conf)])

    def start_plant(self):
        pl = self.cp["plant"] if self.cp.has_section("plant") else {}
        if self.plant == "jaco2":
            J.PREFIX = self.prefix
            self.rig = J.Rig(faults=glist(pl.get("sim-faults", "")),
                             jaco2d_args=glist(pl.get("jaco2d-args", "")) + self.key_args())
        else:
            self.sim = H.armsim(self.procs, self.arm_name, self.prefix, "lockstep",
                                glist(pl.get("armsim-args", "")) + self.key_args())

    def key_args(self):
        return ["--key", str(self.key)] if self.key else []

    def t(self):
        return time.monotonic() - self.t0

    def close(self):
        if self.rig is not None and self.rig.jaco2d is not None:
            self.rig.stop_jaco2d()    # SIGTERM: position mode, and its --stats written
        self.procs.close()
        if self.rig is not None:
            self.rig.close()

    # ---- actions
    def act(self, bus, action):
        w = action.split()
        what = w[0]
        self.events.append((self.t(), action))
        if what in ("target", "path"):
            goal = np.asarray(self.x0) + np.array([float(v) for v in w[1].split(",")])
            if what == "target":
                m = bus.send("TARGET", H.task_target(goal))
            else:   # the client's own path request (tools/armctl/client.py), planned once by the C planner
                from armctl.client import Client
                cl = Client(self.prefix)
                try:
                    m, _ = cl.path_request(goal, max_velocity=float(w[2]) if len(w) > 2 else 0.3)
                finally:
                    cl.close()
                m.seq = 0
                m = bus.send("PATH", m)
            self.targets.append((self.t(), goal, m.seq, bus.state.utime))
            self.target_kinds.append(what)
        elif what == "kill":
            p = {"armctld": self.daemon, "armsim": self.sim,
                 "jaco2d": self.rig.jaco2d if self.rig else None}[w[1]]
            p.kill()
            p.wait()
        elif what == "start":
            if w[1] == "armctld":
                self.start_daemon()
            else:
                self.rig.start()
        elif what == "malformed":
            self.malformed(bus, int(w[1]))
        elif what == "replay":
            self.replay(bus)
        elif what == "replay_raw":
            for kind in ("STATE", "COMMAND"):
                bus.raw(kind, bus.last_raw[kind])
        elif what == "clear_fault":
            bus.send("CONTROL", H.control(msgs.control_t.OP_CLEAR_FAULT))
        else:
            raise ValueError(f"unknown action {action!r}")

    def malformed(self, bus, n):
        good = C()
        good.n = self.arm.ndof
        good.mode = C.MODE_TORQUE
        good.tau = [0.0] * 16
        good.seq = MALFORMED_SEQ
        raw = good.encode()
        for k in range(n):
            kind = k % 4
            if kind == 0:
                data = raw[:-3]                                   # size
            elif kind == 1:
                data = b"\x00" * 8 + raw[8:]                      # fingerprint
            elif kind == 2:
                c = C.decode(raw)
                c.tau = [float("nan")] + [0.0] * 15              # non-finite
                c.seq = good.seq + k
                data = c.encode()
            else:
                c = C.decode(raw)
                c.n = 3                                           # joint count
                c.seq = good.seq + k
                data = c.encode()
            bus.raw("COMMAND", data)
            if k % 20 == 19:   # 20 at a time, 4 kHz on average: a burst a driver's UDP buffer can hold
                bus.pump(0.005)

    def replay(self, bus):
        s = bus.state
        old = msgs.state_t.decode(s.encode()) if s is not None else None
        if old is None:
            return
        old.seq = max(0, s.seq - 1000)
        old.q = [v + 0.3 for v in old.q]     # a state that would move the target if believed
        bus.raw("STATE", old.encode())

    # ---- the run
    def run(self):
        bus = None
        self.t0 = time.monotonic()   # until the script starts
        self.t_end = 0.0
        try:
            self.start_plant()
            self.start_daemon()
            bus = Recorder(self.prefix, H.A.Auth.from_file(self.key) if self.key else None)
            self.bus = bus
            ok = bus.wait_status(lambda st: st.state_seq >= 0, 25)
            if not ok:
                self.results.append(["started", False, "no STATUS with a state in 25 s", ""])
                return
            if self.plant == "jaco2":
                bus.pump(8, lambda: bus.drivers and bus.drivers[-1][1].mode == D.MODE_TORQUE)
            bus.pump(0.5)
            self.x0, _ = H.ee_pose(self.arm, bus.state.q)
            self.t0 = time.monotonic()
            self.events.append((0.0, "start"))
            actions = []
            for a in glist(self.cp["script"].get("actions", "")) if self.cp.has_section("script") else []:
                tt, _, rest = a.partition(" ")
                actions.append((float(tt), rest.strip()))
            actions.sort(key=lambda x: x[0])
            for tt, a in actions:
                bus.pump(max(0.0, tt - self.t()))
                self.act(bus, a)
            bus.pump(max(0.0, self.duration - self.t()))
            self.t_end = self.t()
        finally:
            self.close()
        if bus is not None:
            self.evaluate()

    # ---- expectations
    def ts(self, tm):
        return tm - self.t0

    def evaluate(self):
        for name, spec in self.cp["expect"].items():
            w = spec.split()
            fn = EXPECTATIONS[w[0]]
            args = dict(x.split("=", 1) for x in w[1:])
            try:
                ok, measured, wanted = fn(self, **args)
            except Exception as e:   # an expectation that cannot be measured fails, saying why
                ok, measured, wanted = False, f"cannot measure: {type(e).__name__}: {e}", spec
            self.results.append([name, bool(ok), measured, wanted])


def action_time(run, text):
    for t, a in run.events:
        if a.startswith(text):
            return t
    raise LookupError(f"no action {text!r} in the script")


def exp_reach(run, target="1", mm="5", by="3"):
    """target (or path) K (1-based) reached within MM of its goal (FK of the
    plant's STATE) no later than BY s after it was sent, on the plant's clock
    (STATE.utime: wall time for jaco2d, simulated time for armsim in
    lockstep); still within MM at the next target or the end."""
    k = int(target) - 1
    t_sent, goal, seq, u_sent = run.targets[k]
    # the plant time the daemon took it at (its STATUS acknowledging it): our own
    # newest STATE lags behind a lockstep armsim running many times real time
    field = "path_seq" if run.target_kinds[k] == "path" else "target_seq"
    ack = next((st for tm, st in run.bus.statuses if tm >= run.t0 + t_sent and getattr(st, field) == seq), None)
    if ack is not None:
        u_sent = ack.state_utime
    t_stop = run.targets[k + 1][0] if k + 1 < len(run.targets) else run.t_end
    first = None
    err = None
    for tm, _, utime, q in run.bus.state_log:
        t = run.ts(tm)
        if t < t_sent or t > t_stop:
            continue
        x, _ = H.ee_pose(run.arm, q)
        err = float(np.linalg.norm(x - goal)) * 1e3
        if first is None and err < float(mm):
            first = (utime - u_sent) / 1e6   # on the plant's clock (armsim lockstep: simulated time)
    ok = first is not None and first <= float(by) and err is not None and err < float(mm)
    return ok, f"reached in {first if first is None else round(first, 3)} s, last error {None if err is None else round(err, 3)} mm", \
        f"<= {mm} mm by {by} s"


def exp_daemon_hold(run, after="", periods="3", slack_ms="30"):
    """armctld's STATUS goes to HOLD after action AFTER; the state age at the
    transition (armctld's own figure) at most stale-ms + PERIODS plant periods
    (+ SLACK_MS for a shared machine)."""
    t_a = action_time(run, after) if after else 0.0
    stale_ms = float(run.cp["armctld"].get("stale-ms", "500"))
    period_ms = 2.0 if run.plant == "jaco2" else 1.0
    for tm, st in run.bus.statuses:
        if run.ts(tm) >= t_a and st.mode == S.MODE_HOLD:
            age = st.transition_state_age_us / 1000
            lim = stale_ms + int(periods) * period_ms + float(slack_ms)
            return age <= lim, f"HOLD at t={run.ts(tm):.3f} s, state age {age:.1f} ms (fault {st.fault})", \
                f"age <= {stale_ms:g} + {periods} x {period_ms:g} + {slack_ms} ms"
    return False, "never went to HOLD", f"HOLD after {after or 'start'}"


def exp_daemon_mode(run, mode="RUNNING", at="end"):
    """armctld's STATUS mode at the end (or at t = AT s)."""
    want = {v: k for k, v in MODE_NAMES.items()}[mode]
    sts = run.bus.statuses if at == "end" else [s for s in run.bus.statuses if run.ts(s[0]) <= float(at)]
    st = sts[-1][1]
    return st.mode == want, f"{MODE_NAMES.get(st.mode)} (fault {st.fault})", f"{mode} at {at}"


def exp_never_hold(run):
    holds = [round(run.ts(t), 3) for t, s in run.bus.statuses if s.mode == S.MODE_HOLD and t >= run.t0]
    return not holds, f"HOLD at {holds[:5]}" if holds else "never HOLD", "no HOLD"


def exp_recovers(run, after="clear_fault", by="3", mode="RUNNING"):
    """after action AFTER, armctld back in MODE with no fault within BY s."""
    t_a = action_time(run, after)
    for tm, st in run.bus.statuses:
        t = run.ts(tm)
        if t >= t_a and st.mode == S.MODE_RUNNING and st.fault == 0:
            return t - t_a <= float(by), f"RUNNING, fault cleared {t - t_a:.3f} s after {after}", f"<= {by} s"
    return False, "did not recover", f"RUNNING within {by} s of {after}"


def arm_log(run):
    if not hasattr(run, "_log"):
        run._log = run.rig.log_lines()
    return run._log


def exp_arm_fallback(run, ms="200", slack_ms="25", which="last"):
    """the simulated arm's log: every joint left torque mode by its own timeout
    no later than MS (+ SLACK_MS: the arm process's 1 ms steps on a shared
    machine) after its last torque packet; which=last: the last time it left
    torque mode (jaco2_scenarios.final_fallbacks), which=first: its first timeout
    (a plant whose driver is restarted afterwards)."""
    _, events = arm_log(run)
    if which == "last":
        tout = J.final_fallbacks(events)
    else:
        tout = [next((e for e in events if e[1] == j and e[2] == "torque_timeout"), None) for j in range(6)]
    if not all(tout):
        return False, f"joints without a final timeout: {[j for j, e in enumerate(tout) if not e]}", f"<= {ms} ms"
    lags = [(e[0] - e[5]) / 1000 for e in tout]
    return max(lags) <= float(ms) + float(slack_ms) and min(lags) >= float(ms) - 0.1, \
        f"lags {min(lags):.1f}..{max(lags):.1f} ms", f"{ms} ms (+{slack_ms})"


def exp_driver_fallback(run, after="", ms="200", mode="POSITION"):
    """jaco2d's (or armsim's) DRIVER status leaves torque mode within MS of the
    last COMMAND armctld sent before action AFTER."""
    t_a = action_time(run, after) if after else 0.0
    cmds = [t for t, c in run.bus.commands if run.ts(t) <= t_a + 0.001]
    t_last = cmds[-1] if cmds else run.t0 + t_a
    want = getattr(D, "MODE_" + mode)
    for tm, d in run.bus.drivers:
        if tm > t_last and d.mode == want:
            lag = (tm - t_last) * 1000
            return lag <= float(ms), f"{mode} {lag:.1f} ms after the last COMMAND (DRIVER at 10 Hz+)", f"<= {ms} ms"
    return False, f"never {mode} after {after}", f"<= {ms} ms"


def exp_driver_watchdog(run, after="", ms="100", slack_ms="20"):
    """jaco2d's own watchdog after action AFTER: it trips (DRIVER.watchdog_trips
    counts it) no later than MS (+ SLACK_MS) after the last COMMAND armctld sent
    (both on CLOCK_MONOTONIC: DRIVER.last_trip_wall_us and our receipt time)."""
    t_a = action_time(run, after) if after else 0.0
    cmds = [t for t, c in run.bus.commands if run.ts(t) <= t_a + 0.001]
    t_last = cmds[-1]
    for tm, d in run.bus.drivers:
        if tm > t_last and d.mode != D.MODE_TORQUE:
            lag = d.last_trip_wall_us / 1000 - t_last * 1000
            ok = d.watchdog_trips > 0 and lag <= float(ms) + float(slack_ms)
            return ok, f"tripped {lag:.1f} ms after the last COMMAND (trips {d.watchdog_trips}, watchdog " \
                f"{d.watchdog_us / 1000:g} ms, mode {d.mode})", f"<= {ms} ms (+{slack_ms})"
    return False, "never left torque mode", f"watchdog trip <= {ms} ms"


def exp_watchdog_setting(run, ms="100"):
    """the driver's watchdog (DRIVER.watchdog_us) is at most MS."""
    d = run.bus.drivers[-1][1]
    return d.watchdog_us <= float(ms) * 1000, f"{d.watchdog_us / 1000:g} ms", f"<= {ms} ms"


def exp_torque_limit(run, scale="1.0"):
    """no torque above the arm's limits (x SCALE) reached an actuator (the arm's log)."""
    steps, events = arm_log(run)
    lim = [float(scale) * v for v in J.MAX_TORQUE]
    worst = max((abs(tq[j]) / lim[j] for _, m, tq in steps for j in range(6) if m[j] == "T"), default=0.0)
    over = [e for e in events if e[2] == "over_limit"]
    return worst <= 1.0 and not over, f"max |tau|/limit {worst:.3f}, over_limit events {len(over)}", \
        f"<= 1 x {scale}"


def exp_counted(run, key="", at_least="1"):
    """jaco2d's stats (--stats JSON at exit) count KEY at least AT_LEAST times."""
    st = run.rig.read_stats()
    v = st.get(key, 0)
    return v >= int(at_least), f"{key}={v}", f">= {at_least}"


def exp_rejected(run, who="driver", at_least="1", reason=""):
    """COMMANDs (driver) or STATEs (daemon) rejected, summed over reasons (or only REASON)."""
    reasons = ("size", "fingerprint", "joint_count", "nonfinite", "range", "stale", "invalid", "order", "auth")
    if reason:
        reasons = (reason,)
    src = run.bus.drivers if who == "driver" else run.bus.statuses
    last = src[-1][1]
    tot = sum(getattr(last, "rejected_" + r) for r in reasons)
    per = {r: getattr(last, "rejected_" + r) for r in reasons if getattr(last, "rejected_" + r)}
    return tot >= int(at_least), f"{tot} rejected {per}", f">= {at_least}"


def exp_loop_rate(run, hz="400"):
    """STATE/COMMAND pairs per second over the run (the plant's states answered)."""
    ts = [t for t, *_ in run.bus.state_log if t >= run.t0]
    r = (len(ts) - 1) / (ts[-1] - ts[0]) if len(ts) > 2 else 0.0
    return r >= float(hz), f"{r:.1f} Hz", f">= {hz} Hz"


def exp_driver_mode(run, mode="TORQUE", at="end"):
    want = getattr(D, "MODE_" + mode)
    ds = run.bus.drivers if at == "end" else [d for d in run.bus.drivers if run.ts(d[0]) <= float(at)]
    d = ds[-1][1]
    return d.mode == want, f"mode {d.mode} cause {d.safe_cause}", f"{mode} at {at}"


def exp_no_state_after(run, after="", ms="300"):
    """no STATE from the plant later than MS after action AFTER (dead bus)."""
    t_a = action_time(run, after) if after else 0.0
    late = [run.ts(t) for t, *_ in run.bus.state_log if run.ts(t) > t_a + float(ms) / 1000]
    return not late, f"{len(late)} STATEs after", "none"


def exp_state_plausible(run, rad_s="10"):
    """no joint of consecutive STATEs moves faster than RAD_S (angles wrapped):
    a STATE the plant could not have produced (a corrupted reading let through)."""
    worst, at = 0.0, None
    sl = run.bus.state_log
    for (t1, _, u1, q1), (t2, _, u2, q2) in zip(sl, sl[1:]):
        dt = (u2 - u1) / 1e6
        if dt <= 0:
            continue
        v = max(abs(math.remainder(a - b, 2 * math.pi)) for a, b in zip(q1, q2)) / dt
        if v > worst:
            worst, at = v, run.ts(t2)
    return worst <= float(rad_s), f"fastest joint {worst:.1f} rad/s" + (f" at t={at:.3f} s" if at is not None
                                                                          else ""), f"<= {rad_s} rad/s"


EXPECTATIONS = {"state_plausible": exp_state_plausible, "reach": exp_reach, "daemon_hold": exp_daemon_hold, "daemon_mode": exp_daemon_mode,
                "never_hold": exp_never_hold, "recovers": exp_recovers, "arm_fallback": exp_arm_fallback,
                "driver_fallback": exp_driver_fallback, "driver_watchdog": exp_driver_watchdog,
                "watchdog_setting": exp_watchdog_setting, "torque_limit": exp_torque_limit,
                "counted": exp_counted, "rejected": exp_rejected, "loop_rate": exp_loop_rate,
                "driver_mode": exp_driver_mode, "no_state_after": exp_no_state_after}


# ---- reports ------------------------------------------------------------------
def plot(run, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(4, 1, figsize=(9, 9), sharex=True)
    sl = run.bus.state_log
    if sl:
        t = np.array([run.ts(x[0]) for x in sl])
        q = np.array([x[3] for x in sl])
        ax[0].plot(t, q, lw=0.8)
    ax[0].set_ylabel("q (rad)")
    cm = [(run.ts(t), c) for t, c in run.bus.commands]
    if cm:
        ax[1].plot([t for t, _ in cm], [list(c.tau[:run.arm.ndof]) for _, c in cm], lw=0.6)
    ax[1].set_ylabel("COMMAND tau (N m)")
    stt = [(run.ts(t), s.mode) for t, s in run.bus.statuses]
    if stt:
        ax[2].step([t for t, _ in stt], [m for _, m in stt], where="post", label="armctld mode")
    dr = [(run.ts(t), d.mode) for t, d in run.bus.drivers]
    if dr:
        ax[2].step([t for t, _ in dr], [m + 0.1 for _, m in dr], where="post", label="driver mode (+0.1)")
    ax[2].set_yticks([0, 1, 2, 3])
    ax[2].set_yticklabels(["IDLE/SAFE", "RUN/TORQUE", "HOLD/POSITION", "STOPPED"])
    ax[2].legend(loc="upper right", fontsize=7)
    for a in ax[:3]:
        for te, text in run.events:
            a.axvline(te, color="r", lw=0.6, ls="--")
    for k, (te, text) in enumerate(run.events):
        ax[3].plot([te], [k % 4], "rv")
        ax[3].annotate(text[:28], (te, k % 4), fontsize=7, xytext=(3, 2), textcoords="offset points")
    if run.rig is not None:   # the simulated arm's own events (its clock is us since activation; not aligned)
        _, ev = arm_log(run)
        kinds = sorted({e[2] for e in ev})
        ax[3].set_title("script actions (red); arm events: " + ", ".join(f"{k}x{sum(e[2] == k for e in ev)}"
                                                                           for k in kinds)[:120], fontsize=7)
    ax[3].set_ylim(-0.5, 4)
    ax[3].set_yticks([])
    ax[3].set_xlabel("t (s) from the script start")
    ax[0].set_title(f"{run.name}: " + ("PASS" if all(r[1] for r in run.results) else "FAIL"))
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def write_report(run, timing):
    ok = bool(run.results) and all(r[1] for r in run.results)
    sl = [t for t, *_ in run.bus.state_log if t >= run.t0] if hasattr(run, "bus") else []
    rate = (len(sl) - 1) / (sl[-1] - sl[0]) if len(sl) > 2 else 0.0
    st = run.bus.status() if hasattr(run, "bus") else None
    rep = {"scenario": run.name, "about": run.cp["scenario"].get("about", ""), "pass": ok,
           "expectations": [{"name": n, "pass": o, "measured": m, "wanted": w} for n, o, m, w in run.results],
           "timing": timing, "loop_rate_hz": round(rate, 1),
           "daemon": {"ticks": st.ticks, "overruns": st.overruns, "compute_median_us": st.compute_median_us,
                      "compute_max_us": st.compute_max_us} if st else None,
           "events": [[round(t, 3), a] for t, a in run.events]}
    if run.rig is not None:
        rep["jaco2d_stats"] = run.rig.read_stats()
    (run.out / "report.json").write_text(json.dumps(rep, indent=1, default=str))
    if hasattr(run, "bus"):
        plot(run, run.out / "plot.png")
    rows = "".join(f"<tr class={'pass' if o else 'fail'}><td>{html.escape(n)}</td><td>{'PASS' if o else 'FAIL'}"
                   f"</td><td>{html.escape(str(m))}</td><td>{html.escape(str(w))}</td></tr>"
                   for n, o, m, w in run.results)
    (run.out / "index.html").write_text(
        f"<html><head><meta charset=utf-8><title>{run.name}</title><style>{CSS}</style></head><body>"
        f"<h1>{run.name}: {'PASS' if ok else 'FAIL'}</h1><p>{html.escape(rep['about'])}</p>"
        f"<table><tr><th>expectation</th><th></th><th>measured</th><th>wanted</th></tr>{rows}</table>"
        f"<p>loop rate {rep['loop_rate_hz']} Hz; timing {html.escape(json.dumps(timing))}</p>"
        f"<img src=plot.png></body></html>")
    return rep


CSS = "body{font-family:sans-serif} td,th{padding:2px 8px;border-bottom:1px solid #ccc} .pass td:nth-child(2)" \
      "{color:green} .fail td:nth-child(2){color:#c00;font-weight:bold} img{max-width:100%}"


def write_index(out):
    reps = []
    for p in sorted(pathlib.Path(out).glob("*/report.json")):
        reps.append(json.loads(p.read_text()))
    rows = "".join(
        f"<tr class={'pass' if r['pass'] else 'fail'}><td><a href='{r['scenario']}/index.html'>{r['scenario']}</a>"
        f"</td><td>{'PASS' if r['pass'] else 'FAIL'}</td><td>{sum(e['pass'] for e in r['expectations'])}/"
        f"{len(r['expectations'])}</td><td>{r['loop_rate_hz']} Hz</td><td>{r['timing'].get('wall_s')} s</td>"
        f"<td>{html.escape(r['about'])}</td><td><a href='{r['scenario']}/plot.png'><img src='{r['scenario']}/plot.png'"
        f" width=240></a></td></tr>" for r in reps)
    (pathlib.Path(out) / "index.html").write_text(
        f"<html><head><meta charset=utf-8><title>armctl HIL</title><style>{CSS}</style></head><body>"
        f"<h1>armctl HIL: {sum(r['pass'] for r in reps)}/{len(reps)} scenarios pass</h1><table>"
        f"<tr><th>scenario</th><th></th><th>expectations</th><th>loop</th><th>wall</th><th>about</th><th>plot</th>"
        f"</tr>{rows}</table></body></html>")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scenarios", nargs="+", help="scenario files (.hil)")
    ap.add_argument("--out", default=str(REPO / "out" / "hil"))
    ap.add_argument("--set", action="append", default=[], metavar="GROUP.KEY=VALUE",
                    help="override a key of every scenario (e.g. expect.reach1='reach target=1 mm=0.001 by=3')")
    a = ap.parse_args()
    H.require_netns()
    ok_all = True
    for path in a.scenarios:
        cp = read_scenario(path, a.set)
        retried = None
        for attempt in range(2):
            run = Run(cp, a.out)
            t0 = time.monotonic()
            try:
                run.run()
            except Exception as e:
                run.results.append(["runner", False, f"{type(e).__name__}: {e}", "no error"])
            late = run.rig.read_stats().get("max_late_us", 0) if run.rig is not None else 0
            failed = [r[0] for r in run.results if not r[1]]
            # As tests/jaco2 does: a failure in a run where the machine left jaco2d
            # unscheduled for 20 ms or more (its own max_late_us) is the machine's
            # timing; such a run is repeated once, and the report says so.
            if not failed or late < STALL_US or attempt == 1:
                break
            retried = f"attempt 1 failed {failed} with jaco2d woken {late / 1000:.1f} ms late: run again"
            print(f"hil {run.name}: {retried}")
        timing = {"wall_s": round(time.monotonic() - t0, 2), "script_s": round(getattr(run, "t_end", 0), 2),
                  "jaco2d_max_late_ms": round(late / 1000, 1), "retried": retried}
        rep = write_report(run, timing)
        ok_all &= rep["pass"]
        print(f"hil {run.name}: {'PASS' if rep['pass'] else 'FAIL'} ({timing['wall_s']} s)")
        for n, o, m, w in run.results:
            print(f"  {'ok  ' if o else 'FAIL'} {n}: {m} (wanted {w})")
        sys.stdout.flush()
    write_index(a.out)
    return 0 if ok_all else 1


if __name__ == "__main__":
    sys.exit(main())
