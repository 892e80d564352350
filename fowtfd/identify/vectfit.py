r"""Vector fitting of a scalar frequency response by a stable, strictly proper rational model.

Gustavsen & Semlyen (1999), "Rational approximation of frequency domain responses by vector
fitting", IEEE Trans. Power Delivery 14(3): the model

.. math::  H(s) = \sum_{k=1}^{n} \frac{r_k}{s - p_k}

(relative degree one, as the radiation kernel needs) is fitted to samples ``H(j w_m)`` by
alternating (1) pole relocation, a linear least-squares problem for a weighting function whose
zeros are the new poles, and (2) residue identification, a linear least-squares problem with the
poles fixed.  Unstable poles are reflected into the left half plane after each relocation.  A
linear equality ``H(0) = -sum r_k / p_k = 0`` can be imposed on the residues (the radiation kernel
vanishes at zero frequency).  Complex poles come in conjugate pairs and the basis is kept real
(the "real formulation"), so the model converts to a real state space exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

__all__ = ["RationalModel", "vector_fit", "vector_fit_common", "enforce_passivity", "passivity_grid",
           "r2_complex"]


@dataclass(frozen=True)
class RationalModel:
    poles: np.ndarray          # (n,) complex; conjugate pairs adjacent, real poles real
    residues: np.ndarray       # (n,) complex, matching the poles
    proportional: float = 0.0  # e of an (optional, separately reported) e s term; not in __call__

    @property
    def order(self) -> int:
        return len(self.poles)

    def __call__(self, s) -> np.ndarray:
        s = np.asarray(s, complex)
        return (self.residues[None, :] / (s[:, None] - self.poles[None, :])).sum(axis=1)

    def state_space(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Real (A, B, C) with ``H(s) = C (sI - A)^-1 B``: 1x1 blocks for real poles, 2x2 blocks
        ``[[a, b], [-b, a]]`` for each pair ``a +- jb``."""
        n = self.order
        A, B, C = np.zeros((n, n)), np.zeros((n, 1)), np.zeros((1, n))
        k = 0
        while k < n:
            p, r = self.poles[k], self.residues[k]
            if abs(p.imag) < 1e-12 * max(1.0, abs(p)):
                A[k, k], B[k, 0], C[0, k] = p.real, 1.0, r.real
                k += 1
            else:
                a, b = p.real, abs(p.imag)
                if p.imag < 0:
                    r = np.conj(r)
                A[k:k + 2, k:k + 2] = [[a, b], [-b, a]]
                B[k:k + 2, 0] = [2.0, 0.0]
                C[0, k:k + 2] = [r.real, r.imag]
                k += 2
        return A, B, C


def r2_complex(h: np.ndarray, h_fit: np.ndarray) -> float:
    """``1 - sum|h - h_fit|^2 / sum|h - mean(h)|^2`` on complex samples."""
    h, h_fit = np.asarray(h), np.asarray(h_fit)
    return float(1 - np.sum(np.abs(h - h_fit) ** 2) / np.sum(np.abs(h - h.mean()) ** 2))


def _basis(s: np.ndarray, poles: np.ndarray) -> np.ndarray:
    """Real-formulation partial-fraction basis: columns for each real pole / conjugate pair."""
    cols = []
    k = 0
    while k < len(poles):
        p = poles[k]
        if abs(p.imag) < 1e-12 * max(1.0, abs(p)):
            cols.append(1 / (s - p))
            k += 1
        else:
            cols.append(1 / (s - p) + 1 / (s - np.conj(p)))
            cols.append(1j / (s - p) - 1j / (s - np.conj(p)))
            k += 2
    return np.column_stack(cols)


def _residues_from_coefficients(poles: np.ndarray, c: np.ndarray) -> np.ndarray:
    res = np.zeros(len(poles), complex)
    k = 0
    while k < len(poles):
        p = poles[k]
        if abs(p.imag) < 1e-12 * max(1.0, abs(p)):
            res[k] = c[k]
            k += 1
        else:
            res[k] = c[k] + 1j * c[k + 1]
            res[k + 1] = c[k] - 1j * c[k + 1]
            k += 2
    return res


