r"""An observer that estimates the rotor-effective wind, scheduled over a wind grid.

**The wind as a state.**  The paper's observer takes the wind speed as an input.  A turbine
measures no rotor-effective wind, so here it is a state of the linear model: the wind input's
column of ``B`` becomes a column of ``A``, and the wind deviation ``v`` gets a shaping filter, a
first-order Gauss-Markov process ``v' = -v / tau + w`` whose variance and correlation time are
those of the rotor-averaged IEC Kaimal spectrum of the design class at that wind
(:func:`rews_wind_model`: ``sigma_R^2 = int S_R``, ``tau = S_R(0) / (4 sigma_R^2)``).  The rotor is
the anemometer: rotor speed, blade pitch and generator torque (and the platform's motion) tell the
Kalman filter what the wind did.  Inputs: blade pitch, generator torque, previewed elevation
(and for a plant with slow drift its load, computed from that preview:
:func:`fowtfd.runs.signals.drift_inputs`); outputs: as the linear model's (rotor speed, surge,
pitch).  At 16 m/s the linear wind state alone tracks the class-B REWS with a correlation of
0.98 (error std 0.26-0.33 m/s) and whitened residuals whose squared norm follows chi-square(3)
to 1e-4 in its tail; near rated it does not, hence the nonlinear prediction below.

**Scheduling.**  One such model per wind speed of a grid (``winds``, 11-25 m/s by default;
the turbulence study uses 8-25), each with its own operating
point, Kalman gain and innovation covariance.  Between grid points everything is interpolated
linearly in the scheduling wind, which is the wind estimate filtered over ``schedule_filter_s``
(10 s: the scheduling must not follow the wave-frequency error of the estimate).  The state is
kept in absolute coordinates, ``x = x_op(v_s) + dx``, so that the scheduling can move without
jumps.  The identified radiation and excitation states are the same at every wind (the hydro
does not depend on it), so their coordinates agree across the grid and interpolation is sound.
A scheduling wind outside the grid is clipped to it and counted (``outside_envelope``): reported,
never silently extrapolated.

**The nonlinear prediction** (``nonlinear=True``, the default).  Scheduling alone is not
enough near rated: in a gust from below rated the rotor overspeeds with the blades still at fine
pitch, far from the steady manifold the grid is linearized on, and the platform's surge swings
by 30 m through the catenary's stiffening; the linear models' prediction error there reached a
CUSUM of 60-360 nats in healthy runs.  So each step adds what the linear model misses, the
residual of the healthy nonlinear structural dynamics (:func:`structural_casadi`: the BEM rotor,
the rigid body, the implicit catenary of :mod:`fowtfd.models.fowt`) at the estimated state,
inputs and hydrodynamic loads, held over the step:

.. math::  x_{k+1} = x_{op} + A_d \delta x + B_d \delta u + L z
           + \Gamma \big(f(x_s, u, d) - A_{c,s} \delta x - B_{c,s} \delta u\big),
           \qquad \Gamma = \int_0^{dt} e^{A_c t}\,dt\; E_s

(``E_s`` the structural states' columns; ``d`` the identified radiation and excitation models'
loads).  Where the model is linear the bracket is zero and the observer is the scheduled linear
one; the gain ``L`` and the innovation covariance stay those of the grid.  A constant-gain
extended Kalman predictor, in effect, at one evaluation of ``f`` per step (the covariance
propagation of a full EKF, 108^3 per step, was not needed: the residual whiteness below is
reached without it).  A mooring load linearized about the scheduled point instead of the
catenary was measured too and is not enough (CUSUM 94-100 nats in the same 12 m/s runs).
After a fault the healthy model's forces keep pulling the estimate where the plant is not, and
with the nonlinear term it diverged within 60-120 s of the fault (d2 to 1e37, the catenary out
of its range); so the term is left out of a step whose ``d2`` exceeds ``nl_gate`` (the
chi-square(p) level exceeded once in 1e12 healthy samples, 57 for p = 3) or where it is not
finite: the estimate is then the stable linear observer's, and ``nonlinear_dropped`` counts
such steps.

**Residuals.**  ``z = y - y_hat`` and ``d2 = z^T S(v_s)^-1 z`` with ``S = C P C^T + R`` the model's
innovation covariance at the scheduling wind: whitened by the model, not by a calibration, so the
same statistics hold over the whole envelope (:mod:`fowtfd.fd.cusum` runs on ``d2``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
import scipy.linalg
from scipy.integrate import quad
from scipy.stats import chi2

from ..codegen import DirectCall, compile_function
from ..errors import FowtfdError, InputError
from ..identify import identification_for
from ..linearize import linearize
from ..linearize.names import PAPER_OUTPUTS, WAVE_INPUT
from ..linearize.noise import (DEFAULT_TUNING, ObserverTuning, check_schedule,
                               scheduled_noise)
from ..models.fowt import fowt_model
from ..models.hydro.database import database_for
from ..models.inflow.turbulence import TurbulenceSpec, length_scale, rews_theory, rotor_points
from ..models.inflow.wind import rotor_radius
from ..models.mooring.faults import fault_parameters
from .lowpass import SpeedLowpass, insert_lowpass, lowpass_for, lowpass_op, measured_lowpass
from .noise_terms import ACCEL_TERMS, NoiseTerm, noise_covariances, noise_terms
from .reduce_scheduled import N_KEPT, common_basis

__all__ = ["ACCEL_TERMS", "DEFAULT_WINDS", "NoiseTerm", "ScheduledObserver", "WindModel",
           "design_scheduled_observer", "noise_covariances", "noise_terms", "rews_wind_model"]

#: a whitened residual beyond any fault's (a line break's stays below 1e8): the inputs are absurd
#: (the generated C's status 3, :mod:`fowtfd.targets.scheduled_c`, restarts there too)
RESET_D2 = 1e12

DEFAULT_WINDS = tuple(float(v) for v in range(11, 26))


@dataclass(frozen=True)
class WindModel:
    """First-order shaping filter of the REWS deviation: ``v' = -v / tau_s + w``."""

    sigma_m_s: float
    tau_s: float


