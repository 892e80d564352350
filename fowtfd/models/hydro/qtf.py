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

**From an elevation record** (what an observer has: the elevation previewed ``D`` seconds,
:class:`SlowDriftFilter`).  The same load is ``F_j = Re{z_1 conj(z_2)}`` with ``z_1``, ``z_2`` the
analytic signals of ``eta`` filtered by the zero-phase responses ``sgn(T_j) sqrt|T_j(w)|`` and
``sqrt|T_j(w)|``: one complex filter each, ``G(w) = 2 s(w) sqrt|T_j(w)|`` for ``w > 0`` and 0 for
``w < 0`` (a component ``a cos(w t + phi)`` gives ``s sqrt|T| a e^{i(w t + phi)}``), impulse
response ``g(tau) = 1/(2 pi) int_0^inf G(w) e^{i w tau} dw``.  An observer at ``t`` holds
``eta`` up to ``t + D``: the taps ``tau_m = m dt - D`` (``m = 0..K-1``) reach ``D`` into the
future and ``(K-1) dt - D`` into the past, so that ``F(t_k)`` is a *causal* FIR of the preview
samples ``p[k - m] = eta(t_k - tau_m)``.  The taps are ``g`` truncated to that support
(unweighted: by Parseval the least-squares FIR on it); the past reaches ``2 D``
(``K = 3 D / dt + 1``), which measured better than the symmetric ``[-D, D]`` (on the VolturnUS-S
with D = 18 s, error std 11 / 6 / 12 % of the surge / heave / pitch drift's against 17 / 9 / 15 %)
and nearly as well as any longer one (``tests/test_slow_drift_filter.py``,
``docs/import_openfast.md``).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.fft
import scipy.signal

from ...errors import ConfigError, InputError
from .database import DOF_NAMES

__all__ = ["MeanDrift", "read_wamit_mean_drift", "load_mean_drift", "slow_drift_record",
           "SlowDriftFilter", "slow_drift_filter", "drift_dofs", "DOF_NAMES", "DRIFT_INPUT",
           "drift_input_names", "slow_drift_inputs", "drift_filter_for"]

#: the linear model's slow-drift inputs are DRIFT_INPUT + a DOF name (slow_drift_surge, ...)
DRIFT_INPUT = "slow_drift_"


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


def drift_dofs(drift: MeanDrift, rel: float = 1e-3) -> tuple[int, ...]:
    """The DOFs with a slow drift worth a model input: ``max|T_j|`` above ``rel`` of the largest
    of its kind (forces 0-2, moments 3-5).  A head sea's sway, roll and yaw coefficients are
    numerical noise (VolturnUS-S: 4e-6, 9e-6, 3e-5 of surge's and pitch's)."""
    peak = np.abs(drift.coefficient).max(axis=0)
    out = []
    for j in range(6):
        kind = peak[0:3] if j < 3 else peak[3:6]
        if peak[j] > 0 and peak[j] >= rel * kind.max():
            out.append(j)
    return tuple(out)


@dataclass(frozen=True)
class SlowDriftFilter:
    """Newman's slow drift from the elevation previewed ``preview_s`` (module docstring): the
    causal complex FIRs ``taps_signed`` (``sgn(T) sqrt|T|``) and ``taps`` (``sqrt|T|``), (n_dofs,
    K) each, already multiplied by ``dt``, for the DOFs ``dofs``."""

    dofs: tuple[int, ...]
    taps_signed: np.ndarray
    taps: np.ndarray
    dt: float
    preview_s: float

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(DOF_NAMES[j] for j in self.dofs)

    def load(self, preview: np.ndarray) -> np.ndarray:
        """The slow-drift load (N, n_dofs) [N, N m] at ``t_k`` from the preview samples
        ``preview[k] = eta(t_k + preview_s)`` (N,), each from ``preview[k - K + 1 .. k]`` only
        (the samples before the record's start taken as 0: a calm sea, as the plant's ramp)."""
        p = np.asarray(preview, float)
        if p.ndim != 1 or not np.all(np.isfinite(p)):
            raise InputError("wave preview", f"shape {p.shape}", "a finite 1-D series")
        n = len(p)
        out = np.empty((n, len(self.dofs)))
        for i in range(len(self.dofs)):
            z1 = scipy.signal.oaconvolve(p, self.taps_signed[i])[:n]
            z2 = scipy.signal.oaconvolve(p, self.taps[i])[:n]
            out[:, i] = (z1 * np.conj(z2)).real
        return out

    def step_reference(self, buffer: np.ndarray) -> np.ndarray:
        """One sample of :meth:`load` from the last K preview samples ``buffer`` (oldest first),
        as an embedded caller computes it (a ring buffer, 4 K multiply-adds per DOF)."""
        b = np.asarray(buffer, float)[::-1]
        K = self.taps.shape[1]
        if b.shape != (K,):
            raise InputError("preview buffer", f"shape {b.shape}", f"({K},), the FIR's length")
        return np.array([(np.dot(self.taps_signed[i], b) * np.conj(np.dot(self.taps[i], b))).real
                         for i in range(len(self.dofs))])


def slow_drift_filter(drift: MeanDrift, *, dt: float, preview_s: float,
                      dofs: tuple[int, ...] | None = None) -> SlowDriftFilter:
    """The FIRs of :class:`SlowDriftFilter` for ``drift`` at sample time ``dt`` with the
    elevation known ``preview_s`` ahead (``dofs``: default :func:`drift_dofs`)."""
    if not (math.isfinite(dt) and 0 < dt <= 1.0):
        raise InputError("dt", dt, "a sample time in (0, 1] s")
    if not (math.isfinite(preview_s) and 0 < preview_s <= 120.0):
        raise InputError("preview_s", preview_s, "a wave preview in (0, 120] s")
    dofs = drift_dofs(drift) if dofs is None else tuple(dofs)
    K = int(math.floor(3 * preview_s / dt + 1e-9)) + 1
    tau = np.arange(K) * dt - preview_s
    # the response is zero above the data's range: integrate over [0, w_max] finely enough that
    # the phase w tau turns by < 0.05 rad per step at the longest tap
    w_max = float(drift.omega[-1])
    m = max(2001, int(math.ceil(w_max * np.abs(tau).max() / 0.05)) + 1)
    w = np.linspace(0.0, w_max, m)
    wt = np.full(m, w[1] - w[0])
    wt[0] = wt[-1] = 0.5 * (w[1] - w[0])
    T = drift.at(w)[:, list(dofs)]
    root = 2 * np.sqrt(np.abs(T)) * (wt * dt / (2 * math.pi))[:, None]     # (m, n_dofs)
    G = np.hstack([root * np.sign(T), root])
    g = np.empty((K, G.shape[1]), complex)
    for a in range(0, K, 256):                      # in blocks of taps (memory)
        g[a:a + 256] = np.exp(1j * np.outer(tau[a:a + 256], w)) @ G
    nd = len(dofs)
    taps_signed, taps = g[:, :nd].T.copy(), g[:, nd:].T.copy()
    return SlowDriftFilter(dofs=dofs, taps_signed=taps_signed, taps=taps, dt=float(dt),
                           preview_s=float(preview_s))


def drift_input_names(dofs) -> tuple[str, ...]:
    return tuple(DRIFT_INPUT + DOF_NAMES[j] for j in dofs)


@functools.lru_cache(maxsize=16)
def _filter_cached(path: str, dt: float, preview_s: float, dofs: tuple) -> SlowDriftFilter:
    return slow_drift_filter(load_mean_drift(path), dt=dt, preview_s=preview_s, dofs=dofs)


def slow_drift_inputs(input_names, mean_drift_file: str, preview: np.ndarray, *, dt: float,
                      preview_s: float) -> np.ndarray:
    """The columns of a linear model's (or observer's) slow-drift inputs, in the order of
    ``input_names``, computed from the preview it is given (:class:`SlowDriftFilter`, built once
    per file, sample time, preview and DOFs): (N, n_drift); (N, 0) for a model without them."""
    f = drift_filter_for(input_names, mean_drift_file, dt=dt, preview_s=preview_s)
    return np.zeros((len(preview), 0)) if f is None else f.load(preview)


def drift_filter_for(input_names, mean_drift_file: str, *, dt: float,
                     preview_s: float) -> SlowDriftFilter | None:
    """The :class:`SlowDriftFilter` of a model's slow-drift inputs (in their order; built once
    per file, sample time, preview and DOFs), None for a model without them."""
    names = [n for n in input_names if n.startswith(DRIFT_INPUT)]
    if not names:
        return None
    dofs = tuple(DOF_NAMES.index(n[len(DRIFT_INPUT):]) for n in names)
    return _filter_cached(str(mean_drift_file), float(dt), float(preview_s), dofs)
