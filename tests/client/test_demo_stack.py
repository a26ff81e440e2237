"""`make demo` (issue 14): armctl.demo through the whole stack in tests/netns-run
(armsim + armctld, lockstep, three linear / gaussian paths with orientation),
checked from its printed figures and its two pictures:
  * each of the three targets reached: arrival (control clock) within the
    planned duration plus settling, final errors within 1 mm / 0.01 rad, the
    controlled point never further than 2 cm from the straight line;
  * out/demo.png: armsim's 640 x 480 snapshot, not blank, with the red, green
    and blue goal markers the demo sent on <P>_SIM;
  * out/tracking.png: the four panels of `armctl plot`, each drawn;
  * a clean shutdown (exit 0, every process stopped) in well under a minute."""
import os
import pathlib
import re
import subprocess
import sys
import time

import numpy as np
import pytest
from PIL import Image

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))


@pytest.fixture(scope="module", params=["open", "keyed"])
def demo(request, tmp_path_factory):
    """The demo as make demo runs it, and again with every process keyed (issue 21:
    armsim, armctld and the client authenticate; the markers on SIM are signed)."""
    out = tmp_path_factory.mktemp("demo")
    env = dict(os.environ, ARMCTL_BUILD=str(BUILD))
    env.pop("LCM_DEFAULT_URL", None)
    key = []
    if request.param == "keyed":
        from armctl import auth
        auth.keygen(str(out / "key"))
        key = ["--key", str(out / "key")]
    t0 = time.monotonic()
    p = subprocess.run([str(REPO / "tests" / "netns-run"), sys.executable, "-m", "armctl.demo", "--out", str(out)]
                       + key, capture_output=True, text=True, timeout=120, env=env, cwd=str(REPO))
    return p, out, time.monotonic() - t0


def test_demo_runs_clean_and_fast(demo):
    p, out, wall = demo
    assert p.returncode == 0, p.stdout + p.stderr
    assert re.search(r"^demo: ok in [0-9.]+ s wall$", p.stdout, re.M), p.stdout
    assert wall < 60, wall
    assert "markers drawn" in p.stdout
    assert "exited" not in p.stdout, p.stdout   # every process stopped with exit 0


def test_demo_targets_within_tolerance(demo):
    p, _, _ = demo
    rows = re.findall(r"^target (\d): arrival ([0-9.]+) s  final position error ([0-9.]+) mm  "
                      r"orientation error ([0-9.]+) rad  max deviation from straight line ([0-9.]+) mm  "
                      r"\((\d+) states\)$", p.stdout, re.M)
    assert [r[0] for r in rows] == ["1", "2", "3"], p.stdout
    for _, arrival, ep, eo, dev, n in rows:
        # each path is ~0.25 m at 0.3 m/s with gaussian ramps (about 1.5 s planned)
        assert 0.8 < float(arrival) < 5.0
        assert float(ep) <= 1.0 and float(eo) <= 0.01
        assert 0.0 < float(dev) < 20.0
        # the states of the path logged and measured: ~1 per ms of the arrival time when
        # lcm-logger keeps up; a loaded machine makes it drop some (udpm, 10 kHz STATE)
        assert 100 < int(n) <= float(arrival) * 1000 + 2


def test_demo_png_shows_arm_and_markers(demo):
    _, out, _ = demo
    img = np.asarray(Image.open(out / "demo.png").convert("RGB")).astype(int)
    assert img.shape == (480, 640, 3) and img.std() > 20
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    red = (r > 150) & (g < 90) & (b < 90)
    green = (g > 120) & (r < 90) & (b < 90)
    blue = (b > 150) & (r < 90) & (g < 140)
    assert red.sum() > 50 and green.sum() > 50 and blue.sum() > 300, (red.sum(), green.sum(), blue.sum())


def test_tracking_png_has_four_panels(demo):
    _, out, _ = demo
    img = np.asarray(Image.open(out / "tracking.png").convert("RGB")).astype(int)
    assert img.shape == (960, 800, 3)
    coloured = (np.abs(img[..., 0] - img[..., 2]) > 60) | (np.abs(img[..., 1] - img[..., 2]) > 60)
    assert all(int(band.sum()) > 1000 for band in np.array_split(coloured, 4, axis=0))
    assert (out / "demo.lcmlog").stat().st_size > 100000
