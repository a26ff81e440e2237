"""What the pygame examples share: start the pygame plant (with its viewer,
headless without $DISPLAY) and armctld with the example's configuration
NAME.conf, in lockstep (deterministic, faster than real time), wait until
the viewer listens (so it sees every TARGET and PATH), give the client to the
example, then stop both. The viewer's last frame goes to OUT/NAME.png; one
JSON line reports the final error and the example's bound.

    python tools/examples/pygame/force_osc_xy.py [--out DIR] [--realtime]

Needs an LCM network (tests run them inside tests/netns-run)."""
import argparse
import configparser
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


def conf_arm(name):
    """The arm= of NAME.conf (a shipped name, or a model file relative to this folder)."""
    c = configparser.ConfigParser(inline_comment_prefixes=None)
    c.read(HERE / f"{name}.conf")
    arm = c["armctld"]["arm"]
    return str(HERE / arm) if arm.endswith(".xml") else arm


def run(name, body, plant_args=()):
    """Run example `name`: body(client, arm) returns a dict with final_error
    (m or rad, as the example says), bound and anything else to report."""
    ap = argparse.ArgumentParser(prog=name)
    ap.add_argument("--out", default=".", help="folder for NAME.png")
    ap.add_argument("--realtime", action="store_true", help="both processes in the realtime clock")
    a = ap.parse_args()
    clock = "realtime" if a.realtime else "lockstep"
    prefix = name.upper()
    out_dir = pathlib.Path(a.out)
    out_dir.mkdir(parents=True, exist_ok=True)
    png, ready = out_dir / f"{name}.png", out_dir / f".{name}.ready"
    ready.unlink(missing_ok=True)
    arm_spec = conf_arm(name)
    arm = arms.load(arm_spec)   # generates a model file's C once (cached) before the processes do
    plant = subprocess.Popen([sys.executable, "-m", "armctl_pygame.main", "--plant", arm_spec, "--prefix", prefix,
                              "--clock", clock, "--quiet", "--snapshot", str(png), "--ready", str(ready),
                              # MuJoCo's semi-implicit Euler (as abr_control's own PyGame arm sims
                              # step): a third of RK4's cost per step; these examples need no more
                              "--integrator", "euler"] + list(plant_args))
    daemon = subprocess.Popen([str(BUILD / "bin" / "armctld"), "--config", str(HERE / f"{name}.conf"),
                               "--arm", arm_spec, "--prefix", prefix, "--clock", clock, "--quiet"]
                              # lockstep's stale-state watchdog is wall time: a loaded machine (the
                              # tests run examples side by side on 2 CPUs) paused this Python plant
                              # past the default 500 ms once
                              + (["--stale-ms", "3000"] if clock == "lockstep" else []))
    out = {"example": name}
    try:
        with client.Client(prefix) as c:
            c.state(timeout=15.0)
            t_end = time.monotonic() + 15.0
            while not ready.exists() and time.monotonic() < t_end:
                time.sleep(0.02)
            if not ready.exists():
                raise TimeoutError("the viewer did not start within 15 s")
            out.update(body(c, arm))
            s = c.state()
            out["q"] = list(s.q)
            out["ee"] = arm.Tx("EE", s.q).tolist()
            out["sim_s"] = s.utime / 1e6
        time.sleep(0.3)   # a few more frames of the final pose
    except Exception as e:   # reported in the JSON line (and the exit code), not a traceback
        out["error"] = f"{type(e).__name__}: {e}"
    finally:
        ready.unlink(missing_ok=True)
        # the plant (and with it the viewer, which writes its snapshot) first:
        # stopped first, the daemon would publish its final HOLD into the frame
        for p in (plant, daemon):
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
    out["png"] = str(png)
    out["rc"] = [plant.returncode, daemon.returncode]
    out["ok"] = "error" not in out and out["rc"] == [0, 0] and out["final_error"] <= out["bound"]
    print(json.dumps(out))
    return 0 if out["ok"] else 1


def ee_error(c, arm, goal, dims):
    s = c.state(timeout=2.0)
    return float(np.linalg.norm(arm.Tx("EE", s.q)[dims] - np.asarray(goal)[dims])), s


def settle(c, arm, goal, dims, seconds=10.0, tol=1e-4):
    """Wait until the EE is within tol of goal on dims (indices) and still, or
    `seconds` of simulated time (the plant's utime: the same under any load);
    the error (m) then."""
    err, s = ee_error(c, arm, goal, dims)
    t_end = s.utime / 1e6 + seconds
    while s.utime / 1e6 < t_end:
        if err < tol and np.linalg.norm(s.dq) < 1e-2:
            break
        time.sleep(0.02)
        err, s = ee_error(c, arm, goal, dims)
    return err


def hand_angle(arm, q):
    """The hand's angle about z (the planar arms' normal), rad."""
    R = arm.R("EE", q)
    return float(np.arctan2(R[1, 0], R[0, 0]))


def angle_error(a, b):
    return abs((a - b + np.pi) % (2 * np.pi) - np.pi)


def track(c, arm, seconds, each):
    """Call each(state) on every STATE the client sees for `seconds` of simulated time."""
    s = c.state(timeout=2.0)
    t_end = s.utime / 1e6 + seconds
    while s.utime / 1e6 < t_end:
        each(s)
        s = c.state(timeout=2.0)
    return s


def follow_path(c, arm, target, max_velocity, pos_profile, vel_profile):
    """PATH to target (from where the hand is) and follow it: the planned rows
    (the client plans the same request the daemon does), the largest distance
    of the hand from the planned curve while the daemon follows it, and the
    final error at the target once STATUS reports it reached (m)."""
    goal = [target[0], target[1], 0.0]
    _, plan = c.path_request(goal, max_velocity, pos_profile, vel_profile, ctrlr_dof="xy")
    rows = plan.position_path[:, :2]
    c.send_path(goal, max_velocity, pos_profile, vel_profile, ctrlr_dof="xy")
    dev = [0.0]

    def each(s):
        p = arm.Tx("EE", s.q)[:2]
        dev[0] = max(dev[0], float(np.min(np.linalg.norm(rows - p, axis=1))))
    track(c, arm, plan.time_to_converge, each)
    c.wait_until_reached(1e-3, timeout=30.0)
    err, _ = ee_error(c, arm, goal, [0, 1])
    return {"path_rows": len(rows), "path_s": plan.time_to_converge, "max_deviation_m": dev[0],
            "error_m": err}


def path_example(c, arm, targets, max_velocity, pos_profile, vel_profile, deviation_bound):
    """follow_path to each target in turn; final_error = the largest final error,
    or 1 m if the hand ever left the planned curve by more than deviation_bound."""
    legs = [follow_path(c, arm, t, max_velocity, pos_profile, vel_profile) for t in targets]
    dev = max(leg["max_deviation_m"] for leg in legs)
    err = max(leg["error_m"] for leg in legs)
    return {"legs": legs, "max_deviation_m": dev, "deviation_bound_m": deviation_bound,
            "final_error": err if dev <= deviation_bound else 1.0, "bound": 1e-3, "unit": "m"}
