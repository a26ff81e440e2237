"""`make demo`: the whole stack on a UR5.

    tests/netns-run .venv/bin/python -m armctl.demo [--out out]     # what make demo runs
    .venv/bin/python -m armctl.demo --attach                           # processes already running

armsim (MuJoCo, lockstep) and armctld (OSC, lockstep) are started here
unless --attach; lcm-logger records the run. Through armctl.client the demo
then sends three PATHs (linear position profile, gaussian velocity profile,
position and orientation controlled), one after the other, each waited for
with wait_until_reached. For each it prints the arrival time (control clock
from acceptance to reached), the final position and orientation errors (the
forward kinematics of armsim's last STATE against the goal) and the largest
distance of the controlled point from the straight line start -> goal
(every logged STATE). It writes out/demo.png (armsim's snapshot at exit, the
goals and straight lines drawn as markers sent on <P>_SIM) and
out/tracking.png (armctl plot's panels of the logged run), then stops
everything (SIGINT / SIGTERM, exit codes checked). Exit 0 iff every target
was reached within the tolerances printed."""
import argparse
import math
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

import numpy as np

from . import arms, msgs, transformations
from . import auth as _auth
from ._lib import REPO, build_dir
from .client import Client, FaultError
from .path_planners import position_profiles as pp, velocity_profiles as vp

# Goals relative to the start: position step (m) and a turn about world z (rad).
GOALS = (((0.15, -0.15, -0.15), 0.5), ((-0.05, -0.30, 0.05), -0.4), ((0.0, 0.0, 0.0), 0.0))
TOL_POS = 1e-3      # m, wait_until_reached's tolerance and the reported pass mark
TOL_ORIENT = 0.01   # rad
MAX_VELOCITY = 0.3  # m/s
MAX_ANGULAR = 1.0   # rad/s


def rotz(quat, angle):
    return transformations.quaternion_multiply(
        transformations.quaternion_about_axis(angle, [0, 0, 1]), quat)


def seg_distance(p, a, b):
    """Distances of points p (k x 3) from the segment a-b."""
    ab = b - a
    L2 = float(ab @ ab)
    s = np.clip(((p - a) @ ab) / L2, 0, 1) if L2 > 0 else np.zeros(len(p))
    return np.linalg.norm(p - (a + s[:, None] * ab), axis=1)


class Procs:
    def __init__(self):
        self.procs = []

    def start(self, name, cmd):
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        p.name = name
        self.procs.append(p)
        return p

    def stop(self, p, sig):
        if p.poll() is None:
            p.send_signal(sig)
        try:
            p.wait(10)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
        err = p.stderr.read().strip() if p.stderr else ""
        return p.returncode, err

    def close(self):
        for p in reversed(self.procs):
            if p.poll() is None:
                self.stop(p, signal.SIGTERM)


def send_markers(c, lc, legs, seq):
    """Spheres at the goals and capsules along the straight lines, on <P>_SIM."""
    m = msgs.sim_command_t()
    m.utime, m.seq, m.op = int(time.time() * 1e6), seq, m.OP_MARKERS
    m.marker_kind, m.marker_pos, m.marker_to = [0] * 32, [[0.0] * 3 for _ in range(32)], [[0.0] * 3 for _ in range(32)]
    m.marker_radius, m.marker_rgba = [0.0] * 32, [[0.0] * 4 for _ in range(32)]
    colours = ([1.0, 0.2, 0.2, 1.0], [0.2, 0.8, 0.2, 1.0], [0.2, 0.4, 1.0, 1.0])
    k = 0
    for i, (a, b) in enumerate(legs):
        m.marker_kind[k], m.marker_pos[k], m.marker_radius[k] = m.MARKER_SPHERE, list(b), 0.025
        m.marker_rgba[k] = colours[i % 3]
        k += 1
        if np.linalg.norm(b - a) > 1e-6:
            m.marker_kind[k], m.marker_pos[k], m.marker_to[k] = m.MARKER_CAPSULE, list(a), list(b)
            m.marker_radius[k], m.marker_rgba[k] = 0.006, colours[i % 3][:3] + [0.6]
            k += 1
    m.n_markers = k
    d0 = c.driver(timeout=2.0).aux_applied
    ch = msgs.channel(c.prefix, "SIM")
    lc.publish(ch, _auth.sign(c.auth, ch, m.encode()))   # with a key, armsim drops an unsigned one
    end = time.monotonic() + 2.0
    while time.monotonic() < end:
        if c.driver(timeout=1.0).aux_applied > d0:
            return True
    return False


