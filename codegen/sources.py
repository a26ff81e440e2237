"""Model sources: turn any supported model file into MJCF text.

MJCF is codegen's one input language; other formats are converted to an
EQUIVALENT MJCF here (same frames, joints, inertias, limits), which MuJoCo 2.2
can also simulate. Chosen by file name:

    *.xml                 MJCF, returned as is
    *.urdf                URDF        -> codegen/urdf.py (rules: codegen/URDF.md)
    *.toml (*.dh.toml)    DH table    -> codegen/dh.py   (schema: codegen/DH_FORMAT.md)

Every problem is a ModelError whose message names the file and the element.
"""
import pathlib

from . import dh, urdf
from .errors import ModelError, read_text


def ee_site(path, ee="EE"):
    """The MJCF site that is the end effector once `path` is converted: `ee` itself
    for MJCF; always "EE" for URDF and DH, whose converters place the EE site."""
    return ee if pathlib.Path(path).suffix.lower() == ".xml" else "EE"


def to_mjcf(path, ee="EE"):
    """MJCF text for the model file at `path` (chosen by extension); raises ModelError.
    `ee` names the end effector: an MJCF site (used as is, by the caller), a URDF link
    (the converter puts site EE there; "EE" = the default rule of URDF.md), or, for a
    DH table, only "EE" (its [ee] offset)."""
    path = pathlib.Path(path)
    if not path.exists():
        raise ModelError(f"{path}: no such file")
    suffix = path.suffix.lower()
    if suffix == ".xml":
        return read_text(path)
    if suffix == ".urdf":
        return urdf.to_mjcf(path, None if ee == "EE" else ee)
    if suffix == ".toml":
        if ee != "EE":
            raise ModelError(f"{path}: a DH table has one end effector (its [ee] offset); "
                             f"ee '{ee}' cannot be chosen")
        return dh.to_mjcf(path)
    raise ModelError(f"{path}: unsupported model file type '{path.suffix}' "
                     "(expected .xml (MJCF), .urdf or .dh.toml)")
