"""The pygame plant against armsim (MuJoCo 2.2) in lockstep: both answered
with the same seeded smooth torque sequence (a function of time only, past the
torque limits at times, so clamping is exercised) for 2 s; prints one JSON line
with the largest joint-angle difference. Run inside tests/netns-run.

    vs_armsim.py ARM INTEGRATOR SUBSTEPS"""
import json
import os
import pathlib
import select
import signal
import subprocess
import sys

import lcm
import numpy as np

from armctl import arms, msgs

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))
STEPS = 2000


def torque(arm, k, rng_phase, rng_freq):
    t = k * 1e-3
    # a smooth swing about the rest pose, and for one step a push to 1.2 x the
    # limit (MuJoCo clamps ctrl to ctrlrange: the plant must clamp the same)
    lim = np.where(np.isfinite(arm.tau_max), arm.tau_max, 5.0)
    u = arm.g(arm.q_rest) + 0.5 * np.sin(2 * np.pi * rng_freq * t + rng_phase)
    if k == 500:
        u = u + 1.2 * lim * np.sign(np.sin(rng_phase + 1))
    return u


def main():
    name, integ, sub = sys.argv[1], sys.argv[2], int(sys.argv[3])
    arm = arms.load(name)
    rng = np.random.default_rng(17)
    phase, freq = rng.uniform(0, 2 * np.pi, arm.ndof), rng.uniform(0.3, 1.5, arm.ndof)
    lc = lcm.LCM()
    states = {"A": None, "B": None}

    def on(pfx):
        def f(ch, data):
            states[pfx] = msgs.decode(msgs.state_t, data)
        return f
    lc.subscribe("A_STATE", on("A"))
    lc.subscribe("B_STATE", on("B"))
    procs = [subprocess.Popen([str(BUILD / "bin" / "armsim"), "--arm", name, "--prefix", "A",
                               "--clock", "lockstep", "--quiet"]),
             subprocess.Popen([sys.executable, "-m", "armctl_pygame.main", "--plant", name, "--prefix", "B",
                               "--clock", "lockstep", "--integrator", integ, "--substeps", str(sub),
                               "--quiet"])]
    worst, seqs = 0.0, {"A": -1, "B": -1}
    out = {}
    try:
        for k in range(STEPS + 1):
            def ready():
                return all(states[p] is not None and states[p].seq == k for p in "AB")
            for _ in range(2000):
                if ready():
                    break
                if select.select([lc.fileno()], [], [], 0.01)[0]:
                    lc.handle()
            if not ready():
                out["error"] = f"no state {k}: {[(p, states[p] and states[p].seq) for p in 'AB']}"
                break
            qa = np.array(states["A"].q[:arm.ndof])
            qb = np.array(states["B"].q[:arm.ndof])
            worst = max(worst, float(np.max(np.abs(qa - qb))))
            if k == STEPS:
                break
            tau = torque(arm, k, phase, freq)
            for p in "AB":
                c = msgs.command_t()
                c.seq, c.utime, c.state_seq, c.state_utime = k, states[p].utime, k, states[p].utime
                c.mode, c.n = c.MODE_TORQUE, arm.ndof
                c.tau = list(tau) + [0.0] * (16 - arm.ndof)
                lc.publish(f"{p}_COMMAND", c.encode())
        out.update(max_dq_rad=worst, steps=k, q_armsim=qa.tolist(), q_pygame=qb.tolist(),
                   moved_rad=float(np.max(np.abs(qa - arm.q_rest))),
                   max_tau_over_limit=float(np.max(np.abs(torque(arm, 500, phase, freq)) / arm.tau_max)))
    finally:
        for p in procs:
            p.send_signal(signal.SIGTERM)
            p.wait(10)
    print(json.dumps(out))
    return 0 if "error" not in out else 1


if __name__ == "__main__":
    sys.exit(main())
