"""`python -m codegen.convert MODEL --out model.xml [--ee LINK]` (or -o, -e): write the MJCF equivalent to a model.

MODEL is a URDF (.urdf), a DH table (.dh.toml) or MJCF (.xml, copied). The
output starts with a comment naming the command that wrote it, so a
committed MJCF says how to regenerate it; `render()` gives those bytes
without writing (the regeneration test uses it). Exit status 1 and the
ModelError message on stderr for a bad model.
"""
import argparse
import pathlib
import sys

from . import sources, urdf


def render(model, out_name, ee=None):
    """The text `convert` writes for `model` (paths as given; no timestamps)."""
    model = pathlib.Path(model)
    suffix = model.suffix.lower()
    if ee is not None:
        if suffix != ".urdf":
            raise sources.ModelError("%s: --ee is only supported for URDF files" % model)
        text = urdf.to_mjcf(model, ee=ee)
    else:
        text = sources.to_mjcf(model)
    if suffix == ".xml":
        return text
    # short options: "--" may not appear inside an XML comment
    cmd = "python -m codegen.convert %s -o %s" % (model.as_posix(), pathlib.Path(out_name).as_posix())
    if ee is not None:
        cmd += " -e %s" % ee
    # nor in a path or link name: the file must stay well-formed XML
    return "<!-- Written by: %s -->\n%s" % (cmd.replace("--", "- -"), text)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m codegen.convert",
                                 description="Write the MJCF equivalent to a URDF or DH-table model.")
    ap.add_argument("model", help="model file: .urdf, .dh.toml (or .xml)")
    ap.add_argument("-o", "--out", required=True, help="MJCF file to write ('-' = stdout)")
    ap.add_argument("-e", "--ee", help="URDF only: the end-effector link (default: EE, ee_link, tool0, "
                    "else the deepest leaf link)")
    a = ap.parse_args(argv)
    try:
        text = render(a.model, a.out, a.ee)
    except sources.ModelError as e:
        print("codegen.convert: error: %s" % e, file=sys.stderr)
        return 1
    if a.out == "-":
        sys.stdout.write(text)
    else:
        pathlib.Path(a.out).write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
