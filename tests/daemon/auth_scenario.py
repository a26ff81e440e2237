"""Authenticated messages (issue #21) end to end, inside tests/netns-run:

    tests/netns-run .venv/bin/python tests/daemon/auth_scenario.py attack

Two armsim + armctld pairs (prefixes UA and UB, realtime clock) share one
key file. A legitimate client (signing with the key) moves UA to a goal and
sends a PATH, GAINS and CONTROL, which are recorded. Then an attacker
without the key, in the same namespace:
  - forges STATE, COMMAND, TARGET, PATH, GAINS, CONTROL and OBSTACLES on UA
    (unsigned, and TARGET also signed with another key), each built to do
    harm if accepted (an out-of-limits state with a newer seq, full torque,
    a far target, zero gains, STOP);
  - replays the recorded authenticated messages on UA (same prefix) and on
    UB (another prefix, whose daemon never saw them: without the channel in
    the MAC they would be accepted as new);
  - kills UA's daemon and floods UA's driver with unauthenticated TORQUE
    COMMANDs, which must leave it in its safe action (watchdog).
Checked: nothing moved or changed (targets, seqs, gains, mode, EE pose) and
every attempt is counted exactly (STATUS / DRIVER rejected_auth, no other
reason). The control experiment: a third pair (UC) without a key takes the
same forged TARGET and CONTROL (STOP) as they are. Then armctl.client.Client with the key, without it and with
another key, and the `armctl` CLI with --key and without.

Prints one JSON line {"checks": [...], "figures": {...}} as scenarios.py
does; tests/daemon/test_auth_attack.py runs it and asserts the check names."""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import lcm
import numpy as np

import harness as H
from harness import A, S, msgs
from scenarios import path_request

CHECKS = []
FIG = {}
REASONS = ("size", "fingerprint", "joint_count", "nonfinite", "range", "stale", "invalid", "order", "auth")
N = 5       # forgeries per kind
R = 3       # replays per recorded message


def check(name, ok, detail=""):
    CHECKS.append([name, bool(ok), str(detail)[:800]])
    return ok


def rej(m):
    return {r: getattr(m, "rejected_" + r) for r in REASONS}


def delta(a, b):
    return {k: b[k] - a[k] for k in a if b[k] != a[k]}


def fresh_driver(bus, seconds=1.0):
    """The first DRIVER (10 Hz) published after now (what queued while nobody
    pumped is drained first)."""
    bus.pump(0.3)
    n = len(bus.drivers)
    bus.pump(seconds, lambda: len(bus.drivers) > n)
    return bus.drivers[-1][1]


def fresh_status(bus, seconds=1.0):
    bus.pump(0.3)
    n = len(bus.statuses)
    bus.pump(seconds, lambda: len(bus.statuses) > n)
    return bus.status()


