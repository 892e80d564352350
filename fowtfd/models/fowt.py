r"""The nonlinear FOWT model assembled in CasADi: ``dx/dt = f(x, u, d, p)``.

One builder, :func:`fowt_model`, gives both the **open-loop** model (blade pitch and generator
torque are inputs: what :mod:`fowtfd.linearize` differentiates) and the **closed-loop** plant (the
baseline controller's states appended: what :mod:`fowtfd.models.simulate` integrates).

States (the paper's order, eq. ssmodel): ``x = [Omega, xi' (6), xi (6)]`` plus, closed loop, the
controller's ``[Omega_f, Omega_f', x_i, x_q, U_f]`` (and its optional states: the floating
feedback's filters, the set-point smoother's shift).
``xi = [surge, sway, heave, roll, pitch, yaw]``
(OpenFAST frame; angles are Tait-Bryan, :mod:`.kinematics`).  With a flexible tower (``[tower]``,
:mod:`.tower`, docs/tower.md) each mode's rate and position follow the 13 (``tower_fa1_rate``, ...,
``tower_fa1``, ...), before the controller's, and the outputs end with the tower-top deflections
and the nacelle accelerometer (:data:`TOWER_OUTPUTS`).  With flexible blades too (``[blades]``,
:mod:`.blades`, docs/blades.md) their modes' rates and positions follow the tower's
(``blade_flap1_rate``, ..., ``blade_flap1``, ...) and the rotor speed is a velocity of the
structural equations (:func:`_flexible_blades`).

Inputs ``u``: open loop ``[blade_pitch (rad), wind_speed (m/s), generator_torque (N m, high-speed
shaft)]`` (the paper's ``theta, v, Q_G``); closed loop ``[wind_speed]``.  Hydrodynamic inputs
``d = [F_wave (6), mu (6)]``: the wave-excitation load and the radiation memory load, in the DOF
coordinates; the plant computes them from the database (superposition, convolution), the linear
model from the identified state-space models.  Parameters ``p``: the mooring fault vector
(:meth:`fowtfd.models.mooring.MooringSystem.fault_vector`).

Equations.  The rotor: ``(J_R + tau^2 J_G) Omega' = Q_aero - tau Q_G`` (the paper's).  The
platform and everything on it is one rigid body; its kinetic energy
``T = 1/2 nu^T R6 M_b R6^T nu`` with ``nu = [r'; omega] = G(xi) xi'`` (``omega = E(xi) xi'_ang``,
``R6 = diag(R, R)``, ``M_b`` the 6x6 mass matrix about the reference point in platform axes) gives
Lagrange's equations (:func:`rigid_body_lagrange`; the code uses the equivalent Newton-Euler
form, :func:`rigid_body_function`):

.. math::  (M(\xi) + A_\infty)\,\ddot\xi = G^T F - \Big(\frac{\partial (M\dot\xi)}{\partial\xi}
    \dot\xi - \frac{\partial T}{\partial \xi}\Big),\qquad M = G^T R_6 M_b R_6^T G,

exact at large angles (Coriolis and centripetal terms included).  ``F`` is the sum of the loads on
the platform as a force at, and moment about, the reference point in inertial axes (virtual work
``f.dr + m.dtheta`` with ``dtheta = E dxi_ang`` gives ``G^T F``):

* gravity of the whole mass at its rotated CoG (:func:`.platform.gravity_load`);
* buoyancy linear about the neutral waterline, as HydroDyn applies it (:func:`.platform.buoyancy_load`);
* mooring: the implicit catenary of every line at the fairleads' actual positions, with faults;
* aerodynamics: thrust along the tilted shaft at the hub, with the hub-relative wind (``[yaw]``:
  the shaft yawed, the wind along its direction, the table at its normal part, :mod:`.rotor.yaw`;
  and, with ``[rotor] shear_tilt_moment``, the rotor's tilt moment in the sheared wind,
  :mod:`.rotor.shear`); the drivetrain's reaction ``tau Q_G`` about the shaft; the rotor's
  gyroscopic moment ``-omega x h``, ``h = (J_R + tau J_G) Omega e_shaft``;
* hydrodynamics linear in the DOF coordinates as HydroDyn's potential-flow loads:
  ``-A_inf xi''`` (left-hand side), ``F_wave - mu``;
* the tower's aerodynamic drag, where the configuration has AeroDyn's tower table
  (:mod:`.tower_aero`);
* Morison quadratic drag on the columns, strip theory, on the horizontal velocity of each strip's
  centre (``Cd``: ``[plant] drag_coefficient``, 0 turns it off), relative to the steady current
  at the strip's depth (``[sea] current_*``, :mod:`.current`; none by default).  The wave
  particle velocity is not in the drag term (drag damps the platform; it does not excite it
  here): the paper's linear model has no drag at all, and linearized about zero velocity without
  a current this drag is zero (with one: the mean load and a drag damping).

Outputs ``y`` (:data:`OUTPUTS`): rotor speed, the six DOFs, the fairlead tensions, the blade pitch
and generator torque in use, thrust and aerodynamic torque, the hub-relative wind.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..config import Config
from .current import current_on, current_velocity
from .hydro.database import HydroDatabase, database_for
from .kinematics import angular_velocity, point_velocity, rotation_matrix
from .rigid_body import _frames, rigid_body_function, rigid_body_lagrange  # noqa: F401
from .nacelle import floating_measurement
from .mooring import MooringSystem
from .mooring.catenary import catenary_function
from .mooring.system import _line_geometry, line_set, mooring_loads
from .platform import MassBudget, additional_loads, buoyancy_load, gravity_load, mass_budget
from .rotor.aero import aero_loads, hub_relative_wind, shear_tilt_moment
from .rotor.controller import controller_ode, optional_states
from .rotor.operating import rotor_model
from .rotor import yaw as _yaw
from .tower_aero import tower_drag_enabled, tower_drag_load
from .tower import flexible_turbine, spd_solve

__all__ = ["DOFS", "STRUCTURAL_STATES", "CONTROLLER_STATES", "OPEN_LOOP_INPUTS", "FowtModel",
           "fowt_model", "rigid_body_function", "rigid_body_lagrange", "ROTOR", "RATES", "POSE",
           "N_RIGID", "TOWER_OUTPUTS", "structural_states"]

DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
STRUCTURAL_STATES = ("rotor_speed",) + tuple(f"{d}_rate" for d in DOFS) + DOFS
#: named indices of the state vector (the rigid part, the same with a flexible tower)
ROTOR = 0
RATES = slice(1, 7)
POSE = slice(7, 13)
N_RIGID = len(STRUCTURAL_STATES)
TOWER_OUTPUTS = ("tower_top_fa_displacement", "tower_top_ss_displacement",
                 "nacelle_acceleration_fa", "nacelle_acceleration_ss")
CONTROLLER_STATES = ("speed_filtered", "speed_filtered_rate", "pitch_integrator",
                     "torque_integrator", "wind_filtered")
OPEN_LOOP_INPUTS = ("blade_pitch", "wind_speed", "generator_torque")
HYDRO_INPUTS = tuple(f"wave_force_{d}" for d in DOFS) + tuple(f"radiation_memory_{d}" for d in DOFS)


def _outputs(n_lines: int, flexible: bool = False) -> tuple[str, ...]:
    return (("rotor_speed",) + DOFS + tuple(f"fairlead_tension_{i + 1}" for i in range(n_lines))
            + ("blade_pitch", "generator_torque", "thrust", "aero_torque", "wind_relative")
            + (TOWER_OUTPUTS if flexible else ()))


def structural_states(tower_modes: tuple[str, ...] = (),
                      blade_modes: tuple[str, ...] = ()) -> tuple[str, ...]:
    """The structural states: the rigid 13, then each tower and blade mode's rate and position
    (``tower_fa1_rate, ..., blade_flap1_rate, ..., tower_fa1, ..., blade_flap1, ...``), before
    any controller state."""
    modal = tuple(tower_modes) + tuple(blade_modes)
    return STRUCTURAL_STATES + tuple(f"{m}_rate" for m in modal) + modal


UNITS = {"rotor_speed": "rad/s", "surge": "m", "sway": "m", "heave": "m", "roll": "rad",
         "pitch": "rad", "yaw": "rad", "blade_pitch": "rad", "generator_torque": "N m",
         "thrust": "N", "aero_torque": "N m", "wind_relative": "m/s", "wind_speed": "m/s",
         "wave_elevation": "m", "tower_top_fa_displacement": "m",
         "tower_top_ss_displacement": "m", "nacelle_acceleration_fa": "m/s^2",
         "nacelle_acceleration_ss": "m/s^2"}


def unit_of(name: str) -> str:
    if name.startswith("fairlead_tension"):
        return "N"
    if name.startswith(("tower_", "blade_")) and name[-1].isdigit():
        return "m"
    if name.startswith(("tower_", "blade_")) and name.endswith("_rate"):
        return "m/s"
    return UNITS.get(name, "")


def mooring_with_stiffness(lines) -> ca.Function:
    """``(pose, p) -> (force (6), tensions (n), d force / d pose (6x6))`` of the mooring, exact.

    The same loads as :func:`.mooring.system.mooring_loads`; the stiffness by the chain rule: the
    catenary's 2x2 Jacobian of ``(H, V)`` with respect to its spans (implicit function theorem,
    CasADi) times the geometry's derivatives (SX).  1.5x cheaper than differentiating the whole
    MX graph in six directions, and equal to it to rounding (``tests/test_fowt.py``)."""
    n = lines.n_lines
    cat = catenary_function()
    xz, rest = ca.MX.sym("xz", 2), ca.MX.sym("rest", 7)
    out = cat(ca.vertcat(xz, rest))
    cat_j = ca.Function("catenary_hv", [xz, rest], [out[0:2], ca.jacobian(out[0:2], xz)])
    # geometry and load assembly in SX, with H, V and their span derivatives as inputs
    q, f = ca.SX.sym("pose", 6), ca.SX.sym("fault", 2 * n)
    HV, J = ca.SX.sym("HV", 2, n), ca.SX.sym("J", 2, 2 * n)
    spans, force, tension, dHV = [], ca.SX.zeros(6), [], []
    for i in range(n):
        F, A, u, x_span, z_span = _line_geometry(lines, i, q, f)
        s_i = ca.vertcat(x_span, z_span)
        spans.append(s_i)
        intact = f[i]
        H, V = intact * HV[0, i], intact * HV[1, i]
        load = ca.vertcat(-H * u[0], -H * u[1], -V)
        force += ca.vertcat(load, ca.cross(F - q[0:3], load))
        tension.append(ca.hypot(H, V))
        dHV.append(intact * ca.mtimes(J[:, 2 * i:2 * i + 2], ca.jacobian(s_i, q)))   # 2x6
    # total derivative: explicit geometry part + (dforce/dHV)(dHV/dpose)
    K = ca.jacobian(force, q) + sum(
        ca.mtimes(ca.jacobian(force, HV[:, i]), dHV[i]) for i in range(n))
    geom = ca.Function("mooring_spans", [q, f], [ca.horzcat(*spans)])
    assemble = ca.Function("mooring_assemble", [q, f, HV, J], [force, ca.vertcat(*tension), K],
                           {"cse": True})
    pose, fault = ca.MX.sym("pose", 6), ca.MX.sym("p", 2 * n)
    S = geom(pose, fault)
    hv, jac = [], []
    for i in range(n):
        p_i = ca.vertcat(lines.unstretched_length_m[i], lines.wet_weight_N_m[i],
                         lines.dry_weight_N_m[i], lines.axial_stiffness_N[i],
                         lines.seabed_friction[i], lines.anchors_m[i][2] * -1.0,
                         lines.anchor_on_seabed[i])
        a, b = cat_j(S[:, i], p_i)
        hv.append(a)
        jac.append(b)
    force_, tension_, K_ = assemble(pose, fault, ca.horzcat(*hv), ca.horzcat(*jac))
    return ca.Function("fowt_mooring", [pose, fault], [force_, tension_, K_],
                       ["pose", "p"], ["force", "tension", "dforce_dpose"])


def drag_strips(config: Config, cd: float) -> tuple[float, list[list[float]]]:
    """The columns' drag strips: ``coef = rho Cd D dz / 2`` [kg/m] (the strip's force is
    ``-coef |v| v`` on its centre's horizontal velocity ``v``) and the centres in the platform
    frame (column by column, keel-most last)."""
    p, env = config.platform, config.environment
    n = config.plant.drag_strips_per_column
    dz = p.draft_m / n
    coef = 0.5 * env.water_density_kg_m3 * cd * 2 * p.column_radius_m * dz
    nodes = []
    for h in config.mooring.headings_rad():
        cx, cy = p.column_distance_m * math.cos(h), p.column_distance_m * math.sin(h)
        nodes.extend([cx, cy, -(k + 0.5) * dz] for k in range(n))
    return coef, nodes


def _drag_load(config: Config, pose, rate, cd: float):
    """Morison drag of the columns (strip theory, horizontal velocity relative to the current,
    :mod:`.current`), force+moment at the reference point, inertial axes."""
    coef, nodes = drag_strips(config, cd)
    R = rotation_matrix(pose[3], pose[4], pose[5])
    total = ca.SX.zeros(6)
    for xyz in nodes:
        node = ca.DM(xyz)
        v = point_velocity(pose, rate, node)
        if current_on(config):      # relative to the current at the strip's depth (.current)
            v = v[0:2] - current_velocity(config, pose[2] + ca.mtimes(R[2, :], node))
        speed = ca.sqrt(v[0] ** 2 + v[1] ** 2 + 1e-12)
        f = ca.vertcat(-coef * speed * v[0], -coef * speed * v[1], 0.0)
        total += ca.vertcat(f, ca.cross(ca.mtimes(R, node), f))
    return total


@dataclass(frozen=True)
class FowtModel:
    """The assembled model: ``f(x, u, d, p) -> (xdot, y)`` and everything it was built from."""

    config: Config
    closed_loop: bool
    f: ca.Function
    rigid: ca.Function        # (x, u, d, mooring force (6), tensions (n)) -> (xdot, y): all but mooring
    mooring: ca.Function      # (pose, p) -> (force (6), tensions (n), d force / d pose (6x6))
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    hydro_input_names: tuple[str, ...]
    output_names: tuple[str, ...]
    n_fault: int
    budget: MassBudget
    added_mass_inf: np.ndarray
    aerodynamics: bool
    drag_coefficient: float
    cache: dict = field(default_factory=dict, compare=False, repr=False)   # derived Functions

    @property
    def nx(self) -> int:
        return len(self.state_names)

    @property
    def n_tower(self) -> int:
        """Tower modes in the state (0: the rigid tower)."""
        return sum(1 for n in self.state_names if n.startswith("tower_")
                   and not n.endswith("_rate"))

    @property
    def n_blade(self) -> int:
        """Blade modes in the state (0: the rigid rotor)."""
        return sum(1 for n in self.state_names if n.startswith("blade_")
                   and not n.endswith("_rate"))

    @property
    def n_modal(self) -> int:
        """Tower and blade modes in the state."""
        return self.n_tower + self.n_blade

    @property
    def n_structural(self) -> int:
        """Structural states: the rigid 13 and the tower's and blades' modal rates and
        positions; the controller's (closed loop) follow."""
        return N_RIGID + 2 * self.n_modal

    @property
    def tower_rates(self) -> slice:
        return slice(N_RIGID, N_RIGID + self.n_tower)

    @property
    def blade_rates(self) -> slice:
        return slice(N_RIGID + self.n_tower, N_RIGID + self.n_modal)

    @property
    def modal_rates(self) -> slice:
        return slice(N_RIGID, N_RIGID + self.n_modal)

    @property
    def tower_positions(self) -> slice:
        start = N_RIGID + self.n_modal
        return slice(start, start + self.n_tower)

    @property
    def blade_positions(self) -> slice:
        return slice(N_RIGID + self.n_modal + self.n_tower, self.n_structural)

    @property
    def modal_positions(self) -> slice:
        return slice(N_RIGID + self.n_modal, self.n_structural)

    def output_index(self, name: str) -> int:
        return self.output_names.index(name)


