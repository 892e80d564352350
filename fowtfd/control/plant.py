r"""The linear models the tuning works on: the plant open loop at every wind, fowtfd's controller
linearized about the same operating point, and their closed loop, all exact (CasADi).

* The plant: :func:`fowtfd.linearize.linearize` with ``closed_loop=False`` (inputs blade pitch,
  wind, generator torque on the high-speed shaft, the wave preview), structural, radiation and
  excitation states; the rotor-speed row ``A[0, 0]``, ``B[0, pitch]``, ``B[0, torque]`` is the
  first-order rotor model of the pitch and torque designs (:mod:`.pitch`, :mod:`.torque`).
* The controller: :func:`fowtfd.models.rotor.controller.controller_ode` of a
  :class:`~fowtfd.models.rotor.controller.ControllerDesign` (its gains replaced by the tuned
  ones), differentiated by CasADi at its steady state
  (:func:`~fowtfd.models.rotor.controller.controller_steady_state`): ``x_c' = A_c x_c + B_c m``,
  ``[pitch, Q_hss] = C_c x_c + D_c m`` with the measurements ``m = [Omega, U, theta_p']`` (rotor
  speed, the free wind the minimum-pitch schedule reads, the platform pitch rate the floating
  feedback reads, or with ``floating_feedback_signal = "translational"`` the nacelle's fore-aft
  velocity, :attr:`OperatingModel.floating_row`: :func:`fowtfd.models.fowt._build`'s wiring).
* The closed loop, ``m = S x + e_U U``:

  .. math:: A_{cl} = \begin{bmatrix} A + B_{pq} D_c S & B_{pq} C_c\\ B_c S & A_c\end{bmatrix}

  the same matrix as ``linearize(closed_loop=True)`` of a configuration holding the same gains
  (up to the order of the states; tests/test_tune.py checks the eigenvalues agree).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..config import Config
from ..linearize import LinearModel, linearize
from ..models.fowt import CONTROLLER_STATES, N_RIGID, POSE, RATES, fowt_model
from ..models.nacelle import floating_measurement
from ..models.rotor.controller import (
    ControllerDesign,
    controller_ode,
    controller_steady_state,
    n_states,
    optional_states,
)
from ..models.rotor.operating import operating_points, rotor_model
from ..models.tower import flexible_turbine

__all__ = [
    "PITCH_RATE_STATE",
    "OperatingModel",
    "closed_loop",
    "controller_linear",
    "design_of",
    "operating_models",
]

#: index of the platform pitch rate among the structural states (``[Omega, xi'(6), xi(6)]``)
PITCH_RATE_STATE = 5
#: index of the platform pitch angle
PITCH_STATE = 11


@dataclass(frozen=True)
class OperatingModel:
    """The open-loop linear plant at one wind with its steady operating point."""

    wind_m_s: float
    region: int                   # 1 minimum speed, 2 below rated, 3 pitch-regulated
    omega_rad_s: float
    pitch_rad: float
    torque_hss_Nm: float
    lin: LinearModel
    #: the translational floating feedback's measurement row ``d v_fa / d x`` (``None`` for the
    #: rotational one, whose row is the platform pitch rate's unit vector)
    floating_row: np.ndarray | None = None

    @property
    def A_rotor(self) -> float:
        """``d Omega' / d Omega`` [1/s] (aerodynamic; the generator torque is an input)."""
        return float(self.lin.A[0, 0])

    @property
    def B_pitch(self) -> float:
        """``d Omega' / d theta`` [1/s^2]."""
        return float(self.lin.B[0, 0])

    @property
    def B_torque(self) -> float:
        """``d Omega' / d Q_hss`` [1/(s^2 N m)] (``-N_g / J``)."""
        return float(self.lin.B[0, 2])


def _drag_winds(winds: np.ndarray, points: int) -> np.ndarray:
    """``points`` winds of ``winds`` evenly spread, the ends included (all of them with 0)."""
    if points <= 0 or points >= len(winds):
        return winds
    return winds[np.unique(np.round(np.linspace(0, len(winds) - 1, points)).astype(int))]


def operating_models(config: Config, winds, *, ident=None, db=None,
                     drag_points: int = 0) -> list[OperatingModel]:
    """The open-loop linear models at ``winds`` [m/s] (exact Jacobians; the operating point's
    region from :func:`fowtfd.models.rotor.operating.operating_points`).

    With the configuration's stochastic drag linearization (:mod:`fowtfd.linearize.drag`, about
    1.5 s a wind on the VolturnUS-S) and ``drag_points > 0``, its equivalent damping (the change
    of ``A`` it makes) is computed at ``drag_points`` winds and interpolated linearly between
    them; ``0``: at every wind."""
    winds = np.atleast_1d(np.asarray(winds, float))
    ops = operating_points(config, winds)
    stochastic = config.linearize.drag_linearization == "stochastic"
    mode = "none" if stochastic and drag_points > 0 else None
    lins = [linearize(config, u, ident=ident, db=db, closed_loop=False,
                      outputs=("rotor_speed", "pitch"), drag_linearization=mode) for u in winds]
    if mode == "none":
        at = _drag_winds(winds, drag_points)
        dA = np.array([linearize(config, u, ident=ident, db=db, closed_loop=False,
                                 outputs=("rotor_speed", "pitch")).A
                       - lins[int(np.argmin(np.abs(winds - u)))].A for u in at])
        for k, u in enumerate(winds):
            weights = np.array([np.interp(u, at, e) for e in np.eye(len(at))])
            corr = np.tensordot(weights, dA, axes=1)        # linear between two drag winds
            lins[k] = dataclasses.replace(lins[k], A=lins[k].A + corr,
                                          meta={**lins[k].meta, "drag_linearization":
                                                f"stochastic, interpolated from {len(at)} winds"})
    row = _floating_row_function(config, db)
    return [OperatingModel(wind_m_s=op.wind_speed_m_s, region=op.region,
                           omega_rad_s=op.rotor_speed_rad_s, pitch_rad=op.blade_pitch_rad,
                           torque_hss_Nm=op.generator_torque_Nm, lin=lin,
                           floating_row=None if row is None else row(lin))
            for op, lin in zip(ops, lins)]


