r"""The compact identification (``method="compact"``): fewer states for the same fit, for
databases whose kernels need many poles (the IEA 15 MW VolturnUS-S of an OpenFAST deck).

Radiation, per group of coupled DOFs (surge-pitch, sway-roll, heave, yaw; the significant pairs of
:func:`~fowtfd.identify.radiation.significant_pairs`):

1. every significant entry ``K_ij`` of the group's block is fitted with **one set of poles**
   (:func:`~fowtfd.identify.vectfit.vector_fit_common`, ``K_ij(0) = 0`` imposed, every entry's
   ``R^2`` weighing alike);
2. the block is realized with one copy of the poles per input DOF (``kron(I_m, A)``), balanced
   and truncated (:func:`~fowtfd.identify.radiation._balanced_truncation`): the copies repeat
   nearly the same dynamics, which one realization shares;
3. passivity of the reduced block, ``Re H + Re H^T >= 0`` on the dense grid, is restored by
   perturbing ``C`` (:func:`~fowtfd.identify.radiation._enforce_passivity_mimo`, refitted to the
   data) and the ``R^2`` checked again.

The lowest truncation order of the lowest pole count at which every pair's passive ``R^2`` reaches
``target_r2`` is kept.

Excitation, per DOF: vector fitting of the causalized ``X_d(w) e^{-jw t_d}`` in the frequency
domain (the ``R^2`` the identification is judged on), the lowest even order reaching ``target_r2``
(or the best up to ``max_order``).  One delay ``t_d`` for all DOFs (the model has one input, the
wave elevation ``t_d`` ahead): given, or the one of a 1 s grid up to 1.5 times the paper's
causal delay (:func:`~fowtfd.identify.excitation.causal_delay`, whose 1 % threshold a smooth
response crosses after it has started: 3.9 s for a 5 s advance) at which the most DOFs reach the target with
the fewest states (ties: the best worst ``R^2``).  Heave's ``X3(0) = rho g A_wp`` needs no special treatment here: the fit is
strictly proper and not forced through zero.
"""

from __future__ import annotations

import numpy as np

from ..errors import FowtfdError, InputError
from .excitation import ExcitationModel, causal_delay, impulse_response
from .radiation import (PairFit, RadiationModel, _balanced_truncation, _enforce_passivity_mimo,
                        retardation_frf, significant_pairs, truncation)
from .vectfit import passivity_grid, r2_complex, vector_fit, vector_fit_common

__all__ = ["fit_radiation_compact", "fit_excitation_compact"]


def _groups(pairs) -> list[list[int]]:
    groups = []
    for (i, j) in pairs:
        hit = [g for g in groups if i in g or j in g]
        groups = [g for g in groups if g not in hit] + [set((i, j)).union(*hit)]
    return [sorted(g) for g in sorted(groups, key=min)]


def _common_fit(omega, Hg, order):
    """Common-pole fit of the columns of ``Hg``: the models and their ``R^2``."""
    models = vector_fit_common(omega, Hg, order, zero_at_dc=True)
    return models, np.array([r2_complex(Hg[:, k], m(1j * omega)) for k, m in enumerate(models)])


def _realize(models, entries, dofs):
    """The block ``(A, B, C)`` with one copy of the common poles per input DOF."""
    a, b, _ = models[0].state_space()
    n, m = len(a), len(dofs)
    C = np.zeros((m, m * n))
    for mod, (i, j) in zip(models, entries):
        col = dofs.index(j)
        C[dofs.index(i), col * n:(col + 1) * n] = mod.state_space()[2][0]
    return np.kron(np.eye(m), a), np.kron(np.eye(m), b), C


def _frf(A, B, C, omega):
    n = len(A)
    return np.array([C @ np.linalg.solve(1j * w * np.eye(n) - A, B) for w in omega])


