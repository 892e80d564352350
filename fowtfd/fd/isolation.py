r"""After an alarm: which line, which fault, how large, since when (isolation and identification).

**Method: a bank of fault hypotheses with a generalized likelihood ratio** (Willsky & Jones,
*IEEE TAC* 21(1), 1976, the GLR for abrupt changes in a Kalman-filtered linear system;
Basseville & Nikiforov 1993, section 7.2.2).  The isolation observer (the paper's Kalman
predictor on the chosen measurements, :func:`fowtfd.fd.isolability.fault_model`) runs over the
record; a fault ``h`` with size ``theta`` and onset ``k0`` adds ``Phi(k - k0) g_h(theta)`` to its
innovation (:mod:`fowtfd.fd.isolability`).  Whitened by the healthy residual covariance
``Sigma`` and its colour ``gamma`` (:func:`calibrate`), the log-likelihood ratio of ``(h, theta,
k0)`` against no fault over the window ``[k0, k_end)`` is ``-J/2`` with

.. math::  J(g; k_0) = g^T H(k_0)\, g - 2\, b(k_0)^T g,\qquad
           H = \sum_m \tilde\Phi(m)^T \tilde\Phi(m),\quad b = \sum_m \tilde\Phi(m)^T \tilde z(k_0+m),

the same quadratic form for every hypothesis.  ``J`` is minimised over the onset (every sample
of ``onset_span_s`` before the alarm), the size (a 1 m grid of the exact, nonlinear ``g(theta)``
on 0-400 m, then 0.05 m around the best) and, per hypothesis, kept as ``J_h``.

**Decision** (the isolability table's two criteria, :data:`~.isolability.D_MIN`,
:data:`~.isolability.EPS_MODEL`, applied to the data).  ``E = -J_best`` is the fault energy the best
hypothesis explains; a competitor ``h`` stays a *candidate* unless ``J_h - J_best >= d_min^2``
(noise) and ``(J_h - J_best) / E >= eps^2`` (model error).  One candidate: *isolated*; candidates
that share the line (or the kind): that part is reported and the rest *undetermined*; ``E <
d_min^2``: no fault signature, *undetermined*.  The size of a drag: the profile likelihood's 95 %
interval ``J(theta) - J(theta_hat) <= 3.84``; if it reaches the top of the grid the line has gone
slack and the data give only a lower bound (size undetermined).  The onset: the best ``k0``.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field
from typing import NamedTuple

import numpy as np

from . import calibrate as residual_stats
from ..errors import InputError
from .isolability import (D_MIN, EPS_MODEL, HYPOTHESES, FaultModel, _whitener,
                          hypothesis_name, innovation_responses)
from .isolation_size import THETA_MAX  # noqa: F401 (re-exported: fowtfd.fd.isolation.THETA_MAX)
from .isolation_size import _drag_grid, _pose_confirm, _refine_size, _size

__all__ = ["Calibration", "IsolationResult", "calibrate", "isolate", "isolate_sequential",
           "model_calibration",
           "synthetic_record"]


@dataclass(frozen=True)
class Calibration:
    """Healthy residual statistics of the isolation observer: mean, covariance, colour."""

    z_mean: np.ndarray
    sigma: np.ndarray
    gamma: float               # variance of signature projections / the white value (>= 1)
    gamma_per_hypothesis: dict
    samples: int
    source: str

    def to_dict(self) -> dict:
        return {"z_mean": self.z_mean.tolist(), "sigma": self.sigma.tolist(),
                "gamma": self.gamma, "gamma_per_hypothesis": self.gamma_per_hypothesis,
                "samples": self.samples, "source": self.source}


def model_calibration(fm: FaultModel) -> Calibration:
    """The white-noise idealisation: the model's innovation covariance, ``gamma = 1``."""
    return Calibration(z_mean=np.zeros(len(fm.outputs)), sigma=fm.S, gamma=1.0,
                       gamma_per_hypothesis={}, samples=0, source="model")


def _signature_set(fm: FaultModel, n_steps: int, W: np.ndarray) -> dict:
    Phi = np.einsum("ij,mjq->miq", W, innovation_responses(fm, n_steps)).reshape(-1, fm.q)
    out = {}
    for line, kind in HYPOTHESES:
        for theta in ((None,) if kind == "fairlead" else (50.0, 150.0)):
            s = Phi @ fm.g(line, kind, theta or 0.0)
            if np.linalg.norm(s) > 0:
                out[f"{line}:{kind}" + (f":{theta:g}" if theta else "")] = s / np.linalg.norm(s)
    return out


