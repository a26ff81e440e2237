"""Euler axis code ids in the LCM messages: the table documented in
lcmtypes/target_t.lcm, armctl.msgs.EULER_AXES and the id formula agree, and
the core's armctl_rot_axes_from_string and armctl_rot_axes_name give the
same ids, so a number on the wire means one convention everywhere."""
import ctypes
import itertools
import re

import pytest

from armctl import _lib, msgs

import pathlib
LCM = pathlib.Path(__file__).resolve().parents[2] / "lcmtypes"


def test_table_in_lcm_file_matches_msgs():
    text = (LCM / "target_t.lcm").read_text()
    pairs = re.findall(r"\b(\d{1,2}) ([sr][xyz]{3})\b", text)
    table = {int(i): code for i, code in pairs}
    assert sorted(table) == list(range(24))
    assert tuple(table[i] for i in range(24)) == msgs.EULER_AXES


def test_ids_follow_gohlke_tuple_formula():
    # transformations.py: _AXES2TUPLE[code] = (firstaxis, parity, repetition, frame);
    # static 's' codes list the axes in application order, rotating 'r' codes reversed.
    next_axis = [1, 2, 0, 1]
    seen = set()
    for i, code in enumerate(msgs.EULER_AXES):
        frame, rest = divmod(i, 12)
        firstaxis, rest = divmod(rest, 4)
        parity, repetition = divmod(rest, 2)
        a = firstaxis
        b = next_axis[a + parity]
        c = a if repetition else next_axis[a - parity + 1]
        axes = "".join("xyz"[k] for k in (a, b, c))
        expect = ("s" + axes) if frame == 0 else ("r" + axes[::-1])
        assert code == expect, (i, code, expect)
        seen.add(code)
    all_codes = {p + "".join(t) for p in "sr" for t in itertools.product("xyz", repeat=3)
                 if t[0] != t[1] and t[1] != t[2]}
    assert seen == all_codes
    assert msgs.axes_id("rxyz") == msgs.target_t.AXES_RXYZ == 22
    assert msgs.axes_id("sxyz") == msgs.target_t.AXES_SXYZ == 0
    with pytest.raises(ValueError):
        msgs.axes_id("rxxz")


def test_core_rot_uses_same_ids():
    lib = _lib.lib()  # the rot module is part of libarmctl.so: a missing symbol fails
    fn = lib.armctl_rot_axes_from_string
    fn.argtypes = [ctypes.c_char_p]
    fn.restype = ctypes.c_int
    name = lib.armctl_rot_axes_name
    name.argtypes = [ctypes.c_int]
    name.restype = ctypes.c_char_p
    for i, code in enumerate(msgs.EULER_AXES):
        assert fn(code.encode()) == i, code
        assert name(i).decode() == code, (i, code)
    assert fn(b"rxxz") < 0 and fn(b"") < 0
