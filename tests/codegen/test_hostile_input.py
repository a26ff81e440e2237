"""Proof (issue 8, part 1): a model file can never inject code into the generated C.

- Every name that can reach C (MJCF body, joint, site, default class and
  childclass; URDF link and joint; DH names) must match [A-Za-z0-9_.-]{1,64}
  (codegen/errors.py); anything else is refused at parse time with
  `codegen: error: <file>: <element>: ...` naming the element. The issue's
  payload (a side body whose name closes the comment and adds a constructor
  that runs `system`) is one of the cases: it is refused, and nothing runs.
- The model *path* may contain anything (`*/`, quotes, a newline, `??/`):
  it goes through the one escaping function (emit.ctext), the C compiles
  with -Wall -Wextra -pedantic -Werror (trigraphs and all), and the
  descriptor's `source` string decodes back to the file name exactly.
- Inputs that used to end in a traceback (a non-UTF-8 file, 3000 nested
  bodies) end in `codegen: error:` too.
"""
import ctypes
import shutil
import subprocess
import sys

import pytest

import cgcases

REPO = cgcases.REPO
ONEJOINT = (REPO / "sim" / "models" / "onejoint.xml").read_text()
UR5E_URDF = (REPO / "sim" / "models" / "ur5e.urdf").read_text()
UR5E_DH = (REPO / "sim" / "models" / "ur5e.dh.toml").read_text()

# The payload, as XML attribute text (&quot; &gt; are the XML escapes).
PAYLOAD = ('x*/__attribute__((constructor))static/**/void/**/f(void){extern/**/int/**/'
           'system(const/**/char*);system(&quot;id&gt;out.txt&quot;);}/*')
SIDE = '      <body name="%s" pos="0 0 0.1"><inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/></body>\n'


def _onejoint(old, new):
    assert old in ONEJOINT
    return ONEJOINT.replace(old, new, 1)


SITE_LINE = '      <site name="EE" pos="0.5 0 0" size="0.02"/>\n'
# (case id, file name, text, words the message must contain besides the file)
CASES = [
    ("mjcf_side_body_payload", "m.xml", _onejoint(SITE_LINE, SITE_LINE + SIDE % PAYLOAD), ["<body>", "name"]),
    ("mjcf_chain_body", "m.xml", _onejoint('<body name="link1"', '<body name="link 1"'), ["<body>"]),
    ("mjcf_body_colon_com", "m.xml", _onejoint(SITE_LINE, SITE_LINE + SIDE % "link1:com"), ["<body>", ":com"]),
    ("mjcf_body_newline", "m.xml", _onejoint(SITE_LINE, SITE_LINE + SIDE % "a&#10;b"), ["<body>", "\\n"]),
    ("mjcf_body_trigraph", "m.xml", _onejoint(SITE_LINE, SITE_LINE + SIDE % "a??/"), ["<body>", "??/"]),
    ("mjcf_joint", "m.xml", _onejoint('name="joint0"', 'name="j*/0"'), ["<joint>"]),
    ("mjcf_site", "m.xml", _onejoint(SITE_LINE, SITE_LINE + '      <site name="tip&quot;x"/>\n'), ["<site>"]),
    ("mjcf_default_class", "m.xml", _onejoint('<default>\n    <geom contype="0" conaffinity="0"/>',
                                              '<default>\n    <default class="a/b"><joint/></default>\n'
                                              '    <geom contype="0" conaffinity="0"/>'), ["<default>", "class"]),
    ("mjcf_childclass", "m.xml", _onejoint('<body name="link1" pos="0 0 0">',
                                           '<body name="link1" pos="0 0 0" childclass="c\\d">'),
     ["<body>", "childclass"]),
    ("mjcf_too_long", "m.xml", _onejoint('<body name="link1"', '<body name="%s"' % ("b" * 65)), ["<body>"]),
    ("urdf_fixed_link_payload", "m.urdf", UR5E_URDF.replace(
        "</robot>", '<link name="%s"/><joint name="fx" type="fixed"><parent link="base_link"/>'
        '<child link="%s"/></joint></robot>' % (PAYLOAD, PAYLOAD)), ["<link>"]),
    ("urdf_joint", "m.urdf", UR5E_URDF.replace('joint name="shoulder_pan_joint"',
                                               'joint name="pan */ joint"'), ["<joint>"]),
    ("urdf_robot", "m.urdf", UR5E_URDF.replace('<robot name="ur5e">', '<robot name="ur 5e">'), ["<robot>"]),
    ("dh_link", "m.dh.toml", UR5E_DH.replace('name = "shoulder_link"', 'name = "shoulder*/link"'),
     ["[[link]] row 1 name"]),
    ("dh_joint", "m.dh.toml", UR5E_DH.replace('joint = "shoulder_pan_joint"', 'joint = "pan\\njoint"'),
     ["[[link]] row 1 joint"]),
    ("dh_name", "m.dh.toml", UR5E_DH.replace('name = "ur5e"', 'name = "ur5e\\""'), ["name"]),
]
IDS = [c[0] for c in CASES]


