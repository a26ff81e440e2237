"""armctl.path_planners against independent values: geometry of the line and
the ellipse, closed forms of the ramps, scipy rotations for orientation and
angular velocity, finite differences for velocity."""
import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.spatial.transform import Rotation

from armctl.path_planners import PathPlanner
from armctl.path_planners import position_profiles as pp
from armctl.path_planners import velocity_profiles as vp

DT = 1e-3


def gauss_mean(ns=3.0):
    """Integral over [0, 1] of abr_control's normalised Gaussian ramp (independent quadrature)."""
    e0 = math.exp(-0.5 * ns * ns)
    return quad(lambda u: (math.exp(-0.5 * ns * ns * (u - 1) ** 2) - e0) / (1 - e0), 0, 1,
                epsabs=1e-14)[0]


def pos_profiles():
    return {
        "linear": pp.Linear(),
        "sin": pp.SinCurve(axes=["x", "z"], cycles=[1, 1, 2]),
        "ellipse": pp.Ellipse(horz_stretch=0.4, plane="yz"),
        "points": pp.FromPoints([0, 0.3, 0.7, 1], [[0, 0.5, 0.2, 1], [0, 0.1, 0.8, 1], [0, 0.3, 0.6, 1]]),
        "callback": pp.Callback(lambda t: [t * t, t, math.sin(t * math.pi / 2)], n_sample_points=200),
    }


def speeds(path):
    return np.linalg.norm(path[:, 3:6], axis=1)


def random_cases(n, seed):
    rng = np.random.default_rng(seed)
    names = list(pos_profiles())
    for i in range(n):
        start = rng.uniform(-0.6, 0.6, 3)
        target = start + rng.normal(size=3) * rng.choice([0.02, 0.3, 1.0])
        vmax = rng.uniform(0.2, 2.0)
        v0 = rng.choice([0.0, rng.uniform(0, vmax)])
        v1 = rng.choice([0.0, rng.uniform(0, vmax)])
        yield names[i % len(names)], i % 2 == 0, rng.uniform(0.5, 5.0), start, target, vmax, v0, v1


@pytest.mark.parametrize("case", list(random_cases(60, 1)), ids=lambda c: f"{c[0]}")
def test_random_reaches(case):
    name, gaussian, acc, start, target, vmax, v0, v1 = case
    vel = vp.Gaussian(dt=DT, acceleration=acc) if gaussian else vp.Linear(dt=DT, acceleration=acc)
    planner = PathPlanner(pos_profiles()[name], vel)
    try:
        path = planner.generate_path(start, target, vmax, start_velocity=v0, target_velocity=v1)
    except ValueError as e:
        # only a path too short to change speed between v0 and v1 may be refused
        assert "ERANGE" in str(e) and ("start_velocity" in str(e) or "target_velocity" in str(e))
        I = gauss_mean() if gaussian else 0.5
        lo, hi = sorted((v0, v1))
        need = (hi - lo) / acc * (lo + (hi - lo) * I)
        L = np.linalg.norm(target - start)
        assert need > L   # even the straight line is too short
        return
    sp = speeds(path)
    vc = planner.chosen_max_velocity
    assert sp.max() <= vmax + 1e-12
    assert vc <= vmax + 1e-15
    assert sp[0] == pytest.approx(v0, abs=1e-12)
    assert sp[-1] == pytest.approx(v1, abs=1e-12)
    assert np.abs(path[-1, :3] - target).max() <= 1e-12
    assert np.abs(path[0, :3] - start).max() <= 1e-12
    assert planner.n_timesteps == len(path)
    assert planner.time_to_converge == pytest.approx(planner.times[-1], abs=0)
    assert np.all(np.diff(planner.times) > 0) and np.diff(planner.times).max() <= DT * (1 + 1e-9)

    # the ramps take T = dv/a: speed reaches the cruise speed at (vc - v0)/a ...
    T_up, T_down = (vc - v0) / acc, (vc - v1) / acc
    for t in (0.25 * T_up, 0.5 * T_up, 0.9 * T_up):
        if T_up > 0:
            assert np.linalg.norm(planner.sample(t)[3:6]) < vc
    # exactly at T_up the speed is the cruise speed, and again at T_total - T_down
    assert np.linalg.norm(planner.sample(T_up)[3:6]) == pytest.approx(vc, abs=1e-12)
    assert np.linalg.norm(planner.sample(planner.time_to_converge - T_down)[3:6]) == pytest.approx(vc, abs=1e-12)
    if planner.time_to_converge - T_down - T_up > 1e-9:
        mid = planner.sample(T_up + 0.5 * (planner.time_to_converge - T_down - T_up))
        assert np.linalg.norm(mid[3:6]) == pytest.approx(vc, abs=1e-12)
    # ... and leaves it (vc - v1)/a before the end
    if T_down > 0:
        t_end = planner.time_to_converge
        assert np.linalg.norm(planner.sample(t_end - 0.1 * T_down)[3:6]) < vc
    # the cruise speed is the largest one that fits: either max or the ramps fill the path
    # (path length = the integral of the speed; at least the straight distance)
    seg = np.sum(0.5 * (sp[1:] + sp[:-1]) * np.diff(planner.times))
    assert seg >= np.linalg.norm(target - start) * (1 - 1e-4)
    I = gauss_mean() if gaussian else 0.5
    ramps = T_up * (v0 + (vc - v0) * I) + T_down * (v1 + (vc - v1) * I)
    if vc < vmax - 1e-12:
        assert ramps == pytest.approx(seg, rel=1e-4)
    else:
        assert ramps <= seg * (1 + 1e-4)
    # velocity is the analytic path velocity: it integrates to the displacement
    disp = np.sum(0.5 * (path[1:, 3:6] + path[:-1, 3:6]) * np.diff(planner.times)[:, None], axis=0)
    assert np.abs(disp - (target - start)).max() <= 2e-3 * max(1.0, np.linalg.norm(target - start))


