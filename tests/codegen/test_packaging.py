"""Proof (issue 9 part 6): codegen is an installed package, not a checkout path trick.

`make deps` installs the root pyproject.toml's armctl-codegen (package codegen)
editable into .venv, next to tools/ (armctl). So from any directory, in
isolated mode (no PYTHONPATH, no script or current directory on sys.path),
`import codegen` finds the checkout's codegen/ and armctl.arms.load generates
through it; armctl.arms no longer edits sys.path.
"""
import subprocess
import sys
import tomllib

import cgcases

REPO = cgcases.REPO


def test_pyproject():
    meta = tomllib.loads((REPO / "pyproject.toml").read_text())
    assert meta["project"]["requires-python"] == ">=3.11"
    assert meta["tool"]["setuptools"]["packages"] == ["codegen"]
    assert "sys.path" not in (REPO / "tools" / "armctl" / "arms.py").read_text()


def test_import_from_anywhere(tmp_path):
    code = ("import codegen, codegen.build, armctl.arms, sys\n"
            "print(codegen.__file__)\n"
            "arm = armctl.arms.load(sys.argv[1])\n"
            "print(arm.ndof, 'codegen' in sys.modules)\n")
    model = tmp_path / "m.xml"
    model.write_text((REPO / "sim" / "models" / "onejoint.xml").read_text())
    r = subprocess.run([sys.executable, "-I", "-c", code, str(model)], cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.split("\n")
    assert lines[0] == str(REPO / "codegen" / "__init__.py")
    assert lines[1] == "1 True"
