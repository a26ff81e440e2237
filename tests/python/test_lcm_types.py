"""armlcm types in Python: the .lcm files follow the LCM rules of DESIGN.md,
every type round-trips in-process over memq://, and armctl.msgs.decode
rejects truncated, over-long and wrong-fingerprint buffers with a reason."""
import pathlib
import re
import sys

import lcm
import pytest

from armctl import msgs

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "lcm"))
import lcmfill  # noqa: E402

SPECS = lcmfill.all_types()
NAMES = sorted(SPECS)


def test_every_type_is_exported():
    assert sorted(msgs.TYPE_NAMES) == NAMES
    for n in NAMES:
        assert msgs.TYPES[n] is getattr(msgs, n) is getattr(msgs.armlcm, n)


@pytest.mark.parametrize("name", NAMES)
def test_parser_matches_generated_fields(name):
    # guards lcmfill's .lcm parser, which both round-trip tests rely on
    assert [f[1] for f in SPECS[name]] == list(msgs.TYPES[name].__slots__)


@pytest.mark.parametrize("name", NAMES)
def test_lcm_rules(name):
    """Fixed-size arrays only, no strings (except in arm_info_t, which only
    clients decode), utime + seq first, and every field documented by a comment
    right above it."""
    fields = SPECS[name]
    if name != "arm_info_t":
        assert all(t != "string" for t, _, _ in fields)
        # nor in a nested type
        assert all(t in lcmfill.PRIMITIVES or "string" not in [f[0] for f in SPECS[t]]
                   for t, _, _ in fields)
    assert [f[1] for f in fields[:2]] == ["utime", "seq"]
    assert fields[0][0] == "int64_t" and fields[1][0] == "int64_t"
    lines = (lcmfill.LCMTYPES / f"{name}.lcm").read_text().splitlines()
    for typ, fname, _ in fields:
        idx = [i for i, ln in enumerate(lines)
               if re.match(rf"\s*{typ}\s+{fname}\s*[\[;]", ln)]
        assert len(idx) == 1, (name, fname)
        j = idx[0] - 1
        while j >= 0 and re.match(rf"\s*\w+\s+\w+\s*(\[\d+\]\s*)*;", lines[j]):
            j -= 1  # a group of fields under one comment
        assert j >= 0 and lines[j].strip().startswith("//"), f"{name}.{fname} is undocumented"


@pytest.mark.parametrize("name", NAMES)
def test_fill_values_are_nontrivial(name):
    m = lcmfill.fill(msgs.TYPES[name], SPECS[name], 5)
    for typ, fname, dims in SPECS[name]:
        vals = lcmfill._plain(getattr(m, fname))
        vals = vals if dims else [vals]
        while vals and isinstance(vals[0], list):
            vals = [x for row in vals for x in row]
        if typ != "boolean":
            assert any(v != 0 for v in vals), fname
        if len(vals) > 2:
            assert len(set(vals)) > 1, fname


@pytest.mark.parametrize("name", NAMES)
def test_memq_roundtrip(name):
    cls, fields = msgs.TYPES[name], SPECS[name]
    lc = lcm.LCM("memq://")
    got = []
    lc.subscribe(f"T_{name}", lambda ch, data: got.append(data))
    sent = lcmfill.fill(cls, fields, 300 + NAMES.index(name))
    lc.publish(f"T_{name}", sent.encode())
    assert lc.handle_timeout(1000) > 0
    assert len(got) == 1
    back = msgs.decode(cls, got[0])
    assert lcmfill.differences(fields, back, sent) == []
    # normalised: lists, so it re-encodes to the same bytes
    assert back.encode() == sent.encode()
    for _t, fname, dims in fields:
        if dims:
            assert isinstance(getattr(back, fname), list)