@pytest.mark.parametrize("seed", range(8))
def test_linear_stays_on_line(seed):
    rng = np.random.default_rng(100 + seed)
    start, target = rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3)
    planner = PathPlanner(pp.Linear(), vp.Gaussian(dt=DT, acceleration=2))
    path = planner.generate_path(start, target, 1.0, start_velocity=0.1 * seed / 8)
    n = (target - start) / np.linalg.norm(target - start)
    rel = path[:, :3] - start
    perp = rel - np.outer(rel @ n, n)
    assert np.abs(perp).max() <= 1e-12
    # velocity along the line direction
    assert np.abs(path[:, 3:6] - np.outer(speeds(path), n)).max() <= 1e-12
    # and progress is monotonic
    assert np.all(np.diff(rel @ n) >= -1e-15)


@pytest.mark.parametrize("b,plane", [(0.5, "xy"), (-0.3, "yz"), (1.0, "xz")])
def test_ellipse_bulge(b, plane):
    rng = np.random.default_rng(7)
    start = rng.uniform(-0.5, 0.5, 3)
    target = start + np.array([0.3, -0.4, 0.25])
    dist = np.linalg.norm(target - start)
    planner = PathPlanner(pp.Ellipse(horz_stretch=b, plane=plane, n_sample_points=2000),
                          vp.Linear(dt=DT, acceleration=1))
    path = planner.generate_path(start, target, 0.5)
    n = (target - start) / dist
    rel = path[:, :3] - start
    perp = np.linalg.norm(rel - np.outer(rel @ n, n), axis=1)
    # the shape offset is (-y, y, 0) with y = b sqrt(1 - (t - .5)^2/.25): |offset| = sqrt2 |b|
    assert perp.max() == pytest.approx(abs(b) * math.sqrt(2.0 / 3.0) * dist, rel=1e-5)
    assert speeds(path).max() <= 0.5 + 1e-12


def test_reference_profiles():
    ell = pp.Ellipse(horz_stretch=0.5, plane="xy")
    assert ell.step(0.25) == pytest.approx([-0.1830127, 0.6830127, 0.25], abs=1e-7)
    cycles = [2, 1, 1]
    sc = pp.SinCurve(axes=["x"], cycles=cycles)
    assert cycles == [2, 1, 1]   # not mutated (abr_control remaps in place)
    assert sc.step(0.5) == pytest.approx([math.sin(5 * 0.5 * math.pi / 2), 0.5, 0.5], abs=1e-15)
    assert pp.Linear().step(0.3) == pytest.approx([0.3] * 3)
    # y is 3 x N (rows x, y, z), as abr_control
    fp = pp.FromPoints([0, 0.5, 1], np.array([[0, 0.2, 1], [0, 0.8, 1], [0, 0.4, 1]]))
    assert fp.step(0.25) == pytest.approx([0.1, 0.4, 0.2], abs=1e-15)
    assert pp.Linear().step(np.linspace(0, 1, 5)).shape == (5, 3)


def test_gaussian_ramp_reference():
    ramp = vp.Gaussian(dt=0.001, acceleration=1).generate(0, 1)
    assert len(ramp) == 1000
    assert ramp.sum() * 0.001 == pytest.approx(0.41018, abs=1e-5)   # abr_control's closed form
    assert ramp[0] == 0 and ramp[-1] == pytest.approx(1, abs=1e-15)
    assert np.all(np.diff(ramp) >= 0)
    # peak acceleration 1.84 a for n_sigma = 3
    assert np.diff(ramp).max() / 0.001 == pytest.approx(1.84, abs=0.01)


def test_linear_ramp_reference():
    ramp = vp.Linear(dt=0.001, acceleration=1).generate(0, 1)
    assert len(ramp) == 1000
    # the discrete sum differs from 1/2 by O(dt); linspace's symmetry makes it exact here
    assert ramp.sum() * 0.001 == pytest.approx(0.5, abs=1e-3)
    assert np.diff(ramp) == pytest.approx(np.full(999, 1 / 999), abs=1e-15)


def test_ramp_edges():
    g = vp.Gaussian(dt=0.001, acceleration=2)
    assert len(g.generate(0.4, 0.4)) == 0   # zero-length, no division by zero
    down = g.generate(1.0, 0.2)
    up = g.generate(0.2, 1.0)
    assert len(down) == len(up) == 400
    assert down == pytest.approx(up[::-1], abs=1e-15)   # falling = mirror of rising
    assert g.ramp_time(0.2, 1.0) == pytest.approx(0.4, abs=1e-15)
    assert g.ramp_distance(0.2, 1.0) == pytest.approx(0.4 * (0.2 + 0.8 * gauss_mean()), abs=1e-12)


@pytest.mark.parametrize("profile", ["linear", "sin", "ellipse"])
def test_antiparallel_direction(profile):
    start = np.array([0.2, 0.3, 0.4])
    for d in ([-1, -1, -1], [-1, -1, -1 + 1e-9], [-1 + 1e-3, -1, -1], [-1, -1, -0.97]):
        target = start + 0.5 * np.array(d, dtype=float)
        planner = PathPlanner(pos_profiles()[profile], vp.Gaussian(dt=DT, acceleration=1))
        path = planner.generate_path(start, target, 1.0)
        assert np.all(np.isfinite(path))
        assert np.abs(path[-1, :3] - target).max() <= 1e-12
        assert speeds(path).max() <= 1.0 + 1e-12
        if profile == "linear":
            n = (target - start) / np.linalg.norm(target - start)
            rel = path[:, :3] - start
            assert np.abs(rel - np.outer(rel @ n, n)).max() <= 1e-12
        if profile == "ellipse":   # the shape keeps its size under the flipped alignment
            n = (target - start) / np.linalg.norm(target - start)
            rel = path[:, :3] - start
            bulge = np.linalg.norm(rel - np.outer(rel @ n, n), axis=1).max()
            assert bulge == pytest.approx(0.4 * math.sqrt(2 / 3) * np.linalg.norm(target - start),
                                          rel=1e-4)


def rot_euler(path, axes="rxyz"):
    seq = axes[1:].upper() if axes[0] == "r" else axes[1:]
    return Rotation.from_euler(seq, path[:, 6:9])