def _build(config: Config, closed_loop: bool, db: HydroDatabase, aerodynamics: bool,
           drag_coefficient: float, a_inf_correction: tuple | None,
           yaw_control: bool = False) -> FowtModel:
    rm = rotor_model(config)
    dtr, design = rm.drivetrain, rm.design
    lines = line_set(config)
    budget = mass_budget(config, _neutral_mooring_vertical(config))
    A_inf = np.array(db.added_mass_inf, float)
    if a_inf_correction is not None:
        A_inf = A_inf + np.asarray(a_inf_correction, float).reshape(6, 6)
    ft = flexible_turbine(config, budget, A_inf)
    _yaw.check_rigid(config, ft is not None)
    nt = 0 if ft is None else ft.n
    rb = rigid_body_function(budget.rigid_body_mass_matrix(), A_inf) if ft is None else None
    g = config.environment.gravity_m_s2
    tau = config.drivetrain.gearbox_ratio

    structural = structural_states(() if ft is None else ft.modes.names,
                                   () if ft is None or ft.blades is None else ft.blades.names)
    nxs = len(structural)
    turbine_ctrl = CONTROLLER_STATES + optional_states(design)
    nc = len(turbine_ctrl)
    yaw_ctrl = closed_loop and yaw_control and config.yaw.mode == "follow"   # the plant's
    ctrl_states = turbine_ctrl + (_yaw.YAW_STATES * yaw_ctrl)
    nx = nxs + (len(ctrl_states) if closed_loop else 0)
    # everything but the mooring is SX (tight generated code); the mooring's implicit catenary is
    # an MX Function, composed below
    x = ca.SX.sym("x", nx)
    u = ca.SX.sym("u", 1 if closed_loop else 3)
    d = ca.SX.sym("d", 12)
    f_moor = ca.SX.sym("f_moor", 6)
    tension = ca.SX.sym("tension", lines.n_lines)
    omega, rate, pose = x[ROTOR], x[RATES], x[POSE]
    dqt = x[N_RIGID:N_RIGID + nt]
    if closed_loop:
        wind = u[0]
        # measurements: rotor speed, and the floating feedback's (models/nacelle.py)
        nm = nt + (0 if ft is None else ft.nb)
        nac_rate = floating_measurement(config, ft, pose, rate,
                                        x[N_RIGID + nm:N_RIGID + nm + nt], dqt)
        dxc, pitch, q_gen = controller_ode(design, x[nxs:nxs + nc], omega, wind,
                                           platform_pitch_rate=nac_rate)
    else:
        pitch, wind, q_gen = u[0], u[1], u[2]
    if ft is not None:
        xdot, y = _flexible(config, ft, rm, x, d, f_moor, tension, pitch, wind, q_gen,
                            aerodynamics, drag_coefficient, db)
        if closed_loop:
            xdot = ca.vertcat(xdot, dxc)
        return _assemble(config, closed_loop, x, u, d, f_moor, tension, xdot, y, lines,
                         structural + (ctrl_states if closed_loop else ()), budget, A_inf,
                         aerodynamics, drag_coefficient, True)

    R = rotation_matrix(pose[3], pose[4], pose[5])
    tilt = math.radians(config.rotor.tilt_deg)
    e_shaft = ca.mtimes(R, ca.DM([math.cos(tilt), 0.0, -math.sin(tilt)]))   # downwind along shaft
    hub = ca.mtimes(R, ca.DM(config.rotor.hub_position_body_m()))
    yr = _yaw.rotor_in_wind(config, wind, pose, rate, x[nxs + nc:] if yaw_ctrl else None)
    if yr is not None:          # issue 28: the wind's direction and the nacelle's yaw
        e_shaft, hub = yr["e_shaft"], yr["hub"]
    if yaw_ctrl:
        dxc = ca.vertcat(dxc, yr["dx_yaw"])
    if aerodynamics:
        u_rel = hub_relative_wind(config, wind, pose, rate) if yr is None else yr["wind_normal"]
        aero = aero_loads(rm.aero, u_rel, omega, pitch)
        thrust, q_aero = aero["thrust"], aero["torque"]
    else:
        u_rel, thrust, q_aero = wind, ca.SX(0.0), ca.SX(0.0)
    # issue 28: with [yaw] inplane_loads, the yawed rotor's side force and in-plane moment
    f_thrust, m_ip = _yaw.inplane_loads(config, rm.aero, yr if aerodynamics else None, omega,
                                        pitch, thrust * e_shaft)
    h = (dtr.rotor_inertia_kg_m2 + tau * dtr.generator_inertia_hss_kg_m2) * omega * e_shaft
    m_rotor = (ca.cross(hub, f_thrust) + tau * q_gen * e_shaft
               - ca.cross(angular_velocity(pose, rate) + (yr["omega_yaw"] if yaw_ctrl else 0), h))
    if m_ip is not None:
        m_rotor += m_ip
    if (aerodynamics and config.rotor.shear_tilt_moment
            and (m_ip is None or rm.aero.yawshear is None)):   # else in the in-plane loads
        e_tilt = ca.mtimes(R, ca.DM([0.0, 1.0, 0.0])) if yr is None else yr["e_tilt"]
        m_rotor += shear_tilt_moment(rm.aero, u_rel, omega, pitch,
                                     config.inflow.shear_exponent) * e_tilt
    F = (gravity_load(budget, g, pose) + buoyancy_load(db, pose) + f_moor
         + ca.vertcat(f_thrust, m_rotor) + d[0:6] - d[6:12])
    if drag_coefficient > 0:
        F += _drag_load(config, pose, rate, drag_coefficient)
    if aerodynamics and tower_drag_enabled(config):
        F += tower_drag_load(config, wind, pose, rate)
    extra = additional_loads(config, pose, rate)
    if extra is not None:
        F += extra
    acc = rb(pose, rate, F)[0]
    domega = (q_aero - tau * q_gen) / dtr.total_inertia_kg_m2
    xdot = ca.vertcat(domega, acc, rate)
    if closed_loop:
        xdot = ca.vertcat(xdot, dxc)
    y = ca.vertcat(omega, pose, tension, pitch, q_gen, thrust, q_aero, u_rel)
    return _assemble(config, closed_loop, x, u, d, f_moor, tension, xdot, y, lines,
                     structural + (ctrl_states if closed_loop else ()), budget, A_inf,
                     aerodynamics, drag_coefficient, False)


