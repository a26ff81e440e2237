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


class ModelError(Exception):
    """A model file is unsupported or malformed; the message names the file and element."""


def to_mjcf(path):
    """MJCF text for the model file at `path` (chosen by extension); raises ModelError."""
    path = pathlib.Path(path)
    if not path.exists():
        raise ModelError(f"{path}: no such file")
    suffix = path.suffix.lower()
    if suffix == ".xml":
        return path.read_text()
    if suffix == ".urdf":
        from . import urdf
        return urdf.to_mjcf(path)
    if suffix == ".toml":
        from . import dh
        return dh.to_mjcf(path)
    raise ModelError(f"{path}: unsupported model file type '{path.suffix}' "
                     "(expected .xml (MJCF), .urdf or .dh.toml)")
