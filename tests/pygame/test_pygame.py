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


# demo_vertical2 for euler: gravity, joint damping and torque clamping all in
# play; threejoint for RK4 (no gravity in its plane: an upright demo_vertical2
# is unstable, and RK4 and MuJoCo's Euler part by their truncation error)
@pytest.mark.parametrize("arm,integ,tol", [("demo_vertical2", "euler", 1e-8), ("threejoint", "rk4", 1e-4)])
def test_plant_follows_armsim(arm, integ, tol):
    """Same seeded torque sequence (with a step past the torque limit) for 2 s:
    euler x1 is MuJoCo's integrator to rounding, RK4 within its truncation error."""
    p, out = netns(REPO / "tests" / "pygame" / "vs_armsim.py", arm, integ, 1)
    assert "error" not in out and out["steps"] == 2000, out
    assert out["max_tau_over_limit"] > 1.1, out       # clamping was exercised
    assert out["moved_rad"] > 0.05, out               # the arm really moved
    assert out["max_dq_rad"] <= tol, out


def run(plant, steps, tau):
    for _ in range(steps):
        plant.step(tau(plant))
    return plant


def test_energy_conserved_rk4():
    """tau = 0, no gravity in the arm's plane (twojoint): kinetic energy drifts <= 1e-6 over 10 s."""
    arm = arms.load("twojoint")
    assert np.allclose(arm.g(arm.q_rest), 0) and np.allclose(arm.g(arm.q_rest + 0.7), 0)
    p = Plant(arm, integrator="rk4")
    p.reset(dq=np.ones(arm.ndof))
    e0 = p.energy()
    zero = np.zeros(arm.ndof)
    drift = 0.0
    for _ in range(10):
        run(p, 1000, lambda pl: zero)
        drift = max(drift, abs(p.energy() - e0) / e0)
    assert drift <= 1e-6, drift
    assert np.max(np.abs(p.q - arm.q_rest)) > 1.0   # it moved


@pytest.mark.parametrize("name", ["onejoint", "demo_vertical2"])
def test_gravity_compensation_holds_and_zero_torque_falls(name):
    """From 0.3 rad off the rest pose (onejoint rests upright, where g = 0):
    tau = g(q) holds it within 1e-6 rad for 10 s; tau = 0 lets it fall."""
    arm = arms.load(name)
    q0 = arm.q_rest + 0.3
    p = Plant(arm)
    p.reset(q=q0)
    run(p, 10000, lambda pl: arm.g(pl.q))
    assert np.max(np.abs(p.q - q0)) <= 1e-6, p.q - q0
    f = Plant(arm)
    f.reset(q=q0)
    run(f, 1000, lambda pl: np.zeros(arm.ndof))
    assert np.max(np.abs(f.q - q0)) > 0.05, f.q - q0   # it falls


def test_bad_arguments_are_one_line_errors():
    for args, want in ((["--plant", "nosuch_arm"], "--plant nosuch_arm"),
                       (["--plant", "onejoint", "--substeps", "0"], "--substeps"),
                       (["--plant", "onejoint", "--integrator", "verlet"], "--integrator")):
        p = subprocess.run([sys.executable, "-m", "armctl_pygame.main"] + args, capture_output=True,
                           text=True, timeout=60, env=dict(os.environ, ARMCTL_BUILD=str(BUILD)))
        assert p.returncode != 0 and want in p.stderr and "Traceback" not in p.stderr, (args, p.stderr)


