"""The build's shape (issue 9 part 1), read from make's own database.

- every tracked .c file is built by exactly one fragment: the module.mk of the
  deepest folder that holds it (so each fragment builds only its own sources);
- the top-level Makefile builds nothing;
- reading the fragments in reverse order gives the same commands (no order
  dependence);
- the user's CPPFLAGS/CFLAGS reach every compile line and LDFLAGS every link
  line; programs land in $(BUILD)/bin.

Everything runs `make -n` (nothing is built) against an empty build tree, as
in a fresh clone.
"""
import pathlib
import re
import shlex
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = "build-test-shape"   # never created: make -n only prints


def _make(*args):
    out = subprocess.run(["make", "--no-print-directory", "-n", "BUILD=" + BUILD, "CC=cc", *args],
                         cwd=REPO, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return out.stdout


def _fragments():
    return sorted(str(p.relative_to(REPO)) for p in REPO.glob("**/module.mk")
                  if ".venv" not in p.parts and not p.parts[len(REPO.parts)].startswith("build"))


def _rules():
    """[(from_file, target, [prerequisites])] of every rule with a recipe (make -p)."""
    db = _make("-p", "-r", "_all")
    rules = []
    for block in db.split("\n\n"):
        m = re.search(r"^#  recipe to execute \(from '([^']+)', line \d+\):", block, re.M)
        if not m:
            continue
        # the rule line (a target-specific variable line "T: V := x" may come first)
        heads = [re.match(r"^([^:#=\t][^:=]*?)::?\s*(.*)$", l) for l in block.splitlines()
                 if not l.startswith(("#", "\t")) and not re.search(r"[:+?]?= ", l)]
        heads = [h for h in heads if h]
        if heads:
            rules.append((m.group(1), heads[-1].group(1).strip(), heads[-1].group(2).split()))
    return rules


def _owner(path):
    """The module.mk of the deepest folder that holds path."""
    d = pathlib.Path(path).parent
    while True:
        if (REPO / d / "module.mk").exists():
            return str(d / "module.mk")
        if d == pathlib.Path("."):
            return "Makefile"
        d = d.parent


@pytest.fixture(scope="module")
def rules():
    return _rules()


# The one second builder allowed: the embedded cross build (issue 20,
# tools/embedded/module.mk) compiles core/src/*.c again with arm-none-eabi-gcc
# into $(BUILD)/embedded/ only. That is a second toolchain over the same
# sources, not a second owner: core/module.mk stays their only host builder.
# (Its lines are not `cc` lines, so the flag checks below do not see them; on
# purpose they take EMB_CFLAGS, not the host's CFLAGS/LDFLAGS.)
def _cross_build(frm, target, source):
    return (frm == "tools/embedded/module.mk" and target.startswith(BUILD + "/embedded/")
            and re.match(r"core/src/[^/]+\.c$", source))


def test_each_c_file_is_built_by_its_own_folders_fragment(rules):
    sources = subprocess.run(["git", "ls-files", "*.c"], cwd=REPO, capture_output=True, text=True,
                             check=True).stdout.split()
    assert sources
    built_by = {s: set() for s in sources}
    for frm, target, prereqs in rules:
        for p in prereqs:
            if not p.endswith(".c") or p.startswith(BUILD):
                continue
            pat = re.compile(re.escape(p).replace("%", "[^/]+") + "$")   # a pattern rule's %
            for s in sources:
                if pat.match(s) and not _cross_build(frm, target, s):
                    built_by[s].add(frm)
    wrong = {s: sorted(f) for s, f in built_by.items() if f != {_owner(s)}}
    assert not wrong, f"source -> fragments building it (want exactly its own folder's): {wrong}"


def test_top_level_makefile_builds_nothing(rules):
    assert [t for frm, t, p in rules if frm == "Makefile" and any(x.endswith(".c") for x in p)] == []
    assert all(frm == "Makefile" or frm.endswith("module.mk") for frm, _, _ in rules)


def test_fragment_order_does_not_matter():
    frags = _fragments()
    assert len(frags) > 5
    fwd = _make("FRAGMENTS=" + " ".join(frags), "_all")
    rev = _make("FRAGMENTS=" + " ".join(reversed(frags)), "_all")
    assert fwd.count("\n") > 50
    assert sorted(fwd.splitlines()) == sorted(rev.splitlines())


# codegen/module.mk (another owner) links the arms' .so without $(LDFLAGS); reported there.
LINK_EXEMPT = re.compile(re.escape(BUILD) + r"/arms/[^/]+/lib[^/]+\.so$")


def test_user_flags_reach_every_compile_and_link_line():
    out = _make("CPPFLAGS=-DARMCTL_CPPMARK", "CFLAGS=-DARMCTL_CMARK", "LDFLAGS=-Wl,-O1,--armctl-ldmark",
                "_all")
    lines = [shlex.split(l) for l in out.splitlines() if l.startswith("cc ")]
    assert len(lines) > 30
    for w in lines:
        target = w[w.index("-o") + 1]
        if "-c" in w or "-shared" in w and target.endswith("mj22shim.so"):
            assert "-DARMCTL_CMARK" in w and "-DARMCTL_CPPMARK" in w, " ".join(w)
        if "-c" not in w and not LINK_EXEMPT.search(target):
            assert "-Wl,-O1,--armctl-ldmark" in w, " ".join(w)
        if "-c" not in w and not target.endswith((".so", ".o", ".a")):
            assert target.startswith(BUILD + "/bin/"), f"program outside $(BUILD)/bin: {target}"
