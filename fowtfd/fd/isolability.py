r"""Which mooring fault is which: fault signatures from the model and a distinguishability table.

**The fault as an input.**  The model carries the faults as parameters
``p = [intact_1..n, anchor_shift_1..n]`` (:mod:`fowtfd.models.mooring.faults`).  At the steady
operating point of a mean wind, a fault ``h`` (line ``i`` parted at the fairlead, or its anchor
dragged ``theta`` m towards the platform) changes, exactly (the implicit catenary through CasADi):

* the mooring's generalized load on the platform, ``dF_h(theta) = F(pose_op, p_h) - F(pose_op, p_0)``
  (6: force at, and moment about, the reference point, inertial axes, the coordinates in which the
  wave load enters the model, so that its input matrix ``B_F = df/dF_wave`` carries it);
* the outputs that depend on ``p`` directly (the fairlead tensions): ``dy_h(theta)``.

``g_h(theta) = [dF; dy]`` is the fault's input to the wave-excited linear model
(:mod:`fowtfd.linearize`) from the onset on: ``x' = A x + B u + B_F dF``, ``y = C x + dy``.  Its
derivative ``dg/dtheta`` is exact (CasADi); a drag of a line that has gone slack (``H = 0``) changes
nothing more: ``dg/dtheta = 0`` from there on.

**Signatures.**  *Steady*: the output shift the linear model settles to,
``y_ss = -C A^-1 B_F dF + dy``.  *Transient*: what the Kalman observer's innovation
``z = y - y_hat`` (the residual the detector and the isolator see) does after the onset.  With the
observer ``x_hat+ = A_d x_hat + B_d u + L z`` and the plant ``x+ = A_d x + B_d u + B_Fd dF``, the
error ``e = x - x_hat`` obeys ``e+ = (A_d - L C) e + B_Fd dF - L dy``, ``z = C e + dy``: the
innovation's response to a step of each of the ``6 + p`` fault inputs, ``Phi(m)`` (``m`` samples
after the onset), is one run of that recursion, and ``z_fault(k) = Phi(k - k0) g_h(theta)``.

**Distinguishability.**  Over a window of ``N`` samples after the onset, whitened by the residual
covariance ``Sigma`` (``gamma`` times, see below), the signature of ``h`` is the vector
``s_h = [Sigma^-1/2 Phi(m) g_h]_m``.  For a true fault ``a`` and a competitor ``b`` (another line
or kind; its own size fitted, ``min_theta_b``):

* ``d_ab = min ||s_a - s_b(theta_b)||``: for two Gaussian hypotheses this separation gives an error
  probability ``Phi_N(-d/2)``; the criterion ``d >= d_min = 4.65`` is an error below 1 %;
* ``rel_ab = d_ab / ||s_a||``: the part of the fault's signature the competitor cannot explain.
  The linear model is not the plant: ``rel`` of the plant's own fault response against the
  linear model's signature is 0.01-0.03 for lines 2 and 3 and up to 0.31 for line 1 over 60 s
  (12, 16, 20 m/s, ``docs/isolation.md``); a difference below ``eps = 0.3`` of the signature is
  not trusted, whatever the noise.

A pair is **distinguishable** if ``d >= d_min`` and ``rel >= eps``; a fault is **detectable** if
``||s_a|| >= d_min``.  ``gamma`` is the residual's colour: healthy plant residuals are not white,
and the variance of their projection on a signature over the window is ``gamma`` times the white
value (:func:`fowtfd.fd.isolation.calibrate`); ``gamma = 1`` is the white-noise idealisation.
The isolator (:mod:`fowtfd.fd.isolation`) applies the same two criteria to the data.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
import scipy.linalg

from ..config import Config, load_config
from ..errors import InputError
from ..identify import identification_for
from ..linearize import linearize
from ..models.fowt import DOFS, fowt_model
from ..models.hydro.database import database_for
from ..models.steady import steady_state
from ..observer import design_observer
from ..linearize.noise import ObserverTuning

__all__ = ["SENSOR_SETS", "HYPOTHESES", "FaultModel", "fault_model", "innovation_responses",
           "static_shift", "pose_error_responses", "isolability_table", "D_MIN", "EPS_MODEL"]

#: the measurement sets: the paper's three, GNSS + IMU (with the turbine's rotor speed), + load cells
SENSOR_SETS = {"paper": ("rotor_speed", "surge", "pitch"),
               "platform6": ("rotor_speed",) + DOFS,
               "platform6+tension": ("rotor_speed",) + DOFS + tuple(
                   f"fairlead_tension_{i}" for i in (1, 2, 3))}
D_MIN = 4.65        # Phi(-d/2) = 0.0100: two Gaussian hypotheses told apart with < 1 % error
EPS_MODEL = 0.3     # the relative signature difference below which the model cannot be trusted
KINDS = ("fairlead", "anchor")
HYPOTHESES = tuple((line, kind) for line in (1, 2, 3) for kind in KINDS)


def hypothesis_name(line: int, kind: str) -> str:
    return f"{line}:{kind}"


def sensor_stds(config: Config, outputs) -> np.ndarray:
    """Standard deviation of each measured channel from ``[sensors]`` (SI units)."""
    s = config.sensors
    deg = math.radians
    table = {"rotor_speed": s.rotor_speed_std_rad_s, "surge": s.gnss_horizontal_std_m,
             "sway": s.gnss_horizontal_std_m, "heave": s.gnss_vertical_std_m,
             "roll": deg(s.imu_roll_pitch_std_deg), "pitch": deg(s.imu_roll_pitch_std_deg),
             "yaw": deg(s.gnss_yaw_std_deg)}
    out = []
    for o in outputs:
        if o.startswith("fairlead_tension_"):
            out.append(s.tension_std_N)
        elif o in table:
            out.append(table[o])
        else:
            raise InputError("measured outputs", o, f"among {sorted(table)} or fairlead_tension_i")
    return np.array(out, float)


@dataclass(frozen=True)
class SensorTuning(ObserverTuning):
    """The paper observer's tuning with the measurement noise of any channel (``stds``)."""

    stds: tuple = ()

    def measurement_std(self, outputs) -> np.ndarray:
        d = dict(self.stds)
        try:
            return np.array([d[o] for o in outputs], float)
        except KeyError as exc:
            raise InputError("observer outputs", list(outputs), f"among {sorted(d)}") from exc


