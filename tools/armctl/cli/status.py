"""`armctl status`: a live view of the daemon's STATUS and the driver's DRIVER.

On a terminal it redraws one screen in place (cursor home, erase each line);
piped, it prints one plain `key=value` line per refresh, so it can be grepped
or logged."""
import sys
import time

from . import EXIT_FAIL, EXIT_OK, add_bus_args, positive
from .. import msgs

S = msgs.status_t
D = msgs.driver_status_t


def _names(cls, prefix):
    return {getattr(cls, k): k[len(prefix):] for k in dir(cls) if k.startswith(prefix)}


MODES = _names(S, "MODE_")
FAULTS = _names(S, "FAULT_")
REASONS = _names(S, "REASON_")
CHANNELS = _names(S, "CHANNEL_")
CONTROLLERS = _names(msgs.control_t, "CONTROLLER_")
DMODES = _names(D, "MODE_")
CAUSES = _names(D, "CAUSE_")
CLOCKS = _names(D, "CLOCK_")
STALE_S = 1.0   # a STATUS / DRIVER older than this is shown as missing (both come at 10 Hz)
REJ = ("size", "fingerprint", "joint_count", "nonfinite", "range", "stale", "invalid", "order", "auth")


def _seq(v):
    return "-" if v < 0 else str(v)


def screen(prefix, s, d, now):
    """The view's lines for STATUS s (or None) and DRIVER d (or None)."""
    out = [f"armctl status {prefix}   {time.strftime('%H:%M:%S', time.localtime(now))}"]
    if s is None:
        out.append(f"daemon: no {prefix}_STATUS for {STALE_S:g} s (is armctld running with --prefix {prefix}?)")
    else:
        from ..client import status_code_name
        fault = FAULTS.get(s.fault, s.fault)
        if s.fault_status:
            fault = f"{fault} ({status_code_name(s.fault_status)})"
        out += [
            f"mode        {MODES.get(s.mode, s.mode):8s} (was {MODES.get(s.prev_mode, s.prev_mode)}"
            f" since tick {s.transition_tick}, t={s.transition_utime * 1e-6:.3f} s)   "
            f"controller {CONTROLLERS.get(s.controller, s.controller)}",
            f"fault       {fault}",
            f"state       seq {_seq(s.state_seq)}  t={max(s.state_utime, 0) * 1e-6:.3f} s  "
            f"age {s.state_age_us / 1e3:.1f} ms",
            f"acked seqs  target {_seq(s.target_seq)}  path {_seq(s.path_seq)}  gains {_seq(s.gains_seq)}"
            f"  control {_seq(s.control_seq)}",
            f"path        step {s.path_step}/{s.path_steps}",
            f"errors      pos {s.error_pos * 1e3:.3f} mm  orient {s.error_orient:.4f} rad  "
            f"joint {s.error_joint:.4f} rad",
            f"point       x [{s.x[0]:+.4f} {s.x[1]:+.4f} {s.x[2]:+.4f}] m  speed {s.ee_speed:.4f} m/s",
            f"loop        ticks {s.ticks}  overruns {s.overruns}  period {s.period_mean_us:.1f}/"
            f"{s.period_us:.0f} us  compute med {s.compute_median_us:.1f} max {s.compute_max_us:.1f} us"
            f"  jitter med {s.jitter_median_us:.1f} max {s.jitter_max_us:.1f} us ({s.stats_window_ticks} ticks)",
            "rejected    " + "  ".join(f"{r} {getattr(s, 'rejected_' + r)}" for r in REJ),
            f"last reject {REASONS.get(s.last_reject_reason, s.last_reject_reason)} on "
            f"{CHANNELS.get(s.last_reject_channel, s.last_reject_channel)}",
        ]
    if d is None:
        out.append(f"driver: no {prefix}_DRIVER for {STALE_S:g} s")
    else:
        out += [
            f"driver      {CLOCKS.get(d.clock, d.clock)} {DMODES.get(d.mode, d.mode)}"
            f" (cause {CAUSES.get(d.safe_cause, d.safe_cause)})  steps {d.steps}  "
            f"t={d.utime * 1e-6:.3f} s",
            f"commands    applied {d.commands_applied}  duplicate {d.commands_duplicate}  age "
            f"{d.command_age_us / 1e3:.1f} ms  rejected "
            + " ".join(f"{r} {getattr(d, 'rejected_' + r)}" for r in REJ if getattr(d, 'rejected_' + r)),
            f"watchdog    trips {d.watchdog_trips}  lockstep timeouts {d.lockstep_timeouts}",
        ]
    return out


