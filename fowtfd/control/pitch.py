r"""The pitch PI gain schedule by pole placement on the exact first-order rotor model.

Above rated, the rotor-speed row of the exact linearization (:mod:`.plant`) with the platform
held, and the torque law closed (constant torque: no slope; constant power
``Q_hss = P / (N_g Omega)``: ``dQ_hss/dOmega = -P / (N_g Omega^2)``), is

.. math:: \Delta\dot\Omega = A\,\Delta\Omega + B_\beta\,\Delta\beta, \qquad
    A = \frac{\partial \dot\Omega}{\partial\Omega} + \frac{\partial\dot\Omega}{\partial Q_{hss}}
        \frac{d Q_{hss}}{d\Omega}, \quad B_\beta = \frac{\partial\dot\Omega}{\partial\beta} < 0.

ROSCO's convention (its toolbox, ``rosco/toolbox/controller.py``: ``Controller.tune_controller``
and ``ControllerTypes.second_order_PI``; Abbas et al. 2022, Wind Energ. Sci. 7, 53-73,
doi:10.5194/wes-7-53-2022, eq. 26 and section 3): the speed error is reference minus measured
generator speed, ``beta = K_p e + K_i \int e``, so the closed loop
``s^2 + (B K_p - A) s + B K_i`` matches ``s^2 + 2 zeta omega_n s + omega_n^2`` with

.. math:: K_p = \frac{2\zeta\omega_n + A}{B}, \qquad K_i = \frac{\omega_n^2}{B}

on the generator speed (``B = N_g B_beta``): both negative where ``B < 0``.  ROSCO first fits
``A`` and ``B`` by straight lines in wind speed (``second_order_PI(linearize=True)``) and writes
the gains against its steady pitch (``PC_GS_angles``, ``PC_GS_KP``, ``PC_GS_KI``).  fowtfd's
controller (:mod:`fowtfd.models.rotor.controller`) has the opposite error, on the low-speed shaft:
``K_p^{fowtfd} = -N_g K_p^{ROSCO}``, ``K_i^{fowtfd} = -N_g K_i^{ROSCO}``.  ROSCO does not clip a
proportional gain of the other sign (high winds, where the rotor's own damping exceeds
``2 zeta omega_n``); neither does this.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .plant import OperatingModel

__all__ = ["PitchSchedule", "deck_pitch_gains", "pitch_schedule", "rosco_pitch_gains",
           "rosco_table_schedule"]


@dataclass(frozen=True)
class PitchSchedule:
    """The pitch PI's gains at the above-rated winds (fowtfd's and ROSCO's signs)."""

    wind_m_s: np.ndarray
    pitch_rad: np.ndarray
    A: np.ndarray                 # 1/s, the first-order rotor model (as used: fitted or not)
    B_pitch: np.ndarray           # 1/s^2, d Omega'/d beta (low-speed shaft)
    A_raw: np.ndarray             # each wind's own
    B_raw: np.ndarray
    kp_s: np.ndarray              # fowtfd: rad per rad/s (low-speed shaft), error Omega - Omega_r
    ki: np.ndarray                # fowtfd: rad per rad
    gearbox_ratio: float
    natural_frequency_rad_s: float
    damping_ratio: float
    linear_fit: bool

    @property
    def rosco_kp(self) -> np.ndarray:
        """ROSCO's ``PC_GS_KP`` [s] (generator speed, error reference minus speed)."""
        return -self.kp_s / self.gearbox_ratio

    @property
    def rosco_ki(self) -> np.ndarray:
        """ROSCO's ``PC_GS_KI`` [-]."""
        return -self.ki / self.gearbox_ratio

    def to_dict(self) -> dict:
        return {"wind_m_s": self.wind_m_s.tolist(), "pitch_deg": np.degrees(self.pitch_rad).tolist(),
                "A_per_s": self.A.tolist(), "B_pitch_per_s2": self.B_pitch.tolist(),
                "A_raw_per_s": self.A_raw.tolist(), "B_raw_per_s2": self.B_raw.tolist(),
                "PC_GS_KP_s": self.rosco_kp.tolist(), "PC_GS_KI": self.rosco_ki.tolist(),
                "natural_frequency_rad_s": self.natural_frequency_rad_s,
                "damping_ratio": self.damping_ratio, "linear_fit": self.linear_fit}


def rosco_pitch_gains(A, B_gen, zeta, omega_n):
    """ROSCO's ``second_order_PI``: ``K_p = (2 zeta omega_n + A) / B``, ``K_i = omega_n^2 / B``
    (``B`` per rad/s of generator speed; module docstring)."""
    A, B_gen = np.asarray(A, float), np.asarray(B_gen, float)
    return (2 * zeta * omega_n + A) / B_gen, omega_n**2 / B_gen


def _torque_slope(m: OperatingModel, constant_power: bool, rated_mech_power_W: float,
                  gb: float) -> float:
    """``dQ_hss/dOmega`` of the above-rated torque law at ``m`` [N m s]."""
    return -rated_mech_power_W / (gb * m.omega_rad_s**2) if constant_power else 0.0