def test_click_in_viewer_reaches_and_snapshot_shows_it(tmp_path):
    """A click injected into pygame's event queue (headless) becomes a TARGET
    through armctl.client; the threejoint arm reaches it within 1 mm; the frame
    written afterwards shows the end effector and the target cross there."""
    import pygame
    from armctl_pygame.viewer import EE, LINK, TARGET, View
    png = tmp_path / "reach.png"
    p, out = netns(REPO / "tests" / "pygame" / "reach.py", "threejoint", 1.5, 1.5, "--viewer-click",
                   "--snapshot", png)
    assert out["reached"] and out["rc"] == [0, 0], out
    assert out["target_dof"] == [True, True, False, False, False, False], out
    assert np.linalg.norm(np.array(out["target"]) - 1.5) < 0.05, out   # the clicked pixel's point
    img = pygame.image.load(str(png))
    arm = arms.load("threejoint")
    v = View(arm, "xy")
    q = np.array(out["q"])
    tx, ty = v.px(np.r_[out["target"], 0.0])
    ex, ey = v.px(arm.Tx("EE", q))
    assert abs(ex - tx) <= 1 and abs(ey - ty) <= 1, ((ex, ey), (tx, ty))
    assert tuple(img.get_at((ex, ey)))[:3] == EE
    # the cross's arms stick out of the EE dot
    assert any(tuple(img.get_at((tx + d, ty + d)))[:3] == TARGET for d in (7, 8)), [
        tuple(img.get_at((tx + d, ty + d))) for d in range(9)]
    # a link: the middle of the last link is drawn
    mid = v.px(0.5 * (arm.Tx("joint2:anchor", q) + arm.Tx("EE", q)))
    assert tuple(img.get_at(mid))[:3] == LINK
    # and the background far from the arm
    assert tuple(img.get_at((5, 630)))[:3] == (255, 255, 255)


def test_realtime_rate_while_viewer_draws():
    """Realtime, 10 s, the viewer drawing in its own process: >= 99 % of the
    1 kHz STATEs published (from STATE seq), the viewer at >= 20 fps (both
    printed: pytest -s)."""
    p, out = netns(REPO / "tests" / "pygame" / "realtime.py", "threejoint", 10, "--sched-fifo", 10, timeout=90)
    print("realtime:", out)   # the measured rate and frame rate, for the log (pytest -s)
    assert "error" not in out, out
    # The viewer runs in its own process: a plant it blocked would publish at
    # about its 30 fps (3 %). The plant runs under SCHED_FIFO 10 (--sched-fifo,
    # as armctld's; the viewer stays SCHED_OTHER): without it, niced under
    # load 3-5 on the 2 shared CPUs, it published 87 % (starved for > 100 ms
    # it restarts its deadlines, as armsim does); with it 100 %, niced too.
    assert out["published_fraction"] >= 0.99, out
    assert out["received_fraction"] >= 0.95, out
    assert out["viewer_fps"] is not None and out["viewer_fps"] >= 20, out
    assert out["rc"] == 0, out


def test_viewer_input_and_record(tmp_path):
    """Events posted into pygame's event queue, through the real daemon: a
    click is a TARGET [x y]; the left arrow the same point with gamma 0.1
    (ctrlr_dof x y g); shift+click an OBSTACLES message with an obstacle there,
    which INFO then carries and the next frame draws; space stops (STATUS
    STOPPED) and space resumes (RUNNING). --record wrote every frame, numbered
    in order, the arm moving between the first and the last."""
    import pygame
    from armctl_pygame.viewer import EE, LINK, OBST
    rec = tmp_path / "rec"
    p, out = netns(REPO / "tests" / "pygame" / "viewer_input.py", rec)
    assert "error" not in out and out["rc"] == [0, 0], out
    assert out["click"]["ctrlr_dof"] == [True, True, False, False, False, False], out
    assert np.allclose(out["click"]["position"][:2], 1.5, atol=0.02), out   # the clicked pixel's point
    assert out["arrow"]["ctrlr_dof"] == [True, True, False, False, False, True], out
    assert out["arrow"]["position"] == out["click"]["position"], out
    assert abs(out["arrow"]["gamma"] - 0.1) < 1e-9, out
    assert out["obstacles"]["n"] == 1 and np.allclose(out["obstacles"]["center"], [-1.5, 1.0, 0.0], atol=0.02), out
    assert out["targets_after_shift_click"] == 2, out   # a shift+click is not a TARGET
    assert tuple(out["obstacle_pixel"]) == OBST, out
    assert out["space"] == [out["control_ops"]["stop"], out["control_ops"]["resume"]], out
    files = sorted(rec.iterdir())
    assert [f.name for f in files] == [f"frame{i:06d}.png" for i in range(1, out["frames"] + 1)], files
    assert len(files) >= 10, files
    mtimes = [f.stat().st_mtime_ns for f in files]
    assert mtimes == sorted(mtimes)
    imgs = [pygame.surfarray.array3d(pygame.image.load(str(f))) for f in files]
    # (a frame drawn before the first STATE says "waiting for STATE" and has no arm)
    arm_drawn = [i for i, img in enumerate(imgs)
                 if np.sum(np.all(img == LINK, axis=-1)) > 200 and np.sum(np.all(img == EE, axis=-1)) > 20]
    assert len(arm_drawn) >= 5 and arm_drawn == list(range(arm_drawn[0], len(imgs))), arm_drawn
    first, last = imgs[arm_drawn[0]], imgs[-1]
    # the arm moved: its link pixels differ
    assert np.sum(np.all(first == LINK, axis=-1) != np.all(last == LINK, axis=-1)) > 200


