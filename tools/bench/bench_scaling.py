"""bench-scaling: generated dynamics on random serial arms of n = 2..16 joints (issue 15).

For each n: tests/codegen/randarm.py's serial arm (seed SEED, n hinges with
random axes, offsets, inertias, no side branches, so MuJoCo's model is the
chain alone; the seed is printed on every line) is generated with
`python -m codegen` on SymPy (the engine of record) and compiled with
`cc -O2` (the make flags), both timed (wall) and the compiler's peak RSS
taken from os.wait4 of that one child (getrusage of the child). Wall time is
what the issue's 10 s limit is about; on this shared machine a niced cc's wall
time is mostly waiting, so each child's CPU time (user + system) is printed
too, with the 1-minute load average at the time. Then
tools/bench/bench_arms.c, linked with the arm, times the fused osc_terms
against MuJoCo 2.2's sequence on the same MJCF in alternating batches (its
own line format; this script renames the lines per n).

Prints per n:
  bench: osc_terms_n<N> median_us=.. p99_us=.. vs=mujoco_sequence ratio=R text_bytes=B seed=S
  bench: <fn>_n<N> median_us=.. p99_us=.. seed=S              (M, g, Cdq, C, Cv, J_EE, T_EE, dJ_EE)
  bench: codegen_n<N> median_us=.. p99_us=.. gen_s=.. cc_s=.. cc_rss_mb=.. c_bytes=.. engine=sympy seed=S
and the least-squares exponents of osc_terms' and MuJoCo's time against n
(n >= 4), the largest step ratio t(n+1)/t(n) over the work growth
((n+1)/n)^2 (1 = no cliff), the largest text_bytes for n <= 8, and the load
average. text_bytes = the size of NAME_osc_terms in the object plus
every function it calls there (its relocations, transitively): the code one
call can execute.

Cache: build/bench/scaling/n<N>/ keeps the generated arm, object, binary and
the timings of the generation that made them, keyed on codegen.build's
source_key (model + generator); only a changed generator regenerates.

Usage: bench_scaling.py [--nmin 2] [--nmax 16] [--seed 1] [--batches 1000] [--out DIR]
"""
import argparse
import json
import math
import os
import pathlib
import re
import shlex
import subprocess
import sys
import time

REPO = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "tests" / "codegen"))

import randarm  # noqa: E402
from codegen import build  # noqa: E402

FNS = ("M", "g", "Cdq", "Cv", "C", "J_EE", "T_EE", "dJ_EE")


def run_child(cmd, env=None):
    """(wall seconds, peak RSS MB, CPU seconds user + system) of one child process; raises on failure."""
    t0 = time.time()
    pr = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    _, status, ru = os.wait4(pr.pid, 0)
    wall = time.time() - t0
    out, err = pr.stdout.read(), pr.stderr.read()
    pr.returncode = os.waitstatus_to_exitcode(status)
    if pr.returncode != 0:
        sys.stderr.write(err.decode() + out.decode())
        raise SystemExit("bench_scaling: %s failed (%d)" % (cmd[0], pr.returncode))
    return wall, ru.ru_maxrss / 1024.0, ru.ru_utime + ru.ru_stime


def text_bytes(obj, fn):
    """Size of fn in obj plus every function it calls there, transitively (-ffunction-sections)."""
    sizes = {}
    for line in subprocess.run(["nm", "-S", obj], capture_output=True, text=True, check=True).stdout.splitlines():
        p = line.split()
        if len(p) == 4 and p[2] in "tT":
            sizes[p[3]] = int(p[1], 16)
    relocs = subprocess.run(["objdump", "-r", obj], capture_output=True, text=True, check=True).stdout
    calls, cur = {}, None
    for line in relocs.splitlines():
        m = re.match(r"RELOCATION RECORDS FOR \[\.text\.(\w+)\]", line)
        if m:
            cur = m.group(1)
            calls[cur] = set()
        elif line.startswith("RELOCATION RECORDS"):
            cur = None
        elif cur:
            m = re.search(r"R_X86_64_(?:PLT32|PC32)\s+(?:\.text\.)?(\w+)", line)
            if m and m.group(1) in sizes:
                calls[cur].add(m.group(1))
    seen, stack = set(), [fn]
    while stack:
        f = stack.pop()
        if f in seen:
            continue
        seen.add(f)
        stack.extend(calls.get(f, ()))
    return sum(sizes[f] for f in seen if f in sizes)


def arm_cflags():
    """codegen/module.mk's ARM_CFLAGS (what make compiles a generated arm with)."""
    return shlex.split(os.environ.get("ARM_CFLAGS", "-ffunction-sections -fdata-sections "
                                                    "-fno-var-tracking-assignments"))