def pitch_schedule(models: list[OperatingModel], *, natural_frequency_rad_s: float,
                   damping_ratio: float, gearbox_ratio: float, constant_power: bool,
                   rated_mech_power_W: float, linear_fit: bool = True) -> PitchSchedule:
    """The gain schedule at the pitch-regulated (region 3) points of ``models``.

    Parameters
    ----------
    models : list of OperatingModel
        The open-loop linear models (:func:`.plant.operating_models`).
    natural_frequency_rad_s, damping_ratio : float
        The closed loop's ``omega_n`` and ``zeta`` (ROSCO's ``omega_pc``, ``zeta_pc``).
    gearbox_ratio : float
        ``N_g`` (ROSCO's gains are on the generator speed).
    constant_power : bool
        The above-rated torque law (its slope enters ``A``).
    rated_mech_power_W : float
        The rated mechanical power of the constant-power law.
    linear_fit : bool
        ROSCO's straight-line fit of ``A`` and ``B`` over wind first.

    Returns
    -------
    PitchSchedule

    Raises
    ------
    InputError
        With fewer than two pitch-regulated points.

    Notes
    -----
    Module docstring; Abbas et al. (2022), doi:10.5194/wes-7-53-2022; ROSCO's
    ``rosco/toolbox/controller.py``.
    """
    above = [m for m in models if m.region == 3]
    if len(above) < 2:
        raise InputError("tune.wind_step_m_s", len(above), "a wind grid with at least two "
                         "pitch-regulated (above-rated) points")
    u = np.array([m.wind_m_s for m in above])
    A = np.array([m.A_rotor + m.B_torque * _torque_slope(m, constant_power, rated_mech_power_W,
                                                         gearbox_ratio) for m in above])
    B = np.array([m.B_pitch for m in above])
    A_use, B_use = A, B
    if linear_fit:                  # ROSCO: np.polyfit(v, A, 1), np.polyfit(v, B, 1)
        A_use, B_use = np.polyval(np.polyfit(u, A, 1), u), np.polyval(np.polyfit(u, B, 1), u)
    kp_r, ki_r = rosco_pitch_gains(A_use, gearbox_ratio * B_use, damping_ratio,
                                   natural_frequency_rad_s)
    pitch = np.array([m.pitch_rad for m in above])
    keep = np.concatenate([[True], np.diff(pitch) > 1e-6])     # a schedule strictly increasing
    return PitchSchedule(wind_m_s=u[keep], pitch_rad=pitch[keep], A=A_use[keep],
                         B_pitch=B_use[keep], A_raw=A[keep], B_raw=B[keep],
                         kp_s=-gearbox_ratio * kp_r[keep], ki=-gearbox_ratio * ki_r[keep],
                         gearbox_ratio=gearbox_ratio,
                         natural_frequency_rad_s=natural_frequency_rad_s,
                         damping_ratio=damping_ratio, linear_fit=linear_fit)


def rosco_table_schedule(rotor, *, natural_frequency_rad_s: float, damping_ratio: float,
                         linear_fit: bool = True) -> PitchSchedule:
    """The schedule of ROSCO's own rotor model (:func:`.rosco_table.rosco_rotor`: a DISCON.IN's
    Cp table and turbine numbers, not fowtfd's plant) by the same pole placement: what
    reproduces the deck's ``PC_GS_KP``/``PC_GS_KI`` (``TuneSettings.pitch_plant =
    "rosco_table"``; docs/tune.md)."""
    u, A, gb = rotor.wind_m_s, rotor.A, rotor.turbine.gearbox_ratio
    B = rotor.B_gen / gb                                    # low-speed shaft, as pitch_schedule
    A_use, B_use = A, B
    if linear_fit:                  # ROSCO: np.polyfit(v, A, 1), np.polyfit(v, B, 1)
        A_use, B_use = np.polyval(np.polyfit(u, A, 1), u), np.polyval(np.polyfit(u, B, 1), u)
    kp_r, ki_r = rosco_pitch_gains(A_use, gb * B_use, damping_ratio, natural_frequency_rad_s)
    keep = np.concatenate([[True], np.diff(rotor.pitch_rad) > 1e-6])
    return PitchSchedule(wind_m_s=u[keep], pitch_rad=rotor.pitch_rad[keep], A=A_use[keep],
                         B_pitch=B_use[keep], A_raw=A[keep], B_raw=B[keep],
                         kp_s=-gb * kp_r[keep], ki=-gb * ki_r[keep], gearbox_ratio=gb,
                         natural_frequency_rad_s=natural_frequency_rad_s,
                         damping_ratio=damping_ratio, linear_fit=linear_fit)


def deck_pitch_gains(discon) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(PC_GS_angles [rad], PC_GS_KP [s], PC_GS_KI [-])`` of a DISCON.IN
    (:func:`fowtfd.importers.deck.read_discon`), checked against ``PC_GS_n``."""
    n = int(discon.number("PC_GS_n"))
    cols = [np.atleast_1d(np.asarray(discon[k], float))
            for k in ("PC_GS_angles", "PC_GS_KP", "PC_GS_KI")]
    for k, c in zip(("PC_GS_angles", "PC_GS_KP", "PC_GS_KI"), cols):
        if len(c) != n:
            raise InputError(discon.where(k), len(c), f"PC_GS_n = {n} values")
    return tuple(cols)