@pytest.mark.parametrize("axes", ["rxyz", "sxyz", "rzyx", "szxz"])
def test_orientation_straight_reach(axes):
    rng = np.random.default_rng(len(axes) + ord(axes[1]))
    q0 = Rotation.random(random_state=3).as_euler(axes[1:].upper() if axes[0] == "r" else axes[1:])
    q1 = Rotation.random(random_state=4).as_euler(axes[1:].upper() if axes[0] == "r" else axes[1:])
    planner = PathPlanner(pp.Linear(), vp.Gaussian(dt=DT, acceleration=1), axes=axes)
    start, target = rng.uniform(-0.5, 0.5, 3), rng.uniform(-0.5, 0.5, 3)
    path = planner.generate_path(start, target, 0.8, start_orientation=q0, target_orientation=q1)
    assert path.shape[1] == 12
    R = rot_euler(path, axes)
    seq = axes[1:].upper() if axes[0] == "r" else axes[1:]
    R0, R1 = Rotation.from_euler(seq, q0), Rotation.from_euler(seq, q1)
    assert (R[0] * R0.inv()).magnitude() <= 1e-12
    assert (R[-1] * R1.inv()).magnitude() <= 1e-12
    ang = (R * R1.inv()).magnitude()
    assert np.all(np.diff(ang) <= 1e-12)   # monotonically closer to the target
    # omega (world frame) against finite differences of the orientation path:
    # the rotation between rows over dt equals omega's Simpson mean over the step
    t = planner.times
    dR = (R[1:] * R[:-1].inv()).as_rotvec() / np.diff(t)[:, None]
    w_half = np.array([planner.sample(0.5 * (t[i] + t[i + 1]))[9:12] for i in range(len(t) - 1)])
    w_mean = (path[1:, 9:12] + 4 * w_half + path[:-1, 9:12]) / 6
    assert np.abs(dR - w_mean).max() <= 1e-7   # Simpson; O(dt^3) where v'' jumps
    # and integrates to the whole rotation
    total = np.sum(w_mean * np.diff(t)[:, None], axis=0)
    assert total == pytest.approx((R1 * R0.inv()).as_rotvec(), abs=1e-6)


def test_euler_rates_option():
    planner = PathPlanner(pp.Linear(), vp.Linear(dt=DT, acceleration=1), angular_velocity="euler_rates")
    path = planner.generate_path([0, 0, 0], [0.3, 0, 0], 0.5, start_orientation=[0.1, 0.2, 0.3],
                                 target_orientation=[0.5, -0.4, 1.0])
    fd = np.gradient(path[:, 6:9], planner.times, axis=0)
    assert np.abs(fd[1:-1] - path[1:-1, 9:12]).max() <= 1e-3
    omega = PathPlanner(pp.Linear(), vp.Linear(dt=DT, acceleration=1)).generate_path(
        [0, 0, 0], [0.3, 0, 0], 0.5, start_orientation=[0.1, 0.2, 0.3],
        target_orientation=[0.5, -0.4, 1.0])
    assert np.abs(omega[:, 9:12] - path[:, 9:12]).max() > 1e-2   # they are different things


def test_quaternion_input_and_slerp_edges():
    planner = PathPlanner(pp.Linear(), vp.Gaussian(dt=DT, acceleration=1))
    q = Rotation.from_euler("XYZ", [0.3, -0.2, 0.9]).as_quat()   # scipy: x y z w
    qw = np.array([q[3], q[0], q[1], q[2]])
    # same orientation at both ends, and its antipode: no rotation, omega = 0
    for q1 in (qw, -qw):
        path = planner.generate_path([0, 0, 0], [0.2, 0.1, 0], 0.5, start_orientation=qw,
                                     target_orientation=q1)
        assert np.abs(path[:, 9:12]).max() <= 1e-12
        assert np.abs(path[:, 6:9] - [0.3, -0.2, 0.9]).max() <= 1e-12
    # nearly equal orientations
    q2 = Rotation.from_euler("XYZ", [0.3, -0.2, 0.9 + 1e-9]).as_quat()
    path = planner.generate_path([0, 0, 0], [0.2, 0.1, 0], 0.5, start_orientation=qw,
                                 target_orientation=[q2[3], q2[0], q2[1], q2[2]])
    assert np.abs(path[:, 9:12]).max() <= 1e-8
    # a half turn: ends at the target, omega constant in direction
    path = planner.generate_path([0, 0, 0], [0.2, 0.1, 0], 0.5, start_orientation=[1, 0, 0, 0],
                                 target_orientation=[0, 0, 0, 1])
    R = rot_euler(path)
    assert (R[-1] * Rotation.from_quat([0, 0, 1, 0]).inv()).magnitude() <= 1e-12
    w = path[:, 9:12]
    assert np.abs(w[:, :2]).max() <= 1e-15 and np.all(w[:, 2] >= 0)
    total = np.sum(0.5 * (w[1:, 2] + w[:-1, 2]) * np.diff(planner.times))
    assert total == pytest.approx(math.pi, abs=1e-6)
    # shortest arc: 350 degrees about z is a -10 degree turn
    path = planner.generate_path([0, 0, 0], [0.2, 0, 0], 0.5, start_orientation=[0, 0, 0],
                                 target_orientation=[0, 0, math.radians(350)])
    total = np.sum(0.5 * (path[1:, 11] + path[:-1, 11]) * np.diff(planner.times))
    assert total == pytest.approx(-math.radians(10), abs=1e-6)
    qe = planner.sample_quaternion(planner.time_to_converge)
    Re = Rotation.from_quat(qe[[1, 2, 3, 0]])
    assert (Re * Rotation.from_euler("z", 350, degrees=True).inv()).magnitude() <= 1e-12


