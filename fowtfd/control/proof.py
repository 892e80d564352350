"""The proof in the time domain: the tuned controller against the deck's ROSCO tuning on fowtfd's
nonlinear plant (:class:`fowtfd.models.simulate.Plant`), the same turbulent runs for both.

Both run fowtfd's controller (:mod:`fowtfd.models.rotor.controller`); they differ only in the
gains: the deck's are its DISCON.IN's ``PC_GS_angles``/``PC_GS_KP``/``PC_GS_KI`` (as the explicit
schedule ``[controller] pitch_schedule_deg``, ``pitch_kp_s = -N_g PC_GS_KP``, ...) and ``Fl_Kp``,
with the configuration's torque gains (the importer's, from the same file); the tuned ones are
:func:`.discon_export.toml_values`.  Each wind: an IEC turbulent field (:func:`run_wind`, the
class and seed given; the same field for both) and the paper's sea (``PAPER_SEA``, the same seed),
the first ``transient_s`` left out.  Measured: the standard deviations of rotor speed, electrical
power and platform pitch, and the blade pitch travel (the sum of ``|d beta|``, the actuator's
duty).  Issue 30's targets: rotor-speed std and platform-pitch std no larger than the deck's,
pitch travel at most 10 % more.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..config import PAPER_SEA, Config
from ..models.inflow.wind import run_wind
from ..models.simulate import Plant
from .discon_export import toml_values
from .pitch import deck_pitch_gains

__all__ = ["deck_config", "run_metrics", "time_domain_proof", "tuned_config"]


def deck_config(config: Config, discon) -> Config:
    """``config`` running the DISCON.IN's pitch schedule and floating gain."""
    ang, kp, ki = deck_pitch_gains(discon)
    gb = config.drivetrain.gearbox_ratio
    c = dataclasses.replace(config.controller, pitch_schedule_deg=tuple(np.degrees(ang)),
                            pitch_kp_s=tuple(-gb * kp), pitch_ki=tuple(-gb * ki))
    mode = {"translational": 1, "rotational": 2}[c.floating_feedback_signal]
    if int(discon.number("Fl_Mode", 0)) == mode and c.floating_feedback_gain_s:
        fl = np.atleast_1d(np.asarray(discon["Fl_Kp"], float))
        u = np.atleast_1d(np.asarray(discon.get("Fl_U", [0.0]), float))
        c = dataclasses.replace(c, floating_feedback_gain_s=tuple(-fl),
                                floating_feedback_wind_m_s=tuple(u) if len(fl) > 1 else ())
    return dataclasses.replace(config, controller=c)


def tuned_config(config: Config, result) -> Config:
    """``config`` running the tuned controller of ``result``."""
    return dataclasses.replace(config, controller=dataclasses.replace(config.controller,
                                                                      **toml_values(result)))


def run_metrics(config: Config, plant: Plant, wind: float, *, seed: int, duration_s: float,
                transient_s: float, turbulence_class: str) -> dict:
    """One turbulent run's statistics after ``transient_s``."""
    field = run_wind(config, wind=wind, duration_s=duration_s, turbulence=turbulence_class,
                     turbulence_seed=seed)
    r = plant.run(wind=field, duration_s=duration_s, seed=seed, hs=PAPER_SEA.hs_m,
                  tp=PAPER_SEA.tp_s)
    o = r.outputs
    k = round(transient_s / r.dt)
    om, q = o["rotor_speed"][k:], o["generator_torque"][k:]
    power = om * q * config.drivetrain.gearbox_ratio * config.controller.generator_efficiency
    return {"rotor_speed_std_rpm": float(np.std(om) * 30 / math.pi),
            "power_std_MW": float(np.std(power) / 1e6),
            "platform_pitch_std_deg": float(np.degrees(np.std(o["pitch"][k:]))),
            "pitch_travel_deg": float(np.degrees(np.abs(np.diff(o["blade_pitch"][k:])).sum())),
            "rotor_speed_max_rpm": float(om.max() * 30 / math.pi)}


def time_domain_proof(config: Config, result, discon, winds, *, seeds=(1,),
                      duration_s: float = 700.0, transient_s: float = 100.0,
                      turbulence_class: str = "B") -> dict:
    """The comparison at each wind of ``winds`` (module docstring), averaged over ``seeds``;
    the ratios tuned / deck and the targets."""
    cfgs = {"deck": deck_config(config, discon), "tuned": tuned_config(config, result)}
    plants = {k: Plant(c) for k, c in cfgs.items()}
    rows = []
    for u in winds:
        m = {k: [run_metrics(cfgs[k], plants[k], float(u), seed=s, duration_s=duration_s,
                             transient_s=transient_s, turbulence_class=turbulence_class)
                 for s in seeds] for k in cfgs}
        mean = {k: {q: float(np.mean([x[q] for x in v])) for q in v[0]} for k, v in m.items()}
        ratio = {q: mean["tuned"][q] / mean["deck"][q] for q in mean["deck"]}
        rows.append({"wind_m_s": float(u), **mean, "ratio": ratio})
    met = {"rotor_speed_std": [r["wind_m_s"] for r in rows
                               if r["ratio"]["rotor_speed_std_rpm"] > 1.0],
           "platform_pitch_std": [r["wind_m_s"] for r in rows
                                  if r["ratio"]["platform_pitch_std_deg"] > 1.0],
           "pitch_travel": [r["wind_m_s"] for r in rows if r["ratio"]["pitch_travel_deg"] > 1.1]}
    return {"winds": rows, "winds_not_met": met, "met": not any(met.values()),
            "seeds": list(seeds), "duration_s": duration_s, "transient_s": transient_s,
            "turbulence_class": turbulence_class, "sea": {"hs_m": PAPER_SEA.hs_m,
                                                          "tp_s": PAPER_SEA.tp_s}}
