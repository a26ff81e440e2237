"""Two hosts: armsim in namespace A, armctld and the client in namespace B,
over the veth link of tests/netns-pair (LCM udpm, ttl=1). Run as CMD_B:

    tests/netns-pair build/bin/armsim --arm ur5 --prefix P --clock CLOCK --quiet -- \\
        .venv/bin/python tests/twohost/scenarios.py SCENARIO P

Prints one JSON line {"checks": [[name, ok, detail], ...], "figures": {...}}
and exits 0 iff every check passed (test_twohost.py also asserts the set of
check names). It uses tests/daemon/harness.py (processes, the client's side
of the wire, the same TARGET sending as tests/daemon). Scenarios:

  reach P      lockstep: a 0.3 m / 0.3 rad pose target for ur5 reached within
               1 mm / 0.01 rad, by STATUS and by an independent FK of the
               STATE armsim sent across the link
  realtime P   realtime 1 kHz for 10 s (loop statistics as figures), then the
               link taken down, first at B's end (the daemon's), then at A's:
               HOLD (FAULT_STATE_STALE) on the daemon's side within its stale
               timeout, the watchdog's safe action (zero torque, one trip) on
               the driver's side within its watchdog time; link up: the stale
               HOLD ends by itself after --recovery-ticks, the fault stays
               latched until clear_fault, the driver applies torques again.
               The side whose own end is down cannot publish (the kernel drops
               its multicast route), so each outage is watched live from the
               side that only lost the carrier (an observer in A started with
               --exec a, the client in B) and checked afterwards on the other
               through its counters and transition times. Both namespaces
               share this machine's CLOCK_MONOTONIC, so the test can compare
               the processes' times with its own; the processes themselves
               never compare clocks (README "Across machines").
"""
import json
import os
import pathlib
import signal
import subprocess
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "daemon"))
import harness as H  # noqa: E402
from harness import S, msgs  # noqa: E402

CHECKS = []
FIG = {}
D = msgs.driver_status_t


def check(name, ok, detail=""):
    CHECKS.append([name, bool(ok), str(detail)[:800]])
    return ok


def in_pair_b():
    url = os.environ.get("LCM_DEFAULT_URL", "")
    if os.environ.get("ARMCTL_PAIR_SIDE") != "b" or not url.startswith("udpm://") or "ttl=1" not in url:
        sys.exit("run as CMD_B of tests/netns-pair (ARMCTL_PAIR_SIDE %r, LCM_DEFAULT_URL %r)"
                 % (os.environ.get("ARMCTL_PAIR_SIDE"), url))


def links_here():
    out = subprocess.run(["ip", "-o", "link", "show"], capture_output=True, text=True).stdout
    return sorted(l.split(":")[1].strip().split("@")[0] for l in out.splitlines())


def pair(*args):
    return subprocess.run([os.environ["ARMCTL_PAIR"]] + list(args), capture_output=True, text=True, timeout=10)


