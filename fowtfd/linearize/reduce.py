r"""Balanced truncation of the whole wave-excited linear model, for a smaller observer.

The observer needs the map from its inputs (blade pitch, wind, generator torque, previewed wave
elevation) and from the process noise it assumes (the rotor and platform accelerations,
:class:`~fowtfd.observer.ObserverTuning`) to the measured outputs, not the identified models'
internal coordinates.  :func:`reduce_model` keeps that map with fewer states:

1. **scaling**: outputs divided by their measurement standard deviations (an error matters as it
   compares with the sensor noise); each input column, and each process-noise column scaled by its
   acceleration standard deviation, normalised to the same ``H_2`` gain to the scaled outputs on
   the stable part (every input channel weighs alike; the truncation then has no favourite);
2. **stable/unstable split**: an ordered real Schur form puts the eigenvalues with
   ``Re lambda >= -margin`` last, and a Sylvester equation block-diagonalises ``A`` (at 16 m/s
   the open-loop yaw mode is very slightly unstable, ``Re = 3.3e-6``): the unstable part is kept
   exactly;
3. **square-root balanced truncation** of the stable part
   (:func:`fowtfd.identify.radiation._balanced_truncation`, the same code that reduces the
   radiation groups) to ``states`` less the unstable ones.

The result is a :class:`~fowtfd.linearize.LinearModel` whose states are balanced coordinates
(``balanced_1..``; ``x_op`` zero: deviations only) and whose ``noise_input`` is the process
noise's input matrix and ``noise_floor_shape`` ``W W^T`` (``x_r = W x``: the full model's state
floor in the new coordinates), from which :func:`fowtfd.observer.design_observer` builds the
projection of the full model's ``Q``, ``W Q W^T``: a truncated observer is the full one with
fewer states, not a differently tuned one (with ``state_floor I`` instead, the 30-70-state
observers detected cases 2 and 3 after 1.6 and 2.8 s instead of the full model's 1.9 and 3.8).  The
Hankel singular values are in ``meta["hankel_singular_values"]`` (scaled system; the sum of the
discarded ones, doubled, bounds the scaled ``H_inf`` error of the stable part).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.linalg as sl

from ..errors import InputError
from ..identify.radiation import _balanced_truncation, truncation
from .noise import DEFAULT_TUNING

__all__ = ["reduce_model", "process_noise_input", "tower_rate_states", "observer_model"]


def process_noise_input(lin) -> np.ndarray:
    """The process-noise input matrix of ``lin``: its own ``noise_input``, or for a full model
    the rotor-speed and six platform-velocity states (columns: rotor, surge..yaw accelerations),
    then a flexible tower's modal rates (``tower_fa1_rate``, ...: one column each)."""
    if lin.noise_input is not None:
        return lin.noise_input
    tower = tower_rate_states(lin.state_names)
    E = np.zeros((lin.n_states, 7 + len(tower)))
    E[:7, :7] = np.eye(7)
    E[tower, 7 + np.arange(len(tower))] = 1.0
    return E


def tower_rate_states(state_names) -> list:
    """The indices of a flexible tower's modal rates among ``state_names`` (none when rigid)."""
    return [i for i, s in enumerate(state_names) if s.startswith("tower_") and s.endswith("_rate")]


def _split(A: np.ndarray, margin: float):
    """``T`` with ``T^-1 A T = diag(A_s, A_u)``: ``A_s`` the eigenvalues with real part below
    ``-margin``, ``A_u`` the rest; returns ``(T, Ti, k)``, ``k`` the stable part's size."""
    S, Z, k = sl.schur(A, output="real", sort=lambda re, im: re < -margin)
    n = A.shape[0]
    if k == n:
        return np.eye(n), np.eye(n), n
    A11, A12, A22 = S[:k, :k], S[:k, k:], S[k:, k:]
    X = sl.solve_sylvester(A11, -A22, -A12)          # A11 X - X A22 + A12 = 0
    T = np.eye(n)
    T[:k, k:] = X
    Ti = np.eye(n)
    Ti[:k, k:] = -X
    return Z @ T, Ti @ Z.T, k


def reduce_model(lin, states: int, *, tuning=None, margin: float = 1e-9):
    """``lin`` balanced-truncated to ``states`` states (module docstring)."""
    tuning = tuning if tuning is not None else DEFAULT_TUNING
    n = lin.n_states
    if not (isinstance(states, int) and not isinstance(states, bool) and 1 <= states <= n):
        raise InputError("observer states", states, f"an integer in [1, {n}] (the full model)")
    if states == n:
        return lin
    E = process_noise_input(lin)
    acc = tuning.accel_std(E.shape[1])
    Bfull = np.hstack([lin.B, E * acc])                 # inputs, then the scaled process noise
    sy = tuning.measurement_std(lin.output_names)
    Cs = lin.C / sy[:, None]
    T, Ti, k = _split(lin.A, margin)
    As, Au = (Ti @ lin.A @ T)[:k, :k], (Ti @ lin.A @ T)[k:, k:]
    Bt, Ct = Ti @ Bfull, Cs @ T
    n_unstable = n - k
    if states <= n_unstable:
        raise InputError("observer states", states, f"> {n_unstable}, the model's unstable modes")
    # each column its H2 gain to the scaled outputs (stable part) equal to one
    Wo = sl.solve_continuous_lyapunov(As.T, -Ct[:, :k].T @ Ct[:, :k])
    gain = np.sqrt(np.maximum(np.einsum("ij,ik,kj->j", Bt[:k], Wo, Bt[:k]), 0.0))
    gain[gain == 0] = 1.0
    Bn = Bt / gain
    Lc, Lo, U, s, Vt = _balanced_truncation(As, Bn[:k], Ct[:, :k])
    r = states - n_unstable
    P, Pi = truncation(Lc, Lo, U, s, Vt, r)             # x_s ~ P x_r, x_r = Pi x_s
    Ar = sl.block_diag(Pi @ As @ P, Au)
    Br = np.vstack([Pi @ Bn[:k], Bn[k:]]) * gain         # the columns' scales undone
    Cr = np.hstack([Ct[:, :k] @ P, Ct[:, k:]]) * sy[:, None]
    m = lin.B.shape[1]
    # x_r = W x: the full model's state floor seen in the reduced coordinates (W floor W^T)
    W = np.vstack([Pi @ Ti[:k], Ti[k:]])
    names = tuple(f"balanced_{i + 1}" for i in range(states))
    return dataclasses.replace(
        lin, A=Ar, B=Br[:, :m], C=Cr, state_names=names, x_op=np.zeros(states),
        noise_input=Br[:, m:] / acc, noise_floor_shape=W @ W.T, blocks={"balanced": slice(0, states)},
        meta={**lin.meta, "reduced_from_states": n, "unstable_states_kept": n_unstable,
              "hankel_singular_values": s.tolist(), "column_gains": gain.tolist(),
              "discarded_hsv_bound": float(2 * s[r:].sum())})


def observer_model(lin, config):
    """The model an observer is designed on: ``lin``, or its truncation to
    ``config.observer.states`` states when that is set (and smaller than ``lin``)."""
    n = config.observer.states
    return lin if n == 0 or n >= lin.n_states else reduce_model(lin, n)