def _flexible(config, ft, rm, x, d, f_moor, tension, pitch, wind, q_gen, aerodynamics,
              drag_coefficient, db):
    """``(xdot, y)`` of the structural states with the flexible tower (:mod:`.tower`): the
    platform's loads as the rigid model's (gravity aside, in the tower's potential), thrust at the
    deflected hub along the deflected shaft with the hub's own velocity, the drivetrain reaction
    and the gyroscopic moment on the nacelle."""
    dtr, tau, nt, nb = rm.drivetrain, config.drivetrain.gearbox_ratio, ft.n, ft.nb
    omega, rate, pose = x[ROTOR], x[RATES], x[POSE]
    nm = nt + nb
    dqt, qt = x[N_RIGID:N_RIGID + nt], x[N_RIGID + nm:N_RIGID + nm + nt]
    if ft.blades is None:
        q, dq = ca.vertcat(pose, qt), ca.vertcat(rate, dqt)
    else:               # the rotor angle (ignorable, 0) and speed, then the blade modes
        dqb, qb = x[N_RIGID + nt:N_RIGID + nm], x[N_RIGID + nm + nt:N_RIGID + 2 * nm]
        q = ca.vertcat(pose, qt, 0.0, qb)
        dq = ca.vertcat(rate, dqt, omega, dqb)
    out = ft.dynamics(q, dq)
    M, b, Gt, _, v_hub, J_hub, omega_n, J_omega, e_shaft, _, top = out[:11]
    if ft.blades is not None:
        return _flexible_blades(config, ft, rm, x, d, f_moor, tension, pitch, wind, q_gen,
                                aerodynamics, drag_coefficient, db, q, dq, out)
    if aerodynamics:
        u_rel = wind - v_hub[0]
        aero = aero_loads(rm.aero, u_rel, omega, pitch)
        thrust, q_aero = aero["thrust"], aero["torque"]
    else:
        u_rel, thrust, q_aero = wind, ca.SX(0.0), ca.SX(0.0)
    h = (dtr.rotor_inertia_kg_m2 + tau * dtr.generator_inertia_hss_kg_m2) * omega * e_shaft
    m_nacelle = tau * q_gen * e_shaft - ca.cross(omega_n, h)
    if aerodynamics and config.rotor.shear_tilt_moment:
        # about the rotor's tilt axis (the platform's y axis; the tower top's slope neglected)
        e_tilt = ca.mtimes(rotation_matrix(pose[3], pose[4], pose[5]), ca.DM([0.0, 1.0, 0.0]))
        m_nacelle += shear_tilt_moment(rm.aero, u_rel, omega, pitch,
                                       config.inflow.shear_exponent) * e_tilt
    F = _platform_loads(config, db, pose, rate, f_moor, d, wind, aerodynamics, drag_coefficient)
    Q = (b + ca.mtimes(Gt, F) + ca.mtimes(J_hub.T, thrust * e_shaft)
         + ca.mtimes(J_omega.T, m_nacelle))
    ddq = spd_solve(M, Q)
    a_fa, a_ss = ft.accelerometer(q, dq, ddq)
    domega = (q_aero - tau * q_gen) / dtr.total_inertia_kg_m2
    xdot = ca.vertcat(domega, ddq[0:6], rate, ddq[6:], dqt)
    y = ca.vertcat(omega, pose, tension, pitch, q_gen, thrust, q_aero, u_rel, top, a_fa, a_ss)
    return xdot, y


