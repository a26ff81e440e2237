"""Quick guard of codegen itself (the thorough MuJoCo proofs are test_vs_mujoco.py).

- twojoint: M against the closed-form planar two-link inertia, g == 0 exactly;
- two generator runs in separate processes give byte-identical C and headers (every shipped
  arm, branchy, a random 8-joint arm);
- the generated C compiles with -std=c99 -Wall -Wextra -pedantic -Werror, calls only libm,
  has no writable static data (objdump/nm of the object) and its header names model, hash,
  key, generator and frames, with a contract on every function;
- bad frame ids return -1 and leave the outputs untouched; the cache follows model, generator
  and name, and really survives three processes racing;
- osc_terms equals the separate functions; C dq = Cdq; dM/dt = C + C^T;
  dJ matches a central difference of J;
- tests/codegen/models/branchy.xml (slide joint, fullinertia, degrees, mixed
  eulerseq, default classes, a welded body, a lumped finger) against MuJoCo 2.2
  at a few states, if the mj22 shim can be built;
- unsupported models raise ModelError naming the file and the element;
- Arm input validation (ValueError on sizes, KeyError listing frames).
"""
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "tests" / "python"))
sys.path.insert(0, str(HERE))

from armctl import arms  # noqa: E402
from codegen.sources import ModelError  # noqa: E402
import codegen.build  # noqa: E402

PY = sys.executable
TWOJOINT = REPO / "sim" / "models" / "twojoint.xml"
BRANCHY = HERE / "models" / "branchy.xml"


@pytest.fixture(scope="module", autouse=True)
def _cache(tmp_path_factory):
    old = os.environ.get("ARMCTL_CACHE")
    os.environ["ARMCTL_CACHE"] = str(tmp_path_factory.mktemp("smoke_cache"))
    yield
    if old is None:
        os.environ.pop("ARMCTL_CACHE", None)
    else:
        os.environ["ARMCTL_CACHE"] = old


def test_twojoint_mass_matrix_closed_form():
    arm = arms.load(str(TWOJOINT))
    l1, lc1, lc2, m1, m2, I1, I2 = 2.0, 1.0, 0.6, 1.98, 1.32, 2.56, 0.6336
    for q in ([0.0, 0.0], [0.3, -1.2], [2.0, 2.5], [-1.0, np.pi]):
        c2 = np.cos(q[1])
        m11 = I1 + I2 + m1 * lc1 ** 2 + m2 * (l1 ** 2 + lc2 ** 2 + 2 * l1 * lc2 * c2)
        m12 = I2 + m2 * (lc2 ** 2 + l1 * lc2 * c2)
        m22 = I2 + m2 * lc2 ** 2
        np.testing.assert_allclose(arm.M(q), [[m11, m12], [m12, m22]], rtol=0, atol=1e-12)
        assert np.all(arm.g(q) == 0.0)          # planar arm: a plain constant zero
        np.testing.assert_allclose(arm.Tx("EE", q),
                                   [2 * np.cos(q[0]) + 1.2 * np.cos(q[0] + q[1]),
                                    2 * np.sin(q[0]) + 1.2 * np.sin(q[0] + q[1]), 0.0], atol=1e-14)
    src = (pathlib.Path(arm._lib._name).parent / "twojoint.c").read_text()
    assert "g[0] = 0.0;" in src and "g[1] = 0.0;" in src