@pytest.mark.parametrize("name", NAMES)
def test_bad_buffers_rejected(name):
    cls = msgs.TYPES[name]
    data = lcmfill.fill(cls, SPECS[name], 9).encode()
    for cut in (0, 1, 7):
        with pytest.raises(msgs.DecodeError) as e:
            msgs.decode(cls, data[:cut])
        assert e.value.reason == "size"
    for cut in (8, 9, len(data) // 2, len(data) - 1):
        with pytest.raises(msgs.DecodeError) as e:
            msgs.decode(cls, data[:cut])
        assert e.value.reason == "size"
        with pytest.raises(ValueError):  # DecodeError is a ValueError
            msgs.decode(cls, data[:cut])
    with pytest.raises(msgs.DecodeError) as e:
        msgs.decode(cls, data + b"\0")
    assert e.value.reason == "size"
    for b in range(8):
        bad = bytearray(data)
        bad[b] ^= 0x01
        with pytest.raises(msgs.DecodeError) as e:
            msgs.decode(cls, bytes(bad))
        assert e.value.reason == "fingerprint"
        with pytest.raises(ValueError):  # the generated decoder refuses it too
            cls.decode(bytes(bad))
    for other in NAMES:
        if other != name:
            with pytest.raises(msgs.DecodeError) as e:
                msgs.decode(cls, msgs.TYPES[other]().encode())
            assert e.value.reason == "fingerprint"


def test_string_truncation_rejected():
    # arm_info_t has strings: a cut anywhere, inside a string too, is 'size'
    cls = msgs.arm_info_t
    data = lcmfill.fill(cls, SPECS["arm_info_t"], 4).encode()
    assert msgs.decode(cls, data).arm_name in lcmfill.STRINGS
    for cut in range(8, len(data)):
        with pytest.raises(msgs.DecodeError) as e:
            msgs.decode(cls, data[:cut])
        assert e.value.reason == "size", cut


def test_arm_info_nested_copies():
    # clients build complete GAINS / OBSTACLES from INFO's nested copies
    info = lcmfill.fill(msgs.arm_info_t, SPECS["arm_info_t"], 12)
    back = msgs.decode(msgs.arm_info_t, info.encode())
    g = msgs.decode(msgs.gains_t, back.gains.encode())
    assert lcmfill.differences(SPECS["gains_t"], g, lcmfill.fill(msgs.gains_t, SPECS["gains_t"], 12)) == []
    assert isinstance(back.gains.rest_q, list) and isinstance(back.obstacles.center[0], list)
    assert len(back.frame_names) == msgs.arm_info_t.MAX_FRAMES
    assert len(back.joint_names) == msgs.arm_info_t.NMAX


def test_client_seq0_is_realtime_us():
    import time
    a = msgs.client_seq0()
    assert abs(a - time.time() * 1e6) < 5e6
    assert msgs.client_seq0() >= a


def test_fingerprints_distinct():
    fps = {msgs.TYPES[n]._get_packed_fingerprint() for n in NAMES}
    assert len(fps) == len(NAMES)


def test_shared_constants():
    t, p, s, c, cmd = msgs.target_t, msgs.path_request_t, msgs.status_t, msgs.control_t, msgs.command_t
    for k in ("ORIENT_NONE", "ORIENT_QUAT", "ORIENT_EULER"):
        assert getattr(t, k) == getattr(p, k)
    assert cmd.MODE_HOLD == 0 and cmd.MODE_TORQUE == 1
    assert [s.MODE_IDLE, s.MODE_RUNNING, s.MODE_HOLD, s.MODE_STOPPED] == [0, 1, 2, 3]
    reasons = [s.REASON_NONE, s.REASON_SIZE, s.REASON_FINGERPRINT, s.REASON_JOINT_COUNT,
               s.REASON_NONFINITE, s.REASON_RANGE, s.REASON_STALE, s.REASON_INVALID,
               s.REASON_ORDER, s.REASON_AUTH]
    assert reasons == list(range(10))
    # one rejected_* counter per reason (except NONE)
    counters = [f for f in s.__slots__ if f.startswith("rejected_")]
    assert len(counters) == len(reasons) - 1
    ops = [c.OP_STOP, c.OP_RESUME, c.OP_CLEAR_FAULT, c.OP_SWITCH_CONTROLLER, c.OP_RESET_INTEGRATOR]
    assert sorted(ops) == [1, 2, 3, 4, 5]
    assert t.FRAME_EE == -1 and t.NMAX == msgs.state_t.NMAX == 16
    assert msgs.arm_info_t.NMAX == 16 and msgs.hand_t.MODE_HOLD_REF == 0
    d = msgs.driver_status_t
    assert d.MODE_SAFE == 0 and d.CAUSE_NONE == 0
    assert [d.CLOCK_REALTIME, d.CLOCK_LOCKSTEP] == [0, 1]
    assert s.CHANNEL_OBSTACLES == 6
    # driver_status_t counts COMMAND rejections with status_t's reasons, one counter each
    dcounters = [f for f in d.__slots__ if f.startswith("rejected_")]
    assert dcounters == counters


def test_channel_table_matches_readme():
    # every type has its channel, as lcmtypes/README.md tables them
    rows = re.findall(r"^\| `(\w+)` \| `<PREFIX>_(\w+)` \|", (lcmfill.LCMTYPES / "README.md").read_text(), re.M)
    assert sorted(t for t, _ in rows) == NAMES
    assert {k: msgs.CHANNEL_TYPES[k].__name__ for _, k in rows} == {k: t for t, k in rows}
    assert len(msgs.CHANNEL_TYPES) == len(NAMES)


def test_channel_helper():
    assert msgs.channel("ur5", "state") == "UR5_STATE"
    assert msgs.channel("JACO2", "Command") == "JACO2_COMMAND"