def _platform_loads(config, db, pose, rate, f_moor, d, wind, aerodynamics, drag_coefficient):
    """The loads on the platform of the flexible models (gravity aside: in the potential)."""
    F = buoyancy_load(db, pose) + f_moor + d[0:6] - d[6:12]
    if drag_coefficient > 0:
        F += _drag_load(config, pose, rate, drag_coefficient)
    if aerodynamics and tower_drag_enabled(config):
        F += tower_drag_load(config, wind, pose, rate)     # on the undeflected tower line
    extra = additional_loads(config, pose, rate)
    if extra is not None:
        F += extra
    return F


def _flexible_blades(config, ft, rm, x, d, f_moor, tension, pitch, wind, q_gen, aerodynamics,
                     drag_coefficient, db, q, dq, out):
    """``(xdot, y)`` with the flexible blades (:mod:`.blades`): the rotor speed is a velocity of
    the structural equations; the thrust and torque spread over the blade elements (their maps
    ``J_w``, ``J_Q``), the generator torque on the rotor's coordinate only (its reaction on the
    nacelle is internal), the wind and rotor speed the aerodynamics sees read through the same
    maps."""
    tau, nt, nb, ir = config.drivetrain.gearbox_ratio, ft.n, ft.nb, ft.rotor_index
    omega, rate, pose = x[ROTOR], x[RATES], x[POSE]
    M, b, Gt, _, _, _, _, J_omega, e_shaft, _, top, J_w, J_Q = out
    # the torque's map normalized on the rotor angle's column: the tables' torque is about the
    # shaft, the rotor's generalized force exactly Q at any deflection of the blades (their
    # radii move with the flap's cone and the shortening), and so the aerodynamic rotor speed
    # is the rotor speed at rest (the operating point's torque balance holds)
    J_Q = J_Q / J_Q[0, ir]
    if aerodynamics:
        u_rel = wind - ca.mtimes(J_w[0, :], dq)
        omega_aero = ca.mtimes(J_Q, dq)
        aero = aero_loads(rm.aero, u_rel, omega_aero, pitch)
        thrust, q_aero = aero["thrust"], aero["torque"]
    else:
        u_rel, thrust, q_aero = wind, ca.SX(0.0), ca.SX(0.0)
    F = _platform_loads(config, db, pose, rate, f_moor, d, wind, aerodynamics, drag_coefficient)
    Q = (b + ca.mtimes(Gt, F) + ca.mtimes(J_w.T, thrust * e_shaft) + J_Q.T * q_aero)
    Q[ir] -= tau * q_gen
    if aerodynamics and config.rotor.shear_tilt_moment:
        e_tilt = ca.mtimes(rotation_matrix(pose[3], pose[4], pose[5]), ca.DM([0.0, 1.0, 0.0]))
        Q += ca.mtimes(J_omega.T, shear_tilt_moment(rm.aero, u_rel, omega, pitch,
                                                    config.inflow.shear_exponent) * e_tilt)
    ddq = spd_solve(M, Q)
    a_fa, a_ss = ft.accelerometer(q, dq, ddq)
    nm = nt + nb
    xdot = ca.vertcat(ddq[ir], ddq[0:6], rate, ddq[6:ir], ddq[ir + 1:],
                      x[N_RIGID:N_RIGID + nm])
    y = ca.vertcat(omega, pose, tension, pitch, q_gen, thrust, q_aero, u_rel, top, a_fa, a_ss)
    return xdot, y


