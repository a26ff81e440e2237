"""`armctl plot LOG`: tracking plots from an lcm-logger log of one prefix.

Panels (top to bottom): target vs actual position of the controlled point
(STATUS x against the TARGET positions and the PATHs planned again here by
the C planner, armctl.path_planners, from the accepted requests), tracking
errors (STATUS error_pos / error_orient / error_joint), joint torques
(COMMAND tau) and loop timing (STATUS compute median / max, wake-up jitter,
mean period). Time is the daemon's control clock (simulated time in
lockstep), seconds from the first STATUS. `read_log` and `plot` are what the
demo uses for out/tracking.png."""
import collections
import pathlib

import numpy as np

from . import EXIT_OK, UsageError
from .. import msgs

PANELS = ("position", "errors", "torques", "timing")


def _prefix_of(channels, path):
    pre = sorted(c[:-len("_STATUS")] for c in channels if c.endswith("_STATUS"))
    if not pre:
        raise UsageError(f"{path}: no <PREFIX>_STATUS channel in the log ("
                         + (f"channels: {', '.join(sorted(channels))}; " if channels else "no events; ")
                         + "was armctld running while lcm-logger recorded?)")
    if len(pre) > 1:
        raise UsageError(f"several prefixes in the log ({', '.join(pre)}): choose one with --prefix")
    return pre[0]


def read_log(path, prefix=None):
    """Decode one prefix's messages of an lcm-logger log into arrays:
    {'prefix', 'status': {field: array}, 'command': {'t','tau'}, 'state': {'t','q'},
     'targets': [(t, target_t)], 'paths': [(t, path_request_t, status at acceptance)],
     'info': arm_info_t or None}. Times are control-clock seconds."""
    import lcm
    path = pathlib.Path(path)
    if not path.is_file():
        raise UsageError(f"{path}: no such file")
    try:
        log = lcm.EventLog(str(path), "r")
    except (IOError, OSError, ValueError) as e:
        raise UsageError(f"{path}: not an LCM log ({e})") from None
    raw = collections.defaultdict(list)
    try:
        for ev in log:
            raw[ev.channel].append(ev.data)
    except (IOError, OSError, ValueError):
        pass   # a log cut short by the logger's exit: keep what was read
    finally:
        log.close()
    prefix = (prefix or _prefix_of(raw, path)).upper()
    ch = lambda k: f"{prefix}_{k}"
    if not raw.get(ch("STATUS")):
        raise UsageError(f"{path}: no {ch('STATUS')} messages (channels: {', '.join(sorted(raw)) or 'none'})")

    def dec(kind, cls):
        out = []
        for d in raw.get(ch(kind), []):
            try:
                out.append(msgs.decode(cls, d))
            except msgs.DecodeError:
                pass
        return out

    sts = sorted(dec("STATUS", msgs.status_t), key=lambda s: s.seq)
    sts = [s for s in sts if s.state_utime >= 0]
    if not sts:
        raise UsageError(f"{path}: {ch('STATUS')} never saw a state")
    t0 = sts[0].state_utime
    st = {"t": np.array([(s.state_utime - t0) * 1e-6 for s in sts])}
    for f in ("error_pos", "error_orient", "error_joint", "ee_speed", "compute_median_us",
              "compute_max_us", "jitter_median_us", "jitter_max_us", "period_mean_us", "mode",
              "path_step", "path_steps"):
        st[f] = np.array([getattr(s, f) for s in sts], dtype=float)
    st["x"] = np.array([s.x for s in sts])
    cmds = dec("COMMAND", msgs.command_t)
    cmds = [c for c in cmds if c.state_utime >= t0]
    n = cmds[0].n if cmds else 0
    command = {"t": np.array([(c.state_utime - t0) * 1e-6 for c in cmds]),
               "tau": np.array([c.tau[:n] for c in cmds]).reshape(len(cmds), n)}
    states = dec("STATE", msgs.state_t)
    state = {"t": np.array([(s.utime - t0) * 1e-6 for s in states]),
             "q": np.array([s.q[:s.n] for s in states]) if states else np.zeros((0, 0))}

    def accepted(kind, field, m):
        for s in sts:
            if getattr(s, field) == m.seq:
                return s
        return None

    targets = []
    for m in dec("TARGET", msgs.target_t):
        s = accepted("TARGET", "target_seq", m)
        if s is not None:
            targets.append(((s.state_utime - t0) * 1e-6, m))
    paths = []
    for m in dec("PATH", msgs.path_request_t):
        s = accepted("PATH", "path_seq", m)
        if s is not None:
            paths.append(((s.state_utime - t0) * 1e-6, m, s))
    infos = raw.get(ch("INFO"), [])
    info = msgs.normalize(msgs.arm_info_t.decode(infos[-1])) if infos else None
    return {"prefix": prefix, "status": st, "command": command, "state": state,
            "targets": targets, "paths": paths, "info": info, "t0_us": t0}


