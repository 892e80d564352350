"""Mooring faults as data: which line, what kind, how large, from when.

The paper's two faults (Table 2):

* ``FAIRLEAD`` (top-segment fault): the line parts at the fairlead; its tension drops to zero.
* ``ANCHOR`` (bottom-segment fault): the anchor slides ``magnitude_m`` towards the platform along
  the line's heading (the paper's 150 m for line 1, 250 m for line 2), so that more of the line lies
  on the seabed.

The symbolic mooring model takes the faults through a parameter vector
``[intact_1..n, anchor_shift_1..n]`` (see :func:`fault_parameters`), so a simulation switches a
fault on by changing a number at ``time_s``, never by switching code paths.
"""

from __future__ import annotations

import enum
import math
import re
from dataclasses import dataclass
from typing import Iterable

import numpy as np

from ...errors import InputError

__all__ = ["FaultKind", "Fault", "parse_fault", "fault_parameters"]


class FaultKind(enum.Enum):
    FAIRLEAD = "fairlead"
    ANCHOR = "anchor"


@dataclass(frozen=True, kw_only=True)
class Fault:
    """One mooring fault.  ``line`` is 1-based, as in the paper; lengths in m, time in s."""

    line: int
    kind: FaultKind
    magnitude_m: float = 0.0
    time_s: float = 0.0

    def __post_init__(self):
        if not isinstance(self.kind, FaultKind):
            raise InputError("fault.kind", self.kind, "'fairlead' or 'anchor'")
        if not isinstance(self.line, int) or self.line < 1:
            raise InputError("fault.line", self.line, "a line number >= 1")
        if not math.isfinite(self.magnitude_m) or self.magnitude_m < 0:
            raise InputError("fault.magnitude_m", self.magnitude_m, ">= 0 m")
        if self.kind is FaultKind.FAIRLEAD and self.magnitude_m != 0:
            raise InputError("fault.magnitude_m", self.magnitude_m,
                             "0 for a fairlead fault (the line's tension becomes zero)")
        if not math.isfinite(self.time_s):
            raise InputError("fault.time_s", self.time_s, "a finite time in s")

    def __str__(self) -> str:
        """The ``--fault`` spelling: ``1:fairlead@1500``, ``2:anchor:250@1500``."""
        mag = f":{self.magnitude_m:g}" if self.kind is FaultKind.ANCHOR else ""
        return f"{self.line}:{self.kind.value}{mag}@{self.time_s:g}"

    def to_dict(self) -> dict:
        return {"line": self.line, "kind": self.kind.value, "magnitude_m": self.magnitude_m,
                "time_s": self.time_s}


_FAULT_RE = re.compile(r"^\s*(\d+)\s*:\s*(fairlead|anchor)\s*(?::\s*([^@\s]+))?\s*(?:@\s*(\S+))?\s*$")


def parse_fault(text: str) -> Fault:
    """Parse ``LINE:fairlead[@T]`` or ``LINE:anchor:THETA[@T]`` (THETA in m, T in s)."""
    m = _FAULT_RE.match(text)
    if not m:
        raise InputError("--fault", text, "LINE:fairlead[@T] or LINE:anchor:THETA[@T]",
                         "e.g. 1:fairlead or 2:anchor:250@1500")
    line, kind, mag, t = m.groups()
    kind = FaultKind(kind)
    if kind is FaultKind.ANCHOR and mag is None:
        raise InputError("--fault", text, "LINE:anchor:THETA with the anchor's slide THETA in m")
    if kind is FaultKind.FAIRLEAD and mag is not None:
        raise InputError("--fault", text, "LINE:fairlead[@T] (a fairlead fault has no magnitude)")
    try:
        magnitude = float(mag) if mag is not None else 0.0
        time = float(t) if t is not None else 0.0
    except ValueError:
        raise InputError("--fault", text, "numbers for THETA [m] and T [s]") from None
    return Fault(line=int(line), kind=kind, magnitude_m=magnitude, time_s=time)


def fault_parameters(faults: Iterable[Fault], n_lines: int, time_s: float | None = None) -> np.ndarray:
    """The fault parameter vector ``[intact_1..n, anchor_shift_1..n]`` at ``time_s``.

    ``time_s=None`` applies every fault regardless of its time.  Raises :class:`InputError` for a
    line number outside ``1..n_lines``.
    """
    intact = np.ones(n_lines)
    shift = np.zeros(n_lines)
    for f in faults:
        if not 1 <= f.line <= n_lines:
            raise InputError("fault.line", f.line, f"a line number in 1..{n_lines}")
        if time_s is not None and time_s < f.time_s:
            continue
        if f.kind is FaultKind.FAIRLEAD:
            intact[f.line - 1] = 0.0
        else:
            shift[f.line - 1] += f.magnitude_m
    return np.concatenate([intact, shift])