def calibrate(fm: FaultModel, residuals: list, *, window_s: float = 60.0,
              stride_s: float = 1.0) -> Calibration:
    """Mean and covariance of healthy innovations (list of (N_i, p), settled) and their colour:
    for every hypothesis' unit signature ``s`` over ``window_s``, the variance of ``s . z_w`` over
    the healthy windows ``z_w`` (whitened, every ``stride_s``) is ``gamma_h`` (1 if the residual
    were white); ``gamma`` is the largest (conservative)."""
    st = residual_stats(residuals)
    W = _whitener(st.sigma)
    n = int(round(window_s / fm.dt))
    sig = _signature_set(fm, n, W)
    stride = max(1, int(round(stride_s / fm.dt)))
    proj = {k: [] for k in sig}
    for r in residuals:
        Zt = (np.asarray(r, float) - st.z_mean) @ W.T
        for k0 in range(0, len(Zt) - n, stride):
            w = Zt[k0:k0 + n].ravel()
            for k, s in sig.items():
                proj[k].append(float(s @ w))
    if not proj or min(len(v) for v in proj.values()) < 10:
        raise InputError("healthy residuals", f"{len(residuals)} runs",
                         f"at least 10 windows of {window_s} s in all")
    g = {k: float(np.mean(np.square(v))) for k, v in proj.items()}
    return Calibration(z_mean=st.z_mean, sigma=st.sigma, gamma=max(1.0, max(g.values())),
                       gamma_per_hypothesis=g, samples=st.samples, source="healthy runs")


@dataclass
class IsolationResult:
    status: str                         # "isolated" | "partial" | "undetermined"
    line: int | None
    kind: str | None
    theta_m: float | None               # anchor drag estimate
    theta_std_m: float | None
    theta_interval_m: list | None       # 95 % profile-likelihood interval (upper None: unbounded)
    onset_time_s: float | None
    candidates: list
    reason: str
    J: dict                             # per hypothesis: min J (whitened, gamma units)
    explained: float                    # E = -J_best
    unexplained_fraction: float         # (J_best - J_free) / -J_free: misfit of the best
    window_s: float
    seconds: float                      # wall
    cpu_seconds: float = 0.0            # this process's CPU time (one core)
    detail: dict = field(default_factory=dict)

    @property
    def confident(self) -> bool:
        return self.status == "isolated"

    def to_dict(self) -> dict:
        return asdict(self)


def _check_record(fm: FaultModel, U: np.ndarray, Y: np.ndarray, alarm_index, window_s: float,
                  onset_span_s: float) -> int:
    """:func:`isolate`'s arguments checked (an :class:`~fowtfd.errors.InputError` naming the
    first one out of range); the record's length."""
    N, p = len(Y), len(fm.outputs)
    if Y.ndim != 2 or Y.shape[1] != p or len(U) != N:
        raise InputError("measurements", f"U {U.shape}, Y {Y.shape}",
                         f"U (N, {fm.obs.B.shape[1]}) and Y (N, {p}: {', '.join(fm.outputs)})")
    if not (isinstance(alarm_index, (int, np.integer)) and 0 < alarm_index < N):
        raise InputError("alarm index", alarm_index, f"a sample in 1..{N - 1}")
    if not (math.isfinite(window_s) and 1.0 <= window_s <= 600.0):
        raise InputError("window", window_s, "[1, 600] s after the alarm")
    if not (math.isfinite(onset_span_s) and 0.0 <= onset_span_s <= 300.0):
        raise InputError("onset span", onset_span_s, "[0, 300] s before the alarm")
    return N


class _Fits(NamedTuple):
    """Every hypothesis fitted over every onset (:func:`_fit_hypotheses`)."""

    k_end: int                  # the window's end (the observer's output may be shorter)
    onsets: np.ndarray          # the onsets searched (K,)
    Zt: np.ndarray              # the whitened innovations (k_end, p)
    Pt: np.ndarray              # the whitened innovation responses (M, p, q)
    Hs: np.ndarray              # H(k0) of each onset (K, q, q)
    bs: np.ndarray              # b(k0) of each onset (K, q)
    J_free: np.ndarray          # the unconstrained fit's J of each onset (K,)
    thetas: np.ndarray          # the 1 m size grid of the drags
    J: dict                     # hypothesis name -> its best J
    best: dict                  # hypothesis name -> (onset index, size index, J over sizes)


