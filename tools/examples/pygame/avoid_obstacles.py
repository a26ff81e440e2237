"""abr_control's avoid_obstacles: a sphere (a disc in the plane) between the
arm and its target; the potential field (avoid_obstacles.conf) takes every
link around it; then the obstacle moves (as a click moves it there) and the
arm goes on to a second target. The viewer draws the obstacle from INFO.
Bound: both targets within 5 mm (the field pushes the last link off a little
near the sphere), no link ever nearer the centre than the radius."""
import numpy as np

from _run import run, settle, track

OBSTACLE = (0.0, 2.6, 0.0, 0.15)   # x y z r, m: on the hand's straight way to the target
TARGET = (-1.0, 2.0)
MOVED = (0.6, 2.0, 0.0, 0.15)      # then (as a shift+click moves it) near the way to the second target
TARGET2 = (1.5, 1.5)


def closest(arm, s, obstacle):
    pts = [arm.Tx(f, s.q) for f, k in zip(arm.frames, arm.frame_kinds) if k in ("joint", "site")]
    pts = [np.zeros(3)] + pts
    o = np.array(obstacle[:2])
    d = np.inf
    for p, q in zip(pts[:-1], pts[1:]):   # the segments, as the field sees them
        a, b = p[:2], q[:2]
        t = np.clip(np.dot(o - a, b - a) / max(np.dot(b - a, b - a), 1e-12), 0, 1)
        d = min(d, float(np.linalg.norm(a + t * (b - a) - o)))
    return d


def body(c, arm):
    near = []
    errs = []
    for obstacle, (x, y) in ((OBSTACLE, TARGET), (MOVED, TARGET2)):
        c.set_obstacles([obstacle])
        c.send_target([x, y, 0.0], ctrlr_dof="xy")
        best = [np.inf]
        track(c, arm, 3.0, lambda s: best.__setitem__(0, min(best[0], closest(arm, s, obstacle))))
        near.append(best[0])
        errs.append(settle(c, arm, [x, y, 0.0], [0, 1], seconds=3.0, tol=2e-2))
    ok = min(near) > OBSTACLE[3]
    return {"errors_m": errs, "closest_link_to_centre_m": near, "obstacle": MOVED, "final_error": max(errs) if ok else 1.0,
            "bound": 5e-3, "unit": "m"}


if __name__ == "__main__":
    raise SystemExit(run("avoid_obstacles", body))
