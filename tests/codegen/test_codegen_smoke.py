"""Quick guard of codegen itself (the thorough MuJoCo proofs are test_vs_mujoco.py).

- twojoint: M against the closed-form planar two-link inertia, g == 0 exactly;
- two generator runs in separate processes give byte-identical C and headers;
- the generated C compiles with -std=c99 -Wall -Wextra -pedantic -Werror;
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


def test_deterministic_and_pedantic_clean(tmp_path):
    outs = []
    for k in range(2):
        d = tmp_path / ("run%d" % k)
        subprocess.run([PY, "-m", "codegen", str(BRANCHY), "--name", "branchy", "--out", str(d), "--quiet"],
                       cwd=REPO, check=True, env=dict(os.environ, PYTHONHASHSEED=str(k + 1)))
        outs.append(((d / "branchy.c").read_bytes(), (d / "branchy.h").read_bytes()))
    assert outs[0] == outs[1]
    d = tmp_path / "run0"
    subprocess.run(["cc", "-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-O1", "-c",
                    "-I", str(REPO / "core" / "include"), "-I", str(d), str(d / "branchy.c"),
                    "-o", str(d / "branchy.o")], check=True)
    text = outs[0][0].decode()
    assert "malloc" not in text and "static double" not in text
    includes = sorted({ln for ln in text.splitlines() if ln.startswith("#include")})
    assert includes == ['#include "branchy.h"', "#include <math.h>"]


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


def _evaluate(model, exprs, q, dq):
    """Numeric values of symbolic outputs of a gen.Model, by walking its temporaries."""
    env = {}
    for i, s in enumerate(model.q):
        env[s] = float(q[i])
    for i, s in enumerate(model.dq):
        env[s] = float(dq[i])
    for s, e in model.p.defs:
        env[s] = float(e.subs({x: env[x] for x in e.free_symbols}))
    return np.array([float(e.subs({x: env[x] for x in e.free_symbols})) for e in exprs])


def test_world_and_link_frame_dynamics_agree():
    """The emitted link-frame M, g, Cdq against gen.py's independent world-frame versions."""
    from codegen import gen, mjcf, sources
    arm = mjcf.parse(sources.to_mjcf(BRANCHY), str(BRANCHY))
    m = gen.Model(arm)
    n = m.n
    rng = np.random.default_rng(11)
    for _ in range(3):
        q, dq = rng.uniform(-1, 1, n), rng.normal(size=n)
        flat = lambda A: [x for row in A for x in row]  # noqa: E731
        a = _evaluate(m, flat(m.M) + list(m.g) + list(m.Cdq), q, dq)
        b = _evaluate(m, flat(m.M_world) + list(m.g_world) + list(m.Cdq_world), q, dq)
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
