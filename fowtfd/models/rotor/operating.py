"""Steady operating points of rotor plus controller over the wind range, solved in CasADi.

Three regimes, by the controller of :mod:`.controller`:

* minimum speed (``Q_aero(U, Omega_min, theta_min) <= Q_up(Omega_min)``): the torque PI holds
  ``Omega = Omega_min``, the torque is the aerodynamic torque;
* below rated: pitch at its minimum, speed the root of ``Q_aero(U, Omega, theta_min) = Q_up(Omega)``;
* above rated (``Q_aero(U, Omega_r, theta_min) >= Q_r``): rated speed, pitch the root of
  ``Q_aero(U, Omega_r, theta) = Q_r``.

  Each root is bracketed by 50 unrolled bisection steps (a
guaranteed bracket; derivatives stopped) and polished by ``rootfinder('fast_newton')`` so that the
operating point has exact derivatives with respect to ``U`` (implicit function theorem).  The whole
solve is one CasADi ``Function`` ``steady(U)``, mapped over a wind vector for sweeps.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from ...config import Config
from ...errors import InputError
from .aero import RotorAero, aero_loads, rotor_aero
from .controller import ControllerDesign, min_pitch, torque_upper
from .drivetrain import Drivetrain, drivetrain

__all__ = ["OperatingPoint", "RotorModel", "rotor_model", "operating_point", "operating_points",
           "STEADY_OUTPUTS", "check_wind"]

STEADY_OUTPUTS = ("rotor_speed_rad_s", "blade_pitch_rad", "generator_torque_Nm", "aero_torque_Nm",
                  "thrust_N", "aero_power_W", "electrical_power_W", "region", "tsr")


@dataclass(frozen=True)
class OperatingPoint:
    """Steady state of rotor and controller at one mean wind speed (SI; generator torque on the
    high-speed shaft).  ``region`` is 1 (held at minimum speed), 2 (below rated, pitch at its
    minimum) or 3 (rated speed, pitch-regulated)."""

    wind_speed_m_s: float
    rotor_speed_rad_s: float
    blade_pitch_rad: float
    generator_torque_Nm: float
    aero_torque_Nm: float
    thrust_N: float
    aero_power_W: float
    electrical_power_W: float
    region: int
    tsr: float

    def to_dict(self) -> dict:
        return {"wind_speed_m_s": self.wind_speed_m_s,
                "rotor_speed_rpm": self.rotor_speed_rad_s * 30 / math.pi,
                "blade_pitch_deg": math.degrees(self.blade_pitch_rad),
                "generator_torque_Nm": self.generator_torque_Nm,
                "aero_torque_Nm": self.aero_torque_Nm, "aero_power_W": self.aero_power_W,
                "electrical_power_W": self.electrical_power_W, "thrust_N": self.thrust_N,
                "rotor_speed_rad_s": self.rotor_speed_rad_s, "blade_pitch_rad": self.blade_pitch_rad,
                "tip_speed_ratio": self.tsr, "region": self.region}


def _bisect(f, lo, hi, n=50, decreasing=True):
    """Unrolled bisection of a monotone scalar ``f`` on [lo, hi] (symbolic, no derivatives)."""
    for _ in range(n):
        mid = 0.5 * (lo + hi)
        pos = f(mid) > 0
        go_right = pos if decreasing else ca.logic_not(pos)
        lo, hi = ca.if_else(go_right, mid, lo), ca.if_else(go_right, hi, mid)
    return 0.5 * (lo + hi)


def _polish(name, residual, guess, U):
    x, u = ca.MX.sym("x"), ca.MX.sym("u")
    g = ca.Function(f"{name}_residual", [x, u], [residual(x, u)])
    rf = ca.rootfinder(f"{name}_newton", "fast_newton", g,
                       {"abstol": 1e-10, "max_iter": 20, "error_on_fail": False})
    return rf(ca.stop_diff(guess, 1), U)


def steady_function(aero: RotorAero, d: ControllerDesign) -> ca.Function:
    """``steady(U) -> [Omega, theta, Q_gen_hss, Q_aero, T, P_aero, P_el, region, tsr]``."""
    U = ca.MX.sym("U")
    R = aero.radius_m
    th_min, om_r = min_pitch(d, U), d.omega_rated_rad_s
    tsr_max = float(aero.tables.tsr[-1])

    def q_aero(om, th, u):
        return aero_loads(aero, u, om, th)["torque"]

    # torque balances; decreasing in Omega (theta) above the rotor's torque peak
    f2 = lambda om, u: q_aero(om, min_pitch(d, u), u) - torque_upper(d, om)   # noqa: E731
    f3 = lambda th, u: q_aero(om_r, th, u) - d.rated_torque_Nm             # noqa: E731
    om_min = d.omega_min_rad_s
    region3 = q_aero(om_r, th_min, U) >= d.rated_torque_Nm
    region1 = f2(om_min, U) <= 0
    om_hi = ca.fmin(om_r, tsr_max * U / R)
    om2 = _polish("steady_speed", f2, _bisect(lambda om: f2(om, U), om_min, om_hi), U)
    om2 = ca.if_else(region1, om_min, om2)
    th3 = _polish("steady_pitch", f3, _bisect(lambda th: f3(th, U), th_min, d.pitch_max_rad), U)
    om = ca.if_else(region3, om_r, om2)
    th = ca.if_else(region3, th3, th_min)
    loads = aero_loads(aero, U, om, th)
    q_gen = ca.if_else(region3, d.rated_torque_Nm, ca.if_else(region1, loads["torque"],
                                                               torque_upper(d, om)))
    out = ca.vertcat(om, th, q_gen / d.gearbox_ratio, loads["torque"], loads["thrust"],
                     loads["power"], d.generator_efficiency * q_gen * om,
                     ca.if_else(region3, 3, ca.if_else(region1, 1, 2)), loads["tsr"])
    return ca.Function("steady", [U], [out], ["U"], ["out"])


@dataclass(frozen=True)
class RotorModel:
    """Everything the rotor needs at run time, built once per configuration."""

    config: Config
    aero: RotorAero
    drivetrain: Drivetrain
    design: ControllerDesign
    steady: ca.Function


def _optimal_gain(aero: RotorAero, pitch: float) -> tuple[float, float, float]:
    tsr = np.linspace(aero.tables.tsr[0], aero.tables.tsr[-1], 2001)
    cp = np.asarray(aero.cp(np.vstack([tsr, np.full_like(tsr, pitch)]))).ravel()
    k = int(np.argmax(cp))
    K = 0.5 * aero.air_density_kg_m3 * math.pi * aero.radius_m**5 * cp[k] / tsr[k] ** 3
    return float(K), float(cp[k]), float(tsr[k])


def _schedule(aero: RotorAero, d: ControllerDesign, dt: Drivetrain, steady: ca.Function,
              winds: np.ndarray) -> ControllerDesign:
    """Pitch-loop gains at the above-rated operating points (module docstring of .controller)."""
    om, th, U = ca.MX.sym("om"), ca.MX.sym("th"), ca.MX.sym("U")
    q = aero_loads(aero, U, om, th)["torque"]
    q_gen_slope = (-d.rated_mech_power_W / om**2) if d.constant_power else 0.0
    ab = ca.Function("ab", [U, om, th], [ca.jacobian(q, om) - q_gen_slope, ca.jacobian(q, th)])
    J = dt.total_inertia_kg_m2
    wn, z = d.natural_frequency_rad_s, d.damping_ratio
    pts, kp, ki = [], [], []
    for u in winds:
        out = np.asarray(steady(u)).ravel()
        if out[7] != 3:
            continue
        a, b = (float(v) for v in ab(u, out[0], out[1]))
        pts.append(float(out[1]))
        # K_p < 0 would be needed where the rotor's own aerodynamic damping already exceeds
        # 2 zeta w_n J (high winds): clip at 0, the loop is then more damped than zeta
        kp.append(max(-(2 * z * wn * J + a) / b, 0.0))
        ki.append(-J * wn**2 / b)
    order = np.argsort(pts)
    return dataclasses.replace(d, schedule_pitch_rad=tuple(np.array(pts)[order]),
                               kp_s=tuple(np.array(kp)[order]), ki=tuple(np.array(ki)[order]))


def _min_pitch_schedule(aero: RotorAero, d: ControllerDesign, c) -> ControllerDesign:
    """The minimum-pitch schedule over wind speed, on a 0.05 m/s grid.

    * The DTU controller's table (``[controller] min_pitch_table_*``, its ``wpdata.100``:
      HAWCStab2's power-optimal pitch at the minimum rotor speed, 2.68 / 1.90 / 0.86 deg at
      4 / 5 / 6 m/s, 0 from 7 m/s): what keeps the thrust at low winds within 3 % of HAWCStab2's
      (0 deg gave +14 % at 5 m/s).
    * Near rated (``min_pitch_max_cp_near_rated``): wherever the steady rotor speed reaches the
      torque-limited region (``K Omega^2 >= Q_r``) or rated speed, the floor is raised to the
      pitch of maximum Cp (= maximum torque) at the steady tip-speed ratio.  At rated speed and just above rated wind
      the tip-speed ratio falls below the optimum, where the maximum-Cp pitch of this rigid rotor
      is positive (0.6 deg at 11.5 m/s).  Below it, pitching up *raises* the torque
      (dQ/dtheta > 0): the speed loop's sign is reversed, and with a 0 deg floor the steady pitch
      jumps from 0 to 1.35 deg at rated.  With this floor the pitch loop only works where
      dQ/dtheta < 0 and the steady pitch is continuous through rated.  In region 1 (minimum speed)
      the pitch loop is idle and the table alone holds."""
    if c.min_pitch_table_wind_m_s:
        d = dataclasses.replace(d, min_pitch_wind_m_s=c.min_pitch_table_wind_m_s,
                                min_pitch_table_rad=tuple(math.radians(v)
                                                          for v in c.min_pitch_table_deg))
    if not c.min_pitch_max_cp_near_rated:
        return d
    steady = steady_function(aero, d)
    winds = np.arange(c.cut_in_wind_m_s, c.cut_out_wind_m_s + 1e-9, 0.05)
    out = np.asarray(steady.map(len(winds))(winds.reshape(1, -1)))
    th = np.radians(np.arange(-4.0, 15.0 + 1e-9, 0.01))
    om_limited = math.sqrt(d.rated_torque_Nm / d.optimal_gain_Nm_s2)
    base = np.asarray(ca.Function("m", [U := ca.MX.sym("U")], [min_pitch(d, U)]).map(
        len(winds))(winds.reshape(1, -1))).ravel()
    table = []
    for k in range(len(winds)):
        floor = float(base[k])
        if out[0, k] >= om_limited * (1 - 1e-6):
            tsr = float(out[8, k])
            # the torque's peak over pitch at this tip-speed ratio (the Cq table, which the
            # loads use: its peak lies up to 0.15 deg from the separately interpolated Cp's)
            cq = np.asarray(aero.cq(np.vstack([np.full_like(th, tsr), th]))).ravel()
            floor = max(floor, float(th[int(np.argmax(cq))]))
        table.append(floor)
    return dataclasses.replace(d, min_pitch_wind_m_s=tuple(float(u) for u in winds),
                               min_pitch_table_rad=tuple(table))


@lru_cache(maxsize=8)
def rotor_model(config: Config) -> RotorModel:
    """Table, drivetrain, controller design (gains scheduled) and steady solver of ``config``."""
    aero = rotor_aero(config)
    c, dtc = config.controller, drivetrain(config)
    om_r = c.rated_rotor_speed_rpm * math.pi / 30
    p_mech = c.rated_power_W / c.generator_efficiency
    K = c.optimal_torque_gain_Nm_s2 or _optimal_gain(aero, math.radians(c.min_pitch_deg))[0]
    d = ControllerDesign(
        omega_min_rad_s=c.min_rotor_speed_rpm * math.pi / 30, omega_rated_rad_s=om_r,
        optimal_gain_Nm_s2=K, rated_torque_Nm=p_mech / om_r, rated_mech_power_W=p_mech,
        torque_kp_Nm_s=c.torque_pi_kp_Nm_s, torque_ki_Nm=c.torque_pi_ki_Nm,
        constant_power=c.above_rated == "constant_power",
        generator_efficiency=c.generator_efficiency, gearbox_ratio=config.drivetrain.gearbox_ratio,
        pitch_min_rad=math.radians(c.min_pitch_deg), pitch_max_rad=math.radians(c.max_pitch_deg),
        filter_rad_s=2 * math.pi * c.speed_filter_frequency_Hz,
        filter_damping=c.speed_filter_damping,
        natural_frequency_rad_s=c.pitch_natural_frequency_rad_s,
        damping_ratio=c.pitch_damping_ratio, wind_filter_s=c.min_pitch_wind_filter_s,
        ramp_slope_Nm_s=c.torque_ramp_slope_Nm_s,
        floating_gain_s=c.floating_feedback_gain_s, floating_wind_m_s=c.floating_feedback_wind_m_s,
        floating_signal=c.floating_feedback_signal,
        floating_lowpass_rad_s=c.floating_feedback_lowpass_rad_s,
        floating_lowpass_damping=c.floating_feedback_lowpass_damping,
        floating_highpass_rad_s=c.floating_feedback_highpass_rad_s,
        floating_notch_rad_s=c.floating_feedback_notch_rad_s,
        floating_notch_beta_num=c.floating_feedback_notch_beta_num,
        floating_notch_beta_den=c.floating_feedback_notch_beta_den,
        setpoint_smoothing=c.setpoint_smoothing,
        smoother_torque_gain=c.setpoint_smoother_torque_gain,
        smoother_pitch_gain=c.setpoint_smoother_pitch_gain,
        smoother_corner_rad_s=c.setpoint_smoother_corner_rad_s,
        actuator_order={"none": 0, "first_order": 1, "second_order": 2}[c.pitch_actuator],
        actuator_rad_s=c.pitch_actuator_corner_rad_s,
        actuator_damping=c.pitch_actuator_damping)
    d = _min_pitch_schedule(aero, d, c)
    steady = steady_function(aero, d)
    winds = np.linspace(c.cut_in_wind_m_s, c.cut_out_wind_m_s, 43)
    if c.pitch_schedule_deg:      # an explicit schedule (fowtfd tune's, or a deck's)
        d = dataclasses.replace(d, schedule_pitch_rad=tuple(math.radians(v)
                                                            for v in c.pitch_schedule_deg),
                                kp_s=c.pitch_kp_s, ki=c.pitch_ki)
    else:
        d = _schedule(aero, d, dtc, steady, winds)
    return RotorModel(config=config, aero=aero, drivetrain=dtc, design=d, steady=steady)


def check_wind(config: Config, winds) -> None:
    """Raise :class:`InputError` unless every wind speed of ``winds`` [m/s] lies within the
    operating range, cut-in to cut-out (where a steady operating point exists)."""
    c = config.controller
    for u in winds:
        if not (math.isfinite(u) and c.cut_in_wind_m_s <= u <= c.cut_out_wind_m_s):
            raise InputError("wind_speed_m_s", float(u), f"within the operating range "
                             f"[{c.cut_in_wind_m_s}, {c.cut_out_wind_m_s}] m/s (cut-in to cut-out)")


def operating_points(config: Config, winds) -> list[OperatingPoint]:
    """Steady operating points at each wind speed of ``winds`` [m/s] (one mapped CasADi call)."""
    winds = np.atleast_1d(np.asarray(winds, dtype=float))
    check_wind(config, winds)
    model = rotor_model(config)
    out = np.asarray(model.steady.map(len(winds))(winds.reshape(1, -1)))
    ops = []
    for k, u in enumerate(winds):
        o = out[:, k]
        model.aero.tables.check_range(o[8], o[1])
        ops.append(OperatingPoint(wind_speed_m_s=float(u), rotor_speed_rad_s=float(o[0]),
                                  blade_pitch_rad=float(o[1]), generator_torque_Nm=float(o[2]),
                                  aero_torque_Nm=float(o[3]), thrust_N=float(o[4]),
                                  aero_power_W=float(o[5]), electrical_power_W=float(o[6]),
                                  region=int(round(o[7])), tsr=float(o[8])))
    return ops


def operating_point(config: Config, wind_m_s: float) -> OperatingPoint:
    return operating_points(config, [wind_m_s])[0]
