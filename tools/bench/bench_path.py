"""bench_path: a 1 m path at dt = 1 ms, three ways, in one run.

  path_c       the C planner (plan + write all rows), from tools/bench/bench_path.c
  path_python  armctl.path_planners.PathPlanner.generate_path (ctypes over the C)
  path_numpy   BASELINE: abr_control's algorithm in plain numpy (Gaussian ramps by
               linspace, 0.1 m/s cruise search, cumulative sum of speeds, np.interp
               on the arc length, np.gradient for velocity). It lives only here,
               as the yardstick; nothing else uses it.

Prints `bench: NAME median_us=X p99_us=Y [vs=path_numpy ratio=R]`, ratio =
numpy time / ours (> 1: faster than the baseline). Run by `make bench`.
"""
import sys

import numpy as np

import benchpy

DT, ACC, NSIG, NPTS, VMAX = 1e-3, 1.0, 3.0, 1000, 1.0
START = np.zeros(3)
TARGET = np.array([0.48, 0.6, 0.64])   # 1 m away


def numpy_baseline(start, target, vmax, dt=DT, a=ACC, n_sigma=NSIG, n_sample_points=NPTS):
    """abr_control's PathPlanner (Linear shape, Gaussian ramps), n x 6."""
    def ramp(v0, v1):
        n = int((v1 - v0) / a / dt)
        x = np.linspace(0.0, 1.0, n)
        y = np.exp(-0.5 * n_sigma ** 2 * (x - 1.0) ** 2)
        y -= y[0]
        y *= (v1 - v0) / y[-1]
        return y + v0

    d = target - start
    dist = np.linalg.norm(d)
    nh = d / dist
    a3 = np.ones(3) / np.sqrt(3.0)
    v = np.cross(a3, nh)
    c = a3 @ nh
    K = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    R = np.eye(3) + K + K @ K / (1.0 + c)
    t = np.linspace(0.0, 1.0, n_sample_points)
    shape = np.column_stack([t, t, t]) * dist / np.sqrt(3.0)
    pts = shape @ R.T + start
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
    L = s[-1]
    vm = vmax
    while True:
        up = ramp(0.0, vm)
        down = up[::-1]
        d_ramps = 2.0 * up.sum() * dt
        if L > d_ramps:
            n_const = int((L - d_ramps) / vm / dt)
            sched = np.concatenate([up, np.full(n_const, vm), down])
            break
        vm -= 0.1
        if vm <= 0:
            raise ValueError("no feasible speed")
    along = np.cumsum(sched * dt)
    pos = np.column_stack([np.interp(along, s, pts[:, i]) for i in range(3)])
    vel = np.gradient(pos, dt, axis=0)
    return np.hstack([pos, vel])


def main():
    from armctl.path_planners import PathPlanner
    from armctl.path_planners import position_profiles as pp, velocity_profiles as vp

    planner = PathPlanner(pp.Linear(n_sample_points=NPTS), vp.Gaussian(dt=DT, acceleration=ACC, n_sigma=NSIG))
    ours = planner.generate_path(START, TARGET, VMAX)
    base = numpy_baseline(START, TARGET, VMAX)
    reps = 50
    np_med, np_p99 = benchpy.timeit(lambda r: numpy_baseline(START, TARGET, VMAX), reps)
    py_med, py_p99 = benchpy.timeit(lambda r: planner.generate_path(START, TARGET, VMAX), reps)

    c_lines = benchpy.run_c("bench_path")
    print(f"bench: path_numpy median_us={np_med:.1f} p99_us={np_p99:.1f}")
    print(f"bench: path_python median_us={py_med:.1f} p99_us={py_p99:.1f} vs=path_numpy ratio={np_med / py_med:.2f}")
    for line in c_lines:
        if line.startswith("bench: path_c "):
            med = benchpy.median_of(line)
            print(f"{line} vs=path_numpy ratio={np_med / med:.2f}")
        else:
            print(line)
    print(f"bench-info: rows python={len(ours)} numpy={len(base)}; end error python="
          f"{np.linalg.norm(ours[-1, :3] - TARGET):.1e} m numpy={np.linalg.norm(base[-1, :3] - TARGET):.1e} m; "
          f"cruise python={planner.chosen_max_velocity:.4f} m/s")


if __name__ == "__main__":
    sys.exit(main())
