r"""ROSCO's toolbox's own rigid first-order rotor model, from a DISCON.IN and its Cp table: what
reproduces a deck's ``PC_GS_KP``/``PC_GS_KI`` (``fowtfd tune --pitch-plant rosco_table``).

The method (read from NREL/ROSCO's toolbox, commit ``fc11f439``: ``rosco/toolbox/controller.py``
``Controller.tune_controller`` and ``ControllerTypes.second_order_PI``,
``rosco/toolbox/turbine.py`` ``RotorPerformance``; Abbas et al. 2022, Wind Energ. Sci. 7, 53,
doi:10.5194/wes-7-53-2022, eqs. 7 and 26), with every turbine number the DISCON.IN's (ROSCO's
``write_DISCON`` writes them there, ``rosco/toolbox/utilities.py``):

* ``J`` = ``WE_Jtot`` (the tuning yaml's rotor inertia + ``N_g^2 GenIner``), ``R`` =
  ``WE_BladeRadius`` (ElastoDyn's ``TipRad``), ``rho`` = ``WE_RhoAir``, ``N_g`` =
  ``WE_GearboxRatio``, ``Omega_r`` = ``PC_RefSpd / N_g``, the minimum pitch ``PC_MinPit``;
  the wind grid ``WE_FOPoles_v`` (ROSCO's ``v``: ``WE_FOPoles_N - PC_GS_n - 1`` points below
  rated, then ``v_rated``, then the ``PC_GS_n`` scheduling winds up to ``v_max``);
* the operating point above rated: ``TSR = Omega_r R / v`` and constant aerodynamic power,
  ``Cp_op = Cp(min pitch, TSR_rated) (TSR / TSR_rated)^3``; the pitch the root of
  ``Cp(beta, TSR) = Cp_op`` above the maximum of ``Cp`` over pitch (cubic spline of the table,
  ``scipy.interpolate.RectBivariateSpline``);
* the gradients: ``numpy.gradient`` of the table (index units), spline-interpolated at the
  operating point and divided by the grid's spacing;
* ``dQ/dbeta = rho pi R^3 v^2 dCp/dbeta / (2 TSR)``, ``dQ/dOmega = rho pi R^4 v (TSR dCp/dTSR -
  Cp) / (2 TSR^2)`` (low-speed shaft), ``A = dQ/dOmega / J`` (plus ``VS_RtPwr / (J Omega_r^2)``
  with ``VS_ConstPower = 1``), ``B = N_g dQ/dbeta / J``; then :func:`.pitch.rosco_pitch_gains`
  after the straight-line fit in wind.

On the IEA 15 MW deck this gives the deck's ``PC_GS_KP``/``PC_GS_KI`` within 0.05 % and its
``WE_FOPoles`` within 0.04 % (``tests/test_tune_rosco_table.py``).  It is not fowtfd's plant: the
deck's ``WE_Jtot`` (312.5e6 kg m^2) is 11.3 % below ElastoDyn's own rotor inertia (3.514e8 in
OpenFAST's linearization, docs/openfast_linearization.md), and the operating points assume the
table's power at ``v_rated`` (docs/tune.md, "Why the tuned KP is 24 % above the deck's").
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError

__all__ = ["RoscoRotor", "RoscoTurbine", "read_rotor_performance", "rosco_rotor",
           "rosco_turbine", "table_torque_derivatives"]


@dataclass(frozen=True)
class RoscoTurbine:
    """The numbers of ROSCO's tuning a DISCON.IN holds (module docstring)."""

    inertia_kg_m2: float
    radius_m: float
    air_density_kg_m3: float
    gearbox_ratio: float
    rated_speed_rad_s: float          # low-speed shaft
    rated_wind_m_s: float
    max_wind_m_s: float
    schedule_points: int              # PC_GS_n
    min_pitch_rad: float
    constant_power: bool
    rated_power_W: float
    perf_file: Path


