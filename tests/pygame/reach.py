"""Closed loop through the real daemon: the pygame plant (lockstep) + armctld
(lockstep) + armctl.client; a task-space TARGET [x y] must be reached within
1 mm. Run inside tests/netns-run; prints one JSON line and exits 0 iff reached.

    reach.py ARM X Y [--viewer-click] [--snapshot PNG] [--timeout S] [--key FILE]

--viewer-click: the target is not sent by this script but by the viewer, from a
mouse click injected into pygame's event queue at the pixel of (X, Y).
--key: every process authenticates (plant, viewer, armctld, this client)."""
import argparse
import json
import os
import pathlib
import subprocess
import sys
import time

import numpy as np

from armctl import arms, client

import stop_procs

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("arm")
    ap.add_argument("x", type=float)
    ap.add_argument("y", type=float)
    ap.add_argument("--viewer-click", action="store_true")
    ap.add_argument("--snapshot")
    ap.add_argument("--timeout", type=float, default=20.0)
    ap.add_argument("--key")
    a = ap.parse_args()
    if not os.environ.get("LCM_DEFAULT_URL", "").startswith("udpm://"):
        sys.exit("reach.py: run inside tests/netns-run")
    prefix = "REACH"
    arm = arms.load(a.arm)
    plant = [sys.executable, "-m", "armctl_pygame.main", "--plant", a.arm, "--prefix", prefix,
             "--clock", "lockstep", "--quiet"]
    keyed = ["--key", a.key] if a.key else []
    plant += keyed
    if a.viewer_click:
        plant += ["--view", "--click", f"{a.x},{a.y}"]
        if a.snapshot:
            plant += ["--snapshot", a.snapshot]
    procs = [subprocess.Popen(plant, stderr=subprocess.PIPE, text=True),
             subprocess.Popen([str(BUILD / "bin" / "armctld"), "--arm", a.arm, "--prefix", prefix,
                               "--clock", "lockstep", "--quiet"] + keyed, stderr=subprocess.PIPE, text=True)]
    out = {"reached": False}
    goal = np.array([a.x, a.y])
    # the TARGET on the wire (a click lands on a pixel: that point is the goal)
    import lcm
    from armctl import msgs
    wire = lcm.LCM()
    sent = []
    wire.subscribe(f"{prefix}_TARGET", lambda ch, d: sent.append(msgs.decode(msgs.target_t, d)))
    try:
        with client.Client(prefix, key=a.key) as c:
            c.state(timeout=10.0)
            if not a.viewer_click:
                c.send_target([a.x, a.y, 0.0], ctrlr_dof="xy")
            t0 = time.monotonic()
            best = None
            while time.monotonic() - t0 < a.timeout:
                wire.handle_timeout(0)
                if a.viewer_click:
                    if not sent:
                        time.sleep(0.02)
                        continue
                    goal = np.array(sent[-1].position[:2])
                    out["target"] = goal.tolist()
                    out["target_dof"] = list(sent[-1].ctrlr_dof)
                s = c.state(timeout=2.0)
                q = np.array(s.q[:arm.ndof])
                err = float(np.linalg.norm(arm.Tx("EE", q)[:2] - goal))
                best = err if best is None else min(best, err)
                if err < 1e-3 and np.linalg.norm(s.dq[:arm.ndof]) < 1e-2:
                    out.update(reached=True, error_m=err, sim_s=s.utime / 1e6,
                               wall_s=time.monotonic() - t0, q=q.tolist())
                    break
                time.sleep(0.05)
            out.setdefault("best_error_m", best)
            if out["reached"] and a.snapshot:
                # the viewer writes its snapshot on exit, after the arm got there
                time.sleep(0.5)
    finally:
        # the daemon first: a lockstep plant then freezes where it is, and the
        # viewer's last frame still shows the daemon's last STATUS (not a HOLD
        # for a plant that went away)
        out["rc"] = stop_procs.stop(procs[::-1])[::-1]
        out["stderr"] = [p.stderr.read()[-600:] for p in procs]
    print(json.dumps(out))
    return 0 if out["reached"] and out["rc"] == [0, 0] else 1


if __name__ == "__main__":
    sys.exit(main())
