"""Proof (issue 3): every unsupported MJCF model stops codegen with a clear error.

Each case is a small model that MuJoCo 2.2 itself accepts (checked, except
the malformed ones), so the error is codegen refusing to build a silently
wrong arm, not a broken file. Both entry points are checked:

- CLI `python -m codegen MODEL --name NAME --out DIR`: non-zero exit, a
  message on stderr naming the file and the element, no traceback, no
  output files (all CLI runs are made up front, four processes at a time);
- `armctl.arms.load(path)`: raises codegen.sources.ModelError (or a
  subclass) with the same kind of message.
"""
import os
import subprocess
import sys

import pytest

import cgcases as _cf  # this folder's shared helpers (conftest puts the folder on sys.path)


REPO = _cf.REPO

ARM_BODY = """
    <body name="link1" pos="0 0 0.1">
      <inertial pos="0 0 0.1" mass="1" diaginertia="0.01 0.01 0.005"/>
      <joint name="j1" type="hinge" axis="0 0 1"/>
      <geom type="capsule" fromto="0 0 0 0 0 0.2" size="0.02" contype="0" conaffinity="0"/>
      <body name="link2" pos="0 0 0.2">
        <inertial pos="0 0 0.1" mass="1" diaginertia="0.01 0.01 0.005"/>
        %(j2)s
        <geom type="capsule" fromto="0 0 0 0 0 0.2" size="0.02" contype="0" conaffinity="0"/>
        %(site)s
      </body>
    </body>
"""
GOOD_J2 = '<joint name="j2" type="hinge" axis="0 1 0"/>'
GOOD_SITE = '<site name="EE" pos="0 0 0.2"/>'


def _model(j2=GOOD_J2, site=GOOD_SITE, head="", body=None):
    b = ARM_BODY % {"j2": j2, "site": site} if body is None else body
    return '<mujoco model="bad">\n%s  <worldbody>%s  </worldbody>\n</mujoco>\n' % (head, b)


# (case id, files {name: text}, model file name, extra CLI args, words the message must contain,
#  whether MuJoCo 2.2 loads the file: True / False / None = not checked (MuJoCo reads URDF too))
CASES = [
    ("ball_joint", {"m.xml": _model(j2='<joint name="wrist_ball" type="ball"/>')}, "m.xml", [],
     ["ball", "wrist_ball"], True),
    ("free_joint", {"m.xml": _model(body=ARM_BODY.replace(
        '<joint name="j1" type="hinge" axis="0 0 1"/>', '<freejoint name="float_base"/>') % {
        "j2": GOOD_J2, "site": GOOD_SITE})}, "m.xml", [], ["free"], True),
    ("free_joint_type", {"m.xml": _model(body=ARM_BODY.replace(
        '<joint name="j1" type="hinge" axis="0 0 1"/>', '<joint name="float_base" type="free"/>') % {
        "j2": GOOD_J2, "site": GOOD_SITE})}, "m.xml", [], ["free", "float_base"], True),
    ("no_inertial_from_geoms", {"m.xml": _model(body=ARM_BODY.replace(
        '<inertial pos="0 0 0.1" mass="1" diaginertia="0.01 0.01 0.005"/>\n        %(j2)s',
        '%(j2)s') % {"j2": GOOD_J2, "site": GOOD_SITE})}, "m.xml", [], ["link2", "inertial"], True),
    ("inertiafromgeom_true", {"m.xml": _model(head='  <compiler inertiafromgeom="true"/>\n')}, "m.xml", [],
     ["inertiafromgeom"], True),
    ("include", {"m.xml": _model(head='  <include file="extra.xml"/>\n'),
                 "extra.xml": "<mujoco><option timestep=\"0.001\"/></mujoco>\n"}, "m.xml", [],
     ["include"], True),
    ("missing_ee_site", {"m.xml": _model(site='<site name="tool" pos="0 0 0.2"/>')}, "m.xml", [],
     ["EE", "site"], True),
    ("ee_option_unknown_site", {"m.xml": _model()}, "m.xml", ["--ee", "gripper_tip"], ["gripper_tip"], True),
    ("coordinate_global", {"m.xml": _model(head='  <compiler coordinate="global"/>\n')}, "m.xml", [],
     ["coordinate"], True),
    ("not_xml", {"m.xml": "<mujoco><worldbody><body></worldbody></mujoco>\n"}, "m.xml", [], ["xml"], False),
    ("not_mujoco_root", {"m.xml": "<robot name=\"r\"/>\n"}, "m.xml", [], ["mujoco"], None),
    ("no_joints", {"m.xml": _model(body=ARM_BODY.replace(
        '<joint name="j1" type="hinge" axis="0 0 1"/>', '') % {"j2": "", "site": GOOD_SITE})},
     "m.xml", [], ["joint"], True),
]
IDS = [c[0] for c in CASES]