def rosco_turbine(discon, perf_file: str | Path | None = None) -> RoscoTurbine:
    """ROSCO's turbine numbers from a DISCON.IN (:func:`fowtfd.importers.deck.read_discon`);
    ``perf_file`` default: its ``PerfFileName`` (relative to its folder)."""
    n = int(discon.number("PC_GS_n", lo=2))
    v = np.atleast_1d(np.asarray(discon["WE_FOPoles_v"], float))
    n_all = int(discon.number("WE_FOPoles_N"))
    if len(v) != n_all or n_all < n + 2 or np.any(np.diff(v) <= 0):
        raise InputError(discon.where("WE_FOPoles_v"), len(v), f"WE_FOPoles_N = {n_all} "
                         f"increasing winds, more than PC_GS_n + 1 = {n + 1}")
    ng = discon.number("WE_GearboxRatio", lo=1e-6)
    path = Path(perf_file) if perf_file else discon.file("PerfFileName")
    if not path.exists():
        raise InputError("PerfFileName", str(path), "an existing ROSCO rotor performance file")
    return RoscoTurbine(
        inertia_kg_m2=discon.number("WE_Jtot", lo=1e-6), radius_m=discon.number(
            "WE_BladeRadius", lo=1e-6), air_density_kg_m3=discon.number("WE_RhoAir", lo=1e-6),
        gearbox_ratio=ng, rated_speed_rad_s=discon.number("PC_RefSpd", lo=1e-6) / ng,
        rated_wind_m_s=float(v[n_all - n - 1]), max_wind_m_s=float(v[-1]), schedule_points=n,
        min_pitch_rad=discon.number("PC_MinPit"),
        constant_power=bool(int(discon.number("VS_ConstPower", 0))),
        rated_power_W=discon.number("VS_RtPwr", lo=0.0), perf_file=path)


def read_rotor_performance(path: str | Path):
    """``(pitch [rad], tsr, Cp, Ct, Cq)`` of a ROSCO rotor performance text file (ROSCO's
    ``write_rotorperformance`` layout: the pitch vector in degrees, rows TSR, columns pitch)."""
    path = Path(path)
    lines = path.read_text(errors="replace").splitlines()

    def after(tag):
        for k, s in enumerate(lines):
            if tag in s:
                return k + 1
        raise InputError(path.name, None, f"a ROSCO rotor performance file (no '{tag}' line)")

    at = {tag: after(tag) for tag in ("Pitch angle", "TSR vector", "Power coefficient",
                                      "Thrust coefficient", "Torque coefficient")}
    try:
        pitch = np.radians(np.array(lines[at["Pitch angle"]].split(), float))
        tsr = np.array(lines[at["TSR vector"]].split(), float)
        tables = []
        for tag in ("Power coefficient", "Thrust coefficient", "Torque coefficient"):
            rows = [r for r in lines[at[tag]:] if r.strip()][:len(tsr)]
            tables.append(np.array([r.split() for r in rows], float))
    except ValueError as exc:
        raise InputError(path.name, str(exc)[:80], "numbers in the ROSCO table") from None
    for t in tables:
        if t.shape != (len(tsr), len(pitch)):
            raise InputError(path.name, t.shape, f"tables of {len(tsr)} x {len(pitch)}")
    return (pitch, tsr, *tables)


class _Surface:
    """A Cp surface with ROSCO's spline and its index-unit gradients (module docstring)."""

    def __init__(self, table, pitch, tsr):
        from scipy.interpolate import RectBivariateSpline  # lazy: start-up time

        self.pitch, self.tsr = pitch, tsr
        g_tsr, g_pitch = np.gradient(table)
        self.f = RectBivariateSpline(pitch, tsr, table.T)
        self.f_b = RectBivariateSpline(pitch, tsr, g_pitch.T)
        self.f_l = RectBivariateSpline(pitch, tsr, g_tsr.T)

    def __call__(self, pitch, tsr):
        return np.squeeze(self.f(pitch, tsr).T)

    def gradient(self, pitch: float, tsr: float) -> tuple[float, float]:
        return (float(self.f_b(pitch, tsr)[0, 0]) / (self.pitch[1] - self.pitch[0]),
                float(self.f_l(pitch, tsr)[0, 0]) / (self.tsr[1] - self.tsr[0]))