def rews_wind_model(config, wind: float, turbulence_class: str = "B") -> WindModel:
    """Variance and correlation time of the REWS under IEC NTM ``turbulence_class`` at ``wind``,
    from the Kaimal spectrum and IEC coherence over the disc's quadrature points."""
    inf = config.inflow
    sigma = TurbulenceSpec(turbulence_class=turbulence_class).sigma(wind)
    lam = inf.lambda_1_m or length_scale(config.rotor.hub_height_m)
    y, z, w = rotor_points(rotor_radius(config), config.rotor.hub_height_m, inf.rings,
                           inf.points_per_ring)

    def S(f):
        return float(rews_theory(np.array([f]), sigma, wind, lam, y, z, w)[0])
    var = quad(S, 0, np.inf, limit=400)[0]
    return WindModel(sigma_m_s=math.sqrt(var), tau_s=S(0.0) / (4 * var))


@dataclass
class ScheduledObserver:
    """Grid of wind-estimating Kalman predictors (module docstring), stacked along axis 0."""

    winds: np.ndarray            # (G,)
    A: np.ndarray                # (G, n, n) discrete
    B: np.ndarray                # (G, n, m)
    C: np.ndarray                # (p, n)
    L: np.ndarray                # (G, n, p)
    S_inv: np.ndarray            # (G, p, p) inverse innovation covariance
    x_op: np.ndarray             # (G, n) (the wind state's is the grid wind)
    u_op: np.ndarray             # (G, m)
    y_op: np.ndarray             # (G, p)
    input_names: tuple
    output_names: tuple
    dt: float
    delay_s: float
    schedule_filter_s: float
    wind_models: tuple
    turbulence_class: str
    meta: dict = field(default_factory=dict)
    # the nonlinear prediction (module docstring); None: the linear LPV observer
    Acs: np.ndarray | None = None        # (G, ns, n) structural rows of the continuous A (ns 13,
    Bcs: np.ndarray | None = None        # (G, ns, m) and of B             more with the tower)
    Gam: np.ndarray | None = None        # (G, n, ns) int_0^dt e^(A t) dt, structural columns
    hydro: dict | None = None            # rad_C, exc_C, exc_D, slices of the hydro states
    model_source: tuple | None = None    # (config, db, A_inf correction): rebuilds f_nl
    nl_gate: float = math.inf            # d2 above which the nonlinear term is left out
    lowpass: SpeedLowpass | None = None  # the rotor-speed low-pass (:mod:`.lowpass`), if any

    def __getstate__(self):              # the compiled structural model is rebuilt, not pickled
        st = dict(self.__dict__)
        st["meta"] = {k: v for k, v in self.meta.items() if k not in ("fused", "f_nl", "lib")}
        return st

    @property
    def nonlinear(self) -> bool:
        return self.Gam is not None

    def structural_function(self):
        """The nonlinear structural dynamics ``f(x_s, [pitch, wind, torque], d) -> x_s'`` of the
        healthy model, compiled (:func:`structural_dynamics`), built once per process."""
        if "f_nl" not in self.meta:
            self.meta["f_nl"] = structural_dynamics(*self.model_source)
        return self.meta["f_nl"]

    def structural_casadi(self):
        """The CasADi Function behind :meth:`structural_function` (for the generated C)."""
        return structural_casadi(*self.model_source)

    @property
    def n(self) -> int:
        return self.A.shape[1]

    @property
    def statistic_outputs(self) -> tuple:
        """The outputs ``d2`` is over (:func:`design_scheduled_observer`'s ``statistic_outputs``)."""
        return tuple(self.meta.get("statistic_outputs") or self.output_names)

    @property
    def wind_state(self) -> int:
        return self.n - 1

    def _at(self, v: float):
        """Interpolation index and weight of the scheduling wind ``v`` (clipped to the grid)."""
        w = self.winds
        vc = min(max(v, w[0]), w[-1])
        i = int(min(np.searchsorted(w, vc, side="right") - 1, len(w) - 2))
        return i, (vc - w[i]) / (w[i + 1] - w[i]), vc != v

    def fused(self) -> np.ndarray:
        """``[A - L C | B | L]`` per grid point: one product per step and point."""
        if "fused" not in self.meta:
            self.meta["fused"] = np.concatenate(
                [self.A - self.L @ self.C, self.B, self.L], axis=2)
        return self.meta["fused"]

    def run(self, U: np.ndarray, Y: np.ndarray, wind0: float | None = None,
            wind: np.ndarray | None = None) -> dict:
        """Run over inputs ``U`` (N, m: blade pitch, generator torque, previewed elevation, and
        for a plant with slow drift its load from the preview, ``input_names``) and
        measurements ``Y`` (N, p); start at the steady state of ``wind0`` (default: the middle
        of the grid); ``wind``: a wind given per sample, set as the wind state before each
        step (for an observer designed with ``wind_known``).  Returns ``z``, ``d2``,
        ``wind_hat`` (the estimated REWS), ``wind_sched``
        (the scheduling wind), ``outside_envelope`` (samples clipped to the grid), ``x_hat``."""
        U, Y = np.asarray(U, float), np.asarray(Y, float)
        if U.shape[1] != len(self.input_names) or Y.shape[1] != len(self.output_names):
            raise InputError("observer inputs/outputs", (U.shape, Y.shape),
                             f"(N, {len(self.input_names)}) and (N, {len(self.output_names)})")
        if self.lowpass is not None:       # (an observer pickled before it: the class default)
            Y = measured_lowpass(Y, self.lowpass, self.dt)
        N, p = len(U), len(self.output_names)
        v = float(np.median(self.winds) if wind0 is None else wind0)
        v = min(max(v, self.winds[0]), self.winds[-1]) if v == v else self.winds[0]
        i, a, _ = self._at(v)
        x = (1 - a) * self.x_op[i] + a * self.x_op[i + 1]
        x[self.wind_state] = v
        vs, beta = v, self.dt / self.schedule_filter_s
        M = self.fused()
        nl = self.nonlinear
        if nl:
            f_nl, h = self.structural_function(), self.hydro
            rs, ws = h["radiation"], h["excitation"]
            jd = list(h.get("drift_dofs") or ())        # the drift inputs' DOFs, U[:, 3:]
        z, d2 = np.zeros((N, p)), np.zeros(N)
        wind_hat, wind_sched = np.empty(N), np.empty(N)
        X = np.empty((N, self.n))
        outside = dropped = 0
        for k in range(N):
            if wind is not None:
                x[self.wind_state] = wind[k]
            i, a, out = self._at(vs)
            outside += out
            b = 1 - a
            xo = b * self.x_op[i] + a * self.x_op[i + 1]
            dx = x - xo
            X[k], wind_hat[k], wind_sched[k] = x, x[self.wind_state], vs
            zk = Y[k] - (b * self.y_op[i] + a * self.y_op[i + 1]) - self.C @ dx
            du = U[k] - (b * self.u_op[i] + a * self.u_op[i + 1])
            if np.all(np.isfinite(zk)) and np.all(np.isfinite(du)):
                Si = b * self.S_inv[i] + a * self.S_inv[i + 1]
                with np.errstate(over="ignore", invalid="ignore"):
                    z[k], d2[k] = zk, zk @ Si @ zk
                if not d2[k] <= RESET_D2:       # absurd inputs: restart (the C's status 3)
                    d2[k] = np.nan
                    x = xo.copy()               # at the scheduling wind's point, in the grid
                    vs = float(xo[self.wind_state])
                    continue
                w = np.concatenate([dx, du, zk + self.C @ dx])
                dxn = b * (M[i] @ w) + a * (M[i + 1] @ w)
                if nl and d2[k] <= self.nl_gate:   # what the linear model misses, held
                    fw = h["exc_C"] @ x[ws] + h["exc_D"] * U[k, 2]
                    if jd:                      # the slow drift, a known platform load
                        fw[jd] += U[k, 3:3 + len(jd)]
                    d = np.concatenate([fw, h["rad_C"] @ x[rs]])
                    f = f_nl(x[:self.Gam.shape[2]],
                             np.array([U[k, 0], x[self.wind_state], U[k, 1]]), d)
                    r = f - ((b * self.Acs[i] + a * self.Acs[i + 1]) @ dx
                             + (b * self.Bcs[i] + a * self.Bcs[i + 1]) @ du)
                    if np.all(np.isfinite(r)):
                        dxn += (b * self.Gam[i] + a * self.Gam[i + 1]) @ r
                    else:
                        dropped += 1
                elif nl:
                    dropped += 1
                dx = dxn
            else:                  # prediction only; d2 is NaN there (a CUSUM holds)
                d2[k] = np.nan
                dx = b * (self.A[i] @ dx) + a * (self.A[i + 1] @ dx)
            x = xo + dx
            if not np.all(np.isfinite(x)):      # an absurd input overflowed it: restart
                x = xo.copy()
                vs = float(xo[self.wind_state])
                d2[k] = np.nan
                continue
            vs += beta * (x[self.wind_state] - vs)
        return {"z": z, "d2": d2, "wind_hat": wind_hat, "wind_sched": wind_sched,
                "outside_envelope": int(outside), "nonlinear_dropped": int(dropped), "x_hat": X}