_GEN = """import sys
from codegen.build import generate
for p in sys.argv[2:]:
    generate(p, out=sys.argv[1], progress=False)
"""
# every shipped MJCF arm, branchy (slide, fullinertia, degrees, classes, a lumped finger) and the
# 8-joint random arm: what the generated-code properties below are checked on
GEN_MODELS = sorted((REPO / "sim" / "models").glob("*.xml")) + [BRANCHY]
LIBM = {"sin", "cos", "sqrt", "fabs", "tan", "atan2", "exp", "log", "pow", "sincos"}
NOHEAP_FORBIDDEN = ("malloc", "calloc", "realloc", "free", "alloca", "printf", "errno")


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    """{name: (c bytes, h bytes, directory)}: every GEN_MODELS arm and random arm 6, generated
    by two separate processes with different hash seeds, which must agree byte for byte."""
    import randarm
    tmp = tmp_path_factory.mktemp("gen")
    models = [str(m) for m in GEN_MODELS] + [str(randarm.write_arm(6, tmp)[0])]
    procs = [subprocess.Popen([PY, "-c", _GEN, str(tmp / ("run%d" % k))] + models, cwd=REPO,
                              env=dict(os.environ, PYTHONHASHSEED=str(k + 1), PYTHONPATH=str(REPO)))
             for k in range(2)]
    assert [p.wait(timeout=600) for p in procs] == [0, 0]
    out = {}
    for m in models:
        name = codegen.build.default_name(m)
        runs = [((tmp / ("run%d" % k) / (name + ".c")).read_bytes(), (tmp / ("run%d" % k) / (name + ".h")).read_bytes())
                for k in range(2)]
        assert runs[0] == runs[1], "%s: two generator runs differ" % m
        out[name] = runs[0] + (tmp / "run0",)
    return out


def test_deterministic(generated):
    """Byte-identical output across runs (checked in the fixture) for every arm listed."""
    names = {codegen.build.default_name(m) for m in GEN_MODELS}
    assert names | {"randarm6"} == set(generated)


def test_generated_c_is_pedantic_clean_without_heap_or_mutable_state(generated, tmp_path):
    """Compiles with -std=c99 -Wall -Wextra -pedantic -Werror; includes only <math.h> and its
    header (which includes only armctl/model.h); calls nothing but libm; no writable data
    (.data/.bss empty: only const tables and relro pointers); every `static` is const or a function."""
    import re
    names = sorted(n for n in generated if n != "randarm6")  # the 1 MB random arm: text checks only
    procs = {}
    for n in names:
        d = generated[n][2]
        procs[n] = subprocess.Popen(["cc", "-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-O0", "-c",
                                     "-I", str(REPO / "core" / "include"), "-I", str(d), str(d / (n + ".c")),
                                     "-o", str(tmp_path / (n + ".o"))])
    assert {n: p.wait() for n, p in procs.items()} == {n: 0 for n in names}
    for n, (c, h, _) in generated.items():
        text, head = c.decode(), h.decode()
        assert sorted({ln for ln in text.splitlines() if ln.startswith("#include")}) == \
            ['#include "%s.h"' % n, "#include <math.h>"], n
        assert [ln for ln in head.splitlines() if ln.startswith("#include")] == ['#include "armctl/model.h"'], n
        for word in NOHEAP_FORBIDDEN:
            assert not re.search(r"\b%s\b" % word, text), (n, word)
        statics = [ln for ln in text.splitlines() if re.match(r"\s*static\b", ln)]
        ok = r"static (const \w+( \*const)? %s_\w+\[|void %s_\w+\()" % (n, n)  # const tables, helpers
        bad = [ln for ln in statics if not re.match(ok, ln)]
        assert not bad, (n, bad)
    for n in names:
        o = str(tmp_path / (n + ".o"))
        und = subprocess.run(["nm", "-u", o], capture_output=True, text=True, check=True).stdout.split()
        und = {u for u in und if u != "U"}
        assert und <= LIBM, (n, und - LIBM)
        common = [ln for ln in subprocess.run(["nm", o], capture_output=True, text=True, check=True).stdout.splitlines()
                  if ln.split()[-2:-1] == ["C"]]
        assert not common, (n, common)
        secs = subprocess.run(["objdump", "-h", o], capture_output=True, text=True, check=True).stdout.splitlines()
        for ln in secs:
            f = ln.split()
            if len(f) >= 3 and f[0].isdigit():
                sec, size = f[1], int(f[2], 16)
                writable = sec in (".data", ".bss") or (sec.startswith((".data.", ".bss.")) and
                                                        not sec.startswith(".data.rel.ro"))
                assert not (writable and size), "%s: %d bytes of writable static data in %s" % (n, size, sec)


