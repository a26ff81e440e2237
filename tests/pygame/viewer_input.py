"""The viewer's input, end to end: the plant and armctld in lockstep (prefix
KEYS) and a Viewer in this process (headless, --record DIR), with events
posted into pygame's event queue as a user's would arrive: a click (TARGET
[x y]), the left arrow (TARGET [x y g], gamma 0.1), shift+click (OBSTACLES:
the obstacle moves there; INFO shows it, the next frame draws it), space
twice (CONTROL stop, then resume: STATUS STOPPED, then RUNNING). What went
over the wire and what the frames show is printed as one JSON line. Run
inside tests/netns-run.

    viewer_input.py RECORD_DIR"""
import json
import os
import pathlib
import subprocess
import sys
import time

import numpy as np

import stop_procs

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))
P = "KEYS"


def main():
    rec = pathlib.Path(sys.argv[1])
    rec.mkdir(parents=True, exist_ok=True)
    from armctl_pygame import viewer
    viewer.headless_default()
    import lcm
    import pygame as pg
    from armctl import arms, msgs
    arm = arms.load("threejoint")
    procs = [subprocess.Popen([sys.executable, "-m", "armctl_pygame.main", "--plant", "threejoint", "--prefix", P,
                               "--clock", "lockstep", "--quiet"]),
             subprocess.Popen([str(BUILD / "bin" / "armctld"), "--arm", "threejoint", "--prefix", P,
                               "--clock", "lockstep", "--stale-ms", "3000", "--quiet"])]
    wire = lcm.LCM()
    seen = {"TARGET": [], "OBSTACLES": [], "CONTROL": []}
    for k, t in (("TARGET", msgs.target_t), ("OBSTACLES", msgs.obstacles_t), ("CONTROL", msgs.control_t)):
        wire.subscribe(f"{P}_{k}", lambda ch, d, k=k, t=t: seen[k].append(msgs.decode(t, d)))
    out = {}
    v = viewer.Viewer(arm, P, "xy", record=str(rec))

    def frames(n=1):
        for _ in range(n):
            v.frame()
            while wire.handle_timeout(0) > 0:
                pass
            time.sleep(1 / 30)

    def until(pred, what, seconds=10.0):
        t_end = time.monotonic() + seconds
        while time.monotonic() < t_end:
            frames()
            if pred():
                return
        raise TimeoutError(what)

    def status():
        return v.client.latest("STATUS")[0]

    try:
        until(lambda: v.client.latest("STATE")[0] is not None and status() is not None, "no STATE / STATUS")
        click = lambda p: pg.event.post(pg.event.Event(pg.MOUSEBUTTONDOWN, pos=v.view.px(p), button=1))
        # 1. a click: TARGET [x y]
        click(np.array([1.5, 1.5, 0.0]))
        until(lambda: seen["TARGET"], "click: no TARGET")
        t = seen["TARGET"][-1]
        out["click"] = {"position": list(t.position), "ctrlr_dof": list(t.ctrlr_dof)}
        until(lambda: status().mode == msgs.status_t.MODE_RUNNING, "click: not RUNNING")
        # 2. the left arrow: the same point with gamma 0.1 (ctrlr_dof + g)
        pg.event.post(pg.event.Event(pg.KEYDOWN, key=pg.K_LEFT, mod=0, unicode="", scancode=0))
        until(lambda: len(seen["TARGET"]) >= 2, "arrow: no TARGET")
        t = seen["TARGET"][-1]
        R = v._hand_axis(t)
        out["arrow"] = {"position": list(t.position), "ctrlr_dof": list(t.ctrlr_dof),
                        "gamma": float(np.arctan2(R[1], R[0]))}
        # 3. shift+click: OBSTACLES (a new obstacle there, 20 px), then INFO has it and a frame draws it
        spot = np.array([-1.5, 1.0, 0.0])
        pg.key.set_mods(pg.KMOD_SHIFT)
        click(spot)
        until(lambda: seen["OBSTACLES"], "shift+click: no OBSTACLES")
        pg.key.set_mods(pg.KMOD_NONE)
        o = seen["OBSTACLES"][-1]
        out["obstacles"] = {"n": o.n, "center": list(o.center[0]), "radius": o.radius[0]}
        until(lambda: (v.client.latest("INFO")[0] is not None and v.client.latest("INFO")[0].obstacles.n == 1),
              "INFO without the obstacle")
        frames(2)
        out["obstacle_pixel"] = list(v.screen.get_at(v.view.px(spot)))[:3]
        out["targets_after_shift_click"] = len(seen["TARGET"])
        # 4. space: stop, then space: resume
        for want in ("STOPPED", "RUNNING"):
            pg.event.post(pg.event.Event(pg.KEYDOWN, key=pg.K_SPACE, mod=0, unicode=" ", scancode=0))
            mode = getattr(msgs.status_t, "MODE_" + want)
            until(lambda: status().mode == mode, f"space: not {want}")
            out.setdefault("space", []).append([c.op for c in seen["CONTROL"]][-1])
        out["control_ops"] = {"stop": msgs.control_t.OP_STOP, "resume": msgs.control_t.OP_RESUME}
        out["frames"] = v.frames
    except Exception as e:
        out["error"] = f"{type(e).__name__}: {e}"
    finally:
        v.close()
        out["rc"] = stop_procs.stop(procs)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
