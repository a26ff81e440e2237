"""tests/controllers: oracle (numpy transcription of the reference) and
closed-loop checks of armctl.controllers. oracle.py is importable as a plain
module from the tests here (it is never part of the armctl package)."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)