def _assemble(config, closed_loop, x, u, d, f_moor, tension, xdot, y, lines, states, budget,
              A_inf, aerodynamics, drag_coefficient, flexible) -> FowtModel:
    """The SX model composed with the MX mooring into ``f(x, u, d, p)``."""
    nx = x.numel()
    rest = ca.Function("fowt_rigid", [x, u, d, f_moor, tension], [xdot, y], {"cse": True})
    xm, um, dm = ca.MX.sym("x", nx), ca.MX.sym("u", u.numel()), ca.MX.sym("d", 12)
    p = ca.MX.sym("p", 2 * lines.n_lines)
    moor = mooring_loads(lines, xm[POSE], p)
    xdot, y = rest(xm, um, dm, moor["force_6dof"], moor["fairlead_tension"])
    x, u, d = xm, um, dm
    mooring_fn = mooring_with_stiffness(lines)
    f = ca.Function("fowt", [x, u, d, p], [xdot, y], ["x", "u", "d", "p"], ["xdot", "y"])
    return FowtModel(config=config, closed_loop=closed_loop, f=f, state_names=states,
                     input_names=("wind_speed",) if closed_loop else OPEN_LOOP_INPUTS,
                     hydro_input_names=HYDRO_INPUTS,
                     output_names=_outputs(lines.n_lines, flexible),
                     n_fault=2 * lines.n_lines, budget=budget, added_mass_inf=A_inf,
                     rigid=rest, mooring=mooring_fn,
                     aerodynamics=aerodynamics, drag_coefficient=drag_coefficient)


