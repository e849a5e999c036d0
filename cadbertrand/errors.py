"""The project's exception hierarchy.

Every error cadbertrand raises on purpose derives from :class:`CadBertrandError`.
Errors caused by the input (a malformed curve, a parameter outside the domain, an
unreadable file) also derive from :class:`ValueError`, so callers that already catch
``ValueError`` keep working. The CLI turns any of them into a one-line message and
exit status 2.
"""

from __future__ import annotations

__all__ = [
    "CadBertrandError",
    "CurveError",
    "DegenerateGeometryError",
    "InputFileError",
    "ParameterError",
]


class CadBertrandError(Exception):
    """Root of every error raised on purpose by cadbertrand."""


class CurveError(CadBertrandError, ValueError):
    """The data given for a curve do not describe a valid B-spline curve."""


class ParameterError(CadBertrandError, ValueError):
    """A curve parameter is not finite or lies outside the curve's domain."""


class InputFileError(CadBertrandError, ValueError):
    """A file or curve source cannot be read, parsed or written."""


class DegenerateGeometryError(CadBertrandError, ValueError):
    """The geometry is degenerate where a construction needs it not to be.

    Raised, for example, where the principal normal is needed but the curvature
    vanishes (a straight run or an inflection), or where the speed is zero.
    """
