r"""The observer's noise model identified from healthy innovations: autocovariance least squares.

The process and measurement covariances of a Kalman predictor stand for what its model misses,
and an operator has only healthy records of the turbine to say how much that is.  The innovations
of *any* stable predictor, optimal or not, carry it: their autocovariances are linear in the
noise covariances, and least squares on the empirical ones identifies them (Odelson, Rajamani and
Rawlings 2006, "A new autocovariance least-squares method for estimating noise covariances",
Automatica 42(2):303-308; with the covariances restricted to a structure, non-negative weights of
PSD basis matrices, Rajamani and Rawlings 2009, "Estimation of the disturbance structure from data
using semidefinite programming and optimal weighting", Automatica 45(1):142-148).

**The core** (:func:`autocovariances`, :func:`als_regression`, :func:`fit_noise_weights`).  For a
model ``x+ = A x + B u + w``, ``y = C x + v`` (``w ~ (0, Q)``, ``v ~ (0, R)``) and a predictor
``x^+ = A x^ + B u + L (y - C x^)`` with ``Abar = A - L C`` stable, the estimation error obeys
``e+ = Abar e + w - L v`` and the innovation is ``z = C e + v``, so that

.. math::  P = \bar A P \bar A^T + Q + L R L^T, \qquad
           C_0 = C P C^T + R, \qquad
           C_l = C \bar A^l P C^T - C \bar A^{l-1} L R \quad (l \ge 1)

(``C_l = E[z_{k+l} z_k^T]``; Odelson et al. 2006 write the same with their filter gain, whose
``A L`` is the ``L`` here).  With
``Q = sum_i theta_i Q_i`` and ``R = sum_j theta_j R_j`` the map ``theta -> (C_0 .. C_N)`` is
linear: one discrete Lyapunov solve per basis element gives its column, and the non-negative
least squares fit to the empirical autocovariances (lags ``0..N``, the first samples of each
record dropped, several records each with its own ``(A, C, L)`` stacked) gives ``theta >= 0``:
the structured ALS of Rajamani and Rawlings 2009 with the semidefinite constraint replaced by
non-negative weights of PSD matrices, which keeps ``Q`` and ``R`` PSD.  The equations are
weighted by the empirical innovation standard deviations (entry ``(a, b)`` of every lag divided
by ``s_a s_b``, so that outputs in rad/s, m and rad count alike) and by the square root of each
record's length, not by Rajamani and Rawlings' optimal weighting (the inverse covariance of the
empirical autocovariances, which needs the unknown ``Q`` and ``R``); the columns are normalised
before :func:`scipy.optimize.nnls` (the weights span twelve decades).  Only lag 0's upper
triangle is used (it is symmetric).

**The fowtfd mapping** (:func:`calibrate_noise`).  The basis of the scheduled wind-estimating
observer (:mod:`.scheduled`) is one element per tuning parameter
(:func:`.scheduled.noise_terms` at unit parameter): the measurement variance of each output
(the paper's three, or more: sway, yaw, ... with ``outputs``; :func:`fit_terms`), the
rotor's acceleration variance (times the design's ``accel_scale`` and ``dt``, squared), one
factor on the platform's six (:data:`FIT_TERMS`; one by one on request), the wind state's
shaping-filter noise (``wind_noise_scale``) and the preview error's ``b b^T``; ``theta`` is then
directly the squared standard deviations, the platform's factor, the wind scale and
``preview_error_scale * preview_error_std_m^2``.  The floor on the hydrodynamic states is held
fixed (it keeps the Riccati equation well posed; it is not a noise the outputs can see).  Each
record is assigned the grid point nearest its median scheduling wind; one ``theta`` for all
winds.  The linear model of that point stands for the observer, whose prediction also holds the
nonlinear structural term (the linearization of it is the grid point's ``A``).  The fit is
iterated: redesign the observer with the fitted tuning, run it on the records again and refit,
until ``theta`` moves less than ``tol`` (relative, over the weights that matter to the fit) or
``max_iter`` fits.  The gain changes with the tuning, so the fit does too: on fowtfd's own plant
(``tests/test_noise_fit.py``) the rotor's acceleration and the wind noise, which both drive the
rotor speed, traded places for three fits before the fifth moved the parameters by 2 %.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from scipy.optimize import nnls

from ..errors import FowtfdError, InputError
from ..linearize.names import WAVE_INPUT
from ..linearize.noise import DEFAULT_TUNING, MEASURED_OUTPUTS
from .scheduled import (
    ACCEL_TERMS,
    ScheduledObserver,
    design_scheduled_observer,
    noise_terms,
)

__all__ = ["ALL_TERMS", "FIT_TERMS", "PLATFORM_TERMS", "PROCESS_TERMS", "AlsFit", "AlsRecord",
           "NoiseCalibration", "allowed_terms", "als_regression", "autocovariances",
           "calibrate_noise", "design_arguments", "empirical_autocovariances", "fit_noise_weights",
           "fit_terms"]

#: the platform's acceleration terms (:data:`.scheduled.ACCEL_TERMS` but the rotor's)
PLATFORM_TERMS = ACCEL_TERMS[1:]

#: the parameters fitted by default: the measurement variances, the rotor's acceleration,
#: one factor on the six platform acceleration variances (``platform_accel``: their profile
#: kept, since rotor speed, surge and pitch do not tell the platform's DOFs apart: fitted one
#: by one on fowtfd's plant their columns' independence was 3e-4-0.07 and the fit wandered
#: between iterations), the wind state's noise scale and the preview error; all but the
#: hydrodynamic states' floor
FIT_TERMS = ("rotor_speed", "surge", "pitch", "rotor_accel", "platform_accel", "wind", "preview")

#: the process-noise parameters fitted by default, after the outputs' measurement variances
PROCESS_TERMS = FIT_TERMS[3:]

#: what ``terms`` may name for the paper's outputs: :data:`FIT_TERMS` and the platform's DOFs
#: one by one (for other outputs: :func:`allowed_terms`)
ALL_TERMS = (*FIT_TERMS, *PLATFORM_TERMS)


def fit_terms(outputs) -> tuple:
    """The parameters fitted by default for an observer measuring ``outputs``: one measurement
    variance per output, then :data:`PROCESS_TERMS` (:data:`FIT_TERMS` for the paper's)."""
    return (*outputs, *PROCESS_TERMS)


def allowed_terms(outputs) -> tuple:
    """What ``terms`` may name for an observer measuring ``outputs``, in the fit's order."""
    return (*fit_terms(outputs), *PLATFORM_TERMS)


@dataclass(frozen=True)
class AlsRecord:
    """One record for :func:`fit_noise_weights`: innovations ``z`` (N, p) of the predictor with
    gain ``L`` on the model ``(A, C)``; ``basis`` the PSD basis elements as ``(target, matrix)``
    pairs, target "Q" (n x n) or "R" (p x p), in the order of ``theta`` (the same meaning for
    every record, their matrices may differ); ``fixed``: known terms in the same form, weight 1."""

    z: np.ndarray
    A: np.ndarray
    C: np.ndarray
    L: np.ndarray
    basis: tuple
    fixed: tuple = ()


@dataclass(frozen=True)
class AlsFit:
    """The result of :func:`fit_noise_weights`: ``theta`` (k,) the non-negative weights,
    ``fitted`` and ``empirical`` the autocovariances per record (each (lags + 1, p, p)),
    ``residual_norm`` the weighted least-squares residual's 2-norm and ``relative_residual`` it
    over the weighted data's norm; ``seen``: the basis elements that reach the innovations at
    all (a zero column, e.g. a zero matrix, is not fitted and its weight is 0);
    ``independence`` of each seen column, the distance of its normalised column from the span
    of the others (1: orthogonal to them, 0: not identifiable apart from them; Odelson et al.
    2006's uniqueness condition is full column rank), ``singular_values`` of the normalised
    regression over the seen columns, ``sensitivity`` each element's weighted column norm over
    the weighted data's norm (its part of the fit per unit weight)."""

    theta: np.ndarray
    fitted: tuple
    empirical: tuple
    residual_norm: float
    relative_residual: float
    seen: np.ndarray
    independence: np.ndarray
    singular_values: np.ndarray
    sensitivity: np.ndarray

    @property
    def contribution(self) -> np.ndarray:
        """The weighted norm of each element's fitted part over the weighted data's norm."""
        return self.sensitivity * self.theta

    @property
    def condition(self) -> float:
        s = self.singular_values
        return float(s[0] / s[-1]) if len(s) and s[-1] > 0 else math.inf


def empirical_autocovariances(z: np.ndarray, lags: int, skip: int = 0,
                              demean: bool = True) -> np.ndarray:
    """``C_l = 1 / (N - l) sum_k z_{k+l} z_k^T`` for ``l = 0..lags`` of ``z[skip:]`` (non-finite
    rows, the observer's skipped updates, are left out of the products); ``demean``: about the
    record's mean (Odelson et al. 2006's estimator)."""
    z = np.asarray(z, float)[skip:]
    if z.ndim != 2 or len(z) <= 2 * lags + 1:
        raise InputError("innovation record", z.shape,
                         f"(N, p) with N above {2 * lags + 1} samples after the first {skip}")
    ok = np.all(np.isfinite(z), axis=1)
    z = np.where(ok[:, None], z, 0.0)
    if demean:
        z = np.where(ok[:, None], z - z[ok].mean(axis=0), 0.0)
    out = np.empty((lags + 1, z.shape[1], z.shape[1]))
    for lag in range(lags + 1):
        n = np.count_nonzero(ok[lag:] & ok[:len(z) - lag])
        out[lag] = z[lag:].T @ z[:len(z) - lag] / max(n, 1)
    return out


def _lyap(Abar, M):
    return scipy.linalg.solve_discrete_lyapunov(Abar, 0.5 * (M + M.T))


def als_regression(A, C, L, basis, lags: int) -> np.ndarray:
    """The autocovariances ``C_0 .. C_lags`` of the innovations driven by each basis element at
    unit weight (module docstring): ``(lags + 1, p, p, k)``, column ``i`` one Lyapunov solve."""
    A, C, L = (np.asarray(a, float) for a in (A, C, L))
    Abar = A - L @ C
    rho = float(np.max(np.abs(np.linalg.eigvals(Abar))))
    if not rho < 1:
        raise FowtfdError(f"autocovariance least squares: A - L C is not stable (rho {rho:.6f})")
    p = C.shape[0]
    CA = np.empty((lags + 1, p, A.shape[0]))      # C Abar^l
    CA[0] = C
    for lag in range(1, lags + 1):
        CA[lag] = CA[lag - 1] @ Abar
    H = np.zeros((lags + 1, p, p, len(basis)))
    for i, (target, M) in enumerate(basis):
        M = np.asarray(M, float)
        if target == "Q":
            P = _lyap(Abar, M)
            H[..., i] = CA @ P @ C.T
        elif target == "R":
            P = _lyap(Abar, L @ M @ L.T)
            H[..., i] = CA @ P @ C.T
            H[0, :, :, i] += M
            H[1:, :, :, i] -= CA[:-1] @ L @ M
        else:
            raise InputError("ALS basis target", target, '"Q" or "R"')
    return H


def autocovariances(A, C, L, Q, R, lags: int) -> np.ndarray:
    """The theoretical innovation autocovariances ``C_0 .. C_lags`` (lags + 1, p, p) of the
    predictor with gain ``L`` on ``(A, C)`` under process noise ``Q`` and measurement noise
    ``R`` (module docstring)."""
    return als_regression(A, C, L, (("Q", Q), ("R", R)), lags).sum(axis=-1)


def _equations(H, Cemp, s, weight):
    """Rows of one record: lag 0's upper triangle and lags 1.. in full, each entry ``(a, b)``
    divided by ``s_a s_b`` and every row by ``weight``."""
    W = weight / np.outer(s, s)
    iu = np.triu_indices(len(s))
    rows = [(H[0] * W[..., None])[iu], (H[1:] * W[..., None]).reshape(-1, H.shape[-1])]
    data = [(Cemp[0] * W)[iu], (Cemp[1:] * W).ravel()]
    return np.vstack(rows), np.concatenate(data)


def fit_noise_weights(records, lags: int = 30, skip: int = 0, demean: bool = True) -> AlsFit:
    """Autocovariance least squares (module docstring) over ``records`` (:class:`AlsRecord`):
    the non-negative weights ``theta`` of the basis elements that make the theoretical
    innovation autocovariances of lags ``0..lags`` fit the empirical ones of every record (its
    first ``skip`` samples dropped) in weighted least squares."""
    records = list(records)
    if not records or len({len(r.basis) for r in records}) != 1:
        raise InputError("ALS records", len(records),
                         "at least one, all with the same number of basis elements")
    if not (isinstance(lags, int) and lags >= 1):
        raise InputError("ALS lags", lags, "an integer >= 1")
    total = sum(len(r.z) - skip for r in records)
    blocks, emp, regs = [], [], []
    for r in records:
        Cemp = empirical_autocovariances(r.z, lags, skip, demean)
        H = als_regression(r.A, r.C, r.L, r.basis, lags)
        fixed = (als_regression(r.A, r.C, r.L, r.fixed, lags).sum(axis=-1) if r.fixed
                 else np.zeros_like(Cemp))
        s = np.sqrt(np.diag(Cemp[0]))
        if not np.all(s > 0):
            raise InputError("innovation record", "an output with zero variance",
                             "innovations that vary in every output")
        blocks.append(_equations(H, Cemp - fixed, s, math.sqrt((len(r.z) - skip) / total)))
        emp.append(Cemp)
        regs.append((H, fixed))
    M = np.vstack([b[0] for b in blocks])
    d = np.concatenate([b[1] for b in blocks])
    norms = np.linalg.norm(M, axis=0)
    seen = (norms > 0) & np.isfinite(norms)
    if not np.any(seen):
        raise InputError("ALS basis", "no element reaches the innovations",
                         "at least one basis element with a non-zero effect on them")
    theta = np.zeros(M.shape[1])
    Mn = M[:, seen] / norms[seen]
    sol, res = nnls(Mn, d, maxiter=50 * M.shape[1])
    theta[seen] = sol / norms[seen]
    fitted = tuple(H @ theta + fixed for H, fixed in regs)
    indep = np.zeros(M.shape[1])
    indep[seen] = _independence(Mn)
    return AlsFit(theta=theta, fitted=fitted, empirical=tuple(emp), residual_norm=float(res),
                  relative_residual=float(res / np.linalg.norm(d)), seen=seen,
                  independence=indep, singular_values=np.linalg.svd(Mn, compute_uv=False),
                  sensitivity=norms / np.linalg.norm(d))


def _independence(Mn: np.ndarray) -> np.ndarray:
    """Distance of each unit column of ``Mn`` from the span of the others (1 / sqrt of the
    diagonal of ``(Mn^T Mn)^-1``, through the QR factors so that a collinear set gives ~0)."""
    out = np.empty(Mn.shape[1])
    for j in range(Mn.shape[1]):
        others = np.delete(Mn, j, axis=1)
        if others.shape[1] == 0:
            out[j] = 1.0
            continue
        q, _ = np.linalg.qr(others)
        out[j] = float(np.linalg.norm(Mn[:, j] - q @ (q.T @ Mn[:, j])))
    return out


@dataclass(frozen=True)
class NoiseCalibration:
    """The result of :func:`calibrate_noise`: ``tuning`` the fitted :class:`ObserverTuning`,
    ``design`` every keyword argument of :func:`.scheduled.design_scheduled_observer` that goes
    with it (``tuning``, ``accel_scale``, ``near_rated_scale``, ``preview_error_std_m``,
    ``preview_error_scale``, ``wind_noise_scale``, the grid, ...): the calibrated observer is
    ``design_scheduled_observer(config, **design)``.  ``theta``: the calibrated parameters by
    term name (the measurement and acceleration terms their squared standard deviations, the
    platform's six one by one and ``platform_accel`` their factor on the first design's profile;
    ``wind`` the scale of the shaping filter's noise; ``preview``
    ``preview_error_scale * preview_error_std_m^2``), ``fitted`` the names fitted in the last
    fit (a term no innovation sees keeps its design value), ``nis_before`` and
    ``nis_after`` the mean normalised innovation squared of each record (after ``skip_s``) under
    the first and the calibrated observer, ``grid_winds`` the grid point each record was fitted
    at, ``history`` one dict per fit (parameters, largest relative change, relative residual,
    condition number), ``converged``: the last change below the tolerance."""

    tuning: object
    design: dict
    theta: dict
    fitted: tuple
    nis_before: tuple
    nis_after: tuple
    grid_winds: tuple
    iterations: int
    converged: bool
    history: tuple
    chosen: int = 0              # the fit returned (1-based; 0 the design as given)

    def to_dict(self) -> dict:
        """A JSON-ready copy (the tuning as a dict, tuples as lists, a change from 0 as None)."""
        design = {k: (dataclasses.asdict(v) if k == "tuning" else
                      list(v) if isinstance(v, tuple | list | np.ndarray) else v)
                  for k, v in self.design.items()}
        design["winds"] = [float(w) for w in design["winds"]]
        return {"tuning": dataclasses.asdict(self.tuning), "design": design,
                "theta": dict(self.theta), "fitted": list(self.fitted),
                "nis_before": list(self.nis_before), "nis_after": list(self.nis_after),
                "grid_winds": list(self.grid_winds), "iterations": self.iterations,
                "converged": self.converged, "chosen": self.chosen,
                "history": [{k: (None if isinstance(v, float) and not math.isfinite(v) else v)
                             for k, v in h.items()} for h in self.history]}


def design_arguments(sobs: ScheduledObserver) -> dict:
    """The keyword arguments of :func:`.scheduled.design_scheduled_observer` that designed
    ``sobs`` (its noise model included): ``design_scheduled_observer(config, **them)`` gives
    the same observer.  Only the full-state observer (``states=0``)."""
    m = sobs.meta
    if "tuning" not in m:
        raise InputError("scheduled observer", "designed without its noise model in meta",
                         "an observer of design_scheduled_observer of this version")
    if m["states"] != m["full_states"]:
        raise InputError("scheduled observer states", m["states"],
                         f"the full model ({m['full_states']}): calibrate the full observer, "
                         "then reduce it with the calibrated design")
    return {"winds": tuple(float(w) for w in sobs.winds),
            "turbulence_class": sobs.turbulence_class, "dt": sobs.dt, "tuning": m["tuning"],
            "accel_scale": m["accel_scale"], "near_rated_scale": m["near_rated_scale"],
            "near_rated_until_m_s": m["near_rated_until_m_s"],
            "schedule_filter_s": sobs.schedule_filter_s,
            "preview_error_std_m": m["preview_error_std_m"],
            "preview_error_scale": m["preview_error_scale"],
            "wind_noise_scale": m["wind_noise_scale"], "nonlinear": sobs.nonlinear,
            "wind_known": m["wind_known"], "outputs": tuple(sobs.output_names),
            "noise_schedule": tuple(m.get("noise_schedule", ())),
            **({} if not m.get("statistic_outputs") else
               {"statistic_outputs": tuple(m["statistic_outputs"])}),
            **({} if not m.get("rotor_speed_lowpass_hz") else
               {"rotor_speed_lowpass_hz": m["rotor_speed_lowpass_hz"],
                "rotor_speed_lowpass_damping": m["rotor_speed_lowpass_damping"]})}


def _parameters(design: dict, outputs) -> dict:
    """The fitted parameters of ``design`` by term name (see :class:`NoiseCalibration`)."""
    t = design["tuning"]
    par = {o: float(s) ** 2 for o, s in zip(outputs, t.measurement_std(outputs))}
    acc = (t.rotor_accel_std, *t.platform_accel_std)
    par.update({name: float(a) ** 2 for name, a in zip(ACCEL_TERMS, acc)})
    par["wind"] = float(design["wind_noise_scale"])
    par["preview"] = float(design["preview_error_scale"] * design["preview_error_std_m"] ** 2)
    return par


def _with_parameters(design: dict, par: dict) -> dict:
    """``design`` with the parameters ``par`` (by term name) in its tuning and scales."""
    t = design["tuning"]
    std = {k: math.sqrt(v) for k, v in par.items() if k != "wind" and k != "preview"}
    tuning = dataclasses.replace(
        t, **{f"{o}_std": std[o] for o in MEASURED_OUTPUTS if o in std},
        rotor_accel_std=std["rotor_accel"],
        platform_accel_std=tuple(std[name] for name in ACCEL_TERMS[1:]))
    out = dict(design, tuning=tuning, wind_noise_scale=par["wind"])
    if design["preview_error_std_m"] > 0:
        out["preview_error_scale"] = par["preview"] / design["preview_error_std_m"] ** 2
    else:
        out["preview_error_std_m"], out["preview_error_scale"] = math.sqrt(par["preview"]), 1.0
    return out


def _unit_design(design: dict) -> dict:
    """``design`` with every fitted parameter 1: its noise terms are the ALS basis."""
    t = design["tuning"]
    unit = dataclasses.replace(t, **{f"{o}_std": 1.0 for o in MEASURED_OUTPUTS},
                               rotor_accel_std=1.0, platform_accel_std=(1.0,) * 6)
    return dict(design, tuning=unit, preview_error_std_m=1.0, preview_error_scale=1.0,
                wind_noise_scale=1.0)


def _record(sobs, design, out, skip: int, names, profile: dict) -> tuple:
    """The :class:`AlsRecord` of one observer run ``out`` at its nearest grid point: a basis
    element per name of ``names`` (a term at unit parameter; ``platform_accel`` the platform's
    terms at ``profile``'s variances, so that its weight is a factor on them), the other terms
    fixed at the design's values."""
    v = float(np.nanmedian(out["wind_sched"][skip:]))
    g = int(np.argmin(np.abs(sobs.winds - v)))
    kw = {k: design[k] for k in ("dt", "accel_scale", "near_rated_scale", "near_rated_until_m_s",
                                 "wind_known")}
    unit, cur = _unit_design(design), _parameters(design, sobs.output_names)
    kw.update({k: unit[k] for k in ("tuning", "preview_error_std_m", "preview_error_scale",
                                    "wind_noise_scale")})
    b = sobs.B[g][:, list(sobs.input_names).index(WAVE_INPUT)]
    terms = {t.name: t for t in noise_terms(sobs.output_names, sobs.n, sobs.wind_models[g], b,
                                            float(sobs.winds[g]), **kw)}
    basis = []
    for name in names:
        if name == "platform_accel":
            basis.append(("Q", sum(profile[k] * terms[k].weight * terms[k].unit
                                   for k in PLATFORM_TERMS)))
        else:
            basis.append((terms[name].target, terms[name].weight * terms[name].unit))
    covered = set(names) | (set(PLATFORM_TERMS) if "platform_accel" in names else set())
    fixed = tuple((t.target, t.weight * cur.get(t.name, 1.0) * t.unit) for t in terms.values()
                  if t.name not in covered and t.weight * cur.get(t.name, 1.0) > 0)
    return AlsRecord(z=out["z"], A=sobs.A[g], C=sobs.C, L=sobs.L[g], basis=tuple(basis),
                     fixed=fixed), float(sobs.winds[g])


def _update(cur: dict, names, fit, profile: dict, significant: float) -> tuple:
    """The parameters after ``fit`` (``cur`` where a weight is not seen) and the largest
    relative change of a fitted one that matters to the fit (its ``contribution`` at least
    ``significant``: a weight too small to change the innovations cannot be asked to settle)."""
    new, change = dict(cur), 0.0
    for name, th, seen, sens in zip(names, fit.theta, fit.seen, fit.sensitivity):
        if not seen:
            continue
        new[name] = float(th)
        if name == "platform_accel":
            new.update({k: profile[k] * float(th) for k in PLATFORM_TERMS})
        if sens * max(new[name], cur[name]) >= significant:
            change = max(change, abs(new[name] - cur[name]) / cur[name] if cur[name] > 0 else
                         (math.inf if new[name] > 0 else 0.0))
    return new, change


def _profile(params: dict) -> dict:
    """The platform's acceleration variances that ``platform_accel`` scales: the design's, or
    where they are all 0, :data:`DEFAULT_TUNING`'s (its factor then starts at 0)."""
    prof = {k: params[k] for k in PLATFORM_TERMS}
    if not any(v > 0 for v in prof.values()):
        prof = {k: float(a) ** 2 for k, a in zip(PLATFORM_TERMS, DEFAULT_TUNING.platform_accel_std)}
    return prof


def _records(records):
    out = []
    for i, r in enumerate(records):
        if len(r) not in (2, 3):
            raise InputError(f"healthy record {i}", f"{len(r)} items", "(U, Y) or (U, Y, wind0)")
        U, Y = np.asarray(r[0], float), np.asarray(r[1], float)
        if U.ndim != 2 or Y.ndim != 2 or len(U) != len(Y):
            raise InputError(f"healthy record {i}", (U.shape, Y.shape),
                             "U (N, m) and Y (N, p) of the same length")
        out.append((U, Y, r[2] if len(r) == 3 else None))
    if not out:
        raise InputError("healthy records", 0, "at least one (U, Y) record")
    return out


def calibrate_noise(config, observer: ScheduledObserver, records, *, terms=None,
                    lags: int = 30, skip_s: float = 200.0, max_iter: int = 6,
                    tol: float = 0.05, significant: float = 0.01, demean: bool = True,
                    ident=None, db=None, linear_models: dict | None = None,
                    progress=None) -> NoiseCalibration:
    """Identify the noise model of ``observer`` (a :class:`ScheduledObserver` of
    ``config``) from healthy ``records`` (each ``(U, Y)`` or ``(U, Y, wind0)``, as
    :meth:`ScheduledObserver.run` takes them) by autocovariance least squares (module
    docstring): the parameters named in ``terms`` (default :func:`fit_terms` of the observer's
    outputs, :data:`FIT_TERMS` for the paper's; :func:`allowed_terms` what it may name) from the
    innovations' autocovariances of lags ``0..lags`` after the first ``skip_s`` seconds of each
    record; fit, redesign with the fitted parameters, run again and refit until the parameters
    move less than ``tol`` (relative; only those whose part of the fit, weighted norm over the
    data's, is at least ``significant``) or after ``max_iter`` fits.  ``ident``, ``db``,
    ``linear_models``: passed to the redesigns (:func:`.scheduled.design_scheduled_observer`;
    a ``linear_models`` dict of the grid makes each redesign cheap).

    Defaults, measured on fowtfd's plant (a mis-tuned observer, one 900 s class-B run at 16 m/s,
    ``tests/test_noise_fit.py``): ``lags`` 30 (3 s; 10 and 100 gave the held-out run's mean d2
    within 0.1 % of it, 1800 s records too), ``skip_s`` 200 (the observer's start-up, what
    ``tests/test_scheduled_observer.py`` drops), ``max_iter`` 6 (the fit settled in 5),
    ``tol`` 5 % (issue 26), ``significant`` 1 % (below it a weight hardly changes the fitted
    autocovariances), ``demean``: the autocovariances about each record's mean (Odelson et al.
    2006's; about zero gave the same parameters within 1 %, the rotor's acceleration within
    14 %, and the same mean d2 within 0.1 %)."""
    allowed = allowed_terms(observer.output_names)
    terms = fit_terms(observer.output_names) if terms is None else terms
    unknown = set(terms) - set(allowed)
    if unknown or not terms or ("platform_accel" in terms and set(terms) & set(PLATFORM_TERMS)):
        raise InputError("noise terms", sorted(unknown) or list(terms),
                         f"a non-empty subset of {list(allowed)}, platform_accel or the "
                         "platform's DOFs one by one")
    if not (isinstance(max_iter, int) and max_iter >= 1) or not tol > 0:
        raise InputError("calibration iterations, tolerance", (max_iter, tol),
                         "max_iter an integer >= 1 and tol > 0")
    design = design_arguments(observer)
    if design["noise_schedule"]:
        raise InputError("observer noise model", "a noise model per wind (noise_schedule)",
                         "an observer with one noise model: fit each wind's records on its own")
    recs = _records(records)
    skip = round(skip_s / observer.dt)
    names = tuple(t for t in allowed if t in terms)

    def run(sobs):
        return [sobs.run(U, Y, wind0=w0) for U, Y, w0 in recs]

    def nis(outs):
        return tuple(float(np.nanmean(o["d2"][skip:])) for o in outs)

    sobs, outs = observer, run(observer)
    before, history, converged = nis(outs), [], False
    p = len(observer.statistic_outputs)          # d2's chi-square degrees of freedom
    best = (max(abs(n / p - 1) for n in before), design, before, -1)   # the design as given
    old = _parameters(design, observer.output_names)
    profile = _profile(old)
    old["platform_accel"] = 1.0 if profile == {k: old[k] for k in PLATFORM_TERMS} else 0.0
    for it in range(max_iter):
        pairs = [_record(sobs, design, o, skip, names, profile) for o in outs]
        fit = fit_noise_weights([r for r, _ in pairs], lags=lags, skip=skip, demean=demean)
        new, change = _update(old, names, fit, profile, significant)
        for o in sobs.output_names:      # a measurement variance of 0 leaves no Riccati solution:
            new[o] = max(new[o], 1e-6 * old[o])     # at most a millionth of the last (not reached)
        design = _with_parameters(design, new)
        history.append({"parameters": new, "relative_change": change,
                        "weights": dict(zip(names, fit.theta.tolist())),
                        "independence": dict(zip(names, fit.independence.tolist())),
                        "contribution": dict(zip(names, fit.contribution.tolist())),
                        "relative_residual": fit.relative_residual, "condition": fit.condition,
                        "fitted": [n for n, s in zip(names, fit.seen) if s]})
        old = new
        if progress:
            progress(f"noise fit {it + 1}: largest change {change:.3g}, "
                     f"relative residual {fit.relative_residual:.3g}")
        sobs = design_scheduled_observer(config, **design, ident=ident, db=db,
                                         linear_models=linear_models)
        outs = run(sobs)
        got = nis(outs)
        history[-1]["nis"] = list(got)
        score = max(abs(n / p - 1) for n in got)
        if score < best[0]:
            best = (score, design, got, it)
        if change < tol:
            converged = True
            break
    # unconverged, the fit may alternate between two states (the rotor acceleration and the
    # wind noise trade off): the most consistent observer (its records' mean normalised
    # innovation squared nearest p), the design as given included (``chosen`` 0), is the answer
    if not converged:
        _, design, got, it = best
    else:
        it = len(history) - 1
    h = history[it] if it >= 0 else {"parameters": _parameters(design, observer.output_names),
                                     "fitted": []}
    return NoiseCalibration(tuning=design["tuning"], design=design,
                            theta=dict(h["parameters"]), fitted=tuple(h["fitted"]),
                            nis_before=before, nis_after=got,
                            grid_winds=tuple(w for _, w in pairs), iterations=len(history),
                            converged=converged, history=tuple(history), chosen=it + 1)