def test_header_names_model_hash_and_generator(generated):
    """The header comment names the model file, its sha256, the content key and the generator
    version, lists every frame, and gives every function a contract comment (.h and .c)."""
    import hashlib
    import re
    from codegen import emit
    for m in GEN_MODELS:
        n = codegen.build.default_name(m)
        c, h = generated[n][0].decode(), generated[n][1].decode()
        sha = hashlib.sha256(m.read_bytes()).hexdigest()
        assert "Model: %s (sha256 %s)" % (m.name, sha) in h and "Model: %s (sha256 %s)" % (m.name, sha) in c
        assert emit.VERSION in h and emit.VERSION in c
        assert "Content key (model + generator, = %s_model.source_hash): %s." % (n, codegen.build.source_key(m)) in h
        for src in (h, c):
            for fn in ("T", "J", "dJ", "M", "g", "Cdq", "C", "osc_terms"):
                i = src.index("\n%s %s_%s(" % ("int" if fn in ("T", "J", "dJ", "osc_terms") else "void", n, fn))
                assert src[:i].rstrip().endswith("*/"), (n, fn)
        nframes = int(re.search(r"#define %s_NFRAMES (\d+)" % n.upper(), h).group(1))
        assert len(re.findall(r"^ \* +\d+ \S+ +(body|com|joint|site)$", h, re.M)) == nframes
        assert len(c) < 2_000_000, (n, len(c))
        if n in ("twojoint", "threejoint"):  # planar arms, gravity along the joint axes: g is the constant 0
            body = c[c.index("void %s_g(" % n):]
            body = body[:body.index("\n}\n")]
            assert all(("g[%d] = 0.0;" % i) in body for i in range({"twojoint": 2, "threejoint": 3}[n]))
            assert "cos(" not in body and "sin(" not in body


def test_fused_and_derivatives_consistent():
    arm = arms.load(str(BRANCHY))
    rng = np.random.default_rng(3)
    n = arm.ndof
    for _ in range(5):
        q, dq = rng.uniform(-1, 1, n), rng.normal(size=n)
        x = rng.normal(size=3) * 0.1
        for f in arm.frames:
            T, J, M, g, c = arm.osc_terms(f, q, dq, x)
            np.testing.assert_allclose(T, arm.T(f, q), atol=1e-14)
            np.testing.assert_allclose(J, arm.J(f, q, x), atol=1e-14)
            h = 1e-6
            fd = (arm.J(f, q + h * dq, x) - arm.J(f, q - h * dq, x)) / (2 * h)
            np.testing.assert_allclose(arm.dJ(f, q, dq, x), fd, atol=1e-7)
        np.testing.assert_allclose(M, arm.M(q), atol=1e-14)
        np.testing.assert_allclose(g, arm.g(q), atol=1e-14)
        np.testing.assert_allclose(c, arm.Cdq(q, dq), atol=1e-14)
        C = arm.C(q, dq)
        np.testing.assert_allclose(C @ dq, arm.Cdq(q, dq), atol=1e-12)
        v = rng.normal(size=n)
        np.testing.assert_allclose(arm.Cv(q, dq, v), C @ v, atol=1e-12)
        np.testing.assert_allclose(arm.Cv(q, dq, dq), arm.Cdq(q, dq), atol=1e-12)
        h = 1e-6
        Md = (arm.M(q + h * dq) - arm.M(q - h * dq)) / (2 * h)
        np.testing.assert_allclose(C + C.T, Md, atol=1e-8)


