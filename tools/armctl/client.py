"""armctl.client: drive a running armctld (and read its driver) over LCM.

    from armctl.client import Client
    with Client("UR5") as c:                     # channels UR5_STATE, UR5_STATUS, ...
        c.status().mode, c.state().q, c.info().frame_names
        c.send_target([0.3, 0.2, 0.5], abg=[0, 0, 1.57], ctrlr_dof="xyzabg")
        err = c.wait_until_reached(tol=1e-3, timeout=10)
        c.send_path([0.4, 0.1, 0.4], max_velocity=0.3, target_orientation=[0, 0, 1.57],
                    vel_profile=velocity_profiles.Gaussian(dt=0.001, acceleration=1))
        c.set_gains(kp=200)                       # the other gains stay as INFO shows them
        c.stop(); c.resume(); c.switch_controller("joint")

Every sender follows the client sequence rule (lcmtypes/README.md): a
channel's first seq is this process's CLOCK_REALTIME in microseconds, then
+1 per message, so a later client is always newer than an earlier one.
Every request returns only once the daemon has acknowledged it: STATUS
`target_seq`, `path_seq`, `gains_seq`, `control_seq`, or (OBSTACLES, which
STATUS does not echo) INFO's `obstacles.seq`. It raises `TimeoutError` when
no acknowledgement comes, `RejectedError` when STATUS counts a rejection on
the request's channel instead (the reason named), and `ValueError` for bad
arguments before anything is sent. Nothing here computes control or path
maths: a PATH is checked by planning it once with the C planner
(armctl.path_planners) and then planned again, and followed, by the daemon.

With a key (``Client(prefix, key="/path/key")``, or an ``armctl.auth.Auth``)
every message sent is signed and every STATE and STATUS received is
verified (armctl.auth; lcmtypes/README.md "Authentication"): unauthenticated
ones are dropped and counted in ``Client.auth.counts``. INFO and DRIVER carry
no MAC and are read as they come.

LCM is read by one background thread that keeps the newest STATE, DRIVER and
INFO as raw bytes (decoded on request; a lockstep simulator publishes STATE
thousands of times a second) and every STATUS, decoded, for the waits.
"""
import collections
import enum
import math
import threading
import time

import numpy as np

from . import auth as _auth
from . import msgs

__all__ = ["Client", "State", "FaultError", "RejectedError", "SupersededError", "Mode", "Fault",
           "Reason", "Controller", "CONTROLLERS", "GAIN_NAMES"]

S = msgs.status_t


def _enum(name, cls, prefix):
    """IntEnum of the lcm type's constants NAME for PREFIX_NAME (e.g. S.MODE_IDLE -> Mode.IDLE)."""
    return enum.IntEnum(name, {k[len(prefix):]: getattr(cls, k) for k in dir(cls)
                               if k.startswith(prefix) and isinstance(getattr(cls, k), int)})


Mode = _enum("Mode", S, "MODE_")
Fault = _enum("Fault", S, "FAULT_")
Reason = _enum("Reason", S, "REASON_")
Channel = _enum("Channel", S, "CHANNEL_")
Controller = _enum("Controller", msgs.control_t, "CONTROLLER_")
CONTROLLERS = {c.name.lower(): c for c in Controller}

# gains_t fields set_gains accepts (the rest of gains_t is utime, seq, n).
GAIN_NAMES = ("kp", "ko", "kv", "ki", "use_vmax", "vmax", "null_damping_kv", "null_rest_kp",
              "null_rest_kv", "rest_q", "rest_mask", "joint_kp", "joint_kv", "sliding_kd",
              "sliding_lambda")

_REJECT_FIELDS = tuple("rejected_" + r.name.lower() for r in Reason if r.name != "NONE")


_STATUS_CODES = None


def status_code(rc):
    """rc as a named armctl_status (an IntEnum read from libarmctl's constant table:
    ARMCTL_OK, ARMCTL_EINVAL, ...), or the plain int if the table lacks it."""
    global _STATUS_CODES
    if _STATUS_CODES is None:
        try:
            from . import _ffi
            _STATUS_CODES = enum.IntEnum("ArmctlStatus", {
                k: v for k, v in _ffi.consts().items() if k == "ARMCTL_OK" or k.startswith("ARMCTL_E")})
        except Exception:   # no libarmctl here: numbers only
            return rc
    try:
        return _STATUS_CODES(rc)
    except ValueError:
        return rc


def status_code_name(rc):
    """Name of an armctl_status code (0 -> 'ARMCTL_OK', -1 -> 'ARMCTL_EINVAL', ...)."""
    c = status_code(rc)
    return c.name if isinstance(c, enum.IntEnum) else f"status {rc}"


