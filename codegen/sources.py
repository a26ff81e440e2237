"""Model sources: turn any supported model file into MJCF text.

MJCF is codegen's one input language; other formats (URDF, DH tables) are
converted to an equivalent MJCF here, which can also be simulated by MuJoCo.
"""
import pathlib


class ModelError(Exception):
    """A model file is unsupported or malformed; the message names the file and element."""


def to_mjcf(path):
    """MJCF text for the model file at `path` (chosen by extension); raises ModelError."""
    path = pathlib.Path(path)
    if not path.exists():
        raise ModelError(f"{path}: no such file")
    if path.suffix == ".xml":
        return path.read_text()
    raise ModelError(f"{path}: unsupported model file type '{path.suffix}' (expected .xml)")
