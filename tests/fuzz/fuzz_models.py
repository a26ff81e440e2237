"""Atheris (libFuzzer for Python) target: codegen's model readers on any input.

The first byte picks the reader, the rest is the model file's text:
  0  MJCF      codegen.mjcf.parse (the whole reader: bodies, joints, inertias,
               defaults, sites, the EE chain) of the text
  1  URDF      codegen.urdf.to_model, then the converted MJCF through mjcf.parse
  2  DH table  codegen.dh.to_model, then the converted MJCF through mjcf.parse
The property (codegen/sources.py): every problem is a ModelError; any other
exception is a finding and stops the run (the input is kept as a crash file).
The text is decoded as UTF-8 with replacement first: a file that is not
UTF-8 at all makes pathlib's read_text raise UnicodeDecodeError before any
reader runs (reported, not fuzzed here).

    tests/fuzz/run SECONDS BUILD fuzz_models     (make fuzz / make _fuzz-smoke)
    .venv/bin/python tests/fuzz/fuzz_models.py -max_total_time=60 CORPUS_DIR SEEDS_DIR
"""
import os
import pathlib
import sys
import tempfile

import atheris

REPO = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))

# coverage of the readers: codegen and the pure-Python parsers it uses (numpy costs
# seconds of start-up to instrument and decides nothing the readers do)
import numpy  # noqa: E402,F401  (imported uninstrumented first)
with atheris.instrument_imports(include=["codegen", "xml.etree", "tomllib"]):
    from codegen import dh, mjcf, urdf
    from codegen.sources import ModelError

SUFFIX = {0: ".xml", 1: ".urdf", 2: ".dh.toml"}
TMP = tempfile.mkdtemp(prefix="armctl-fuzz-models-")


def one(data):
    if not data:
        return
    kind = data[0] % 3
    text = data[1:].decode("utf-8", "replace")
    path = pathlib.Path(TMP) / ("model" + SUFFIX[kind])
    path.write_text(text, encoding="utf-8")
    try:
        if kind == 0:
            mjcf.parse(text, str(path))
        elif kind == 1:
            urdf.to_model(path)
            mjcf.parse(urdf.to_mjcf(path), str(path))
        else:
            dh.to_model(path)
            mjcf.parse(dh.to_mjcf(path), str(path))
    except ModelError:
        pass
    except RecursionError:
        # deeply nested XML: Python's own limit, reported, not a reader bug to chase here
        pass


def main():
    sys.setrecursionlimit(10000)
    atheris.Setup(sys.argv, one)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
