"""Every tools/examples/pygame example (issue 17's list: abr_control's PyGame
examples without dynamics adaptation or IK) runs headless through armctld in
the private namespace, meets its bound, and leaves a PNG that shows the arm
where the example left it (pixels), with the planned path or the obstacle
where it has one."""
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from armctl import arms

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))
EXAMPLES = REPO / "tools" / "examples" / "pygame"

# name -> the test's own bound on final_error (m; force_osc_g: rad), and checks of the rest
ISSUE = {
    "avoid_obstacles": 5e-3,
    "force_osc_g": 1e-2,
    "force_osc_xy": 1e-3,
    "force_osc_xy_avoid_joint_limits": 1e-3,
    "force_osc_xy_integrated_error": 1e-3,
    "force_osc_xyg": 1e-3,
    "force_osc_xy_linear_position_linear_velocity": 1e-3,
    "force_osc_xy_linear_position_gaussian_velocity": 1e-3,
    "force_osc_xy_ellipse_position_linear_velocity": 1e-3,
    "force_sliding_xy": 1e-3,
}
EXTRA = {
    "avoid_obstacles": lambda o: min(o["closest_link_to_centre_m"]) > 0.15,
    "force_osc_xy_avoid_joint_limits": lambda o: o["max_beyond_limits_rad"] <= 0.02,
    "force_osc_xy_integrated_error": lambda o: o["error_without_ki_m"] >= 5e-3,
    "force_osc_xyg": lambda o: max(o["gamma_errors_rad"]) < 1e-2,
}
for _n in ISSUE:
    if "_position_" in _n:
        EXTRA[_n] = lambda o: o["max_deviation_m"] <= 0.02


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    out = tmp_path_factory.mktemp("examples")
    env = dict(os.environ, ARMCTL_BUILD=str(BUILD))
    env.pop("LCM_DEFAULT_URL", None)
    p = subprocess.run([str(REPO / "tests" / "netns-run"), sys.executable,
                        str(REPO / "tests" / "pygame" / "examples.py"), str(out), "3"],
                       capture_output=True, text=True, timeout=240, env=env, cwd=str(REPO))
    assert p.returncode == 0 and p.stdout.strip(), p.stderr[-2000:]
    r = json.loads(p.stdout.strip().splitlines()[-1])
    print("examples:", json.dumps({k: {x: v.get(x) for x in ("final_error", "unit", "sim_s", "wall_s")}
                                   for k, v in r.items()}))
    return r


def test_every_listed_example_is_there():
    have = {p.stem for p in EXAMPLES.glob("*.py") if not p.name.startswith("_")}
    assert have == set(ISSUE), (sorted(have - set(ISSUE)), sorted(set(ISSUE) - have))
    for n in ISSUE:
        assert (EXAMPLES / f"{n}.conf").is_file(), n


@pytest.mark.parametrize("name", sorted(ISSUE))
def test_example(results, name):
    import pygame
    from armctl_pygame.viewer import BG, EE, LINK, OBST, PATH, TARGET, View
    o = results[name]
    assert "error" not in o and o["rc"] == [0, 0] and o["exit"] == 0, o
    assert o["final_error"] <= ISSUE[name], o
    assert EXTRA.get(name, lambda o: True)(o), o
    # the PNG: the arm at the final q, drawn as the viewer maps it
    img = pygame.image.load(o["png"])
    conf = (EXAMPLES / f"{name}.conf").read_text()
    arm = arms.load(str(EXAMPLES / "threejoint_limited.xml") if "threejoint_limited" in conf else "threejoint")
    v = View(arm, "xy")
    q = np.array(o["q"])
    px = lambda p: tuple(img.get_at(v.px(p)))[:3]
    assert px(arm.Tx("EE", q)) == EE, o
    for a, b in (("joint0:anchor", "joint1:anchor"), ("joint1:anchor", "joint2:anchor"), ("joint2:anchor", "EE")):
        assert px(0.5 * (arm.Tx(a, q) + arm.Tx(b, q))) == LINK, (a, b)
    assert tuple(img.get_at((5, 630)))[:3] == BG
    pixels = pygame.surfarray.array3d(img).reshape(-1, 3)
    if "_position_" in name:   # the planned path: a curve of grey pixels
        assert np.sum(np.all(pixels == PATH, axis=1)) > 150, name
    if name == "force_osc_g":   # the target angle: a short line out of the hand, along gamma
        ex, ey = v.px(arm.Tx("EE", q))
        g = o["target_gamma"]
        assert tuple(img.get_at((round(ex + 20 * np.cos(g)), round(ey - 20 * np.sin(g)))))[:3] == TARGET
    if name == "avoid_obstacles":
        assert px(np.array(o["obstacle"][:3])) == OBST