def test_branchy_against_mujoco():
    import mj22  # MuJoCo 2.2 is a hard dependency of the test suite: no skip
    mj = mj22.Model(str(BRANCHY))
    arm = arms.load(str(BRANCHY))
    assert arm.joint_names == ["shoulder", "extend", "wrist"]
    np.testing.assert_allclose(arm.tau_max, [20.0, 40.0, np.inf])
    np.testing.assert_allclose(arm.q_rest, [0.1, 0.02, 0.3])
    qpos0 = mj.field("qpos0").ravel().copy()
    dofs = [mj.dofadr(j) for j in arm.joint_names]
    rng = np.random.default_rng(7)
    for _ in range(5):
        q = rng.uniform(-1, 1, 3)
        qpos = qpos0.copy()
        qpos[[mj.qposadr(j) for j in arm.joint_names]] = q
        mj.forward(qpos, np.zeros(mj.nv))
        np.testing.assert_allclose(arm.M(q), mj.fullM()[np.ix_(dofs, dofs)], atol=1e-12)
        np.testing.assert_allclose(arm.g(q), mj.qfrc_bias()[dofs], atol=1e-12)
        T = arm.T("EE", q)
        np.testing.assert_allclose(T[:3, 3], mj.site_xpos("EE"), atol=1e-14)
        np.testing.assert_allclose(T[:3, :3], mj.site_xmat("EE"), atol=1e-14)
        np.testing.assert_allclose(arm.R("slider:com", q), mj.ximat("slider"), atol=1e-12)


BAD = {
    "ball": ('<joint name="j" type="ball"/>', "ball joint"),
    "free": ("<freejoint/>", "free joint"),
    "geommass": ('<joint name="j"/><geom type="sphere" size="0.1"/>', "infer its mass"),
}


def _write(tmp_path, body, extra="", site=True, name="bad.xml"):
    site_xml = '<site name="EE"/>' if site else ""
    text = ('<mujoco model="bad"><worldbody><body name="b1">%s%s</body></worldbody>%s</mujoco>'
            % (body, site_xml, extra))
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.mark.parametrize("case", sorted(BAD))
def test_unsupported_joint_and_mass(tmp_path, case):
    body, msg = BAD[case]
    if case != "geommass":
        body += '<inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>'
    p = _write(tmp_path, body)
    with pytest.raises(ModelError) as e:
        codegen.build.generate(p, out=tmp_path / "o", progress=False)
    assert str(p) in str(e.value) and msg in str(e.value)
    assert ("<joint" in str(e.value) or "<freejoint" in str(e.value) or "<body" in str(e.value))


def test_other_errors(tmp_path):
    inert = '<joint name="j"/><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>'
    cases = [
        (_write(tmp_path, inert, site=False, name="nosite.xml"), 'site name="EE"'),
        (_write(tmp_path, inert, name="tendon.xml", extra='<tendon><fixed name="t"><joint joint="j" coef="1"/></fixed></tendon>'),
         "tendon"),
    ]
    for p, msg in cases:
        with pytest.raises(ModelError) as e:
            codegen.build.generate(p, out=tmp_path / "o", progress=False)
        assert str(p) in str(e.value) and msg in str(e.value), str(e.value)
    p = tmp_path / "inc.xml"
    p.write_text('<mujoco><include file="other.xml"/><worldbody/></mujoco>')
    with pytest.raises(ModelError, match="include"):
        codegen.build.generate(p, out=tmp_path / "o", progress=False)
    # the CLI reports it and exits 2
    r = subprocess.run([PY, "-m", "codegen", str(p), "--out", str(tmp_path / "o")], cwd=REPO,
                       capture_output=True, text=True)
    assert r.returncode == 2 and "include" in r.stderr


