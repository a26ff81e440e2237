"""What codegen refuses, and the checks every model source shares.

One exception, `ModelError`, whose message names the file and the element;
`python -m codegen` prints it as `codegen: error: <message>` and exits 2.
Every source (MJCF, URDF, DH) reads its file with `read_text` and checks its
names with `check_name`, so a bad byte or a hostile name ends the same way
whatever the format.
"""
import math
import pathlib
import re


class ModelError(Exception):
    """A model file is unsupported or malformed; the message names the file and element."""


# Names become C comments, C string literals and armctl frame names
# ("<body>:com", "<joint>:anchor"), so they are limited to characters that
# mean nothing in any of those: no ':' (it would collide with those frame
# names), '/', '*', '?', quotes, backslash or whitespace. MuJoCo accepts more.
NAME_RE = re.compile(r"[A-Za-z0-9_.-]{1,64}")
NAME_RULE = "names must match [A-Za-z0-9_.-]{1,64}"


# Deeper body trees are refused, not recursed into (an arm chain has at most
# 16 joints; this leaves room for fixed frames and side branches).
MAX_DEPTH = 256


def check_name(source, element, name, attr="name"):
    """`name` if it follows NAME_RULE, else ModelError naming the file and element.
    The name is shown with repr() (cut at 80 characters), so control characters are visible."""
    if not isinstance(name, str) or not NAME_RE.fullmatch(name):
        shown = repr(name) if len(str(name)) <= 80 else repr(str(name)[:80]) + "..."
        raise ModelError("%s: %s: %s %s is not allowed (%s)" % (source, element, attr, shown, NAME_RULE))
    return name


def read_text(path):
    """The file at `path` as UTF-8 text; ModelError if it cannot be read or is not UTF-8."""
    path = pathlib.Path(path)
    try:
        data = path.read_bytes()
    except OSError as e:
        raise ModelError("%s: cannot read: %s" % (path, e.strerror or e)) from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ModelError("%s: not UTF-8 text (byte 0x%02x at offset %d)" % (path, data[e.start], e.start)) from None


def floats(text, n=None):
    """The whitespace-separated numbers of `text`, each finite: (values, None), or (None, why)
    naming the first problem ("expected 3 numbers, got '1 2'", "malformed number '0.1x'",
    "number 'nan' is not finite"). The MJCF and URDF readers put their element in front."""
    parts = text.split()
    if n is not None and len(parts) != n:
        return None, "expected %d numbers, got %r" % (n, text)
    out = []
    for p in parts:
        try:
            x = float(p)
        except ValueError:
            return None, "malformed number %r" % p
        if not math.isfinite(x):
            return None, "number %r is not finite" % p
        out.append(x)
    return tuple(out), None