def build_arm(n, seed, out, cc, cflags, mjlibs):
    """Generate, compile and link arm n (cached); returns its record dict."""
    d = out / ("n%d" % n)
    d.mkdir(parents=True, exist_ok=True)
    name = "rand_n%d" % n
    xml = d / (name + ".xml")
    text = randarm.make_arm(seed, n, serial=True)[0]
    if not xml.exists() or xml.read_text() != text:
        xml.write_text(text)
    key = build.source_key(xml)
    rec_path = d / "record.json"
    binp = d / ("bench_" + name)
    if rec_path.exists() and binp.exists():
        rec = json.loads(rec_path.read_text())
        if rec.get("key") == key and "cc_cpu_s" in rec:
            return rec, xml, binp
    env = dict(os.environ, ARMCTL_SYMBOLIC="sympy")
    gen_s, _, gen_cpu = run_child([sys.executable, "-m", "codegen", str(xml), "--name", name, "--out", str(d), "--quiet"],
                         env=env)
    obj = d / (name + ".o")
    cmd = ["nice"] + cc + cflags + arm_cflags() + ["-I", str(REPO / "core" / "include"), "-I", str(d),
                                    "-c", str(d / (name + ".c")), "-o", str(obj)]
    cc_s, rss, cc_cpu = run_child(cmd)
    subprocess.run(cc + cflags + ["-I", str(REPO / "core" / "include"), "-I", str(REPO / "tools" / "bench"),
                                  "-DARM_DESC=%s_model" % name, "-o", str(binp),
                                  str(REPO / "tools" / "bench" / "bench_arms.c"), str(obj)] + mjlibs + ["-lm"],
                   check=True)
    rec = {"key": key, "gen_s": gen_s, "cc_s": cc_s, "cc_rss_mb": rss, "gen_cpu_s": gen_cpu, "cc_cpu_s": cc_cpu,
           "c_bytes": (d / (name + ".c")).stat().st_size, "loadavg": os.getloadavg()[0], "text_bytes": text_bytes(str(obj), name + "_osc_terms")}
    rec_path.write_text(json.dumps(rec))
    return rec, xml, binp


def fit(ns, ys):
    """Least-squares slope of log y against log n."""
    xs = [math.log(x) for x in ns]
    ls = [math.log(y) for y in ys]
    mx, my = sum(xs) / len(xs), sum(ls) / len(ls)
    return sum((a - mx) * (b - my) for a, b in zip(xs, ls)) / sum((a - mx) ** 2 for a in xs)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--nmin", type=int, default=2)
    ap.add_argument("--nmax", type=int, default=16)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--batches", type=int, default=1000)
    ap.add_argument("--out", default=str(REPO / "build" / "bench" / "scaling"))
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    cc = shlex.split(os.environ.get("CC", "cc"))
    cflags = shlex.split(os.environ.get("CFLAGS", "-std=c99 -Wall -Wextra -pedantic -Werror -O2 -g -fPIC -D_POSIX_C_SOURCE=200809L"))
    mjlibs = shlex.split(os.environ.get("MUJOCO_LIBS", "-lmujoco"))
    ns, ts, mts, sizes = [], [], [], []
    for n in range(a.nmin, a.nmax + 1):
        rec, xml, binp = build_arm(n, a.seed, out, cc, cflags, mjlibs)
        res = subprocess.run([str(binp), str(xml), str(a.batches)], capture_output=True, text=True, check=True).stdout
        lines = {}
        for line in res.splitlines():
            m = re.match(r"bench: rand_n\d+_(\w+) median_us=(\S+) p99_us=(\S+)(.*)", line)
            if m:
                lines[m.group(1)] = (float(m.group(2)), float(m.group(3)), m.group(4))
        med, p99, rest = lines["osc_terms"]
        ratio = float(re.search(r"ratio=(\S+)", rest).group(1))
        diffs = " ".join(re.findall(r"maxdiff_\w+=\S+", rest))
        print("bench: osc_terms_n%d median_us=%.4f p99_us=%.4f vs=mujoco_sequence ratio=%.2f text_bytes=%d "
              "seed=%d mujoco_us=%.4f %s" % (n, med, p99, ratio, rec["text_bytes"], a.seed,
                                            lines["mujoco_sequence"][0], diffs))
        for f in FNS:
            if f in lines:
                print("bench: %s_n%d median_us=%.4f p99_us=%.4f seed=%d" % (f, n, lines[f][0], lines[f][1], a.seed))
        tot = (rec["gen_s"] + rec["cc_s"]) * 1e6
        print("bench: codegen_n%d median_us=%.0f p99_us=%.0f runs=1 gen_s=%.2f cc_s=%.2f gen_cpu_s=%.2f cc_cpu_s=%.2f "
              "cc_rss_mb=%.0f c_bytes=%d engine=sympy seed=%d target_seconds=10 target_rss_mb=300 loadavg=%.2f"
              % (n, tot, tot, rec["gen_s"], rec["cc_s"], rec["gen_cpu_s"], rec["cc_cpu_s"], rec["cc_rss_mb"],
                 rec["c_bytes"], a.seed, rec.get("loadavg", -1)))
        sys.stdout.flush()
        ns.append(n)
        ts.append(med)
        mts.append(lines["mujoco_sequence"][0])
        sizes.append(rec["text_bytes"])
    big = [i for i, n in enumerate(ns) if n >= 4]
    if len(big) >= 2:
        pick = lambda v: [v[i] for i in big]  # noqa: E731
        step = max((ts[i + 1] / ts[i]) / ((ns[i + 1] / ns[i]) ** 2) for i in range(len(ns) - 1))
        small = [sz for n, sz in zip(ns, sizes) if n <= 8]
        print("bench: osc_terms_growth exponent=%.2f mujoco_exponent=%.2f n=%d..%d max_step_over_n2=%.2f "
              "text_bytes_max_n_le_8=%d target_exponent=2 target_text_bytes=32768 seed=%d"
              % (fit(pick(ns), pick(ts)), fit(pick(ns), pick(mts)), ns[big[0]], ns[-1], step,
                 max(small) if small else 0, a.seed))
    print("bench: scaling_load loadavg=%s" % " ".join("%.2f" % x for x in os.getloadavg()))


if __name__ == "__main__":
    main()