def test_input_validation():
    arm = arms.load(str(TWOJOINT))
    with pytest.raises(ValueError, match="3 elements.*needs 2"):
        arm.M([0.0, 0.0, 0.0])
    with pytest.raises(KeyError, match="link1:com"):
        arm.J("no_such_frame", [0.0, 0.0])
    assert arm.frames[arm.frames.index("EE")] == "EE" and arm.ee_frame == "EE"
    q, dq = [0.1, 0.2], [0.3, 0.4]
    calls = {"T": lambda q, dq, x: arm.T("EE", q), "Tx": lambda q, dq, x: arm.Tx("EE", q, x),
             "R": lambda q, dq, x: arm.R("EE", q), "quaternion": lambda q, dq, x: arm.quaternion("EE", q),
             "J": lambda q, dq, x: arm.J("EE", q, x), "dJ": lambda q, dq, x: arm.dJ("EE", q, dq, x),
             "M": lambda q, dq, x: arm.M(q), "g": lambda q, dq, x: arm.g(q),
             "Cdq": lambda q, dq, x: arm.Cdq(q, dq), "C": lambda q, dq, x: arm.C(q, dq),
             "osc_terms": lambda q, dq, x: arm.osc_terms("EE", q, dq, x)}
    for name, f in calls.items():
        f(q, dq, [0.0, 0.0, 0.1])                       # fine
        with pytest.raises(ValueError, match="q has 1 elements, the arm needs 2"):
            f([0.0], dq, None)
        with pytest.raises(ValueError, match=r"q has non-finite entries at \[1\]"):
            f([0.0, np.nan], dq, None)
        if name in ("dJ", "Cdq", "C", "osc_terms"):
            with pytest.raises(ValueError, match="dq has 3 elements, the arm needs 2"):
                f(q, [0.0, 0.0, 0.0], None)
            with pytest.raises(ValueError, match=r"dq has non-finite entries at \[0\]"):
                f(q, [np.inf, 0.0], None)
        if name in ("Tx", "J", "dJ", "osc_terms"):
            with pytest.raises(ValueError, match="x \\(offset\\) has 2 elements, the arm needs 3"):
                f(q, dq, [0.0, 0.0])
            with pytest.raises(ValueError, match="x \\(offset\\) has non-finite"):
                f(q, dq, [0.0, np.nan, 0.0])
    for name in ("T", "Tx", "R", "quaternion", "J", "dJ", "osc_terms"):
        with pytest.raises(KeyError, match="no_such_frame.*link1:com"):
            getattr(arm, name)("no_such_frame", *([q, dq] if name in ("dJ", "osc_terms") else [q]))
    assert arm.ndof == 2 and len(arm.frames) == 7
    assert arm.q_rest.shape == arm.q_min.shape == arm.q_max.shape == arm.tau_max.shape == (2,)


@pytest.mark.parametrize("model", [TWOJOINT, BRANCHY, REPO / "sim" / "models" / "ur5.xml"],
                         ids=lambda p: p.stem)
def test_bad_frame_id_returns_minus_one(model):
    """T, J, dJ and osc_terms of the C descriptor return -1 for a frame outside 0..nframes-1 and
    leave every output untouched; 0 for every valid frame."""
    import ctypes
    arm = arms.load(str(model))
    d, n = arm._d, arm.ndof
    dp = ctypes.POINTER(ctypes.c_double)
    q, dq, x = np.full(n, 0.3), np.full(n, -0.2), np.array([0.01, 0.02, 0.03])
    for frame in (-1, -1000, d.nframes, d.nframes + 1, 2 ** 31 - 1, -2 ** 31) + tuple(range(d.nframes)):
        bufs = [np.full(16, 7.0), np.full(6 * n, 7.0), np.full(6 * n, 7.0), np.full(n * n, 7.0), np.full(n, 7.0),
                np.full(n, 7.0)]
        T, J, dJ, M, g, c = (b.ctypes.data_as(dp) for b in bufs)
        qp, dqp, xp = q.ctypes.data_as(dp), dq.ctypes.data_as(dp), x.ctypes.data_as(dp)
        rets = [d.T(qp, frame, T), d.J(qp, frame, xp, J), d.J(qp, frame, None, J), d.dJ(qp, dqp, frame, xp, dJ),
                d.osc_terms(qp, dqp, frame, xp, T, J, M, g, c)]
        if 0 <= frame < d.nframes:
            assert rets == [0] * 5, (frame, rets)
        else:
            assert rets == [-1] * 5, (frame, rets)
            assert all(np.all(b == 7.0) for b in bufs), frame