def _fit_hypotheses(fm: FaultModel, cal: Calibration, z, k_lo: int, k_end: int,
                    alarm_index: int) -> _Fits:
    """``J`` of every hypothesis minimised over the onsets ``k_lo..alarm_index`` and the drag
    sizes, on the innovations ``z`` up to ``k_end`` (the module docstring's quadratic form)."""
    k_end = min(k_end, len(z))
    W = _whitener(cal.sigma) / math.sqrt(cal.gamma)
    Zt = (np.asarray(z[:k_end], float) - cal.z_mean) @ W.T
    Zt[~np.all(np.isfinite(Zt), axis=1)] = 0.0
    M = k_end - k_lo
    Pt = np.einsum("ij,mjq->miq", W, innovation_responses(fm, M))      # (M, p, q)
    Hcum = np.cumsum(np.einsum("mpq,mpr->mqr", Pt, Pt), axis=0)         # H of windows 1..M long
    onsets = np.arange(k_lo, alarm_index + 1)
    Hs = np.stack([Hcum[k_end - k0 - 1] for k0 in onsets])              # (K, q, q)
    bs = np.stack([np.einsum("mpq,mp->q", Pt[:k_end - k0], Zt[k0:k_end]) for k0 in onsets])
    # the unconstrained fit (any load and output change): how much a fault could explain
    free = [j for j in range(fm.q) if j < 6 or fm.outputs[j - 6].startswith("fairlead")]
    J_free = np.array([-b[free] @ np.linalg.lstsq(H[np.ix_(free, free)], b[free],
                                                   rcond=1e-13)[0] for H, b in zip(Hs, bs)])
    thetas, grids = _drag_grid(fm)
    J, best = {}, {}
    for line, kind in HYPOTHESES:
        name = hypothesis_name(line, kind)
        G = fm.g(line, kind)[None] if kind == "fairlead" else grids[line]      # (T, q)
        Jk = np.einsum("tq,kqr,tr->kt", G, Hs, G) - 2 * bs @ G.T                # (K, T)
        ik, it = np.unravel_index(int(np.argmin(Jk)), Jk.shape)
        J[name] = float(Jk[ik, it])
        best[name] = (int(ik), int(it), Jk[ik])
    return _Fits(k_end, onsets, Zt, Pt, Hs, bs, J_free, thetas, J, best)


def _size_drag(fm: FaultModel, fit: _Fits, ls: int, Y, observed: dict, detail: dict, *,
               refine: bool, bracket: bool, eps: float):
    """Line ``ls``'s anchor drag sized (:func:`isolate`'s ``refine`` and ``bracket``), its
    fits' numbers put in ``detail``: ``(theta, theta_std, interval, note)``."""
    iks, _, prof_s = fit.best[hypothesis_name(ls, "anchor")]
    theta, theta_std, interval, note = _size(fm, ls, fit.Hs[iks], fit.bs[iks], fit.thetas, prof_s)
    detail["theta_linear_m"] = theta
    if refine:
        lin_interval = interval
        detail["theta_linear_interval_m"] = interval
        theta, theta_std, interval, note, margin, misfit = _refine_size(
            fm, ls, fit.onsets[iks], fit.k_end, fit.Zt, fit.Pt, Y, observed["x_hat"], theta,
            interval[0], slack=interval[1] is None)
        detail["theta_refined_interval_m"] = interval
        detail["theta_refined_m"] = theta
        detail["taut_margin"] = margin
        detail["size_misfit"] = misfit
        # a size is claimed only where the data show the line taut: the fitted size's
        # signature must differ from a slack line's by eps of itself (the table's
        # model-error criterion).  In the first minute after a large drag the line
        # hangs slack until the platform's drift tightens it again: at 12 m/s a 100 m
        # drag leaves 27 kN of line 1's 1255 kN, and the pose-corrected fit alone put
        # 100-250 m drags at 83-92 m with narrow intervals (margin 0.06-0.09)
        if misfit > eps ** 2:
            # the pose fit does not explain these data (with the paper's three
            # measurements in turbulence at 12 m/s it explained nothing: J >= 0)
            theta, theta_std, interval = None, None, [0.0, None]
            note = (f"anchor drag size undetermined: the pose-corrected fit leaves "
                    f"{min(misfit, 1e6):.3g} of the fault energy it explains unexplained"
                    f" (beyond the noise; at most eps^2 = {eps ** 2:.2f})")
        elif interval[1] is None or margin < eps or (bracket and lin_interval[1] is None):
            interval = [min(interval[0], lin_interval[0]), None]
            theta_std = None
            note = (f"anchor drag of at least {interval[0]:.0f} m: the line is slack in "
                    f"these data (its fitted load differs from a slack line's by "
                    f"{margin:.2f} of the signature, needed {eps}"
                    + ("; the linear fit finds it slack" if bracket and lin_interval[1]
                       is None else "") + "; size undetermined)")
        elif bracket:
            interval = [min(interval[0], detail["theta_linear_m"]),
                        max(interval[1], detail["theta_linear_m"])]
            theta_std = 0.5 * (interval[1] - interval[0]) / 1.96
    return theta, theta_std, interval, note