# Files MuJoCo 2.2 itself rejects: codegen must not build an arm from them
# either (a typo must never become a silently different arm). Checked via the
# CLI: non-zero exit and a message naming the file. (case id, model text,
# word the message must contain)
_J2 = '<joint name="j2" type="hinge" axis="0 1 0"/>'
_I2 = 'diaginertia="0.01 0.01 0.005"/>\n        %(j2)s'
INVALID = [
    ("zero_axis", _model(j2=_J2.replace('axis="0 1 0"', 'axis="0 0 0"')), "axis"),
    ("misspelt_element", _model(j2=_J2.replace("<joint", "<jiont")), "jiont"),
    ("misspelt_attribute", _model(j2=_J2.replace("axis=", "axsi=")), "axsi"),
    ("unknown_class", _model(j2=_J2.replace('type="hinge"', 'class="nope"')), "nope"),
    ("triangle_inequality", _model(body=ARM_BODY.replace(_I2, 'diaginertia="0.01 0.01 0.05"/>\n        %(j2)s') % {
        "j2": _J2, "site": GOOD_SITE}), "inertia"),
    ("negative_mass", _model(body=ARM_BODY.replace('mass="1" ' + _I2, 'mass="-1" ' + _I2) % {
        "j2": _J2, "site": GOOD_SITE}), "mass"),
    ("fullinertia_with_quat", _model(body=ARM_BODY.replace(
        _I2, 'fullinertia="0.01 0.01 0.005 0 0 0" quat="1 0 0 0"/>\n        %(j2)s') % {
        "j2": _J2, "site": GOOD_SITE}), "quat"),
    ("duplicate_joint_name", _model(j2=_J2.replace('name="j2"', 'name="j1"')), "joint"),
    ("bad_number", _model(j2=_J2.replace('axis="0 1 0"', 'axis="0 1 zero"')), "axis"),
    ("bad_mass_number", _model(body=ARM_BODY.replace('mass="1" ' + _I2, 'mass="1kg" ' + _I2) % {
        "j2": _J2, "site": GOOD_SITE}), "mass"),
    ("nan_mass", _model(body=ARM_BODY.replace('mass="1" ' + _I2, 'mass="nan" ' + _I2) % {
        "j2": _J2, "site": GOOD_SITE}), "finite"),
    ("bad_ref_number", _model(j2=_J2.replace("/>", ' ref="abc"/>')), "ref"),
    ("bad_damping_number", _model(j2=_J2.replace("/>", ' damping="x"/>')), "damping"),
    ("bad_gear_number", _model().replace("</worldbody>", '</worldbody>\n  <actuator><motor joint="j2" '
                                          'ctrlrange="-1 1" ctrllimited="true" gear="two"/></actuator>'), "gear"),
    ("actuator_unknown_joint", _model().replace("</worldbody>", '</worldbody>\n  <actuator><motor joint="j3"/></actuator>'),
     "j3"),
]


def _write(tmp_path, files):
    for name, text in files.items():
        (tmp_path / name).write_text(text)


def _msg_ok(msg, path, words):
    """The message names the file and every expected word (case-insensitive)."""
    low = msg.lower()
    missing = [w for w in words if w.lower() not in low]
    return (path.name in msg) and not missing, missing


@pytest.mark.parametrize("case", [c for c in CASES if c[5] is not None],
                         ids=[c[0] for c in CASES if c[5] is not None])
def test_mujoco_view_of_case(case, tmp_path):
    """The file is what the case says: MuJoCo 2.2 accepts it unless it is malformed on purpose."""
    import mj22
    cid, files, main, _, _, mj_loads = case
    _write(tmp_path, files)
    if mj_loads:
        mj22.Model(str(tmp_path / main))
    else:
        with pytest.raises(mj22.MjError):
            mj22.Model(str(tmp_path / main))


