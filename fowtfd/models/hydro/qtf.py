r"""Second-order slow drift by Newman's approximation, from WAMIT's mean-drift coefficients.

The mean drift coefficient ``T_j(w)`` is the diagonal of the difference-frequency QTF (WAMIT
``.12d``, rows with ``PER_i = PER_j`` at the heading): the mean load on DOF ``j`` of a regular wave
of amplitude ``a`` is ``T_j(w) a^2``.  WAMIT writes it per unit amplitude squared, non-dimensional
as ``F = rho g L^m Fbar`` with ``m = 1`` for a force and ``2`` for a moment (``L`` = ULEN).

Newman's approximation of the difference-frequency load of the sea ``eta = sum a_i cos(theta_i)``,
``theta_i = w_i t + phi_i``, replaces the off-diagonal QTF ``T_ij`` by ``sgn(T) sqrt(|T_i| |T_j|)``
(Newman 1974; HydroDyn's ``NewmanApp``):

.. math::  F_j(t) = \mathrm{Re}\Big\{\sum_i a_i\,\mathrm{sgn}(T_{j,i})\sqrt{|T_{j,i}|}\,e^{i\theta_i}
    \;\overline{\sum_k a_k \sqrt{|T_{j,k}|}\,e^{i\theta_k}}\Big\},

the difference-frequency part only (the product of the two analytic signals has no sum
frequencies).  A single component gives ``a^2 T_j(w)``, its mean drift, exactly (the test).
Outside the QTF's frequency range the coefficient is zero (as HydroDyn, which cuts the
difference-frequency forces at the data's range).  Mean-drift file: CSV ``omega_rad_s`` and the six
coefficients [N/m^2, N m/m^2], as ``fowtfd import openfast`` writes from a deck's ``.12d``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.fft

from ...errors import ConfigError, InputError

__all__ = ["MeanDrift", "read_wamit_mean_drift", "load_mean_drift", "slow_drift_record"]


@dataclass(frozen=True)
class MeanDrift:
    omega: np.ndarray           # (M,) rad/s, increasing
    coefficient: np.ndarray     # (M, 6) N/m^2, N m/m^2

    def to_csv(self, path: Path, source: str) -> None:
        with open(path, "w") as fh:
            fh.write(f"# mean drift coefficients (difference-frequency QTF diagonal): {source}\n")
            fh.write("omega_rad_s,surge_N_m2,sway_N_m2,heave_N_m2,roll_Nm_m2,pitch_Nm_m2,"
                     "yaw_Nm_m2\n")
            for w, row in zip(self.omega, self.coefficient):
                fh.write(",".join(repr(float(v)) for v in (w, *row)) + "\n")

    def at(self, w: np.ndarray) -> np.ndarray:
        """Coefficients at ``w`` (linear; zero outside the data's range): (len(w), 6)."""
        inside = (w >= self.omega[0]) & (w <= self.omega[-1])
        out = np.column_stack([np.interp(w, self.omega, self.coefficient[:, j])
                               for j in range(6)])
        return out * inside[:, None]


def read_wamit_mean_drift(path: str | Path, *, rho: float, g: float, ulen: float = 1.0,
                          heading_deg: float = 0.0) -> MeanDrift:
    """The diagonal of a WAMIT difference-frequency QTF file (``.12d``; rows
    ``PER_i PER_j BETA_i BETA_j I |F| phase Re Im``) at ``heading_deg``."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise InputError("QTF file", str(path), "an existing WAMIT .12d file") from None
    rows: dict[float, np.ndarray] = {}
    for n, line in enumerate(text.splitlines(), 1):
        tok = line.split()
        if not tok:
            continue
        if len(tok) != 9:
            raise InputError(f"{path.name}:{n}", len(tok), "9 columns (PER_i PER_j BETA_i BETA_j "
                             "I Mod Pha Re Im)")
        try:
            v = [float(t.replace("D", "E")) for t in tok]
        except ValueError:
            raise InputError(f"{path.name}:{n}", line.strip()[:40], "a row of numbers") from None
        pi, pj, bi, bj, dof, re = v[0], v[1], v[2], v[3], int(v[4]), v[7]
        if pi != pj or abs(bi - heading_deg) > 1e-6 or abs(bj - heading_deg) > 1e-6:
            continue
        if not 1 <= dof <= 6 or pi <= 0:
            raise InputError(f"{path.name}:{n}", (pi, dof), "a positive period and a DOF 1..6")
        rows.setdefault(pi, np.zeros(6))[dof - 1] = rho * g * ulen ** (1 + (dof >= 4)) * re
    if len(rows) < 2:
        raise InputError(path.name, len(rows), f"mean-drift rows (PER_i = PER_j) at heading "
                         f"{heading_deg} deg for two periods or more")
    periods = sorted(rows, reverse=True)
    return MeanDrift(omega=np.array([2 * math.pi / p for p in periods]),
                     coefficient=np.array([rows[p] for p in periods]))


def load_mean_drift(path: str | Path) -> MeanDrift:
    try:
        data = np.loadtxt(path, delimiter=",", comments="#", skiprows=2, ndmin=2)
    except (OSError, ValueError) as exc:
        raise ConfigError(f"mean drift file {path}: {exc}") from None
    if data.shape[1] != 7 or len(data) < 2 or np.any(np.diff(data[:, 0]) <= 0) \
            or not np.all(np.isfinite(data)):
        raise ConfigError(f"mean drift file {path}: needs >= 2 rows of omega (increasing) and "
                          "six coefficients")
    return MeanDrift(omega=data[:, 0], coefficient=data[:, 1:])


def slow_drift_record(waves, drift: MeanDrift, dt: float) -> np.ndarray:
    """Newman's slow-drift load (N, 6) on ``t_n = n dt`` over the wave record (one inverse FFT
    per signal, as :func:`fowtfd.models.waves.excitation_record`)."""
    n = int(round(waves.record_s / dt))
    k = np.rint(waves.omega * waves.record_s / (2 * math.pi)).astype(int)
    T = drift.at(waves.omega)
    c = waves.amplitude * np.exp(1j * waves.phase)
    out = np.empty((n, 6))
    for j in range(6):
        root = np.sqrt(np.abs(T[:, j]))
        z1, z2 = np.zeros(n, complex), np.zeros(n, complex)
        z1[k] = c * np.sign(T[:, j]) * root
        z2[k] = c * root
        out[:, j] = (scipy.fft.ifft(z1) * n * np.conj(scipy.fft.ifft(z2) * n)).real
    return out