def test_view_only_watches_armsim_ur5(tmp_path):
    """--view-only --plant ur5 --plane xz draws armsim's UR5 from its STATE
    (armsim lockstep without a daemon: it holds its start pose)."""
    import pygame
    from armctl_pygame.viewer import EE, LINK, View
    png = tmp_path / "ur5.png"
    p, out = netns(REPO / "tests" / "pygame" / "view_only.py", png)
    assert out["viewer_rc"] == 0 and out["sim_rc"] == 0 and out["q"], out
    arm = arms.load("ur5")
    v = View(arm, "xz")
    img = pygame.image.load(str(png))
    q = np.array(out["q"])
    assert tuple(img.get_at(v.px(arm.Tx("EE", q))))[:3] == EE
    # the upper arm (shoulder to elbow, 0.425 m along x at this pose) is a link
    mid = 0.5 * (arm.Tx("joint1:anchor", q) + arm.Tx("joint2:anchor", q))
    assert tuple(img.get_at(v.px(mid)))[:3] == LINK
    assert np.sum(np.all(pygame.surfarray.array3d(img) == LINK, axis=-1)) > 500


def test_real_window_under_xvfb(tmp_path):
    """Xvfb, SDL's x11 driver, a real window: `xwd -root` shows the arm (EE
    and every link's middle by pixels, inside the 640 x 640 window)."""
    from armctl_pygame.viewer import SIZE
    grab = tmp_path / "grab.png"
    p, out = netns(REPO / "tests" / "pygame" / "xwindow.py", grab)
    assert "error" not in out and out["plant_rc"] == 0, out
    assert "SDL video driver x11" in out["plant_stderr"], out
    assert out["window"][2:] == list(SIZE), out
    assert out["pixels"]["EE"] == out["want"]["EE"], out
    for k, c in out["pixels"].items():
        if k != "EE":
            assert c == out["want"]["LINK"], (k, out)
    assert grab.is_file()


def test_osc_terms_into_matches_osc_terms():
    """The plant's unchecked Arm.osc_terms_into writes exactly what osc_terms returns."""
    arm = arms.load("threejoint")
    n = arm.ndof
    rng = np.random.default_rng(5)
    bufs = [np.zeros(16), np.zeros(6 * n), np.zeros(n * n), np.zeros(n), np.zeros(n)]
    for _ in range(5):
        q, dq = rng.uniform(-3, 3, n), rng.uniform(-2, 2, n)
        arm.osc_terms_into(arm.frame_id("EE"), q, dq, *bufs)
        for got, want in zip(bufs, arm.osc_terms("EE", q, dq)):
            assert np.array_equal(got, want.ravel())