def test_concurrent_loads_share_one_cache_entry(tmp_path):
    """Three processes load the same new arm at once, and all three really build it.

    The compiler wrapper is a barrier: each build waits in it until all three
    processes are compiling, so every process has missed the cache and all
    three race to rename their build into place. Each must end up with the
    one winning entry, and no temporary directory may be left behind."""
    nproc = 3
    marks = tmp_path / "marks"
    marks.mkdir()
    cc = tmp_path / "cc-barrier"
    cc.write_text('#!/bin/sh\ntouch "%s/cc.$$"\ni=0\n'
                  'while [ "$(ls "%s" | grep -c "^cc\\.")" -lt %d ] && [ $i -lt 600 ]; do sleep 0.1; i=$((i+1)); done\n'
                  'exec %s "$@" -O0\n' % (marks, marks, nproc, os.environ.get("CC") or "cc"))
    cc.chmod(0o755)
    env = dict(os.environ, ARMCTL_CACHE=str(tmp_path / "cache"), ARMCTL_BUILD=str(tmp_path / "nobuild"),
               CC=str(cc))
    code = ("from armctl import arms; a = arms.load(%r); print(a._lib._name); "
            "assert abs(a.M([0.1, 0.0, 0.2])[0, 0]) > 0" % str(BRANCHY))
    procs = [subprocess.Popen([PY, "-c", code], env=env, stdout=subprocess.PIPE, text=True)
             for _ in range(nproc)]
    outs = [p.communicate(timeout=300)[0].strip() for p in procs]
    assert all(p.returncode == 0 for p in procs)
    assert len(list(marks.iterdir())) == nproc, "not every process built: no race happened"
    assert len(set(outs)) == 1
    entries = [d.name for d in (tmp_path / "cache").iterdir()]
    assert len(entries) == 1 and not entries[0].startswith(".tmp"), entries


def test_cache_follows_model_generator_and_name(tmp_path, monkeypatch):
    """The cache entry is keyed by the model's bytes, every generator source and the arm name:
    reused while all three stay, rebuilt when any changes."""
    def lib(a):
        return a._lib._name
    assert {f.name for f in (REPO / "codegen").glob("*.py")} <= {f.name for f in codegen.build.generator_files()}
    assert (REPO / "core" / "include" / "armctl" / "model.h").resolve() in \
        [f.resolve() for f in codegen.build.generator_files()]
    text = TWOJOINT.read_text()
    p = tmp_path / "arm2.xml"
    p.write_text(text)
    a = arms.load(str(p))
    assert lib(arms.load(str(p))) == lib(a)
    # same bytes under another name (another C prefix): its own entry, same dynamics
    (tmp_path / "other").mkdir()
    p2 = tmp_path / "other" / "arm2b.xml"
    p2.write_text(text)
    b = arms.load(str(p2))
    assert b.name == "arm2b" and lib(b) != lib(a)
    np.testing.assert_array_equal(b.M([0.3, -0.4]), a.M([0.3, -0.4]))
    # the model changes: regenerated, with the new mass
    assert 'mass="1.32"' in text
    p.write_text(text.replace('mass="1.32"', 'mass="2.64"'))
    c = arms.load(str(p))
    assert lib(c) != lib(a) and c.M([0.3, -0.4])[1, 1] > a.M([0.3, -0.4])[1, 1]
    # a generator source changes: regenerated
    extra = tmp_path / "extra_generator_source.py"
    extra.write_text("# v1\n")
    files = codegen.build.generator_files
    monkeypatch.setattr(codegen.build, "generator_files", lambda: files() + [extra])
    d = arms.load(str(p))
    extra.write_text("# v2\n")
    e = arms.load(str(p))
    assert len({lib(c), lib(d), lib(e)}) == 3
    np.testing.assert_array_equal(e.M([0.3, -0.4]), c.M([0.3, -0.4]))


