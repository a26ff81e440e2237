"""The embedded build (issue 20): the core, the UR5 and the controllers on a
Cortex-M7 under QEMU, compared with the host build, and what the linked ELF
may reach and how much stack it needs.

`make` builds $(BUILD)/embedded/ (tools/embedded/module.mk) with Debian's
arm-none-eabi-gcc; qemu-system-arm runs it here. Both come from `make deps`
(tools/deps/apt.txt), so a missing tool fails these tests: nothing skips.

Tolerance of the comparison, per printed array: ||a - b||_inf <= 1e-12 *
max(1, ||b||_inf) (b = host). In practice every array but the path rows is
bit-identical: the same IEEE operations in the same order (no FMA
contraction on either side, sqrt correctly rounded on both). The path rows
differ, almost only in their Euler-angle columns: the slerp's sin/cos and
the quaternion-to-Euler atan2 go through libm, where newlib's
fdlibm-derived routines and glibc's round differently in the last bit for
some arguments (measured: <= 1.2e-16 relative).
"""
import os
import pathlib
import re
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))
EMB = BUILD / "embedded"
ARM = "ur5"
NMAX_SMALL = 7
TOL = 1e-12
sys.path.insert(0, str(REPO / "tools" / "embedded"))
import callgraph as cg  # noqa: E402


def qemu(elf, *args, timeout=120):
    cmd = ["qemu-system-arm", "-M", "mps2-an500", "-display", "none", "-monitor", "none",
           "-serial", "none", "-semihosting-config",
           "enable=on,target=native" + "".join(",arg=" + a for a in ("check",) + args),
           "-kernel", str(elf)]
    # QEMU writes semihosted output to its stderr when no chardev is given
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=timeout).stdout


@pytest.fixture(scope="module")
def host():
    out = subprocess.run([str(BUILD / "bin" / f"embedded_check_{ARM}")], capture_output=True,
                         text=True, timeout=60, check=True).stdout
    return cg.parse_output(out)


@pytest.fixture(scope="module")
def image():
    return cg.Image(EMB / f"check_{ARM}.elf", "arm-none-eabi-", [EMB])


@pytest.fixture(scope="module")
def image_small():
    d = EMB / f"nmax{NMAX_SMALL}"
    return cg.Image(d / f"check_{ARM}.elf", "arm-none-eabi-", [d])


def compare(target, host):
    assert host["end"] and target["end"], "a run did not reach its sentinel line"
    assert f"arm={ARM} ndof=6" in target["head"] and "target=cortex-m7" in target["head"]
    ta, ha = target["arrays"], host["arrays"]
    assert len(ha) > 200 and sorted(ta) == sorted(ha)
    worst, identical = 0.0, 0
    for name, b in ha.items():
        a = ta[name]
        assert len(a) == len(b), name
        scale = max(1.0, max(abs(x) for x in b))
        err = max(abs(x - y) for x, y in zip(a, b))
        assert err <= TOL * scale, f"{name}: |a - b|_inf = {err:.3g} > {TOL} * {scale:.3g}"
        worst = max(worst, err / scale)
        identical += a == b
    # the inputs must not be degenerate: real numbers came out
    assert max(abs(x) for x in ha["M.0"]) > 0.1 and max(abs(x) for x in ha["osc6.0"]) > 1.0
    # every call succeeded, in both builds
    for name, b in ha.items():
        if name.startswith("rc."):
            assert b == [0.0] and ta[name] == [0.0], name
    # both builds took the same OSC branch, at least 10x from the 1e-3 threshold
    for name in ha:
        m = re.match(r"^(osc\S+)\.(1|2)(\d\d)$", name)
        if m and m.group(2) == "1":
            assert ta[name] == ha[name], name
        if m and m.group(2) == "2":
            det = abs(ha[name][0])
            assert det > 1e-2 or det < 1e-4, f"{name}: det {det} within 10x of 1e-3"
    assert ha["osc6.100"] == [0.0] and ha["osc6.singular.100"] == [1.0]
    print(f"{identical}/{len(ha)} arrays bit-identical; worst relative difference {worst:.3g}")
    return identical