def isolate(fm: FaultModel, cal: Calibration, U: np.ndarray, Y: np.ndarray, alarm_index: int,
            *, window_s: float = 60.0, onset_span_s: float = 30.0, x0: np.ndarray | None = None,
            d_min: float = D_MIN, eps: float = EPS_MODEL, time0_s: float = 0.0,
            observed: dict | None = None, refine: bool = True,
            size_of: tuple | None = None, bracket: bool = False,
            confirm: bool = False) -> IsolationResult:
    """Isolate and size the fault behind an alarm at sample ``alarm_index`` of the record
    ``U`` (N, 4: blade pitch, wind, generator torque, previewed elevation) and ``Y`` (N, p: the
    fault model's outputs), physical units, sampled at the observer's step.  Uses the samples up
    to ``alarm_index + window_s``; the onset is searched over ``onset_span_s`` before the alarm.
    ``observed``: the isolation observer's output over the record (``fm.obs.run(U, Y)``) if
    already computed (else it is run here, from ``x0``, default the operating point).
    ``refine``: size a drag again with the fault's load along the platform's pose
    (:func:`_refine_size`); ``bracket``: the linear fit must agree (the interval is the two
    fits' envelope, and only a lower bound where the linear fit finds the line slack), for
    windows short enough for the linear model to hold.  ``confirm``: an isolated answer stands
    only if the pose-corrected model agrees on the kind (:func:`_pose_confirm`), else it is
    "line L, break or drag".  ``size_of``: ``(line, "anchor")`` to
    size that hypothesis whatever
    the decision (:func:`isolate_sequential`).  ``time0_s``: the time of sample 0."""
    t_start, c_start = time.perf_counter(), time.process_time()
    U, Y = np.asarray(U, float), np.asarray(Y, float)
    N = _check_record(fm, U, Y, alarm_index, window_s, onset_span_s)
    dt = fm.dt
    k_end = min(N, alarm_index + int(round(window_s / dt)))
    k_lo = max(0, alarm_index - int(round(onset_span_s / dt)))
    if observed is None:
        observed = fm.obs.run(U[:k_end], Y[:k_end], x0=x0)
    fit = _fit_hypotheses(fm, cal, observed["z"], k_lo, k_end, alarm_index)
    k_end, onsets, J, best = fit.k_end, fit.onsets, fit.J, fit.best
    order = sorted(J, key=J.get)
    h1 = order[0]
    E = -J[h1]
    ik, it, prof = best[h1]
    line1, kind1 = int(h1.split(":")[0]), h1.split(":")[1]
    unexpl = float((J[h1] - fit.J_free[ik]) / max(-fit.J_free[ik], 1e-12))
    detail = {"onset_search_s": [float(time0_s + k_lo * dt), float(time0_s + alarm_index * dt)],
              "window_end_s": float(time0_s + k_end * dt),
              "delta_J": {h: J[h] - J[h1] for h in order}}
    cands = [h for h in order if h == h1 or not (J[h] - J[h1] >= d_min ** 2
                                                and (J[h] - J[h1]) >= eps ** 2 * E)]
    theta = theta_std = interval = None
    onset = float(time0_s + onsets[ik] * dt)
    if E < d_min ** 2:
        status, reason = "undetermined", (f"no fault signature beyond the noise: the best "
                                          f"hypothesis explains {E:.1f} < d_min^2 = {d_min ** 2:.1f}")
        line = kind = None
        onset = None
    else:
        lines_c = {int(h.split(":")[0]) for h in cands}
        kinds_c = {h.split(":")[1] for h in cands}
        line = lines_c.pop() if len(lines_c) == 1 else None
        kind = kinds_c.pop() if len(kinds_c) == 1 else None
        if len(cands) == 1:
            status, reason = "isolated", "one hypothesis explains the data"
            if confirm:
                chk = _pose_confirm(fm, line1, int(onsets[ik]), k_end, fit.Zt, fit.Pt, Y,
                                    observed["x_hat"], d_min, eps)
                detail["pose_check"] = chk
                if chk["kind"] != kind1:
                    status, kind = "partial", None
                    cands = [hypothesis_name(line1, "fairlead"), hypothesis_name(line1, "anchor")]
                    reason = (f"line {line1}; the exact catenary along the platform's drift "
                              + ("cannot tell its break from a drag" if chk["kind"] is None else
                                 f"prefers a {chk['kind']} fault to the linear model's {kind1}")
                              + f" (rel {chk['rel']:.2f}, needed {eps})")
        else:
            status = "partial" if (line or kind) else "undetermined"
            reason = ("the data cannot tell apart " + ", ".join(cands) + " (" + "; ".join(
                f"{h}: delta J {J[h] - J[h1]:.1f}, rel {math.sqrt(max(J[h] - J[h1], 0) / E):.2f}"
                for h in cands[1:]) + f"; needed delta J >= {d_min ** 2:.1f} and rel >= {eps})")
        detail["decision_reason"] = reason
        if size_of is None and kind1 == "anchor" and h1 in cands and kind == "anchor":
            size_of = (line1, "anchor")
        if size_of is not None and size_of[1] == "anchor":
            theta, theta_std, interval, note = _size_drag(fm, fit, int(size_of[0]), Y, observed,
                                                          detail, refine=refine,
                                                          bracket=bracket, eps=eps)
            detail["size_claim"] = ("size" if theta_std is not None else "undetermined"
                                    if theta is None else "lower bound")
            if note:
                reason += "; " + note
                detail["size_note"] = note
    return IsolationResult(status=status, line=line, kind=kind, theta_m=theta,
                           theta_std_m=theta_std, theta_interval_m=interval, onset_time_s=onset,
                           candidates=cands, reason=reason, J=J, explained=float(E),
                           unexplained_fraction=unexpl, window_s=float((k_end - alarm_index) * dt),
                           seconds=time.perf_counter() - t_start,
                           cpu_seconds=time.process_time() - c_start, detail=detail)