def _augment(lin, wm: WindModel, dt: float, lp: SpeedLowpass | None = None):
    """The wind-as-a-state model of ``lin`` (and the rotor-speed low-pass's states if ``lp``,
    :func:`.lowpass.insert_lowpass`), discretized (ZOH): (Ad, Bd, C, keep, Aa, Ba, Gam)
    with the continuous ``Aa``, ``Ba`` and ``Gam = int_0^dt e^(Aa t) dt [:, :ns]`` (``ns`` the
    structural states: 13, more with the tower's)."""
    A, B, C = lin.A, lin.B, lin.C
    ns = lin.blocks["structural"].stop
    n = A.shape[0]
    iw = list(lin.input_names).index("wind_speed")
    keep = [j for j in range(B.shape[1]) if j != iw]
    Aa = np.zeros((n + 1, n + 1))
    Aa[:n, :n], Aa[:n, n], Aa[n, n] = A, B[:, iw], -1.0 / wm.tau_s
    Ba = np.vstack([B[:, keep], np.zeros((1, len(keep)))])
    Ca = np.hstack([C, np.zeros((C.shape[0], 1))])
    if lp is not None:
        Aa, Ba, Ca = insert_lowpass(Aa, Ba, Ca, lp)
    na = Aa.shape[0]
    M = np.zeros((na + len(keep),) * 2)
    M[:na, :na], M[:na, na:] = Aa * dt, Ba * dt
    E = scipy.linalg.expm(M)
    Mg = np.zeros((na + ns,) * 2)
    Mg[:na, :na], Mg[:na, na:] = Aa * dt, np.eye(na)[:, :ns] * dt
    Gam = scipy.linalg.expm(Mg)[:na, na:]
    return E[:na, :na], E[:na, na:], Ca, keep, Aa, Ba, Gam


