"""`armctl spy`: lcm-spy on every channel, with armctl's message types.

lcm-spy (Java) decodes a channel only when the generated Java class of its
type is on the CLASSPATH. This builds them once, when a JDK is present:
/usr/bin/lcm-gen -j (Debian's 1.3.1, as make uses for C and Python) into
$ARMCTL_BUILD/lcmgen/java, javac against the lcm.jar of the venv's lcm wheel,
and jar'd into $ARMCTL_BUILD/lcmgen/armlcm.jar; then runs the venv's lcm-spy
with that jar on its CLASSPATH."""
import os
import pathlib
import shutil
import subprocess
import sys

from . import EXIT_FAIL, EXIT_OK
from .._lib import REPO, build_dir

LCMGEN = "/usr/bin/lcm-gen"


def lcm_jar():
    """The lcm.jar shipped by the lcm wheel (share/java next to site-packages' lcm)."""
    import lcm
    jar = pathlib.Path(lcm.__file__).resolve().parents[1] / "share" / "java" / "lcm.jar"
    if not jar.exists():
        raise OSError(f"lcm.jar not found at {jar} (the lcm wheel installs it)")
    return jar


def build_jar(quiet=False):
    """Build (if out of date) and return the path of armlcm.jar; OSError without a JDK."""
    for tool in ("javac", "jar"):
        if not shutil.which(tool):
            raise OSError(f"{tool} not found: the Java types need a JDK (Debian: openjdk-17-jdk-headless)")
    srcs = sorted((REPO / "lcmtypes").glob("*.lcm"))
    out = build_dir() / "lcmgen"
    jar = out / "armlcm.jar"
    if jar.exists() and all(jar.stat().st_mtime >= s.stat().st_mtime for s in srcs):
        return jar
    java, classes = out / "java", out / "java-classes"
    for d in (java, classes):
        shutil.rmtree(d, ignore_errors=True)
        d.mkdir(parents=True)
    def run(cmd):
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode:
            raise OSError(f"{' '.join(map(str, cmd[:2]))} failed: {p.stderr.strip()[-800:]}")
    run([LCMGEN, "-j", "--jpath", str(java)] + [str(s) for s in srcs])
    run(["javac", "-nowarn", "-cp", str(lcm_jar()), "-d", str(classes)]
        + [str(p) for p in sorted(java.rglob("*.java"))])
    tmp = jar.with_suffix(".jar.tmp")
    run(["jar", "cf", str(tmp), "-C", str(classes), "."])
    os.replace(tmp, jar)
    if not quiet:
        print(f"armctl spy: built {jar}", file=sys.stderr)
    return jar


def run(args):
    jar = build_jar()
    if args.build_only:
        print(jar)
        return EXIT_OK
    spy = pathlib.Path(sys.executable).parent / "lcm-spy"
    if not spy.exists():
        print(f"armctl spy: {spy} not found (the lcm wheel installs it)", file=sys.stderr)
        return EXIT_FAIL
    env = dict(os.environ)
    env["CLASSPATH"] = str(jar) + (os.pathsep + env["CLASSPATH"] if env.get("CLASSPATH") else "")
    extra = ["--lcm-url", args.lcm_url] if args.lcm_url else []
    return subprocess.call([str(spy)] + extra, env=env)


def add_parser(sub):
    p = sub.add_parser("spy", help="lcm-spy with armctl's types (builds the Java types with javac)",
                       description="Build armctl's generated Java types (needs a JDK) and run the "
                       "lcm wheel's lcm-spy with them on the CLASSPATH, so every channel decodes.")
    p.add_argument("--build-only", action="store_true", help="only build; print the jar's path")
    p.add_argument("--lcm-url", help="LCM provider URL (default: $LCM_DEFAULT_URL)")
    p.set_defaults(func=run)