def test_pure_reorientation():
    planner = PathPlanner(pp.Linear(), vp.Gaussian(dt=DT, acceleration=2))
    p = [0.1, 0.2, 0.3]
    path = planner.generate_path(p, p, 1.5, start_orientation=[0, 0, 0], target_orientation=[0.4, 0.5, -1.2])
    assert np.all(path[:, :3] == p) and np.all(path[:, 3:6] == 0)
    R = rot_euler(path)
    R1 = Rotation.from_euler("XYZ", [0.4, 0.5, -1.2])
    assert (R[-1] * R1.inv()).magnitude() <= 1e-12
    wn = np.linalg.norm(path[:, 9:12], axis=1)
    assert wn.max() <= 1.5 + 1e-12 and wn[0] == 0 and wn[-1] <= 1e-15
    theta = R1.magnitude()
    integ = np.sum(0.5 * (wn[1:] + wn[:-1]) * np.diff(planner.times))
    assert integ == pytest.approx(theta, abs=1e-6)
    # the schedule runs over the angle: T = angle / cruise + ramp time
    vc = planner.chosen_max_velocity
    I = gauss_mean()
    T = 2 * vc / 2 + (theta - 2 * (vc / 2) * vc * I) / vc
    assert planner.time_to_converge == pytest.approx(T, rel=1e-9)


def test_sample_matches_next():
    planner = PathPlanner(pp.SinCurve(axes=["y"], cycles=[1, 2, 1]), vp.Gaussian(dt=DT, acceleration=1.5))
    path = planner.generate_path([0, 0, 0], [0.4, 0.1, -0.2], 0.7, start_orientation=[0, 0, 0],
                                 target_orientation=[0.2, 0.1, 0.5], target_velocity=0.1)
    rows = np.array([planner.next() for _ in range(planner.n_timesteps + 3)])
    assert np.array_equal(rows[:planner.n_timesteps], path)
    assert np.array_equal(rows[-1], path[-1])   # holds the end
    for k in range(0, planner.n_timesteps, 37):
        assert np.array_equal(planner.sample(planner.times[k]), path[k])
    # between grid points: continuous, within speed * time of the neighbour
    for t in np.linspace(0, planner.time_to_converge, 53):
        k = np.searchsorted(planner.times, t, side="right") - 1
        row = planner.sample(t)
        assert np.linalg.norm(row[:3] - path[k, :3]) <= 0.7 * (t - planner.times[k]) + 1e-12
    assert np.array_equal(planner.sample(1e6), path[-1])
    # velocity agrees with a central difference of position, up to the kinks of
    # the 1000-point polyline (its tangent turns by ~1e-2 rad per shape sample)
    fd = np.gradient(path[:, :3], planner.times, axis=0)
    assert np.abs(fd[1:-2] - path[1:-2, 3:6]).max() <= 2e-2


def test_short_path_cruise_is_computed():
    # abr_control: 0.05 m, Linear(a=1), max 1 -> searched down to 0.2 m/s, end x = 0.0498
    planner = PathPlanner(pp.Linear(), vp.Linear(dt=DT, acceleration=1))
    path = planner.generate_path([0, 0, 0], [0.05, 0, 0], 1.0)
    assert planner.chosen_max_velocity == pytest.approx(math.sqrt(0.05), rel=1e-12)
    assert path[-1, 0] == 0.05
    # Gaussian, 0.539 m: abr_control picks 0.8; the exact answer is a bit higher
    planner = PathPlanner(pp.Linear(), vp.Gaussian(dt=DT, acceleration=1))
    planner.generate_path([0, 0, 0], [0.3, -0.2, 0.4], 1.0)
    L = math.sqrt(0.29)
    assert 2 * planner.chosen_max_velocity ** 2 * gauss_mean() == pytest.approx(L, rel=1e-12)
    assert 0.8 < planner.chosen_max_velocity < 0.9