def isolate_sequential(fm: FaultModel, cal: Calibration, U, Y, alarm_index: int, *,
                       windows=(10.0, 20.0, 30.0, 45.0, 60.0), size_window_s: float = 240.0,
                       short_size_s: float = 30.0, confirm: bool = True,
                       observed: dict | None = None, **options) -> IsolationResult:
    """The decision as it runs after an alarm: :func:`isolate` on the data up to each of
    ``windows`` after the alarm, stopping at the first *isolated* answer (the linear model is
    closest to the plant early on, while the platform is still near its operating point: its
    error grows from ~0.06 of the signature at 20 s to ~0.3 at 60 s for line 1, docs); a drag
    found so is then sized on ``size_window_s`` after the alarm (or the data there are, if
    fewer) by the pose-corrected fit; if that claims no size, on ``short_size_s`` with the
    linear fit bracketing it (``bracket``), whose answer (a size, or a lower bound) is
    reported.  The size needs minutes where the decision needs seconds:
    a drag past the point where the line hangs slack at the operating pose shows its size only
    once the platform's drift has tightened the line again (at 16 m/s a 100 m drag: taut
    margin 0.04 on 60 s, 0.47 on 240 s, sized 99.5 m; docs/isolation.md).  If no window
    isolates, the answer of the longest.  ``detail``: ``time_to_isolation_s`` (the window that
    decided), ``size_window_s``, ``decision_cpu_s`` and ``size_cpu_s``; the CPU and wall seconds
    are those of the whole sequence."""
    t0, c0 = time.perf_counter(), time.process_time()
    windows = sorted(float(w) for w in windows)
    if not windows:
        raise InputError("windows", windows, "at least one window after the alarm [s]")
    if observed is None:
        k_end = min(len(Y), alarm_index + int(round(max(windows[-1], size_window_s) / fm.dt)))
        observed = fm.obs.run(np.asarray(U, float)[:k_end], np.asarray(Y, float)[:k_end],
                              x0=options.pop("x0", None))
    refine = options.pop("refine", True)
    decided = None
    for w in windows:
        r = isolate(fm, cal, U, Y, alarm_index, window_s=w, observed=observed, refine=False,
                    confirm=confirm, **options)
        if r.status == "isolated":
            decided = r
            break
    if decided is None:
        r = isolate(fm, cal, U, Y, alarm_index, window_s=windows[-1], observed=observed,
                    refine=refine, confirm=confirm, **options)
        r.detail["time_to_isolation_s"] = None
    else:
        decided.reason = decided.detail.get("decision_reason", decided.reason)
        for k in [k for k in decided.detail if k.startswith("theta") or k == "size_note"]:
            decided.detail.pop(k)
        decided.detail["decision_cpu_s"] = time.process_time() - c0
        if decided.kind == "anchor":
            c1 = time.process_time()
            available = (min(len(Y), len(observed["z"])) - alarm_index) * fm.dt
            sized = isolate(fm, cal, U, Y, alarm_index,
                            window_s=max(1.0, min(size_window_s, available)),
                            observed=observed, size_of=(decided.line, "anchor"), refine=refine,
                            **options)
            if sized.detail.get("size_claim") != "size" and available > short_size_s:
                # not sized on the long window: the short one, where the linear fit still
                # holds and must agree; its lower bound is the one claimed (on 240 s with the
                # paper's three measurements the unmeasured DOFs come from the linear model,
                # and both fits' lower ends went past a 50 m drag, to 117 m)
                short = isolate(fm, cal, U, Y, alarm_index, window_s=short_size_s,
                                observed=observed, size_of=(decided.line, "anchor"),
                                refine=refine, bracket=True, **options)
                short.detail["theta_long_window"] = {k: v for k, v in sized.detail.items()
                                                     if k.startswith("theta")
                                                     or k in ("taut_margin", "size_misfit",
                                                              "size_claim")}
                # a size, else the short window's lower bound (where the linear fit holds),
                # else the long one's, else undetermined
                if not (short.detail.get("size_claim") == "undetermined"
                        and sized.detail.get("size_claim") == "lower bound"):
                    sized = short
            decided.detail["size_cpu_s"] = time.process_time() - c1
            decided.theta_m, decided.theta_std_m = sized.theta_m, sized.theta_std_m
            decided.theta_interval_m = sized.theta_interval_m
            decided.detail.update({k: v for k, v in sized.detail.items()
                                   if k.startswith("theta") or k in ("taut_margin",
                                                                     "size_misfit",
                                                                     "size_claim")})
            if sized.detail.get("size_note"):
                decided.reason += "; " + sized.detail["size_note"]
            decided.detail["size_window_s"] = sized.window_s
        r = decided
        r.detail["time_to_isolation_s"] = r.window_s
    r.seconds, r.cpu_seconds = time.perf_counter() - t0, time.process_time() - c0
    return r