def _reduce(Ag, Bg, Cg, dofs, entries, omega, K, target_r2, tries=3):
    """Lowest-order balanced truncation of the block whose passive model keeps every entry at
    ``target_r2``: ``(A, B, C, {pair: R^2})`` or ``None``.  Passivity (the costly step) is
    restored at most ``tries`` times, from the first order whose truncation meets the target
    before it; ``tries=None``: down to the full order."""
    Kg = K[:, dofs][:, :, dofs]
    sc = np.sqrt(np.abs(Kg[:, range(len(dofs)), range(len(dofs))]).max(axis=0))
    Lc, Lo, U, s, Vt = _balanced_truncation(Ag, Bg / sc, Cg / sc[:, None])
    mask = np.array([[(a, b) in entries for b in dofs] for a in dofs])
    loc = [(dofs.index(i), dofs.index(j)) for (i, j) in entries]

    def r2_of(H):
        return {p: r2_complex(K[:, p[0], p[1]], H[:, a, b]) for p, (a, b) in zip(entries, loc)}

    for k in range(1, len(Ag) + 1):
        if s[k - 1] <= 1e-12 * s[0] or tries == 0:
            break
        T, Ti = truncation(Lc, Lo, U, s, Vt, k)
        Ar, Br, Cr = Ti @ Ag @ T, Ti @ Bg, Cg @ T
        if np.any(np.linalg.eigvals(Ar).real >= 0):
            continue
        if min(r2_of(_frf(Ar, Br, Cr, omega)).values()) < target_r2:
            continue
        Cp = _enforce_passivity_mimo(Ar, Br / sc, Cr / sc[:, None], omega,
                                     data=Kg / np.outer(sc, sc)[None], mask=mask) * sc[:, None]
        r2 = r2_of(_frf(Ar, Br, Cp, omega))
        if min(r2.values()) >= target_r2:
            return Ar, Br, Cp, r2
        tries = None if tries is None else tries - 1
    return None


def fit_radiation_compact(db, *, target_r2: float = 0.99, max_order: int = 24,
                          coupling_threshold: float = 0.05) -> RadiationModel:
    """The compact radiation model of ``db`` (module docstring).  A group that no pole count up
    to ``max_order`` brings to ``target_r2`` keeps its best passive full (unreduced) model."""
    if db.n_frequencies < 20:
        raise InputError("hydrodynamic database", db.n_frequencies,
                         ">= 20 frequencies for a radiation fit")
    if not 0 < target_r2 < 1:
        raise InputError("radiation target_r2", target_r2, "a number in (0, 1)")
    K = retardation_frf(db)
    if not np.all(np.isfinite(K)):
        raise InputError("hydrodynamic database", "NaN", "finite added mass and damping")
    w = db.omega
    pairs = significant_pairs(K, coupling_threshold)
    blocks, fits, final, fitted = [], {}, {}, 0
    for dofs in _groups(pairs):
        entries = [p for p in pairs if p[0] in dofs]
        Hg = np.column_stack([K[:, i, j] for i, j in entries])
        chosen, fallback = None, None
        for order in range(2, max_order + 1, 2):
            models, r2 = _common_fit(w, Hg, order)
            if r2.min() < target_r2 and order < max_order:
                continue
            Ag, Bg, Cg = _realize(models, entries, dofs)
            chosen = _reduce(Ag, Bg, Cg, dofs, entries, w, K, target_r2)
            if chosen is not None:
                break
            fallback = (models, r2, Ag, Bg, Cg)
        if chosen is None:
            if fallback is None:
                raise FowtfdError(f"radiation group {[d + 1 for d in dofs]}: no fit up to "
                                  f"order {max_order}")
            models, r2, Ag, Bg, Cg = fallback
            chosen = _reduce(Ag, Bg, Cg, dofs, entries, w, K, -np.inf, tries=None)
        fitted += len(Ag)
        for mod, p, v in zip(models, entries, r2):
            fits[p] = PairFit(pair=p, model=mod, r2=float(v), passive=True)
        blocks.append((dofs, chosen))
        final.update(chosen[3])
    n = sum(len(c[0]) for _, c in blocks)
    A, B, C = np.zeros((n, n)), np.zeros((n, 6)), np.zeros((6, n))
    k = 0
    for dofs, (Ar, Br, Cr, _) in blocks:
        m = len(Ar)
        A[k:k + m, k:k + m] = Ar
        B[k:k + m, dofs] = Br
        C[np.ix_(dofs, range(k, k + m))] = Cr
        k += m
    model = RadiationModel(A=A, B=B, C=C, fits=fits, pair_r2=final, fitted_states=fitted)
    H = model.frequency_response(passivity_grid(w))
    passive = all(np.linalg.eigvalsh(0.5 * (h + h.conj().T)).min()
                  >= -1e-6 * np.abs(h).max() for h in H)
    return RadiationModel(A=A, B=B, C=C, fits=fits, passive=passive, pair_r2=final,
                          fitted_states=fitted)