def test_bad_input_named():
    lin, gau = pp.Linear(), vp.Gaussian()
    planner = PathPlanner(lin, gau)
    cases = [
        (dict(start_position=[0, 0, 0], target_position=[0, 0, 0], max_velocity=1), "target_position"),
        (dict(start_position=[0, 0, 0], target_position=[0, 0, 1e-12], max_velocity=1), "target_position"),
        (dict(start_position=[0, 0, 0], target_position=[1, 0, 0], max_velocity=0), "max_velocity"),
        (dict(start_position=[0, 0, 0], target_position=[1, 0, 0], max_velocity=-1), "max_velocity"),
        (dict(start_position=[0, 0, 0], target_position=[1, 0, 0], max_velocity=1, start_velocity=2), "start_velocity"),
        (dict(start_position=[0, 0, 0], target_position=[1, 0, 0], max_velocity=1, target_velocity=1.01), "target_velocity"),
        (dict(start_position=[0, 0, 0], target_position=[1, 0, 0], max_velocity=1, start_velocity=-0.1), "start_velocity"),
        (dict(start_position=[0, np.nan, 0], target_position=[1, 0, 0], max_velocity=1), "start_position"),
        (dict(start_position=[0, 0, 0], target_position=[1, np.inf, 0], max_velocity=1), "target_position"),
        (dict(start_position=[0, 0, 0], target_position=[1, 0, 0], max_velocity=np.nan), "max_velocity"),
        (dict(start_position=[0, 0, 0], target_position=[1, 0, 0], max_velocity=1, target_velocity=np.inf), "target_velocity"),
        (dict(start_position=[0, 0], target_position=[1, 0, 0], max_velocity=1), "start_position"),
        (dict(start_position=[0, 0, 0], target_position=[1, 0, 0], max_velocity=1,
              start_orientation=[1, 0, 0, 1e-2], target_orientation=[1, 0, 0, 0]), "start_orientation"),
        (dict(start_position=[0, 0, 0], target_position=[1, 0, 0], max_velocity=1,
              start_orientation=[1, 0, 0, 0], target_orientation=[0.5, 0.5, 0.5, 0.6]), "target_orientation"),
        (dict(start_position=[0, 0, 0], target_position=[1, 0, 0], max_velocity=1,
              start_orientation=[0, np.nan, 0], target_orientation=[0, 0, 0]), "start_orientation"),
        (dict(start_position=[0, 0, 0], target_position=[1, 0, 0], max_velocity=1,
              start_orientation=[0, 0, 0]), "target_orientation"),
        (dict(start_position=[0, 0, 0], target_position=[1, 0, 0], max_velocity=1,
              start_orientation=[0, 0, 0], target_orientation=[1, 0, 0, 0]), "target_orientation"),
        (dict(start_position=[0, 0, 0], target_position=[0, 0, 0], max_velocity=1,
              start_orientation=[0, 0, 0], target_orientation=[0, 0, 0]), "target_position"),
        # 0 -> 1 m/s needs 0.41 m at 1 m/s^2; the path is 0.1 m
        (dict(start_position=[0, 0, 0], target_position=[0.1, 0, 0], max_velocity=1, target_velocity=1), "target_velocity"),
    ]
    for kw, name in cases:
        with pytest.raises(ValueError, match=rf"^{name}: "):
            planner.generate_path(**kw)
    with pytest.raises(ValueError, match=r"^axes: "):
        PathPlanner(lin, gau, axes="rxyy")
    with pytest.raises(ValueError, match=r"^n_sample_points: "):
        pp.Linear(n_sample_points=1)
    with pytest.raises(ValueError, match=r"^n_sample_points: "):
        pp.Ellipse(n_sample_points=0)
    for bad in (2**32 + 10, 2.5, float("nan"), None, "10", True):
        with pytest.raises(ValueError, match=r"^n_sample_points: "):
            pp.Linear(n_sample_points=bad)
    with pytest.raises(ValueError, match=r"^acceleration: "):
        vp.Gaussian(acceleration=0)
    with pytest.raises(ValueError, match=r"^acceleration: "):
        vp.Linear(acceleration=np.nan)
    with pytest.raises(ValueError, match=r"^dt: "):
        vp.Linear(dt=-1e-3)
    with pytest.raises(ValueError, match=r"^n_sigma: "):
        vp.Gaussian(n_sigma=0)
    with pytest.raises(ValueError, match=r"^n_sigma: "):
        vp.Gaussian(n_sigma=100)
    with pytest.raises(ValueError, match=r"^cycles: "):
        pp.SinCurve(axes=["x"], cycles=[1.5, 1, 1])
    with pytest.raises(ValueError, match=r"^axes: "):
        pp.SinCurve(axes=["w"])
    with pytest.raises(ValueError, match=r"^plane: "):
        pp.Ellipse(plane="xq")
    with pytest.raises(ValueError, match=r"^horz_stretch: "):
        pp.Ellipse(horz_stretch=np.inf)
    with pytest.raises(ValueError, match=r"^x: "):
        pp.FromPoints([0, 0.6, 0.5, 1], np.zeros((3, 4)))
    with pytest.raises(ValueError, match=r"^y: "):
        pp.FromPoints([0, 0.5, 1], [[0, 0.5, 0.9], [0, 0.5, 1], [0, 0.5, 1]])
    with pytest.raises(ValueError, match=r"^step: "):
        pp.Callback(lambda t: [t, t, 0.5 * t])
    with pytest.raises(ValueError, match=r"^step: "):
        pp.Callback(lambda t: 1 / 0)
    with pytest.raises(ValueError, match=r"^target_velocity: "):
        gau.generate(0, -1)
    with pytest.raises(ValueError, match=r"^t: "):
        lin.step(1.5)


def test_rejected_request_keeps_running_plan():
    """A bad request raises and loses nothing: the plan being streamed goes on."""
    planner = PathPlanner(pp.Ellipse(horz_stretch=0.3), vp.Gaussian(dt=DT, acceleration=2))
    path = planner.generate_path([0, 0, 0], [0.2, 0.1, -0.1], max_velocity=0.5).copy()
    half = len(path) // 2
    for k in range(half):
        planner.next()
    for kw in (dict(max_velocity=-1),
               dict(max_velocity=1, target_velocity=1),          # 0.1 m too short for 1 m/s
               dict(max_velocity=1, start_orientation=[1, 0, 0, 0],
                    target_orientation=[2, 0, 0, 0])):
        with pytest.raises(ValueError):
            planner.generate_path([0.5, 0.5, 0.5], [0.6, 0.5, 0.5], **kw)
    assert planner.n_timesteps == len(path)
    np.testing.assert_array_equal(planner.path, path)
    rest = np.array([planner.next() for _ in range(half, len(path))])
    np.testing.assert_array_equal(rest, path[half:])
    np.testing.assert_array_equal(planner.sample(1e9), path[-1])


def test_plot_saves_file(tmp_path, monkeypatch):
    import matplotlib  # noqa: F401  (a pinned dependency: missing must fail, not skip)
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("DISPLAY", raising=False)
    planner = PathPlanner(pp.Ellipse(), vp.Gaussian())
    path = planner.generate_path([0, 0, 0], [0.2, 0.1, 0.3], 0.5, start_orientation=[0, 0, 0],
                                 target_orientation=[0, 0, 1], plot=True)
    assert (tmp_path / "path_planner.png").stat().st_size > 10000
    assert path.shape[1] == 12


# ---- angular speed limit ---------------------------------------------------

def test_angular_limit_short_turn():
    """90 degrees over 1 mm / 1 um: ~55 / ~1666 rad/s without the limit, <= 1 with it."""
    for dist, unlimited in ((1e-3, 50), (1e-6, 1500)):
        planner = PathPlanner(pp.Linear(), vp.Gaussian(dt=DT, acceleration=1))
        kw = dict(start_orientation=[0, 0, 0], target_orientation=[0, 0, math.pi / 2])
        path = planner.generate_path([0, 0, 0], [dist, 0, 0], 1.0, **kw)
        assert np.linalg.norm(path[:, 9:12], axis=1).max() > unlimited
        path = planner.generate_path([0, 0, 0], [dist, 0, 0], 1.0, max_angular_velocity=1.0, **kw)
        w = np.linalg.norm(path[:, 9:12], axis=1)
        assert w.max() <= 1.0 + 1e-9 and w.max() == pytest.approx(1.0, abs=1e-12)
        assert planner.chosen_max_velocity == pytest.approx(dist / (math.pi / 2), rel=1e-12)
        assert planner.time_to_converge >= math.pi / 2
        assert path[-1, 0] == dist and path[-1, 8] == pytest.approx(math.pi / 2, abs=1e-12)