class FaultError(RuntimeError):
    """The daemon went to HOLD while waiting. `.fault` is a Fault (IntEnum, named),
    `.fault_status` the armctl_status behind FAULT_CONTROLLER_ERROR (ARMCTL_OK
    otherwise; a named IntEnum, see status_code), `.fault_status_name` its name,
    `.status` the STATUS that showed it."""

    def __init__(self, status):
        self.status = status
        try:
            self.fault = Fault(status.fault)
        except ValueError:
            self.fault = status.fault
        self.fault_status = status_code(status.fault_status)
        self.fault_status_name = status_code_name(status.fault_status)
        name = getattr(self.fault, "name", str(self.fault))
        super().__init__(f"daemon in HOLD: fault {name}"
                         + (f" ({self.fault_status_name})" if self.fault_status else ""))


class RejectedError(RuntimeError):
    """STATUS counted a rejection of the request on its channel; `.reason` is a Reason."""

    def __init__(self, what, reason, status):
        self.status = status
        try:
            self.reason = Reason(reason)
        except ValueError:
            self.reason = reason
        super().__init__(f"{what} rejected by the daemon: {getattr(self.reason, 'name', reason)} "
                         f"(status_t.REASON_*, lcmtypes/status_t.lcm)")


class SupersededError(RuntimeError):
    """Another TARGET or PATH (this client's or another's) replaced the one waited for."""


class State:
    """One STATE: q, dq, tau (float64 arrays of length n), utime (us), seq, has_tau."""
    __slots__ = ("q", "dq", "tau", "utime", "seq", "has_tau", "n")

    def __init__(self, m):
        n = m.n
        self.n = n
        self.q = np.array(m.q[:n], dtype=float)
        self.dq = np.array(m.dq[:n], dtype=float)
        self.tau = np.array(m.tau[:n], dtype=float)
        self.utime, self.seq, self.has_tau = m.utime, m.seq, bool(m.has_tau)

    def __repr__(self):
        return f"State(seq={self.seq}, utime={self.utime}, q={np.round(self.q, 4).tolist()})"


def _vec(x, name, n):
    try:
        a = np.array(x, dtype=float).ravel()
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be {n} numbers, got {x!r}") from None
    if a.size != n:
        raise ValueError(f"{name}: need {n} values, got {a.size}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: must be finite, got {a.tolist()}")
    return a


def _dof(ctrlr_dof, name="ctrlr_dof"):
    """A ctrlr_dof mask from 6 booleans or a string of xyzabg letters."""
    if isinstance(ctrlr_dof, str):
        bad = set(ctrlr_dof) - set("xyzabg")
        if bad or not ctrlr_dof:
            raise ValueError(f"{name}: letters of 'xyzabg', got {ctrlr_dof!r}")
        return [c in ctrlr_dof for c in "xyzabg"]
    try:
        m = [bool(v) for v in ctrlr_dof]
    except TypeError:
        raise ValueError(f"{name}: 6 booleans or letters of 'xyzabg', got {ctrlr_dof!r}") from None
    if len(m) != 6:
        raise ValueError(f"{name}: 6 booleans [x y z a b g], got {len(m)}")
    if not any(m):
        raise ValueError(f"{name}: at least one controlled DOF")
    return m


def _positive(x, name, allow_zero=False):
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a number, got {x!r}") from None
    if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        raise ValueError(f"{name}: must be {'>= 0' if allow_zero else '> 0'} and finite, got {x!r}")
    return v