def test_external_force_is_the_potentials_gradient():
    """--external-force F on every link's COM: tau = sum J_com^T F equals the
    finite-difference gradient of the work sum F . p_com(q) (central, h 1e-6)."""
    arm = arms.load("threejoint")
    F = np.array([0.3, -2.0, 0.7])
    p = Plant(arm, external_force=F)
    coms = [f for f, k in zip(arm.frames, arm.frame_kinds) if k == "com"]
    assert len(coms) == 3
    work = lambda q: sum(F @ arm.Tx(c, q) for c in coms)
    q = np.array([0.4, -1.1, 2.0])
    h = 1e-6
    fd = np.array([(work(q + h * e) - work(q - h * e)) / (2 * h) for e in np.eye(3)])
    assert np.allclose(p.external_torque(q), fd, atol=1e-8), (p.external_torque(q), fd)
    assert np.abs(fd).max() > 1.0
    # and it moves the arm: from rest with zero motor torque, against a plant without it
    a, b = Plant(arm, external_force=F), Plant(arm)
    for _ in range(200):
        a.step(np.zeros(3))
        b.step(np.zeros(3))
    assert np.allclose(b.q, arm.q_rest) and np.abs(a.q - arm.q_rest).max() > 1e-3
    assert np.array_equal(a.tau_applied, np.zeros(3))   # STATE's tau is the motors' only


@pytest.mark.parametrize("kind", ["linear", "ellipse", "points"])
def test_viewer_replans_the_path_the_client_requested(kind):
    """pathview.plan on the path_request_t armctl.client builds (from where the
    hand is) gives the client's own plan row for row: the viewer draws the
    daemon's path (same C planner, same request)."""
    import types
    from armctl import client
    from armctl.path_planners import position_profiles as pp, velocity_profiles as vp
    from armctl_pygame.pathview import plan
    arm = arms.load("threejoint")
    q = np.array([0.3, 1.0, 0.5])
    here = arm.Tx("EE", q)
    fake = types.SimpleNamespace(frame_id=lambda name, timeout: -1,
                                 _baseline=lambda timeout: (None, None, types.SimpleNamespace(x=here)))
    # (FromPoints: 3 points, so y is 3 x 3, the case where rows and points can be mixed up)
    pos = {"linear": pp.Linear, "ellipse": lambda: pp.Ellipse(horz_stretch=0.5, plane="xy"),
           "points": lambda: pp.FromPoints([0, 0.3, 1], [[0, 0.5, 1], [0, 0.1, 1], [0, 0.0, 1]])}[kind]()
    r, want = client.Client.path_request(fake, [1.0, 2.5, 0.0], 1.0, pos, vp.Gaussian(dt=0.001, acceleration=2.0),
                                         ctrlr_dof="xy")
    assert r.start_from_current
    r = msgs_roundtrip(r)
    got = plan(r, arm, q)
    assert got.shape == want.position_path.shape and np.array_equal(got, want.position_path)


def msgs_roundtrip(r):
    from armctl import msgs
    return msgs.decode(msgs.path_request_t, r.encode())


def keyfile(path):
    """A fresh 32-byte key file, mode 600 (armctl.auth's keygen)."""
    from armctl import auth
    auth.keygen(str(path))
    return path


def test_keyed_plant_applies_only_signed_commands(tmp_path):
    """With --key (issue 21) the plant's STATEs carry the key's MAC; unsigned, wrongly
    signed and replayed COMMANDs are rejected and counted exactly (rejected_auth),
    never applied; signed ones are (tests/pygame/auth.py says the phases)."""
    p, out = netns(REPO / "tests" / "pygame" / "auth.py", keyfile(tmp_path / "key"), keyfile(tmp_path / "other"))
    bad = [c for c in out["checks"] if not c[1]]
    assert not bad and p.returncode == 0, bad


def test_keyed_click_reaches_through_armctld(tmp_path):
    """Everyone keyed (plant, viewer, armctld, client): the viewer's click TARGET is
    signed by its client, the daemon accepts it, the arm reaches within 1 mm."""
    png = tmp_path / "keyed.png"
    p, out = netns(REPO / "tests" / "pygame" / "reach.py", "threejoint", 1.5, 1.5, "--viewer-click",
                   "--snapshot", png, "--key", keyfile(tmp_path / "key"), timeout=90)
    assert p.returncode == 0 and out["reached"], out
    assert out["error_m"] < 1e-3
