r"""An observer that estimates the rotor-effective wind, scheduled over a wind grid.

**The wind as a state.**  The paper's observer takes the wind speed as an input.  A turbine
measures no rotor-effective wind, so here it is a state of the linear model: the wind input's
column of ``B`` becomes a column of ``A``, and the wind deviation ``v`` gets a shaping filter, a
first-order Gauss-Markov process ``v' = -v / tau + w`` whose variance and correlation time are
those of the rotor-averaged IEC Kaimal spectrum of the design class at that wind
(:func:`rews_wind_model`: ``sigma_R^2 = int S_R``, ``tau = S_R(0) / (4 sigma_R^2)``).  The rotor is
the anemometer: rotor speed, blade pitch and generator torque (and the platform's motion) tell the
Kalman filter what the wind did.  Inputs: blade pitch, generator torque, previewed elevation;
outputs: as the linear model's (rotor speed, surge, pitch).  Chosen by measurement over an
extended Kalman filter on the CasADi rotor: the linear wind state already tracks the class-B REWS
at 16 m/s with a correlation of 0.98 (error std 0.26-0.33 m/s) and whitened residuals whose
squared norm follows chi-square(3) to 1e-4 in its tail, at the cost of one matrix-vector product.

**Scheduling.**  One such model per wind speed of a grid (``winds``, 11-25 m/s by default:
rated and above, where the pitch loop and the platform change most), each with its own operating
point, Kalman gain and innovation covariance.  Between grid points everything is interpolated
linearly in the scheduling wind, which is the wind estimate filtered over ``schedule_filter_s``
(10 s: the scheduling must not follow the wave-frequency error of the estimate).  The state is
kept in absolute coordinates, ``x = x_op(v_s) + dx``, so that the scheduling can move without
jumps.  The identified radiation and excitation states are the same at every wind (the hydro
does not depend on it), so their coordinates agree across the grid and interpolation is sound.
A scheduling wind outside the grid is clipped to it and counted (``outside_envelope``): reported,
never silently extrapolated.

**Residuals.**  ``z = y - y_hat`` and ``d2 = z^T S(v_s)^-1 z`` with ``S = C P C^T + R`` the model's
innovation covariance at the scheduling wind: whitened by the model, not by a calibration, so the
same statistics hold over the whole envelope (:mod:`fowtfd.fd.cusum` runs on ``d2``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
from scipy.integrate import quad

from ..errors import FowtfdError, InputError
from . import DEFAULT_TUNING, ObserverTuning

__all__ = ["WindModel", "rews_wind_model", "ScheduledObserver", "design_scheduled_observer",
           "DEFAULT_WINDS"]

DEFAULT_WINDS = tuple(float(v) for v in range(11, 26))


@dataclass(frozen=True)
class WindModel:
    """First-order shaping filter of the REWS deviation: ``v' = -v / tau_s + w``."""

    sigma_m_s: float
    tau_s: float


def rews_wind_model(config, wind: float, turbulence_class: str = "B") -> WindModel:
    """Variance and correlation time of the REWS under IEC NTM ``turbulence_class`` at ``wind``,
    from the Kaimal spectrum and IEC coherence over the disc's quadrature points."""
    from ..models.inflow.turbulence import (TurbulenceSpec, length_scale, rews_theory,
                                            rotor_points)
    from ..models.inflow.wind import rotor_radius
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

    @property
    def n(self) -> int:
        return self.A.shape[1]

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

    def run(self, U: np.ndarray, Y: np.ndarray, wind0: float | None = None) -> dict:
        """Run over inputs ``U`` (N, 3: blade pitch, generator torque, previewed elevation) and
        measurements ``Y`` (N, p); start at the steady state of ``wind0`` (default: the middle
        of the grid).  Returns ``z``, ``d2``, ``wind_hat`` (the estimated REWS), ``wind_sched``
        (the scheduling wind), ``outside_envelope`` (samples clipped to the grid), ``x_hat``."""
        U, Y = np.asarray(U, float), np.asarray(Y, float)
        if U.shape[1] != len(self.input_names) or Y.shape[1] != len(self.output_names):
            raise InputError("observer inputs/outputs", (U.shape, Y.shape),
                             f"(N, {len(self.input_names)}) and (N, {len(self.output_names)})")
        N, p = len(U), len(self.output_names)
        v = float(np.median(self.winds) if wind0 is None else wind0)
        i, a, _ = self._at(v)
        x = (1 - a) * self.x_op[i] + a * self.x_op[i + 1]
        x[self.wind_state] = v
        vs, beta = v, self.dt / self.schedule_filter_s
        M = self.fused()
        z, d2 = np.zeros((N, p)), np.zeros(N)
        wind_hat, wind_sched = np.empty(N), np.empty(N)
        X = np.empty((N, self.n))
        outside = 0
        for k in range(N):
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
                z[k], d2[k] = zk, zk @ Si @ zk
                w = np.concatenate([dx, du, zk + self.C @ dx])
                dx = b * (M[i] @ w) + a * (M[i + 1] @ w)
            else:                  # prediction only; d2 is NaN there (a CUSUM holds)
                d2[k] = np.nan
                dx = b * (self.A[i] @ dx) + a * (self.A[i + 1] @ dx)
            x = xo + dx
            vs += beta * (x[self.wind_state] - vs)
        return {"z": z, "d2": d2, "wind_hat": wind_hat, "wind_sched": wind_sched,
                "outside_envelope": int(outside), "x_hat": X}