def planner_for(req):
    """The armctl.path_planners PathPlanner a path_request_t describes."""
    from ..path_planners import PathPlanner, position_profiles as pp, velocity_profiles as vp
    r = req
    if r.pos_profile == r.POS_LINEAR:
        pos = pp.Linear(r.n_sample_points)
    elif r.pos_profile == r.POS_SIN_CURVE:
        pos = pp.SinCurve([a for a, on in zip("xyz", r.sin_axes) if on], r.sin_cycles, r.n_sample_points)
    elif r.pos_profile == r.POS_ELLIPSE:
        pos = pp.Ellipse(r.ellipse_stretch, "".join("xyz"[i] for i in r.ellipse_plane), r.n_sample_points)
    else:
        k = r.points_n
        pos = pp.FromPoints(r.points_t[:k], np.array(r.points[:k]), r.n_sample_points)
    if r.vel_profile == r.VEL_GAUSSIAN:
        vel = vp.Gaussian(r.dt, r.acceleration, r.gauss_n_sigma)
    else:
        vel = vp.Linear(r.dt, r.acceleration)
    return PathPlanner(pos, vel, axes=msgs.EULER_AXES[r.euler_axes])


def planned_path(req, start_x, start_quat=None):
    """(times, positions) of the PATH as the daemon plans it: from start_x (and
    start_quat [w x y z] of the controlled frame, needed for the timing when an
    orientation is controlled under an angular speed limit) when the request
    starts from the current pose."""
    r = req
    plan = planner_for(r)
    start = list(start_x) if r.start_from_current else r.start_position
    o0 = o1 = None   # the daemon plans orientations as quaternions
    if r.orient_repr != r.ORIENT_NONE:
        from .. import transformations
        axes = msgs.EULER_AXES[r.euler_axes]
        quat = lambda q, e: list(q) if r.orient_repr == r.ORIENT_QUAT else \
            list(transformations.quaternion_from_euler(*e, axes=axes))
        o0, o1 = quat(r.start_quat, r.start_euler), quat(r.target_quat, r.target_euler)
        if r.start_from_current:
            # the timing needs the measured start (no arm model: as if position only)
            o0, o1 = (None, None) if start_quat is None else (list(start_quat), o1)
    plan.generate_path(start, r.target_position, r.max_velocity, start_orientation=o0,
                       target_orientation=o1, start_velocity=r.start_velocity,
                       target_velocity=r.target_velocity,
                       max_angular_velocity=r.max_angular_velocity or None)
    return plan.times, plan.position_path


def _start_quat(data, t_accept, req):
    """Orientation of the path's controlled frame at acceptance, from STATE and
    the arm's forward kinematics (None if the log has no STATE / INFO)."""
    info, state = data["info"], data["state"]
    if info is None or not len(state["t"]):
        return None
    try:
        from .. import arms
        arm = arms.load(info.arm_name)
        name = "EE" if req.ref_frame < 0 else info.frame_names[req.ref_frame]
        k = int(np.searchsorted(state["t"], t_accept))
        return arm.quaternion(name, state["q"][min(k, len(state["t"]) - 1)])
    except Exception:
        return None


