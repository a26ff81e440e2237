"""What every pytest suite under tests/ shares: tests/support (helpers used by
more than one folder, e.g. `mj22`, MuJoCo 2.2 through ctypes) is put on
sys.path here, once, so a test just writes `import mj22`."""
import pathlib
import sys

SUPPORT = pathlib.Path(__file__).resolve().parent / "support"
if str(SUPPORT) not in sys.path:
    sys.path.insert(0, str(SUPPORT))