def reach(P):
    arm = H.arms.load("ur5")
    procs = H.Procs()
    try:
        check("namespace_b", links_here() == ["lo", "vpb"], links_here())
        H.armctld(procs, "ur5", P, "lockstep")
        bus = H.Bus(P, keep_commands=False)
        ok = bus.wait_status(lambda s: s.state_seq >= 0, 20)
        if not check("state_across_link", ok and bus.state is not None, "no STATUS with a state"):
            return
        # the first DRIVER can predate the first applied COMMAND (it is sent at
        # start and at 10 Hz): wait for one that reports an applied COMMAND
        bus.pump(5.0, lambda: bus.drivers and bus.drivers[-1][1].commands_applied > 0)
        dr = bus.drivers[-1][1] if bus.drivers else None
        check("driver_lockstep_in_a", dr is not None and dr.clock == D.CLOCK_LOCKSTEP and dr.commands_applied > 0,
              dr and (dr.clock, dr.commands_applied))
        q0 = bus.state.q
        x0, quat0 = H.ee_pose(arm, q0)
        xg, qg = np.asarray(x0) + np.array([0.1, -0.2, -0.2]), H.rotz(quat0, 0.3)
        t0, w0, s0 = bus.state.utime, time.monotonic(), bus.states
        tgt = bus.send("TARGET", H.task_target(xg, qg, dof=(1, 1, 1, 1, 1, 1)))
        ok = bus.wait_status(lambda s: s.mode == S.MODE_RUNNING and s.target_seq == tgt.seq and
                             s.error_pos < 1e-3 and s.error_orient < 0.01 and s.state_utime > t0, 60)
        st = bus.status()
        wall = time.monotonic() - w0
        FIG["reach_sim_s"] = round((st.state_utime - t0) * 1e-6, 3)
        FIG["reach_wall_s"] = round(wall, 3)
        FIG["lockstep_steps_per_wall_s"] = round((bus.states - s0) / wall, 1)
        check("reached_status", ok, f"error_pos {st.error_pos} error_orient {st.error_orient} mode {st.mode}")
        bus.pump(0.3)
        x, quat = H.ee_pose(arm, bus.state.q)
        ep, eo = float(np.linalg.norm(x - xg)), H.quat_angle(quat, qg)
        FIG["reach_fk_error_mm"] = round(ep * 1e3, 4)
        FIG["reach_fk_error_rad"] = round(eo, 5)
        check("reached_fk_1mm", ep < 1e-3 and eo < 0.01, f"{ep} m {eo} rad")
        check("no_rejections", sum(getattr(st, "rejected_" + r) for r in H_REASONS) == 0, "")
        check("sigterm_exit_0", procs.stop(procs.procs[0]) == 0, "")
    finally:
        procs.close()


LATE_S = 0.05   # scheduling allowance on this shared 2-CPU machine (wake-ups seen up to 45 ms late)
H_REASONS = ("size", "fingerprint", "joint_count", "nonfinite", "range", "stale", "invalid", "order")


def brief(s):
    return s and {k: getattr(s, k) for k in ("mode", "prev_mode", "fault", "error_pos", "ticks", "overruns",
                                            "transition_tick", "transition_state_age_us", "target_seq")}


def newest_driver(bus, after=None):
    ds = [d for t, d in bus.drivers if after is None or t > after]
    return ds[-1] if ds else None


