r"""The wind's direction, the nacelle's yaw and the yaw controller (issue 28; CasADi, exact).

With ``[yaw] mode`` other than ``"off"`` (:class:`fowtfd.config.yaw.YawConfig`) the wind travels
along the heading ``chi = -PropagationDir`` (OpenFAST InflowWind's ``PropagationDir`` is positive
from +x towards -y; fowtfd's frame is OpenFAST's, x downwind of the default wind, z up) and the
nacelle is yawed by ``psi_n`` (ElastoDyn's ``NacYaw``, positive about +z) on the platform.

What the rotor sees (:func:`yawed_rotor`):

* the rotor's axis ``e_shaft = R Rz(psi_n) [cos tilt, 0, -sin tilt]`` (``R`` the platform's
  rotation, the yaw bearing on the tower's axis, the platform's z axis through its origin), the
  hub at ``R Rz(psi_n) p_hub``; thrust acts along ``e_shaft`` at the hub, the drivetrain's reaction
  and the gyroscopic moment about it (with the yawing nacelle's angular velocity added in the
  plant), the shear tilt moment about ``R Rz(psi_n) e_y``;
* the hub-relative wind ``w = U [cos chi, sin chi, 0] - v_hub`` and the yaw error ``gamma``, the
  angle from the rotor axis's horizontal heading ``e_h`` to ``w``'s, positive about +z;
* **the skewed-inflow model**: the rotor table is read at the wind normal to the disc,
  ``U_n = w . e_h = |w_h| cos gamma`` (the "cosine model": at a held tip-speed ratio and pitch
  ``T ~ cos^2 gamma``, ``P ~ cos^3 gamma``: derivation, the table's ``U^2 Ct`` and ``U^3 Cp`` at
  ``U cos gamma``; LES of the NREL 5 MW gives a smaller power loss, ``cos^1.88``, Gebraad et al.
  2016, Wind Energy 19). The in-plane
  component ``|w_h| sin gamma`` is left out, and so the yawed rotor's own in-plane (side) force
  and the skewed wake's azimuthal induction: docs/wind_direction.md measures what that costs
  against fowtfd's BEM resolved in azimuth with the in-plane wind (:func:`bem_yawed`).

The mean load off the x axis is then the thrust's lateral component and its yaw moment
(``hub x T e_shaft``): what changes which mooring lines are taut.

The yaw controller (``mode = "follow"``, the time-domain plant only: the linear model holds
``psi_n`` as a fixed parameter of its operating point, the measured ``NacYaw``) has two states,
the nacelle's yaw and the low-passed yaw error ``e_f`` (:data:`YAW_STATES`):

.. math::  \dot e_f = (\gamma_v - e_f)/\tau,\qquad
    \dot\psi_n = \begin{cases} r\,\mathrm{sign}(e_f) & |e_f| > \delta\\ 0 & \text{else}\end{cases}

``gamma_v`` the vane's yaw error of the free wind (``chi`` less the rotor axis's heading),
``tau``, ``r``, ``delta`` the filter's time constant, the yaw rate and the dead band
(ROSCO's ``F_YawErr``, ``Y_Rate``, ``Y_ErrThresh``).  ROSCO 2.6 yaws on, once started, until the
error changes sign (a hysteresis); this one stops at the band's edge.
"""

from __future__ import annotations

import math
from dataclasses import replace

import casadi as ca
import numpy as np

from ...config import Config
from ...errors import ConfigError
from ..kinematics import point_velocity, rotation_matrix
from .bem import BEMSettings, bem

__all__ = [
    "YAW_STATES",
    "bem_yawed",
    "check_rigid",
    "inplane_loads",
    "nacelle_yaw_rad",
    "rotor_in_wind",
    "wind_heading_rad",
    "with_nacelle_yaw",
    "yaw_controller_ode",
    "yaw_error",
    "yaw_steady_state",
    "yawed_rotor",
]

#: the yaw controller's states (closed loop, ``mode = "follow"``, the plant)
YAW_STATES = ("nacelle_yaw", "yaw_error_filtered")


def wind_heading_rad(config: Config) -> float:
    """The heading the wind travels [rad], from +x towards +y: ``-PropagationDir``."""
    return -math.radians(config.yaw.wind_direction_deg)


def nacelle_yaw_rad(config: Config) -> float:
    """The configured nacelle yaw [rad] (ElastoDyn's ``NacYaw``)."""
    return math.radians(config.yaw.nacelle_yaw_deg)


