"""ROSCO's toolbox's own rotor model from a DISCON.IN and its Cp table
(:mod:`fowtfd.control.rosco_table`, ``fowtfd tune --pitch-plant rosco_table``; issue 30, docs/tune.md
"Why the tuned KP is 24 % above the deck's").

* On the IEA 15 MW deck's DISCON.IN (ROSCO 2.9.4's file, six digits) and its
  ``Cp_Ct_Cq.IEA15MW.txt``, the model gives the file's ``PC_GS_angles``, ``PC_GS_KP``,
  ``PC_GS_KI`` and ``WE_FOPoles`` (ROSCO's ``A``) to 1e-4; OpenFAST's own rotor inertia
  (3.514e8 kg m^2, docs/openfast_linearization.md) for the file's ``WE_Jtot`` moves them by more
  than 10 %, and leaving out ROSCO's straight-line fit by more than 10 % at the first point.
* The attribution that ``benchmarks/rosco_pitch_tuning.py`` committed
  (``tests/data/rosco_tuning/iea15mw_rosco_pitch.json``) is this model's: its first two steps
  recomputed here, its steps' ratios multiply to the whole.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from fowtfd.control.pitch import deck_pitch_gains, rosco_table_schedule
from fowtfd.control.rosco_table import (
    read_rotor_performance,
    rosco_rotor,
    rosco_turbine,
    table_torque_derivatives,
)
from fowtfd.errors import InputError
from fowtfd.importers.deck import read_discon

DATA = Path(__file__).parent / "data"
DISCON = DATA / "iea15mw" / "OpenFAST" / "IEA-15-240-RWT-UMaineSemi" / \
    "IEA-15-240-RWT-UMaineSemi_DISCON.IN"
PERF = DATA / "openfast" / "rosco_we" / "Cp_Ct_Cq.IEA15MW.txt"      # the deck's PerfFileName
ATTRIBUTION = DATA / "rosco_tuning" / "iea15mw_rosco_pitch.json"
OPENFAST_ROTOR_INERTIA = 3.514e8    # docs/openfast_linearization.md, "rotor inertia", 8 m/s


def _schedule(t, fit=True):
    return rosco_table_schedule(rosco_rotor(t), natural_frequency_rad_s=0.2, damping_ratio=1.0,
                                linear_fit=fit)


def _off(ps, kp, ki) -> float:
    """The largest relative miss of ``PC_GS_KP`` (where ``|KP| > 0.05 s``: it crosses zero at
    22 m/s) and ``PC_GS_KI``."""
    big = np.abs(kp) > 0.05
    return float(max(np.max(np.abs(ps.rosco_kp[big] / kp[big] - 1)),
                     np.max(np.abs(ps.rosco_ki / ki - 1))))


def test_rosco_table_reproduces_the_decks_gains():
    discon = read_discon(DISCON)
    t = rosco_turbine(discon, PERF)
    assert (t.inertia_kg_m2, t.radius_m, t.rated_wind_m_s, t.schedule_points) == (
        312456272.0, 120.97, 10.74, 30)
    ang, kp, ki = deck_pitch_gains(discon)
    ps = _schedule(t)
    assert _off(ps, kp, ki) < 1e-4
    assert np.max(np.abs(ps.rosco_kp - kp)) < 2e-6
    assert np.max(np.abs(ps.pitch_rad - ang)) < 2e-6
    a = rosco_rotor(t).A
    assert np.max(np.abs(a / np.asarray(discon["WE_FOPoles"], float)[-30:] - 1)) < 1e-4
    # negative controls: OpenFAST's rotor inertia, and no straight-line fit
    heavy = dataclasses.replace(t, inertia_kg_m2=OPENFAST_ROTOR_INERTIA)
    assert _off(_schedule(heavy), kp, ki) > 0.10
    assert abs(_schedule(t, fit=False).rosco_kp[0] / kp[0] - 1) > 0.10


def test_table_derivatives_are_the_models_at_its_operating_points():
    """The table's dQ/dOmega, dQ/dbeta at ROSCO's operating points (the surface's own Cp there)
    are the model's (its constant-power Cp, whose pitch is a linear inversion of the spline's
    row, as ROSCO's interp1d): dQ/dbeta exactly (measured 0), dQ/dOmega within 0.3 % (measured
    0.20 % at 11.2 m/s, where Cp enters it most)."""
    t = rosco_turbine(read_discon(DISCON), PERF)
    r = rosco_rotor(t)
    dqo, dqb = table_torque_derivatives(t, r.wind_m_s, t.rated_speed_rad_s, r.pitch_rad)
    assert np.max(np.abs(dqb / r.dq_dbeta_Nm - 1)) < 1e-12
    assert np.max(np.abs(dqo / r.dq_domega_Nm_s - 1)) < 3e-3


def test_bad_rotor_performance_file_is_an_input_error(tmp_path):
    bad = tmp_path / "Cp.txt"
    bad.write_text(PERF.read_text().replace("Power coefficient", "Power coeff"))
    with pytest.raises(InputError, match="Power coefficient"):
        read_rotor_performance(bad)
    with pytest.raises(InputError, match="PerfFileName"):
        rosco_turbine(read_discon(DISCON), tmp_path / "missing.txt")


def test_the_committed_attribution_is_this_models():
    att = json.loads(ATTRIBUTION.read_text())
    steps = att["attribution"]["steps"]
    t = rosco_turbine(read_discon(DISCON), PERF)
    ps = _schedule(t)
    assert steps[0]["PC_GS_KP_s"] == pytest.approx(ps.rosco_kp[0], rel=1e-3)
    assert steps[0]["PC_GS_KI"] == pytest.approx(ps.rosco_ki[0], rel=1e-3)
    heavy = _schedule(dataclasses.replace(t, inertia_kg_m2=steps[1]["J_kg_m2"]))
    assert steps[1]["PC_GS_KP_s"] == pytest.approx(heavy.rosco_kp[0], rel=1e-3)
    # fowtfd's drivetrain inertia is OpenFAST's (within 0.5 %), the DISCON.IN's 11 % below it
    assert steps[1]["J_kg_m2"] == pytest.approx(OPENFAST_ROTOR_INERTIA, rel=5e-3)
    ratio = np.prod([s["KP_ratio_to_previous"] for s in steps[1:]])
    assert ratio == pytest.approx(steps[-1]["PC_GS_KP_s"] / steps[0]["PC_GS_KP_s"], rel=1e-9)
    assert att["attribution"]["coupled_row_vs_rotor_only_max_rel"] < 1e-12
