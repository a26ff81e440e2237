"""What every pytest suite under tests/ shares: tests/support (helpers used by
more than one folder, e.g. `mj22`, MuJoCo 2.2 through ctypes) is put on
sys.path here, once, so a test just writes `import mj22`."""
import pathlib
import sys

SUPPORT = pathlib.Path(__file__).resolve().parent / "support"
if str(SUPPORT) not in sys.path:
    sys.path.insert(0, str(SUPPORT))


import os  # noqa: E402
import shutil  # noqa: E402
import tempfile  # noqa: E402

import pytest  # noqa: E402


@pytest.fixture
def nobody_copy():
    """copy(path, ...) -> the copies' paths, in a fresh directory every user may
    read (mode 755): for tests that run a program as nobody, which cannot reach
    a checkout whose path is private (a clone in a mode-700 mktemp directory)."""
    d = pathlib.Path(tempfile.mkdtemp(prefix="armctl-nobody-"))
    os.chmod(d, 0o755)

    def copy(*paths):
        out = []
        for p in paths:
            dst = d / pathlib.Path(p).name
            shutil.copy2(p, dst)
            os.chmod(dst, 0o755)
            out.append(dst)
        return out
    yield copy
    shutil.rmtree(d, ignore_errors=True)
