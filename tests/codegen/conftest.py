"""Shared fixtures for the codegen proofs (tests/codegen/test_*.py).

- ARMCTL_CACHE points at a session-wide temporary directory, so every arm is
  generated and compiled once per test session and never touches the user's
  cache.
- `mj22` (MuJoCo 2.2 through ctypes, tests/python/mj22.py) is importable.
- `Case` pairs one arm (armctl.arms.load) with its MuJoCo model and knows the
  chain: which MuJoCo dofs are the arm's q, and the qpos to use for the
  joints off the chain (their reference qpos0, zero velocity), so MuJoCo's
  arm sub-block equals the lumped model codegen builds.
- `frame_target` is the ONE place that knows codegen's frame naming scheme.
"""
import ctypes
import os
import pathlib
import sys

import numpy as np
import pytest

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parents[1]
sys.path.insert(0, str(REPO / "tests" / "python"))
sys.path.insert(0, str(HERE))

SHIPPED = ("onejoint", "twojoint", "threejoint", "ur5", "jaco2")
# Random arms: seeds 0..6 give 2..8 joints (ndof = 2 + seed % 7) and between
# them every form (test_random_arms_cover_every_form checks that).
RANDOM_SEEDS = tuple(range(7))


@pytest.fixture(scope="session", autouse=True)
def _armctl_cache(tmp_path_factory):
    """Isolate armctl.arms.load's generated-code cache for the whole session.

    Arms that are not prebuilt by make (the random ones) are compiled into
    that cache. gcc -O2 needs ~40 s for a random 8-joint arm's 1.2 MB of
    straight-line C on this machine, -O0 ~3 s, so the session compiles them
    through a `cc ... -O0` wrapper (the last -O wins). The shipped arms still
    come from make's -O2 build when it is current. Set ARMCTL_TEST_CC_OPT
    (e.g. -O2) to test with another level.
    """
    saved = {k: os.environ.get(k) for k in ("ARMCTL_CACHE", "CC")}
    os.environ["ARMCTL_CACHE"] = str(tmp_path_factory.mktemp("armctl_cache"))
    wrap = tmp_path_factory.mktemp("cc") / "cc-test"
    wrap.write_text('#!/bin/sh\nexec %s "$@" %s\n' % (saved["CC"] or "cc", os.environ.get("ARMCTL_TEST_CC_OPT", "-O0")))
    wrap.chmod(0o755)
    os.environ["CC"] = str(wrap)
    yield
    for k, v in saved.items():
        if v is None:
            os.environ.pop(k, None)
        else:
            os.environ[k] = v


@pytest.fixture(scope="session")
def randarm_dir(tmp_path_factory):
    """Directory holding randarm<seed>.xml for every seed in RANDOM_SEEDS."""
    import randarm
    d = tmp_path_factory.mktemp("randarms")
    for s in RANDOM_SEEDS:
        randarm.write_arm(s, d)
    return d


def model_path(arm_id, randarm_dir):
    """MJCF path of a shipped arm name or 'rand<seed>'."""
    if arm_id.startswith("rand"):
        return randarm_dir / ("randarm%s.xml" % arm_id[4:])
    return REPO / "sim" / "models" / (arm_id + ".xml")


# ---------------------------------------------------------------------------
# Frame naming: codegen's scheme (codegen/README.md). Change only here.
# ---------------------------------------------------------------------------
FRAME_KINDS = ("body", "com", "joint", "site")


def frame_target(frame, kind=None):
    """(kind, MuJoCo object name) of an armctl frame name.

    Scheme (tools/armctl/arms.py, codegen/README.md): body frames by body
    name, "<body>:com", "<joint>:anchor", sites by name. `kind` is the
    arm's frame_kinds entry ("body"/"com"/"joint"/"site" or 0..3); without
    it a plain name is taken to be a site if it is "EE", else a body.
    """
    if isinstance(kind, (int, np.integer)):
        kind = FRAME_KINDS[kind]
    if kind is None:
        kind = "com" if frame.endswith(":com") else "joint" if frame.endswith(":anchor") else \
            "site" if frame == "EE" else "body"
    if kind == "com":
        assert frame.endswith(":com"), frame
        return kind, frame[:-len(":com")]
    if kind == "joint":
        assert frame.endswith(":anchor"), frame
        return kind, frame[:-len(":anchor")]
    return kind, frame


