"""What the codegen proofs (tests/codegen/test_*.py) share; conftest.py holds only the fixtures.

Test modules `import cgcases` (a unique name: `from conftest import ...`
would be ambiguous, tests/python has a conftest.py too).

- `Case` pairs one arm (armctl.arms.load) with its MuJoCo model and knows the
  chain: which MuJoCo dofs are the arm's q, and the qpos to use for the
  joints off the chain (their reference qpos0, zero velocity), so MuJoCo's
  arm sub-block equals the lumped model codegen builds.
- `frame_target` is the ONE place that knows codegen's frame naming scheme.
- `Worst` collects (ours, MuJoCo) pairs and fails with the worst relative error.
"""
import ctypes
import os
import pathlib
import sys

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parents[1]
sys.path.insert(0, str(REPO / "tests" / "python"))

# The shipped arms (must exist), then any other model in sim/models
# (e.g. ur5e, the DH/URDF example's MJCF twin; the demo arm).
SHIPPED = ("onejoint", "twojoint", "threejoint", "ur5", "jaco2")
SHIPPED = SHIPPED + tuple(sorted(p.stem for p in (REPO / "sim" / "models").glob("*.xml")
                                 if p.stem not in SHIPPED))
# Random arms: seeds 0..6 give 2..8 joints (ndof = 2 + seed % 7) and between
# them every form (test_random_arms_cover_every_form checks that).
RANDOM_SEEDS = tuple(range(7))
# Long random arms (seed, ndof), every randarm form, beyond the 2..8 above: the
# staged formulation (codegen/gen.py) at 12 and 16 joints. Arm id "randn<ndof>".
BIG_RANDOM = ((7, 12), (8, 16))


_FAST_CC = {}


class fast_cc:
    """Context: arms compiled into the cache meanwhile use `cc ... -O0`.

    Arms that make has not prebuilt (the random ones) are compiled on first
    load. gcc -O2 needs 13-40 s for a random 8-joint arm's ~1 MB of
    straight-line C on this machine, -O0 a few seconds; the last -O on the
    command line wins. The shipped arms still come from make's -O2 build when
    it is current. ARMCTL_TEST_CC_OPT (e.g. -O2) picks another level. The
    session fixture in conftest.py sets it as CC for every test of this folder
    (URDF/DH arms too: ~1-2 s an arm at -O2); this context is for a Case made
    outside that fixture. Without -ffast-math both levels do the same IEEE
    operations, so the numbers checked do not depend on it.
    """

    def __enter__(self):
        self.saved = os.environ.get("CC")
        if "path" in _FAST_CC:
            os.environ["CC"] = _FAST_CC["path"]
        return self

    def __exit__(self, *exc):
        if self.saved is None:
            os.environ.pop("CC", None)
        else:
            os.environ["CC"] = self.saved
        return False


def model_path(arm_id, randarm_dir):
    """MJCF path of a shipped arm name or 'rand<seed>'."""
    if arm_id.startswith("randn"):
        return randarm_dir / ("randarm_n%s.xml" % arm_id[5:])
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


# Which MuJoCo arrays hold a frame of each kind: (position, rotation, id kind).
_REF_FIELDS = {"body": ("xpos", "xmat", "body"), "com": ("xipos", "ximat", "body"),
               "joint": ("xanchor", "xmat", "joint"), "site": ("site_xpos", "site_xmat", "site")}


def frame_index(mjm, kind, name):
    """(position field, row, rotation field, row, body id) locating a frame in MuJoCo's data."""
    pf, rf, idkind = _REF_FIELDS[kind]
    i = mjm.id(idkind, name)
    if kind == "joint":
        b = int(mjm.field("jnt_bodyid")[i, 0])
        return pf, i, rf, b, b
    if kind == "site":
        b = int(mjm.field("site_bodyid")[i, 0])
        return pf, i, rf, i, b
    return pf, i, rf, i, i


