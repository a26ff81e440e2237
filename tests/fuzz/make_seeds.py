"""Write the message seed corpus of the libFuzzer targets (tests/fuzz/corpus/):
valid, accepted messages of every armlcm type (a few variants each, so the
fuzzer starts from every mode/kind/profile), encoded by the generated Python
types. Run from the repo after `make`:  .venv/bin/python tests/fuzz/make_seeds.py
The output is committed; rerun it when a .lcm file changes."""
import hashlib
import math
import pathlib

from armctl import msgs

OUT = pathlib.Path(__file__).resolve().parent / "corpus"


def state(n=6, tau=False):
    m = msgs.state_t()
    m.utime, m.seq, m.n = 1_000_000, 1, n
    m.q = [0.1 * (i + 1) for i in range(16)]
    m.dq = [-0.05 * i for i in range(16)]
    m.has_tau = tau
    m.tau = [0.5] * 16
    return m


def command(mode):
    m = msgs.command_t()
    m.utime, m.seq, m.state_seq, m.state_utime, m.mode, m.n = 1_001_000, 2, 1, 1_000_000, mode, 6
    m.tau = [0.25 * i for i in range(16)]
    return m


def target(kind, orient=0):
    m = msgs.target_t()
    m.utime, m.seq, m.kind = 5, 3, kind
    m.ctrlr_dof = [True, True, True, orient != 0, orient != 0, orient != 0]
    m.ref_frame = -1
    m.position = [0.3, -0.1, 0.5]
    m.orient_repr = orient
    m.quat = [1.0, 0.0, 0.0, 0.0]
    m.euler = [0.1, 0.2, 0.3]
    m.euler_axes = 22
    m.n = 6
    m.q = [0.2] * 16
    return m


def path(pos=0, vel=1, orient=0, start_from_current=False):
    m = msgs.path_request_t()
    m.utime, m.seq = 7, 4
    m.ctrlr_dof = [True, True, True, orient != 0, orient != 0, orient != 0]
    m.ref_frame = -1
    m.start_from_current = start_from_current
    m.start_position = [0.0, 0.0, 0.0]
    m.target_position = [0.3, 0.2, 0.1]
    m.orient_repr = orient
    m.start_quat = [1.0, 0.0, 0.0, 0.0]
    m.target_quat = [math.cos(0.4), 0.0, 0.0, math.sin(0.4)]
    m.start_euler = [0.0, 0.0, 0.0]
    m.target_euler = [0.0, 0.5, 1.0]
    m.euler_axes = 22
    m.max_velocity, m.start_velocity, m.target_velocity = 1.0, 0.0, 0.0
    m.max_angular_velocity = 2.0 if orient else 0.0
    m.pos_profile = pos
    m.n_sample_points = 10 if pos == 0 else 100
    m.sin_axes = [True, False, False]
    m.sin_cycles = [1.0, 1.0, 1.0]
    m.ellipse_stretch = 0.5
    m.ellipse_plane = [0, 1]
    m.points_n = 3
    m.points_t = [0.0, 0.5, 1.0] + [0.0] * 13
    m.points = [[0, 0, 0], [0.2, 0.8, 0.4], [1, 1, 1]] + [[0, 0, 0]] * 13
    m.vel_profile = vel
    m.acceleration = 1.0
    m.gauss_n_sigma = 3.0
    m.dt = 0.001
    return m


def gains(vmax=False):
    m = msgs.gains_t()
    m.utime, m.seq = 9, 5
    m.kp, m.ko, m.kv, m.ki = 100.0, 100.0, 20.0, 0.0
    m.use_vmax = vmax
    m.vmax = [1.0, 1.0]
    m.null_damping_kv, m.null_rest_kp, m.null_rest_kv = 1.0, 0.5, 0.1
    m.n = 6
    m.rest_q = [0.0] * 16
    m.rest_mask = [True] * 6 + [False] * 10
    m.joint_kp, m.joint_kv, m.sliding_kd, m.sliding_lambda = 50.0, 5.0, 1.0, 2.0
    return m