@dataclass(frozen=True)
class RoscoRotor:
    """ROSCO's rotor model at its ``PC_GS_n`` scheduling winds."""

    wind_m_s: np.ndarray
    tsr: np.ndarray
    pitch_rad: np.ndarray
    cp: np.ndarray
    dq_domega_Nm_s: np.ndarray       # low-speed shaft
    dq_dbeta_Nm: np.ndarray
    A: np.ndarray                    # 1/s
    B_gen: np.ndarray                # generator speed: N_g dQ/dbeta / J [1/s^2]
    turbine: RoscoTurbine


def rosco_rotor(t: RoscoTurbine) -> RoscoRotor:
    """ROSCO's operating points and first-order rotor model (module docstring)."""
    pitch_grid, tsr_grid, cp_table, _, _ = read_rotor_performance(t.perf_file)
    cp = _Surface(cp_table, pitch_grid, tsr_grid)
    R, rho, om = t.radius_m, t.air_density_kg_m3, t.rated_speed_rad_s
    v = np.linspace(t.rated_wind_m_s, t.max_wind_m_s, t.schedule_points + 1)[1:]
    tsr_r = om * R / t.rated_wind_m_s
    tsr = om * R / v
    cp_op = float(cp(t.min_pitch_rad, tsr_r)) * (tsr / tsr_r) ** 3
    pitch, dcp_b, dcp_l = (np.empty_like(v) for _ in range(3))
    for i in range(len(v)):
        row = np.atleast_1d(cp(pitch_grid, tsr[i]))
        k = int(np.argmax(row))
        cp_op[i] = np.clip(cp_op[i], row[k:].min(), row[k:].max())
        order = np.argsort(row[k:])
        pitch[i] = max(t.min_pitch_rad, float(np.interp(cp_op[i], row[k:][order],
                                                        pitch_grid[k:][order])))
        dcp_b[i], dcp_l[i] = cp.gradient(pitch[i], tsr[i])
    half = 0.5 * rho * np.pi * R**3 * v**2
    dq_b = half * dcp_b / tsr                                   # Abbas et al. eq. 26
    dq_o = half * (dcp_l * tsr - cp_op) / tsr**2 * R / v        # eq. 7, d lambda/d Omega = R/v
    A = dq_o / t.inertia_kg_m2
    if t.constant_power:
        A = A + t.rated_power_W / (t.inertia_kg_m2 * om**2)
    return RoscoRotor(wind_m_s=v, tsr=tsr, pitch_rad=pitch, cp=cp_op, dq_domega_Nm_s=dq_o,
                      dq_dbeta_Nm=dq_b, A=A, B_gen=t.gearbox_ratio * dq_b / t.inertia_kg_m2,
                      turbine=t)


def table_torque_derivatives(t: RoscoTurbine, wind_m_s, rotor_speed_rad_s, pitch_rad):
    """``(dQ/dOmega [N m s], dQ/dbeta [N m/rad])`` of the table at any points, ROSCO's way
    (its gradients and formulas, the surface's own ``Cp`` there)."""
    pitch_grid, tsr_grid, cp_table, _, _ = read_rotor_performance(t.perf_file)
    cp = _Surface(cp_table, pitch_grid, tsr_grid)
    v, om, b = (np.atleast_1d(np.asarray(x, float)) for x in (wind_m_s, rotor_speed_rad_s,
                                                              pitch_rad))
    R = t.radius_m
    tsr = om * R / v
    half = 0.5 * t.air_density_kg_m3 * np.pi * R**3 * v**2
    g = np.array([cp.gradient(bb, ll) for bb, ll in zip(b, tsr)])
    c = np.array([float(cp(bb, ll)) for bb, ll in zip(b, tsr)])
    return half * (g[:, 1] * tsr - c) / tsr**2 * R / v, half * g[:, 0] / tsr
