"""Proof (issue 8, part 2): SymPy is the engine of record, symengine an accelerator with
byte-identical output.

- Every shipped arm (sim/models/*.xml, and the URDF and DH sources there), the branchy
  test model and three random arms (4, 7 and 8 joints) are generated with
  ARMCTL_SYMBOLIC=sympy and with ARMCTL_SYMBOLIC=symengine; the .c and .h must be equal
  byte for byte. Both engines are pinned (tools/deps/requirements.txt), so a missing one
  FAILS this test instead of skipping it.
- ARMCTL_SYMBOLIC picks the engine (default sympy; auto = symengine when installed); a bad
  value is `codegen: error:`; the content key (the arms cache) does not depend on it.
"""
import os
import subprocess
import sys

import pytest

import cgcases

REPO = cgcases.REPO
MODELS = REPO / "sim" / "models"
SEEDS = (2, 5, 6)   # randarm: ndof = 2 + seed % 7 -> 4, 7, 8 joints


def _env(engine):
    env = dict(os.environ)
    if engine is None:
        env.pop("ARMCTL_SYMBOLIC", None)
    else:
        env["ARMCTL_SYMBOLIC"] = engine
    return env


def _gen_all(jobs, out, engine):
    """Run `python -m codegen` for every (model, name) in jobs with `engine`, two at a time."""
    pending = list(jobs)
    running = []
    failed = []
    while pending or running:
        while pending and len(running) < 2:
            model, name = pending.pop(0)
            cmd = [sys.executable, "-m", "codegen", str(model), "--name", name, "--out", str(out / name), "--quiet"]
            running.append((name, subprocess.Popen(cmd, cwd=REPO, env=_env(engine), stdout=subprocess.PIPE,
                                                   stderr=subprocess.PIPE, text=True)))
        name, pr = running.pop(0)
        _, err = pr.communicate(timeout=600)
        if pr.returncode != 0:
            failed.append("%s (%s): %s" % (name, engine, err.strip()))
    return failed


def test_both_engines_installed():
    """Both engines are project dependencies: neither may be missing (no skip)."""
    import sympy  # noqa: F401
    import symengine  # noqa: F401


def test_engines_give_byte_identical_c(tmp_path, randarm_dir):
    jobs = [(p, p.stem) for p in sorted(MODELS.glob("*.xml"))]
    jobs += [(MODELS / "ur5e.urdf", "ur5e_urdf"), (MODELS / "ur5e.dh.toml", "ur5e_dh"),
             (REPO / "tests" / "codegen" / "models" / "branchy.xml", "branchy")]
    jobs += [(cgcases.model_path("rand%d" % s, randarm_dir), "rand%d" % s) for s in SEEDS]
    assert len(jobs) >= 12
    for engine in ("sympy", "symengine"):
        failed = _gen_all(jobs, tmp_path / engine, engine)
        assert not failed, "generation failed (is the engine installed? make deps):\n" + "\n".join(failed)
    ndof = {}
    for _, name in jobs:
        for ext in ("c", "h"):
            a = (tmp_path / "sympy" / name / ("%s.%s" % (name, ext))).read_bytes()
            b = (tmp_path / "symengine" / name / ("%s.%s" % (name, ext))).read_bytes()
            if a != b:
                la, lb = a.decode().splitlines(), b.decode().splitlines()
                k = next((i for i in range(min(len(la), len(lb))) if la[i] != lb[i]), min(len(la), len(lb)))
                pytest.fail("%s.%s differs between engines at line %d:\n  sympy:     %s\n  symengine: %s"
                            % (name, ext, k + 1, la[k] if k < len(la) else "<end>",
                               lb[k] if k < len(lb) else "<end>"))
        h = (tmp_path / "sympy" / name / ("%s.h" % name)).read_text()
        ndof[name] = int(h.split("#define %s_NDOF " % name.upper())[1].split()[0])
    assert [ndof["rand%d" % s] for s in SEEDS] == [4, 7, 8]
    # the ref != 0 joints (jaco2, random arms) are where the engines' trig signs differed
    assert "cos(q[1] - 3.1415926535897931)" in (tmp_path / "sympy" / "jaco2" / "jaco2.c").read_text()


def _which(engine, model):
    code = ("import sys; from codegen import symbolic, build; "
            "print(symbolic.NAME, build.source_key(sys.argv[1]))")
    return subprocess.run([sys.executable, "-c", code, str(model)], cwd=REPO, env=_env(engine),
                          capture_output=True, text=True)


def test_engine_choice_and_key():
    model = MODELS / "ur5.xml"
    got = {e: _which(e, model) for e in (None, "sympy", "symengine", "auto", "")}
    for e, r in got.items():
        assert r.returncode == 0, (e, r.stderr)
    names = {e: r.stdout.split()[0] for e, r in got.items()}
    assert names == {None: "sympy", "sympy": "sympy", "symengine": "symengine", "auto": "symengine",
                     "": "sympy"}
    assert len({r.stdout.split()[1] for r in got.values()}) == 1   # one content key for every engine
    r = subprocess.run([sys.executable, "-m", "codegen", str(model), "--out", "/nonexistent"], cwd=REPO,
                       env=_env("maxima"), capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr == ("codegen: error: ARMCTL_SYMBOLIC=maxima: expected one of "
                                              "sympy, symengine, auto\n"), r.stderr


def test_only_symbolic_imports_an_engine():
    """codegen/symbolic.py is the one module that imports sympy or symengine."""
    import re
    users = sorted(p.name for p in (REPO / "codegen").glob("*.py")
                   if re.search(r"^\s*(import|from)\s+(sympy|symengine)\b", p.read_text(), re.M))
    assert users == ["symbolic.py"]
