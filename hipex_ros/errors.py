"""Exceptions of hipex_ros: every bad input ends in one of these, the reason in its message."""


class HipexError(Exception):
    """Base class: bad input to hipex (mesh, flight condition, file, parameter)."""


class MeshError(HipexError):
    """A mesh that cannot be used: missing file, not an STL, empty, no area."""


class AtmosphereRangeError(HipexError, ValueError):
    """An altitude outside the atmosphere model (or not a finite number)."""


class FlightConditionError(HipexError, ValueError):
    """A flight condition that cannot be evaluated (NaN, subsonic, |alpha| > 90 deg, ...)."""


class TableError(HipexError):
    """A trajectory or results file that is missing, unreadable or lacks a column."""


class BagError(HipexError):
    """A rosbag that cannot be read or lacks the expected topics."""
