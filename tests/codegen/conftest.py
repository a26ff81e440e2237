"""Fixtures for the codegen proofs (tests/codegen/test_*.py); what they share is cgcases.py.

- ARMCTL_CACHE points at a session-wide temporary directory, so every arm is
  generated and compiled once per test session and never touches the user's
  cache.
- `mj22` (MuJoCo 2.2 through ctypes, tests/python/mj22.py) and this folder's
  modules (cgcases, randarm) are importable.
- `case_for(arm_id)` gives the session's one cgcases.Case per arm.
"""
import os
import pathlib
import sys

import pytest

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "tests" / "python"))
sys.path.insert(0, str(HERE))

import cgcases  # noqa: E402

# The suite runs on SymPy, the engine of record (issue 8), whatever the caller's
# ARMCTL_SYMBOLIC says; ARMCTL_TEST_SYMBOLIC picks another engine for a run.
os.environ["ARMCTL_SYMBOLIC"] = os.environ.get("ARMCTL_TEST_SYMBOLIC", "sympy")


@pytest.fixture(scope="session", autouse=True)
def _armctl_cache(tmp_path_factory):
    """Isolate armctl.arms.load's generated-code cache for the whole session, and compile
    what it builds there with `cc ... -O0` (cgcases.fast_cc says why; ARMCTL_TEST_CC_OPT picks
    another level). The shipped arms still come from make's -O2 -Werror build when current."""
    saved = {k: os.environ.get(k) for k in ("ARMCTL_CACHE", "CC")}
    os.environ["ARMCTL_CACHE"] = str(tmp_path_factory.mktemp("armctl_cache"))
    wrap = tmp_path_factory.mktemp("cc") / "cc-test"
    wrap.write_text('#!/bin/sh\nexec %s "$@" %s\n' % (os.environ.get("CC") or "cc",
                                                      os.environ.get("ARMCTL_TEST_CC_OPT", "-O0")))
    wrap.chmod(0o755)
    cgcases._FAST_CC["path"] = str(wrap)
    os.environ["CC"] = str(wrap)
    yield
    cgcases._FAST_CC.clear()
    for k, v in saved.items():
        if v is None:
            os.environ.pop(k, None)
        else:
            os.environ[k] = v


@pytest.fixture(scope="session")
def randarm_dir(tmp_path_factory):
    """Directory holding randarm<seed>.xml for every seed in RANDOM_SEEDS."""
    import randarm
    d = tmp_path_factory.mktemp("randarms")
    for s in cgcases.RANDOM_SEEDS:
        randarm.write_arm(s, d)
    for s, n in cgcases.BIG_RANDOM:
        randarm.write_arm(s, d, ndof=n, name="randarm_n%d" % n)
    return d


_cases = {}


def _prebuild(paths, jobs=2):
    """Generate and compile arms into the session cache in `jobs` processes at once.

    The random arms are not prebuilt by make; loading them one by one on first
    use keeps one of the two cores idle for ~1 s an arm. A failure here is
    ignored: the test's own arms.load then reports it."""
    import subprocess
    env = dict(os.environ)
    if "path" in cgcases._FAST_CC:
        env["CC"] = cgcases._FAST_CC["path"]
    code = "import sys\nfrom armctl import arms\narms.load(sys.argv[1])\n"
    pending, running = list(paths), []
    while pending or running:
        while pending and len(running) < jobs:
            running.append(subprocess.Popen([sys.executable, "-c", code, str(pending.pop(0))], env=env,
                                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        running.pop(0).wait(timeout=600)


@pytest.fixture(scope="session")
def case_for(randarm_dir):
    """case_for(arm_id) -> Case, built once per session per arm (all random arms compiled
    together, two at a time, the first time one is asked for)."""
    def get(arm_id):
        if arm_id.startswith("rand") and "randoms" not in _cases:
            _cases["randoms"] = True
            ids = ["rand%d" % s for s in cgcases.RANDOM_SEEDS] + ["randn%d" % n for _, n in cgcases.BIG_RANDOM]
            _prebuild([cgcases.model_path(i, randarm_dir) for i in ids if i not in _cases])
        if arm_id not in _cases:
            p = cgcases.model_path(arm_id, randarm_dir)
            if not p.exists():
                pytest.fail("%s: model file missing" % p)
            _cases[arm_id] = cgcases.Case(p)
        return _cases[arm_id]
    return get