def with_nacelle_yaw(config: Config, nacelle_yaw_deg: float) -> Config:
    """``config`` with the nacelle at ``nacelle_yaw_deg`` (a measured ``NacYaw``: the linear
    model's scheduling parameter).  Validated as any configuration (the range, the mode)."""
    return replace(config, yaw=replace(config.yaw, nacelle_yaw_deg=float(nacelle_yaw_deg)))


def check_rigid(config: Config, flexible: bool) -> None:
    """The yawed rotor is built on the rigid tower and blades; refuse the flexible ones."""
    if config.yaw.on and flexible:
        raise ConfigError(f"yaw.mode = '{config.yaw.mode}' (the wind's direction and the "
                          "nacelle's yaw) is modelled on the rigid tower and blades only: set "
                          "[tower] and [blades] modes to 0")


def _rz(psi):
    c, s = ca.cos(psi), ca.sin(psi)
    return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))


def yawed_rotor(config: Config, wind, pose, rate, psi_n) -> dict:
    """The rotor's frame and wind with the nacelle at ``psi_n`` [rad] and the wind speed
    ``wind`` along the configured direction: ``e_shaft`` (downwind along the shaft), ``hub``
    (the hub's arm from the reference point, inertial axes), ``e_tilt`` (the tilt moment's
    axis), ``wind_normal`` (the hub-relative wind normal to the disc, what the table reads) and
    ``gamma`` (the yaw error of the hub-relative wind, rad)."""
    R = rotation_matrix(pose[3], pose[4], pose[5])
    RN = ca.mtimes(R, _rz(psi_n))
    tilt = math.radians(config.rotor.tilt_deg)
    e_shaft = ca.mtimes(RN, ca.DM([math.cos(tilt), 0.0, -math.sin(tilt)]))
    hub_body = ca.mtimes(_rz(psi_n), ca.DM(config.rotor.hub_position_body_m()))
    chi = wind_heading_rad(config)
    w = ca.vertcat(wind * math.cos(chi), wind * math.sin(chi), 0.0) - point_velocity(
        pose, rate, hub_body)
    a = RN[:, 0]
    e_h = ca.vertcat(a[0], a[1]) / ca.sqrt(a[0] ** 2 + a[1] ** 2)
    along = e_h[0] * w[0] + e_h[1] * w[1]
    across = e_h[0] * w[1] - e_h[1] * w[0]
    return {"e_shaft": e_shaft, "hub": ca.mtimes(R, hub_body),
            "e_tilt": ca.mtimes(RN, ca.DM([0.0, 1.0, 0.0])), "wind_normal": along,
            "gamma": ca.atan2(across, along), "wind": w,
            "e_up": ca.mtimes(RN, ca.DM([math.sin(tilt), 0.0, math.cos(tilt)]))}


def inplane_loads(config: Config, aero, yr: dict | None, rotor_speed, pitch, f_thrust):
    """``(force, moment)`` on the hub: ``f_thrust`` plus, with ``[yaw] inplane_loads = "bem"``,
    the yawed rotor's in-plane force, and its in-plane moment (inertial axes, about the hub;
    ``None`` without).  The wind ``w`` relative to the hub in the shaft frame ``(x_s, y_s, z_s)``
    (``e_shaft``, ``e_tilt``, ``e_up``): ``w_ip`` its in-plane part, ``s2 = |w_ip|^2 / |w|^2``;
    ``F = rho/2 pi R^2 |w| (C_par w_ip + C_perp x_s x w_ip)``, ``M`` the same times ``R`` with
    the moment coefficients, ``C`` the table's at ``(Omega R / |w|, pitch, s2)``
    (:func:`.yawload.yaw_load_table`); with the table's ``yaw_shear_loads`` plus the shear's
    in-plane loads ``rho/2 pi R^2 |w|^2 alpha (C_y y_s + C_z z_s)`` (:func:`.yawload.
    shear_load_table`, ``alpha`` the ``[inflow] shear_exponent``; then in place of the rigid
    rotor's shear tilt moment)."""
    if yr is None or config.yaw.inplane_loads == "off":
        return f_thrust, None
    if aero.yawload is None:
        raise ConfigError("yaw.inplane_loads = 'bem' needs a rotor table with the yawed rotor's "
                          f"in-plane loads (yaw_loads): {aero.tables.source or 'the shipped table'}"
                          " has none (fowtfd.models.rotor.yawload.with_yaw_loads adds them)")
    w, ys, zs = yr["wind"], yr["e_tilt"], yr["e_up"]
    wy, wz = ca.dot(w, ys), ca.dot(w, zs)
    w2 = ca.dot(w, w)
    W = ca.sqrt(w2)
    c = aero.yawload(ca.vertcat(rotor_speed * aero.radius_m / W, pitch, (wy**2 + wz**2) / w2))
    w_ip, perp = wy * ys + wz * zs, wy * zs - wz * ys        # x_s x w_ip
    k = 0.5 * aero.air_density_kg_m3 * math.pi * aero.radius_m**2 * W
    f = f_thrust + k * (c[0] * w_ip + c[1] * perp)
    m = k * aero.radius_m * (c[2] * w_ip + c[3] * perp)
    if aero.yawshear is not None:   # the shear's in-plane loads, superposed (z_s up)
        cs = aero.yawshear(ca.vertcat(rotor_speed * aero.radius_m / W, pitch))
        ks = k * W * config.inflow.shear_exponent
        f += ks * (cs[0] * ys + cs[1] * zs)
        m += ks * aero.radius_m * (cs[2] * ys + cs[3] * zs)
    return f, m


