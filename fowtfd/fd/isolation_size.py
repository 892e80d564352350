"""Sizing a drag and checking a decision with the exact mooring (the helpers of
:func:`fowtfd.fd.isolation.isolate`).

:func:`_size`: the linear fit's size, refined on 0.05 m around the 1 m grid's best
(:func:`_drag_grid`), with its curvature and 95 % profile interval.  The pose-corrected model:
the faulted mooring's load along the platform's pose under a hypothesis (:func:`_pose_track`,
:func:`_pose_input`) convolved with the error system's impulse response (:func:`_pose_objective`);
with it :func:`_refine_size` sizes a drag again and :func:`_pose_confirm` tells a line's break
from its drag.
"""

from __future__ import annotations

import math

import numpy as np

from ..models.fowt import DOFS
from .isolability import FaultModel, pose_error_responses

THETA_MAX = 400.0


def _drag_grid(fm: FaultModel):
    key = "theta_grid"
    if key not in fm.cache:
        thetas = np.arange(0.0, THETA_MAX + 0.5, 1.0)
        fm.cache[key] = (thetas, {line: fm.g_grid(line, thetas)
                                  for line in range(1, fm.n_lines + 1)})
    return fm.cache[key]


def _size(fm, line, H, b, thetas, prof):
    """Refined drag estimate, its 1-sigma (curvature) and 95 % profile interval."""
    it = int(np.argmin(prof))
    lo, hi = max(0.0, thetas[it] - 1.0), min(THETA_MAX, thetas[it] + 1.0)
    fine = np.linspace(lo, hi, 41)
    G = fm.g_grid(line, fine)
    Jf = np.einsum("tq,qr,tr->t", G, H, G) - 2 * G @ b
    j = int(np.argmin(Jf))
    th, Jmin = float(fine[j]), min(float(Jf[j]), float(prof.min()))
    inside = np.append(thetas[prof - Jmin <= 3.84], th)
    upper = float(inside.max()) if inside.max() < THETA_MAX else None
    interval = [float(inside.min()), upper]
    # curvature by the exact derivative of g: J'' = 2 g'^T H g' (Gauss-Newton)
    gp = fm.dg_dtheta(line, th)
    curv = 2.0 * float(gp @ H @ gp)
    std = math.sqrt(2.0 / curv) if curv > 0 else None
    note = ""
    if upper is None:
        note = (f"anchor drag of at least {interval[0]:g} m: beyond that the line is slack and "
                "its load no longer changes (size undetermined)")
        std = None
    return th, std, interval, note


def _pose_track(fm: FaultModel, Y, x_hat, k0: int, k_end: int, g: np.ndarray) -> np.ndarray:
    """The platform's pose over ``[k0, k_end)`` (L, 6) under a hypothesis with input ``g``: the
    measured DOFs from ``Y``; the others from the observer's estimate plus the part of the
    fault's motion it misses (:func:`~.isolability.pose_error_responses`)."""
    L = k_end - k0
    P = np.asarray(x_hat, float)[k0:k_end, 7:13] + fm.lin.x_op[7:13]
    P = P + pose_error_responses(fm, L) @ g
    for j, d in enumerate(DOFS):
        if d in fm.outputs:
            P[:, j] = Y[k0:k_end, fm.outputs.index(d)]
    return P