@dataclass(frozen=True)
class FaultModel:
    """The linear model, the isolation observer and the faults as inputs at one wind speed."""

    config: Config
    wind_speed_m_s: float
    sensors: str
    outputs: tuple
    lin: object                       # LinearModel with ``outputs``
    obs: object                       # Observer (paper tuning, [sensors] noise)
    B_F: np.ndarray                   # (n, 6) continuous input matrix of a generalized load
    B_Fd: np.ndarray                  # (n, 6) its zero-order-hold discretization
    S: np.ndarray                     # (p, p) the observer's innovation covariance (model)
    pose_op: np.ndarray
    n_lines: int
    delta: ca.Function                # p_fault -> g = [dF (6); dy (p)]
    mooring: ca.Function              # (pose, p) -> (force, tensions, dforce/dpose), exact
    p0: np.ndarray                    # the intact fault vector
    cache: dict = field(default_factory=dict, compare=False, repr=False)

    @property
    def dt(self) -> float:
        return self.obs.dt

    @property
    def q(self) -> int:
        return 6 + len(self.outputs)

    def p_vector(self, line: int, kind: str, theta: float = 0.0) -> np.ndarray:
        if not (isinstance(line, (int, np.integer)) and 1 <= line <= self.n_lines):
            raise InputError("fault line", line, f"1..{self.n_lines}")
        if kind not in KINDS:
            raise InputError("fault kind", kind, "'fairlead' or 'anchor'")
        p = np.concatenate([np.ones(self.n_lines), np.zeros(self.n_lines)])
        if kind == "fairlead":
            p[line - 1] = 0.0
        else:
            p[self.n_lines + line - 1] = float(theta)
        return p

    def g(self, line: int, kind: str, theta: float = 0.0) -> np.ndarray:
        """The fault input ``[dF (6); dy (p)]`` (exact, nonlinear in ``theta``)."""
        return np.asarray(self.delta(self.p_vector(line, kind, theta))).ravel()

    def g_grid(self, line: int, thetas) -> np.ndarray:
        """``g`` of an anchor drag of ``line`` at each of ``thetas`` (T, q), one mapped call."""
        thetas = np.asarray(thetas, float)
        P = np.stack([self.p_vector(line, "anchor", t) for t in thetas], axis=1)
        key = ("map", P.shape[1])
        if key not in self.cache:
            self.cache[key] = self.delta.map(P.shape[1])
        return np.asarray(self.cache[key](P)).T

    def dg_dtheta(self, line: int, theta: float) -> np.ndarray:
        """Exact ``d g / d theta`` of an anchor drag (CasADi)."""
        if "jac" not in self.cache:
            p = ca.MX.sym("p", 2 * self.n_lines)
            self.cache["jac"] = ca.Function("dg_dp", [p], [ca.jacobian(self.delta(p), p)])
        J = np.asarray(self.cache["jac"](self.p_vector(line, "anchor", theta)))
        return J[:, self.n_lines + line - 1]


