"""What the armctld scenarios share: starting armsim and armctld, the
client's side of the wire, and bounded waits.

Runs only inside tests/netns-run (the udpm URL it gets from there); every
process it starts is stopped by Procs.close(), every wait is bounded."""
import math
import os
import pathlib
import select
import signal
import subprocess
import sys
import time

import lcm
import numpy as np

from armctl import arms, msgs
from armctl import auth as A

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))
ARMSIM = str(BUILD / "bin" / "armsim")
ARMCTLD = str(BUILD / "bin" / "armctld")
S = msgs.status_t


def require_netns():
    url = os.environ.get("LCM_DEFAULT_URL", "")
    if not url.startswith("udpm://") or "ttl=0" not in url:
        sys.exit("run inside tests/netns-run (LCM_DEFAULT_URL is %r)" % url)


class Procs:
    """Processes started by a scenario; close() stops them all (SIGTERM, then SIGKILL)."""

    def __init__(self):
        self.procs = []

    def start(self, cmd, env=None):
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                             env=dict(os.environ, **(env or {})))
        self.procs.append(p)
        return p

    def stop(self, p, sig=signal.SIGTERM, timeout=10):
        if p.poll() is None:
            p.send_signal(sig)
        try:
            p.wait(timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
        return p.returncode

    def close(self):
        for p in self.procs:
            self.stop(p, timeout=5)


def armsim(procs, arm, prefix, clock, extra=()):
    return procs.start([ARMSIM, "--arm", arm, "--prefix", prefix, "--clock", clock, "--quiet"] + list(extra))


def armctld(procs, arm, prefix, clock, extra=(), env=None):
    return procs.start([ARMCTLD, "--arm", arm, "--prefix", prefix, "--clock", clock, "--quiet"] + list(extra),
                       env=env)


def pump(lc, seconds, until=None):
    """Handle lc's messages for up to `seconds`, or until until() is true; returns
    whether it is (True when there is no until)."""
    end = time.monotonic() + seconds
    fd = lc.fileno()
    while True:
        if until is not None and until():
            return True
        left = end - time.monotonic()
        if left <= 0:
            return bool(until()) if until is not None else True
        r, _, _ = select.select([fd], [], [], min(left, 0.01))
        if r:
            lc.handle()


class Bus:
    """The client's view of one prefix: newest STATUS / INFO / STATE / DRIVER,
    the COMMANDs seen, and senders that follow the client seq rule. With
    auth (an armctl.auth.Auth) send() signs; raw() never does. The newest raw
    bytes of each kind received are in .last_raw, everything sent in .sent."""

    def __init__(self, prefix, lc=None, keep_commands=True, auth=None):
        self.auth = auth
        self.last_raw, self.sent = {}, []
        self.lc = lc or lcm.LCM()
        self.p = prefix
        self.statuses, self.infos, self.drivers = [], [], []
        self.commands = []          # (monotonic s, command_t)
        self.state = None
        self.states = 0
        self.keep_commands = keep_commands
        self.seq = {}
        self.bad = []
        for kind, fn in (("STATUS", self._status), ("STATE", self._state), ("COMMAND", self._command),
                         ("DRIVER", self._driver), ("INFO", self._info)):
            self.lc.subscribe(f"{prefix}_{kind}", self._keep(kind, fn))

    def _keep(self, kind, fn):
        def h(ch, data):
            self.last_raw[kind] = data
            fn(ch, data)
        return h

    def _status(self, ch, data):
        try:
            self.statuses.append((time.monotonic(), msgs.decode(S, data)))
        except msgs.DecodeError as e:
            self.bad.append(str(e))

    def _state(self, ch, data):
        try:
            self.state = msgs.decode(msgs.state_t, data)
            self.states += 1
        except msgs.DecodeError:   # a scenario's own malformed STATEs
            pass

    def _command(self, ch, data):
        if self.keep_commands:
            self.commands.append((time.monotonic(), msgs.decode(msgs.command_t, data)))

    def _driver(self, ch, data):
        self.drivers.append((time.monotonic(), msgs.decode(msgs.driver_status_t, data)))

    def _info(self, ch, data):
        self.infos.append(msgs.normalize(msgs.arm_info_t.decode(data)))

    def pump(self, seconds, until=None):
        return pump(self.lc, seconds, until)

    def status(self):
        return self.statuses[-1][1] if self.statuses else None

    def next_seq(self, kind):
        s = self.seq.get(kind)
        s = msgs.client_seq0() if s is None else s + 1
        self.seq[kind] = s
        return s

    def send(self, kind, m):
        if m.seq == 0:
            m.seq = self.next_seq(kind)
        ch = f"{self.p}_{kind}"
        data = A.sign(self.auth, ch, m.encode())
        self.lc.publish(ch, data)
        self.sent.append((kind, data))
        return m

    def raw(self, kind, data):
        self.lc.publish(f"{self.p}_{kind}", data)

    def wait_status(self, pred, seconds):
        return self.pump(seconds, lambda: self.status() is not None and pred(self.status()))


def task_target(pos, quat=None, dof=(1, 1, 1, 0, 0, 0)):
    t = msgs.target_t()
    t.kind = t.KIND_TASK
    t.position = list(pos)
    t.velocity = [0.0] * 6
    if quat is not None:
        t.orient_repr = t.ORIENT_QUAT
        t.quat = list(quat)
    t.ctrlr_dof = [bool(x) for x in dof]
    t.ref_frame = t.FRAME_EE
    t.offset = [0.0] * 3
    t.q = [0.0] * 16
    t.dq = [0.0] * 16
    return t


def joint_target(q):
    t = msgs.target_t()
    t.kind = t.KIND_JOINT
    t.position, t.velocity, t.quat, t.euler, t.offset = [0.0] * 3, [0.0] * 6, [1.0, 0, 0, 0], [0.0] * 3, [0.0] * 3
    t.ctrlr_dof = [False] * 6
    t.ref_frame = -1
    t.n = len(q)
    t.q = list(q) + [0.0] * (16 - len(q))
    t.dq = [0.0] * 16
    return t


def control(op, controller=0):
    c = msgs.control_t()
    c.op = op
    c.controller = controller
    return c


def mat_quat(R):
    """[w x y z] (w >= 0) of a rotation matrix."""
    w = math.sqrt(max(0.0, 1 + R[0, 0] + R[1, 1] + R[2, 2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1 + R[0, 0] - R[1, 1] - R[2, 2])) / 2, R[2, 1] - R[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1 - R[0, 0] + R[1, 1] - R[2, 2])) / 2, R[0, 2] - R[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1 - R[0, 0] - R[1, 1] + R[2, 2])) / 2, R[1, 0] - R[0, 1])
    q = np.array([w, x, y, z])
    return q / np.linalg.norm(q)


def quat_angle(a, b):
    d = abs(float(np.dot(a, b)))
    return 2 * math.acos(min(1.0, d))


def rotz(q, angle):
    """q rotated by angle about world z: qz (x) q."""
    c, s = math.cos(angle / 2), math.sin(angle / 2)
    w1, x1, y1, z1 = c, 0, 0, s
    w2, x2, y2, z2 = q
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def ee_pose(arm, q):
    T = arm.T("EE", np.asarray(q)[:arm.ndof])
    return T[:3, 3].copy(), mat_quat(T[:3, :3])