def small_move_big_turn_cases(n, seed):
    rng = np.random.default_rng(seed)
    names = list(pos_profiles())
    for i in range(n):
        start = rng.uniform(-0.5, 0.5, 3)
        d = rng.normal(size=3)
        dist = 10 ** rng.uniform(-6, -2)                      # 1 um .. 10 mm
        target = start + dist * d / np.linalg.norm(d)
        R0 = Rotation.random(random_state=rng.integers(1 << 30))
        angle = rng.uniform(0.5, math.pi - 1e-3)
        ax = rng.normal(size=3)
        R1 = Rotation.from_rotvec(angle * ax / np.linalg.norm(ax)) * R0
        w = rng.uniform(0.2, 5.0)
        vlim = 0.5 * w * dist / angle                           # under the cruise limit
        v0, v1 = [(0, 0), (vlim, 0), (0, vlim), (0.7 * vlim, 0.7 * vlim)][i % 4]
        yield (names[i % len(names)], i % 2 == 0, i % 3 == 0, start, target, R0, R1, angle, w,
               rng.uniform(0.2, 2.0), v0, v1)


@pytest.mark.parametrize("case", list(small_move_big_turn_cases(40, 11)), ids=lambda c: c[0])
def test_angular_limit_random(case):
    name, gaussian, quat, start, target, R0, R1, angle, w, vmax, v0, v1 = case
    vel = vp.Gaussian(dt=DT, acceleration=1.5) if gaussian else vp.Linear(dt=DT, acceleration=1.5)
    planner = PathPlanner(pos_profiles()[name], vel)
    if quat:
        o0, o1 = (np.roll(R.as_quat(), 1) for R in (R0, R1))   # scipy x y z w -> w x y z
    else:
        o0, o1 = R0.as_euler("XYZ"), R1.as_euler("XYZ")      # rxyz
    kw = dict(start_orientation=o0, target_orientation=o1, start_velocity=v0, target_velocity=v1)
    free = planner.generate_path(start, target, vmax, **kw).copy()
    assert np.linalg.norm(free[:, 9:12], axis=1).max() > w   # the limit binds in every case
    path = planner.generate_path(start, target, vmax, max_angular_velocity=w, **kw)
    assert np.linalg.norm(path[:, 9:12], axis=1).max() <= w + 1e-9
    ts = np.random.default_rng(len(path)).uniform(0, planner.time_to_converge, 50)
    assert max(np.linalg.norm(planner.sample(t)[9:12]) for t in ts) <= w + 1e-9
    # independently of the omega columns: the rotation between rows over the time step
    R = rot_euler(path)
    step = (R[1:] * R[:-1].inv()).magnitude() / np.diff(planner.times)
    assert step.max() <= w * (1 + 1e-6)
    assert planner.chosen_max_velocity < vmax
    assert np.abs(path[-1, :3] - target).max() <= 1e-12
    assert (R[-1] * R1.inv()).magnitude() < 1e-9
    qe = planner.sample_quaternion(planner.time_to_converge)
    assert (Rotation.from_quat(qe[[1, 2, 3, 0]]) * R1.inv()).magnitude() < 1e-9
    assert np.linalg.norm(path[0, 3:6]) == pytest.approx(v0, abs=1e-12)
    assert np.linalg.norm(path[-1, 3:6]) == pytest.approx(v1, abs=1e-12)


def test_angular_limit_not_binding_is_bit_identical():
    planner = PathPlanner(pp.Ellipse(horz_stretch=0.3), vp.Gaussian(dt=DT, acceleration=1))
    cases = [  # (start, target, orientations, limits that do not bind)
        ([0, 0, 0], [0.3, 0.4, 0], ([0, 0, 0], [0, 0.1, 0]), (None, 0, 1.0, 6.0, 1e4)),   # 1e4: ARMCTL_PATH_MAX_SPEED
        ([0.1, 0, 0], [0.1, 0, 0], ([0, 0, 0], [0, 0, 1.0]), (None, 0, 1.0, 2.0)),   # pure: w >= max
        ([0, 0, 0], [0, 0, 1e-4], ([0.7, 0, 0], [0.7, 0, 0]), (None, 0, 1e-6)),       # no turn
        ([0, 0, 0], [0, 0, 1e-4], None, (None, 0, 1e-6)),                              # no orientation
    ]
    for start, target, orient, limits in cases:
        kw = {} if orient is None else dict(start_orientation=orient[0], target_orientation=orient[1])
        ref = planner.generate_path(start, target, 1.0, **kw).copy()
        for w in limits:
            path = planner.generate_path(start, target, 1.0, max_angular_velocity=w, **kw)
            assert path.shape == ref.shape and np.array_equal(path, ref)
            assert path.tobytes() == ref.tobytes()


def test_angular_limit_bad_input():
    planner = PathPlanner(pp.Linear(), vp.Gaussian(dt=DT, acceleration=1))
    kw = dict(start_orientation=[0, 0, 0], target_orientation=[0, 0, math.pi / 2])
    path = planner.generate_path([0, 0, 0], [1e-3, 0, 0], 1.0, **kw).copy()
    for bad in (-1, -1e-300, np.nan, np.inf, -np.inf, "fast", [1, 2]):
        for o in (kw, {}):
            with pytest.raises(ValueError, match=r"^max_angular_velocity: "):
                planner.generate_path([0, 0, 0], [1e-3, 0, 0], 1.0, max_angular_velocity=bad, **o)
    # end speeds above the lowered cruise limit w L / theta (though below max_velocity)
    veff = 1e-3 / (math.pi / 2)
    for name in ("start_velocity", "target_velocity"):
        with pytest.raises(ValueError, match=rf"^{name}: .*ERANGE"):
            planner.generate_path([0, 0, 0], [1e-3, 0, 0], 1.0, max_angular_velocity=1.0,
                                  **{name: 1.01 * veff}, **kw)
    np.testing.assert_array_equal(planner.path, path)   # the running plan is kept
    planner.generate_path([0, 0, 0], [1e-3, 0, 0], 1.0, max_angular_velocity=1.0,
                          start_velocity=0.99 * veff, target_velocity=0.99 * veff, **kw)
    # pure re-orientation: the limit caps max_velocity, both rad/s
    p = [0.1, 0.2, 0.3]
    with pytest.raises(ValueError, match=r"^start_velocity: .*ERANGE"):
        planner.generate_path(p, p, 2.0, max_angular_velocity=0.5, start_velocity=0.6, **kw)
    path = planner.generate_path(p, p, 2.0, max_angular_velocity=0.5, start_velocity=0.4, **kw)
    assert planner.chosen_max_velocity == 0.5
    assert np.linalg.norm(path[:, 9:12], axis=1).max() <= 0.5 + 1e-9