class Client:
    """One client of the daemon running under `prefix` (channel names are
    upper-cased, as msgs.channel makes them). url: an LCM provider URL
    (default: $LCM_DEFAULT_URL, else LCM's default). key: None (no
    authentication), a key file path, or an armctl.auth.Auth; raises
    armctl.auth.KeyFileError for an unusable key file."""

    def __init__(self, prefix, url=None, lc=None, key=None):
        import lcm   # imported here so armctl imports without the lcm wheel
        if not isinstance(prefix, str) or not prefix:
            raise ValueError(f"prefix: a non-empty channel prefix such as 'UR5', got {prefix!r}")
        self.prefix = prefix.upper()
        self.auth = key if key is None or isinstance(key, _auth.Auth) else _auth.Auth.from_file(key)
        self._lc = lc or (lcm.LCM(url) if url else lcm.LCM())
        self._cv = threading.Condition()
        self._raw = {}                  # kind -> (count, wall s, bytes)
        self._count = collections.Counter()
        self._statuses = collections.deque(maxlen=4096)   # (index, wall s, status_t)
        self._n_status = 0
        self._seq = {}
        self._last = None               # ("target"|"path", seq, joint?)
        self.last_ack = None            # the STATUS that acknowledged the last request
        self._subs = [self._lc.subscribe(self._ch(k), self._on_raw)
                      for k in ("STATE", "INFO", "DRIVER")]
        self._subs.append(self._lc.subscribe(self._ch("STATUS"), self._on_status))
        self._stop = False
        self._error = None
        self._thread = threading.Thread(target=self._run, name=f"armctl.client {self.prefix}",
                                        daemon=True)
        self._thread.start()

    # ---- plumbing -------------------------------------------------------------
    def _ch(self, kind):
        return msgs.channel(self.prefix, kind)

    def _run(self):
        try:
            while not self._stop:
                self._lc.handle_timeout(20)
        except Exception as e:   # reported by the next call that waits
            with self._cv:
                self._error = e
                self._cv.notify_all()

    def _on_raw(self, channel, data):
        kind = channel[len(self.prefix) + 1:]
        if kind == "STATE" and self.auth is not None and not self.auth.accept(channel, data):
            return
        with self._cv:
            self._count[kind] += 1
            self._raw[kind] = (self._count[kind], time.monotonic(), data)
            self._cv.notify_all()

    def _on_status(self, channel, data):
        if self.auth is not None and not self.auth.accept(channel, data):
            return
        try:
            s = msgs.decode(S, data)
        except msgs.DecodeError:
            return
        with self._cv:
            self._n_status += 1
            self._statuses.append((self._n_status, time.monotonic(), s))
            self._cv.notify_all()

    def close(self):
        """Stop the receive thread and unsubscribe; the Client is unusable afterwards."""
        if self._stop:
            return
        self._stop = True
        self._thread.join(2)
        for s in self._subs:
            try:
                self._lc.unsubscribe(s)
            except Exception:
                pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _wait(self, pred, timeout):
        """Wait (condition held) until pred() is true; False on timeout."""
        end = time.monotonic() + timeout
        while True:
            if self._error is not None:
                raise RuntimeError(f"armctl.client: LCM receive failed: {self._error}")
            if pred():
                return True
            left = end - time.monotonic()
            if left <= 0:
                return False
            self._cv.wait(min(left, 0.05))

    def _fresh_raw(self, kind, timeout, fresh=True):
        with self._cv:
            c0 = self._count[kind] if fresh else 0
            if not self._wait(lambda: self._count[kind] > c0, timeout):
                raise TimeoutError(f"no {self._ch(kind)} within {timeout:g} s "
                                   f"({self._hint(kind)})")
            return self._raw[kind][2]

    def _hint(self, kind):
        who = {"STATE": "is the driver (armsim) running", "DRIVER": "is the driver (armsim) running"}
        return who.get(kind, "is armctld running") + f" with --prefix {self.prefix}?"

    # ---- reading ------------------------------------------------------------------
    def state(self, timeout=1.0):
        """The newest STATE that arrives after the call (a State); TimeoutError if none
        within timeout seconds."""
        return State(msgs.decode(msgs.state_t, self._fresh_raw("STATE", timeout)))

    def driver(self, timeout=1.0):
        """The newest DRIVER (driver_status_t) arriving after the call; TimeoutError if none."""
        return msgs.decode(msgs.driver_status_t, self._fresh_raw("DRIVER", timeout))

    def status(self, timeout=1.0):
        """The newest STATUS (status_t, fields by name) arriving after the call;
        TimeoutError if none within timeout seconds."""
        with self._cv:
            n0 = self._n_status
            if not self._wait(lambda: self._n_status > n0, timeout):
                raise TimeoutError(f"no {self._ch('STATUS')} within {timeout:g} s ({self._hint('STATUS')})")
            return self._statuses[-1][2]

    def latest(self, kind):
        """(message, age in s) of the newest STATUS, STATE (a State), DRIVER or INFO
        received so far, without waiting; (None, None) if none has arrived."""
        kind = kind.upper()
        with self._cv:
            if kind == "STATUS":
                if not self._statuses:
                    return None, None
                _, t, m = self._statuses[-1]
                return m, time.monotonic() - t
            if kind not in self._raw:
                return None, None
            _, t, data = self._raw[kind]
        m = {"STATE": lambda d: State(msgs.decode(msgs.state_t, d)),
             "DRIVER": lambda d: msgs.decode(msgs.driver_status_t, d),
             "INFO": lambda d: msgs.normalize(msgs.arm_info_t.decode(d))}[kind](data)
        return m, time.monotonic() - t

    def info(self, timeout=1.0):
        """The newest INFO (arm_info_t). INFO is re-published at once whenever it
        changes, so this returns the newest one received and waits (up to timeout)
        only when none has arrived yet; TimeoutError then."""
        data = self._fresh_raw("INFO", timeout, fresh=False)
        return msgs.normalize(msgs.arm_info_t.decode(data))   # a new object: callers may change it

    def frame_id(self, name, timeout=1.0):
        """Frame id (target_t.ref_frame) of a frame name from INFO; 'EE' is FRAME_EE (-1)."""
        if name in (None, "EE"):
            return msgs.target_t.FRAME_EE
        info = self.info(timeout)
        names = list(info.frame_names[:info.nframes])
        if name not in names:
            raise KeyError(f"ref_frame: unknown frame {name!r}; {info.arm_name} has {names}")
        return names.index(name)

    # ---- sending and acknowledgements -----------------------------------------------
    def _next_seq(self, kind):
        s = self._seq.get(kind)
        s = msgs.client_seq0() if s is None else s + 1
        self._seq[kind] = s
        return s

    def _baseline(self, timeout):
        """The newest STATUS (waiting for one if none yet): what a rejection is compared with."""
        with self._cv:
            if not self._wait(lambda: self._n_status > 0, timeout):
                raise TimeoutError(f"no {self._ch('STATUS')} within {timeout:g} s ({self._hint('STATUS')})")
            return self._statuses[-1]

    def _send(self, kind, m, acked, timeout, what, info_ack=None):
        """Publish m on <P>_<kind> with the next seq and wait for acked(status) (or
        info_ack(info)); RejectedError if STATUS counts a new rejection on kind."""
        idx0, _, base = self._baseline(timeout)
        rejected0 = sum(getattr(base, f) for f in _REJECT_FIELDS)
        chan = Channel[kind]
        m.seq = self._next_seq(kind)
        m.utime = time.clock_gettime_ns(time.CLOCK_REALTIME) // 1000
        ch = self._ch(kind)
        self._lc.publish(ch, _auth.sign(self.auth, ch, m.encode()))
        end = time.monotonic() + timeout
        seen = idx0
        with self._cv:
            while True:
                if self._error is not None:
                    raise RuntimeError(f"armctl.client: LCM receive failed: {self._error}")
                for idx, _, s in list(self._statuses):
                    if idx <= seen:
                        continue
                    seen = idx
                    if acked is not None and acked(s, m.seq):
                        self.last_ack = s
                        return m.seq
                    if s.last_reject_channel == chan and \
                            sum(getattr(s, f) for f in _REJECT_FIELDS) > rejected0:
                        raise RejectedError(what, s.last_reject_reason, s)
                if info_ack is not None and "INFO" in self._raw:
                    self._cv.release()
                    try:
                        if info_ack(self.info(), m.seq):
                            self.last_ack = self._statuses[-1][2]
                            return m.seq
                    finally:
                        self._cv.acquire()
                left = end - time.monotonic()
                if left <= 0:
                    raise TimeoutError(f"{what} (seq {m.seq}) not acknowledged on "
                                       f"{self._ch('STATUS')} within {timeout:g} s")
                self._cv.wait(min(left, 0.05))

    def send_target(self, xyz, abg=None, ctrlr_dof=None, ref_frame="EE", offset=None,
                    axes="rxyz", velocity=None, timeout=2.0):
        """Task-space TARGET for the OSC: position xyz (m, world) of the point
        `offset` (m, in ref_frame's coordinates) on frame `ref_frame` (a name from
        INFO's frame table, 'EE' by default); abg: orientation of ref_frame as
        Euler angles (rad) under `axes` (abr_control's 'rxyz' by default) or a
        quaternion [w x y z]. ctrlr_dof: 6 booleans over [x y z a b g] or letters
        ('xyz' without abg, 'xyzabg' with it, by default). Returns the acked seq."""
        t = msgs.target_t()
        t.kind = t.KIND_TASK
        t.position = _vec(xyz, "xyz", 3).tolist()
        t.velocity = [0.0] * 6 if velocity is None else _vec(velocity, "velocity", 6).tolist()
        t.quat, t.euler = [1.0, 0.0, 0.0, 0.0], [0.0] * 3
        t.orient_repr = t.ORIENT_NONE
        t.euler_axes = msgs.axes_id(axes)
        if abg is not None:
            a = np.array(abg, dtype=float).ravel() if np.size(abg) in (3, 4) else None
            if a is None or not np.all(np.isfinite(a)):
                raise ValueError(f"abg: 3 Euler angles (rad, axes {axes!r}) or a quaternion "
                                 f"[w x y z], got {abg!r}")
            if a.size == 4:
                if abs(np.linalg.norm(a) - 1) > 1e-3:
                    raise ValueError(f"abg: a quaternion must have norm 1 (within 1e-3), got {np.linalg.norm(a):.6g}")
                t.orient_repr, t.quat = t.ORIENT_QUAT, a.tolist()
            else:
                t.orient_repr, t.euler = t.ORIENT_EULER, a.tolist()
        t.ctrlr_dof = _dof(ctrlr_dof if ctrlr_dof is not None else ("xyzabg" if abg is not None else "xyz"))
        if any(t.ctrlr_dof[3:]) and abg is None:
            raise ValueError("ctrlr_dof: orientation DOF (a b g) need abg")
        t.ref_frame = self.frame_id(ref_frame)
        t.offset = [0.0] * 3 if offset is None else _vec(offset, "offset", 3).tolist()
        t.n, t.q, t.dq = 0, [0.0] * 16, [0.0] * 16
        seq = self._send("TARGET", t, lambda s, q: s.target_seq == q, timeout, "TARGET")
        self._last = ("target", seq, False)
        return seq

    def send_joint_target(self, q, dq=None, timeout=2.0):
        """Joint-space TARGET for the Joint controller: q (rad or m, model order,
        length ndof), optional dq. Returns the acked seq."""
        info = self.info(timeout)
        n = info.ndof
        t = msgs.target_t()
        t.kind = t.KIND_JOINT
        t.position, t.velocity, t.quat, t.euler, t.offset = [0.0] * 3, [0.0] * 6, [1.0, 0, 0, 0], [0.0] * 3, [0.0] * 3
        t.orient_repr, t.euler_axes, t.ctrlr_dof, t.ref_frame = 0, 0, [False] * 6, -1
        t.n = n
        qv = _vec(q, "q", n)
        for i in range(n):
            if info.limited[i] and not info.q_min[i] <= qv[i] <= info.q_max[i]:
                raise ValueError(f"q: joint {i} ({info.joint_names[i]}) = {qv[i]:.6g} is outside "
                                 f"its limits [{info.q_min[i]:.6g}, {info.q_max[i]:.6g}]")
        t.q = qv.tolist() + [0.0] * (16 - n)
        t.dq = (_vec(dq, "dq", n).tolist() if dq is not None else [0.0] * n) + [0.0] * (16 - n)
        seq = self._send("TARGET", t, lambda s, q: s.target_seq == q, timeout, "joint TARGET")
        self._last = ("target", seq, True)
        return seq

    def path_request(self, target_position, max_velocity, pos_profile=None, vel_profile=None,
                     start_position=None, start_orientation=None, target_orientation=None,
                     start_velocity=0.0, target_velocity=0.0, max_angular_velocity=None,
                     axes="rxyz", ctrlr_dof=None, ref_frame="EE", offset=None, planner=None,
                     timeout=2.0):
        """The path_request_t send_path publishes (arguments as there), checked by
        planning it once with the C planner; returns (request, PathPlanner)."""
        from .path_planners import PathPlanner, position_profiles as pp, velocity_profiles as vp
        if planner is not None:
            if not isinstance(planner, PathPlanner):
                raise ValueError(f"planner: an armctl.path_planners.PathPlanner, got {planner!r}")
            pos_profile, vel_profile, axes = planner.pos_profile, planner.vel_profile, planner.axes
        pos_profile = pp.Linear() if pos_profile is None else pos_profile
        vel_profile = vp.Gaussian(dt=0.001, acceleration=1.0) if vel_profile is None else vel_profile
        r = msgs.path_request_t()
        r.sin_axes, r.sin_cycles, r.ellipse_stretch, r.ellipse_plane = [False] * 3, [1.0] * 3, 0.0, [0, 1]
        r.points_n, r.points_t, r.points = 0, [0.0] * 16, [[0.0] * 3 for _ in range(16)]
        r.n_sample_points = int(getattr(pos_profile, "n_sample_points", 0))
        if isinstance(pos_profile, pp.Linear):
            r.pos_profile = r.POS_LINEAR
        elif isinstance(pos_profile, pp.SinCurve):
            r.pos_profile = r.POS_SIN_CURVE
            r.sin_axes = [a in pos_profile.axes for a in "xyz"]
            r.sin_cycles = [float(c) for c in pos_profile.cycles]
        elif isinstance(pos_profile, pp.Ellipse):
            r.pos_profile = r.POS_ELLIPSE
            r.ellipse_stretch = float(pos_profile.horz_stretch)
            r.ellipse_plane = ["xyz".index(c) for c in pos_profile.plane]
        elif isinstance(pos_profile, pp.FromPoints):
            r.pos_profile = r.POS_FROM_POINTS
            x, y = np.asarray(pos_profile._x), np.asarray(pos_profile._y)
            if x.size > r.MAX_POINTS:
                raise ValueError(f"pos_profile: FromPoints with {x.size} points; a PATH carries "
                                 f"at most {r.MAX_POINTS}")
            r.points_n = x.size
            r.points_t = x.tolist() + [0.0] * (16 - x.size)
            r.points = y.tolist() + [[0.0] * 3 for _ in range(16 - x.size)]
        else:
            raise ValueError(f"pos_profile: Linear, SinCurve, Ellipse or FromPoints from "
                             f"armctl.path_planners.position_profiles (a Callback cannot be sent "
                             f"over LCM), got {pos_profile!r}")
        if isinstance(vel_profile, vp.Gaussian):
            r.vel_profile, r.gauss_n_sigma = r.VEL_GAUSSIAN, float(vel_profile.n_sigma)
        elif isinstance(vel_profile, vp.Linear):
            r.vel_profile, r.gauss_n_sigma = r.VEL_LINEAR, 3.0
        else:
            raise ValueError(f"vel_profile: Linear or Gaussian from armctl.path_planners."
                             f"velocity_profiles, got {vel_profile!r}")
        r.acceleration, r.dt = float(vel_profile.acceleration), float(vel_profile.dt)
        r.euler_axes = msgs.axes_id(axes)
        r.target_position = _vec(target_position, "target_position", 3).tolist()
        r.start_from_current = start_position is None
        if start_position is None and start_orientation is not None:
            raise ValueError("start_orientation: give start_position too (without both the "
                             "path starts from the pose the daemon measures)")
        r.start_position = [0.0] * 3 if start_position is None else \
            _vec(start_position, "start_position", 3).tolist()
        r.orient_repr = r.ORIENT_NONE
        r.start_quat = r.target_quat = [1.0, 0.0, 0.0, 0.0]
        r.start_euler = r.target_euler = [0.0] * 3
        if target_orientation is not None:
            o1 = np.array(target_orientation, dtype=float).ravel()
            if o1.size not in (3, 4):
                raise ValueError(f"target_orientation: 3 Euler angles or a quaternion, got {target_orientation!r}")
            if start_position is not None and start_orientation is None:
                raise ValueError("start_orientation: needed with start_position and target_orientation")
            o0 = o1 if start_orientation is None else np.array(start_orientation, dtype=float).ravel()
            if o0.size != o1.size:
                raise ValueError("start_orientation: both orientations must be Euler angles (3) or quaternions (4)")
            if o1.size == 4:
                r.orient_repr, r.start_quat, r.target_quat = r.ORIENT_QUAT, o0.tolist(), o1.tolist()
            else:
                r.orient_repr, r.start_euler, r.target_euler = r.ORIENT_EULER, o0.tolist(), o1.tolist()
        elif start_orientation is not None:
            raise ValueError("target_orientation: give it with start_orientation")
        r.max_velocity = _positive(max_velocity, "max_velocity")
        r.start_velocity = _positive(start_velocity, "start_velocity", allow_zero=True)
        r.target_velocity = _positive(target_velocity, "target_velocity", allow_zero=True)
        r.max_angular_velocity = 0.0 if max_angular_velocity is None else \
            _positive(max_angular_velocity, "max_angular_velocity", allow_zero=True)
        r.ctrlr_dof = _dof(ctrlr_dof if ctrlr_dof is not None else
                           ("xyzabg" if target_orientation is not None else "xyz"))
        if any(r.ctrlr_dof[3:]) and target_orientation is None:
            raise ValueError("ctrlr_dof: orientation DOF (a b g) need target_orientation")
        r.ref_frame = self.frame_id(ref_frame, timeout)
        r.offset = [0.0] * 3 if offset is None else _vec(offset, "offset", 3).tolist()
        # the C planner checks every parameter (and names the bad one); a path that
        # starts where the arm is checked from the daemon's last controlled point
        start = r.start_position
        if r.start_from_current:
            start = list(self._baseline(timeout)[2].x)
            if np.allclose(start, r.target_position) and target_orientation is None:
                start = list(np.asarray(r.target_position) + 1e-3)
        plan = PathPlanner(pos_profile, vel_profile, axes=axes)
        o0 = None if target_orientation is None else (target_orientation if start_orientation is None
                                                        else start_orientation)
        plan.generate_path(start, r.target_position, r.max_velocity, start_orientation=o0,
                           target_orientation=target_orientation, start_velocity=r.start_velocity,
                           target_velocity=r.target_velocity,
                           max_angular_velocity=max_angular_velocity)
        return r, plan

    def send_path(self, target_position, max_velocity, pos_profile=None, vel_profile=None,
                  start_position=None, start_orientation=None, target_orientation=None,
                  start_velocity=0.0, target_velocity=0.0, max_angular_velocity=None,
                  axes="rxyz", ctrlr_dof=None, ref_frame="EE", offset=None, planner=None,
                  timeout=2.0):
        """PATH: ask the daemon to plan and follow abr_control's
        PathPlanner(pos_profile, vel_profile, axes).generate_path(start_position,
        target_position, max_velocity, start_orientation, target_orientation,
        start_velocity, target_velocity) with armctl's max_angular_velocity.
        pos_profile: Linear (default), SinCurve, Ellipse or FromPoints (<= 16
        points) from armctl.path_planners.position_profiles; vel_profile: Gaussian
        (default, dt 0.001, acceleration 1) or Linear from .velocity_profiles (or
        give planner=PathPlanner(...) for all three). start_position None: from
        the pose the daemon measures when it accepts the PATH (start_orientation
        must then be None too). Orientations: 3 Euler angles under axes or
        quaternions [w x y z]. Returns the acked seq."""
        r, _ = self.path_request(target_position, max_velocity, pos_profile, vel_profile,
                                 start_position, start_orientation, target_orientation,
                                 start_velocity, target_velocity, max_angular_velocity, axes,
                                 ctrlr_dof, ref_frame, offset, planner, timeout)
        seq = self._send("PATH", r, lambda s, q: s.path_seq == q, timeout, "PATH")
        self._last = ("path", seq, False)
        return seq

    def set_gains(self, timeout=2.0, **changes):
        """GAINS: change only the named gains (names: GAIN_NAMES, gains_t's fields),
        starting from the gains in effect that INFO publishes. Returns the acked seq."""
        bad = sorted(set(changes) - set(GAIN_NAMES))
        if bad:
            raise ValueError(f"set_gains: unknown gain {', '.join(bad)}; gains are {', '.join(GAIN_NAMES)}")
        info = self.info(timeout)
        g = info.gains
        n = info.ndof
        for k, v in changes.items():
            if k == "use_vmax":
                g.use_vmax = bool(v)
            elif k == "vmax":
                g.vmax = _vec(v, "vmax", 2).tolist()
            elif k == "rest_q":
                g.rest_q = _vec(v, "rest_q", n).tolist() + [0.0] * (16 - n)
            elif k == "rest_mask":
                m = [bool(x) for x in v]
                if len(m) != n:
                    raise ValueError(f"rest_mask: need {n} booleans, got {len(m)}")
                g.rest_mask = m + [False] * (16 - n)
            else:
                setattr(g, k, _positive(v, k, allow_zero=True))
        g.n = n
        return self._send("GAINS", g, lambda s, q: s.gains_seq == q, timeout, "GAINS")

    def set_obstacles(self, obstacles, timeout=2.0):
        """OBSTACLES: replace the daemon's list by `obstacles`, a list of
        (center [x y z] m, radius m) or [x y z r] (at most 16; [] clears it).
        Acknowledged through INFO's obstacles.seq. Returns the acked seq."""
        o = msgs.obstacles_t()
        items = list(obstacles)
        if len(items) > o.MAX_OBSTACLES:
            raise ValueError(f"obstacles: at most {o.MAX_OBSTACLES}, got {len(items)}")
        o.n = len(items)
        o.center, o.radius = [[0.0] * 3 for _ in range(16)], [0.0] * 16
        for i, it in enumerate(items):
            flat = np.array(it[0], dtype=float).tolist() + [it[1]] if len(it) == 2 else it
            v = _vec(flat, f"obstacles[{i}]", 4)
            if v[3] <= 0:
                raise ValueError(f"obstacles[{i}]: radius must be > 0, got {v[3]}")
            o.center[i], o.radius[i] = v[:3].tolist(), float(v[3])
        return self._send("OBSTACLES", o, None, timeout, "OBSTACLES",
                          info_ack=lambda info, q: info.obstacles.seq == q)

    def _control(self, op, controller=0, timeout=2.0, what=None):
        c = msgs.control_t()
        c.op, c.controller = op, int(controller)
        return self._send("CONTROL", c, lambda s, q: s.control_seq == q, timeout, what)

    def stop(self, timeout=2.0):
        """CONTROL stop: STOPPED (HOLD commands) until resume(). Returns the acked seq."""
        return self._control(msgs.control_t.OP_STOP, timeout=timeout, what="CONTROL stop")

    def resume(self, timeout=2.0):
        """CONTROL resume: leave STOPPED. Returns the acked seq."""
        return self._control(msgs.control_t.OP_RESUME, timeout=timeout, what="CONTROL resume")

    def clear_fault(self, timeout=2.0):
        """CONTROL clear_fault: clear the latched fault (HOLD ends after fresh state)."""
        return self._control(msgs.control_t.OP_CLEAR_FAULT, timeout=timeout, what="CONTROL clear_fault")

    def reset_integrator(self, timeout=2.0):
        """CONTROL reset_integrator: zero the OSC's integrated error."""
        return self._control(msgs.control_t.OP_RESET_INTEGRATOR, timeout=timeout,
                             what="CONTROL reset_integrator")

    def switch_controller(self, name, timeout=2.0):
        """CONTROL switch_controller to 'osc', 'joint', 'floating' or 'sliding'."""
        key = str(name).lower()
        if key not in CONTROLLERS:
            raise ValueError(f"switch_controller: unknown controller {name!r}; one of {', '.join(CONTROLLERS)}")
        return self._control(msgs.control_t.OP_SWITCH_CONTROLLER, CONTROLLERS[key], timeout,
                             f"CONTROL switch_controller {key}")

    # ---- waiting ------------------------------------------------------------------------
    def wait_until_reached(self, tol, timeout):
        """Wait for the TARGET or PATH this client sent last (once STATUS has
        acknowledged it; others' do not count) to be reached: the error STATUS
        reports (error_pos, m, for task targets and paths; error_joint, rad, max
        over joints, for joint targets; on a path only once its last step is the
        set point) <= tol with ee_speed <= 10 tol per second, over three
        consecutive STATUS messages. Returns that final error. Raises
        TimeoutError after `timeout` wall seconds, FaultError on HOLD,
        SupersededError once another TARGET or PATH replaced it."""
        tol = _positive(tol, "tol")
        timeout = _positive(timeout, "timeout")
        if self._last is None:
            raise RuntimeError("wait_until_reached: this client has sent no target or path")
        kind, seq, joint = self._last
        end = time.monotonic() + timeout
        good, acked, last = 0, False, None
        with self._cv:
            seen = self._statuses[-1][0] if self._statuses else 0
            # STATUS messages since the send count too (the ack itself, the first ones)
            for idx, _, s in self._statuses:
                if s.target_seq == seq or s.path_seq == seq:
                    seen = idx - 1
                    break
            while True:
                if self._error is not None:
                    raise RuntimeError(f"armctl.client: LCM receive failed: {self._error}")
                for idx, _, s in list(self._statuses):
                    if idx <= seen:
                        continue
                    seen, last = idx, s
                    if s.mode == S.MODE_HOLD:
                        raise FaultError(s)
                    if kind == "target":
                        mine = s.target_seq == seq and s.path_steps == 0
                        newer = s.target_seq > seq
                    else:
                        mine = s.path_seq == seq and s.path_steps > 0
                        newer = s.path_seq > seq
                    if newer or (acked and not mine):
                        raise SupersededError(f"wait_until_reached: the {kind} seq {seq} was replaced "
                                              f"(STATUS target_seq {s.target_seq}, path_seq {s.path_seq})")
                    if not mine:
                        continue
                    acked = True
                    err = s.error_joint if joint else s.error_pos
                    at_end = kind == "target" or s.path_step >= s.path_steps - 1
                    if at_end and err <= tol and s.ee_speed <= 10 * tol:
                        good += 1
                        if good >= 3:
                            return float(err)
                    else:
                        good = 0
                left = end - time.monotonic()
                if left <= 0:
                    where = "not acknowledged" if not acked else (
                        f"error {(last.error_joint if joint else last.error_pos):.3g}, "
                        f"ee_speed {last.ee_speed:.3g}, path step {last.path_step}/{last.path_steps}")
                    raise TimeoutError(f"wait_until_reached: {kind} seq {seq} not reached within "
                                       f"{timeout:g} s to {tol:g} ({where})")
                self._cv.wait(min(left, 0.05))