def attack():
    arm = H.arms.load("ur5")
    procs = H.Procs()
    kdir = tempfile.mkdtemp(prefix="auth-scenario-")
    key, other_key = os.path.join(kdir, "key"), os.path.join(kdir, "other")
    A.keygen(key)
    A.keygen(other_key)
    K = ["--key", key]
    D = K + ["--stale-ms", "500"]   # a loaded 2-CPU machine must not add stale HOLDs of its own
    P, Q, U = "UA", "UB", "UC"
    try:
        H.armsim(procs, "ur5", P, "realtime", K)
        dP = H.armctld(procs, "ur5", P, "realtime", D)
        H.armsim(procs, "ur5", Q, "realtime", K)
        H.armctld(procs, "ur5", Q, "realtime", D)
        H.armsim(procs, "ur5", U, "realtime")
        H.armctld(procs, "ur5", U, "realtime", ["--stale-ms", "500"])   # no key: the control
        good = A.Auth.from_file(key)
        bus = H.Bus(P, auth=good, keep_commands=False)
        busq = H.Bus(Q, lc=bus.lc, auth=good, keep_commands=False)
        busu = H.Bus(U, lc=bus.lc, keep_commands=False)
        evil = lcm.LCM()            # the attacker: its own LCM, no key
        wrong = A.Auth.from_file(other_key)
        if not bus.wait_status(lambda s: s.state_seq >= 0, 20) or \
                not busq.wait_status(lambda s: s.state_seq >= 0, 20):
            check("pairs_running", False, (bus.status(), busq.status()))
            return
        # STATUS and STATE are signed by the C processes and verify in Python
        probe = A.Auth.from_file(key)
        check("status_and_state_signed",
              probe.accept(f"{P}_STATUS", bus.last_raw["STATUS"]) and
              probe.accept(f"{P}_STATE", bus.last_raw["STATE"]) and
              not A.Auth(bytes(32)).accept(f"{P}_STATUS", bus.last_raw["STATUS"]),
              probe.counts)

        # ---- the legitimate client: a target, a path to the same goal, gains, a control
        x0, _ = H.ee_pose(arm, bus.state.q)
        goal = np.asarray(x0) + np.array([0.1, -0.2, -0.2])
        t1 = bus.send("TARGET", H.task_target(goal))
        ok = bus.wait_status(lambda s: s.mode == S.MODE_RUNNING and s.target_seq == t1.seq and
                             s.error_pos < 1e-3, 15)
        check("signed_target_reached", ok, bus.status())
        rec = {"TARGET": bus.sent[-1][1]}
        goal = goal + np.array([0.0, 0.0, 0.03])   # the path's end is the goal from here on
        pr = bus.send("PATH", path_request(goal - np.array([0.0, 0.0, 0.03]), goal, 0.2))
        bus.wait_status(lambda s: s.path_seq == pr.seq, 5)
        rec["PATH"] = bus.sent[-1][1]
        bus.pump(2.5, lambda: bus.infos)
        g = bus.infos[-1].gains
        kp0 = g.kp
        g.seq = 0
        g = bus.send("GAINS", g)
        bus.wait_status(lambda s: s.gains_seq == g.seq, 5)
        rec["GAINS"] = bus.sent[-1][1]
        c = bus.send("CONTROL", H.control(msgs.control_t.OP_RESET_INTEGRATOR))
        bus.wait_status(lambda s: s.control_seq == c.seq, 5)
        rec["CONTROL"] = bus.sent[-1][1]
        ok = bus.wait_status(lambda s: s.error_pos < 1e-3 and s.path_step >= s.path_steps - 1, 15)
        rec["STATE"] = bus.last_raw["STATE"]
        rec["COMMAND"] = bus.last_raw["COMMAND"]
        s0 = fresh_status(bus)
        d0 = fresh_driver(bus)
        sq0, dq0 = fresh_status(busq), fresh_driver(busq)
        check("legit_messages_accepted", ok and s0.gains_seq == g.seq and s0.control_seq == c.seq and
              s0.path_seq == pr.seq and rej(s0) == dict.fromkeys(REASONS, 0), (s0, rej(s0)))

        # ---- forgeries on UA, each harmful if it were accepted
        seq = msgs.client_seq0() + 10 ** 9
        far = H.task_target(goal + np.array([0.0, 0.3, 0.2]))
        bad_path = path_request(goal, goal + np.array([0.0, 0.3, 0.2]), 0.5)
        bad_gains = msgs.decode(msgs.gains_t, rec["GAINS"])
        bad_gains.kp = bad_gains.kv = bad_gains.ko = 0.0
        stop = H.control(msgs.control_t.OP_STOP)
        obst = msgs.obstacles_t()
        obst.n, obst.center, obst.radius = 1, [list(goal)] + [[0.0] * 3] * 15, [0.3] + [0.0] * 15
        st = msgs.decode(msgs.state_t, rec["STATE"])
        st.q = [float(v) + 1.0 for v in arm.q_max] + [0.0] * (16 - arm.ndof)   # past every limit
        st.auth_sender, st.auth_counter, st.mac = 0, 0, [0] * 32
        cmd = msgs.command_t()
        cmd.mode, cmd.n = cmd.MODE_TORQUE, arm.ndof
        cmd.tau = [50.0] * arm.ndof + [0.0] * (16 - arm.ndof)
        forged_to_daemon = 0
        statuses_before = len(bus.statuses)
        for i in range(N):
            for kind, m in (("TARGET", far), ("PATH", bad_path), ("GAINS", bad_gains), ("CONTROL", stop),
                            ("OBSTACLES", obst), ("STATE", st)):
                m.seq = seq + i
                m.utime = st.utime + 10 ** 6 if kind == "STATE" else 0
                evil.publish(f"{P}_{kind}", m.encode())
                forged_to_daemon += 1
            far.seq = seq + 100 + i   # TARGET signed with another key
            evil.publish(f"{P}_TARGET", wrong.sign(f"{P}_TARGET", far.encode()))
            forged_to_daemon += 1
            cmd.seq, cmd.state_seq = seq + i, bus.state.seq
            evil.publish(f"{P}_COMMAND", cmd.encode())
            bus.pump(0.02)
        # ---- replays of the recorded authenticated messages: same prefix, then the other
        for _ in range(R):
            for kind in ("TARGET", "PATH", "GAINS", "CONTROL", "STATE", "COMMAND"):
                evil.publish(f"{P}_{kind}", rec[kind])
                evil.publish(f"{Q}_{kind}", rec[kind])
            bus.pump(0.02)
        bus.pump(0.4)
        s1, d1 = fresh_status(bus), fresh_driver(bus)
        sq1, dq1 = fresh_status(busq), fresh_driver(busq)
        during = [m for _, m in bus.statuses[statuses_before:]]
        x1, _ = H.ee_pose(arm, bus.state.q)
        FIG.update(error_pos_before=s0.error_pos, error_pos_during_max=max(m.error_pos for m in during),
                   error_pos_after=s1.error_pos)
        FIG.update(forged_to_daemon=forged_to_daemon, daemon_rejected=delta(rej(s0), rej(s1)),
                   driver_rejected=delta(rej(d0), rej(d1)), other_daemon_rejected=delta(rej(sq0), rej(sq1)),
                   other_driver_rejected=delta(rej(dq0), rej(dq1)), ee_moved_m=float(np.linalg.norm(x1 - goal)))
        check("daemon_counted_every_attempt",
              delta(rej(s0), rej(s1)) == {"auth": forged_to_daemon + 5 * R}, FIG["daemon_rejected"])
        check("driver_counted_every_attempt", delta(rej(d0), rej(d1)) == {"auth": N + R}, FIG["driver_rejected"])
        check("other_prefix_daemon_counted", delta(rej(sq0), rej(sq1)) == {"auth": 5 * R},
              FIG["other_daemon_rejected"])
        check("other_prefix_driver_counted", delta(rej(dq0), rej(dq1)) == {"auth": R},
              FIG["other_driver_rejected"])
        check("targets_unchanged", all((m.target_seq, m.path_seq, m.gains_seq, m.control_seq) ==
                                       (s0.target_seq, s0.path_seq, s0.gains_seq, s0.control_seq)
                                       for m in during + [s1]), s1)
        # (a forged STOP would stop it, a forged out-of-limits STATE fault it; a stale HOLD of
        # the loaded machine's own is not the attacker's doing and is allowed)
        check("never_stopped_or_faulted", all(m.mode in (S.MODE_RUNNING, S.MODE_HOLD) and
                                              m.fault in (S.FAULT_NONE, S.FAULT_STATE_STALE)
                                              for m in during + [s1]) and s1.mode == S.MODE_RUNNING,
              sorted({(m.mode, m.fault) for m in during + [s1]}))
        check("forged_state_never_used", all(m.state_seq < seq for m in during + [s1]) and
              s1.state_seq > s0.state_seq, (s0.state_seq, s1.state_seq))
        check("arm_not_moved", np.linalg.norm(x1 - goal) < 3e-3 and s1.error_pos < 3e-3 and
              FIG["error_pos_during_max"] < 3e-3,
              (FIG["ee_moved_m"], s1.error_pos))
        info = bus.infos[-1]
        check("gains_and_obstacles_unchanged", info.gains.kp == kp0 and info.obstacles.n == 0,
              (info.gains.kp, info.obstacles.n))
        check("driver_kept_applying_daemon", d1.commands_applied > d0.commands_applied and
              d1.mode == d1.MODE_TORQUE and d1.command_seq < seq, d1)
        check("other_prefix_untouched",
              (sq1.mode, sq1.target_seq, sq1.path_seq, sq1.gains_seq, sq1.control_seq) ==
              (S.MODE_IDLE, -1, -1, -1, -1) and sq1.state_seq > sq0.state_seq, sq1)

        # ---- the control: the same forgeries work on the pair without a key
        busu.wait_status(lambda s: s.state_seq >= 0, 5)
        far.seq, stop.seq = seq + 200, seq + 201
        evil.publish(f"{U}_TARGET", far.encode())
        ok_t = busu.wait_status(lambda s: s.target_seq == far.seq and s.mode == S.MODE_RUNNING, 3)
        evil.publish(f"{U}_CONTROL", stop.encode())
        ok_c = busu.wait_status(lambda s: s.control_seq == stop.seq and s.mode == S.MODE_STOPPED, 3)
        check("control_without_key_forgeries_work", ok_t and ok_c and busu.status().rejected_auth == 0,
              (ok_t, ok_c, busu.status().mode, busu.status().target_seq))

        # ---- only unauthenticated COMMANDs reach the driver: its safe action
        procs.stop(dP, sig=signal.SIGKILL)   # no final HOLD from the daemon
        d2 = fresh_driver(bus)
        flood, t_end = 0, time.monotonic() + 0.6
        while time.monotonic() < t_end:
            cmd.seq += 1
            cmd.state_seq = bus.state.seq
            evil.publish(f"{P}_COMMAND", cmd.encode())
            flood += 1
            bus.pump(0.002)
        bus.pump(0.2)
        d3 = fresh_driver(bus)
        FIG.update(flood=flood, flood_rejected=delta(rej(d2), rej(d3)))
        check("flood_counted", delta(rej(d2), rej(d3)) == {"auth": flood}, FIG["flood_rejected"])
        check("flood_safe_action", d3.mode == d3.MODE_SAFE and d3.safe_cause == d3.CAUSE_WATCHDOG and
              d3.watchdog_trips == d1.watchdog_trips + 1 and d3.commands_applied == d2.commands_applied,
              (d3.mode, d3.safe_cause, d3.watchdog_trips, d2.commands_applied, d3.commands_applied))

        # ---- the Python client and the CLI on UB
        from armctl.client import Client, RejectedError
        xq, _ = H.ee_pose(arm, busq.state.q)
        gq = np.asarray(xq) + np.array([0.05, -0.1, -0.1])
        with Client(Q, key=key) as cl:
            sq = cl.send_target(gq.tolist())
            err = cl.wait_until_reached(tol=1e-3, timeout=15)
            check("client_with_key", err <= 1e-3 and cl.auth.counts["accepted"] > 0 and
                  cl.auth.counts["rejected"] == 0, (sq, err, cl.auth.counts))
        with Client(Q) as cl:
            try:
                cl.stop(timeout=3)
                check("client_without_key_rejected", False, "stop was acknowledged")
            except RejectedError as e:
                check("client_without_key_rejected", e.reason.name == "AUTH", e)
        with Client(Q, key=other_key) as cl:
            try:
                cl.status(timeout=1.0)
                check("client_other_key_sees_no_status", False, "a STATUS verified")
            except TimeoutError:
                check("client_other_key_sees_no_status", cl.auth.counts["accepted"] == 0 and
                      cl.auth.counts["rejected"] >= 5, cl.auth.counts)
        cli = [os.path.join(os.path.dirname(sys.executable), "armctl"), "reach", "ur5", "--prefix", Q] + \
            [f"{v:.4f}" for v in gq + np.array([0.0, 0.05, 0.0])] + ["--timeout", "15"]
        r_ok = subprocess.run(cli + ["--key", key], capture_output=True, text=True, timeout=60)
        r_no = subprocess.run(cli, capture_output=True, text=True, timeout=60)
        check("cli_key", r_ok.returncode == 0 and r_no.returncode == 1 and "AUTH" in r_no.stderr,
              (r_ok.returncode, r_ok.stderr[-300:], r_no.returncode, r_no.stderr[-300:]))
        sq2 = fresh_status(busq)
        check("cli_counted", sq2.rejected_auth == sq1.rejected_auth + 2 and sq2.mode == S.MODE_RUNNING,
              (sq1.rejected_auth, sq2.rejected_auth))
    finally:
        procs.close()
        shutil.rmtree(kdir, ignore_errors=True)


def main():
    H.require_netns()
    try:
        globals()[sys.argv[1]](*sys.argv[2:])
    except Exception:  # a crash is a failed check, with its message
        import traceback
        check("scenario_ran", False, traceback.format_exc()[-700:])
    print(json.dumps({"checks": CHECKS, "figures": FIG}))
    sys.exit(0 if CHECKS and all(c[1] for c in CHECKS) else 1)


if __name__ == "__main__":
    main()
