"""armctl._ffi: one binding style, constants from the C (issue 9 part 2).

- every status code of core/include/armctl/xmacro.h is in libarmctl's constant
  table, with consecutive values from 0 down, and armctl_strerror names each;
- linalg.NMAX, transformations.AXES and the path constants are the C's;
- a struct mirror whose size differs from the C's is refused;
- no module of the package spells out an axis table or a status number;
- bindings keep their prototypes to themselves.
"""
import ctypes
import pathlib
import re

import pytest

from armctl import _ffi, linalg, msgs, transformations
from armctl.path_planners import _cpath

REPO = pathlib.Path(__file__).resolve().parents[2]
XMACRO = REPO / "core" / "include" / "armctl" / "xmacro.h"


def _xmacro_statuses():
    text = XMACRO.read_text()
    body = text[text.index("#define ARMCTL_STATUS_LIST(X)"):text.index("#define ARMCTL_ROT_AXES_LIST")]
    return [(n, int(v)) for n, v in re.findall(r"X\((\w+),\s*(-?\d+),", body)]


def test_every_status_comes_from_the_one_list():
    listed = _xmacro_statuses()
    assert listed[0] == ("OK", 0) and len(listed) >= 10
    assert [v for _, v in listed] == list(range(0, -len(listed), -1))
    table = {k: v for k, v in _ffi.consts().items() if re.fullmatch(r"ARMCTL_(OK|E[A-Z]+)", k)}
    assert table == {"ARMCTL_" + n: v for n, v in listed}
    for name, value in table.items():
        assert _ffi.strerror(value).startswith(name + ": ")
    assert "unknown" in _ffi.strerror(min(table.values()) - 1)


def test_constants_are_the_cs():
    assert linalg.NMAX == _ffi.const("ARMCTL_NMAX") == msgs.state_t.NMAX
    axes = transformations.AXES
    assert len(axes) == _ffi.const("ARMCTL_ROT_NAXES") == len(set(axes))
    assert axes == msgs.EULER_AXES
    assert XMACRO.read_text().count("X(%s," % axes[0]) == 1
    assert [_cpath.const(n) for n in ("ORIENT_NONE", "ORIENT_EULER", "ORIENT_QUAT")] == [0, 1, 2]
    with pytest.raises(KeyError):
        _ffi.const("ARMCTL_NO_SUCH_CONSTANT")


def test_mirrors_are_size_checked():
    from armctl import arms
    _ffi.check_struct("armctl_model", arms._Model)
    _ffi.check_struct("armctl_path_request", _cpath.Request)
    _ffi.check_enum("ARMCTL_FRAME_", arms.KINDS)
    _ffi.check_enum("ARMCTL_JOINT_", arms.JOINT_TYPES)
    with pytest.raises(RuntimeError, match="ARMCTL_FRAME_JOINT is 2 in C, not 1"):
        _ffi.check_enum("ARMCTL_FRAME_", ("body", "joint", "com", "site"))

    class Short(ctypes.Structure):
        _fields_ = [(f, t) for f, t in arms._Model._fields_[:-1]]
    with pytest.raises(RuntimeError, match="armctl_model"):
        _ffi.check_struct("armctl_model", Short)
    with pytest.raises(RuntimeError, match="armctl_path_request"):
        _ffi.Binding({}, structs={"armctl_path_request": Short}).lib


def test_bindings_keep_their_prototypes():
    a = _ffi.Binding({"armctl_rot_quat_angle": ([_ffi.P, _ffi.P], _ffi.D)}).lib
    b = _ffi.Binding({"armctl_rot_quat_angle": ([_ffi.V, _ffi.V], _ffi.I)}).lib
    assert a.armctl_rot_quat_angle.restype is _ffi.D and b.armctl_rot_quat_angle.restype is _ffi.I
    assert transformations.quaternion_angle([1, 0, 0, 0], [0, 1, 0, 0]) == pytest.approx(3.141592653589793)


def test_no_copied_tables_in_the_package():
    for p in (REPO / "tools" / "armctl").rglob("*.py"):
        text = p.read_text()
        assert "'sxyx'" not in text and '"sxyx"' not in text, f"{p} copies the axis table"
        assert not re.search(r"^\s*_?E[A-Z]+\s*=\s*-\d", text, re.M), f"{p} hard-codes a status"
        assert not re.search(r"^\s*NMAX\s*=\s*\d", text, re.M), f"{p} hard-codes NMAX"


@pytest.mark.parametrize("bad", ["rxyz\0junk", "rxyz\0", "rxy", "rxyzz", ""])
def test_axes_with_a_nul_or_wrong_length_are_refused(bad):
    with pytest.raises(ValueError, match="axes"):
        transformations.euler_matrix(0.1, 0.2, 0.3, axes=bad)
    from armctl.path_planners import PathPlanner
    from armctl.path_planners import position_profiles as pp, velocity_profiles as vp
    with pytest.raises(ValueError, match="axes"):
        PathPlanner(pp.Linear(), vp.Linear(dt=0.01, acceleration=1), axes=bad)
    assert transformations.euler_matrix(0.1, 0.2, 0.3, axes="rxyz").shape == (4, 4)