def test_qemu_run_matches_host(host):
    target = cg.parse_output(qemu(EMB / f"check_{ARM}.elf"))
    assert "nmax=16" in target["head"]
    identical = compare(target, host)
    # the differences are the libm-dependent path rows only (see the docstring)
    differ = [n for n in host["arrays"] if target["arrays"][n] != host["arrays"][n]]
    assert identical > 100
    assert all(n.startswith("path.") for n in differ), differ


def test_small_nmax_build_runs_and_matches_host(host):
    target = cg.parse_output(qemu(EMB / f"nmax{NMAX_SMALL}" / f"check_{ARM}.elf"))
    assert f"nmax={NMAX_SMALL}" in target["head"]
    compare(target, host)


def test_failed_assert_is_a_trap(image):
    out = qemu(EMB / f"check_{ARM}.elf", "trap")
    assert "E armctl-embedded-check" not in out and "no trap" not in out
    m = re.search(r"^TRAP pc=([0-9a-f]{8}) cfsr=([0-9a-f]{8}) hfsr=([0-9a-f]{8})$", out, re.M)
    assert m, out
    pc, cfsr, hfsr = (int(x, 16) for x in m.groups())
    assert image.func_at(pc) == "armctl_la_mul"       # the assert(C != A ...) of la.c
    assert cfsr & (1 << 16)                           # UsageFault UNDEFINSTR: the UDF
    assert hfsr & (1 << 30)                           # escalated (FORCED) to HardFault
    insn = [mn for a, mn, _o in image.insns["armctl_la_mul"] if a == pc]
    assert insn and insn[0].startswith("udf"), insn
    # and nothing of newlib's assert machinery is in the image
    for sym in ("__assert_func", "fiprintf", "printf", "malloc", "_sbrk", "abort"):
        assert sym not in image.funcs, sym


def test_step_reaches_only_core_arm_libm_and_memory_functions(image):
    roots = cg.step_roots(image)
    assert {"armctl_osc_generate", "armctl_joint_generate", "armctl_floating_generate",
            "armctl_null_generate", "armctl_path_next"} <= set(roots)
    reach, targets = cg.step_reach(image, ARM)
    # the arm's functions come from the descriptor's pointers, added explicitly
    assert targets == {f"{ARM}_{f}" for f in ("T", "J", "dJ", "M", "g", "C", "Cdq", "Cv", "osc_terms")}
    nm = subprocess.run(["arm-none-eabi-nm", "--defined-only", "-g", str(EMB / "arms" / ARM / f"{ARM}.o")],
                        capture_output=True, text=True, check=True).stdout
    assert targets == {l.split()[2] for l in nm.splitlines() if l.split()[1] == "T"}
    assert targets <= reach
    assert image.disallowed(reach) == []
    kinds = {image.kind(f) for f in reach}
    assert {"core", "controllers", "arm", "libm"} <= kinds <= {"core", "controllers", "arm", "libm", "libc"}
    assert {f for f in reach if image.kind(f) == "libc"} <= cg.ALLOWED_LIBC
    # not vacuous: the graph is followed into libm, and the step's indirect
    # calls are the descriptor's (made by core functions only)
    assert {"sin", "cos", "fmod"} <= reach and "armctl_la_pinv" in reach
    indirect = {f for f in reach if image.indirect[f]}
    assert "armctl_osc_generate" in indirect
    assert all(image.kind(f) in ("core", "controllers") for f in indirect), indirect


