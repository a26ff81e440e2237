"""Lockstep with a killed and restarted controller (run inside tests/netns-run).

    lockstep_kill.py ARMSIM FAKE_CTRL ARM NSTEPS LOGFILE

Starts `ARMSIM --arm ARM --clock lockstep`, then the fake controller
(fake_ctrl.c) throttled to ~1 ms per answer, SIGKILLs it mid-run, watches
for 0.4 s that simulated time does not advance (only the same state,
re-published), restarts it unthrottled up to NSTEPS, and stops armsim.
Both controller runs append their logs to LOGFILE. Prints one JSON line:
{"killed_at": seq, "frozen_seqs": [...], "frozen_copies": N,
 "timeouts_during_freeze": N, "final_seq": seq, "ctrl2_rc": rc, "armsim_rc": rc}.
"""
import json
import os
import select
import signal
import subprocess
import sys
import time

import lcm

from armctl import msgs

PREFIX = "LKILL"


def main():
    armsim, fake, arm, nsteps, log = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5]
    lc = lcm.LCM(os.environ["LCM_DEFAULT_URL"])
    states, drivers = [], []
    lc.subscribe(f"{PREFIX}_STATE", lambda ch, d: states.append((time.monotonic(), msgs.decode(msgs.state_t, d))))
    lc.subscribe(f"{PREFIX}_DRIVER", lambda ch, d: drivers.append(msgs.decode(msgs.driver_status_t, d)))

    def pump(seconds, until=lambda: False):
        end = time.monotonic() + seconds
        while time.monotonic() < end and not until():
            r, _, _ = select.select([lc.fileno()], [], [], 0.01)
            if r:
                lc.handle()

    out = {}
    sim = subprocess.Popen([armsim, "--arm", arm, "--prefix", PREFIX, "--clock", "lockstep", "--quiet"])
    try:
        pump(10, lambda: states)
        c1 = subprocess.Popen([fake, PREFIX, str(nsteps), log, "1000"])
        pump(10, lambda: states and states[-1][1].seq >= 50)
        pump(0.1)
        c1.send_signal(signal.SIGKILL)
        c1.wait()
        # an answer already in flight may still land (at most one: the
        # controller answers one state at a time); wait until nothing moves
        last = states[-1][1].seq
        for _ in range(20):
            pump(0.1)
            if states[-1][1].seq == last:
                break
            last = states[-1][1].seq
        out["killed_at"] = states[-1][1].seq
        t0 = time.monotonic()
        timeouts0 = drivers[-1].lockstep_timeouts if drivers else 0
        pump(0.4)
        frozen = [s for t, s in states if t > t0]
        out["frozen_seqs"] = sorted({s.seq for s in frozen})
        out["frozen_utimes"] = sorted({s.utime for s in frozen})
        out["frozen_copies"] = len(frozen)
        pump(0.15)
        out["timeouts_during_freeze"] = drivers[-1].lockstep_timeouts - timeouts0
        c2 = subprocess.Popen([fake, PREFIX, str(nsteps), log])
        out["ctrl2_rc"] = c2.wait(timeout=60)
        pump(0.1)
        out["final_seq"] = states[-1][1].seq
        out["driver_applied"] = drivers[-1].commands_applied if drivers else -1
        out["driver_rejected_order"] = drivers[-1].rejected_order if drivers else -1
    finally:
        sim.send_signal(signal.SIGTERM)
        try:
            out["armsim_rc"] = sim.wait(timeout=5)
        except subprocess.TimeoutExpired:
            sim.kill()
            out["armsim_rc"] = sim.wait()
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
