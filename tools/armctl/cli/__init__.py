"""The `armctl` command (console script; tools/pyproject.toml):

    armctl reach ARM X Y Z [A B G]     send a TARGET, wait until reached
    armctl path ARM X Y Z [A B G]      send a PATH (planner options), wait until reached
    armctl status ARM                  live view of STATUS and DRIVER
    armctl plot LOG                    tracking plots from an lcm-logger log
    armctl spy                         lcm-spy with armctl's types (builds them with javac)

Every subcommand has --help. Bad input is a one-line error and exit status 2;
a timeout, fault or rejection is a one-line error and exit status 1; never a
traceback. ARM is the arm name; the channel prefix defaults to it in capitals
(--prefix overrides), as armctld's and armsim's do.
"""
import argparse
import sys

EXIT_OK, EXIT_FAIL, EXIT_USAGE = 0, 1, 2


class UsageError(Exception):
    """Bad user input: printed as `armctl CMD: error: ...`, exit 2."""


def floats(text, n=None, name="value"):
    """Comma-separated floats (n of them if given)."""
    try:
        v = [float(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{name}: comma-separated numbers, got {text!r}") from None
    if n is not None and len(v) != n:
        raise argparse.ArgumentTypeError(f"{name}: {n} comma-separated numbers, got {text!r}")
    return v


def positive(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"a number, got {text!r}") from None
    if not v > 0 or v == float("inf"):
        raise argparse.ArgumentTypeError(f"must be > 0, got {text!r}")
    return v


def add_bus_args(p):
    p.add_argument("arm", metavar="ARM", help="arm name (ur5, jaco2, ...): the channel prefix in capitals")
    p.add_argument("--prefix", help="channel prefix (default: ARM in capitals)")
    p.add_argument("--lcm-url", help="LCM provider URL (default: $LCM_DEFAULT_URL, else LCM's default)")
    p.add_argument("--key", metavar="FILE", help="authenticate: sign what is sent, drop unauthenticated "
                   "STATUS/STATE (32 raw key bytes, mode 600; lcmtypes/README.md \"Authentication\")")


def make_client(args):
    from ..client import Client
    return Client(args.prefix or args.arm, url=args.lcm_url, key=args.key)


def build_parser():
    from . import motion, status, plot, spy
    ap = argparse.ArgumentParser(
        prog="armctl", description="Drive and watch armctld over LCM (channels <PREFIX>_*, "
        "lcmtypes/README.md).",
        epilog="Exit status: 0 ok, 1 timeout / fault / rejection, 2 bad arguments.")
    sub = ap.add_subparsers(dest="cmd", metavar="COMMAND")
    sub.required = True
    motion.add_parsers(sub)
    status.add_parser(sub)
    plot.add_parser(sub)
    spy.add_parser(sub)
    return ap


def main(argv=None):
    ap = build_parser()
    args = ap.parse_args(argv)
    prog = f"armctl {args.cmd}"
    try:
        return args.func(args)
    except UsageError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    except (ValueError, KeyError) as e:   # the client's and planner's argument checks
        msg = e.args[0] if isinstance(e, KeyError) and e.args else e
        print(f"{prog}: error: {msg}", file=sys.stderr)
        return EXIT_USAGE
    except (TimeoutError, RuntimeError, OSError) as e:
        print(f"{prog}: {type(e).__name__}: {e}", file=sys.stderr)
        return EXIT_FAIL
    except KeyboardInterrupt:
        return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