def _augment(lin, wm: WindModel, dt: float):
    """The wind-as-a-state model of ``lin``, discretized (ZOH): (Ad, Bd, C, keep)."""
    A, B, C = lin.A, lin.B, lin.C
    n = A.shape[0]
    iw = list(lin.input_names).index("wind_speed")
    keep = [j for j in range(B.shape[1]) if j != iw]
    Aa = np.zeros((n + 1, n + 1))
    Aa[:n, :n], Aa[:n, n], Aa[n, n] = A, B[:, iw], -1.0 / wm.tau_s
    Ba = np.vstack([B[:, keep], np.zeros((1, len(keep)))])
    M = np.zeros((n + 1 + len(keep),) * 2)
    M[:n + 1, :n + 1], M[:n + 1, n + 1:] = Aa * dt, Ba * dt
    E = scipy.linalg.expm(M)
    return E[:n + 1, :n + 1], E[:n + 1, n + 1:], np.hstack([C, np.zeros((C.shape[0], 1))]), keep


def design_scheduled_observer(config, winds=DEFAULT_WINDS, *, turbulence_class: str = "B",
                              dt: float = 0.1, tuning: ObserverTuning = DEFAULT_TUNING,
                              accel_scale: float = 3.0, near_rated_scale: float = 10.0,
                              near_rated_until_m_s: float = 13.0,
                              schedule_filter_s: float = 10.0,
                              preview_error_std_m: float = 0.0, preview_error_scale: float = 1.0,
                              ident=None, db=None, progress=None) -> ScheduledObserver:
    """Linearize at every wind of ``winds`` and design each point's wind-estimating Kalman
    predictor.  ``accel_scale`` multiplies the paper observer's process noise on the velocity
    states, which stands for what the linear models miss.  Chosen by measurement on class-B runs:
    at 16-24 m/s a scale of 3 whitens the residual best (normalised innovation squared 2.8-2.95
    for 3 outputs; 1 gave 3.5-4.2).  At 12 m/s, where the wind crosses rated and the rotor
    leaves the steady manifold the grid is built on, 3 let the CUSUM climb to 270-480 nats in
    some healthy runs (a finer grid near rated did not help); 10 holds it below 11 nats there.
    10 everywhere, though, lost the breaks of the slack lines 2 and 3 at 16 m/s.  So the grid
    points up to ``near_rated_until_m_s`` (13 m/s) use ``near_rated_scale`` (10), those from
    1 m/s above it ``accel_scale`` (3), linear in between: the detector is deliberately more
    cautious near rated.  The wind state's process noise is its shaping filter's,
    ``2 sigma_R^2 dt / tau``."""
    from ..identify import identification_for
    from ..linearize import linearize
    from ..models.hydro.database import database_for
    winds = np.asarray(sorted(float(w) for w in winds))
    if len(winds) < 2 or np.any(np.diff(winds) <= 0):
        raise InputError("scheduling winds", winds.tolist(), "at least two increasing speeds")
    if not 0 < schedule_filter_s <= 600:
        raise InputError("schedule_filter_s", schedule_filter_s, "(0, 600] s")
    db = db if db is not None else database_for(config)
    ident = ident if ident is not None else identification_for(db)
    stacks = {k: [] for k in ("A", "B", "L", "S_inv", "x_op", "u_op", "y_op")}
    models, C, lin = [], None, None
    for v in winds:
        if progress:
            progress(f"linearizing at {v:g} m/s")
        lin = linearize(config, float(v), ident=ident, db=db)
        wm = rews_wind_model(config, float(v), turbulence_class)
        Ad, Bd, C, keep = _augment(lin, wm, dt)
        n = Ad.shape[0]
        R = np.diag(tuning.measurement_std(lin.output_names) ** 2)
        q = np.full(n, tuning.state_floor)
        blend = min(max(float(v) - near_rated_until_m_s, 0.0), 1.0)
        scale = near_rated_scale + blend * (accel_scale - near_rated_scale)
        acc = np.concatenate([[tuning.rotor_accel_std],
                              np.asarray(tuning.platform_accel_std, float)]) * scale
        q[0:7] = (acc * dt) ** 2
        q[n - 1] = 2 * wm.sigma_m_s**2 * dt / wm.tau_s
        Q = np.diag(q)
        if preview_error_std_m > 0:          # the preview's error drives the excitation model
            b = Bd[:, -1:]
            Q = Q + preview_error_scale * preview_error_std_m**2 * (b @ b.T)
        try:
            P = scipy.linalg.solve_discrete_are(Ad.T, C.T, Q, R)
        except (np.linalg.LinAlgError, ValueError) as exc:
            raise FowtfdError(f"wind-estimating observer at {v:g} m/s: no stabilising Riccati "
                              f"solution ({exc})") from None
        S = C @ P @ C.T + R
        L = Ad @ P @ C.T @ np.linalg.inv(S)
        rho = float(np.max(np.abs(np.linalg.eigvals(Ad - L @ C))))
        if not rho < 1:
            raise FowtfdError(f"wind-estimating observer at {v:g} m/s unstable (rho {rho:.6f})")
        for key, val in (("A", Ad), ("B", Bd), ("L", L), ("S_inv", np.linalg.inv(S)),
                         ("x_op", np.append(lin.x_op, v)), ("u_op", lin.u_op[keep]),
                         ("y_op", lin.y_op)):
            stacks[key].append(val)
        models.append(wm)
    names = tuple(lin.input_names[j] for j in keep)
    return ScheduledObserver(winds=winds, C=C, input_names=names,
                             output_names=tuple(lin.output_names), dt=dt, delay_s=lin.delay_s,
                             schedule_filter_s=schedule_filter_s, wind_models=tuple(models),
                             turbulence_class=turbulence_class,
                             meta={"accel_scale": accel_scale, "near_rated_scale": near_rated_scale,
                                   "near_rated_until_m_s": near_rated_until_m_s,
                                   "states": int(C.shape[1])},
                             **{k: np.array(v) for k, v in stacks.items()})