def realtime(P):
    arm = H.arms.load("ur5")
    procs = H.Procs()
    # stale and watchdog times above the defaults (50 ms): on this shared, loaded
    # machine a process is sometimes not scheduled for tens of ms, and a
    # spurious stale HOLD mid-reach is not what this scenario is about
    stale_ms, rate, recovery = 150, 1000, 100
    period_us = 1e6 / rate
    obs = None
    try:
        check("namespace_b", links_here() == ["lo", "vpb"], links_here())
        obs = subprocess.Popen([os.environ["ARMCTL_PAIR"], "--exec", "a", sys.executable, str(HERE / "observer.py"), P],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        check("observer_in_a", obs.stdout.readline().strip() == "ready", obs.poll())
        H.armctld(procs, "ur5", P, "realtime", ["--stale-ms", str(stale_ms), "--rate", str(rate),
                                                "--recovery-ticks", str(recovery)])
        bus = H.Bus(P)
        if not bus.wait_status(lambda s: s.state_seq >= 0, 20):
            check("running", False, "no STATUS with a state")
            return
        x0, _ = H.ee_pose(arm, bus.state.q)
        goal = np.asarray(x0) + np.array([0.1, -0.2, -0.2])
        t = bus.send("TARGET", H.task_target(goal))
        ok = bus.wait_status(lambda s: s.mode == S.MODE_RUNNING and s.target_seq == t.seq and s.error_pos < 1e-3, 20)
        check("running", ok, brief(bus.status()))
        FIG["modes_before_stats"] = sorted({(s.mode, s.fault) for _, s in bus.statuses})
        # ---- 10 s at 1 kHz across the link: loop statistics (figures; consistency only)
        n0, s0, d0 = len(bus.commands), bus.status(), newest_driver(bus)
        w0 = time.monotonic()
        bus.pump(10.0)
        dt = time.monotonic() - w0
        s1, d1 = bus.status(), newest_driver(bus)
        cmds = [m for _, m in bus.commands[n0:]]
        seqs = [m.state_seq for m in cmds]
        FIG.update({"rt_seconds": round(dt, 2), "rt_ticks": s1.ticks - s0.ticks,
                    "rt_tick_rate_hz": round((s1.ticks - s0.ticks) / dt, 1),
                    "rt_overruns": s1.overruns - s0.overruns,
                    "rt_states_unanswered": sum(max(0, b - a - 1) for a, b in zip(seqs, seqs[1:])),
                    "rt_compute_median_us": round(s1.compute_median_us, 2),
                    "rt_compute_max_us": round(s1.compute_max_us, 2),
                    "rt_jitter_median_us": round(s1.jitter_median_us, 2),
                    "rt_jitter_max_us": round(s1.jitter_max_us, 2),
                    "rt_period_mean_us": round(s1.period_mean_us, 2),
                    "rt_state_age_us": s1.state_age_us,
                    "rt_driver_commands_applied_hz": round((d1.commands_applied - d0.commands_applied) / dt, 1),
                    "rt_driver_steps_hz": round((d1.steps - d0.steps) / dt, 1),
                    "rt_driver_trips": d1.watchdog_trips - d0.watchdog_trips,
                    "rt_error_pos_mm": round(s1.error_pos * 1e3, 4)})
        check("rt_stats_consistent", s1.period_us == period_us and 0 < s1.compute_median_us <= s1.compute_max_us
              and s1.jitter_median_us <= s1.jitter_max_us and 0 <= s1.overruns <= s1.ticks
              and 0.5 * rate < (s1.ticks - s0.ticks) / dt < 1.05 * rate
              and s1.mode == S.MODE_RUNNING and s1.fault == S.FAULT_NONE, brief(s1))
        check("rt_commands_answer_states", len(cmds) > 0.5 * (s1.ticks - s0.ticks) and
              all(b >= a for a, b in zip(seqs, seqs[1:])), (len(cmds), FIG["rt_states_unanswered"]))
        check("rt_driver_applies", d1.mode == D.MODE_TORQUE and
              d1.commands_applied - d0.commands_applied > 0.5 * (s1.ticks - s0.ticks), (d1.mode, d1.commands_applied))
        wd_us = d1.watchdog_us

        def outage(end, hold_s=0.35):
            """Link down at `end` for hold_s, then up; returns times and what B saw."""
            trips0 = newest_driver(bus).watchdog_trips
            st0 = len(bus.statuses)
            t_a = time.monotonic()
            r = pair("--link", end, "down")
            t_down = time.monotonic()
            check(f"{end}_link_down", r.returncode == 0, r.stderr)
            bus.pump(hold_s)
            t_b = time.monotonic()
            r = pair("--link", end, "up")
            t_up = time.monotonic()
            check(f"{end}_link_up", r.returncode == 0, r.stderr)
            ok = bus.wait_status(lambda s: s.mode == S.MODE_RUNNING and s.prev_mode == S.MODE_HOLD and
                                 s.transition_utime * 1e-6 > t_b, 10)
            st = bus.status()
            FIG[f"{end}_recovery_after_up_ms"] = round((st.transition_utime * 1e-6 - t_b) * 1e3, 1)
            check(f"{end}_stale_hold_ends_by_itself", ok and st.fault == S.FAULT_STATE_STALE and
                  st.transition_utime * 1e-6 - t_b >= (recovery - 1) * period_us * 1e-6,
                  (st.mode, st.fault, FIG[f"{end}_recovery_after_up_ms"]))
            # the driver: one watchdog trip, at the watchdog time after the link went down
            ok = bus.pump(3, lambda: bus.drivers and bus.drivers[-1][0] > t_up and
                          bus.drivers[-1][1].mode == D.MODE_TORQUE)
            dr = newest_driver(bus)
            trip = dr.last_trip_wall_us * 1e-6
            FIG[f"{end}_driver_trip_after_down_ms"] = [round((trip - t_a) * 1e3, 1), round((trip - t_down) * 1e3, 1)]
            check(f"{end}_driver_one_trip_in_time", dr.watchdog_trips == trips0 + 1 and
                  t_a + wd_us * 1e-6 - 0.002 <= trip <= t_down + wd_us * 1e-6 + LATE_S,
                  (dr.watchdog_trips - trips0, FIG[f"{end}_driver_trip_after_down_ms"]))
            check(f"{end}_driver_torque_again", ok and dr.safe_cause == D.CAUSE_NONE, (dr.mode, dr.safe_cause))
            return t_a, t_down, t_b, t_up, bus.statuses[st0:]

        # ---- outage 1: the daemon's end (B) down; A only loses the carrier: the observer sees it live
        t_a1, t_down1, t_b1, t_up1, seen1 = outage("b")
        # ---- outage 2: the driver's end (A) down; B sees the daemon's HOLD live
        bus.wait_status(lambda s: s.error_pos < 1e-3, 10)
        t_a2, t_down2, t_b2, t_up2, seen2 = outage("a")
        holds = [(t, s) for t, s in seen2 if s.mode == S.MODE_HOLD and t_a2 < t < t_b2]
        h = holds[0][1] if holds else None
        if h is not None:
            FIG["a_hold_state_age_us"] = h.transition_state_age_us
            FIG["a_hold_after_down_ms"] = [round((h.transition_utime * 1e-6 - t_a2) * 1e3, 1),
                                           round((h.transition_utime * 1e-6 - t_down2) * 1e3, 1)]
        # never before the stale time; after it by a few periods, plus what this
        # loaded machine may add to one wake-up (LATE_S: the jitter figures above)
        check("a_daemon_hold_stale_in_time", h is not None and h.fault == S.FAULT_STATE_STALE and
              stale_ms * 1000 <= h.transition_state_age_us <= stale_ms * 1000 + 3 * period_us + LATE_S * 1e6 and
              h.transition_utime * 1e-6 <= t_down2 + stale_ms * 1e-3 + 3 * period_us * 1e-6 + LATE_S,
              (h and (h.mode, h.fault, h.transition_state_age_us), FIG.get("a_hold_after_down_ms")))
        # ---- recovery: back on target, then clear_fault
        ok = bus.wait_status(lambda s: s.error_pos < 1e-3, 20)
        check("reaches_after_recovery", ok, brief(bus.status()))
        check("fault_latched", bus.status().fault == S.FAULT_STATE_STALE and bus.status().mode == S.MODE_RUNNING,
              (bus.status().fault, bus.status().mode))
        c = bus.send("CONTROL", H.control(msgs.control_t.OP_CLEAR_FAULT))
        ok = bus.wait_status(lambda s: s.control_seq == c.seq, 5)
        check("clear_fault", ok and bus.status().fault == S.FAULT_NONE and bus.status().mode == S.MODE_RUNNING,
              bus.status().fault)
        # ---- what the observer in A saw
        obs.send_signal(signal.SIGTERM)
        out, err = obs.communicate(timeout=10)
        rec = json.loads(out.strip().splitlines()[-1])
        dr = rec["drivers"]
        safe1 = [r for r in dr if t_a1 < r[0] < t_b1 and r[1] == D.MODE_SAFE and r[2] == D.CAUSE_WATCHDOG]
        FIG["b_observer_safe_after_down_ms"] = round((safe1[0][0] - t_a1) * 1e3, 1) if safe1 else None
        check("b_observer_saw_watchdog_safe", bool(safe1) and safe1[0][0] - t_down1 <= safe1[0][6] * 1e-6 + LATE_S,
              FIG["b_observer_safe_after_down_ms"])
        zero1 = [r for r in rec["tau_zero"] if t_a1 < r[0] < t_b1 and r[1]]
        check("b_observer_saw_zero_torque", bool(zero1), rec["tau_zero"][-6:])
        back = [r for r in dr if r[0] > t_up1 and r[1] == D.MODE_TORQUE]
        check("b_observer_saw_torque_again", bool(back), "")
        # outage 2 from A: armsim could not publish (its route was gone): nothing in the window
        during2 = [r for r in dr if t_down2 + 0.01 < r[0] < t_b2]
        check("a_observer_silent_while_own_end_down", not during2, len(during2))
        FIG["observer_states"] = rec["states"]
    finally:
        procs.close()
        if obs is not None and obs.poll() is None:
            obs.kill()
            obs.wait()


def main():
    in_pair_b()
    name, P = sys.argv[1], sys.argv[2]
    try:
        globals()[name](P)
    except Exception:  # a crash is a failed check, with its message
        import traceback
        check("scenario_ran", False, traceback.format_exc()[-700:])
    print(json.dumps({"checks": CHECKS, "figures": FIG}), flush=True)
    sys.exit(0 if CHECKS and all(c[1] for c in CHECKS) else 1)


if __name__ == "__main__":
    main()
