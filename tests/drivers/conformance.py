"""Driver conformance test: what every driver (armsim, the pygame plant, the
Jaco2 driver) must do on the wire, parametrised by its command line.

    tests/netns-run .venv/bin/python tests/drivers/conformance.py \\
        --clock realtime|lockstep --prefix P [--tau-echo] -- DRIVER ARGS...

Run it inside the private network namespace (it refuses a non-udpm URL). It
starts the driver (whose arguments must select the same clock and prefix),
plays the daemon's part on <P>_COMMAND and checks, from <P>_STATE and
<P>_DRIVER (rules: lcmtypes/README.md):

  both clocks : STATE with consistent seq / utime at the clock's rate, DRIVER
                valid (msg_check's rules, in Python) and telling the clock;
                no COMMAND yet -> safe action (CAUSE_NO_COMMAND); the newest
                valid COMMAND applied; malformed COMMANDs (garbage, truncated,
                wrong n, NaN, bad mode, old seq) rejected and counted one each
                per reason; HOLD -> safe action; SIGTERM -> safe action
                (CAUSE_SHUTDOWN) then exit 0.
  realtime    : no valid COMMAND for the watchdog time -> safe action, one
                counted trip at the right wall time, resume on the next
                valid COMMAND.
  lockstep    : no answer -> the same STATE re-published after the timeout
                (counted), time does not advance; one step per answer; a
                duplicate answer is ignored (counted); an answer to another
                state is stale (counted) and does not step.

--tau-echo: the driver reports the applied torque in STATE.tau (simulators),
so "applied" is also checked on the torque itself.

Prints one JSON line {"checks": [[name, ok, detail], ...], "driver_rc": N}
and exits 0 iff every check passed. Every wait is bounded.
"""
import argparse
import json
import math
import os
import pathlib
import random
import signal
import subprocess
import sys
import time

import lcm

from armctl import msgs

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "daemon"))
import harness  # noqa: E402  (its pump: the one receive loop the test scripts share)

D = msgs.driver_status_t
C = msgs.command_t


class Wire:
    """The test's side of the wire: newest STATE / DRIVER, and a log of states."""

    def __init__(self, url, prefix):
        self.lc = lcm.LCM(url)
        self.prefix = prefix
        self.states = []        # (monotonic s, state_t, raw bytes)
        self.drivers = []       # (monotonic s, driver_status_t)
        self.bad = []           # decode errors seen (must stay empty)
        self.lc.subscribe(f"{prefix}_STATE", self._on_state)
        self.lc.subscribe(f"{prefix}_DRIVER", self._on_driver)
        self.cmd_seq = 0
        self.last_send = None
        self.gaps = []          # seconds between consecutive sends (a loaded machine can stall us)

    def _on_state(self, ch, data):
        try:
            self.states.append((time.monotonic(), msgs.decode(msgs.state_t, data), bytes(data)))
        except msgs.DecodeError as e:
            self.bad.append(f"STATE: {e}")

    def _on_driver(self, ch, data):
        try:
            self.drivers.append((time.monotonic(), msgs.decode(D, data)))
        except msgs.DecodeError as e:
            self.bad.append(f"DRIVER: {e}")

    def pump(self, seconds, until=None):
        """Handle messages for up to `seconds` (or until until() is true)."""
        return harness.pump(self.lc, seconds, until)

    def driver(self):
        return self.drivers[-1][1] if self.drivers else None

    def state(self):
        return self.states[-1][1] if self.states else None

    def send_raw(self, data):
        self.lc.publish(f"{self.prefix}_COMMAND", data)

    def command(self, n, tau=None, mode=C.MODE_TORQUE, state=None, seq=None):
        c = C()
        if seq is None:
            seq = self.cmd_seq
            self.cmd_seq += 1
        c.seq = seq
        c.utime = state.utime if state is not None else 0
        c.state_seq = state.seq if state is not None else -1
        c.state_utime = state.utime if state is not None else -1
        c.mode = mode
        c.n = n
        c.tau = ((list(tau) if tau is not None else []) + [0.0] * C.NMAX)[:C.NMAX]
        return c

    def send(self, c):
        data = c.encode()
        self.send_raw(data)
        now = time.monotonic()
        if self.last_send is not None:
            self.gaps.append(now - self.last_send)
        self.last_send = now
        return data


