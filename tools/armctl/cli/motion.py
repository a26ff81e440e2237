"""`armctl reach` and `armctl path`: one TARGET or PATH, then wait until reached."""
import argparse
import time

from . import EXIT_OK, UsageError, add_bus_args, floats, make_client, positive


def _pose_args(p):
    p.add_argument("pose", metavar="X Y Z [A B G]", nargs="+", type=float,
                   help="target position, m, world frame; optionally Euler angles, rad, under --axes")
    p.add_argument("--axes", default="rxyz", help="Euler axis code of A B G (default rxyz, abr_control's)")
    p.add_argument("--ref-frame", default="EE", help="controlled frame, a name from INFO (default EE)")
    p.add_argument("--offset", type=lambda s: floats(s, 3, "--offset"), metavar="X,Y,Z",
                   help="controlled point in ref-frame coordinates, m (default 0,0,0)")
    p.add_argument("--ctrlr-dof", metavar="LETTERS",
                   help="controlled DOF, letters of xyzabg (default xyz, or xyzabg with A B G)")
    p.add_argument("--tol", type=positive, default=1e-3, help="position tolerance, m (default 0.001)")
    p.add_argument("--timeout", type=positive, default=30.0,
                   help="wall seconds to wait until reached (default 30)")
    p.add_argument("--no-wait", action="store_true", help="return once the daemon acknowledged it")


def _split_pose(args):
    if len(args.pose) not in (3, 6):
        raise UsageError(f"give X Y Z or X Y Z A B G, got {len(args.pose)} numbers")
    return args.pose[:3], (args.pose[3:] if len(args.pose) == 6 else None)


def _wait(c, args, what, seq, t0):
    print(f"{c.prefix}: {what} seq {seq} acknowledged")
    if args.no_wait:
        return EXIT_OK
    s0 = c.status()
    err = c.wait_until_reached(args.tol, args.timeout)
    s = c.status()
    sim = (s.state_utime - s0.state_utime) * 1e-6
    print(f"{c.prefix}: reached: position error {err * 1e3:.3f} mm, orientation error "
          f"{s.error_orient:.4f} rad, after {time.monotonic() - t0:.2f} s wall "
          f"({sim:.2f} s control clock)")
    return EXIT_OK


def reach(args):
    xyz, abg = _split_pose(args)
    with make_client(args) as c:
        t0 = time.monotonic()
        seq = c.send_target(xyz, abg=abg, ctrlr_dof=args.ctrlr_dof, ref_frame=args.ref_frame,
                            offset=args.offset, axes=args.axes)
        return _wait(c, args, "TARGET", seq, t0)


def path(args):
    from ..path_planners import position_profiles as pp, velocity_profiles as vp
    xyz, abg = _split_pose(args)
    if args.pos_profile == "linear":
        pos = pp.Linear()
    elif args.pos_profile == "sin":
        pos = pp.SinCurve(axes=list(args.sin_axes), cycles=args.sin_cycles)
    else:
        pos = pp.Ellipse(horz_stretch=args.ellipse_stretch, plane=args.ellipse_plane)
    vcls = vp.Gaussian if args.vel_profile == "gaussian" else vp.Linear
    kw = {"n_sigma": args.n_sigma} if args.vel_profile == "gaussian" else {}
    vel = vcls(dt=args.dt, acceleration=args.acceleration, **kw)
    start_o = None
    if args.start_orientation is not None:
        start_o = args.start_orientation
    with make_client(args) as c:
        t0 = time.monotonic()
        seq = c.send_path(xyz, args.max_velocity, pos_profile=pos, vel_profile=vel,
                          start_position=args.start, start_orientation=start_o,
                          target_orientation=abg, start_velocity=args.start_velocity,
                          target_velocity=args.target_velocity,
                          max_angular_velocity=args.max_angular_velocity, axes=args.axes,
                          ctrlr_dof=args.ctrlr_dof, ref_frame=args.ref_frame, offset=args.offset)
        return _wait(c, args, "PATH", seq, t0)


def add_parsers(sub):
    p = sub.add_parser("reach", help="send a task-space TARGET and wait until it is reached",
                       description="Send a task-space TARGET (the OSC's) to armctld and wait until "
                       "STATUS shows it reached (Client.wait_until_reached: position error <= --tol "
                       "with ee_speed <= 10 tol over three STATUS).",
                       epilog="Example: armctl reach ur5 0.1 0.4 0.5 0 0 1.57")
    add_bus_args(p)
    _pose_args(p)
    p.set_defaults(func=reach)

    p = sub.add_parser("path", help="send a PATH (planned and followed by the daemon) and wait",
                       description="Send a PATH request: the daemon plans abr_control's "
                       "PathPlanner(position profile, velocity profile) from where the arm is (or "
                       "--start) to X Y Z [A B G] and follows it; then wait until its last step is "
                       "reached.",
                       epilog="Example: armctl path ur5 0.1 0.4 0.5 0 0 1.57 --max-velocity 0.3 "
                       "--pos-profile ellipse --ellipse-stretch 0.3")
    add_bus_args(p)
    _pose_args(p)
    p.add_argument("--max-velocity", type=positive, default=0.3, help="cruise speed, m/s (default 0.3)")
    p.add_argument("--start", type=lambda s: floats(s, 3, "--start"), metavar="X,Y,Z",
                   help="start position, m (default: where the daemon measures the arm)")
    p.add_argument("--start-orientation", type=lambda s: floats(s, None, "--start-orientation"),
                   metavar="A,B,G", help="start orientation with --start (default: the target's)")
    p.add_argument("--start-velocity", type=float, default=0.0, help="m/s (default 0)")
    p.add_argument("--target-velocity", type=float, default=0.0, help="m/s (default 0)")
    p.add_argument("--max-angular-velocity", type=float, default=None,
                   help="angular speed limit, rad/s (default none)")
    p.add_argument("--pos-profile", choices=("linear", "sin", "ellipse"), default="linear",
                   help="position profile (default linear)")
    p.add_argument("--sin-axes", default="x", help="sin: axes following a sine, letters of xyz (default x)")
    p.add_argument("--sin-cycles", type=lambda s: floats(s, 3, "--sin-cycles"), default=[1, 1, 1],
                   metavar="CX,CY,CZ", help="sin: cycles per axis (default 1,1,1)")
    p.add_argument("--ellipse-stretch", type=float, default=0.5, help="ellipse: horizontal stretch (default 0.5)")
    p.add_argument("--ellipse-plane", default="xy", help="ellipse: plane (default xy)")
    p.add_argument("--vel-profile", choices=("gaussian", "linear"), default="gaussian",
                   help="velocity profile (default gaussian)")
    p.add_argument("--acceleration", type=positive, default=1.0, help="ramp acceleration, m/s^2 (default 1)")
    p.add_argument("--n-sigma", type=positive, default=3.0, help="gaussian: standard deviations (default 3)")
    p.add_argument("--dt", type=positive, default=0.001, help="planner time step, s (default 0.001)")
    p.set_defaults(func=path)