def structural_casadi(config, db, a_inf_correction):
    """``f(x_s (13, more with the tower), [pitch, wind, torque], d (12: wave load, radiation load)) -> x_s'``: the
    healthy open-loop model of :mod:`fowtfd.models.fowt`, its implicit catenary included."""
    model = fowt_model(config, db=db, added_mass_inf_correction=a_inf_correction)
    xs, u, d = ca.MX.sym("x", model.nx), ca.MX.sym("u", 3), ca.MX.sym("d", 12)
    p = ca.DM(fault_parameters((), config.mooring.n_lines))
    return ca.Function("sched_structural", [xs, u, d], [model.f(xs, u, d, p)[0]])


def structural_dynamics(config, db, a_inf_correction):
    """:func:`structural_casadi` generated as C, compiled once (:mod:`fowtfd.codegen`) and
    called directly (a few microseconds per step): ``f(x, u, d) -> x'`` on numpy arrays."""
    f = structural_casadi(config, db, a_inf_correction)
    call = DirectCall(compile_function(f, name=f.name()), f)
    return lambda *args: call(*args)[0].ravel()


def _kalman(pt: dict, v: float):
    """The steady Kalman predictor of one grid point's model: ``(L, S)``."""
    Ad, C = pt["Ad"], pt["C"]
    try:
        P = scipy.linalg.solve_discrete_are(Ad.T, C.T, pt["Q"], pt["R"])
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise FowtfdError(f"wind-estimating observer at {v:g} m/s: no stabilising Riccati "
                          f"solution ({exc})") from None
    S = C @ P @ C.T + pt["R"]
    L = Ad @ P @ C.T @ np.linalg.inv(S)
    rho = float(np.max(np.abs(np.linalg.eigvals(Ad - L @ C))))
    if not rho < 1:
        raise FowtfdError(f"wind-estimating observer at {v:g} m/s unstable (rho {rho:.6f})")
    return L, S