def _write(tmp_path, fname, text):
    p = tmp_path / fname
    p.write_bytes(text.encode("utf-8") if isinstance(text, str) else text)
    return p


def _cli(path, out):
    return subprocess.run([sys.executable, "-m", "codegen", str(path), "--name", "bad", "--out", str(out)],
                          cwd=REPO, capture_output=True, text=True)


@pytest.mark.parametrize("cid,fname,text,words", CASES, ids=IDS)
def test_hostile_name_refused(cid, fname, text, words, tmp_path, monkeypatch):
    """arms.load refuses with a ModelError naming the file, the element and the rule;
    nothing is generated and nothing of the payload runs."""
    from armctl import arms
    from codegen.errors import ModelError
    path = _write(tmp_path, fname, text)
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ModelError) as ei:
        arms.load(str(path))
    msg = str(ei.value)
    assert msg.startswith("%s: " % path), msg
    for w in words + ["[A-Za-z0-9_.-]{1,64}"]:
        assert w in msg, (w, msg)
    assert not (tmp_path / "out.txt").exists()


@pytest.mark.parametrize("cid", ["mjcf_side_body_payload", "urdf_fixed_link_payload", "dh_link"])
def test_hostile_name_cli(cid, tmp_path):
    """python -m codegen: exit 2, one `codegen: error: <file>: <element>: ...` line, no
    traceback, no output files."""
    _, fname, text, words = CASES[IDS.index(cid)]
    path = _write(tmp_path, fname, text)
    r = _cli(path, tmp_path / "out")
    assert r.returncode == 2, r
    assert r.stderr.startswith("codegen: error: %s: " % path), r.stderr
    assert "Traceback" not in r.stderr and words[0] in r.stderr, r.stderr
    assert not (tmp_path / "out").exists()


def test_hostile_model_path_is_escaped(tmp_path):
    """A model path holding `*/`, quotes, a backslash, `??/` and a newline generates C that
    compiles with -Werror (-std=c99, so trigraphs are on), and the descriptor's source string
    is the file name (what the generated code records of the path), byte for byte."""
    from armctl import arms
    from codegen import build
    fname = '"q" \\ ??= \n *b\u00e9.xml'   # '/' cannot be in a file name, so `*/`, `??/` span the directory
    d = tmp_path / 'a*??'
    d.mkdir()
    shutil.copy(REPO / "sim" / "models" / "onejoint.xml", d / fname)
    out = tmp_path / "out"
    build.generate(d / fname, "hostile", out, shared=True, progress=False)
    for f in ("hostile.h", "hostile.c"):
        text = (out / f).read_text()
        assert "Model: \\042q\\042 \\134 \\077\\077= \\012 \\052b\\303\\251.xml (sha256" in text, f
        assert "??" not in text and '"q"' not in text
    lib = ctypes.CDLL(str(out / "libhostile.so"))
    assert arms._Model.in_dll(lib, "hostile_model").source.decode("utf-8") == fname


def test_ctext_every_byte_in_comment_and_literal(tmp_path):
    """emit.ctext/cstr, the one escaping function, on every byte value and on `*/`, `/*`,
    `??/`, `\\` + newline: the C compiles with -Werror -Wall -Wextra -pedantic -std=c99 with
    the text in a comment and in a string literal, and the literal holds the exact bytes."""
    from codegen import emit
    from codegen.build import compile_shared
    nasty = ["".join(chr(b) for b in range(1, 128)), "*/ int x; /*", "a??/\nb", "\\\n",
             "\u00e9\u2603 */\"", "//", "??=??(??)??'??<??>??!??-"]
    src = "".join("/* %s */\nconst char s%d[] = %s;\n" % (emit.ctext(t), i, emit.cstr(t))
                  for i, t in enumerate(nasty))
    c = tmp_path / "t.c"
    c.write_text(src)
    compile_shared(c, tmp_path / "libt.so")
    lib = ctypes.CDLL(str(tmp_path / "libt.so"))
    for i, t in enumerate(nasty):
        got = ctypes.cast(getattr(lib, "s%d" % i), ctypes.c_char_p).value
        assert got == t.encode("utf-8"), (i, got)