def expected_frames(mjm, chain_bodies, chain_joints):
    """Every (kind, name) a generated arm must expose as a frame."""
    bnames = mjm.names("body")
    jnames = mjm.names("joint")
    snames = mjm.names("site")
    sbody = mjm.field("site_bodyid").ravel()
    jb = set(int(b) for b in mjm.field("jnt_bodyid").ravel())
    out = []
    moving = False
    for b in chain_bodies:
        moving = moving or b in jb
        out.append(("body", bnames[b]))
        if moving:  # world-fixed bodies may have geom-derived inertia and no COM frame
            out.append(("com", bnames[b]))
    for j in chain_joints:
        out.append(("joint", jnames[j]))
    for s, b in enumerate(sbody):
        if b in chain_bodies and snames[s] is not None:
            out.append(("site", snames[s]))
    return out


class Case:
    """One arm: armctl's generated model next to MuJoCo 2.2's for the same file."""

    def __init__(self, path):
        import mj22
        from armctl import arms
        self.path = pathlib.Path(path)
        self.arm = arms.load(str(self.path))
        self.mj = mjm = mj22.Model(str(self.path))
        ee = mjm.id("site", getattr(self.arm, "ee_site", None) or "EE")
        ee_body = int(mjm.field("site_bodyid")[ee, 0])
        self.chain_bodies = mjm.chain(ee_body)
        jb = mjm.field("jnt_bodyid").ravel()
        self.chain_joints = [int(j) for b in self.chain_bodies for j in np.flatnonzero(jb == b)]
        self.dofs = np.array([mjm.dofadr(j) for j in self.chain_joints], dtype=int)
        self.qadr = np.array([mjm.qposadr(j) for j in self.chain_joints], dtype=int)
        self.jtype = mjm.field("jnt_type").ravel()[self.chain_joints]  # 2 slide, 3 hinge
        self.qpos0 = mjm.field("qpos0").ravel().copy()
        self.n = len(self.dofs)
        self.armature = mjm.field("dof_armature").ravel()[self.dofs]
        # mj_jac straight through ctypes into preallocated arrays: mj22.Model.jac
        # costs ~15 us a call, this ~2 us, and the proofs make ~10^5 calls.
        D = ctypes.POINTER(ctypes.c_double)
        self._jp = np.zeros((3, mjm.nv))
        self._jr = np.zeros((3, mjm.nv))
        self._pt = np.zeros(3)
        self._jargs = (mjm._m, mjm._d, self._jp.ctypes.data_as(D), self._jr.ctypes.data_as(D),
                       self._pt.ctypes.data_as(D))

    def jac(self, body, point):
        """(6, n) MuJoCo Jacobian of a world point moving with body `body` (int id), chain columns."""
        self._pt[:] = point
        m, d, jp, jr, pt = self._jargs
        self.mj._mj.mj_jac(m, d, jp, jr, pt, body)
        return np.vstack([self._jp[:, self.dofs], self._jr[:, self.dofs]])

    def sample(self, rng):
        """A random (q, dq) for the arm's chain."""
        q = np.where(self.jtype == 2, rng.uniform(-0.5, 0.5, self.n), rng.uniform(-np.pi, np.pi, self.n))
        dq = rng.normal(0.0, 2.0, self.n) * np.where(self.jtype == 2, 0.3, 1.0)
        return q, dq

    def forward(self, q, dq=None):
        """MuJoCo forward at arm state (q, dq); off-chain joints at qpos0, at rest."""
        qpos = self.qpos0.copy()
        qpos[self.qadr] = q
        qvel = np.zeros(self.mj.nv)
        if dq is not None:
            qvel[self.dofs] = dq
        self.mj.forward(qpos, qvel)
        return self.mj


_cases = {}


@pytest.fixture(scope="session")
def case_for(randarm_dir):
    """case_for(arm_id) -> Case, built once per session per arm."""
    def get(arm_id):
        if arm_id not in _cases:
            p = model_path(arm_id, randarm_dir)
            if not p.exists():
                pytest.fail("%s: model file missing" % p)
            _cases[arm_id] = Case(p)
        return _cases[arm_id]
    return get


def scale(ref):
    """A quantity's scale for relative tolerances: max |ref|, floor 1."""
    return max(1.0, float(np.max(np.abs(ref))) if np.size(ref) else 1.0)
