r"""The floating feedback's measurement: what the nacelle's instruments tell ROSCO's
``FloatingFeedback`` (ROSCO ``Controllers.f90``; :mod:`fowtfd.models.rotor.controller` filters it).

``rotational`` (``Fl_Mode = 2``): the nacelle's fore-aft rotational velocity, the platform pitch
rate plus, on the flexible tower, the top's slope rate (:meth:`FlexibleTurbine.nacelle_pitch_rate`).

``translational`` (``Fl_Mode = 1``): the tower top's fore-aft velocity along the nacelle's x axis
(ROSCO integrates the filtered tower-top acceleration ``avrSWAP(53)``, ElastoDyn's
``YawBrTAxp``).  On the rigid tower it is the velocity of the tower top
``r_t = (0, 0, tower_top_height_m)`` of the platform,
``v = r' + omega x R r_t`` (:func:`fowtfd.models.kinematics.point_velocity`), along ``R e_x``;
for roll = yaw = 0 that is exactly ``cos(theta) x' - sin(theta) z' + h_t theta'``.  On the
flexible tower, :meth:`FlexibleTurbine.nacelle_fa_velocity` (the deflected top, the tower-top
frame).  The yawed nacelle (``[yaw] mode`` other than ``"off"``) is not modelled with it
(a :class:`~fowtfd.errors.ConfigError`).
"""

from __future__ import annotations

import casadi as ca

from ..config import Config
from ..errors import ConfigError
from .kinematics import point_velocity, rotation_matrix

__all__ = ["floating_measurement"]


def floating_measurement(config: Config, ft, pose, rate, qt, dqt):
    """The floating feedback's measurement (``[controller] floating_feedback_signal``) for the
    structural state ``(pose, rate)`` and, with the flexible tower ``ft``, its modal positions
    and rates ``qt``, ``dqt`` (the tower's modes only)."""
    if config.controller.floating_feedback_signal != "translational":
        return rate[4] if ft is None else ft.nacelle_pitch_rate(rate, dqt)
    if config.yaw.mode != "off":
        raise ConfigError("controller.floating_feedback_signal = 'translational' is modelled "
                          f"with the nacelle along x only: [yaw] mode = '{config.yaw.mode}' needs "
                          "floating_feedback_signal = 'rotational' (or yaw mode 'off')")
    if ft is not None:
        return ft.nacelle_fa_velocity(pose, rate, qt, dqt)
    top = ca.DM([0.0, 0.0, config.platform.tower_top_height_m])
    R = rotation_matrix(pose[3], pose[4], pose[5])
    return ca.dot(R[:, 0], point_velocity(pose, rate, top))
