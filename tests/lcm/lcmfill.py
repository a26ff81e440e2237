"""lcmfill: the Python twin of tests/lcm/lcm_fill.c.

Reads the field list of every armlcm type straight from lcmtypes/*.lcm (type,
name, fixed dimensions), and fills / compares messages with the same
deterministic values the C side computes, so a C program and Python can
check each other's messages field by field without per-type test code.
"""
import pathlib
import re

REPO = pathlib.Path(__file__).resolve().parents[2]
LCMTYPES = REPO / "lcmtypes"
M32 = 0xFFFFFFFF
M64 = 0xFFFFFFFFFFFFFFFF
# String values, chosen by hash (lcm_fill.c fill_strings, same order).
STRINGS = ("", "ur5", "joint0", "link6:com", "EE", "a much longer name with spaces",
           "sha256:0f1e2d3c4b5a69788796a5b4c3d2e1f0", "/work/sim/models/jaco2.xml")


def _strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def parse_lcm(path):
    """(struct name, [(type, field name, (dims...)), ...]) of one .lcm file, consts skipped."""
    text = _strip_comments(pathlib.Path(path).read_text())
    m = re.search(r"struct\s+(\w+)\s*\{(.*)\}", text, flags=re.S)
    name, body = m.group(1), m.group(2)
    fields = []
    for stmt in body.split(";"):
        stmt = stmt.strip()
        if not stmt or stmt.startswith("const"):
            continue
        fm = re.fullmatch(r"(\w+)\s+(\w+)\s*((?:\[\s*\d+\s*\]\s*)*)", stmt)
        assert fm, f"{path}: cannot parse field {stmt!r} (only fixed-size arrays are allowed)"
        dims = tuple(int(d) for d in re.findall(r"\[\s*(\d+)\s*\]", fm.group(3)))
        fields.append((fm.group(1), fm.group(2), dims))
    return name, fields


def all_types():
    """{struct name: fields} for every lcmtypes/*.lcm."""
    return dict(parse_lcm(p) for p in sorted(LCMTYPES.glob("*.lcm")))


def fnv1a(s):
    h = 2166136261
    for ch in s.encode():
        h = ((h ^ ch) * 16777619) & M32
    return h


def value(typ, name, e, seed):
    """Element e (flat, row-major) of field `name` of type `typ` -- as lcm_fill.c."""
    k = (fnv1a(name) + 2654435761 * (e + 1) + 40503 * seed) & M32
    if typ == "int8_t":
        return k % 201 - 100
    if typ == "byte":
        return k & 0xFF
    if typ == "boolean":
        return bool((k >> 7) & 1)
    if typ == "int16_t":
        return k % 60001 - 30000
    if typ == "int32_t":
        return k % 2000000001 - 1000000000
    if typ == "int64_t":
        v = (k * 6364136223846793005) & M64
        return v - (1 << 64) if v >= (1 << 63) else v
    if typ == "float":
        return (k % 20001 - 10000) / 16.0
    if typ == "double":
        return (k % 2000001 - 1000000) / 1024.0
    if typ == "string":
        return STRINGS[(k >> 3) % len(STRINGS)]
    raise ValueError(f"unsupported LCM type {typ}")


def _shape(typ, name, dims, seed, start=0):
    if not dims:
        return value(typ, name, start, seed)
    inner = 1
    for d in dims[1:]:
        inner *= d
    return [_shape(typ, name, dims[1:], seed, start + i * inner) for i in range(dims[0])]


def fill(cls, fields, seed):
    """A new cls() with every field set from seed; a nested armlcm type (a field
    whose type is another .lcm struct) is filled as its own message with the same seed."""
    msg = cls()
    nested = None
    for typ, name, dims in fields:
        if typ in PRIMITIVES:
            setattr(msg, name, _shape(typ, name, dims, seed))
        else:
            assert not dims, f"{name}: arrays of nested types are not supported"
            nested = nested or all_types()
            setattr(msg, name, fill(type(getattr(msg, name)), nested[typ], seed))
    return msg


PRIMITIVES = ("int8_t", "byte", "boolean", "int16_t", "int32_t", "int64_t", "float", "double",
              "string")


def _plain(v):
    if isinstance(v, (list, tuple, map)):
        return [_plain(x) for x in v]
    if hasattr(v, "__slots__"):  # a nested message
        return {n: _plain(getattr(v, n)) for n in v.__slots__}
    return v


def differences(fields, got, want):
    """List of 'field: got != want' strings (empty when every field matches exactly)."""
    out = []
    for _typ, name, _dims in fields:
        g, w = _plain(getattr(got, name)), _plain(getattr(want, name))
        if g != w:
            out.append(f"{name}: {g!r} != {w!r}")
    return out