def rotor_in_wind(config: Config, wind, pose, rate, x_yaw=None) -> dict | None:
    """:func:`yawed_rotor` at the configured nacelle yaw, or (``x_yaw``, the yaw controller's
    states, :data:`YAW_STATES`) at the state's, then with ``dx_yaw`` their derivatives and
    ``omega_yaw`` the nacelle's yawing angular velocity (inertial); ``None`` with ``[yaw]`` off
    (the model of today)."""
    if not config.yaw.on:
        return None
    psi_n = nacelle_yaw_rad(config) if x_yaw is None else x_yaw[0]
    out = yawed_rotor(config, wind, pose, rate, psi_n)
    if x_yaw is not None:
        out["dx_yaw"] = yaw_controller_ode(config, x_yaw, yaw_error(config, pose, psi_n))
        # the yawing nacelle's angular velocity about the tower axis (its gyroscopic moment)
        out["omega_yaw"] = out["dx_yaw"][0] * rotation_matrix(pose[3], pose[4], pose[5])[:, 2]
    return out


def yaw_error(config: Config, pose, psi_n):
    """The vane's yaw error [rad] of the free wind: its heading less the rotor axis's
    (horizontal projection), wrapped to (-pi, pi], positive about +z."""
    RN = ca.mtimes(rotation_matrix(pose[3], pose[4], pose[5]), _rz(psi_n))
    heading = ca.atan2(RN[1, 0], RN[0, 0])
    d = wind_heading_rad(config) - heading
    return ca.atan2(ca.sin(d), ca.cos(d))


def yaw_controller_ode(config: Config, x_yaw, gamma_vane):
    """``[psi_n', e_f']`` of the yaw controller (states :data:`YAW_STATES`)."""
    y = config.yaw
    psi_rate = math.radians(y.rate_deg_s)
    band = math.radians(y.dead_band_deg)
    e_f = x_yaw[1]
    move = ca.if_else(ca.fabs(e_f) > band, psi_rate * ca.sign(e_f), 0.0)
    return ca.vertcat(move, (gamma_vane - e_f) / y.filter_time_constant_s)


def yaw_steady_state(config: Config, pose) -> np.ndarray:
    """The yaw controller's states at rest at ``pose``: the configured nacelle yaw, the filter
    on the yaw error it leaves."""
    psi = nacelle_yaw_rad(config)
    return np.array([psi, float(yaw_error(config, ca.DM(pose), psi))])


def bem_yawed(blade, wind_m_s: float, rotor_speed_rad_s: float, pitch_rad: float,
              gamma_rad: float, azimuths: int = 24, settings=None) -> dict:
    """Thrust and torque of the rotor in a yawed wind by fowtfd's BEM (:func:`.bem.bem`) resolved
    in azimuth: at each of ``azimuths`` blade positions the axial wind ``U cos gamma`` and the
    in-plane wind's component along the blade's motion, ``U sin gamma cos(psi)`` (``psi`` the
    azimuth from the top), added to ``Omega r``; thrust and torque averaged over the azimuths.
    No skewed-wake correction (AeroDyn's ``SkewMod = 0``, uncoupled): the independent check of
    the cosine model, which drops the in-plane wind altogether."""
    s = BEMSettings() if settings is None else settings
    cg, sg = math.cos(gamma_rad), math.sin(gamma_rad)
    psi = 2 * np.pi * (np.arange(azimuths) + 0.5) / azimuths
    loads = [bem(blade, wind_m_s * cg, rotor_speed_rad_s, pitch_rad, s,
                 inplane_m_s=wind_m_s * sg * math.cos(p)) for p in psi]
    return {"thrust_N": float(np.mean([x.thrust_N for x in loads])),
            "torque_Nm": float(np.mean([x.torque_Nm for x in loads]))}