def logger_url_args():
    """lcm-logger's --lcm-url for $LCM_DEFAULT_URL with a 4 MB socket buffer (as far
    as net.core.rmem_max allows): ~0.4 s of a lockstep pair's ~10 k messages/s
    while the logger waits for a CPU. [] when the URL is not udpm."""
    url = os.environ.get("LCM_DEFAULT_URL", "")
    if not url.startswith("udpm://"):
        return []
    return [f"--lcm-url={url}{'&' if '?' in url else '?'}recv_buf_size=4194304"]


def wait_logged(path, channel, utime, timeout):
    """True once the lcm log at path holds a STATE on channel with utime >= utime
    (read incrementally; an event still being written is re-read next time)."""
    import lcm
    pos, end = 0, time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            log = lcm.EventLog(str(path), "r")
        except IOError:
            log = None
        if log is not None:
            try:
                log.seek(pos)
                while True:
                    e = log.read_next_event()
                    if e is None:
                        break
                    pos = log.tell()
                    if e.channel == channel and msgs.decode(msgs.state_t, e.data).utime >= utime:
                        return True
            except (IOError, ValueError, msgs.DecodeError):
                pass   # a half-written event at the end: read again from pos
            finally:
                log.close()
        time.sleep(0.1)
    return False


def run(args):
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    bindir = build_dir() / "bin"
    prefix = (args.prefix or args.arm).upper()
    log = out / "demo.lcmlog"
    snap = out / "demo.png"
    for f in (log, snap, out / "tracking.png"):
        f.unlink(missing_ok=True)
    procs = Procs()
    t_wall = time.monotonic()
    ok = True
    try:
        if not args.attach:
            for exe in ("armsim", "armctld"):
                if not (bindir / exe).exists():
                    sys.exit(f"demo: {bindir / exe} not built; run make")
            keyed = ["--key", args.key] if args.key else []
            # the lockstep pair runs as fast as the CPU lets it (~10 k messages/s);
            # niced, it yields to lcm-logger, which on a busy machine otherwise
            # loses whole seconds of them from its socket buffer (measured)
            nice = ["nice", "-n", "5"]
            sim = procs.start("armsim", nice + [str(bindir / "armsim"), "--arm", args.arm, "--prefix", prefix,
                                                "--clock", "lockstep", "--quiet", "--snapshot", str(snap)] + keyed)
            dmn = procs.start("armctld", nice + [str(bindir / "armctld"), "--arm", args.arm, "--prefix", prefix,
                                                 "--clock", "lockstep", "--quiet", "--stale-ms", "2000"] + keyed)
            # (stale timeout 2 s, not lockstep's 0.5 s: a machine loaded enough to pause
            # the simulator that long should not fault the demo)
        logger = shutil.which("lcm-logger", path="/usr/bin:" + os.environ.get("PATH", ""))
        lg = procs.start("lcm-logger", [logger, "-q", "--force", "-c", f"{prefix}_.*"] + logger_url_args()
                         + [str(log)])
        c = Client(prefix, key=args.key)
        import lcm
        lc = lcm.LCM()
        try:
            st = c.status(timeout=10)
            end = time.monotonic() + 20   # armctld may go stale waiting for armsim's first state
            while (st.state_seq < 0 or st.mode == st.MODE_HOLD) and time.monotonic() < end:
                st = c.status(timeout=10)
            if st.fault:
                c.clear_fault()
            info = c.info(timeout=3)
            arm = arms.load(info.arm_name)
            q = c.state(timeout=2).q
            x0 = arm.Tx("EE", q)
            quat0 = arm.quaternion("EE", q)
            goals = [(x0 + np.array(dx), rotz(quat0, dth)) for dx, dth in GOALS]
            legs = [(x0 if i == 0 else goals[i - 1][0], g[0]) for i, g in enumerate(goals)]
            markers = send_markers(c, lc, legs, msgs.client_seq0())
            print(f"demo: {info.arm_name} under armctld ({'attached' if args.attach else 'lockstep'}), "
                  f"start x0 = {np.round(x0, 4).tolist()} m; markers {'drawn' if markers else 'NOT acknowledged'}")
            ok &= markers
            results = []
            for i, (xg, qg) in enumerate(goals):
                seq = c.send_path(xg, MAX_VELOCITY, pos_profile=pp.Linear(),
                                  vel_profile=vp.Gaussian(dt=0.001, acceleration=1.0),
                                  target_orientation=qg, max_angular_velocity=MAX_ANGULAR)
                t_acc = c.last_ack.state_utime   # the STATUS that acknowledged it
                try:
                    c.wait_until_reached(TOL_POS, args.timeout)
                except FaultError as e:
                    print(f"demo: target {i + 1}: {e}")
                    ok = False
                    break
                s = c.status()
                while s.error_orient > TOL_ORIENT and s.state_utime - (t_acc or 0) < 10e6:
                    s = c.status()    # orientation settles a little after the position
                q = c.state().q
                ep = float(np.linalg.norm(arm.Tx("EE", q) - xg))
                eo = float(transformations.quaternion_angle(arm.quaternion("EE", q), qg))
                results.append({"seq": seq, "t_acc": t_acc, "t_arr": s.state_utime, "ep": ep, "eo": eo,
                                "a": legs[i][0], "b": xg})
        finally:
            c.close()
        # lcm-logger writes what its socket buffer holds only as it gets a CPU:
        # let it catch up with the last arrival before it is stopped (a stop
        # drops the unread backlog; under load that was the whole last path)
        if results and not wait_logged(log, msgs.channel(prefix, "state"), results[-1]["t_arr"], 15.0):
            print("demo: lcm-logger did not catch up within 15 s; its log ends early")
        # stop: the logger first (so the log ends cleanly), then the daemon, then armsim
        rc, err = procs.stop(lg, signal.SIGINT)
        if rc != 0:
            print(f"demo: lcm-logger exited {rc}: {err}")
            ok = False
        if not args.attach:
            for p in (dmn, sim):
                rc, err = procs.stop(p, signal.SIGTERM)
                if rc != 0:
                    print(f"demo: {p.name} exited {rc}: {err[-300:]}")
                    ok = False
    finally:
        procs.close()

    from .cli.plot import read_log, plot
    data = read_log(log, prefix)
    st_t, states = data["state"]["t"], data["state"]["q"]
    t0 = data["t0_us"]
    for i, r in enumerate(results):
        ta, tb = (r["t_acc"] - t0) * 1e-6, (r["t_arr"] - t0) * 1e-6
        sel = (st_t >= ta) & (st_t <= tb)
        pts = np.array([arm.Tx("EE", qq) for qq in states[sel]]) if sel.any() else np.zeros((0, 3))
        dev = float(seg_distance(pts, r["a"], r["b"]).max()) if len(pts) else float("nan")
        good = r["ep"] <= TOL_POS and r["eo"] <= TOL_ORIENT and len(pts) > 10
        ok &= good
        print(f"target {i + 1}: arrival {tb - ta:.3f} s  final position error {r['ep'] * 1e3:.3f} mm  "
              f"orientation error {r['eo']:.4f} rad  max deviation from straight line "
              f"{dev * 1e3:.2f} mm  ({len(pts)} states){'' if good else '  FAILED'}")
    t_from = max(0.0, (results[0]["t_acc"] - t0) * 1e-6 - 0.5) if results else None
    plot(data, out / "tracking.png", title=f"{prefix}: three linear / gaussian paths with orientation, "
                                           "planned vs actual", t_from=t_from)
    print(f"demo: wrote {out / 'tracking.png'}" + (f" and {snap}" if snap.exists() else
                                                    " (the picture is armsim's --snapshot, written when it exits)"))
    if not args.attach and not snap.exists():
        ok = False
    print(f"demo: {'ok' if ok and len(results) == len(GOALS) else 'FAILED'} in "
          f"{time.monotonic() - t_wall:.1f} s wall")
    return 0 if ok and len(results) == len(GOALS) else 1


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m armctl.demo", description=__doc__.split("\n\n")[1],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--arm", default="ur5", help="arm (default ur5)")
    ap.add_argument("--prefix", help="channel prefix (default: the arm in capitals)")
    ap.add_argument("--out", default=str(REPO / "out"), help="output folder (default <repo>/out)")
    ap.add_argument("--attach", action="store_true",
                    help="use an armsim and armctld already running (e.g. realtime, by hand)")
    ap.add_argument("--timeout", type=float, default=30.0, help="wall seconds per target (default 30)")
    ap.add_argument("--key", metavar="FILE",
                    help="authenticate every message (armsim, armctld and this client get the key file)")
    args = ap.parse_args(argv)
    url = os.environ.get("LCM_DEFAULT_URL", "")
    if not args.attach and not url.startswith("udpm://") or (not args.attach and "ttl=0" not in url):
        sys.exit("demo: run it inside tests/netns-run (make demo does), or start armsim and armctld "
                 "yourself and use --attach")
    try:
        return run(args)
    except (TimeoutError, RuntimeError, ValueError, KeyError) as e:
        print(f"demo: {type(e).__name__}: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