def fault_model(config: Config | None = None, wind_speed: float = 16.0, *,
                sensors: str = "platform6", ident=None, db=None) -> FaultModel:
    """Linearize at ``wind_speed`` with the outputs of ``sensors`` and build the fault inputs."""
    if sensors not in SENSOR_SETS:
        raise InputError("--sensors", sensors, f"one of {', '.join(SENSOR_SETS)}")
    config = config if config is not None else load_config()
    if config.mooring.n_lines != 3:
        raise InputError("mooring lines", config.mooring.n_lines, "3 (the hypotheses' lines)")
    db = db if db is not None else database_for(config)
    ident = ident if ident is not None else identification_for(
        db, config.platform.identification_file)
    outputs = SENSOR_SETS[sensors]
    lin = linearize(config, wind_speed, ident=ident, db=db, outputs=outputs)
    tuning = SensorTuning(stds=tuple(zip(outputs, sensor_stds(config, outputs))))
    dt = config.plant.output_step_s
    obs = design_observer(lin, dt=dt, tuning=tuning)
    model = fowt_model(config, db=db,
                       added_mass_inf_correction=ident.radiation.added_mass_inf_correction)
    st = steady_state(model, wind_speed)
    n = model.n_fault // 2
    # B_F = d f / d F_wave: a generalized load enters where the wave load does
    x, u, d = ca.MX.sym("x", model.nx), ca.MX.sym("u", len(model.input_names)), ca.MX.sym("d", 12)
    pp = ca.MX.sym("p", model.n_fault)
    xdot, y = model.f(x, u, d, pp)
    Bd = np.asarray(ca.Function("bf", [x, u, d, pp], [ca.jacobian(xdot, d)])(
        st.x, st.u, np.zeros(12), st.p))[:, 0:6]
    B_F = np.zeros((lin.n_states, 6))
    B_F[:model.nx] = Bd
    _, B_Fd = dataclasses.replace(lin, B=B_F).discretize(dt)
    # g(p) = [mooring load change at the operating pose; change of the outputs at that state]
    p0 = ca.DM(st.p)
    f_moor = model.mooring(st.pose(), pp)[0] - model.mooring(st.pose(), p0)[0]
    idx = [model.output_index(o) for o in outputs]
    ysel = ca.vertcat(*[y[i] for i in idx])
    fy = ca.Function("y", [x, u, d, pp], [ysel])
    dy = fy(st.x, st.u, ca.DM.zeros(12), pp) - fy(st.x, st.u, ca.DM.zeros(12), p0)
    delta = ca.Function("fault_input", [pp], [ca.vertcat(f_moor, dy)], ["p"], ["g"])
    # the innovation covariance of the steady-state Kalman predictor: S = C P C^T + R, with P
    # from the observer's own Riccati solution (same Q and R as design_observer)
    S = _innovation_covariance(obs, tuning)
    return FaultModel(config=config, wind_speed_m_s=float(wind_speed), sensors=sensors,
                      outputs=outputs, lin=lin, obs=obs, B_F=B_F, B_Fd=np.asarray(B_Fd), S=S,
                      pose_op=st.pose().copy(), n_lines=n, delta=delta,
                      mooring=model.mooring, p0=np.asarray(st.p, float).copy())


def _innovation_covariance(obs, tuning: ObserverTuning) -> np.ndarray:
    n, dt = obs.n, obs.dt
    R = np.diag(tuning.measurement_std(obs.output_names) ** 2)
    q = np.full(n, tuning.state_floor)
    acc = np.concatenate([[tuning.rotor_accel_std], np.asarray(tuning.platform_accel_std, float)])
    q[0:7] = (acc * dt) ** 2
    P = scipy.linalg.solve_discrete_are(obs.A.T, obs.C.T, np.diag(q), R)
    S = obs.C @ P @ obs.C.T + R
    return 0.5 * (S + S.T)


