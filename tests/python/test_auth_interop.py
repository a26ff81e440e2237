"""armctl.auth (Python, over pysodium) against core/daemon/msg_auth (C, through
build/bin/auth_tool): the same known-answer vector as tests/unit/test_msg_auth.c,
checked also against Python's own hmac (HMAC-SHA-512 truncated to 32 bytes is
HMAC-SHA512-256); C signs and Python verifies, Python signs and C verifies,
on real encodings of every authenticated type; the rejection rules; key files."""
import hashlib
import hmac
import os
import pathlib
import stat
import subprocess

import pytest

from armctl import auth, msgs

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))
TOOL = BUILD / "bin" / "auth_tool"
KEY = bytes(range(32))
T0 = 1765790000000000
AUTH_TYPES = ("state_t", "command_t", "target_t", "path_request_t", "gains_t", "control_t",
              "obstacles_t", "hand_t", "sim_command_t", "status_t")
KAT_MAC = "8e3a9d72058a1a2ffd9127e00b7096dabdb8354827003bb8ebe9c41dca111458"


@pytest.fixture
def keyfile(tmp_path):
    p = tmp_path / "key"
    p.write_bytes(KEY)
    p.chmod(0o600)
    return p


def c_sign(keyfile, channel, data, sender, now):
    r = subprocess.run([str(TOOL), "sign", str(keyfile), channel, str(sender), str(now)],
                       input=data, capture_output=True, check=True)
    return r.stdout


def c_verify(keyfile, channel, data, now):
    r = subprocess.run([str(TOOL), "verify", str(keyfile), channel, str(now)], input=data,
                       capture_output=True)
    assert r.returncode in (0, 1), r.stderr
    return r.returncode == 0


def test_known_answer():
    msg = bytes(range(8)) + bytes(range(100, 140)) + bytes(48)
    a = auth.Auth(KEY, sender=0x0123456789abcdef)
    s = a.sign("UR5_STATE", msg, now=T0)
    assert s[:48] == msg[:48]
    assert s[48:64] == bytes.fromhex("0123456789abcdef") + T0.to_bytes(8, "big")
    assert s[64:].hex() == KAT_MAC
    # independently: the standard library's HMAC-SHA-512, truncated
    ref = hmac.new(KEY, b"UR5_STATE\0" + s[:64] + bytes(32), hashlib.sha512).digest()[:32]
    assert s[64:] == ref


@pytest.mark.parametrize("name", AUTH_TYPES)
def test_interop_both_ways(keyfile, name):
    cls = msgs.TYPES[name]
    m = cls()
    m.seq = 41
    data = m.encode()
    ch = f"ARM_{name.upper()}"
    now = auth.now_us()
    # C signs, Python verifies; the result decodes with the tail in the fields
    signed = c_sign(keyfile, ch, data, 0x55aa, now)
    assert signed[:-auth.TAIL] == data[:-auth.TAIL] and signed != data
    rx = auth.Auth(KEY)
    assert rx.verify(ch, signed, now) == (0x55aa, now)
    d = msgs.decode(cls, signed)
    assert (d.auth_sender, d.auth_counter, d.seq) == (0x55aa, now, 41)
    with pytest.raises(auth.AuthError) as e:
        rx.verify(ch, signed, now)
    assert e.value.why == "replay"
    # Python signs, C verifies; tampering and the other channel fail in C too
    tx = auth.Auth(KEY)
    s2 = tx.sign(ch, data, now + 1)
    assert c_verify(keyfile, ch, s2, now)
    assert not c_verify(keyfile, "OTHER_" + name.upper(), s2, now)
    bad = bytearray(s2)
    bad[9] ^= 1
    assert not c_verify(keyfile, ch, bytes(bad), now)
    assert not c_verify(keyfile, ch, data, now)   # unauthenticated
    # both sides agree byte for byte given the same sender and counter
    assert auth.Auth(KEY, sender=0x55aa).sign(ch, data, now) == signed


