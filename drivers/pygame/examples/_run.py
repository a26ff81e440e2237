"""What the pygame examples share: start the pygame plant (with its viewer,
headless without $DISPLAY) and armctld with the example's configuration, in
lockstep (deterministic, faster than real time), give the client to the
example, then stop both; the viewer's last frame goes to OUT/NAME.png and the
final error is printed as one JSON line.

    python drivers/pygame/examples/force_osc_xy.py [--out DIR] [--realtime]

Needs an LCM network (tests run them inside tests/netns-run)."""
import argparse
import json
import os
import pathlib
import signal
import subprocess
import sys
import time

import numpy as np

from armctl import arms, client

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))


def run(name, arm_name, body, extra_daemon=()):
    ap = argparse.ArgumentParser(prog=name)
    ap.add_argument("--out", default=".", help="folder for NAME.png")
    ap.add_argument("--realtime", action="store_true", help="both processes in the realtime clock")
    a = ap.parse_args()
    clock = "realtime" if a.realtime else "lockstep"
    prefix = name.upper()
    png = pathlib.Path(a.out) / f"{name}.png"
    png.parent.mkdir(parents=True, exist_ok=True)
    plant = subprocess.Popen([sys.executable, "-m", "armctl_pygame.main", "--plant", arm_name, "--prefix", prefix,
                              "--clock", clock, "--quiet", "--snapshot", str(png)])
    daemon = subprocess.Popen([str(BUILD / "bin" / "armctld"), "--config", str(HERE / f"{name}.conf"),
                               "--prefix", prefix, "--clock", clock, "--quiet"] + list(extra_daemon))
    arm = arms.load(arm_name)
    out = {"example": name}
    try:
        with client.Client(prefix) as c:
            c.state(timeout=15.0)
            out.update(body(c, arm))
            s = c.state()
            out["ee"] = arm.Tx("EE", s.q).tolist()
            out["sim_s"] = s.utime / 1e6
        time.sleep(0.3)   # a few more frames of the final pose
    finally:
        for p in (daemon, plant):
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
    out["png"] = str(png)
    out["rc"] = [plant.returncode, daemon.returncode]
    print(json.dumps(out))
    return 0 if out["rc"] == [0, 0] and out.get("ok") else 1


def settle(c, arm, goal, dims, seconds=10.0, tol=1e-3):
    """Wait until the EE is within tol of goal on dims (indices) and still, or seconds of wall time."""
    t0 = time.monotonic()
    err = None
    while time.monotonic() - t0 < seconds:
        s = c.state(timeout=2.0)
        err = float(np.linalg.norm(arm.Tx("EE", s.q)[dims] - np.asarray(goal)[dims]))
        if err < tol and np.linalg.norm(s.dq) < 1e-2:
            break
        time.sleep(0.05)
    return err