def innovation_responses(fm: FaultModel, n_steps: int) -> np.ndarray:
    """``Phi`` (n_steps, p, q): the innovation ``m`` samples after a unit step of each fault input
    (6 generalized loads, then ``p`` direct output changes) starting at ``m = 0``."""
    key = ("phi", int(n_steps))
    if key in fm.cache:
        return fm.cache[key]
    for k in [k for k in fm.cache if isinstance(k, tuple) and k[0] == "phi" and k[1] >= n_steps]:
        fm.cache[("pose_error", int(n_steps))] = fm.cache[("pose_error", k[1])][:n_steps]
        return fm.cache[k][:n_steps]
    obs = fm.obs
    p, q = obs.C.shape[0], fm.q
    Acl = obs.A - obs.L @ obs.C
    G = np.hstack([fm.B_Fd, -obs.L])                      # e+ = Acl e + G g
    Dz = np.hstack([np.zeros((p, 6)), np.eye(p)])         # z = C e + Dz g
    E = np.zeros((obs.n, q))
    Phi = np.empty((n_steps, p, q))
    Gam = np.empty((n_steps, 6, q))
    for m in range(n_steps):
        Phi[m] = obs.C @ E + Dz
        Gam[m] = E[7:13]
        E = Acl @ E + G
    fm.cache[key] = Phi
    fm.cache[("pose_error", int(n_steps))] = Gam
    return Phi


def pose_error_responses(fm: FaultModel, n_steps: int) -> np.ndarray:
    """(n_steps, 6, q): the pose part of the state error ``x - x_hat`` after a unit step of each
    fault input (what the observer's pose estimate misses of the fault's motion)."""
    key = ("pose_error", int(n_steps))
    if key not in fm.cache:
        fm.cache.pop(("phi", int(n_steps)), None)
        innovation_responses(fm, n_steps)
    return fm.cache[key]


def static_shift(fm: FaultModel, g: np.ndarray) -> np.ndarray:
    """The outputs' steady change ``-C A^-1 B_F dF + dy`` of the linear model."""
    lin = fm.lin
    return -lin.C @ np.linalg.solve(lin.A, fm.B_F @ g[:6]) + g[6:]


def _whitener(sigma: np.ndarray) -> np.ndarray:
    """``W`` with ``W Sigma W^T = I``: ``R^-1/2 D^-1`` of the correlation ``R`` and the standard
    deviations ``D`` (channels in N next to channels in rad would leave the covariance's own
    eigenvalues no digits)."""
    sigma = 0.5 * (sigma + sigma.T)
    sd = np.sqrt(np.diag(sigma))
    if not np.all(sd > 0):
        raise InputError("residual covariance", "not positive definite", "a covariance matrix")
    w, V = np.linalg.eigh(sigma / np.outer(sd, sd))
    if not np.all(w > 0):
        raise InputError("residual covariance", "not positive definite", "a covariance matrix")
    return ((V / np.sqrt(w)) @ V.T) / sd[None, :]


def signature(fm: FaultModel, g: np.ndarray, n_steps: int, sigma=None) -> np.ndarray:
    """The whitened innovation signature (n_steps * p,) of fault input ``g``."""
    W = _whitener(fm.S if sigma is None else sigma)
    return np.einsum("ij,mjq,q->mi", W, innovation_responses(fm, n_steps), g).ravel()


def _competitor_distance(fm, s_a, line_b, kind_b, Phi, thetas):
    """min over theta_b of ||s_a - s_b(theta_b)|| and the theta_b (None for a break);
    ``Phi`` the whitened stacked responses (N p, q)."""
    if kind_b == "fairlead":
        return float(np.linalg.norm(s_a - Phi @ fm.g(line_b, kind_b))), None
    key = ("table_grid", line_b, len(thetas), float(thetas[-1]))
    if key not in fm.cache:
        fm.cache[key] = fm.g_grid(line_b, thetas)
    S_b = fm.cache[key] @ Phi.T                           # (T, N p)
    dist = np.linalg.norm(S_b - s_a[None], axis=1)
    k = int(np.argmin(dist))
    return float(dist[k]), float(thetas[k])