def control(op, controller=0):
    m = msgs.control_t()
    m.utime, m.seq, m.op, m.controller = 11, 6, op, controller
    return m


def status():
    m = msgs.status_t()
    m.utime, m.seq, m.mode = 13, 7, 1
    m.period_us = m.period_mean_us = 1000.0
    return m


def driver_status(mode, clock=0):
    m = msgs.driver_status_t()
    m.utime, m.seq, m.clock, m.n, m.n_hand, m.mode = 17, 8, clock, 6, 3, mode
    m.period_us, m.watchdog_us = 1000, 50000
    m.state_seq = m.command_seq = m.command_state_seq = m.command_age_us = -1
    m.last_trip_wall_us = m.last_trip_utime = -1
    m.safe_cause = 1 if mode == msgs.driver_status_t.MODE_SAFE else 0
    return m


def sim_command(op):
    m = msgs.sim_command_t()
    m.utime, m.seq, m.op = 19, 9, op
    if op == msgs.sim_command_t.OP_MARKERS:
        m.n_markers = 2
        m.marker_kind = [0, 1] + [0] * 30
        m.marker_pos = [[0.1, 0.2, 0.3], [0.0, 0.0, 0.5]] + [[0.0] * 3] * 30
        m.marker_to = [[0.0] * 3, [0.3, 0.0, 0.5]] + [[0.0] * 3] * 30
        m.marker_radius = [0.02, 0.01] + [0.0] * 30
    elif op == msgs.sim_command_t.OP_WRENCH:
        m.wrench_body = 1
        m.wrench = [1.0, 0.0, 0.0, 0.0, 0.0, 0.1]
    return m


def hand(mode):
    m = msgs.hand_t()
    m.utime, m.seq, m.mode = 23, 10, mode
    if mode == msgs.hand_t.MODE_POSITION:
        m.n = 3
        m.q = [0.1, 0.2, 0.3] + [0.0] * 5
    return m


def obstacles(n):
    m = msgs.obstacles_t()
    m.utime, m.seq, m.n = 29, 11, n
    m.center = [[0.3, 0.1 * i, 0.4] for i in range(n)] + [[0.0] * 3] * (16 - n)
    m.radius = [0.05] * n + [0.0] * (16 - n)
    return m


SEEDS = {
    "fuzz_msg_state": [state(), state(2, True), state(16)],
    "fuzz_msg_command": [command(msgs.command_t.MODE_TORQUE), command(msgs.command_t.MODE_HOLD)],
    "fuzz_msg_target": [target(msgs.target_t.KIND_TASK), target(msgs.target_t.KIND_TASK, 1),
                        target(msgs.target_t.KIND_TASK, 2), target(msgs.target_t.KIND_JOINT)],
    "fuzz_msg_path_request": [path(p, v, o) for p in range(4) for v in range(2) for o in range(3)],
    "fuzz_msg_gains": [gains(), gains(True)],
    "fuzz_msg_control": [control(op, c) for op in range(1, 6) for c in range(4) if op == 4 or c == 0],
    "fuzz_msg_status": [status()],
    "fuzz_msg_driver_status": [driver_status(md, c) for md in range(3) for c in range(2)],
    "fuzz_msg_sim_command": [sim_command(op) for op in (1, 2, 3)],
    "fuzz_msg_hand": [hand(md) for md in range(4)],
    "fuzz_msg_obstacles": [obstacles(0), obstacles(1), obstacles(16)],
}
SEEDS["fuzz_path"] = SEEDS["fuzz_msg_path_request"] + [
    path(0, 1, 2, True), path(1, 0, 1, True),
    # issue 16's defect 3: a wide Gaussian with an orientation
    (lambda m: (setattr(m, "gauss_n_sigma", 10.0), m)[1])(path(0, 1, 2)),
]


def main():
    for target_name, seeds in SEEDS.items():
        d = OUT / target_name
        d.mkdir(parents=True, exist_ok=True)
        for m in seeds:
            data = m.encode()
            (d / hashlib.sha1(data).hexdigest()[:16]).write_bytes(data)
    print(f"seeds written to {OUT}")


if __name__ == "__main__":
    main()
