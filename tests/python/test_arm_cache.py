"""armctl.arms' cache trusts nothing it finds (issue 16 defects 1 and 2):
entries not owned by the user, writable by group/others, without or with a
wrong checksum, truncated, missing their library, or holding another arm's
library are rebuilt (and replace the bad entry), never loaded.

Each case loads onejoint from a copy of its model outside sim/models (so the
cache, not the build tree, is used) with ARMCTL_CACHE in a scratch folder,
in a child process: a SIGBUS or a planted library's constructor must not
take pytest down with it."""
import os
import pathlib
import shutil
import stat
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
CHILD = r"""
import os, sys, pathlib
import armctl.arms as A
arm = A.load(sys.argv[1])
print("ndof", arm.ndof, "hash", arm.source_hash)
"""


def _load(model, cache):
    env = dict(os.environ, ARMCTL_CACHE=str(cache))
    out = subprocess.run([sys.executable, "-c", CHILD, str(model)], env=env, capture_output=True,
                         text=True, timeout=300)
    assert out.returncode == 0, f"rc={out.returncode}\n{out.stdout}\n{out.stderr}"
    return out.stdout.split()


@pytest.fixture(scope="module")
def primed(tmp_path_factory):
    """A good cache entry of onejoint (from a model copy) and a clean copy of it."""
    d = tmp_path_factory.mktemp("cachetrust")
    model = d / "onejoint.xml"
    shutil.copy(REPO / "sim" / "models" / "onejoint.xml", model)
    cache = d / "cache"
    words = _load(model, cache)
    entries = [p for p in cache.iterdir() if not p.name.startswith(".")]
    assert len(entries) == 1 and words[1] == "1"
    good = d / "good"
    shutil.copytree(entries[0], good, symlinks=True)
    return model, cache, entries[0], good, words[3]


def _fresh(primed):
    model, cache, entry, good, key = primed
    shutil.rmtree(entry, ignore_errors=True)
    for p in cache.iterdir():
        shutil.rmtree(p, ignore_errors=True)
    shutil.copytree(good, entry, symlinks=True)
    (entry / "marker").write_text("the entry as the test left it\n")
    return model, cache, entry, entry / "libonejoint.so", key


def _rebuilt(primed):
    model, cache, entry, good, key = primed
    so = entry / "libonejoint.so"
    st = os.lstat(so)
    assert os.stat(entry).st_uid == os.getuid() and st.st_uid == os.getuid()
    assert not st.st_mode & 0o022 and not stat.S_ISLNK(st.st_mode)
    assert not (entry / "marker").exists()   # a new folder, not the old one fixed up
    assert not [p for p in cache.iterdir() if p.name.startswith((".tmp-", ".bad-"))]
    return so


def test_good_entry_is_used_as_is(primed):
    model, cache, entry, so, key = _fresh(primed)
    ino = os.lstat(so).st_ino
    assert _load(model, cache) == ["ndof", "1", "hash", key]
    assert os.lstat(so).st_ino == ino and (entry / "marker").exists()


@pytest.mark.parametrize("how", ["group_writable", "other_writable_dir", "foreign_owner",
                                 "symlink", "no_checksum", "bad_checksum"])
def test_untrusted_entry_is_rebuilt(primed, how):
    model, cache, entry, so, key = _fresh(primed)
    if how == "group_writable":
        os.chmod(so, 0o775)
    elif how == "other_writable_dir":
        os.chmod(entry, 0o757)
    elif how == "foreign_owner":
        if os.getuid() != 0:
            pytest.fail("run as root (the project's tests do) to give a file away")
        os.chown(so, 65534, 65534)
    elif how == "symlink":
        real = entry.parent / "elsewhere.so"
        shutil.copy(so, real)
        so.unlink()
        so.symlink_to(real)
    elif how == "no_checksum":
        (entry / "libonejoint.so.sha256").unlink()
    else:
        (entry / "libonejoint.so.sha256").write_text("0" * 64 + "\n")
    assert _load(model, cache) == ["ndof", "1", "hash", key]
    _rebuilt(primed)


@pytest.mark.parametrize("size", [1024, 4096, 12288])
def test_truncated_library_is_rebuilt_not_sigbus(primed, size):
    """Defect 2: a .so cut to 1-12 kB made every later load die with SIGBUS."""
    model, cache, entry, so, key = _fresh(primed)
    with open(so, "r+b") as f:
        f.truncate(size)
    assert _load(model, cache) == ["ndof", "1", "hash", key]
    _rebuilt(primed)


def test_entry_without_library_is_rebuilt(primed):
    """Defect 2: a folder without its .so failed forever with ENOTEMPTY."""
    model, cache, entry, so, key = _fresh(primed)
    so.unlink()
    assert _load(model, cache) == ["ndof", "1", "hash", key]
    _rebuilt(primed)


def test_other_arms_library_under_this_key_is_rebuilt(primed, tmp_path):
    """Defect 1: a 2-dof library stored under the 1-dof model's key (own user,
    private modes, valid checksum) was served; its descriptor's hash and
    name give it away once loaded."""
    model, cache, entry, so, key = _fresh(primed)
    sys.path.insert(0, str(REPO))
    import codegen.build as cb
    import hashlib
    out = tmp_path / "two"
    cb.generate(REPO / "sim" / "models" / "twojoint.xml", "onejoint", out, shared=True, progress=False)
    shutil.copy(out / "libonejoint.so", so)
    (entry / "libonejoint.so.sha256").write_text(hashlib.sha256(so.read_bytes()).hexdigest() + "\n")
    os.chmod(so, 0o755)
    assert _load(model, cache) == ["ndof", "1", "hash", key]
    _rebuilt(primed)
