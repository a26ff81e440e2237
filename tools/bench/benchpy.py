"""benchpy: what the Python benches share — one timing rule, the C bench's
median, and the three-way report (numpy baseline, the Python API, the C core)
that bench_osc.py and bench_sliding.py print for each arm."""
import os
import pathlib
import subprocess
import time

import numpy as np


def build_dir():
    """The build tree: $ARMCTL_BUILD, else the repository's build/."""
    return pathlib.Path(os.environ.get("ARMCTL_BUILD", pathlib.Path(__file__).resolve().parents[2] / "build"))


def timeit(fn, reps):
    """(median, p99) in µs of fn(r) for r = 0..reps-1, after one warm-up call fn(0)."""
    fn(0)
    out = []
    for r in range(reps):
        t0 = time.perf_counter()
        fn(r)
        out.append((time.perf_counter() - t0) * 1e6)
    out = np.sort(out)
    k = max(0, int(np.ceil(0.99 * len(out))) - 1)
    return float(np.median(out)), float(out[k])


def run_c(exe):
    """The stdout lines of the C bench program build/bin/EXE."""
    return subprocess.run([str(build_dir() / "bin" / exe)], capture_output=True, text=True,
                          check=True).stdout.splitlines()


def median_of(line):
    """The median_us=X of a `bench:` line."""
    return float(line.split("median_us=")[1].split()[0])


def report(arm_name, step, numpy_step, python_step, states, reps=2000, checked=16):
    """Time numpy_step(*s) (the baseline) and python_step(s) over the states, run the C
    bench bench_<step>_<arm>, and print the three `bench:` lines plus the largest relative
    torque difference of the two Python ways over the first `checked` states."""
    n = len(states)
    worst = max(np.max(np.abs(numpy_step(*s) - python_step(s))) / max(1, np.linalg.norm(python_step(s)))
                for s in states[:checked])
    np_med, np_p99 = timeit(lambda r: numpy_step(*states[r % n]), reps)
    py_med, py_p99 = timeit(lambda r: python_step(states[r % n]), reps)
    c_line = run_c("bench_%s_%s" % (step, arm_name))[0].strip()
    base = "%s_%s_step_numpy" % (arm_name, step)
    print("bench: %s median_us=%.1f p99_us=%.1f" % (base, np_med, np_p99))
    print("bench: %s_%s_step_python median_us=%.2f p99_us=%.2f vs=%s ratio=%.1f"
          % (arm_name, step, py_med, py_p99, base, np_med / py_med))
    print("%s vs=%s ratio=%.0f" % (c_line, base, np_med / median_of(c_line)))
    print("bench-info: %s numpy vs armctl torque max relative difference %.1e" % (arm_name, worst))
