"""bench-pinocchio (optional, never part of make test): armctl's osc_terms against Pinocchio.

1. A separate environment $(BUILD)/pin-venv with Pinocchio from PyPI (`pin`, plus the
   header-only `cmeel-eigen` and `cmeel-urdfdom-headers` its C++ headers include;
   versions printed), made once.
2. tools/bench/bench_pinocchio.cpp compiled once against it (~40 s, ~2.4 GB of g++),
   rebuilt only when the source is newer.
3. Runs it, each arm's library loaded with dlopen: ur5e from its URDF (armctl's arm
   generated from the same URDF, compared at tool0), the shipped MJCF arms ur5,
   jaco2 (fingers locked), panda and iiwa14 at EE, and bench-scaling's random serial
   arms n = 2..16 (seed 1, cached in $(BUILD)/bench/scaling; written for Pinocchio
   by pinocchio_model.py, compared at the last link).
Each run checks T, J, M, g and C dq to 1e-9 first and fails otherwise.

Usage: bench_pinocchio.py [--build DIR] [--batches N] [--nmax 16]
"""
import argparse
import os
import pathlib
import shlex
import subprocess
import sys

REPO = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "tools" / "bench"))
PIP = ("pin==4.1.0", "cmeel-eigen", "cmeel-urdfdom-headers")
DEFS = ("BOOST_MPL_LIMIT_LIST_SIZE=30", "BOOST_MPL_LIMIT_VECTOR_SIZE=30", "BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
        "BOOST_FUSION_INVOKE_MAX_ARITY=12", "PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION", "PINOCCHIO_WITH_URDFDOM",
        "PINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3", "PINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0",
        "PINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0")   # pinocchio's CMake interface definitions


def run(cmd, **kw):
    return subprocess.run([str(c) for c in cmd], check=True, **kw)


def venv(build):
    env = build / "pin-venv"
    py = env / "bin" / "python"
    if not py.exists():
        run([sys.executable, "-m", "venv", env])
    if subprocess.run([py, "-c", "import pinocchio"], capture_output=True).returncode != 0 or \
            not list(env.glob("lib/python*/site-packages/cmeel.prefix/include/eigen3")):
        run([py, "-m", "pip", "install", "-q"] + list(PIP))
    prefix = next(env.glob("lib/python*/site-packages/cmeel.prefix"))
    ver = subprocess.run([py, "-c", "import pinocchio; print(pinocchio.__version__)"], capture_output=True,
                         text=True, check=True).stdout.strip()
    return prefix, ver


def compile_bench(build, prefix):
    exe = build / "bench" / "pinocchio" / "bench_pinocchio"
    src = REPO / "tools" / "bench" / "bench_pinocchio.cpp"
    if exe.exists() and exe.stat().st_mtime > max(src.stat().st_mtime,
                                                  (REPO / "core" / "include" / "armctl" / "model.h").stat().st_mtime):
        return exe
    exe.parent.mkdir(parents=True, exist_ok=True)
    inc = ["-I%s" % (prefix / d) for d in ("include", "include/eigen3", "include/urdfdom_headers", "include/urdfdom")]
    cmd = ["nice", "g++", "-std=c++17", "-O2", "-DNDEBUG", "-w"] + ["-D" + d for d in DEFS] + inc + \
          ["-I%s" % (REPO / "core" / "include"), "-I%s" % (REPO / "tools" / "bench"), "-o", exe, src,
           "-L%s" % (prefix / "lib"), "-Wl,-rpath,%s" % (prefix / "lib"), "-lpinocchio_parsers",
           "-lpinocchio_default", "-ldl"]
    sys.stderr.write("bench-pinocchio: compiling %s (about a minute, ~2.4 GB)\n" % src.name)
    run(cmd)
    return exe


def shared(c_file, so):
    if not so.exists() or so.stat().st_mtime < c_file.stat().st_mtime:
        run(["cc", "-std=c99", "-O2", "-fPIC", "-shared", "-ffunction-sections", "-I", REPO / "core" / "include",
             "-I", c_file.parent, "-o", so, c_file, "-lm"])
    return so


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=str(REPO / "build"))
    ap.add_argument("--batches", type=int, default=2000)
    ap.add_argument("--nmax", type=int, default=16)
    a = ap.parse_args()
    build = pathlib.Path(a.build).resolve()
    prefix, ver = venv(build)
    exe = compile_bench(build, prefix)
    print("bench: pinocchio_setup version=%s venv=%s" % (ver, build / "pin-venv"))
    sys.stdout.flush()
    jobs = []
    # ur5e: Pinocchio reads the URDF; armctl's arm is generated from the same URDF
    out = build / "bench" / "pinocchio" / "ur5e_urdf"
    if not (out / "ur5e_urdf.c").exists():
        run([sys.executable, "-m", "codegen", REPO / "sim" / "models" / "ur5e.urdf", "--name", "ur5e_urdf",
             "--out", out, "--quiet"], cwd=REPO)
    jobs.append((REPO / "sim" / "models" / "ur5e.urdf", shared(out / "ur5e_urdf.c", out / "libur5e_urdf.so"),
                 "ur5e_urdf", "tool0"))
    for name in ("ur5", "jaco2", "panda", "iiwa14"):
        jobs.append((REPO / "sim" / "models" / (name + ".xml"), build / "arms" / name / ("lib%s.so" % name), name, None))
    import bench_scaling
    cc = shlex.split(os.environ.get("CC", "cc"))
    cflags = shlex.split(os.environ.get("CFLAGS", "-std=c99 -Wall -Wextra -pedantic -Werror -O2 -g -fPIC "
                                                  "-D_POSIX_C_SOURCE=200809L"))
    for n in range(2, a.nmax + 1):
        _, xml, _ = bench_scaling.build_arm(n, 1, build / "bench" / "scaling", cc, cflags, ["-lmujoco"])
        d = xml.parent
        plain = d / ("rand_n%d_plain.xml" % n)
        run([sys.executable, REPO / "tools" / "bench" / "pinocchio_model.py", xml, plain])
        jobs.append((plain, shared(d / ("rand_n%d.c" % n), d / ("librand_n%d.so" % n)), "rand_n%d" % n,
                     "link%d" % (n - 1)))
    bad = 0
    for model, so, name, frame in jobs:
        cmd = [exe, model, so, name, a.batches] + ([frame] if frame else [])
        r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
        sys.stdout.write(r.stdout)
        sys.stdout.flush()
        if r.returncode != 0:
            sys.stderr.write(r.stderr)
            bad += 1
    print("bench: pinocchio_load loadavg=%s" % " ".join("%.2f" % x for x in os.getloadavg()))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