def test_not_utf8(tmp_path):
    """A file that is not UTF-8 (MJCF, URDF, DH) is a ModelError naming the file and the
    offending byte, not a UnicodeDecodeError traceback."""
    from codegen import build
    from codegen.errors import ModelError
    for fname, text in (("m.xml", ONEJOINT), ("m.urdf", UR5E_URDF), ("m.dh.toml", UR5E_DH)):
        path = _write(tmp_path, fname, text.encode("utf-8").replace(b"\n", b"\n<!-- \xff -->\n", 1)
                      if fname != "m.dh.toml" else b"# \xff\n" + text.encode("utf-8"))
        with pytest.raises(ModelError) as ei:
            build.generate(path, "m", tmp_path / "out", progress=False)
        assert str(ei.value).startswith("%s: not UTF-8" % path) and "0xff" in str(ei.value)
    r = _cli(tmp_path / "m.xml", tmp_path / "out")
    assert r.returncode == 2 and r.stderr.startswith("codegen: error: ") and "Traceback" not in r.stderr


def _nested_mjcf(n):
    """A one-joint arm (body b0, site EE) with a chain of n - 1 fixed bodies below b0."""
    opens = "".join('<body name="b%d" pos="0 0 0.01"><inertial pos="0 0 0" mass="0.1" '
                    'diaginertia="1e-4 1e-4 1e-4"/>%s' % (i, '<joint name="j0"/><site name="EE"/>'
                                                          if i == 0 else "") for i in range(n))
    return '<mujoco model="deep"><worldbody>%s%s</worldbody></mujoco>\n' % (opens, "</body>" * n)


def _nested_urdf(n):
    links = "".join('<link name="l%d"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" '
                    'iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>' % i for i in range(n + 1))
    joints = "".join('<joint name="j%d" type="%s"><parent link="l%d"/><child link="l%d"/>%s</joint>'
                     % (i, "revolute" if i == 0 else "fixed", i, i + 1,
                        '<limit effort="1" velocity="1" lower="-1" upper="1"/>' if i == 0 else "")
                     for i in range(n))
    return '<robot name="deep">%s%s</robot>\n' % (links, joints)


def _nested_dh(n):
    row = ('[[link]]\na = 0.0\nalpha = 0.0\nd = 0.01\ntheta = 0.0\nmass = 0.1\ncom = [0.0, 0.0, 0.0]\n'
           'inertia = [1e-4, 1e-4, 1e-4, 0.0, 0.0, 0.0]\n')
    return 'convention = "standard"\n' + row * n


@pytest.mark.parametrize("fname,make", [("deep.xml", _nested_mjcf), ("deep.urdf", _nested_urdf),
                                        ("deep.dh.toml", _nested_dh)], ids=["mjcf", "urdf", "dh"])
def test_3000_nested_bodies(fname, make, tmp_path):
    """3000 nested bodies (links, DH rows) are a ModelError naming the file and the element,
    not a RecursionError; the CLI says `codegen: error:`."""
    from codegen import build
    from codegen.errors import ModelError
    path = _write(tmp_path, fname, make(3000))
    with pytest.raises(ModelError) as ei:
        build.generate(path, "deep", tmp_path / "out", progress=False)
    msg = str(ei.value)
    assert msg.startswith("%s: " % path) and ("256 deep" in msg or "16" in msg), msg
    r = _cli(path, tmp_path / "out")
    assert r.returncode == 2 and r.stderr.startswith("codegen: error: %s: " % path), r.stderr
    assert "Traceback" not in r.stderr


def test_deep_but_allowed_tree_generates(tmp_path):
    """Control case: a fixed body tree 200 deep below a one-joint arm is fine (the limit is
    about recursion, not about ordinary models)."""
    from codegen import build
    path = _write(tmp_path, "deep.xml", _nested_mjcf(200))
    build.generate(path, "deep", tmp_path / "out", progress=False, derivs=False)
    assert "Lumped rigidly into b0" in (tmp_path / "out" / "deep.h").read_text()


def test_cli_io_failures_are_errors_not_tracebacks(tmp_path):
    """An output directory that cannot be made, and a compiler that fails (--shared), end in
    `codegen: error:` and exit status 1."""
    import os
    blocker = tmp_path / "file"
    blocker.write_text("")
    model = REPO / "sim" / "models" / "onejoint.xml"
    r = subprocess.run([sys.executable, "-m", "codegen", str(model), "--out", str(blocker / "out"), "--quiet"],
                       cwd=REPO, capture_output=True, text=True)
    assert r.returncode == 1 and r.stderr.startswith("codegen: error: ") and "Traceback" not in r.stderr, r.stderr
    env = dict(os.environ, CC="false")
    r = subprocess.run([sys.executable, "-m", "codegen", str(model), "--out", str(tmp_path / "o"), "--shared",
                        "--quiet"], cwd=REPO, env=env, capture_output=True, text=True)
    assert r.returncode == 1 and r.stderr == "codegen: error: false exited with status 1\n", r.stderr
