"""Proof (issue 15): an embedded link that uses only NAME_osc_terms does not pull in the
other generated functions or the descriptor.

How: the generated C is compiled with one section per function and per table
(codegen/module.mk's ARM_CFLAGS, -ffunction-sections -fdata-sections) and the
program is linked with --gc-sections, calling NAME_osc_terms directly (the
descriptor NAME_model references every function, so a program that uses it
keeps them all). Checked on the host linker for a short arm (ur5: straight-line
osc_terms) and two long ones (panda, 7 joints: staged helpers elsewhere; a
12-joint random arm: the loop formulation), and the kept program is run once
against the library's own osc_terms.
"""
import ctypes
import re
import subprocess

import numpy as np
import pytest

import cgcases

REPO = cgcases.REPO
FLAGS = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-O2", "-ffunction-sections", "-fdata-sections"]
OTHERS = ("T", "J", "dJ", "M", "g", "Cdq", "C", "Cv", "model")

MAIN = r"""
#include <stdio.h>
#include "%(name)s.h"
int main(void)
{
    double q[%(n)d], dq[%(n)d], T[16], J[6 * %(n)d], M[%(n)d * %(n)d], g[%(n)d], c[%(n)d];
    int i;
    for (i = 0; i < %(n)d; ++i) {
        q[i] = 0.1 * (i + 1);
        dq[i] = 0.2 - 0.05 * i;
    }
    if (%(name)s_osc_terms(q, dq, %(NAME)s_EE_FRAME, NULL, T, J, M, g, c))
        return 1;
    printf("%%.17g %%.17g %%.17g %%.17g\n", T[3], J[0], M[0], g[0] + c[%(n)d - 1]);
    return 0;
}
"""


def _arm_c(arm_id, tmp_path, randarm_dir):
    from codegen import build
    if arm_id.startswith("randn"):
        model = cgcases.model_path(arm_id, randarm_dir)
    else:
        model = REPO / "sim" / "models" / (arm_id + ".xml")
    name = arm_id
    build.generate(model, name, tmp_path / "gen", progress=False)
    return tmp_path / "gen" / (name + ".c"), name


@pytest.mark.parametrize("arm_id", ["ur5", "panda", "randn12"])
def test_osc_terms_alone_links_alone(arm_id, tmp_path, randarm_dir):
    c_file, name = _arm_c(arm_id, tmp_path, randarm_dir)
    inc = ["-I", str(REPO / "core" / "include"), "-I", str(c_file.parent)]
    obj = tmp_path / (name + ".o")
    subprocess.run(["cc"] + FLAGS + inc + ["-c", str(c_file), "-o", str(obj)], check=True)
    h = (c_file.parent / (name + ".h")).read_text()
    n = int(re.search(r"#define %s_NDOF (\d+)" % name.upper(), h).group(1))
    main = tmp_path / "main.c"
    main.write_text(MAIN % {"name": name, "NAME": name.upper(), "n": n})
    exe = tmp_path / "prog"
    subprocess.run(["cc"] + FLAGS + inc + ["-Wl,--gc-sections", "-o", str(exe), str(main), str(obj), "-lm"],
                   check=True)
    syms = set(subprocess.run(["nm", str(exe)], capture_output=True, text=True, check=True).stdout.split())
    assert name + "_osc_terms" in syms
    kept = [f for f in OTHERS if "%s_%s" % (name, f) in syms]
    assert kept == [], "linked although unused: %s" % kept
    # the whole object, for contrast, holds them all
    allsyms = set(subprocess.run(["nm", str(obj)], capture_output=True, text=True, check=True).stdout.split())
    assert all("%s_%s" % (name, f) in allsyms for f in OTHERS)
    # and the kept program computes what the library computes
    out = [float(x) for x in subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout.split()]
    so = tmp_path / ("lib%s.so" % name)
    subprocess.run(["cc"] + FLAGS + ["-fPIC", "-shared"] + inc + ["-o", str(so), str(c_file), "-lm"], check=True)
    lib = ctypes.CDLL(str(so))
    d = ctypes.POINTER(ctypes.c_double)
    q = np.array([0.1 * (i + 1) for i in range(n)])
    dq = np.array([0.2 - 0.05 * i for i in range(n)])
    T, J, M, g, c = np.zeros(16), np.zeros(6 * n), np.zeros(n * n), np.zeros(n), np.zeros(n)
    ee = int(re.search(r"#define %s_EE_FRAME (\d+)" % name.upper(), h).group(1))
    fn = lib[name + "_osc_terms"]
    fn.argtypes = [d, d, ctypes.c_int, d, d, d, d, d, d]
    p = lambda a: a.ctypes.data_as(d)  # noqa: E731
    assert fn(p(q), p(dq), ee, None, p(T), p(J), p(M), p(g), p(c)) == 0
    assert out == [T[3], J[0], M[0], g[0] + c[n - 1]]