def synthetic_record(fm: FaultModel, line: int, kind: str, theta_m: float = 0.0, *,
                     onset_s: float = 300.0, duration_s: float = 400.0, seed: int = 0,
                     wave_std_m: float = 0.7):
    """A record with a known answer: the isolation observer's own discretized linear model,
    driven by a random previewed elevation (white, ``wave_std_m``), the tuning's process noise
    on the velocities and the ``[sensors]`` measurement noise, with the fault's exact input
    ``g(theta)`` switched on at ``onset_s``.  Returns ``(U, Y)`` in physical units; its
    innovations are white with covariance ``fm.S`` (``gamma = 1``)."""
    obs = fm.obs
    rng = np.random.default_rng(seed)
    n = int(round(duration_s / fm.dt))
    k0 = int(round(onset_s / fm.dt))
    g = fm.g(line, kind, theta_m) if kind is not None else np.zeros(fm.q)
    tun = obs.tuning
    acc = np.concatenate([[tun.rotor_accel_std], np.asarray(tun.platform_accel_std, float)])
    r_std = tun.measurement_std(fm.outputs)
    du = np.zeros((n, obs.B.shape[1]))
    du[:, list(obs.input_names).index("wave_elevation_preview")] = \
        wave_std_m * rng.standard_normal(n)
    x = np.zeros(obs.n)
    Y = np.empty((n, len(fm.outputs)))
    for k in range(n):
        on = k >= k0
        Y[k] = obs.C @ x + obs.y_op + (g[6:] if on else 0.0) + r_std * rng.standard_normal(len(r_std))
        x = obs.A @ x + obs.B @ du[k] + (fm.B_Fd @ g[:6] if on else 0.0)
        x[0:7] += acc * fm.dt * rng.standard_normal(7)
    return du + obs.u_op, Y
