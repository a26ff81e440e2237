"""The pygame driver (drivers/pygame, issue 17): physics of the plant, the
closed loop through armctld, the viewer's frames. Its conformance test is in
tests/drivers/test_armsim_conformance.py (driver "pygame-threejoint")."""
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from armctl import arms
from armctl_pygame.plant import Plant

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))


def netns(*args, timeout=60):
    env = dict(os.environ, ARMCTL_BUILD=str(BUILD))
    env.pop("LCM_DEFAULT_URL", None)
    p = subprocess.run([str(REPO / "tests" / "netns-run"), sys.executable] + [str(a) for a in args],
                       capture_output=True, text=True, timeout=timeout, env=env, cwd=str(REPO))
    assert p.stdout.strip(), (p.returncode, p.stderr)
    return p, json.loads(p.stdout.strip().splitlines()[-1])


def test_reach_lockstep_through_armctld():
    """plant + armctld (both lockstep) + armctl.client: TARGET [x y] reached within 1 mm."""
    p, out = netns(REPO / "tests" / "pygame" / "reach.py", "threejoint", 1.5, 1.5)
    assert out["reached"], out
    assert out["error_m"] < 1e-3 and out["rc"] == [0, 0], out
    assert p.returncode == 0
