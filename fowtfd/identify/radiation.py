r"""Radiation memory as a state-space model, fitted in the frequency domain (the paper's eq. radmodel).

The radiation force is ``F_rad = -A_inf xi'' - mu`` with the memory force
``mu(t) = int K(t - tau) xi'(tau) d tau``, whose frequency response is Ogilvie's

.. math::  K(j\omega) = B(\omega) + j\omega\,(A(\omega) - A_\infty).

Each significant DOF pair ``K_ij`` is fitted by :func:`~fowtfd.identify.vectfit.vector_fit` with
the properties every radiation kernel has: stable poles, relative degree one (``K ~ 1/s`` at high
frequency), and ``K(0) = 0`` (imposed on the residues).  The order is raised in steps of two from
2 until the complex-response fit ``R^2 = 1 - sum|K - K_hat|^2 / sum|K - mean K|^2`` over the
database's grid reaches the target.  Passivity, ``Re K_hat(j w) >= 0`` for a diagonal entry (and
``Re K_hat + Re K_hat^T`` positive semi-definite for the assembled model), is checked on a grid ten
times denser than the database's and out to ten times its last frequency; an order whose diagonal
fit is not passive has its residues refitted with ``Re K_hat >= 0`` imposed on that grid
(:func:`~fowtfd.identify.vectfit.enforce_passivity`, poles kept).

Joint ``A_inf``: where a diagonal pair cannot reach the target (the TripleSpar's heave, whose
``A33(w)`` at the top of the band still exceeds ``A_inf`` by 0.25 %, which Kramers-Kronig forbids),
the fit includes a term ``e s`` (Perez & Fossen 2008 identify ``A_inf`` with the kernel): the
strictly proper part is the memory model and ``A_inf + e`` the infinite-frequency added mass that
must go with it (``added_mass_inf_correction``; ``R^2`` is then computed on the kernel with the
corrected ``A_inf``).

"Significant": a diagonal pair whenever its response is not negligible; an off-diagonal pair
``(i, j)`` when ``max|K_ij| >= coupling_threshold * sqrt(max|K_ii| max|K_jj|)`` (default 5 %),
which for the TripleSpar in head seas keeps surge-pitch and sway-roll and drops the rest.  The
MIMO model is the block-diagonal union of the pair models: input the six platform velocities,
output the six memory forces ``mu`` (same sign as the database: ``F_rad = -A_inf xi'' - mu``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import FowtfdError, InputError
from .vectfit import RationalModel, enforce_passivity, passivity_grid, r2_complex, vector_fit

__all__ = ["retardation_frf", "significant_pairs", "PairFit", "RadiationModel", "fit_radiation",
           "retardation_kernel"]


def retardation_frf(db) -> np.ndarray:
    """``K(j w) = B(w) + j w (A(w) - A_inf)`` on the database's grid, shape (N, 6, 6)."""
    w = db.omega[:, None, None]
    return db.radiation_damping + 1j * w * (db.added_mass - db.added_mass_inf[None])


def retardation_kernel(db, t: np.ndarray, taper_fraction: float = 0.0) -> np.ndarray:
    """``K(t) = 2/pi int_0^inf B(w) cos(w t) dw`` (trapezoidal rule on the grid, B(0) = 0 added),
    shape (len(t), 6, 6).

    ``taper_fraction`` > 0 multiplies ``B`` by a raised cosine falling from 1 to 0 over the top
    ``taper_fraction`` of the band.  Without it the cut at the last frequency, where ``B`` is not
    yet small (yaw: 12 % of its peak at 2.3 rad/s), rings in ``K(t)`` as ``B(w_max) sin(w_max t)/t``,
    and truncating that slow ``1/t`` tail adds low-frequency damping errors of either sign."""
    w = np.concatenate([[0.0], db.omega])
    B = np.concatenate([np.zeros((1, 6, 6)), db.radiation_damping])
    if taper_fraction > 0:
        w0 = w[-1] * (1 - taper_fraction)
        x = np.clip((w - w0) / (w[-1] - w0), 0.0, 1.0)
        B = B * (0.5 * (1 + np.cos(np.pi * x)))[:, None, None]
    c = np.cos(np.outer(t, w))                                  # (T, N+1)
    return 2 / np.pi * np.trapezoid(c[:, :, None, None] * B[None], w, axis=1)


def significant_pairs(K: np.ndarray, coupling_threshold: float = 0.05,
                      negligible: float = 1e-6) -> list[tuple[int, int]]:
    peak = np.abs(K).max(axis=0)
    scale = peak.max()
    pairs = [(i, i) for i in range(6) if peak[i, i] > negligible * scale]
    for i in range(6):
        for j in range(6):
            if i != j and (i, i) in pairs and (j, j) in pairs and \
                    peak[i, j] >= coupling_threshold * np.sqrt(peak[i, i] * peak[j, j]):
                pairs.append((i, j))
    return pairs