def test_rejections():
    tx, rx = auth.Auth(KEY), auth.Auth(KEY)
    data = msgs.state_t().encode()
    cases = {"mac": [data, auth.Auth(bytes(32)).sign("A_STATE", data, T0)],
             "short": [data[:40]]}
    for why, bufs in cases.items():
        for b in bufs:
            with pytest.raises(auth.AuthError) as e:
                rx.verify("A_STATE", b, T0)
            assert e.value.why == why
    s = tx.sign("A_STATE", data, T0)
    with pytest.raises(auth.AuthError) as e:
        rx.verify("B_STATE", s, T0)
    assert e.value.why == "mac"
    for now in (T0 - auth.WINDOW_US - 1, T0 + auth.WINDOW_US + 1):
        with pytest.raises(auth.AuthError) as e:
            rx.verify("A_STATE", s, now)
        assert e.value.why == "window"
    assert rx.accept("A_STATE", s, T0 + auth.WINDOW_US)   # the edge is inside
    assert not rx.accept("A_STATE", s, T0)
    assert rx.counts == {"accepted": 1, "rejected": 7}
    # the counter: max(previous + 1, clock)
    assert tx.counter == T0
    tx.sign("A_STATE", data, T0 - 5)
    assert tx.counter == T0 + 1


def test_sender_table_full():
    rx = auth.Auth(KEY)
    data = msgs.control_t().encode()
    for k in range(auth.SENDERS):
        assert rx.accept("A_CONTROL", auth.Auth(KEY, sender=100 + k).sign("A_CONTROL", data, T0), T0)
    late = auth.Auth(KEY, sender=999)
    with pytest.raises(auth.AuthError) as e:
        rx.verify("A_CONTROL", late.sign("A_CONTROL", data, T0 + 1), T0 + 1)
    assert e.value.why == "full"
    later = T0 + auth.WINDOW_US + 10
    assert rx.accept("A_CONTROL", late.sign("A_CONTROL", data, later), later)


def test_guard_and_sign_without_key():
    got = []
    h = auth.guard(None, lambda c, d: got.append(d))
    h("X", b"abc")
    assert got == [b"abc"] and auth.sign(None, "X", b"abc") == b"abc"
    a = auth.Auth(KEY)
    h = auth.guard(a, lambda c, d: got.append(d))
    data = msgs.hand_t().encode()
    h("A_HAND", data)
    s = auth.sign(a, "A_HAND", data)
    h("A_HAND", s)
    assert got == [b"abc", s] and a.counts == {"accepted": 1, "rejected": 1}


def test_key_files(tmp_path, keyfile):
    assert auth.Auth.from_file(keyfile).key == KEY
    for mode in (0o640, 0o604, 0o644, 0o660):
        keyfile.chmod(mode)
        with pytest.raises(auth.KeyFileError, match=f"{keyfile}: mode {mode:04o} gives group/other"):
            auth.Auth.from_file(keyfile)
        # the C loader refuses it the same way (auth_tool exits 2 naming the file)
        r = subprocess.run([str(TOOL), "verify", str(keyfile), "A", "0"], input=b"", capture_output=True)
        assert r.returncode == 2 and str(keyfile).encode() in r.stderr and b"chmod 600" in r.stderr
    keyfile.chmod(0o600)
    for n in (0, 31, 33):
        keyfile.write_bytes(bytes(n))
        with pytest.raises(auth.KeyFileError, match="need exactly 32"):
            auth.Auth.from_file(keyfile)
    with pytest.raises(auth.KeyFileError, match="cannot open"):
        auth.Auth.from_file(tmp_path / "missing")
    new = tmp_path / "new"
    assert subprocess.run([str(REPO / ".venv" / "bin" / "python"), "-m", "armctl.auth", "keygen",
                           str(new)]).returncode == 0
    assert stat.S_IMODE(new.stat().st_mode) == 0o600 and len(new.read_bytes()) == 32
    assert auth.Auth.from_file(new).key != KEY
    with pytest.raises(FileExistsError):
        auth.keygen(new)   # never overwrites a key