def _symmetric(Q: np.ndarray) -> np.ndarray:
    return 0.5 * (Q + Q.T)


def _grid_point(config, lin, v: float, *, turbulence_class: str, dt: float,
                tuning: ObserverTuning, accel_scale: float, near_rated_scale: float,
                near_rated_until_m_s: float, preview_error_std_m: float,
                preview_error_scale: float, wind_known: bool, wind_noise_scale: float = 1.0,
                lp: SpeedLowpass | None = None):
    """One grid point of :func:`design_scheduled_observer` at the wind ``v``: its discrete model
    (the linear model ``lin`` with the REWS state), noise covariances (:func:`noise_terms`) and
    operating point (a dict), its wind model and the inputs kept: ``(point, wind_model, keep)``."""
    wm = rews_wind_model(config, v, turbulence_class)
    Ad, Bd, C, keep, Aa, Ba, Gam = _augment(lin, wm, dt, lp)
    j = [lin.input_names[i] for i in keep].index(WAVE_INPUT)
    Q, R = noise_covariances(noise_terms(
        lin.output_names, Ad.shape[0], wm, Bd[:, j], v, dt=dt, tuning=tuning,
        accel_scale=accel_scale, near_rated_scale=near_rated_scale,
        near_rated_until_m_s=near_rated_until_m_s, preview_error_std_m=preview_error_std_m,
        preview_error_scale=preview_error_scale, wind_known=wind_known,
        wind_noise_scale=wind_noise_scale), Ad.shape[0], C.shape[0])
    x_op = np.append(lowpass_op(lin.x_op, lin.y_op, lp), v)
    return (dict(Ad=Ad, Bd=Bd, C=C, Q=Q, R=R, x_op=x_op, u_op=lin.u_op[keep],
                 y_op=lin.y_op, Acs=Aa[:Gam.shape[1]], Bcs=Ba[:Gam.shape[1]], Gam=Gam), wm,
            keep)


def _nonlinear_terms(config, db, ident, lin, basis, full_n: int, p: int) -> dict:
    """The nonlinear prediction's fields of :class:`ScheduledObserver` (module docstring): the
    gate on the ``p`` outputs' residual, the hydrodynamic output maps (on the reduced basis's
    coordinates if ``basis``) and the model's source."""
    rs, ws = lin.blocks["radiation"], lin.blocks["excitation"]
    # beyond a residual the healthy model gives once in 1e12 samples, the plant is no longer
    # the healthy model (a fault, after its alarm): the nonlinear term is left out so that
    # the estimate stays that of the stable linear observer and never diverges
    hydro = {"rad_C": np.asarray(ident.radiation.C, float),
             "exc_C": np.asarray(ident.excitation.C, float),
             "exc_D": np.asarray(ident.excitation.D, float).ravel(),
             "radiation": rs, "excitation": ws}
    if lin.meta.get("slow_drift_dofs"):   # inputs 3.. (after the preview): their DOFs
        hydro["drift_dofs"] = tuple(lin.meta["slow_drift_dofs"])
    if basis is not None:          # the loads from the reduced hydrodynamic coordinates
        h0 = lin.blocks["structural"].stop
        Th = basis["T"][h0:full_n - 1, h0:-1]
        hydro.update(rad_C=hydro["rad_C"] @ Th[rs.start - h0:rs.stop - h0],
                     exc_C=hydro["exc_C"] @ Th[ws.start - h0:ws.stop - h0],
                     radiation=slice(h0, h0 + Th.shape[1]),
                     excitation=slice(h0, h0 + Th.shape[1]))
    return {"nl_gate": float(chi2.isf(1e-12, p)), "hydro": hydro,
            "model_source": (config, db, np.asarray(
                ident.radiation.added_mass_inf_correction, float))}


