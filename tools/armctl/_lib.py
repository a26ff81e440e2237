"""Locate and load the armctl C core (libarmctl.so) for ctypes bindings.

The library is built by `make` into the build tree ($ARMCTL_BUILD, default
<repo>/build). Loading happens once, on first use, so importing armctl never
needs a compiler or a build.
"""
import ctypes
import os
import pathlib

REPO = pathlib.Path(__file__).resolve().parents[2]
_lib = None


def build_dir():
    """The build tree: $ARMCTL_BUILD if set, else <repo>/build."""
    return pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build")).resolve()


def built():
    """Whether libarmctl.so is in the build tree."""
    return (build_dir() / "libarmctl.so").exists()


def lib():
    """The loaded libarmctl.so (ctypes.CDLL); raises OSError naming the path if it is not built."""
    global _lib
    if _lib is None:
        path = build_dir() / "libarmctl.so"
        if not path.exists():
            raise OSError(f"armctl: {path} not found; run `make` in {REPO}")
        _lib = ctypes.CDLL(str(path))
    return _lib
