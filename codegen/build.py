"""Generate an arm: model file -> NAME.h, NAME.c (and libNAME.so) in a directory.

`generate()` is what `python -m codegen` and armctl.arms.load call. The
content hash (`source_key`) covers the MJCF text the model file turns into
and every generator source, so a cache or make rule keyed on it regenerates
exactly when either changes.
"""
import hashlib
import os
import pathlib
import subprocess
import sys
import time

from . import emit, gen, mjcf, sources

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent
INCLUDE = REPO / "core" / "include"


def generator_files():
    return sorted(HERE.glob("*.py")) + [INCLUDE / "armctl" / "model.h"]


def source_key(model_path):
    """sha256 hex of the model file's bytes plus every generator source."""
    h = hashlib.sha256()
    h.update(pathlib.Path(model_path).read_bytes())
    for f in generator_files():
        h.update(f.name.encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()


def default_name(model_path):
    """The arm name (C prefix) of a model file: its name up to the first dot, as a C identifier."""
    name = pathlib.Path(model_path).name.split(".")[0]
    name = "".join(ch if (ch.isalnum() or ch == "_") else "_" for ch in name)
    return ("arm_" + name) if name[:1].isdigit() else name


def compile_shared(c_path, so_path, cc=None):
    """cc -shared -O2 the generated C (warnings are errors)."""
    cc = cc or os.environ.get("CC", "cc")
    cmd = [cc, "-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-O2", "-fPIC", "-shared",
           "-ffunction-sections", "-fdata-sections",
           "-I", str(INCLUDE), "-I", str(pathlib.Path(c_path).parent), "-o", str(so_path), str(c_path), "-lm"]
    subprocess.run(cmd, check=True)


def generate(model_path, name=None, out=".", ee="EE", shared=False, progress=True, derivs=True, key=None):
    """Write out/NAME.h and out/NAME.c (and out/libNAME.so if shared); returns NAME."""
    t0 = time.time()
    model_path = str(model_path)
    text = sources.to_mjcf(model_path, ee)
    if name is None:
        name = default_name(model_path)
    arm = mjcf.parse(text, model_path, ee=sources.ee_site(model_path, ee), name=name)
    sha = hashlib.sha256(pathlib.Path(model_path).read_bytes()).hexdigest()
    if key is None:
        key = source_key(model_path)
    model = gen.Model(arm, with_derivs=derivs)
    if progress:
        sys.stderr.write("codegen: %s model      %6.2f s (%d dof, %d frames, %d temporaries)\n"
                         % (arm.name, time.time() - t0, arm.ndof, len(model.frames), len(model.p.defs)))
    note = []
    for b in arm.bodies:
        if b.lumped:
            note.append("Lumped rigidly into %s at their reference pose (q = ref, not in q): %s."
                        % (b.name, ", ".join(b.lumped)))
        if b.inertial is None:
            note.append("%s: world-fixed body with geom-derived inertia; no COM frame." % b.name)
    if not note:
        note = ["No side branches: every body off the chain is absent or world-fixed."]
    em = emit.Emitter(model, arm.name, os.path.basename(model_path), sha, note, key)
    csrc, hsrc = em.emit(progress)
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / (arm.name + ".h")).write_text(hsrc)
    (out / (arm.name + ".c")).write_text(csrc)
    if shared:
        t1 = time.time()
        compile_shared(out / (arm.name + ".c"), out / ("lib%s.so" % arm.name))
        if progress:
            sys.stderr.write("codegen: %s cc -shared %6.2f s\n" % (arm.name, time.time() - t1))
    if progress:
        sys.stderr.write("codegen: %s done       %6.2f s\n" % (arm.name, time.time() - t0))
    return arm.name
