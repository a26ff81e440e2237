"""python -m codegen MODEL --name NAME --out DIR [--ee SITE] [--shared]"""
import argparse
import subprocess
import sys

from .errors import ModelError


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m codegen",
                                 description="Generate allocation-free C dynamics for an arm model.")
    ap.add_argument("model", help="model file (MJCF .xml, or any format codegen.sources converts)")
    ap.add_argument("--name", help="arm name / C prefix (default: file name)")
    ap.add_argument("--out", default=".", help="output directory")
    ap.add_argument("--ee", default="EE", help="end effector: a site of an MJCF model, a link of a URDF (default EE)")
    ap.add_argument("--shared", action="store_true", help="also compile DIR/libNAME.so")
    ap.add_argument("--quiet", action="store_true", help="no progress lines")
    a = ap.parse_args(argv)
    try:
        # imported here: choosing the engine (ARMCTL_SYMBOLIC) may itself fail, with a message
        from .build import generate
        generate(a.model, a.name, a.out, a.ee, a.shared, progress=not a.quiet)
    except ModelError as e:
        sys.stderr.write("codegen: error: %s\n" % e)
        return 2
    except OSError as e:                       # the output could not be written
        sys.stderr.write("codegen: error: %s\n" % e)
        return 1
    except subprocess.CalledProcessError as e:  # --shared: cc already printed why
        sys.stderr.write("codegen: error: %s exited with status %d\n" % (e.cmd[0], e.returncode))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