def plain(prefix, s, d):
    """One key=value line."""
    f = [f"prefix={prefix}"]
    if s is not None:
        f += [f"mode={MODES.get(s.mode, s.mode)}", f"fault={FAULTS.get(s.fault, s.fault)}",
              f"controller={CONTROLLERS.get(s.controller, s.controller)}",
              f"state_seq={s.state_seq}", f"t={s.state_utime * 1e-6:.3f}",
              f"target_seq={s.target_seq}", f"path_step={s.path_step}/{s.path_steps}",
              f"error_pos_mm={s.error_pos * 1e3:.3f}", f"error_orient={s.error_orient:.4f}",
              f"error_joint={s.error_joint:.4f}", f"ee_speed={s.ee_speed:.4f}",
              f"ticks={s.ticks}", f"overruns={s.overruns}", f"compute_med_us={s.compute_median_us:.1f}",
              "rejected=" + ",".join(str(getattr(s, "rejected_" + r)) for r in REJ)]
    else:
        f.append("status=none")
    if d is not None:
        f += [f"driver={DMODES.get(d.mode, d.mode)}", f"steps={d.steps}",
              f"watchdog_trips={d.watchdog_trips}"]
    else:
        f.append("driver=none")
    return " ".join(f)


def run(args):
    from ..client import Client
    tty = sys.stdout.isatty() and not args.plain
    c = Client(args.prefix or args.arm, url=args.lcm_url, key=args.key)
    s = d = None
    n = 0
    try:
        if tty:
            sys.stdout.write("\x1b[?25l\x1b[2J")   # hide the cursor, clear once
        while args.count is None or n < args.count:
            t_next = time.monotonic() + args.interval
            if n == 0:   # the first view waits for the first STATUS (up to a second)
                try:
                    c.status(timeout=1.0)
                except TimeoutError:
                    pass
            s, s_age = c.latest("STATUS")
            d, d_age = c.latest("DRIVER")
            s = s if s is not None and s_age <= STALE_S else None
            d = d if d is not None and d_age <= STALE_S else None
            if tty:
                lines = screen(c.prefix, s, d, time.time())
                sys.stdout.write("\x1b[H" + "".join(l + "\x1b[K\n" for l in lines) + "\x1b[J")
            else:
                sys.stdout.write(plain(c.prefix, s, d) + "\n")
            sys.stdout.flush()
            n += 1
            time.sleep(max(0.0, t_next - time.monotonic()))
    except BrokenPipeError:
        return EXIT_OK
    finally:
        if tty:
            sys.stdout.write("\x1b[?25h")
            sys.stdout.flush()
        c.close()
    return EXIT_OK if s is not None or args.count is None else EXIT_FAIL


def add_parser(sub):
    p = sub.add_parser("status", help="live view of STATUS and DRIVER",
                       description="Show the daemon's STATUS (mode, fault, errors, loop statistics, "
                       "rejection counters) and the driver's DRIVER, refreshed every --interval: "
                       "redrawn in place on a terminal, one plain key=value line per refresh when "
                       "piped (or with --plain). Ctrl-C quits.")
    add_bus_args(p)
    p.add_argument("--interval", type=positive, default=0.2, help="refresh period, s (default 0.2)")
    p.add_argument("--count", type=int, default=None,
                   help="stop after N refreshes (exit 1 if the last saw no STATUS)")
    p.add_argument("--plain", action="store_true", help="plain lines even on a terminal")
    p.set_defaults(func=run)