def _outputs(outputs, tuning: ObserverTuning):
    """``outputs`` as a tuple of names (None, or the paper's: None), each with a measurement
    noise in ``tuning``; the linear model checks that it has them."""
    if outputs is None:
        return None
    if isinstance(outputs, str) or not all(isinstance(o, str) for o in outputs):
        raise InputError("observer outputs", outputs, "a sequence of output names")
    outputs = tuple(outputs)
    if not outputs or len(set(outputs)) != len(outputs):
        raise InputError("observer outputs", list(outputs), "distinct names, at least one")
    tuning.measurement_std(outputs)          # an InputError for an output it has no noise of
    return None if outputs == PAPER_OUTPUTS else outputs


def _stack_points(points, winds, basis, stat, stacks: dict) -> np.ndarray:
    """Each grid point's Kalman predictor (on the reduced ``basis`` if given) appended to
    ``stacks``, ``d2`` over the outputs ``stat``; returns the (common) output matrix."""
    for pt, v in zip(points, winds):
        if basis is not None:
            T, Wp = basis["T"], basis["W"]
            pt = dict(pt, Ad=Wp @ pt["Ad"] @ T, Bd=Wp @ pt["Bd"], C=pt["C"] @ T,
                      Q=_symmetric(Wp @ pt["Q"] @ Wp.T), x_op=Wp @ pt["x_op"],
                      Acs=pt["Acs"] @ T, Gam=Wp @ pt["Gam"])
        L, S = _kalman(pt, v)
        for key, val in (("A", pt["Ad"]), ("B", pt["Bd"]), ("L", L),
                         ("S_inv", _marginal_inverse(S, stat)), ("x_op", pt["x_op"]),
                         ("u_op", pt["u_op"]), ("y_op", pt["y_op"]), ("Acs", pt["Acs"]),
                         ("Bcs", pt["Bcs"]), ("Gam", pt["Gam"])):
            stacks[key].append(val)
    return pt["C"]


def _statistic_index(outputs, statistic_outputs) -> list:
    """Indices in ``outputs`` of ``statistic_outputs`` (None: all of them), checked."""
    names = list(outputs)
    if statistic_outputs is None:
        return list(range(len(names)))
    sel = tuple(statistic_outputs)
    if isinstance(statistic_outputs, str) or not sel or len(set(sel)) != len(sel) \
            or not set(sel) <= set(names):
        raise InputError("statistic_outputs", list(sel) if not isinstance(statistic_outputs, str)
                         else statistic_outputs, f"distinct names among the outputs {names}")
    return [names.index(o) for o in sel]


def _marginal_inverse(S: np.ndarray, idx: list) -> np.ndarray:
    """``S``'s marginal inverse on ``idx``: ``inv(S[idx, idx])`` in those rows and columns, zero
    elsewhere, so that ``z^T M z`` is the chi-square(len(idx)) statistic of those outputs alone
    (the others' innovations still correct the state; they only leave the statistic)."""
    M = np.zeros_like(S)
    M[np.ix_(idx, idx)] = np.linalg.inv(S[np.ix_(idx, idx)])
    return M


def _checked_design(winds, schedule_filter_s, wind_noise_scale, states) -> np.ndarray:
    """The scheduling winds, sorted, after the design's arguments are checked (an
    :class:`InputError` naming the one that is not allowed)."""
    winds = np.asarray(sorted(float(w) for w in winds))
    if len(winds) < 2 or np.any(np.diff(winds) <= 0):
        raise InputError("scheduling winds", winds.tolist(), "at least two increasing speeds")
    if not 0 < schedule_filter_s <= 600:
        raise InputError("schedule_filter_s", schedule_filter_s, "(0, 600] s")
    if not 0 <= wind_noise_scale < math.inf:
        raise InputError("wind_noise_scale", wind_noise_scale, "[0, inf)")
    if not (isinstance(states, int) and not isinstance(states, bool)
            and (states == 0 or N_KEPT < states <= 10000)):
        raise InputError("scheduled observer states", states,
                         f"0 (the full model) or an integer above {N_KEPT} (the structural and "
                         "wind states, kept)")
    return winds