def isolability_table(fm: FaultModel, *, window_s: float = 60.0,
                      drags=(50.0, 100.0, 150.0, 250.0), sigma: np.ndarray | None = None,
                      gamma: float = 1.0, d_min: float = D_MIN, eps: float = EPS_MODEL) -> dict:
    """Every fault (lines x {fairlead, anchor at each of ``drags``}) against every competitor.

    ``sigma``: the residual covariance (default the observer's model innovation covariance
    ``S``); ``gamma``: its colour factor (module docstring).  Returns a JSON-ready dict: per
    fault its signature size, steady shift, detectability, and per competitor ``d``, ``rel``,
    the competitor's fitted size and the verdict, and ``peak_sample_distance``: the largest
    one-sample Mahalanobis distance of the fault's own innovation, what a per-sample detector
    (the paper's) compares with its threshold, where the window's ``signature_norm`` is what a
    matched filter over the window collects."""
    if not (math.isfinite(window_s) and 0 < window_s <= 1200):
        raise InputError("window", window_s, "(0, 1200] s")
    if not (math.isfinite(gamma) and gamma >= 1e-6):
        raise InputError("gamma", gamma, "a positive colour factor (1: white residuals)")
    n_steps = int(round(window_s / fm.dt))
    W0 = _whitener(fm.S if sigma is None else sigma)
    Phi_m = np.einsum("ij,mjq->miq", W0, innovation_responses(fm, n_steps))     # per sample
    Phi = Phi_m.reshape(-1, fm.q) / math.sqrt(gamma)
    thetas = np.arange(0.0, 401.0, 2.0)
    faults = []
    for line in range(1, fm.n_lines + 1):
        faults.append((line, "fairlead", None))
        faults.extend((line, "anchor", float(t)) for t in drags)
    rows = []
    for line, kind, theta in faults:
        g = fm.g(line, kind, theta or 0.0)
        s_a = Phi @ g
        size = float(np.linalg.norm(s_a))
        comp = []
        for lb, kb in HYPOTHESES:
            if (lb, kb) == (line, kind):
                continue
            d, th_b = _competitor_distance(fm, s_a, lb, kb, Phi, thetas)
            rel = d / size if size > 0 else 0.0
            comp.append({"fault": hypothesis_name(lb, kb), "d": d, "rel": rel,
                         "fitted_theta_m": th_b,
                         "distinguishable": bool(d >= d_min and rel >= eps)})
        slack = kind == "anchor" and float(np.linalg.norm(fm.dg_dtheta(line, theta)[:6])) == 0.0
        y_ss = static_shift(fm, g)
        rows.append({"line": line, "kind": kind, "theta_m": theta,
                     "signature_norm": size, "detectable": bool(size >= d_min),
                     # what a per-sample detector sees: the largest Mahalanobis distance of
                     # the fault's own innovation in one sample (noise-free)
                     "peak_sample_distance": float(np.max(np.linalg.norm(Phi_m @ g, axis=1))),
                     "slack_at_theta": bool(slack),
                     "size_identifiable": bool(kind == "anchor" and not slack and size >= d_min),
                     "steady_shift": dict(zip(fm.outputs, y_ss.tolist())),
                     "load_change": g[:6].tolist(),
                     "competitors": comp,
                     "distinguishable": bool(size >= d_min and all(c["distinguishable"]
                                                                   for c in comp)),
                     "nearest": min(comp, key=lambda c: c["d"])["fault"]})
    return {"wind_speed_m_s": fm.wind_speed_m_s, "sensors": fm.sensors,
            "outputs": list(fm.outputs), "window_s": window_s, "gamma": gamma,
            "sigma_source": "model innovation covariance" if sigma is None else "calibrated",
            "criterion": {"d_min": d_min, "eps": eps,
                          "rule": "distinguishable if d >= d_min (error < 1 % between two "
                                  "Gaussian hypotheses) and rel >= eps (beyond the model's "
                                  "error); detectable if ||s|| >= d_min"},
            "faults": rows,
            "mirror_2_3": mirror_check(fm)}


def mirror_check(fm: FaultModel) -> dict:
    """Lines 2 and 3 broken: the steady output shifts side by side (the mirror in surge/pitch,
    the sign change in sway/roll/yaw)."""
    a, b = static_shift(fm, fm.g(2, "fairlead")), static_shift(fm, fm.g(3, "fairlead"))
    return {o: [float(x), float(y)] for o, x, y in zip(fm.outputs, a, b)}