def _pose_input(fm: FaultModel, line: int, theta: float, poses: np.ndarray,
                stride: int = 10, kind: str = "anchor") -> np.ndarray:
    """The fault input along a pose track (L, q): the faulted mooring's load and tensions at
    each pose minus what the healthy linear model gives there (its operating point and
    stiffness), so that the linear model plus this input has the exact faulted mooring.  The
    catenaries are solved every ``stride`` samples (10: 1 s) and the load carried to the samples in
    between by its exact stiffness there (as the plant does within a step); the tensions are
    interpolated."""
    L = len(poses)
    idx = np.arange(0, L, stride)
    key = ("moor_map", len(idx))
    if key not in fm.cache:
        fm.cache[key] = fm.mooring.map(len(idx))
    if "moor_op" not in fm.cache:
        f0, t0, k0 = (np.asarray(v) for v in fm.mooring(fm.pose_op, fm.p0))
        fm.cache["moor_op"] = (f0.ravel(), t0.ravel(), k0)
    f0, t0, K0 = fm.cache["moor_op"]
    p = fm.p_vector(line, kind, theta)
    F, T, K = (np.asarray(v) for v in fm.cache[key](poses[idx].T,
                                                    np.tile(p[:, None], (1, len(idx)))))
    near = np.minimum(np.arange(L) // stride, len(idx) - 1)          # the last solved sample
    K = K.reshape(6, len(idx), 6)                                       # K[:, i, :] = dF/dpose
    step = poses - poses[idx][near]
    Fj = F.T[near] + np.einsum("rim,im->ir", K[:, near, :], step)
    dpose = poses - fm.pose_op
    w = np.zeros((L, fm.q))
    w[:, :6] = Fj - f0 - dpose @ K0.T
    for j, o in enumerate(fm.outputs):
        if o.startswith("fairlead_tension_"):
            i = int(o.rsplit("_", 1)[1]) - 1
            Ti = np.interp(np.arange(L), idx, T[i])
            w[:, 6 + j] = Ti - t0[i] - dpose @ fm.lin.C[j, 7:13]
    return w


def _pose_objective(fm, line, kind, k0, k_end, Zt, Pt, Y, x_hat):
    """``J(theta)`` (and the signature) of line ``line``'s fault ``kind`` (a drag of ``theta``)
    with the faulted mooring's load along the platform's pose, over ``[k0, k_end)``: the
    innovation signature is the convolution of the error system's impulse response with that
    input (:func:`_pose_input`)."""
    L = k_end - k0
    Psi = np.diff(Pt[:L], axis=0, prepend=0.0)             # impulse responses, whitened
    nfft = 1 << (2 * L - 1).bit_length()
    Psi_f = np.fft.rfft(Psi, nfft, axis=0)                  # (F, p, q)
    z = Zt[k0:k_end]
    memo, sig = {}, {}
    # catenaries every 1 s, at most 80 per size (every 3 s over the 240 s a size is fitted on)
    stride = max(int(round(1.0 / fm.dt)), math.ceil(L / 80))

    def signature_of(th):
        th = 0.0 if kind == "fairlead" else float(min(max(th, 0.0), THETA_MAX))
        if th not in sig:
            poses = _pose_track(fm, Y, x_hat, k0, k_end, fm.g(line, kind, th))
            w = _pose_input(fm, line, th, poses, stride, kind)
            sig[th] = np.fft.irfft(np.einsum("fpq,fq->fp", Psi_f, np.fft.rfft(w, nfft, axis=0)),
                                   nfft, axis=0)[:L]
        return sig[th]

    def J(th=0.0):
        th = 0.0 if kind == "fairlead" else float(min(max(th, 0.0), THETA_MAX))
        if th not in memo:
            s = signature_of(th)
            memo[th] = float(np.sum(s * s) - 2 * np.sum(s * z))
        return memo[th]
    return J, signature_of, z


def _pose_confirm(fm, line, k0, k_end, Zt, Pt, Y, x_hat, d_min, eps) -> dict:
    """Line ``line``'s break against its best drag with the pose-corrected model (the exact
    catenary along the drift) over ``[k0, k_end)``: ``J`` of each, and the kind the criteria
    (``d_min``, ``eps``) pick, or None.  The linear model's error grows as a failed upwind line
    lets the platform drift (at 12 m/s in turbulence it took 100-250 m drags, on 45-60 s, for
    breaks); the decision between a line's two faults is kept only where this agrees."""
    Jb = _pose_objective(fm, line, "fairlead", k0, k_end, Zt, Pt, Y, x_hat)[0]()
    Ja = _pose_objective(fm, line, "anchor", k0, k_end, Zt, Pt, Y, x_hat)[0]
    grid = np.linspace(1.0, THETA_MAX, 13)
    vals = [Ja(t) for t in grid]
    i = int(np.argmin(vals))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    gr = (math.sqrt(5) - 1) / 2
    while hi - lo > 1.0:
        c, d = hi - gr * (hi - lo), lo + gr * (hi - lo)
        lo, hi = (lo, d) if Ja(c) < Ja(d) else (c, hi)
    th = 0.5 * (lo + hi)
    Jd = min(Ja(th), float(vals[i]))
    best, other = min(Jb, Jd), max(Jb, Jd)
    E = -best
    told = E >= d_min ** 2 and other - best >= d_min ** 2 and other - best >= eps ** 2 * E
    return {"J_break": Jb, "J_drag": Jd, "theta_drag_m": th,
            "rel": math.sqrt(max(other - best, 0.0) / E) if E > 0 else 0.0,
            "kind": ("fairlead" if Jb < Jd else "anchor") if told else None}


def _refine_size(fm, line, k0, k_end, Zt, Pt, Y, x_hat, theta0, theta_lo, slack: bool):
    """Drag size with the faulted mooring's load along the platform's pose (:func:`_pose_input`):
    the innovation signature is the convolution of the error system's impulse response with that
    input.  ``J(theta)`` on a grid (around the linear fit ``theta0``, or on 1 m to
    ``THETA_MAX`` if that fit found the line slack: a line slack at the operating pose tightens
    again as the platform drifts), then golden section.
    The interval: the sizes whose ``J`` is within ``3.84 max(1, RSS/n) + max(RSS - n, 0)`` of
    the best (``RSS`` the whitened misfit over ``n`` numbers: the noise's 95 % level scaled by the
    reduced chi-square, plus the misfit beyond the noise, the model's error in this case).
    Returns the estimate, a standard deviation (the interval's half-width / 1.96), the interval
    (upper None: the line is slack beyond it), a note and the *taut margin*
    ``||s(theta_hat) - s(THETA_MAX)|| / ||s(theta_hat)||``: how much of the fitted signature a
    slack line (any larger drag) could not explain, to be compared with the model's error."""
    k0, k_end = int(k0), int(k_end)
    J, signature_of, z = _pose_objective(fm, line, "anchor", k0, k_end, Zt, Pt, Y, x_hat)
    grid = (np.linspace(1.0, THETA_MAX, 13) if slack
            else np.linspace(0.4 * theta0, min(THETA_MAX, 1.6 * theta0 + 2.0), 9))
    vals = np.array([J(t) for t in grid])
    i = int(np.argmin(vals))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    gr = (math.sqrt(5) - 1) / 2
    c, d = hi - gr * (hi - lo), lo + gr * (hi - lo)
    while hi - lo > 0.25:                  # to a quarter metre
        if J(c) < J(d):
            hi, d = d, c
            c = hi - gr * (hi - lo)
        else:
            lo, c = c, d
            d = lo + gr * (hi - lo)
    th = 0.5 * (lo + hi) if J(0.5 * (lo + hi)) <= vals[i] else float(grid[i])
    Jmin = J(th)
    # the misfit beyond the noise is the model's error in this case: sizes whose signatures
    # differ from the best by less than it (plus the noise's 95 % level) are not told apart
    rss, n = float(np.sum(z * z)) + Jmin, z.size
    thr = 3.84 * max(1.0, rss / n) + max(rss - n, 0.0)

    def crossing(a, b):             # J(a) - Jmin <= thr < J(b) - Jmin: bisection
        for _ in range(7):
            m = 0.5 * (a + b)
            a, b = (m, b) if J(m) - Jmin <= thr else (a, m)
        return 0.5 * (a + b)
    below = [t for t in grid if t < th and J(t) - Jmin > thr]
    lower = crossing(th, max(below)) if below else (0.0 if J(0.0) - Jmin <= thr
                                                      else crossing(th, 0.0))
    upper_open = J(THETA_MAX) - Jmin <= thr
    above = [t for t in grid if t > th and J(t) - Jmin > thr]
    upper = None if upper_open else (crossing(th, min(above)) if above
                                     else crossing(th, THETA_MAX))
    interval = [float(lower), None if upper is None else float(upper)]
    std = None if upper is None else 0.5 * (upper - lower) / 1.96
    note = ""
    if upper_open:
        note = (f"anchor drag of at least {interval[0]:.0f} m: beyond that the line is slack "
                "and its load no longer changes (size undetermined)")
    s_hat = signature_of(th)
    margin = float(np.linalg.norm(s_hat - signature_of(THETA_MAX))
                   / max(np.linalg.norm(s_hat), 1e-12))
    misfit = max(rss - n, 0.0) / max(-Jmin, 1e-12)
    return th, std, interval, note, margin, misfit