class Checks:
    def __init__(self):
        self.items = []

    def __call__(self, name, ok, detail=""):
        self.items.append([name, bool(ok), str(detail)[:400]])
        return bool(ok)


def driver_status_ok(d):
    """msg_check's rules for driver_status_t, in Python."""
    safe = d.mode == D.MODE_SAFE
    return (d.clock in (D.CLOCK_REALTIME, D.CLOCK_LOCKSTEP)
            and d.mode in (D.MODE_SAFE, D.MODE_TORQUE, D.MODE_POSITION)
            and D.CAUSE_NONE <= d.safe_cause <= D.CAUSE_SHUTDOWN
            and safe == (d.safe_cause != D.CAUSE_NONE)
            and 1 <= d.n <= 16 and 0 <= d.n_hand <= msgs.hand_t.NMAX
            and (d.n_hand == 0) == (d.hand_mode == D.HAND_NONE)
            and d.period_us > 0 and d.watchdog_us > 0
            and all(math.isfinite(x) for x in d.hand_q[:d.n_hand])
            and min(d.steps, d.commands_applied, d.watchdog_trips, d.lockstep_timeouts) >= 0)


REJECT_FIELDS = ("rejected_size", "rejected_fingerprint", "rejected_joint_count",
                 "rejected_nonfinite", "rejected_range", "rejected_stale",
                 "rejected_invalid", "rejected_order")


def counters(d):
    return {f: getattr(d, f) for f in REJECT_FIELDS + ("commands_applied", "commands_duplicate",
                                                         "watchdog_trips", "lockstep_timeouts")}


def malformed(w, n, applied_seq, state):
    """Send one COMMAND of each malformed kind (applied_seq: the newest applied
    COMMAND's seq, for an old one); returns the counts each reason should gain."""
    rng = random.Random(7)
    sent = {}
    w.send_raw(bytes(rng.randrange(256) for _ in range(200)))          # garbage
    sent["rejected_fingerprint"] = 1
    ok = w.command(n, [0.1] * n, state=state).encode()
    w.send_raw(ok[:-3])                                                  # truncated
    w.send_raw(ok + b"\0")                                               # trailing byte
    sent["rejected_size"] = 2
    w.send(w.command(n + 1 if n < 16 else n - 1, [0.0] * 16, state=state))  # wrong joint count
    sent["rejected_joint_count"] = 1
    w.send(w.command(n, [float("nan")] + [0.0] * (n - 1), state=state))    # NaN torque
    w.send(w.command(n, [0.0] * (n - 1) + [float("inf")], state=state))    # Inf torque
    sent["rejected_nonfinite"] = 2
    w.send(w.command(n, [0.0] * n, mode=7, state=state))                   # unknown mode
    sent["rejected_invalid"] = 1
    w.send(w.command(n, [9.0] * n, state=state, seq=applied_seq - 3))     # old seq (same session)
    sent["rejected_order"] = 1
    return sent


def wait_driver(w, pred, seconds):
    return w.pump(seconds, lambda: w.driver() is not None and pred(w.driver()))


def stop_driver(w, proc, ck, lockstep):
    before = w.state()
    w.drivers.clear()
    proc.send_signal(signal.SIGTERM)
    w.pump(3.0, lambda: proc.poll() is not None)
    w.pump(0.2)
    try:
        rc = proc.wait(timeout=3)
    except subprocess.TimeoutExpired:
        proc.kill()
        rc = proc.wait()
    last = w.driver()
    ck("sigterm_exits_0", rc == 0, f"rc={rc}")
    ck("sigterm_safe_action", last is not None and last.mode == D.MODE_SAFE
       and last.safe_cause == D.CAUSE_SHUTDOWN,
       last and (last.mode, last.safe_cause))
    fin = w.state()
    if lockstep:
        ck("sigterm_no_step_in_lockstep", fin is not None and before is not None
           and fin.seq == before.seq and fin.utime == before.utime,
           fin and (fin.seq, before and before.seq))
    return rc


