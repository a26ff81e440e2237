"""abr_control's avoid_obstacles: a sphere (a disc in the plane) between the
arm and its target; the arm goes around it (the viewer draws it from INFO)."""
import numpy as np

from _run import run, settle

OBSTACLE = (0.0, 2.6, 0.0, 0.15)   # x y z r, m: on the hand's straight way to the target
TARGET = (-1.0, 2.0)


def body(c, arm):
    c.set_obstacles([OBSTACLE])
    c.send_target([TARGET[0], TARGET[1], 0.0], ctrlr_dof="xy")
    closest = np.inf
    import time
    t0 = time.monotonic()
    while time.monotonic() - t0 < 6.0:
        s = c.state()
        pts = [arm.Tx(f, s.q) for f, k in zip(arm.frames, arm.frame_kinds) if k in ("joint", "site")]
        closest = min(closest, min(float(np.linalg.norm(p[:2] - np.array(OBSTACLE[:2]))) for p in pts))
        time.sleep(0.01)
    err = settle(c, arm, [TARGET[0], TARGET[1], 0.0], [0, 1], seconds=4.0, tol=2e-2)
    return {"final_error_m": err, "closest_joint_to_obstacle_m": closest,
            "ok": err < 2e-2 and closest > OBSTACLE[3]}


if __name__ == "__main__":
    raise SystemExit(run("avoid_obstacles", "threejoint", body))