def _real_ls(M: np.ndarray, b: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Least squares on complex rows split into real and imaginary parts."""
    Mw, bw = M * weights[:, None], b * weights
    Ar = np.vstack([Mw.real, Mw.imag])
    br = np.concatenate([bw.real, bw.imag])
    scale = np.linalg.norm(Ar, axis=0)
    scale[scale == 0] = 1
    x = np.linalg.lstsq(Ar / scale, br, rcond=None)[0]
    return x / scale


def _initial_poles(omega: np.ndarray, order: int) -> np.ndarray:
    """Weakly damped conjugate pairs spread log-uniformly over the band (plus one real pole if
    the order is odd), as Gustavsen & Semlyen recommend."""
    n_pairs = order // 2
    beta = np.geomspace(max(omega.min(), 1e-3), omega.max(), max(n_pairs, 1))[:n_pairs]
    poles = []
    for b in beta:
        poles += [complex(-b / 100, b), complex(-b / 100, -b)]
    if order % 2:
        poles.append(complex(-np.sqrt(omega.min() * omega.max()), 0))
    return np.array(poles)


def _sorted_pairs(z: np.ndarray) -> np.ndarray:
    """Stable poles (unstable ones reflected), conjugate pairs adjacent, positive imag first."""
    z = np.where(z.real > 0, -z.real + 1j * z.imag, z)
    real = sorted([complex(v.real, 0.0) for v in z if abs(v.imag) < 1e-9 * max(1.0, abs(v))],
                  key=lambda v: v.real)
    cplx = sorted([v for v in z if v.imag >= 1e-9 * max(1.0, abs(v))], key=lambda v: v.imag)
    out = []
    for v in cplx:
        out += [v, np.conj(v)]
    return np.array(out + real, complex)


def vector_fit(omega: np.ndarray, h: np.ndarray, order: int, *, n_iter: int = 30,
               zero_at_dc: bool = False, weights: np.ndarray | None = None,
               proportional: bool = False) -> RationalModel:
    """Fit ``h(j omega)`` by a stable strictly proper model of ``order`` poles.

    ``proportional=True`` adds Gustavsen's ``e s`` term to the fit; the strictly proper part is
    returned and ``e`` is in ``model.proportional`` (for a radiation kernel, ``e`` is the
    correction to ``A_inf`` that makes the data consistent with a strictly proper kernel)."""
    omega = np.asarray(omega, float)
    h0 = np.asarray(h, complex)
    scale = np.abs(h0).max()
    if not scale > 0:
        raise ValueError("vector_fit: the response is identically zero")
    h = h0 / scale                     # the relocation step is badly conditioned for |h| ~ 1e9
    s = 1j * omega
    w = np.ones_like(omega) if weights is None else np.asarray(weights, float)
    poles = _initial_poles(omega, order)
    for _ in range(n_iter):
        Phi = _basis(s, poles)
        # sigma(s) = 1 + sum c~_k phi_k(s);  (sigma h)(s) = sum c_k phi_k(s) [+ e s]
        lead = np.hstack([Phi, s[:, None]]) if proportional else Phi
        M = np.hstack([lead, -h[:, None] * Phi])
        x = _real_ls(M, h, w)
        ct = x[lead.shape[1]:]
        # zeros of sigma: eigenvalues of A - b c~^T in the real formulation
        A, B, _ = RationalModel(poles, np.ones(len(poles), complex)).state_space()
        Cs = np.zeros((1, len(poles)))
        k = 0
        while k < len(poles):
            if abs(poles[k].imag) < 1e-12 * max(1.0, abs(poles[k])):
                Cs[0, k] = ct[k]
                k += 1
            else:
                # state-space block uses B = [2, 0]; basis columns phi1 = 2 Re, phi2 = -2 Im:
                Cs[0, k], Cs[0, k + 1] = ct[k], ct[k + 1]
                k += 2
        new = np.linalg.eigvals(A - B @ Cs)
        new = _sorted_pairs(new)
        if np.allclose(np.sort_complex(new), np.sort_complex(poles), rtol=1e-10, atol=1e-14):
            poles = new
            break
        poles = new
    Phi = _basis(s, poles)
    dc = _basis(np.array([0j]), poles)[0].real if zero_at_dc else None
    if proportional:
        Phi_e = np.hstack([Phi, s[:, None]])
        dc_e = None if dc is None else np.concatenate([dc, [0.0]])
        c = _residue_ls(Phi_e, h, w, dc_e)
        c, e = c[:-1], c[-1]
    else:
        c, e = _residue_ls(Phi, h, w, dc), 0.0
    return RationalModel(poles=poles, residues=scale * _residues_from_coefficients(poles, c),
                         proportional=float(scale * e))


def _residue_ls(Phi, h, w, dc_row=None, passive_rows=None):
    """Residue coefficients: weighted least squares, optionally with ``dc_row . c = 0`` imposed
    exactly (null-space elimination) and ``passive_rows @ c >= 0`` (SLSQP)."""
    if dc_row is None:
        N = np.eye(Phi.shape[1])
    else:
        q, _ = np.linalg.qr(dc_row[:, None], mode="complete")
        N = q[:, 1:]                                   # basis of {c : dc_row . c = 0}
    z = _real_ls(Phi @ N, h, w)
    if passive_rows is not None and (passive_rows @ (N @ z)).min() < 0:
        Mw = Phi @ N * w[:, None]
        Ar, br = np.vstack([Mw.real, Mw.imag]), np.concatenate([(h * w).real, (h * w).imag])
        G = passive_rows @ N
        sol = minimize(lambda x: np.sum((Ar @ x - br) ** 2), z,
                       jac=lambda x: 2 * Ar.T @ (Ar @ x - br),
                       constraints=[{"type": "ineq", "fun": lambda x: G @ x, "jac": lambda x: G}],
                       method="SLSQP", options={"maxiter": 200, "ftol": 1e-14})
        z = sol.x
    return N @ z


def passivity_grid(omega: np.ndarray) -> np.ndarray:
    """Where passivity is checked: ten times denser than ``omega``, from a tenth of its first
    frequency out to ten times its last (a fit may misbehave beyond the data)."""
    return np.concatenate([np.linspace(omega[0] / 10, omega[-1], 10 * len(omega)),
                           np.geomspace(omega[-1], 10 * omega[-1], 200)])


def enforce_passivity(model: RationalModel, omega: np.ndarray, h: np.ndarray,
                      zero_at_dc: bool = True) -> RationalModel:
    """Refit the residues (poles fixed) subject to ``Re H(j w) >= 0`` on a dense grid extending
    to ten times the data's band (a diagonal radiation kernel is positive real)."""
    scale = np.abs(h).max()
    rows = _basis(1j * passivity_grid(np.asarray(omega)), model.poles).real
    dc = _basis(np.array([0j]), model.poles)[0].real if zero_at_dc else None
    c = _residue_ls(_basis(1j * np.asarray(omega), model.poles), np.asarray(h) / scale,
                    np.ones(len(omega)), dc, passive_rows=rows)
    return RationalModel(poles=model.poles, residues=scale * _residues_from_coefficients(model.poles, c))


def vector_fit_common(omega: np.ndarray, H: np.ndarray, order: int, *, n_iter: int = 30,
                      zero_at_dc: bool = False, weights: np.ndarray | None = None
                      ) -> list[RationalModel]:
    """Fit the columns of ``H`` (N, m) with one set of ``order`` stable poles and a residue
    vector per column (Gustavsen & Semlyen's vector fitting of a vector of responses: the
    relocation step shares one weighting function ``sigma`` over all columns).  Each column is
    scaled by ``weights[k] / ||H_k - mean H_k||``, so that with unit weights every column's
    ``R^2`` counts alike.  Returns one :class:`RationalModel` per column (the same poles)."""
    omega = np.asarray(omega, float)
    H = np.asarray(H, complex)
    N, m = H.shape
    norm = np.sqrt(np.sum(np.abs(H - H.mean(axis=0)) ** 2, axis=0))
    if not np.all(norm > 0):
        raise ValueError("vector_fit_common: a column is constant")
    cw = np.ones(m) if weights is None else np.asarray(weights, float)
    Hn = H * (cw / norm)[None, :]
    s = 1j * omega
    poles = _initial_poles(omega, order)
    for _ in range(n_iter):
        Phi = _basis(s, poles)
        n = Phi.shape[1]
        M = np.zeros((N * m, m * n + n), complex)
        for k in range(m):
            M[k * N:(k + 1) * N, k * n:(k + 1) * n] = Phi
            M[k * N:(k + 1) * N, m * n:] = -Hn[:, [k]] * Phi
        x = _real_ls(M, Hn.T.ravel(), np.ones(N * m))
        A, B, _ = RationalModel(poles, np.ones(len(poles), complex)).state_space()
        new = _sorted_pairs(np.linalg.eigvals(A - B @ x[None, m * n:]))
        done = np.allclose(np.sort_complex(new), np.sort_complex(poles), rtol=1e-10, atol=1e-14)
        poles = new
        if done:
            break
    Phi = _basis(s, poles)
    dc = _basis(np.array([0j]), poles)[0].real if zero_at_dc else None
    out = []
    for k in range(m):
        c = _residue_ls(Phi, Hn[:, k], np.ones(N), dc)
        out.append(RationalModel(poles=poles, residues=(norm[k] / cw[k])
                                 * _residues_from_coefficients(poles, c)))
    return out
