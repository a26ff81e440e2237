"""The armctl package imports from anywhere and finds the built C core."""
import subprocess
import sys


def test_import_from_any_directory(tmp_path):
    out = subprocess.run([sys.executable, "-c", "import armctl, armctl._lib as l; print(l.lib())"],
                         cwd=tmp_path, capture_output=True, text=True, check=True)
    assert "libarmctl.so" in out.stdout
