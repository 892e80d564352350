"""OpenFAST's own identified hydrodynamic state-space models, read to compare fowtfd's with them.

* ``.ss`` (SS_Fitting, radiation): line 2 the enabled DOFs, line 3 the number of states ``n``,
  line 4 the states per DOF, then ``A`` (n x n), ``B`` (n x 6), ``C`` (6 x n), one row a line.
  HydroDyn's radiation memory force is ``mu = C x``, ``x' = A x + B xi'``, so its frequency
  response approximates ``K(jw) = B(w) + jw (A(w) - A_inf)``.
* ``.ssexctn`` (SS_Excitation_Fitting): line 2 the wave heading, line 3 the time offset ``t_c``,
  line 4 ``n``, line 5 the states per DOF, then ``A`` (n x n), ``B`` (n x 1), ``C`` (6 x n): the
  force per unit wave elevation ``t_c`` seconds ahead, so ``H(jw) e^{jw t_c}`` approximates
  ``X(w)``.

Both are in the deck's dimensional units when the WAMIT files are (ULEN = 1, rho as HydroDyn's;
:func:`frequency_response` applies the scale the caller gives).  Hand-written: no reader in the
venv reads them.  Every error names the file and line.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError

__all__ = ["OpenFastStateSpace", "read_ss_radiation", "read_ss_excitation"]


@dataclass(frozen=True)
class OpenFastStateSpace:
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    states_per_dof: tuple[int, ...]
    time_offset_s: float = 0.0
    source: str = ""

    @property
    def states(self) -> int:
        return self.A.shape[0]

    def frequency_response(self, omega: np.ndarray) -> np.ndarray:
        """``C (jw I - A)^-1 B`` times ``e^{jw t_c}``: (N, 6, m)."""
        n = self.states
        out = np.empty((len(omega), self.C.shape[0], self.B.shape[1]), complex)
        for k, w in enumerate(omega):
            out[k] = self.C @ np.linalg.solve(1j * w * np.eye(n) - self.A, self.B)
        return out * np.exp(1j * omega * self.time_offset_s)[:, None, None]


def _numbers(path: Path, lines: list[str], n: int, first: int, rows: int, cols: int):
    out = []
    for k in range(rows):
        i = first + k
        if i >= len(lines):
            raise InputError(f"{path.name}:{i + 1}", None, f"{rows} rows of a matrix "
                             f"({k} read)", "file ends inside the matrix")
        try:
            vals = [float(v) for v in lines[i].split()]
        except ValueError:
            raise InputError(f"{path.name}:{i + 1}", lines[i].strip()[:40], "a row of numbers") \
                from None
        if len(vals) != cols:
            raise InputError(f"{path.name}:{i + 1}", len(vals), f"{cols} numbers in the row")
        out.append(vals)
    return np.array(out)


def _head(path: Path, lines: list[str], i: int, count: int | None = None) -> list[float]:
    try:
        vals = [float(v) for v in lines[i].split("%")[0].split()]
    except (IndexError, ValueError):
        raise InputError(f"{path.name}:{i + 1}", lines[i].strip() if i < len(lines) else None,
                         "a header line of numbers") from None
    if count is not None and len(vals) != count:
        raise InputError(f"{path.name}:{i + 1}", len(vals), f"{count} numbers")
    return vals


def _read(path) -> tuple[Path, list[str]]:
    path = Path(path)
    try:
        return path, [ln for ln in path.read_text().splitlines()]
    except FileNotFoundError:
        raise InputError("state-space file", str(path), "an existing file") from None


def _state_space(path, lines, row: int, m: int) -> tuple:
    """The state count on line ``row`` (1-based), the states per DOF on the next, then A (n, n),
    B (n, ``m``) and C (6, n): ``(A, B, C, states_per_dof)``."""
    n = int(_head(path, lines, row, 1)[0])
    per = tuple(int(v) for v in _head(path, lines, row + 1, 6))
    if sum(per) != n:
        raise InputError(f"{path.name}:{row + 2}", per,
                         f"states per DOF summing to {n} (line {row + 1})")
    A = _numbers(path, lines, n, row + 2, n, n)
    B = _numbers(path, lines, n, row + 2 + n, n, m)
    C = _numbers(path, lines, n, row + 2 + 2 * n, 6, n)
    return A, B, C, per


def read_ss_radiation(path) -> OpenFastStateSpace:
    path, lines = _read(path)
    return OpenFastStateSpace(*_state_space(path, lines, 2, 6), 0.0, str(path))


def read_ss_excitation(path) -> OpenFastStateSpace:
    path, lines = _read(path)
    tc = _head(path, lines, 2, 1)[0]
    return OpenFastStateSpace(*_state_space(path, lines, 3, 1), tc, str(path))
