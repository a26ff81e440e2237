"""Proof (issue 9 part 3): the generated descriptor is ABI-checked.

armctl_model starts with abi_version and struct_size; a generated descriptor
stores ARMCTL_MODEL_ABI_VERSION and sizeof(armctl_model) as compiled, with
designated initializers. A descriptor compiled against another model.h (a
bumped version, or a changed struct) is refused: by armctl.arms (ABIError
naming both sides; a stale make-built library is regenerated instead) and by
armctl_model_abi_ok in C. The arm is compiled here against modified copies of
the header, exactly what a stale build would hold.
"""
import ctypes
import re
import subprocess

import pytest

import cgcases

REPO = cgcases.REPO
HEADER = REPO / "core" / "include" / "armctl" / "model.h"
CFLAGS = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-O0", "-fPIC", "-shared"]


@pytest.fixture(scope="module")
def onejoint_c(tmp_path_factory):
    from codegen import build
    out = tmp_path_factory.mktemp("abi") / "gen"
    build.generate(REPO / "sim" / "models" / "onejoint.xml", "onejoint", out, progress=False)
    return out / "onejoint.c"


def _include(tmp_path, header_text, tag):
    """An include directory whose armctl/model.h holds header_text."""
    inc = tmp_path / ("inc_" + tag)
    (inc / "armctl").mkdir(parents=True)
    (inc / "armctl" / "model.h").write_text(header_text)
    return inc


def _compile(tmp_path, c_file, header_text, tag):
    """lib<tag>.so of the generated c_file built against a copy of model.h holding header_text."""
    so = tmp_path / ("lib%s.so" % tag)
    subprocess.run(["cc"] + CFLAGS + ["-I", str(_include(tmp_path, header_text, tag)), "-I", str(c_file.parent),
                    "-o", str(so), str(c_file), "-lm"], check=True)
    return so


def _bumped(version):
    text = HEADER.read_text()
    assert "#define ARMCTL_MODEL_ABI_VERSION 2\n" in text
    return text.replace("#define ARMCTL_MODEL_ABI_VERSION 2\n", "#define ARMCTL_MODEL_ABI_VERSION %d\n" % version)


def _grown():
    """The same version, but a field added at the end (what forgetting the bump looks like)."""
    text = HEADER.read_text()
    end = "                     double *T, double *J, double *M, double *g, double *cdq);\n} armctl_model;"
    assert end in text
    return text.replace(end, end.replace("\n} armctl_model;", "\n    double added_later;\n} armctl_model;"))


def test_python_mirror_matches_header(onejoint_c, tmp_path):
    """armctl.arms.ABI_VERSION is the header's, and a correctly built arm loads (its struct_size
    is the C sizeof, equal to the ctypes mirror's)."""
    from armctl import arms
    m = re.search(r"^#define ARMCTL_MODEL_ABI_VERSION (\d+)$", HEADER.read_text(), re.M)
    assert int(m.group(1)) == arms.ABI_VERSION
    so = _compile(tmp_path, onejoint_c, HEADER.read_text(), "ok")
    arm = arms.Arm(ctypes.CDLL(str(so)), "onejoint", "onejoint.xml")
    assert arm._d.abi_version == arms.ABI_VERSION and arm._d.struct_size == ctypes.sizeof(arms._Model)
    assert arm.ndof == 1 and arm.frames[arm._d.ee_frame] == "EE"
    text = onejoint_c.read_text()
    assert ".abi_version = ARMCTL_MODEL_ABI_VERSION," in text and ".struct_size = (int)sizeof(armctl_model)," in text


@pytest.mark.parametrize("tag,header,words", [("v99", lambda: _bumped(99), ["version 99", "expects version 2"]),
                                              ("grown", _grown, ["size", "bytes", "model.h"])])
def test_loader_refuses_other_abi(onejoint_c, tmp_path, tag, header, words):
    from armctl import arms
    so = _compile(tmp_path, onejoint_c, header(), tag)
    lib = ctypes.CDLL(str(so))
    with pytest.raises(arms.ABIError) as ei:
        arms.Arm(lib, "onejoint", "onejoint.xml")
    for w in words + ["onejoint_model", "regenerate"]:
        assert w in str(ei.value), (w, str(ei.value))
    # a make-built library like this is stale: load() regenerates instead of using it
    assert arms._read_hash(so, "onejoint") == (None, None)


def test_c_check(onejoint_c, tmp_path):
    """armctl_model_abi_ok (for the daemon's dlopen loader): 1 for a descriptor built against
    this header, 0 for one built against a bumped or a grown one."""
    probe = tmp_path / "probe.c"
    probe.write_text('#include "armctl/model.h"\nextern const armctl_model onejoint_model;\n'
                     "int probe(void) { return armctl_model_abi_ok(&onejoint_model); }\n")
    got = {}
    for tag, text in (("ok", HEADER.read_text()), ("v3", _bumped(3)), ("grown", _grown())):
        obj = tmp_path / ("arm_%s.o" % tag)
        subprocess.run(["cc", "-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-fPIC", "-c",
                        "-I", str(_include(tmp_path, text, tag)), "-I", str(onejoint_c.parent),
                        "-o", str(obj), str(onejoint_c)], check=True)
        so = tmp_path / ("libprobe_%s.so" % tag)
        subprocess.run(["cc"] + CFLAGS + ["-I", str(REPO / "core" / "include"), "-o", str(so), str(probe),
                                          str(obj), "-lm"], check=True)
        got[tag] = ctypes.CDLL(str(so)).probe()
    assert got == {"ok": 1, "v3": 0, "grown": 0}