def arm_frames(case):
    """[(frame name, kind, MuJoCo name)] for every frame the arm exposes."""
    arm = case.arm
    kinds = getattr(arm, "frame_kinds", None)
    out = []
    for i, f in enumerate(arm.frames):
        kind, mjname = frame_target(f, None if kinds is None else kinds[i])
        out.append((f, kind, mjname))
    return out


class Worst:
    """Collects (ours, MuJoCo) pairs per quantity; check() finds the worst relative error."""

    def __init__(self, label=""):
        self.label = label
        self.pairs = {}

    def add(self, key, ours, ref, tol, where):
        self.pairs.setdefault(key, (tol, [], [], []))
        _, o, r, w = self.pairs[key]
        o.append(ours)
        r.append(ref)
        w.append(where)

    def check(self, states=None):
        """Fail listing every quantity over tolerance; `where` = (state index, offset or None)."""
        def fmt(w):
            k, extra = w
            if states is None:
                return "state %d" % k
            return "state %d (q; dq) %s offset %s" % (k, "; ".join(
                np.array2string(a, precision=17, separator=",") for a in states[k]), extra)
        bad = []
        summary = []
        for key, (tol, o, r, w) in sorted(self.pairs.items()):
            ours = np.array(o, dtype=float)
            ref = np.array(r, dtype=float)
            assert ours.shape == ref.shape, "%s: shape %s, MuJoCo %s" % (key, ours.shape[1:], ref.shape[1:])
            axes = tuple(range(1, ref.ndim))
            sc = np.maximum(1.0, np.max(np.abs(ref), axis=axes)) if axes else np.maximum(1.0, np.abs(ref))
            err = (np.max(np.abs(ours - ref), axis=axes) if axes else np.abs(ours - ref)) / sc
            err = np.where(np.isfinite(err), err, np.inf)
            i = int(np.argmax(err))
            summary.append((key, float(err[i]), tol, len(o)))
            if not err[i] <= tol:
                bad.append("%s: rel err %.3g > %.1g at %s" % (key, err[i], tol, fmt(w[i])))
        if os.environ.get("ARMCTL_VERIFY_REPORT"):
            # worst relative error per quantity group (frame names collapsed), shown with pytest -s
            groups = {}
            for key, e, tol, cnt in summary:
                g = key.split("[")[0] + ("[x]" if ",x]" in key else "")
                old = groups.get(g, (0.0, tol, 0))
                groups[g] = (max(old[0], e), tol, old[2] + cnt)
            for g, (e, tol, cnt) in sorted(groups.items()):
                print("verify: %s %s max_rel_err=%.2e tol=%.0e n=%d" % (self.label, g, e, tol, cnt))
        assert not bad, "\n".join(bad)


class Case:
    """One arm: armctl's generated model next to MuJoCo 2.2's for the same file."""

    def __init__(self, path):
        import mj22
        from armctl import arms
        self.path = pathlib.Path(path)
        with fast_cc():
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
        self._j6 = np.zeros((6, mjm.nv))  # rows 0-2 jacp, 3-5 jacr: one gather gives [Jv; Jw]
        self._pt = np.zeros(3)
        self._jargs = (mjm._m, mjm._d, self._j6[:3].ctypes.data_as(D), self._j6[3:].ctypes.data_as(D),
                       self._pt.ctypes.data_as(D))

    def jac(self, body, point):
        """(6, n) MuJoCo Jacobian of a world point moving with body `body` (int id), chain columns."""
        self._pt[:] = point
        m, d, jp, jr, pt = self._jargs
        self.mj._mj.mj_jac(m, d, jp, jr, pt, body)
        return self._j6[:, self.dofs]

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


def scale(ref):
    """A quantity's scale for relative tolerances: max |ref|, floor 1."""
    return max(1.0, float(np.max(np.abs(ref))) if np.size(ref) else 1.0)