def _excitation_orders(omega, X, td, target_r2, max_order):
    """Per column of ``X``: (model, R^2) of the lowest even order whose fit of
    ``X e^{-jw td}`` reaches ``target_r2``, else the best up to ``max_order``; ``R^2`` on ``X``
    itself, of the model's response times ``e^{jw td}``."""
    out = []
    shift = np.exp(1j * omega * td)
    for k in range(X.shape[1]):
        h = X[:, k] / shift
        best = None
        for order in range(2, max_order + 1, 2):
            m = vector_fit(omega, h, order)
            r2 = r2_complex(X[:, k], m(1j * omega) * shift)
            if best is None or r2 > best[1] + 1e-4:
                best = (m, r2)
            if r2 >= target_r2:
                break
        out.append(best)
    return out


def fit_excitation_compact(db, *, target_r2: float = 0.9, max_order: int = 20,
                           dofs=(0, 2, 4), delay_s: float | None = None,
                           delay_step_s: float = 1.0, eps: float = 0.01) -> ExcitationModel:
    """The compact excitation model of ``db`` (module docstring)."""
    if db.n_frequencies < 20:
        raise InputError("hydrodynamic database", db.n_frequencies, ">= 20 frequencies")
    if not 0 < target_r2 < 1:
        raise InputError("excitation target_r2", target_r2, "a number in (0, 1)")
    if delay_s is not None and not 0 <= delay_s <= 600:
        raise InputError("excitation delay_s", delay_s, "a delay in [0, 600] s")
    X = db.excitation[:, list(dofs)]
    if not np.all(np.isfinite(X)):
        raise InputError("hydrodynamic database excitation", "NaN", "finite values")
    if np.any(np.abs(X).max(axis=0) == 0):
        raise InputError("excitation DOF", [d + 1 for d in dofs], "DOFs with a non-zero response")
    w = db.omega
    if delay_s is None:
        t, x = impulse_response(w, X)
        delays = np.arange(0.0, 1.5 * causal_delay(t, x, eps) + delay_step_s / 2, delay_step_s)
    else:
        delays = [float(delay_s)]
    best = None
    for td in delays:
        fits = _excitation_orders(w, X, td, target_r2, max_order)
        key = (sum(f[1] < target_r2 for f in fits), sum(f[0].order for f in fits),
               -min(f[1] for f in fits))
        if best is None or key < best[0]:
            best = (key, td, fits)
    _, td, fits = best
    n = sum(f[0].order for f in fits)
    A, B, C = np.zeros((n, n)), np.zeros((n, 1)), np.zeros((6, n))
    i = 0
    for d, (m, _) in zip(dofs, fits):
        a, b, c = m.state_space()
        k = len(a)
        A[i:i + k, i:i + k], B[i:i + k], C[d, i:i + k] = a, b, c
        i += k
    return ExcitationModel(A=A, B=B, C=C, D=np.zeros((6, 1)), delay_s=float(td),
                           fit_r2={d + 1: float(f[1]) for d, f in zip(dofs, fits)})