def common_start(w, ck, clock, proc):
    if not ck("first_state", w.pump(10.0, lambda: w.states and w.drivers),
              f"states={len(w.states)} drivers={len(w.drivers)} rc={proc.poll()}"):
        return None
    d = w.driver()
    ck("driver_status_valid", driver_status_ok(d), d.__dict__ if hasattr(d, "__dict__") else "")
    ck("driver_clock", d.clock == (D.CLOCK_LOCKSTEP if clock == "lockstep" else D.CLOCK_REALTIME),
       d.clock)
    ck("state_n_matches_driver", w.state().n == d.n, (w.state().n, d.n))
    ck("no_command_safe_action", d.mode == D.MODE_SAFE and d.safe_cause == D.CAUSE_NO_COMMAND,
       (d.mode, d.safe_cause))
    return d


def run_realtime(w, ck, proc, tau_echo):
    d = common_start(w, ck, "realtime", proc)
    if d is None:
        return
    n, period = d.n, d.period_us
    # ---- rate and seq/utime consistency (no command: safe action) -----------
    t0 = len(w.states)
    w.pump(0.5)
    window = w.states[t0:]
    seqs = [s.seq for _, s, _ in window]
    rate = (len(window) - 1) / (window[-1][0] - window[0][0]) if len(window) > 2 else 0
    ck("rate", 0.5 * 1e6 / period <= rate <= 1.5 * 1e6 / period, f"{rate:.1f}/s vs {1e6 / period:.1f}/s")
    ck("seq_increasing", all(b > a for a, b in zip(seqs, seqs[1:])), seqs[:10])
    gaps = sum(b - a - 1 for a, b in zip(seqs, seqs[1:]))
    ck("seq_few_gaps", gaps <= 0.05 * len(seqs), f"{gaps} missing of {len(seqs)}")
    ds = window[-1][1].seq - window[0][1].seq
    du = window[-1][1].utime - window[0][1].utime
    ck("utime_matches_seq", ds > 0 and abs(du / ds - period) <= 0.02 * period, f"{du}/{ds} vs {period}")
    ck("utime_increasing", all(b.utime > a.utime for (_, a, _), (_, b, _) in zip(window, window[1:])))

    # ---- torque applied: the newest valid command ---------------------------
    tau_a = [0.5 * (-1) ** i for i in range(n)]
    tau_b = [0.25 * (i + 1) for i in range(n)]

    def stream(tau, seconds, mode=C.MODE_TORQUE, extra=None):
        end = time.monotonic() + seconds
        last = None
        while time.monotonic() < end:
            last = w.command(n, tau, mode=mode, state=w.state())
            w.send(last)
            if extra:
                extra()
                extra = None
            w.pump(0.005)
        return last

    stream(tau_a, 0.3)
    last = stream(tau_b, 0.3)
    w.pump(1.0, lambda: w.driver().command_seq == last.seq)   # returns at once when it holds; slack for a loaded machine
    d = w.driver()
    ck("torque_mode", d.mode == D.MODE_TORQUE and d.safe_cause == D.CAUSE_NONE, (d.mode, d.safe_cause))
    ck("newest_command_applied", d.command_seq == last.seq, (d.command_seq, last.seq))
    if tau_echo:
        s = w.state()
        ck("newest_tau_applied", all(abs(a - b) <= 1e-9 for a, b in zip(s.tau[:n], tau_b)) and s.has_tau,
           s.tau[:n])

    # ---- malformed commands are rejected and counted, one each --------------
    base = counters(w.driver())
    sent = {}

    def bad():
        sent.update(malformed(w, n, w.driver().command_seq, w.state()))
    stream(tau_b, 0.3, extra=bad)
    stream(tau_b, 0.15)   # (keep commanding while DRIVER catches up: silence would trip)
    now = counters(w.driver())
    for f in REJECT_FIELDS:
        ck(f"counted_{f}", now[f] - base[f] == sent.get(f, 0), (now[f] - base[f], sent.get(f, 0)))
    if tau_echo:
        s = w.state()
        ck("malformed_not_applied", all(abs(a - b) <= 1e-9 for a, b in zip(s.tau[:n], tau_b)), s.tau[:n])

    # ---- HOLD -> the safe action --------------------------------------------
    stream(tau_b, 0.25, mode=C.MODE_HOLD)
    d = w.driver()
    ck("hold_safe_action", d.mode == D.MODE_SAFE and d.safe_cause == D.CAUSE_HOLD, (d.mode, d.safe_cause))
    if tau_echo:
        ck("hold_zero_torque", all(x == 0 for x in w.state().tau[:n]), w.state().tau[:n])

    # ---- watchdog: silence -> safe action, one counted trip, resume ----------
    stream(tau_a, 0.2)
    trips0 = w.driver().watchdog_trips
    # A trip is only allowed where this process really fell silent for the
    # watchdog time (the sender is niced Python on a shared machine).
    silences0 = sum(g >= w.driver().watchdog_us / 1e6 - 0.002 for g in w.gaps)
    last_send = w.last_send
    wd = w.driver().watchdog_us / 1e6
    w.pump(3 * wd + 0.2, lambda: w.driver().safe_cause == D.CAUSE_WATCHDOG)
    w.pump(0.15)
    d = w.driver()
    ck("watchdog_safe_action", d.mode == D.MODE_SAFE and d.safe_cause == D.CAUSE_WATCHDOG,
       (d.mode, d.safe_cause))
    ck("watchdog_one_trip", d.watchdog_trips == trips0 + 1, (trips0, d.watchdog_trips))
    lag = d.last_trip_wall_us / 1e6 - last_send
    ck("watchdog_trip_time", wd - 0.002 <= lag <= wd + 0.05, f"trip {lag * 1e3:.1f} ms after the last "
       f"command, watchdog {wd * 1e3:.0f} ms")
    ck("watchdog_trip_utime", 0 <= d.last_trip_utime <= w.state().utime, d.last_trip_utime)
    if tau_echo:
        ck("watchdog_zero_torque", all(x == 0 for x in w.state().tau[:n]), w.state().tau[:n])
    stream(tau_a, 0.25)
    d = w.driver()
    ck("no_trip_while_commanded", trips0 <= silences0, (trips0, silences0))
    ck("watchdog_resume", d.mode == D.MODE_TORQUE and d.watchdog_trips == trips0 + 1,
       (d.mode, d.watchdog_trips))
    stop_driver(w, proc, ck, lockstep=False)