def test_sqrt_is_the_fpu_instruction(image):
    for o in sorted((EMB / "core").glob("*.o")) + [EMB / "arms" / ARM / f"{ARM}.o"]:
        und = subprocess.run(["arm-none-eabi-nm", "-u", str(o)], capture_output=True, text=True,
                             check=True).stdout.split()
        assert "sqrt" not in und and "fabs" not in und, o
    assert "sqrt" not in image.funcs
    for f in ("armctl_la_chol", "jacobi_svd_tall", "armctl_rot_mat_to_quat"):
        assert any(mn.startswith("vsqrt.f64") for _a, mn, _o in image.insns[f]), f


def test_stack_bound_report(image, image_small):
    report = (EMB / "report.txt").read_text()
    m = re.search(r"^Target: OSC step <= 8192 bytes: (\d+) at NMAX=16 \(met\), (\d+) at NMAX=7$", report, re.M)
    assert m, report
    big, small = int(m.group(1)), int(m.group(2))
    (ab, achain), _t = image.arm_bound(ARM)
    assert image.worst("armctl_osc_generate", (ab, achain))[0] == big <= 8192
    (sb, schain), _t = image_small.arm_bound(ARM)
    assert image_small.worst("armctl_osc_generate", (sb, schain))[0] == small < big
    # the singular branch is part of the bound
    through = image.worst_through("armctl_osc_generate", "armctl_la_pinv", (ab, achain))
    assert through and "armctl_la_svd" in through[1] and through[0] <= big
    # the disassembly frame is never below gcc's -fstack-usage one (so it is
    # a safe figure for libm, which has no .su)
    assert image.su_mismatches() == []
    assert image.frame("armctl_osc_generate") > 0 and image.frame("__kernel_rem_pio2") > 0
    # measured high-water marks under QEMU stay under the static bounds
    for img, d in ((image, EMB), (image_small, EMB / f"nmax{NMAX_SMALL}")):
        run = cg.parse_output(qemu(d / f"check_{ARM}.elf"))
        (b, c), _t = img.arm_bound(ARM)
        assert {"osc6", "osc6.singular", "joint", "path_next"} <= set(run["stack"])
        for name, vals in run["stack"].items():
            wrapper = {"joint": "joint_step", "path_next": "path_next"}.get(name, "osc_step")
            bound = img.worst(wrapper, (b, c))[0]
            assert 0 < max(vals) <= bound, (name, vals, bound)
    assert re.search(r"^  core\s+\d+ ", report, re.M) and re.search(r"^  arm\s+\d+ ", report, re.M)
    assert re.search(r"^  controllers\s+\d+ ", report, re.M)
    assert "disallowed: none" in report


def test_frame_parser_counts_every_stack_decrement():
    """The disassembly frame rules the libm bound rests on, on the forms GCC and newlib use."""
    d = cg._sp_decrement
    assert d("push", "{r4, r5, r6, r7, lr}") == 20
    assert d("stmdb", "sp!, {r4, r5, r6, r7, r8, r9, sl, fp, lr}") == 36
    assert d("vpush", "{d8-d11}") == 32 and d("vpush", "{s16-s17}") == 8
    assert d("vstmdb", "sp!, {d8-d9}") == 16
    assert d("sub", "sp, #148") == 148 and d("sub.w", "sp, sp, #6080") == 6080
    assert d("subw", "sp, sp, #2180") == 2180
    assert d("strd", "r4, r5, [sp, #-8]!") == 8 and d("str.w", "lr, [sp, #-4]!") == 4
    assert d("str", "r3, [sp, #4]") is None
    assert d("sub", "sp, r3") == -1                 # alloca: no static bound
    assert d("sub", "r3, sp, #8") is None and d("add", "sp, #16") is None
    assert d("pop", "{r4, pc}") is None
    for mn, base in (("bls.n", "b"), ("blt.w", "b"), ("bl", "bl"), ("blx", "blx"), ("bxne", "bx"),
                     ("bleq", "bl"), ("cbz", "cbz"), ("b.w", "b")):
        assert cg.BRANCH.match(mn).group(1) == base, mn
