"""tests/controllers: oracle (numpy transcription of the reference) and
closed-loop checks of armctl.controllers. oracle.py is importable as a plain
module from the tests here (it is never part of the armctl package)."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)

import pytest  # noqa: E402

import armctl.arms  # noqa: E402
from ctrlcases import ARMS  # noqa: E402


@pytest.fixture(scope="module", params=ARMS)
def arm(request):
    """Each of the test arms in turn."""
    return armctl.arms.load(request.param)


@pytest.fixture(scope="module")
def ur5():
    return armctl.arms.load("ur5")