# ---- issue 16: planner defects 3-7 -------------------------------------------

def _mp_integral(ns, tau):
    """int_0^tau g(u) du of the Gaussian shape: abr_control's erf closed form
    at 320 digits (mpmath; the erf(a) - erf(b) cancellation that broke the
    double version costs < 250 digits here), as a float."""
    import mpmath
    with mpmath.workdps(320):
        n, t = mpmath.mpf(ns), mpmath.mpf(tau)
        h, r2 = n * n / 2, mpmath.sqrt(2)
        gauss = mpmath.sqrt(mpmath.pi / 2) / n * (mpmath.erf(n / r2) - mpmath.erf(n * (1 - t) / r2))
        return float((gauss - mpmath.exp(-h) * t) / -mpmath.expm1(-h))


@pytest.mark.parametrize("ns", [1e-3, 1.0, 3.0, 10.0, 17.5, 30.0])
def test_gaussian_shape_integral_exact_over_documented_range(ns):
    """Defect 3: the closed form was erf(a) - erf(b) with both ~1 and went
    negative near tau = 0 for n_sigma ~ 10; it is now accurate (against a
    40-digit quadrature) and non-negative for every accepted n_sigma."""
    g = vp.Gaussian(dt=DT, acceleration=1, n_sigma=ns)
    L = vp._cpath.lib()
    for tau in (1e-12, 1e-8, 1e-5, 1e-3, 0.01, 0.04, 0.1, 0.3, 0.6, 0.95, 1.0):
        got = L.armctl_path_vel_shape_integral(vp._cpath.addr(g._c), tau)
        want = _mp_integral(ns, tau)
        assert got >= 0.0
        assert got == pytest.approx(want, rel=1e-12, abs=1e-300), (ns, tau)


@pytest.mark.parametrize("ns", [10, 20, 30])
def test_wide_gaussian_with_orientation_plans(ns):
    """Defect 3 as reported: Gaussian(n_sigma=10) with orientations raised
    path: ARMCTL_EINVAL after planning (the debug build asserted)."""
    planner = PathPlanner(pp.Linear(), vp.Gaussian(dt=0.001, acceleration=1, n_sigma=ns))
    path = planner.generate_path([0, 0, 0], [0.3, 0.2, 0.1], 1, start_orientation=[0, 0, 0],
                                 target_orientation=[0, 0, 1])
    assert np.isfinite(path).all()
    assert np.all(np.diff(path[:, 0]) >= 0) and np.all(np.diff(path[:, 8]) >= 0)
    assert path[-1, 8] == pytest.approx(1.0, abs=1e-12)
    assert np.abs(path[-1, :3] - [0.3, 0.2, 0.1]).max() == 0


def test_huge_finite_limits_refused_and_bounds_work():
    """Defect 4: max_velocity = acceleration = 1e308 passed and overflowed (a 2 s
    plan with Inf omega). Every value is bounded now; at the bounds all is finite."""
    with pytest.raises(ValueError, match=r"^acceleration: ARMCTL_ERANGE"):
        vp.Linear(dt=DT, acceleration=1e308)
    with pytest.raises(ValueError, match=r"^acceleration: ARMCTL_ERANGE"):
        vp.Gaussian(dt=DT, acceleration=1e-7)
    planner = PathPlanner(pp.Linear(), vp.Linear(dt=DT, acceleration=1e6))
    kw = dict(start_orientation=[0, 0, 0], target_orientation=[0, 0, 1])
    for bad, name in ((dict(max_velocity=1e308), "max_velocity"),
                      (dict(max_velocity=1e4 * (1 + 1e-12)), "max_velocity"),
                      (dict(max_velocity=1, max_angular_velocity=1e308), "max_angular_velocity"),
                      (dict(max_velocity=1, start_position=[0, 0, -1e300]), "start_position"),
                      (dict(max_velocity=1, target_position=[2e6, 0, 0]), "target_position")):
        args = dict(start_position=[0, 0, 0], target_position=[1, 0, 0], **kw)
        args.update(bad)
        with pytest.raises(ValueError, match=rf"^{name}: ARMCTL_ERANGE"):
            planner.generate_path(**args)
    with pytest.raises(ValueError, match=r"^horz_stretch: ARMCTL_ERANGE"):
        pp.Ellipse(horz_stretch=1e300)
    with pytest.raises(ValueError, match=r"^y: ARMCTL_ERANGE"):
        pp.FromPoints([0, 0.5, 1], [[0, 1e5, 1], [0, 0, 1], [0, 0, 1]])
    # at the bounds: 1 m at a = 1e6 cruises at sqrt(a L) = 1e3 m/s for T = 2 ms
    path = planner.generate_path([0, 0, 0], [1, 0, 0], max_velocity=1e4, max_angular_velocity=1e4, **kw)
    assert np.isfinite(path).all()
    assert planner.chosen_max_velocity == pytest.approx(1e3, rel=1e-12)
    assert planner.time_to_converge == pytest.approx(2e-3, rel=1e-12)
    assert np.linalg.norm(path[:, 9:], axis=1).max() <= 1e3 * (1 + 1e-9)   # theta vc / L
    big = PathPlanner(pp.Linear(), vp.Gaussian(dt=0.05, acceleration=1e6, n_sigma=30))
    path = big.generate_path([-1e6] * 3, [1e6] * 3, max_velocity=1e4, **kw)
    assert np.isfinite(path).all() and big.chosen_max_velocity == 1e4
    assert np.abs(path[-1, :3] - 1e6).max() == 0