@dataclass(frozen=True)
class PairFit:
    pair: tuple[int, int]
    model: RationalModel
    r2: float
    passive: bool
    added_mass_inf_correction: float = 0.0     # kg (or kg m, kg m^2) added to A_inf[i, j]

    @property
    def order(self) -> int:
        return self.model.order


@dataclass(frozen=True)
class RadiationModel:
    A: np.ndarray
    B: np.ndarray                 # (n, 6): inputs are the six velocities
    C: np.ndarray                 # (6, n): outputs are the six memory forces
    fits: dict = field(default_factory=dict)      # (i, j) -> PairFit
    passive: bool = True
    added_mass_inf_correction: np.ndarray = field(default_factory=lambda: np.zeros((6, 6)))

    @property
    def states(self) -> int:
        return self.A.shape[0]

    @property
    def stable(self) -> bool:
        return self.states == 0 or bool(np.all(np.linalg.eigvals(self.A).real < 0))

    def frequency_response(self, omega: np.ndarray) -> np.ndarray:
        """``C (j w I - A)^-1 B``, shape (len(omega), 6, 6)."""
        n = self.states
        return np.array([self.C @ np.linalg.solve(1j * w * np.eye(n) - self.A, self.B)
                         for w in omega])

    def impulse_response(self, t: np.ndarray) -> np.ndarray:
        from scipy.linalg import expm
        return np.array([self.C @ expm(self.A * tk) @ self.B for tk in t])


def _passive_siso(model: RationalModel, omega: np.ndarray) -> bool:
    re = model(1j * passivity_grid(omega)).real
    return bool(re.min() >= -1e-6 * np.abs(re).max())


def _fit_pair(omega, k, pair, target_r2, max_order, joint_a_inf=False) -> PairFit:
    best = None
    for order in range(2, max_order + 1, 2):
        model = vector_fit(omega, k, order, zero_at_dc=True, proportional=joint_a_inf)
        e = model.proportional                            # A_inf correction (0 unless joint)
        kc = k - 1j * omega * e                           # kernel with the corrected A_inf
        if pair[0] == pair[1] and not _passive_siso(model, omega):
            model = enforce_passivity(model, omega, kc)    # residues refitted, Re K >= 0
        r2 = r2_complex(kc, model(1j * omega))
        passive = pair[0] != pair[1] or _passive_siso(model, omega)
        fit = PairFit(pair=pair, model=model, r2=r2, passive=passive,
                      added_mass_inf_correction=e)
        if passive and (best is None or r2 > best.r2):
            best = fit
        if passive and r2 >= target_r2:
            return fit
    if best is None:
        raise FowtfdError(f"radiation pair K{pair[0] + 1}{pair[1] + 1}: no passive fit up to "
                          f"order {max_order}")
    return best


def fit_radiation(db, *, target_r2: float = 0.99, max_order: int = 12,
                  coupling_threshold: float = 0.05) -> RadiationModel:
    """Fit every significant pair and assemble the MIMO model (module docstring)."""
    if db.n_frequencies < 20:
        raise InputError("hydrodynamic database", db.n_frequencies,
                         ">= 20 frequencies for a radiation fit")
    K = retardation_frf(db)
    if not np.all(np.isfinite(K)):
        raise InputError("hydrodynamic database", "NaN", "finite added mass and damping")
    fits = {}
    correction = np.zeros((6, 6))
    for (i, j) in significant_pairs(K, coupling_threshold):
        fit = _fit_pair(db.omega, K[:, i, j], (i, j), target_r2, max_order)
        if i == j and fit.r2 < target_r2:
            joint = _fit_pair(db.omega, K[:, i, j], (i, j), target_r2, max_order, joint_a_inf=True)
            if joint.r2 > fit.r2:
                fit = joint
                correction[i, i] = joint.added_mass_inf_correction
        fits[(i, j)] = fit
    blocks = [(p, f.model.state_space()) for p, f in fits.items()]
    n = sum(a.shape[0] for _, (a, _, _) in blocks)
    A, B, C = np.zeros((n, n)), np.zeros((n, 6)), np.zeros((6, n))
    k = 0
    for (i, j), (a, b, c) in blocks:
        m = a.shape[0]
        A[k:k + m, k:k + m] = a
        B[k:k + m, j] = b[:, 0]
        C[i, k:k + m] = c[0]
        k += m
    model = RadiationModel(A=A, B=B, C=C, fits=fits, added_mass_inf_correction=correction)
    H = model.frequency_response(passivity_grid(db.omega))
    passive = all(np.linalg.eigvalsh(0.5 * (h + h.conj().T)).min()
                  >= -1e-6 * np.abs(h).max() for h in H)
    return RadiationModel(A=A, B=B, C=C, fits=fits, passive=passive,
                          added_mass_inf_correction=correction)
