"""make deps (tools/deps/install.sh): a no-op when everything is present, and a
clear refusal naming the missing packages when it cannot install them."""
import os
import pathlib
import shutil
import subprocess
import tempfile

REPO = pathlib.Path(__file__).resolve().parents[2]
INSTALL = REPO / "tools" / "deps" / "install.sh"


def test_second_run_is_a_silent_no_op():
    # The venv under test was made by this script, so its stamp matches:
    # nothing is installed and nothing printed.
    out = subprocess.run([str(INSTALL)], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout == "" and out.stderr == ""


def test_without_root_or_sudo_names_the_missing_packages():
    # A copy of the script in a scratch root whose list names one package that
    # does not exist and one that is installed; run it as nobody with a PATH
    # that has no sudo. It must stop, name only the missing one, change nothing.
    # pytest's tmp_path lives under a root-only directory; nobody needs to reach this one.
    tmp_path = pathlib.Path(tempfile.mkdtemp(prefix="armctl-deps-"))
    tmp_path.chmod(0o755)
    try:
        _refusal(tmp_path)
    finally:
        shutil.rmtree(tmp_path)


def _refusal(tmp_path):
    root = tmp_path / "r"
    (root / "tools" / "deps").mkdir(parents=True)
    shutil.copy(INSTALL, root / "tools" / "deps" / "install.sh")
    shutil.copy(REPO / "tools" / "pyproject.toml", root / "tools" / "pyproject.toml")
    (root / "tools" / "deps" / "apt.txt").write_text("# test list\narmctl-no-such-package\nbash\n")
    (root / "tools" / "deps" / "requirements.txt").write_text("")
    for p in [*root.rglob("*")] + [root]:
        p.chmod(0o755 if p.is_dir() or p.suffix == ".sh" else 0o644)
    nosudo = tmp_path / "bin"
    nosudo.mkdir()
    for tool in ("sh", "cat", "sha256sum", "cut", "grep", "tr", "dpkg-query", "id", "dirname", "python3"):
        src = shutil.which(tool)
        if src:
            os.symlink(src, nosudo / tool)
    nosudo.chmod(0o755)
    drop = ["setpriv", "--reuid", "65534", "--regid", "65534", "--clear-groups"] if os.geteuid() == 0 else []
    out = subprocess.run(drop + ["env", "PATH=%s" % nosudo, "HOME=%s" % tmp_path, "sh", str(root / "tools/deps/install.sh")],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 1, out.stdout + out.stderr
    assert "armctl-no-such-package" in out.stderr and "bash" not in out.stderr.split("packages:")[1]
    assert "not root and no sudo" in out.stderr
    assert not (root / ".venv").exists()