def _neutral_mooring_vertical(config: Config) -> float:
    return -float(MooringSystem(config).evaluate().force_6dof[2])


_MODELS: dict = {}


def _cached(config, closed_loop, db, aerodynamics, drag, corr, yaw_control=False):
    key = (config, closed_loop, db.fingerprint(), aerodynamics, drag, corr, yaw_control)
    if key not in _MODELS:
        if len(_MODELS) >= 32:
            _MODELS.pop(next(iter(_MODELS)))
        _MODELS[key] = _build(config, closed_loop, db, aerodynamics, drag, corr, yaw_control)
    return _MODELS[key]


def fowt_model(config: Config, *, closed_loop: bool = False, db: HydroDatabase | None = None,
               aerodynamics: bool = True, drag: bool = True,
               added_mass_inf_correction: np.ndarray | None = None,
               yaw_control: bool = False) -> FowtModel:
    """Build (or fetch from the cache) the nonlinear model of ``config``.

    ``db``: the hydrodynamic database (default: the configuration's, ``database_for``).
    ``aerodynamics=False``: a parked rotor in still air (no aerodynamic load).
    ``drag=False``: no Morison drag (else ``config.plant.drag_coefficient``).
    ``added_mass_inf_correction``: added to ``A_inf`` (the identification's correction, which the
    identified radiation model needs; the plant's convolution does not).
    ``yaw_control``: closed loop with ``[yaw] mode = "follow"``, the yaw controller's states
    appended (:mod:`.rotor.yaw`; the plant's, not the linear model's)."""
    cd = config.plant.drag_coefficient if drag else 0.0
    corr = None if added_mass_inf_correction is None else tuple(
        np.asarray(added_mass_inf_correction, float).ravel())
    return _cached(config, closed_loop, db if db is not None else database_for(config),
                   aerodynamics, cd, corr, yaw_control)