def _noise_at(schedule, v: float, **one) -> dict:
    """The noise keywords of :func:`_grid_point` at the wind ``v``: ``one`` (the one noise
    model), or the ``schedule``'s at ``v`` (:func:`fowtfd.linearize.noise.scheduled_noise`)."""
    if not schedule:
        return one
    t_v, wns_v, pvar_v = scheduled_noise(schedule, v)
    return {"tuning": t_v, "wind_noise_scale": wns_v, "preview_error_std_m": math.sqrt(pvar_v),
            "preview_error_scale": 1.0}


def design_scheduled_observer(config, winds=DEFAULT_WINDS, *, turbulence_class: str = "B",
                              dt: float = 0.1, tuning: ObserverTuning = DEFAULT_TUNING,
                              accel_scale: float = 3.0, near_rated_scale: float | None = None,
                              near_rated_until_m_s: float = 13.0,
                              schedule_filter_s: float = 10.0,
                              preview_error_std_m: float = 0.0, preview_error_scale: float = 1.0,
                              wind_noise_scale: float = 1.0, nonlinear: bool = True,
                              wind_known: bool = False,
                              ident=None, db=None, progress=None,
                              linear_models: dict | None = None,
                              states: int = 0, outputs=None,
                              noise_schedule=(), rotor_speed_lowpass_hz: float = 0.0,
                              rotor_speed_lowpass_damping: float = 0.7,
                              statistic_outputs=None) -> ScheduledObserver:
    """Linearize at every wind of ``winds`` and design each point's wind-estimating Kalman
    predictor; ``nonlinear`` (default) adds the nonlinear prediction (module docstring).

    ``accel_scale`` multiplies the paper observer's process noise on the velocity states, which
    stands for what the models miss.  Chosen by measurement on class-B runs: at 16-24 m/s a
    scale of 3 whitens the residual best (normalised innovation squared 2.8-2.95 for 3 outputs;
    1 gave 3.5-4.2).  ``near_rated_scale`` (default: ``accel_scale``) applies to the grid points
    up to ``near_rated_until_m_s``, blended linearly over the next 1 m/s.  The linear observer
    (``nonlinear=False``) needs 10 there: with 3 its CUSUM climbed to 270-480 nats in healthy
    12 m/s runs, where the rotor leaves the steady manifold the grid is built on (10 held it
    below 11 nats but lost the breaks of the slack lines 2 and 3).  With the nonlinear
    prediction, 3 everywhere holds the same runs below 10 nats (``docs/detection_turbulence.md``).
    The wind state's process noise is its shaping filter's, ``2 sigma_R^2 dt / tau``, times
    ``wind_noise_scale`` (1; a calibration may set it, :mod:`.noise_fit`);
    ``wind_known``: none, for a constant wind that is given (the paper's conditions: start the
    observer at it, ``run(..., wind0=...)``, and the wind state stays there).
    ``linear_models``: a dict that holds (and receives) the linear model of each grid wind, so
    that designs of the same configuration on the same grid linearize once.
    ``states``: 0 the full model (108 states on the shipped database); ``n`` its reduction to
    ``n`` states on one basis for the whole grid, the structural and wind states kept and the
    hydrodynamic ones balanced-truncated (:mod:`.reduce_scheduled`): 32 fits a microcontroller
    with 256 kB of flash over the study's 18 points (``docs/embedded.md``).
    ``outputs``: the measured outputs, names of the linear model's (None: its default, the
    paper's rotor speed, surge and pitch); each has its measurement noise in ``tuning``
    (:meth:`ObserverTuning.measurement_std`).  A ``linear_models`` dict holds the models of
    other outputs under ``(wind, outputs)``.
    ``noise_schedule``: a noise model per wind instead of ``tuning``, ``wind_noise_scale`` and
    the preview's error (:func:`scheduled_noise`; empty: the one noise model).
    ``rotor_speed_lowpass_hz``: 0, or the corner of a second-order low-pass (damping
    ``rotor_speed_lowpass_damping``) on the measured rotor speed, modelled as two more states
    (:mod:`.lowpass`; the full observer only).  ``statistic_outputs``: the outputs ``d2`` is
    over (None: all), the marginal ``z_s^T (S_ss)^-1 z_s`` of the others' (:func:`_marginal_inverse`)."""
    outputs = _outputs(outputs, tuning)
    noise_schedule = check_schedule(noise_schedule)
    _ = [_outputs(outputs, t) for _, t, _, _ in noise_schedule]
    near_rated_scale = accel_scale if near_rated_scale is None else near_rated_scale
    winds = _checked_design(winds, schedule_filter_s, wind_noise_scale, states)
    measured = PAPER_OUTPUTS if outputs is None else outputs
    lp = lowpass_for(measured, rotor_speed_lowpass_hz, rotor_speed_lowpass_damping, dt)
    stat = _statistic_index(measured, statistic_outputs)
    if lp is not None and states:
        raise InputError("scheduled observer states", states, "0 with a rotor-speed low-pass")
    db = db if db is not None else database_for(config)
    ident = ident if ident is not None else identification_for(
        db, config.platform.identification_file)
    stacks = {k: [] for k in ("A", "B", "L", "S_inv", "x_op", "u_op", "y_op", "Acs", "Bcs",
                              "Gam")}
    models, points, lin = [], [], None
    for v in winds:
        if progress:
            progress(f"linearizing at {v:g} m/s")
        key = float(v) if outputs is None else (float(v), outputs)
        if linear_models is not None and key in linear_models:
            lin = linear_models[key]
        else:
            lin = (linearize(config, float(v), ident=ident, db=db) if outputs is None else
                   linearize(config, float(v), ident=ident, db=db, outputs=outputs))
            if linear_models is not None:
                linear_models[key] = lin
        noise = _noise_at(noise_schedule, float(v), tuning=tuning,
                          wind_noise_scale=wind_noise_scale,
                          preview_error_std_m=preview_error_std_m,
                          preview_error_scale=preview_error_scale)
        pt, wm, keep = _grid_point(config, lin, float(v), turbulence_class=turbulence_class,
                                   dt=dt, accel_scale=accel_scale,
                                   near_rated_scale=near_rated_scale,
                                   near_rated_until_m_s=near_rated_until_m_s,
                                   wind_known=wind_known, lp=lp, **noise)
        points.append(pt)
        models.append(wm)
    full_n = points[0]["Ad"].shape[0]
    basis = None
    if states and states < full_n:
        basis = common_basis(points, states, lin.blocks, [_kalman(pt, v)[0] for pt, v in
                                                          zip(points, winds)])
    elif states and states != full_n:
        raise InputError("scheduled observer states", states,
                         f"0 (the full {full_n}) or an integer in [{N_KEPT + 1}, {full_n}]")
    C = _stack_points(points, winds, basis, stat, stacks)
    names = tuple(lin.input_names[j] for j in keep)
    nl = {}
    if nonlinear:
        nl = _nonlinear_terms(config, db, ident, lin, basis, full_n, len(stat))
    else:
        for k in ("Acs", "Bcs", "Gam"):
            stacks.pop(k)
    return ScheduledObserver(winds=winds, C=C, input_names=names,
                             output_names=tuple(lin.output_names), dt=dt, delay_s=lin.delay_s,
                             schedule_filter_s=schedule_filter_s, wind_models=tuple(models),
                             turbulence_class=turbulence_class,
                             meta={"accel_scale": accel_scale, "near_rated_scale": near_rated_scale,
                                   "near_rated_until_m_s": near_rated_until_m_s,
                                   "tuning": tuning, "preview_error_std_m": preview_error_std_m,
                                   "preview_error_scale": preview_error_scale,
                                   "wind_noise_scale": wind_noise_scale,
                                   "noise_schedule": noise_schedule,
                                   "states": int(C.shape[1]), "nonlinear": bool(nonlinear),
                                   "full_states": int(full_n),
                                   **({} if basis is None else basis["meta"]),
                                   "wind_known": bool(wind_known),
                                   "rotor_speed_lowpass_hz": float(rotor_speed_lowpass_hz),
                                   "rotor_speed_lowpass_damping": float(
                                       rotor_speed_lowpass_damping),
                                   "statistic_outputs": statistic_outputs and tuple(
                                       statistic_outputs)},
                             lowpass=lp, **nl, **{k: np.array(v) for k, v in stacks.items()})