def _evaluate(model, exprs, q, dq, v=None):
    """Numeric values of symbolic outputs of a gen.Model, by walking its temporaries (and the
    staged work-array slots w_k, each its own expression)."""
    env = {}
    for i, s in enumerate(model.q):
        env[s] = float(q[i])
    for i, s in enumerate(model.dq):
        env[s] = float(dq[i])
    for i, s in enumerate(model.v):
        env[s] = float(0.0 if v is None else v[i])
    st = model.st

    def val(e):
        for x in e.free_symbols:
            if x in env:
                continue
            if x.name.startswith("w_"):
                env[x] = val(st.slots[int(x.name[2:])][1])
            else:
                env[x] = val(model.p.defs[model.p.index[x]][1])
        return float(e.subs({x: env[x] for x in e.free_symbols})) if e.free_symbols else float(e)

    import sys as _sys
    _sys.setrecursionlimit(max(_sys.getrecursionlimit(), 100000))
    return np.array([val(e) for e in exprs])


def test_link_world_and_staged_dynamics_agree():
    """The three formulations gen.py chooses between (link frames, world frame, staged world
    frame) give the same M, g, Cdq and C, and Cv = C v, on branchy (slide, fullinertia, welded
    body, lumped finger). 1e-12 absolute (the same maths in other frames and order); each is
    also checked against MuJoCo (test_vs_mujoco)."""
    from codegen import gen, mjcf, sources
    arm = mjcf.parse(sources.to_mjcf(BRANCHY), str(BRANCHY))
    flat = lambda A: [x for row in A for x in row]  # noqa: E731
    models = {how: gen.Model(arm, choice={f: ("chain" if f in ("T", "J", "dJ") else how)
                                          for f in gen.FUNCTIONS if f not in ("Cv", "osc_terms")}
                                         | {"Cv": "world" if how == "link" else how, "osc_terms": "world"})
              for how in ("link", "world", "staged")}
    n = models["link"].n
    rng = np.random.default_rng(11)
    ref = models["link"]
    for _ in range(2):
        q, dq, v = rng.uniform(-1, 1, n), rng.normal(size=n), rng.normal(size=n)
        a = _evaluate(ref, flat(ref.M) + list(ref.g) + list(ref.Cdq) + flat(ref.C), q, dq)
        C = a[n * n + 2 * n:].reshape(n, n)
        for how, m in models.items():
            b = _evaluate(m, flat(m.M) + list(m.g) + list(m.Cdq) + flat(m.C), q, dq)
            np.testing.assert_allclose(b, a, rtol=0, atol=1e-12, err_msg=how)
            np.testing.assert_allclose(_evaluate(m, m.Cv, q, dq, v), C @ v, rtol=0, atol=1e-12, err_msg=how)