def _floating_row_function(config: Config, db=None):
    """With ``[controller] floating_feedback_signal = "translational"``, the function ``lin ->
    d v_fa / d x`` at ``lin``'s operating point (the exact Jacobian of
    :func:`fowtfd.models.nacelle.floating_measurement` over the structural states, zero over the
    others); else ``None``."""
    if config.controller.floating_feedback_signal != "translational":
        return None
    model = fowt_model(config, closed_loop=False, db=db)
    ft = flexible_turbine(config, model.budget, model.added_mass_inf)
    nt, nm = model.n_tower, model.n_modal
    nxs = N_RIGID + 2 * nm
    x = ca.SX.sym("x", nxs)
    v = floating_measurement(config, ft, x[POSE], x[RATES],
                             x[N_RIGID + nm:N_RIGID + nm + nt], x[N_RIGID:N_RIGID + nt])
    jac = ca.Function("floating_row", [x], [ca.jacobian(v, x)])

    def row(lin: LinearModel) -> np.ndarray:
        if tuple(lin.state_names[:nxs]) != tuple(model.state_names[:nxs]):
            raise ValueError("the linear model's first states are not the structural states")
        out = np.zeros(lin.n_states)
        out[:nxs] = np.asarray(jac(lin.x_op[:nxs])).ravel()
        return out
    return row


def controller_linear(d: ControllerDesign, m: OperatingModel):
    """``(A_c, B_c, C_c, D_c)`` of ``d`` at ``m``'s operating point; measurements
    ``[Omega, U, theta_p']``, outputs ``[pitch, Q_hss]``."""
    nc = n_states(d)
    xc, om, u, rate = (ca.MX.sym(n, k) for n, k in (("xc", nc), ("om", 1), ("u", 1),
                                                     ("rate", 1)))
    dx, pitch, q = controller_ode(d, xc, om, u, platform_pitch_rate=rate)
    meas = ca.vertcat(om, u, rate)
    y = ca.vertcat(pitch, q)
    f = ca.Function("ctrl_lin", [xc, om, u, rate],
                    [ca.jacobian(dx, xc), ca.jacobian(dx, meas), ca.jacobian(y, xc),
                     ca.jacobian(y, meas)])
    gb = d.gearbox_ratio
    x0 = controller_steady_state(d, m.omega_rad_s, m.pitch_rad, m.torque_hss_Nm * gb, m.wind_m_s)
    return tuple(np.asarray(v) for v in f(x0, m.omega_rad_s, m.wind_m_s, 0.0))


def closed_loop(d: ControllerDesign, m: OperatingModel) -> LinearModel:
    """The closed loop of the plant ``m`` and the controller ``d`` (module docstring): inputs
    wind and the wave preview, outputs rotor speed, platform pitch and blade pitch; states the
    plant's then the controller's (block ``"controller"``)."""
    lin = m.lin
    Ac, Bc, Cc, Dc = controller_linear(d, m)
    n, nc = lin.n_states, Ac.shape[0]
    S = np.zeros((3, n))
    S[0, 0] = 1.0
    if d.floating_signal == "translational":
        if m.floating_row is None:
            raise ValueError("a translational floating feedback needs the operating models of a "
                             "configuration with floating_feedback_signal = 'translational'")
        S[2] = m.floating_row
    else:
        S[2, PITCH_RATE_STATE] = 1.0
    eU = np.array([[0.0], [1.0], [0.0]])
    Bpq = lin.B[:, [0, 2]]
    A = np.block([[lin.A + Bpq @ Dc @ S, Bpq @ Cc], [Bc @ S, Ac]])
    Bw = np.vstack([lin.B[:, [1]] + Bpq @ Dc @ eU, Bc @ eU])
    Bwave = np.vstack([lin.B[:, [3]], np.zeros((nc, 1))])
    C = np.zeros((3, n + nc))
    C[0, 0], C[1, PITCH_STATE] = 1.0, 1.0
    C[2] = np.concatenate([Dc[0] @ S, Cc[0]])
    D = np.zeros((3, 2))
    D[2, 0] = float((Dc[0] @ eU)[0])
    names = lin.state_names + CONTROLLER_STATES + optional_states(d)
    blocks = dict(lin.blocks)
    blocks["controller"] = slice(n, n + nc)
    return dataclasses.replace(
        lin, A=A, B=np.hstack([Bw, Bwave]), C=C, D=D, state_names=names,
        input_names=("wind_speed", lin.input_names[3]),
        output_names=("rotor_speed", "pitch", "blade_pitch"),
        x_op=np.concatenate([lin.x_op, np.zeros(nc)]), u_op=lin.u_op[[1, 3]],
        y_op=np.zeros(3), closed_loop=True, blocks=blocks, noise_input=None,
        noise_floor_shape=None)


def design_of(config: Config) -> ControllerDesign:
    """The configuration's controller design (gains scheduled, :func:`rotor_model`)."""
    return rotor_model(config).design
