"""Steady state of the whole FOWT at a mean wind speed: rotor operating point and platform offset.

The rotor's operating point (speed, pitch, generator torque) comes from
:mod:`.rotor.operating` (at rest the hub-relative wind is the free wind, so the two are the same
problem).  The platform's mean pose then solves ``G^T F(xi) = 0``: thrust, drivetrain reaction,
mooring (the implicit catenary), gravity and buoyancy in balance, with zero velocities.  It is
solved by Newton's method on the model's exact Jacobian (CasADi), with the step limited to 20 m and
0.05 rad so that the soft mooring's large surge offset (tens of metres) is reached from the
neutral pose without overshooting onto the taut branch.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..errors import ConvergenceError
from .fowt import DOFS, POSE, RATES, FowtModel
from .rotor.controller import controller_steady_state
from .rotor.operating import operating_point, rotor_model
from .rotor.yaw import YAW_STATES, nacelle_yaw_rad, yaw_error, yaw_steady_state

__all__ = ["SteadyState", "steady_state"]

#: the largest Newton step of a blade mode's coordinate (its tip deflection) [m]: surge's 20 m
#: (module docstring).  The blades' statics are nearly linear in their coordinates; the old
#: 1 m (the tower's) scaled every DOF's step down with it, 237 Newton steps over 4-25 m/s
#: instead of 112 on the imported IEA 15 MW (benchmarks/bench_linearize_flexible.py)
BLADE_STEP_M = 20.0
#: the residual [m/s^2] below which the next Newton iterate is checked on its residual alone
_NEAR_ROOT = 1e-6


@dataclass(frozen=True)
class SteadyState:
    wind_speed_m_s: float
    x: np.ndarray            # the model's state (closed loop: controller states included)
    u: np.ndarray            # the model's input (open loop: pitch, wind, torque; closed: wind)
    u_open: np.ndarray       # [blade pitch, wind, generator torque (hss)] in either case
    y: np.ndarray
    p: np.ndarray
    residual: float          # max |xdot| left (m/s^2, rad/s^2 scale)
    iterations: int

    def pose(self) -> np.ndarray:
        return self.x[POSE]

    def to_dict(self, model: FowtModel) -> dict:
        out = {"wind_speed_m_s": self.wind_speed_m_s,
               "rotor_speed_rpm": float(self.x[0] * 30 / np.pi),
               "blade_pitch_deg": float(np.degrees(self.u_open[0])),
               "generator_torque_Nm": float(self.u_open[2])}
        for k, d in enumerate(DOFS):
            v = self.x[POSE.start + k]
            out[f"{d}_{'m' if k < 3 else 'deg'}"] = float(v if k < 3 else np.degrees(v))
        n = model.n_fault // 2
        out["fairlead_tension_N"] = [float(self.y[7 + i]) for i in range(n)]
        out["residual"] = self.residual
        return out


def _residual_function(model: FowtModel, jacobian: bool = True) -> ca.Function:
    """Platform accelerations at rest and their Jacobian w.r.t. the pose (built once per model);
    ``jacobian=False``: the accelerations alone (the same graph without its derivative, so the
    same numbers bit for bit, at a seventh to a tenth of the cost)."""
    key = "steady_residual" if jacobian else "steady_residual_only"
    if key not in model.cache:
        nt, ns = model.n_modal, model.n_structural
        xs, fixed = ca.MX.sym("pose", 6 + nt), ca.MX.sym("x", model.nx)
        u = ca.MX.sym("u", len(model.input_names))
        p = ca.MX.sym("p", model.n_fault)
        if nt == 0:
            xfull = ca.vertcat(fixed[:7], xs, fixed[13:])
            r = model.f(xfull, u, ca.DM.zeros(12), p)[0][1:7]
        else:           # the pose and the tower's (and blades') static deflection
            xfull = ca.vertcat(fixed[:POSE.start], xs[:6], fixed[model.modal_rates], xs[6:],
                               fixed[ns:])
            xd = model.f(xfull, u, ca.DM.zeros(12), p)[0]
            r = ca.vertcat(xd[RATES], xd[model.modal_rates])
        model.cache[key] = ca.Function(key, [xs, fixed, u, p],
                                       [r, ca.jacobian(r, xs)] if jacobian else [r])
    return model.cache[key]


def steady_state(model: FowtModel, wind_m_s: float | None, p: np.ndarray | None = None,
                 max_iter: int = 60, tol: float = 1e-9, rotor=None,
                 rotor_wind: float | None = None) -> SteadyState:
    """Steady state of ``model`` at mean wind ``wind_m_s`` (``None``: parked, no wind, which needs a
    model built with ``aerodynamics=False``) and fault vector ``p`` (default intact).

    ``rotor``: ``(rotor speed [rad/s], blade pitch [rad], generator torque [N m, hss])`` held
    instead of the controller's operating point (open loop only): the platform's pose is solved
    at that rotor state, whose own torque balance is left as it is (to linearize at another
    model's operating point, e.g. OpenFAST's open-loop linearization).

    ``rotor_wind``: the wind the rotor's operating point is taken at (default ``wind_m_s``); with
    ``[yaw]`` on it is the wind normal to the disc, ``U cos(gamma)`` at the solved pose, found by
    fixed-point iteration on ``gamma`` (:mod:`.rotor.yaw`)."""
    cfg = model.config
    if rotor_wind is None and cfg.yaw.on and wind_m_s is not None and rotor is None:
        u_n = float(wind_m_s)
        for _ in range(30):
            s = steady_state(model, wind_m_s, p, max_iter, tol, rotor_wind=u_n)
            psi = s.x[-2] if model.state_names[-2:] == YAW_STATES else nacelle_yaw_rad(cfg)
            new = float(wind_m_s) * math.cos(float(yaw_error(cfg, ca.DM(s.x[POSE]), psi)))
            if abs(new - u_n) < 1e-10 * float(wind_m_s):
                return s
            u_n = new
        raise ConvergenceError(f"the yawed rotor's normal wind at {wind_m_s} m/s did not settle")
    n = model.n_fault // 2
    p = np.concatenate([np.ones(n), np.zeros(n)]) if p is None else np.asarray(p, float)
    if rotor is not None and (wind_m_s is None or model.closed_loop):
        raise ConvergenceError("a held rotor operating point needs the open-loop model in wind")
    if wind_m_s is None:
        omega, pitch, q_hss, wind = 0.0, 0.0, 0.0, 0.0
    elif rotor is not None:
        (omega, pitch, q_hss), wind = (float(v) for v in rotor), float(wind_m_s)
    else:
        op = operating_point(cfg, wind_m_s if rotor_wind is None else rotor_wind)
        omega, pitch, wind = op.rotor_speed_rad_s, op.blade_pitch_rad, op.wind_speed_m_s
        wind = wind if rotor_wind is None else float(wind_m_s)
        q_hss = op.generator_torque_Nm
    x = np.zeros(model.nx)
    x[0] = omega
    yaw_ctrl = model.closed_loop and model.state_names[-len(YAW_STATES):] == YAW_STATES
    if model.closed_loop:
        if wind_m_s is None:
            raise ConvergenceError("a parked steady state needs the open-loop model")
        d = rotor_model(cfg).design
        xc = controller_steady_state(d, omega, pitch, q_hss * d.gearbox_ratio, wind)
        x[model.n_structural:model.n_structural + len(xc)] = xc
        if yaw_ctrl:            # the nacelle at its configured yaw (fixed while solving)
            x[-2:] = yaw_steady_state(cfg, np.zeros(6))
        u = np.array([wind])
    else:
        u = np.array([pitch, wind, q_hss])
    fun, check = _residual_function(model), _residual_function(model, jacobian=False)
    fixed, uu, pp = ca.DM(x), ca.DM(u), ca.DM(p)
    pose = np.zeros(6 + model.n_modal)          # the pose, then the modal deflections
    limit = np.array([20.0, 20.0, 5.0, 0.05, 0.05, 0.05] + [1.0] * model.n_tower
                     + [BLADE_STEP_M] * model.n_blade)
    res = np.inf
    for it in range(1, max_iter + 1):
        # near the root (Newton's quadratic convergence: the next residual likely below the
        # tolerance) the residual alone first; its Jacobian only if another step is needed
        J = None
        if res < _NEAR_ROOT:
            rv = np.asarray(check(pose, fixed, uu, pp)).ravel()
        else:
            rv, J = (np.asarray(v) for v in fun(pose, fixed, uu, pp))
            rv = rv.ravel()
        res = float(np.max(np.abs(rv)))
        if not np.isfinite(res):
            break
        if res < tol:
            break
        if J is None:
            J = np.asarray(fun(pose, fixed, uu, pp)[1])
        step = -np.linalg.solve(J, rv)
        scale = float(np.max(np.abs(step) / limit))
        pose = pose + (step / scale if scale > 1 else step)
    if not res < tol:
        names = DOFS + model.state_names[model.modal_positions]
        worst = names[int(np.nanargmax(np.abs(rv)))] if np.isfinite(res) else "(non-finite)"
        raise ConvergenceError(f"platform equilibrium at wind {wind_m_s} m/s did not converge: "
                               f"max |acceleration| {res:.3g} left in {worst} after {it} "
                               f"Newton steps")
    x[POSE] = pose[:6]
    x[model.modal_positions] = pose[6:]
    if yaw_ctrl:                            # the yaw error's filter at rest on the pose's error
        x[-2:] = yaw_steady_state(cfg, x[POSE])
    xd, y = (np.asarray(v).ravel() for v in model.f(x, u, np.zeros(12), p))
    return SteadyState(wind_speed_m_s=float(wind), x=x, u=u,
                       u_open=np.array([pitch, wind, q_hss]), y=y, p=p,
                       residual=float(np.max(np.abs(xd))), iterations=it)