def test_make_regenerates_only_on_model_or_generator_change(tmp_path):
    """codegen/module.mk, dry-run (`make -n -W FILE`) on a build tree whose arm outputs are all
    newer than their inputs: nothing to do; an arm's model file changed: exactly that arm is
    regenerated (and recompiled); any generator source changed: every arm; another file: none."""
    import time
    arms_ = sorted(p.stem for p in (REPO / "sim" / "models").glob("*.xml"))  # every file there is an arm
    assert {"onejoint", "twojoint", "threejoint", "ur5", "jaco2"} <= set(arms_)
    future = time.time() + 100
    targets = []
    for k, ext in enumerate(("c", "h", "o", "a", "so")):
        for a in arms_:
            d = tmp_path / "arms" / a
            d.mkdir(parents=True, exist_ok=True)
            f = d / (("lib%s.%s" if ext in ("a", "so") else "%s.%s") % (a, ext))
            f.write_text("")
            os.utime(f, (future + k, future + k))
            if ext == "so":
                targets.append(str(f))

    def regenerated(*what_if):
        args = ["make", "-n", "BUILD=%s" % tmp_path] + ["-W%s" % w for w in what_if] + targets
        out = subprocess.run(args, cwd=REPO, capture_output=True, text=True, check=True).stdout
        gen = {ln.split("--name ")[1].split()[0] for ln in out.splitlines() if "-m codegen" in ln}
        compiled = {a for a in arms_ if "-c %s/arms/%s/%s.c" % (tmp_path, a, a) in out}
        assert gen == compiled, out  # what is regenerated is recompiled
        return gen

    assert regenerated() == set()
    for a in arms_:
        assert regenerated("sim/models/%s.xml" % a) == {a}
    gen_srcs = sorted(str(p.relative_to(REPO)) for p in (REPO / "codegen").glob("*.py"))
    gen_srcs.append("core/include/armctl/model.h")
    assert sorted(str(f.relative_to(REPO)) for f in codegen.build.generator_files()) == gen_srcs
    for src in gen_srcs:
        assert regenerated(src) == set(arms_), src
    assert regenerated("README.md", "sim/models/README.md", "tools/armctl/arms.py") == set()


def test_cli_shared_progress_and_ee(tmp_path):
    """`python -m codegen MODEL --name N --out D --shared --ee SITE`: one progress line per
    function on stderr, D/N.h, D/N.c and a loadable D/libN.so whose descriptor is N_model with
    the chosen EE; its dynamics equal arms.load's for the same file."""
    import ctypes
    out = tmp_path / "out"
    r = subprocess.run([PY, "-m", "codegen", str(BRANCHY), "--name", "br", "--out", str(out), "--shared",
                        "--ee", "mid"], cwd=REPO, capture_output=True, text=True, check=True)
    for fn in ("model", "T", "J", "M", "g", "Cdq", "dJ", "C", "osc_terms", "cc -shared", "done"):
        assert any(ln.startswith("codegen: br %s " % fn) for ln in r.stderr.splitlines()), (fn, r.stderr)
    assert sorted(p.name for p in out.iterdir()) == ["br.c", "br.h", "libbr.so"]
    lib = ctypes.CDLL(str(out / "libbr.so"))
    mine = arms.Arm(lib, "br", str(BRANCHY), "mid")
    ref = arms.load(str(BRANCHY))
    assert mine.ee_frame == "mid" and ref.ee_frame == "EE" and mine.frames == ref.frames
    q = np.array([0.2, 0.01, -0.4])
    np.testing.assert_array_equal(mine.M(q), ref.M(q))
    np.testing.assert_array_equal(mine.T("mid", q), ref.T("mid", q))
    assert arms.load(str(BRANCHY), ee="mid").ee_frame == "mid"
    r = subprocess.run([PY, "-m", "codegen", str(BRANCHY), "--out", str(tmp_path / "q"), "--quiet"],
                       cwd=REPO, capture_output=True, text=True, check=True)
    assert r.stderr == "" and sorted(p.name for p in (tmp_path / "q").iterdir()) == ["branchy.c", "branchy.h"]


def test_load_shipped_name_despite_directory_of_that_name(tmp_path, monkeypatch):
    """arms.load("twojoint") means the shipped arm even where ./twojoint is a directory
    (e.g. run from $BUILD/arms); a path that is not a file is a FileNotFoundError naming it."""
    (tmp_path / "twojoint").mkdir()
    monkeypatch.chdir(tmp_path)
    arm = arms.load("twojoint")
    assert arm.name == "twojoint" and arm.source == str(TWOJOINT)
    with pytest.raises(FileNotFoundError, match="nosuch.*neither a shipped arm.*twojoint"):
        arms.load("nosuch")
