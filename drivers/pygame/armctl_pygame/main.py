"""armctl-pygame: the pygame driver (planar plant over LCM) and its viewer.

    armctl-pygame --plant threejoint [--clock realtime|lockstep] [--prefix P]
                  [--integrator rk4|euler] [--substeps N] [--watchdog-ms MS]
                  [--duration S] [--external-force FX,FY,FZ] [--key FILE]
                  [--view | --snapshot FILE | --record DIR] [--view-only --plane xy|xz|yz]
"""
import argparse
import math
import os
import sys


def parse(argv):
    ap = argparse.ArgumentParser(prog="armctl-pygame", description=__doc__.split("\n\n")[0])
    ap.add_argument("--plant", metavar="ARM", required=True,
                    help="shipped arm name (onejoint, twojoint, threejoint, demo_vertical2) or a model file")
    ap.add_argument("--prefix", help="LCM channel prefix (default: the arm's name in capitals)")
    ap.add_argument("--clock", choices=("realtime", "lockstep"), default="realtime")
    ap.add_argument("--integrator", choices=("rk4", "euler"), default="rk4")
    ap.add_argument("--substeps", type=int, default=1, help="integrator substeps per 1 ms period")
    ap.add_argument("--watchdog-ms", type=float, default=50.0,
                    help="realtime: COMMAND silence before the safe action; lockstep: re-publish timeout")
    ap.add_argument("--damping", type=float, default=20.0, help="joint damping of the safe action, N.m.s/rad")
    ap.add_argument("--external-force", metavar="FX,FY,FZ", type=force,
                    help="a constant world-frame force (N) on every link's centre of mass, a disturbance "
                         "(abr_control's fake gravity in force_osc_xy_integrated_error)")
    ap.add_argument("--duration", type=float, default=0.0, help="stop after S simulated seconds (0: run)")
    ap.add_argument("--url", default=None, help="LCM URL (default: $LCM_DEFAULT_URL)")
    ap.add_argument("--sched-fifo", metavar="PRIO", type=int,
                    help="realtime: run the plant (not its viewer) under SCHED_FIFO at PRIO, as armctld "
                         "--sched-fifo (a warning if not permitted); the plant sleeps between its periods")
    ap.add_argument("--key", metavar="FILE",
                    help="authenticate (lcmtypes/README.md \"Authentication\"): sign STATE, accept only "
                         "COMMANDs with a valid MAC; the viewer signs what it sends and draws only "
                         "authenticated messages")
    ap.add_argument("--quiet", action="store_true")
    v = ap.add_argument_group("viewer (its own process; headless without $DISPLAY)")
    v.add_argument("--view", action="store_true", help="open the viewer next to the plant")
    v.add_argument("--view-only", action="store_true",
                   help="no plant: watch <PREFIX>_STATE of another driver (e.g. armsim's ur5) with --plant's model")
    v.add_argument("--plane", choices=("xy", "xz", "yz"), help="projection (default: the arm's own plane)")
    v.add_argument("--snapshot", metavar="PNG", help="write the last frame on exit (implies --view)")
    v.add_argument("--record", metavar="DIR", help="write every frame as DIR/frameNNNNNN.png (implies --view)")
    v.add_argument("--click", metavar="U,V", help="inject one click at that point (tests, demos)")
    v.add_argument("--fps", type=float, default=30.0)
    v.add_argument("--ready", metavar="FILE",
                   help="the viewer creates FILE once it listens and has drawn a STATE (for scripts that "
                        "must not send a PATH or TARGET before the viewer can see it)")
    a = ap.parse_args(argv)
    if a.substeps < 1:
        ap.error(f"--substeps must be >= 1, not {a.substeps}")
    if not a.watchdog_ms > 0:
        ap.error(f"--watchdog-ms must be > 0, not {a.watchdog_ms}")
    if not a.damping >= 0:
        ap.error(f"--damping must be >= 0, not {a.damping}")
    if not a.duration >= 0:
        ap.error(f"--duration must be >= 0, not {a.duration}")
    if a.sched_fifo is not None and not 1 <= a.sched_fifo <= 99:
        ap.error(f"--sched-fifo must be 1..99, not {a.sched_fifo}")
    if not a.fps > 0:
        ap.error(f"--fps must be > 0, not {a.fps}")
    if a.snapshot or a.record or a.click or a.ready:
        a.view = True
    return a


def force(s):
    try:
        v = [float(x) for x in s.split(",")]
    except ValueError:
        v = []
    if len(v) != 3 or not all(math.isfinite(x) for x in v):
        raise argparse.ArgumentTypeError(f"three finite numbers FX,FY,FZ (N), not {s!r}")
    return v


def viewer_args(a, prefix):
    out = ["--arm", a.plant, "--prefix", prefix, "--fps", str(a.fps)]
    for k in ("plane", "snapshot", "record", "click", "ready", "key"):
        if getattr(a, k):
            out += ["--" + k, getattr(a, k)]
    return out


def load_arm(spec):
    from armctl import arms
    try:
        return arms.load(spec)
    except Exception as e:   # unknown name, unreadable or non-model file: one clear line
        raise SystemExit(f"armctl-pygame: --plant {spec}: {e}") from None


def main(argv=None):
    a = parse(sys.argv[1:] if argv is None else argv)
    try:
        import lcm
        from .driver import Driver
        from .plant import Plant
    except (ImportError, OSError) as e:   # armctl's C library not built, lcm missing
        raise SystemExit(f"armctl-pygame: {e}") from None
    arm = load_arm(a.plant)
    prefix = (a.prefix or arm.name).upper()
    if a.view_only:
        from . import viewer
        return viewer.main(viewer_args(a, prefix) + (["--duration", str(a.duration)] if a.duration else []))
    try:
        lc = lcm.LCM(a.url) if a.url else lcm.LCM()
    except Exception as e:
        raise SystemExit(f"armctl-pygame: cannot open LCM ({a.url or os.environ.get('LCM_DEFAULT_URL', 'default URL')}): {e}") \
            from None
    plant = Plant(arm, dt=0.001, integrator=a.integrator, substeps=a.substeps, safe_damping=a.damping,
                  external_force=a.external_force)
    try:
        drv = Driver(plant, lc, prefix, lockstep=a.clock == "lockstep", watchdog_ms=a.watchdog_ms,
                     duration=a.duration, key=a.key)
    except ValueError as e:   # the key file: its name and the fault, from the C
        raise SystemExit(f"armctl-pygame: {e}") from None
    drv.install_signals()
    if not a.quiet:
        print(f"armctl-pygame: {arm.name} ({arm.ndof} joints), {a.clock} clock, {a.integrator} x{a.substeps}, "
              f"channels {drv.ch_state} / {prefix}_COMMAND", file=sys.stderr)
    view = None
    if a.view:
        import subprocess
        view = subprocess.Popen([sys.executable, "-m", "armctl_pygame.viewer"] + viewer_args(a, prefix))
    if a.sched_fifo is not None:
        # after the viewer started: a child would inherit the policy
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(a.sched_fifo))
        except OSError as e:
            print(f"armctl-pygame: warning: SCHED_FIFO {a.sched_fifo} not permitted ({e}); running without",
                  file=sys.stderr)
    try:
        drv.run()
    finally:
        if view is not None:
            if view.poll() is None:
                view.terminate()
            try:
                view.wait(10)
            except subprocess.TimeoutExpired:
                view.kill()
                view.wait()
    return 0


if __name__ == "__main__":
    sys.exit(main())