def test_callback_keyboard_interrupt_and_system_exit_propagate():
    """Defect 5: a step raising KeyboardInterrupt/SystemExit was swallowed by
    the ctypes trampoline and warp() used uninitialised memory; now the C gets
    a failure status and the exception reaches the caller unchanged."""
    state = {"raise": None, "calls": 0}

    def step(t):
        state["calls"] += 1
        if state["raise"] is not None and 0 < t < 1:
            raise state["raise"]
        return [t, t * t, t]

    prof = pp.Callback(step, n_sample_points=100)
    planner = PathPlanner(prof, vp.Linear(dt=DT, acceleration=1))
    good = planner.generate_path([0, 0, 0], [0.2, 0.1, 0], max_velocity=0.5).copy()
    for i, exc in enumerate((KeyboardInterrupt(), SystemExit(3))):
        state["raise"], state["calls"] = exc, 0
        with pytest.raises(type(exc)) as info:
            planner.generate_path([0, 0, 0], [0.3, 0, 0.1], max_velocity=0.5)
        assert info.value is exc
        assert state["calls"] == 1          # the C stopped at the first failure
        with pytest.raises(type(exc)):
            prof.step(0.5)
        # the running plan is intact and the planner still works
        state["raise"] = None
        assert np.array_equal(planner.path, good)
        assert np.array_equal(planner.next(), good[i])   # the cursor was not rewound either
        planner.next_at_n(0)
    state["raise"] = ZeroDivisionError("boom")
    with pytest.raises(ValueError, match=r"^step: raised ZeroDivisionError: boom") as info:
        planner.generate_path([0, 0, 0], [0.3, 0, 0.1], max_velocity=0.5)
    assert isinstance(info.value.__cause__, ZeroDivisionError)
    state["raise"] = None
    with pytest.raises(ValueError, match=r"^step: raised ValueError: must return 3 values"):
        pp.Callback(lambda t: [t, t])
    with pytest.raises(KeyboardInterrupt):
        pp.Callback(lambda t: (_ for _ in ()).throw(KeyboardInterrupt()))


def test_row_cap_refuses_before_allocating():
    """Defect 6: dt = 1e-7 over 100 m asked numpy for ~45 GiB. Plans above
    max_rows (default MAX_ROWS) raise a clear ValueError, allocate nothing and
    keep the running plan."""
    import armctl.path_planners as ap
    assert ap.MAX_ROWS == 2_000_000
    planner = PathPlanner(pp.Linear(), vp.Gaussian(dt=1e-7, acceleration=1))
    small = planner.generate_path([0, 0, 0], [1e-4, 0, 0], max_velocity=0.5).copy()
    with pytest.raises(ValueError, match=r"^path: \d+ rows .* more than max_rows = 2000000"):
        planner.generate_path([0, 0, 0], [100, 0, 0], max_velocity=1)
    assert np.array_equal(planner.path, small) and np.array_equal(planner.next(), small[0])
    with pytest.raises(ValueError, match=r"^path: the ramp 0 -> 1.5 .* 1500000000 samples"):
        vp.Linear(dt=1e-9).generate(0, 1.5)
    capped = PathPlanner(pp.Linear(), vp.Linear(dt=DT, acceleration=1), max_rows=500)
    n = len(PathPlanner(pp.Linear(), vp.Linear(dt=DT, acceleration=1)).generate_path(
        [0, 0, 0], [0.2, 0, 0], max_velocity=1))
    assert n > 500
    with pytest.raises(ValueError, match=rf"^path: {n} rows"):
        capped.generate_path([0, 0, 0], [0.2, 0, 0], max_velocity=1)
    assert len(PathPlanner(pp.Linear(), vp.Linear(dt=DT, acceleration=1), max_rows=n).generate_path(
        [0, 0, 0], [0.2, 0, 0], max_velocity=1)) == n
    for bad in (0, -1, 2.5, "many"):
        with pytest.raises(ValueError, match=r"^max_rows: "):
            PathPlanner(pp.Linear(), vp.Linear(), max_rows=bad)


def test_next_at_n_negative_and_from_points_copies():
    """Defect 7: next_at_n(-1) returned the target (abr_control's path[-1]);
    it is refused now. FromPoints aliased the caller's arrays (a later change
    bypassed its checks); it copies them."""
    planner = PathPlanner(pp.Linear(), vp.Linear(dt=DT, acceleration=1))
    path = planner.generate_path([0, 0, 0], [0.2, 0, 0], max_velocity=1)
    assert np.array_equal(planner.next_at_n(0), path[0])
    assert np.array_equal(planner.next_at_n(10**9), path[-1])
    assert np.array_equal(planner.next_at_n(np.int64(3)), path[3])
    for bad in (-1, -len(path)):
        with pytest.raises(ValueError, match=r"^n: must be >= 0"):
            planner.next_at_n(bad)
    with pytest.raises(ValueError, match=r"^n: must be an integer"):
        planner.next_at_n(2.5)

    x = np.array([0.0, 0.5, 1.0])
    y = np.array([[0.0, 0.2, 1.0], [0.0, 0.8, 1.0], [0.0, 0.4, 1.0]])
    prof = pp.FromPoints(x, y, n_sample_points=50)
    before = prof.step(0.25).copy()
    x[1], y[:, 1] = 0.9, 1e300     # would break the checked contract if aliased
    assert np.array_equal(prof.step(0.25), before)
    assert np.array_equal(before, [0.1, 0.4, 0.2])
    with pytest.raises(ValueError):
        prof.x[0] = 0.3            # the C's memory is read-only
    # an N x 3 C-contiguous float array and a float time array: the old no-copy case
    xt = np.array([0.0, 0.5, 0.75, 1.0])
    yt = np.array([[0, 0, 0], [0.2, 0.8, 0.4], [0.5, 0.5, 0.5], [1, 1, 1]], dtype=float)
    prof2 = pp.FromPoints(xt, yt, n_sample_points=50)
    xt[1], yt[1] = 0.1, [5, 5, 5]
    assert np.allclose(prof2.step(0.25), [0.1, 0.4, 0.2], rtol=0, atol=1e-15)
