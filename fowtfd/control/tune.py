"""``tune``: the whole design on the configuration's exact linear models, and its checks.

1. The open-loop linear models at every wind of the grid (:func:`.plant.operating_models`).
2. The pitch PI schedule (:mod:`.pitch`), the below-rated torque controller (:mod:`.torque`).
3. The floating feedback gain at each pitch-regulated wind on the coupled loop (:mod:`.floating`),
   with the tuned pitch loop; the set-point smoother and the minimum-pitch schedule are the
   configuration's, carried over.
4. The checks (:mod:`.checks`) of the tuned controller and, for comparison, of the
   configuration's own (and of a DISCON.IN's gains, if given: the deck's ROSCO tuning).

The result's :meth:`TuneResult.to_dict` is the command's JSON; the export is :mod:`.discon_export`.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

import numpy as np

from ..config import Config
from ..errors import InputError
from ..models.rotor.controller import ControllerDesign
from .checks import OMEGA, LoopResponse, WindCheck, check_wind, loop_at_pitch
from .floating import FloatingDesign, design_with, floating_design, rosco_float_gain
from .pitch import PitchSchedule, deck_pitch_gains, pitch_schedule, rosco_table_schedule
from .plant import OperatingModel, design_of, operating_models
from .settings import TuneSettings
from .torque import TorqueDesign, torque_design

__all__ = ["TuneResult", "deck_design", "targets", "tune"]


@dataclass
class TuneResult:
    """What ``tune`` designed and what the checks found."""

    config: Config
    settings: TuneSettings
    models: list[OperatingModel]
    pitch: PitchSchedule
    torque: TorqueDesign
    floating: FloatingDesign | None
    design: ControllerDesign                     # the tuned controller (fowtfd's)
    checks: list[WindCheck]
    baseline_checks: dict = field(default_factory=dict)   # name -> list[WindCheck]
    deck: dict = field(default_factory=dict)      # the DISCON.IN's gains, if given
    seconds: dict = field(default_factory=dict)
    curves: list = field(default_factory=list)    # Nyquist curves of the pitch loop (figures)

    @property
    def winds(self) -> np.ndarray:
        return np.array([m.wind_m_s for m in self.models])

    def to_dict(self) -> dict:
        out = {"winds_m_s": self.winds.tolist(), "pitch": self.pitch.to_dict(),
               "torque": self.torque.to_dict(),
               "floating": self.floating.to_dict() if self.floating is not None else None,
               "checks": [c.to_dict() for c in self.checks],
               "targets": targets(self.checks, self.models, self.settings),
               "baselines": {k: {"targets": targets(v, self.models, self.settings),
                                 "checks": [c.to_dict() for c in v]}
                             for k, v in self.baseline_checks.items()},
               "deck": {k: (v.tolist() if isinstance(v, np.ndarray) else v)
                        for k, v in self.deck.items()},
               "seconds": self.seconds}
        return out


def _unchanged(mode: dict, m: OperatingModel) -> bool:
    """Whether a closed-loop mode is one of the plant's own (pitch and torque held), unmoved by
    the controller (within 1 % of an open-loop eigenvalue)."""
    lam = complex(*mode["eigenvalue"])
    ol = np.linalg.eigvals(m.lin.A)
    return bool(np.min(np.abs(ol - lam)) <= 0.01 * abs(lam))


def targets(checks: list[WindCheck], models: list[OperatingModel], s: TuneSettings) -> dict:
    """The issue's targets over the winds: every mode above ``min_mode_frequency_Hz`` with
    ``zeta >= damping_target`` (the failing ones listed, each marked whether the controller moves
    it at all), and the disk margin at every pitch-regulated wind."""
    fails = []
    for c, m in zip(checks, models):
        for md in c.modes:
            if md["damping_ratio"] < s.damping_target:
                fails.append({"wind_m_s": c.wind_m_s, "mode": md["name"],
                              "frequency_hz": md["frequency_hz"],
                              "damping_ratio": md["damping_ratio"],
                              "plant_mode_unmoved_by_controller": _unchanged(md, m)})
    moved = [f for f in fails if not f["plant_mode_unmoved_by_controller"]]
    dm = [c.disk_margin for c in checks if c.disk_margin is not None]
    low = [c.wind_m_s for c in checks if c.disk_margin is not None and not c.disk_ok]
    unstable = [{"wind_m_s": c.wind_m_s, **u} for c in checks for u in c.unstable_modes]
    return {"unstable_modes": unstable, "damping_target": s.damping_target, "min_mode_frequency_Hz": s.min_mode_frequency_Hz,
            "damping_met": not fails, "damping_met_by_controller_modes": not moved,
            "modes_below_target": fails,
            "disk_margin_target": s.disk_margin_target, "disk_margin_met": not low,
            "disk_margin_min": min(dm) if dm else None, "disk_margin_low_winds": low,
            "nyquist_consistent": all(c.nyquist.get("consistent", True) for c in checks)}


#: ROSCO's Fl_Mode of each floating feedback signal (``[controller] floating_feedback_signal``)
_FL_MODE = {"translational": 1, "rotational": 2}


def deck_design(d: ControllerDesign, discon) -> tuple[ControllerDesign, dict]:
    """``d`` with a DISCON.IN's pitch gains and floating gain (the deck's ROSCO tuning run in
    fowtfd's controller) and the DISCON.IN's numbers."""
    ang, kp, ki = deck_pitch_gains(discon)
    gb = d.gearbox_ratio
    info = {"PC_GS_angles_rad": ang, "PC_GS_KP_s": kp, "PC_GS_KI": ki,
            "VS_KP_Nm_s": discon.number("VS_KP"), "VS_KI_Nm": discon.number("VS_KI"),
            "VS_Rgn2K_Nm_s2": discon.number("VS_Rgn2K"), "file": str(discon.path)}
    out = design_with(d, pitch=(ang, -gb * kp, -gb * ki))
    if int(discon.number("Fl_Mode", 0)) == _FL_MODE[d.floating_signal]:
        fl = np.atleast_1d(np.asarray(discon["Fl_Kp"], float))
        u = np.atleast_1d(np.asarray(discon.get("Fl_U", [0.0]), float))
        info.update({"Fl_Kp_s": fl, "Fl_U_m_s": u})
        if d.floating_feedback:
            out = design_with(out, floating=(u[:len(fl)], -fl))
    return out, info


def _check_all(d, models, s) -> list[WindCheck]:
    return [check_wind(d, m, min_hz=s.min_mode_frequency_Hz, damping_target=s.damping_target,
                       disk_target=s.disk_margin_target) for m in models]


def _curves(designs: dict, models: list[OperatingModel], n: int = 3) -> list[dict]:
    """Nyquist curves of the pitch loop of each design at ``n`` pitch-regulated winds spread
    over the range."""
    above = [m for m in models if m.region == 3]
    pick = [above[i] for i in np.unique(np.round(np.linspace(0, len(above) - 1, n)).astype(int))]
    w = OMEGA
    out = []
    for name, d in designs.items():
        for m in pick:
            r = LoopResponse(loop_at_pitch(d, m))(1j * w)
            out.append({"name": name, "wind_m_s": m.wind_m_s, "real": r.real.tolist(),
                        "imag": r.imag.tolist()})
    return out


def tune(config: Config, settings: TuneSettings | None = None, *, ident=None, db=None,
         discon=None, progress=None) -> TuneResult:
    """Design and check the controller of ``config`` (module docstring).

    Parameters
    ----------
    config : Config
        The configuration (its controller's structure, filters, smoother, minimum pitch).
    settings : TuneSettings, optional
        The design's and the checks' settings (default: the defaults).
    ident, db : optional
        The identification and the hydrodynamic database (default: the configuration's).
    discon : DeckFile, optional
        A DISCON.IN (:func:`fowtfd.importers.deck.read_discon`) whose gains are compared with
        and checked too (the deck's ROSCO tuning).
    progress : callable, optional
        Takes a line of text at each step.

    Returns
    -------
    TuneResult
        The design, the checks, the baselines' checks and the timings.
    """
    s = settings or TuneSettings()
    say = progress or (lambda _msg: None)
    c = config.controller
    t0 = time.perf_counter()
    if s.pitch_plant == "rosco_table" and discon is None:
        raise InputError("tune.pitch_plant", s.pitch_plant, "a DISCON.IN (--discon, or an "
                         "imported configuration's) whose Cp table and WE_* numbers to use")
    lo = max(c.cut_in_wind_m_s, s.wind_min_m_s)
    if lo >= c.cut_out_wind_m_s:
        raise InputError("tune.wind_min_m_s", s.wind_min_m_s,
                         f"below the cut-out, {c.cut_out_wind_m_s} m/s")
    winds = np.arange(lo, c.cut_out_wind_m_s + 1e-9, s.wind_step_m_s)
    if winds[-1] < c.cut_out_wind_m_s - 1e-9:
        winds = np.append(winds, c.cut_out_wind_m_s)
    say(f"[tune] linear models at {len(winds)} winds, {winds[0]:g}-{winds[-1]:g} m/s")
    models = operating_models(config, winds, ident=ident, db=db, drag_points=s.drag_points)
    t1 = time.perf_counter()
    d0 = design_of(config)
    wn = s.pitch_natural_frequency_rad_s or c.pitch_natural_frequency_rad_s
    zeta = s.pitch_damping_ratio or c.pitch_damping_ratio
    if s.pitch_plant == "rosco_table":
        from .rosco_table import rosco_rotor, rosco_turbine  # lazy: scipy

        ps = rosco_table_schedule(rosco_rotor(rosco_turbine(discon)), natural_frequency_rad_s=wn,
                                  damping_ratio=zeta, linear_fit=s.rosco_linear_fit)
    else:
        ps = pitch_schedule(models, natural_frequency_rad_s=wn, damping_ratio=zeta,
                            gearbox_ratio=d0.gearbox_ratio, constant_power=d0.constant_power,
                            rated_mech_power_W=d0.rated_mech_power_W,
                            linear_fit=s.rosco_linear_fit)
    td = torque_design(config, models, natural_frequency_rad_s=s.torque_natural_frequency_rad_s,
                       damping_ratio=s.torque_damping_ratio)
    d = design_with(d0, pitch=(ps.pitch_rad, ps.kp_s, ps.ki))
    fd = None
    if s.floating and d0.floating_feedback:
        say("[tune] the floating feedback gain on the coupled loop")
        # the translational signal's gain [rad s/m] is the rotational one's over the tower
        # height (v = H theta' on the rigid tower): the same search range
        h = config.platform.tower_top_height_m
        per = 1.0 / h if d0.floating_signal == "translational" else 1.0
        fd = floating_design(d, models, target=s.platform_damping_target,
                             gain_max_s=s.floating_gain_max_s * per,
                             points=s.floating_gain_points,
                             disk_target=s.disk_margin_target or None)
        fd = dataclasses.replace(fd, rosco_fl_kp=rosco_float_gain(models, h) * per)
        d = design_with(d, floating=(fd.wind_m_s, fd.gain_s))
    t2 = time.perf_counter()
    say("[tune] checks of the closed loop at every wind")
    checks = _check_all(d, models, s)
    base = {"configuration": _check_all(d0, models, s)}
    deck, designs = {}, {"tuned": d}
    if discon is not None:
        dd, deck = deck_design(d0, discon)
        base["deck_discon"] = _check_all(dd, models, s)
        designs["deck_discon"] = dd
    curves = _curves(designs, models)
    t3 = time.perf_counter()
    return TuneResult(config=config, settings=s, models=models, pitch=ps, torque=td,
                      floating=fd, design=d, checks=checks, baseline_checks=base, deck=deck,
                      seconds={"models": t1 - t0, "design": t2 - t1, "checks": t3 - t2,
                               "total": t3 - t0}, curves=curves)