def run_lockstep(w, ck, proc, tau_echo):
    d = common_start(w, ck, "lockstep", proc)
    if d is None:
        return
    n, period, wd = d.n, d.period_us, d.watchdog_us / 1e6
    # ---- no answer: the same state again, time does not advance --------------
    w.pump(6 * wd)
    first = [raw for _, s, raw in w.states]
    ck("republish_same_state", len(first) >= 3 and len(set(first)) == 1 and w.state().seq == 0,
       f"{len(first)} copies, {len(set(first))} distinct")
    gaps = [b - a for (a, _, _), (b, _, _) in zip(w.states, w.states[1:])]
    ck("republish_after_timeout", gaps and min(gaps) >= 0.8 * wd and max(gaps) <= wd + 0.1,
       [round(g * 1e3, 1) for g in gaps])
    w.pump(0.15)
    ck("republish_counted", w.driver().lockstep_timeouts >= len(first) - 1,
       (w.driver().lockstep_timeouts, len(first)))

    # ---- one step per answer, the answered torque applied ---------------------
    base = counters(w.driver())
    ok = True
    detail = ""
    for k in range(200):
        s = w.state()
        tau = [0.01 * ((k + i) % 7 - 3) for i in range(n)]
        w.send(w.command(n, tau, state=s))
        got = w.pump(2.0, lambda: w.state().seq == s.seq + 1)
        ns = w.state()
        if not got or ns.utime != s.utime + period or \
                (tau_echo and any(abs(a - b) > 1e-9 for a, b in zip(ns.tau[:n], tau))):
            ok = False
            detail = (k, s.seq, ns.seq, s.utime, ns.utime, ns.tau[:n], tau)
            break
    ck("one_step_per_answer", ok, detail)
    w.pump(0.15)
    now = counters(w.driver())
    ck("answers_counted", now["commands_applied"] - base["commands_applied"] == 200,
       now["commands_applied"] - base["commands_applied"])
    ck("torque_mode", w.driver().mode == D.MODE_TORQUE, w.driver().mode)
    ck("newest_command_applied", w.driver().command_state_seq == w.state().seq - 1,
       (w.driver().command_state_seq, w.state().seq))

    # ---- a duplicate answer is ignored ------------------------------------------
    s = w.state()
    c = w.command(n, [0.0] * n, state=s)
    data = w.send(c)
    w.pump(2.0, lambda: w.state().seq == s.seq + 1)
    w.send_raw(data)
    w.pump(3 * wd)
    ck("duplicate_no_step", w.state().seq == s.seq + 1, (s.seq, w.state().seq))
    ck("duplicate_counted", w.driver().commands_duplicate == base["commands_duplicate"] + 1,
       w.driver().commands_duplicate - base["commands_duplicate"])

    # ---- an answer to another state is stale, no step ------------------------
    s = w.state()
    old = msgs.state_t()
    old.seq, old.utime = s.seq - 1, s.utime - period
    st0 = w.driver().rejected_stale
    w.send(w.command(n, [0.0] * n, state=old))
    w.pump(3 * wd)
    ck("stale_no_step", w.state().seq == s.seq, (s.seq, w.state().seq))
    ck("stale_counted", w.driver().rejected_stale == st0 + 1, w.driver().rejected_stale - st0)

    # ---- malformed answers: counted, no step ---------------------------------
    # (right after a valid answer: an old seq is "order" only within the
    # watchdog time of the newest valid COMMAND; later it is a new session)
    base = counters(w.driver())   # a valid answer changes no rejection counter
    s = w.state()
    good = w.command(n, [0.0] * n, state=s)
    w.send(good)
    w.pump(2.0, lambda: w.state().seq == s.seq + 1)
    s = w.state()
    sent = malformed(w, n, good.seq, s)
    w.pump(3 * wd)
    now = counters(w.driver())
    ck("malformed_no_step", w.state().seq == s.seq, (s.seq, w.state().seq))
    for f in REJECT_FIELDS:
        ck(f"counted_{f}", now[f] - base[f] == sent.get(f, 0), (now[f] - base[f], sent.get(f, 0)))

    # ---- HOLD answer: a step with the safe action ----------------------------
    s = w.state()
    w.send(w.command(n, [5.0] * n, mode=C.MODE_HOLD, state=s))
    w.pump(2.0, lambda: w.state().seq == s.seq + 1)
    w.pump(0.15)
    ck("hold_steps", w.state().seq == s.seq + 1 and w.state().utime == s.utime + period,
       (s.seq, w.state().seq))
    d = w.driver()
    ck("hold_safe_action", d.mode == D.MODE_SAFE and d.safe_cause == D.CAUSE_HOLD, (d.mode, d.safe_cause))
    if tau_echo:
        ck("hold_zero_torque", all(x == 0 for x in w.state().tau[:n]), w.state().tau[:n])
    stop_driver(w, proc, ck, lockstep=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--clock", choices=("realtime", "lockstep"), required=True)
    ap.add_argument("--prefix", required=True)
    ap.add_argument("--tau-echo", action="store_true")
    ap.add_argument("cmd", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    cmd = a.cmd[1:] if a.cmd and a.cmd[0] == "--" else a.cmd
    url = os.environ.get("LCM_DEFAULT_URL", "")
    if not url.startswith("udpm://"):
        print("conformance: LCM_DEFAULT_URL is not udpm://; run me inside tests/netns-run", file=sys.stderr)
        return 2
    ck = Checks()
    w = Wire(url, a.prefix)
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        if a.clock == "realtime":
            run_realtime(w, ck, proc, a.tau_echo)
        else:
            run_lockstep(w, ck, proc, a.tau_echo)
    finally:
        if proc.poll() is None:
            proc.kill()
        out = proc.communicate()[0]
    ck("no_undecodable_messages", not w.bad, w.bad[:3])
    result = {"checks": ck.items, "driver_rc": proc.returncode, "driver_out": out[-2000:]}
    print(json.dumps(result))
    return 0 if all(ok for _, ok, _ in ck.items) else 1


if __name__ == "__main__":
    sys.exit(main())