def _cli(path, out, extra=()):
    return subprocess.Popen([sys.executable, "-m", "codegen", str(path), "--name", "bad", "--out", str(out)]
                            + list(extra), cwd=str(REPO), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=dict(os.environ, PYTHONPATH=str(REPO)))


@pytest.fixture(scope="module")
def cli_runs(tmp_path_factory):
    """{case id: (model path, out dir, exit code, stdout, stderr)} of `python -m codegen` on every
    CASES and INVALID model, run a few processes at a time (each is mostly interpreter start-up)."""
    jobs = []
    for cid, files, main, extra, _, _ in CASES:
        d = tmp_path_factory.mktemp("cli_" + cid)
        _write(d, files)
        jobs.append((cid, d / main, d / "out", extra))
    for cid, text, _ in INVALID:
        d = tmp_path_factory.mktemp("cli_invalid_" + cid)
        _write(d, {"m.xml": text})
        jobs.append(("invalid:" + cid, d / "m.xml", d / "out", ()))
    runs, running = {}, []
    for job in jobs + [None] * 4:
        if job is not None:
            running.append((job, _cli(job[1], job[2], job[3])))
        while running and (len(running) >= 4 or job is None):
            (cid, path, out, _), proc = running.pop(0)
            so, se = proc.communicate(timeout=120)
            runs[cid] = (path, out, proc.returncode, so, se)
    return runs


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_cli_error(case, cli_runs):
    cid, _, _, _, words, _ = case
    path, out, rc, stdout, stderr = cli_runs[cid]
    assert rc != 0, "codegen accepted %s (%s): stdout %r" % (cid, path, stdout)
    ok, missing = _msg_ok(stderr, path, words)
    assert ok, "stderr %r does not name the file and %s" % (stderr, missing)
    assert "Traceback" not in stderr, stderr
    assert not (out / "bad.c").exists()


@pytest.mark.parametrize("case", [c for c in CASES if not c[3]], ids=[c[0] for c in CASES if not c[3]])
def test_load_error(case, tmp_path):
    from armctl import arms
    from codegen.sources import ModelError
    cid, files, main, _, words, _ = case
    _write(tmp_path, files)
    path = tmp_path / main
    with pytest.raises(ModelError) as ei:
        arms.load(str(path))
    ok, missing = _msg_ok(str(ei.value), path, words)
    assert ok, "message %r does not name the file and %s" % (str(ei.value), missing)


def test_load_missing_file(tmp_path):
    from armctl import arms
    from codegen.sources import ModelError
    with pytest.raises((ModelError, FileNotFoundError)) as ei:
        arms.load(str(tmp_path / "nope.xml"))
    assert "nope.xml" in str(ei.value)


def test_good_model_is_accepted(tmp_path):
    """Control case: the template itself generates and loads (so the errors above are specific)."""
    from armctl import arms
    (tmp_path / "m.xml").write_text(_model())
    arm = arms.load(str(tmp_path / "m.xml"))
    assert arm.ndof == 2


@pytest.mark.parametrize("cid,text,word", INVALID, ids=[c[0] for c in INVALID])
def test_mujoco_rejects_so_codegen_rejects(cid, text, word, tmp_path, cli_runs):
    """MuJoCo 2.2 rejects the file; so do the CLI (exit != 0, message naming the file and the
    offending word, no traceback, no output) and arms.load (ModelError, same message)."""
    import mj22
    from armctl import arms
    from codegen.sources import ModelError
    path = tmp_path / "m.xml"
    path.write_text(text)
    with pytest.raises(mj22.MjError):
        mj22.Model(str(path))
    cpath, out, rc, _, stderr = cli_runs["invalid:" + cid]
    assert rc != 0, "codegen accepted %s, which MuJoCo 2.2 rejects" % cid
    ok, missing = _msg_ok(stderr, cpath, [word])
    assert ok, "stderr %r does not name the file and %s" % (stderr, missing)
    assert "Traceback" not in stderr, stderr
    assert not (out / "bad.c").exists()
    with pytest.raises(ModelError) as ei:
        arms.load(str(path))
    ok, missing = _msg_ok(str(ei.value), path, [word])
    assert ok, "message %r does not name the file and %s" % (str(ei.value), missing)
