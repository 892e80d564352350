r"""Baseline variable-speed, collective-pitch controller (the DTU 10MW's structure), in CasADi.

States ``x_c = [Omega_f, Omega_f', x_i, x_q, U_f]``: a second-order low-pass filter of the
measured rotor speed (``Omega_f'' = w^2 (Omega - Omega_f) - 2 zeta w Omega_f'``), the pitch
integrator ``x_i`` [rad], the torque integrator ``x_q`` [N m] and the first-order filtered wind
speed ``U_f' = (U - U_f) / T_w`` of the minimum-pitch schedule (``T_w`` 12.5 s, two rotor periods
at rated: the DTU controller's constant 36; it filters the hub wind HAWC2 hands its controller,
here the rotor-effective wind); then the optional ones (:func:`optional_states`: the floating
feedback's filters, the set-point smoother).  Outputs: collective pitch command and generator
torque (high-speed shaft).

Torque (low-speed shaft, on the filtered speed).  The upper torque curve

* optimal tracking ``K Omega^2`` (region 2), ``K = rho/2 pi R^5 Cp_max / tsr_opt^3`` from the rotor
  table unless given;
* a ramp reaching rated torque at rated speed, ``Q_r + k_p (Omega - Omega_r)`` (region 2.5; it only
  acts when ``K Omega_r^2 < Q_r``);
* rated torque ``Q_r = P_r / (eta Omega_r)`` as a cap below rated speed (the DTU 10MW's
  ``K Omega^2`` reaches it at about 8.6 rpm: up to rated speed the turbine runs torque-limited);
* above rated speed: constant power ``P_r / (eta Omega)`` or constant torque ``Q_r``;

``Q_up = max(min(K Omega^2, cap), ramp)``, ``cap = min(Q_r, P_r / (eta Omega))`` or ``Q_r``, bounds a
PI controller that holds the minimum speed (the DTU controller's torque PI, gains ``k_p, k_i``):
``Q = clip(x_q + k_p (Omega_f - Omega_min), 0, Q_up)``, ``x_q' = k_i (Omega_f - Omega_min)``, frozen
at the limits (anti-windup).  In low winds the speed is exactly ``Omega_min``; once ``Q_up`` binds,
the turbine tracks the optimal curve.

Pitch: ``theta = clip(x_i + K_p(x_i) e, theta_min(U_f), theta_max)``, ``x_i' = K_i(x_i) e`` with
``e = Omega_f - Omega_r`` and anti-windup (the integrator stops at the pitch limits, and is pulled
up to a rising ``theta_min`` with a 1 s time constant, as a clamped integrator would be).
``theta_min(U)`` is a table over wind speed (:func:`min_pitch`; the schedule is made in
:mod:`.operating`: the DTU controller's ``wpdata.100`` and, near rated, the maximum-Cp pitch).  Scheduling on
``x_i``, which equals the steady pitch in steady state, avoids an algebraic loop.  Gains from the
closed-loop rotor-speed dynamics at each above-rated operating point (filter neglected, its
0.4 Hz is far above the loop):

.. math::  J\,\Delta\dot\Omega = a\,\Delta\Omega + b\,\Delta\theta,\quad
    a = \frac{\partial Q_{aero}}{\partial\Omega} - \frac{\partial Q_{gen}}{\partial\Omega},\quad
    b = \frac{\partial Q_{aero}}{\partial\theta} < 0

with ``Delta theta = K_p Delta Omega + K_i int Delta Omega`` gives
``s^2 - (a + b K_p)/J s - b K_i / J = 0``; matching ``s^2 + 2 zeta w_n s + w_n^2``:

.. math::  K_i = -\frac{J\,\omega_n^2}{b}, \qquad K_p = -\frac{2\zeta\omega_n J + a}{b}.

Floating feedback (ROSCO's ``Fl_Mode = 2``, optional; off without a gain).  ROSCO feeds back the
nacelle's fore-aft *rotational* velocity: its IMU's angular acceleration, second-order low-passed
(``F_FlCornerFreq``: ``w_l``, ``zeta_l``), first-order high-passed (``s / (s + w_h)``,
``F_FlHighPassFreq``) and integrated, times ``-Fl_Kp`` (scheduled on the estimated wind,
``Fl_U``), added to the PI's pitch command before the pitch limits.  The filters are linear, so
``(1/s) HP LP (s^2 theta_p) = HP LP (s theta_p)``: here the rigid platform's pitch rate (the
nacelle's on a rigid tower) is filtered, with three more states ``[y_l, y_l', h]``:
``y_l'' = w_l^2 (theta_p' - y_l) - 2 zeta_l w_l y_l'``, ``h' = w_h (y_l - h)``, and
``theta += k_f(U_f) (y_l - h)`` with ``k_f = -Fl_Kp`` (> 0: a platform pitching downwind pitches the
blades to feather, countering the speed loop's negative damping of the platform).  The steady state
of the three is zero.
With ``Fl_Mode = 1`` (``[controller] floating_feedback_signal = "translational"``) ROSCO
feeds back the tower top's fore-aft *translational* acceleration (``avrSWAP(53)``, turned into
the nacelle's frame) through the same filters and integrator: here the nacelle's fore-aft
velocity [m/s] is the filtered signal (:func:`fowtfd.models.nacelle.floating_measurement`); the
gain is then in rad s/m.  It reaches the surge too, which the rotational signal does not.

Tower-top notch filters (ROSCO's ``F_TwrTopNotch_N``; only with the floating feedback).  ROSCO
notches the low- and high-passed angular acceleration before it integrates it,
``N(s) = (s^2 + 2 b_n w s + w^2) / (s^2 + 2 b_d w s + w^2)`` (``F_NotchFreqs``, ``F_NotchBetaNum``,
``F_NotchBetaDen``), to keep the tower's first fore-aft mode out of the pitch command.  The rigid
tower has no such mode, but the filter's phase at the platform and wave frequencies is the deck's
(1.7 deg of lag at 0.2 rad/s, 9.3 deg at 1 rad/s for the IEA 15 MW deck's 3.355 rad/s notch),
so it is kept: per notch two states ``[z, z']``, ``z'' = v - 2 b_d w z' - w^2 z``, output
``v + 2 (b_n - b_d) w z'`` (``N = 1 + 2 (b_n - b_d) w s / (s^2 + 2 b_d w s + w^2)``), cascaded on
``v = y_l - h``.  Their steady state is zero.

Set-point smoothing (ROSCO's ``SS_Mode = 1``, optional).  ROSCO shifts the torque and pitch
controllers' speed references apart so that the two do not act at once near rated:

.. math::  \Delta\Omega = \Omega_r\Big(\frac{\theta - \theta_{min}}{0.524}\,g_{vs}
    - \frac{P_r - P}{P_r}\,g_{pc}\Big), \qquad
    \dot s = w_{ss}\,(\Delta\Omega - s)

(``SS_VSGain``, ``SS_PCGain``, ``F_SSCornerFreq``; ``theta`` the pitch in use, ``theta_min`` the
minimum-pitch schedule, ``P = eta Q Omega`` the electrical power on the measured speed, ``P_r`` its
rating; 0.524 rad is ROSCO's 30 deg normalisation).  With the pitch above its minimum ``s > 0``
lowers the torque controller's reference by ``s``: here the region-2/2.5 curve is evaluated at
``Omega + s`` (``K (Omega + s)^2``, ``Q_r + k (Omega + s - Omega_r)``; a reference lowered by ``s``
seen from the speed), capped at ``Q_r``, so that the torque stays at rated when the speed dips with
the pitch active.  With the power below rated ``s < 0`` raises the pitch controller's reference to
``Omega_r - min(s, 0)`` (``e = Omega_f - Omega_r + min(s, 0)``), so that the pitch stays at its
minimum while the torque is below rated.  One state ``s`` [rad/s, low-speed shaft]; in steady state ``s = Delta Omega``: above
rated ``theta > theta_min`` and ``P = P_r``, so ``s > 0`` and the torque is at rated anyway; below
rated ``theta = theta_min`` and ``s <= 0`` with the pitch at its minimum anyway: the smoother moves
no steady operating point.

Pitch actuator (ROSCO's ``PA_Mode``, optional; off: the blades follow the command).  ROSCO
low-passes the limited command before it reaches the blades (Controllers.f90, ``PitComAct``):
first order ``a' = w_a (theta - a)`` or second order ``a'' = w_a^2 (theta - a) - 2 zeta_a w_a a'``
(``PA_CornerFreq``, ``PA_Damping``), then holds it within the hardware limits.  The blade pitch is
``a``: the IEA 15 MW deck's 1.5708 rad/s, 0.707 lag the pitch by 20 deg at the 0.06 Hz of its
floating pitch-control resonance.  One or two states after the others; at rest on the pitch.

``K_p`` is clipped at zero where the rotor's aerodynamic damping alone exceeds ``2 zeta w_n J``
(high winds; the loop is then more damped than asked).  ``w_n`` and ``zeta`` are the tuning
parameters; for a floating turbine ``w_n`` must lie below the platform-pitch frequency (Larsen &
Hanson 2007), else the loop damps the platform negatively.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

__all__ = ["ControllerDesign", "torque_upper", "torque_law", "pitch_gains", "min_pitch",
           "controller_ode", "controller_steady_state", "N_STATES", "FLOATING_STATES",
           "SMOOTHER_STATES", "ACTUATOR_STATES", "optional_states", "n_states", "floating_gain",
           "setpoint_shift"]

#: Number of controller states: filtered speed, its rate, pitch integrator, torque integrator,
#: filtered wind speed (for the minimum-pitch schedule); the floating feedback adds three
#: (:data:`FLOATING_STATES`, :func:`n_states`).
N_STATES = 5
#: The floating feedback's filter states: low-passed pitch rate, its rate, its high-pass's low part.
FLOATING_STATES = ("floating_lowpass", "floating_lowpass_rate", "floating_highpass_state")
#: The set-point smoother's state: the low-passed speed-reference shift [rad/s].
SMOOTHER_STATES = ("setpoint_shift_filtered",)
#: The pitch actuator's states: the blade pitch [rad] and (second order) its rate.
ACTUATOR_STATES = ("actuator_pitch", "actuator_pitch_rate")
#: ROSCO's normalisation of the pitch above its minimum in the smoother (30 deg, ``0.524`` rad).
SMOOTHER_PITCH_NORM_RAD = 0.524


@dataclass(frozen=True, kw_only=True)
class ControllerDesign:
    """Numbers of the controller (SI; torques on the low-speed shaft unless named hss)."""

    omega_min_rad_s: float
    omega_rated_rad_s: float
    optimal_gain_Nm_s2: float
    rated_torque_Nm: float
    rated_mech_power_W: float
    torque_kp_Nm_s: float
    torque_ki_Nm: float
    constant_power: bool
    generator_efficiency: float
    gearbox_ratio: float
    pitch_min_rad: float
    pitch_max_rad: float
    filter_rad_s: float
    filter_damping: float
    natural_frequency_rad_s: float
    damping_ratio: float
    schedule_pitch_rad: tuple[float, ...] = ()
    kp_s: tuple[float, ...] = ()          # rad / (rad/s)
    ki: tuple[float, ...] = ()            # rad / rad
    min_pitch_wind_m_s: tuple[float, ...] = ()   # minimum-pitch table: wind speed ...
    min_pitch_table_rad: tuple[float, ...] = ()  # ... and minimum pitch (empty: pitch_min_rad)
    wind_filter_s: float = 12.5           # time constant of the wind filter of that schedule
    ramp_slope_Nm_s: float = 0.0          # slope of the region-2.5 ramp (0: torque_kp_Nm_s)
    floating_gain_s: tuple[float, ...] = ()      # floating feedback gain (empty: off) ...
    floating_signal: str = "rotational"   # its measurement: rotational (Fl_Mode 2) | translational (1)
    floating_wind_m_s: tuple[float, ...] = ()    # ... scheduled over the filtered wind
    floating_lowpass_rad_s: float         # the feedback's filters ([controller], from DISCON.IN)
    floating_lowpass_damping: float
    floating_highpass_rad_s: float
    floating_notch_rad_s: tuple[float, ...] = ()         # tower-top notches of the feedback ...
    floating_notch_beta_num: tuple[float, ...] = ()      # ... their numerator and ...
    floating_notch_beta_den: tuple[float, ...] = ()      # ... denominator damping
    setpoint_smoothing: bool = False      # ROSCO's SS_Mode = 1 (off: no state, no shift)
    smoother_torque_gain: float           # SS_VSGain
    smoother_pitch_gain: float            # SS_PCGain
    smoother_corner_rad_s: float          # F_SSCornerFreq
    actuator_order: int = 0               # ROSCO's PA_Mode: 0 none, 1 or 2 (states: ACTUATOR_STATES)
    actuator_rad_s: float = 1.5708        # PA_CornerFreq
    actuator_damping: float = 0.707       # PA_Damping (second order)

    @property
    def floating_feedback(self) -> bool:
        return len(self.floating_gain_s) > 0


def optional_states(d: ControllerDesign) -> tuple[str, ...]:
    """Names of the controller states after the :data:`N_STATES` base ones, in their order: the
    floating feedback's filters and notches (with it on), then the set-point smoother (with it
    on)."""
    names = ()
    if d.floating_feedback:
        names = FLOATING_STATES + tuple(f"floating_notch_{k + 1}{r}"
                                        for k in range(len(d.floating_notch_rad_s))
                                        for r in ("", "_rate"))
    names += SMOOTHER_STATES if d.setpoint_smoothing else ()
    return names + ACTUATOR_STATES[:d.actuator_order]


def n_states(d: ControllerDesign) -> int:
    """Number of controller states of ``d`` (5, plus 3 and 2 per notch with the floating feedback,
    plus 1 with the set-point smoother, plus the pitch actuator's order)."""
    return N_STATES + len(optional_states(d))


def setpoint_shift(d: ControllerDesign, pitch, pitch_min, torque_lss, omega):
    """The set-point smoother's unfiltered speed-reference shift ``Delta Omega`` [rad/s, low-speed
    shaft] at the pitch in use, the minimum pitch, the torque and the measured speed (the module
    docstring; ``P / P_r = Q Omega / P_mech,r``: the generator efficiency cancels)."""
    return d.omega_rated_rad_s * (
        (pitch - pitch_min) / SMOOTHER_PITCH_NORM_RAD * d.smoother_torque_gain
        - (1.0 - torque_lss * omega / d.rated_mech_power_W) * d.smoother_pitch_gain)


def floating_gain(d: ControllerDesign, wind):
    """Floating feedback gain [s] at (filtered) wind ``wind``: linear in the table, held beyond."""
    if len(d.floating_gain_s) == 1:
        return d.floating_gain_s[0] + 0 * wind
    u = ca.fmin(ca.fmax(wind, d.floating_wind_m_s[0]), d.floating_wind_m_s[-1])
    return ca.interpolant("floating_gain", "linear", [list(d.floating_wind_m_s)],
                          list(d.floating_gain_s))(u)


def min_pitch(d: ControllerDesign, wind):
    """Minimum pitch [rad] at (filtered) wind speed ``wind``: the table, linear, held constant
    beyond its ends; ``pitch_min_rad`` without a table."""
    if len(d.min_pitch_wind_m_s) < 2:
        return d.pitch_min_rad + 0 * wind
    u = ca.fmin(ca.fmax(wind, d.min_pitch_wind_m_s[0]), d.min_pitch_wind_m_s[-1])
    table = ca.interpolant("min_pitch", "linear", [list(d.min_pitch_wind_m_s)],
                           list(d.min_pitch_table_rad))
    return table(u)


def torque_upper(d: ControllerDesign, omega, shift=None):
    """Upper torque curve ``Q_up`` on the low-speed shaft [N m] at (filtered) speed ``omega``.

    Written with an explicit switch at rated speed: at and above it the above-rated law (constant
    power or torque), below it ``max(min(K Omega^2, Q_r), ramp)``.  Both give ``Q_r`` at rated
    speed, and the derivative there is the above-rated law's (``min``/``max`` of three equal
    branches would leave it to chance).  ``shift`` (>= 0, the set-point smoother's): the
    below-rated curve is evaluated at ``omega + shift`` and capped at ``Q_r``."""
    above = d.rated_mech_power_W / omega if d.constant_power else d.rated_torque_Nm
    slope = d.ramp_slope_Nm_s or d.torque_kp_Nm_s
    om = omega if shift is None else omega + shift
    below = ca.fmax(ca.fmin(d.optimal_gain_Nm_s2 * om**2, d.rated_torque_Nm),
                    d.rated_torque_Nm + slope * (om - d.omega_rated_rad_s))
    if shift is not None:
        below = ca.fmin(below, d.rated_torque_Nm)
    return ca.if_else(omega >= d.omega_rated_rad_s, above, below)


def torque_law(d: ControllerDesign, omega, x_q, shift=None):
    """Generator torque on the low-speed shaft [N m] and whether it sits at a limit."""
    up = torque_upper(d, omega, shift)
    raw = x_q + d.torque_kp_Nm_s * (omega - d.omega_min_rad_s)
    return ca.fmin(ca.fmax(raw, 0.0), up), raw >= up, raw <= 0.0


def pitch_gains(d: ControllerDesign, pitch):
    """Scheduled (K_p, K_i) at ``pitch`` (linear in pitch, held constant beyond the schedule)."""
    if len(d.schedule_pitch_rad) < 2:
        raise ValueError("controller design has no pitch schedule (use design_controller)")
    th = ca.fmin(ca.fmax(pitch, d.schedule_pitch_rad[0]), d.schedule_pitch_rad[-1])
    grid = [list(d.schedule_pitch_rad)]
    kp = ca.interpolant("kp", "linear", grid, list(d.kp_s))
    ki = ca.interpolant("ki", "linear", grid, list(d.ki))
    return kp(th), ki(th)


def controller_ode(d: ControllerDesign, x_c, omega_measured, wind, platform_pitch_rate=None):
    """``(x_c', pitch_command [rad], generator_torque_hss [N m])`` of the controller; ``wind`` is
    the wind speed the minimum-pitch schedule is filtered from (the DTU controller's hub wind);
    ``platform_pitch_rate`` the floating feedback's measurement (needed with it on): the
    nacelle's fore-aft rotational velocity [rad/s], or with ``d.floating_signal ==
    "translational"`` its fore-aft translational velocity [m/s]
    (:func:`fowtfd.models.nacelle.floating_measurement`)."""
    wf, zf = d.filter_rad_s, d.filter_damping
    om_f, om_f_dot, x_i, x_q, u_f = x_c[0], x_c[1], x_c[2], x_c[3], x_c[4]
    th_min = min_pitch(d, u_f)
    e = om_f - d.omega_rated_rad_s
    e_min = om_f - d.omega_min_rad_s
    shift = None
    if d.setpoint_smoothing:
        s_f = x_c[n_states(d) - 1 - d.actuator_order]
        shift = ca.fmax(s_f, 0.0)           # lowers the torque controller's reference
        e = e + ca.fmin(s_f, 0.0)           # raises the pitch controller's
    q_lss, at_up, at_zero = torque_law(d, om_f, x_q, shift)
    q_frozen = ca.logic_or(ca.logic_and(at_up, e_min > 0), ca.logic_and(at_zero, e_min < 0))
    kp, ki = pitch_gains(d, x_i)
    frozen = ca.logic_or(ca.logic_and(x_i <= th_min, e < 0),
                         ca.logic_and(x_i >= d.pitch_max_rad, e > 0))
    command, dx_opt = x_i + kp * e, []
    if d.floating_feedback:
        if platform_pitch_rate is None:
            raise ValueError("the floating feedback needs its measurement (the nacelle's "
                             "fore-aft velocity)")
        y, yd, h = x_c[5], x_c[6], x_c[7]
        wl, zl, wh = d.floating_lowpass_rad_s, d.floating_lowpass_damping, d.floating_highpass_rad_s
        dx_opt = [yd, wl**2 * (platform_pitch_rate - y) - 2 * zl * wl * yd, wh * (y - h)]
        v = y - h
        for k, (wn, bn, bd) in enumerate(zip(d.floating_notch_rad_s, d.floating_notch_beta_num,
                                             d.floating_notch_beta_den)):
            z, zd = x_c[8 + 2 * k], x_c[9 + 2 * k]
            dx_opt += [zd, v - 2 * bd * wn * zd - wn**2 * z]
            v = v + 2 * (bn - bd) * wn * zd
        command = command + floating_gain(d, u_f) * v      # after the PI, before the limits
    pitch = ca.fmin(ca.fmax(command, th_min), d.pitch_max_rad)
    if d.setpoint_smoothing:
        target = setpoint_shift(d, pitch, th_min, q_lss, omega_measured)
        dx_opt.append(d.smoother_corner_rad_s * (target - s_f))
    if d.actuator_order:
        pitch, dx_act = _actuator(d, x_c[n_states(d) - d.actuator_order:], pitch)
        dx_opt += dx_act
    # the integrator is kept at or above the schedule (which rises with the filtered wind), as an
    # integrator clamped to [theta_min, theta_max] would be: pulled up with a 1 s time constant
    pull_up = ca.fmax(th_min - x_i, 0.0) / 1.0
    dx = ca.vertcat(om_f_dot, wf**2 * (omega_measured - om_f) - 2 * zf * wf * om_f_dot,
                    ca.if_else(frozen, 0.0, ki * e) + pull_up,
                    ca.if_else(q_frozen, 0.0, d.torque_ki_Nm * e_min),
                    (wind - u_f) / d.wind_filter_s, *dx_opt)
    return dx, pitch, q_lss / d.gearbox_ratio


def _actuator(d: ControllerDesign, xa, command):
    """ROSCO's pitch actuator (``PA_Mode``; Controllers.f90 PitComAct): the blade pitch is the
    command low-passed, first order ``a' = w (c - a)`` or second order
    ``a'' = w^2 (c - a) - 2 zeta w a'``, then held within the hardware limits as ROSCO
    saturates it.  Returns the pitch in use and the states' derivatives."""
    w = d.actuator_rad_s
    if d.actuator_order == 1:
        dx = [w * (command - xa[0])]
    else:
        dx = [xa[1], w**2 * (command - xa[0]) - 2 * d.actuator_damping * w * xa[1]]
    return ca.fmin(ca.fmax(xa[0], d.pitch_min_rad), d.pitch_max_rad), dx


def controller_steady_state(d: ControllerDesign, omega_rad_s: float, pitch_rad: float,
                            torque_lss_Nm: float, wind_m_s: float) -> np.ndarray:
    """Controller states in steady state at rotor speed, pitch and low-speed-shaft torque.

    At minimum speed the torque integrator is where the PI's output equals the steady torque.
    Above minimum speed the upper limit binds, and the frozen integrator rests beyond it (by 1 %
    of rated torque), as after a wind-up, so that the torque follows the upper curve and its
    derivatives are those of that curve (not of the PI's proportional part).  The feedback's filters
    rest at zero, the set-point smoother's state at the shift of the operating point."""
    x_q = torque_lss_Nm - d.torque_kp_Nm_s * (omega_rad_s - d.omega_min_rad_s)
    if omega_rad_s > d.omega_min_rad_s * (1 + 1e-9):
        x_q += 0.01 * d.rated_torque_Nm
    x = [omega_rad_s, 0.0, pitch_rad, x_q, wind_m_s]
    x += [0.0] * (n_states(d) - N_STATES)
    if d.actuator_order:          # the actuator at rest on the steady pitch
        x[n_states(d) - d.actuator_order] = pitch_rad
    if d.setpoint_smoothing:      # the filter at rest on the shift of this operating point
        x[n_states(d) - 1 - d.actuator_order] = float(setpoint_shift(d, pitch_rad, float(min_pitch(d, wind_m_s)), torque_lss_Nm,
                                     omega_rad_s))
    return np.array(x)