def plot(data, out, title=None, t_from=None):
    """Write the four panels (PANELS) of read_log's data to out (PNG), the time axis
    from t_from (s, control clock; default the whole log); returns the figure."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    st, cmd = data["status"], data["command"]
    t = st["t"]
    fig, ax = plt.subplots(4, 1, figsize=(10, 12), sharex=True, constrained_layout=True)
    a = ax[0]
    colours = ("tab:red", "tab:green", "tab:blue")
    for i, c in enumerate("xyz"):
        a.plot(t, st["x"][:, i], color=colours[i], label=f"{c} actual")
    # each set point lasts until the next TARGET or PATH replaces it
    starts = sorted([ta for ta, _ in data["targets"]] + [ta for ta, _, _ in data["paths"]])
    until = lambda ta: next((u for u in starts if u > ta), t[-1])
    first = True
    for ta, tg in data["targets"]:
        if tg.kind != tg.KIND_TASK:
            continue
        for i in range(3):
            a.plot([ta, until(ta)], [tg.position[i]] * 2, ls=":", color=colours[i],
                   label="target" if first and i == 0 else None)
        first = False
    first = True
    for ta, req, s in data["paths"]:
        tp, xp = planned_path(req, s.x, _start_quat(data, ta, req))
        keep = ta + tp <= until(ta)
        for i in range(3):
            a.plot(np.append(ta + tp[keep], until(ta)), np.append(xp[keep, i], xp[-1, i]), ls="--",
                   color=colours[i], lw=1.2, label="planned path" if first and i == 0 else None)
        first = False
    a.set_ylabel("position (m)")
    a.set_title(title or f"{data['prefix']}: controlled point, target vs actual")
    a.legend(loc="upper right", ncol=3, fontsize=8)
    a = ax[1]
    a.semilogy(t, np.maximum(st["error_pos"], 1e-9), label="position error (m)")
    a.semilogy(t, np.maximum(st["error_orient"], 1e-9), label="orientation error (rad)")
    if np.any(st["error_joint"] > 0):
        a.semilogy(t, np.maximum(st["error_joint"], 1e-9), label="joint error (rad)")
    a.set_ylabel("error")
    a.set_title("tracking errors (STATUS)")
    a.legend(loc="upper right", fontsize=8)
    a = ax[2]
    for j in range(cmd["tau"].shape[1]):
        a.plot(cmd["t"], cmd["tau"][:, j], lw=0.8, label=f"joint {j}")
    a.set_ylabel("torque (N.m)")
    a.set_title("commanded torques (COMMAND)")
    if cmd["tau"].shape[1]:
        a.legend(loc="upper right", ncol=6, fontsize=8)
    a = ax[3]
    a.plot(t, st["compute_median_us"], label="compute median")
    a.plot(t, st["compute_max_us"], label="compute max")
    a.plot(t, st["jitter_median_us"], label="jitter median")
    a.plot(t, st["jitter_max_us"], label="jitter max")
    a.plot(t, st["period_mean_us"], label="mean period")
    a.set_yscale("symlog", linthresh=1.0)
    a.set_ylabel("us")
    a.set_xlabel("control clock (s)")
    a.set_title("loop timing (STATUS window)")
    a.legend(loc="upper right", ncol=5, fontsize=8)
    if t_from is not None:
        ax[0].set_xlim(t_from, t[-1])
    for a, name in zip(ax, PANELS):
        a.set_gid(name)
        a.grid(True, alpha=0.3)
    fig.savefig(out, dpi=80)
    return fig


def run(args):
    data = read_log(args.log, args.prefix)
    out = args.output or str(pathlib.Path(args.log).with_suffix(".png"))
    try:
        plot(data, out)
    except OSError as e:
        raise UsageError(f"cannot write {out}: {e}") from None
    st = data["status"]
    print(f"armctl plot: {out}: {data['prefix']}, {len(st['t'])} STATUS over {st['t'][-1]:.2f} s, "
          f"{len(data['command']['t'])} COMMAND, {len(data['targets'])} targets, {len(data['paths'])} paths")
    return EXIT_OK


def add_parser(sub):
    p = sub.add_parser("plot", help="tracking plots from an lcm-logger log",
                       description="Plot one prefix of an lcm-logger log: target vs actual position "
                       "(planned paths included), tracking errors, joint torques, loop timing.",
                       epilog="Record with: lcm-logger -f run.lcmlog (then Ctrl-C); "
                       "plot with: armctl plot run.lcmlog -o run.png")
    p.add_argument("log", metavar="LOG", help="lcm-logger log file")
    p.add_argument("--prefix", help="channel prefix (default: the only <PREFIX>_STATUS in the log)")
    p.add_argument("-o", "--output", help="PNG to write (default LOG with .png)")
    p.set_defaults(func=run)
