"""The symbolic engine: the only module of codegen that imports one.

SymPy is the engine of record (armctl's specification names it; it is pure
Python and always installed). symengine is an optional accelerator, 3-8x
faster here, whose output must be byte-identical (tests/codegen/
test_engines.py generates every shipped arm and random arms with both and
compares the bytes). `ARMCTL_SYMBOLIC` picks one:

    sympy      (default) SymPy
    symengine  symengine; an error if it is not installed
    auto       symengine when installed, else SymPy (what `make` uses)

The rest of codegen sees only the names below. Two differences between the
engines are removed here and in emit.Printer, not papered over:
- SymPy distributes a number over a sum (0.5*(a - b) -> 0.5*a - 0.5*b);
  symengine never does. `building()` turns that off (SymPy's
  `distribute(False)`); every expression codegen builds is built inside it.
- The sign inside cos/sin is normalised differently (cos(q - r) against
  cos(-q + r)); emit.Printer prints one canonical form.
"""
import contextlib
import os

from .errors import ModelError

CHOICES = ("sympy", "symengine", "auto")


def _choose():
    want = os.environ.get("ARMCTL_SYMBOLIC", "sympy") or "sympy"
    if want not in CHOICES:
        raise ModelError("ARMCTL_SYMBOLIC=%s: expected one of %s" % (want, ", ".join(CHOICES)))
    if want in ("symengine", "auto"):
        try:
            import symengine
            return "symengine", symengine
        except ImportError:
            if want == "symengine":
                raise ModelError("ARMCTL_SYMBOLIC=symengine, but symengine is not installed "
                                 "(make deps installs it; or use sympy)") from None
    import sympy
    return "sympy", sympy


NAME, _e = _choose()

Symbol = _e.Symbol
Integer = _e.Integer
Add, Mul, Pow = _e.Add, _e.Mul, _e.Pow
cos, sin = _e.cos, _e.sin
expand = _e.expand

if NAME == "sympy":
    from sympy.core.parameters import distribute as _distribute

    def Float(v):
        """A double as an exact engine number (SymPy: 53-bit mantissa, as the C double)."""
        return _e.Float(v, precision=53)

    def building():
        """Context in which codegen builds expressions: numbers are not distributed over sums."""
        return _distribute(False)
else:
    Float = _e.RealDouble

    def building():
        return contextlib.nullcontext()
