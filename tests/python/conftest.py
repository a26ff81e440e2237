"""Shared pytest fixtures for tests/python (kept minimal).

`mj22` (the MuJoCo 2.2 ctypes helper next to this file) is importable as a
plain module from any test in this folder; `models_dir` is sim/models.
"""
import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)

ROOT = os.path.dirname(os.path.dirname(HERE))
MODELS_DIR = os.path.join(ROOT, "sim", "models")


@pytest.fixture(scope="session")
def models_dir():
    """Absolute path of sim/models."""
    return MODELS_DIR
