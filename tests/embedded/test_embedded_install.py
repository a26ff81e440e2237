"""`make install PREFIX=...` (issue 20): the static library, the public
headers, the generated arms and armctl.pc, and the embedding example
(tools/examples/embed) built from those installed files alone and run
against MuJoCo."""
import os
import pathlib
import re
import shutil
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))


def _env(**extra):
    """The environment without the outer make's variables: a user's shell, not make test's."""
    drop = ("MAKEFLAGS", "MAKELEVEL", "MFLAGS", "CFLAGS", "CPPFLAGS", "LDFLAGS")
    env = {k: v for k, v in os.environ.items() if k not in drop}
    env.update(extra)
    return env


@pytest.fixture(scope="module")
def prefix(tmp_path_factory):
    p = tmp_path_factory.mktemp("armctl-prefix") / "usr"
    out = subprocess.run(["make", "--no-print-directory", "install", f"PREFIX={p}", f"BUILD={BUILD}"],
                         cwd=REPO, capture_output=True, text=True, timeout=600, env=_env())
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-2000:]
    return p


def test_install_layout(prefix):
    for rel in ("lib/libarmctl.a", "lib/pkgconfig/armctl.pc", "include/armctl/osc.h",
                "include/armctl/model.h", "include/armctl/la.h", "lib/libarmctl_ur5.a",
                "include/armctl/arms/ur5.h", "share/armctl/models/ur5.xml", "lib/libarmctl_jaco2.a"):
        assert (prefix / rel).is_file(), rel
    headers = sorted(p.name for p in (REPO / "core/include/armctl").glob("*.h"))
    assert sorted(p.name for p in (prefix / "include/armctl").glob("*.h")) == headers
    # the static library holds the core's objects and defines the controllers
    nm = subprocess.run(["nm", "--defined-only", str(prefix / "lib/libarmctl.a")], capture_output=True,
                        text=True, check=True).stdout
    for sym in ("armctl_osc_generate", "armctl_path_next", "armctl_la_pinv", "armctl_joint_generate"):
        assert re.search(rf" T {sym}$", nm, re.M), sym
    env = _env(PKG_CONFIG_PATH=str(prefix / "lib/pkgconfig"))
    pc = subprocess.run(["pkg-config", "--cflags", "--libs", "armctl"], capture_output=True, text=True,
                        env=env, check=True).stdout.split()
    assert pc == [f"-I{prefix}/include", f"-L{prefix}/lib", "-larmctl", "-lm"]
    md = subprocess.run(["pkg-config", "--variable=modeldir", "armctl"], capture_output=True, text=True,
                        env=env, check=True).stdout.strip()
    assert md == f"{prefix}/share/armctl/models"
    ver = subprocess.run(["pkg-config", "--modversion", "armctl"], capture_output=True, text=True,
                         env=env, check=True).stdout.strip()
    assert re.match(r"^\d+\.\d+\.\d+$", ver)


def test_example_builds_from_installed_files_and_runs(prefix, tmp_path):
    src = tmp_path / "embed"
    src.mkdir()
    for f in ("embed_loop.c", "Makefile"):
        shutil.copy(REPO / "tools/examples/embed" / f, src / f)
    env = _env(PKG_CONFIG_PATH=str(prefix / "lib/pkgconfig"))
    out = subprocess.run(["make", "--no-print-directory"], cwd=src, capture_output=True, text=True,
                         timeout=300, env=env)
    assert out.returncode == 0, out.stdout + out.stderr
    # nothing from the source tree: only the prefix's -I/-L
    assert str(REPO) not in out.stdout and f"-I{prefix}/include" in out.stdout
    model = prefix / "share/armctl/models/ur5.xml"
    run = subprocess.run([str(src / "embed_loop"), str(model), "2.0"], capture_output=True, text=True,
                         timeout=120, cwd=tmp_path)
    m = re.search(r"^embed_loop: (\d+) ticks at 1000 Hz, EE distance to target (\S+) m at start, "
                  r"(\S+) m at the end$", run.stdout, re.M)
    assert m, run.stdout + run.stderr
    assert run.returncode == 0
    ticks, start, end = int(m.group(1)), float(m.group(2)), float(m.group(3))
    assert ticks == 2000
    assert abs(start - 0.1 * 3 ** 0.5) < 1e-4      # 10 cm away per axis (printed to 4 digits)
    assert end < 1e-3                               # reached within 1 mm in 2 s (OSC kp = 100)
    # a loop too short to get there fails, so the exit status means something
    short = subprocess.run([str(src / "embed_loop"), str(model), "0.05"], capture_output=True,
                           text=True, timeout=60)
    assert short.returncode == 1 and "at the end" in short.stdout
