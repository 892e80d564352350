r"""One reduced state basis for every grid point of the scheduled observer.

The scheduled observer (:mod:`.scheduled`) interpolates its grid points' matrices, so their states
must mean the same thing at every wind: a reduction has to be one basis ``x ~ T x_r``,
``x_r = W x`` (``W T = I``) for the whole grid, the standard parameter-varying balanced
truncation from Gramians summed over the grid.  It is *structured*: the 13 structural states and
the wind state are kept as they are, and only the radiation and excitation states (94 on the
shipped database; they are the same at every wind) are replaced by ``states - 14`` combinations
of them.  So the operating points (which move only the structural and wind states), the
scheduling wind, and the structural state that the nonlinear prediction evaluates its model at
are exact; the hydrodynamic loads are ``rad_C T_rad x_r`` and ``exc_C T_exc x_r``.

The Gramians are those of each grid point's full Kalman predictor ``x+ = (A - L C) x + B u + L y``
(stable by design, so no unstable mode needs splitting off) with the outputs divided by their
measurement standard deviations and every input column normalised to unit ``H_2`` gain to them
(every input weighs alike, as in :func:`fowtfd.linearize.reduce.reduce_model`), summed over the
grid; the hydrodynamic block of the two sums is balanced (square root: ``P_h = L_c L_c^T``,
``Q_h = L_o L_o^T``, ``L_o^T L_c = U s V^T``) and truncated to its largest ``s``
(Vandendorpe and Van Dooren's structured balanced truncation on the block's diagonal Gramians).
The grid points' models are then projected (``W A T``, ``W B``, ``C T``, ``W Q W^T``) and each
point's Kalman predictor is designed again on its reduced model (:func:`.scheduled._kalman`), the
nonlinear prediction's ``Gamma`` becomes ``W Gamma`` and its linear structural rows ``A_cs T``.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sl

from ..errors import InputError
from ..identify.radiation import gramian_factor, truncation

__all__ = ["common_basis", "N_KEPT"]

#: structural states (13) and the wind state, kept exactly
N_KEPT = 14


def common_basis(points: list, states: int, blocks: dict, gains: list) -> dict:
    """``T`` (n, states), ``W`` (states, n) and ``meta`` for the grid's models ``points`` (dicts
    with ``Ad``, ``Bd``, ``C``, ``R``) and their full Kalman gains ``gains`` (module docstring)."""
    n = points[0]["Ad"].shape[0]
    h = slice(blocks["structural"].stop, n - 1)
    nh = h.stop - h.start
    if not (isinstance(states, int) and not isinstance(states, bool)
            and N_KEPT < states < n):
        raise InputError("scheduled observer states", states,
                         f"0 (the full {n}) or an integer in [{N_KEPT + 1}, {n - 1}]")
    P, Q = np.zeros((nh, nh)), np.zeros((nh, nh))
    for pt, L in zip(points, gains):
        Ao = pt["Ad"] - L @ pt["C"]
        Cs = pt["C"] / np.sqrt(np.diag(pt["R"]))[:, None]
        Wo = sl.solve_discrete_lyapunov(Ao.T, Cs.T @ Cs)
        Bin = np.hstack([pt["Bd"], L])
        g = np.sqrt(np.maximum(np.einsum("ij,ik,kj->j", Bin, Wo, Bin), 0.0))
        g[g == 0] = 1.0
        Bn = Bin / g
        Wc = sl.solve_discrete_lyapunov(Ao, Bn @ Bn.T)
        P += Wc[h, h]
        Q += Wo[h, h]
    Lc, Lo = gramian_factor(P), gramian_factor(Q)
    U, s, Vt = np.linalg.svd(Lo.T @ Lc)
    r = states - N_KEPT
    if not s[r - 1] > 0:
        raise InputError("scheduled observer states", states,
                         f"at most {N_KEPT + int(np.sum(s > 0))} (the rank of the Gramians)")
    Th, Wh = truncation(Lc, Lo, U, s, Vt, r)
    T, W = np.zeros((n, states)), np.zeros((states, n))
    T[:h.start, :h.start] = W[:h.start, :h.start] = np.eye(h.start)
    T[h, h.start:states - 1], W[h.start:states - 1, h] = Th, Wh
    T[n - 1, states - 1] = W[states - 1, n - 1] = 1.0
    return {"T": T, "W": W,
            "meta": {"reduced_from_states": int(n), "hydro_states_kept": int(r),
                     "hydro_hankel_values": s.tolist(),
                     "discarded_hankel_fraction": float(s[r:].sum() / s.sum())}}
