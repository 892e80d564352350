"""The controller across rated: operating points against HAWCStab2's, the minimum-pitch schedule,
a continuous steady pitch at rated, a stable floating closed loop and a smooth plant run through
rated."""

import dataclasses
import math
from importlib import resources

import numpy as np
import pytest

from fowtfd.models.rotor import operating_points
from fowtfd.models.rotor.operating import rotor_model


def _reference():
    path = resources.files("fowtfd") / "data" / "dtu10mw" / "hawcstab2_operating.csv"
    rows = [ln for ln in path.read_text().splitlines() if not ln.startswith("#")]
    return np.genfromtxt(rows, delimiter=",", names=True)


def _controller(config, **changes):
    return dataclasses.replace(config, controller=dataclasses.replace(config.controller, **changes))


@pytest.mark.parametrize("variant", ["rigid", "flex"])
def test_operating_points_against_hawcstab2(config, variant):
    """Pitch within 1.5 deg and thrust within 12 % at every wind speed of 4-25 m/s; 1 deg and 8 %
    at 16 m/s (both HAWCStab2 variants: rigid, and with blade deformation)."""
    ref = _reference()
    ok = np.isfinite(ref[f"{variant}_pitch_deg"])
    ops = {op.wind_speed_m_s: op for op in operating_points(config, ref["wind"][ok])}
    for row in ref[ok]:
        op = ops[float(row["wind"])]
        dpitch = math.degrees(op.blade_pitch_rad) - row[f"{variant}_pitch_deg"]
        dthrust = op.thrust_N / 1e3 / row[f"{variant}_thrust_kN"] - 1
        assert abs(dpitch) <= 1.5 and abs(dthrust) <= 0.12, (row["wind"], dpitch, dthrust)
        if row["wind"] == 16:
            assert abs(dpitch) <= 1.0 and abs(dthrust) <= 0.08


def test_minimum_pitch_follows_the_dtu_table_at_low_wind(config):
    """Region 1 holds the DTU controller's wpdata.100 (2.68, 1.90, 0.86 deg at 4, 5, 6 m/s); the
    thrust at 5 m/s is then within 3 % of HAWCStab2's (0 deg gave +14 %)."""
    ops = operating_points(config, [4.0, 5.0, 6.0, 8.0])
    assert [round(math.degrees(o.blade_pitch_rad), 2) for o in ops] == [2.68, 1.9, 0.86, 0.0]
    assert ops[1].thrust_N / 351.5e3 == pytest.approx(1.0, abs=0.03)


def _rated_wind(config):
    lo, hi = 10.0, 13.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if operating_points(config, [mid])[0].region == 3 else (mid, hi)
    return lo, hi


def test_steady_pitch_is_continuous_through_rated(config):
    """Either side of rated wind (bracketed to 1e-11 m/s) the steady pitch differs by a small
    amount with the maximum-Cp floor near rated; a 0 deg floor jumps by 1.3 deg there, because
    dQ/dpitch > 0 at 0 deg and the rated tip-speed ratio."""
    for flag, lo_jump, hi_jump in ((True, 0.0, 0.15), (False, 1.2, 1.5)):
        cfg = _controller(config, min_pitch_max_cp_near_rated=flag)
        lo, hi = _rated_wind(cfg)
        below, above = operating_points(cfg, [lo, hi])
        jump = math.degrees(above.blade_pitch_rad - below.blade_pitch_rad)
        assert lo_jump <= jump <= hi_jump, (flag, lo, jump)
        assert 11.3 < lo < 11.5


def _worst_damping(config, wind, f_min_hz=0.01):
    from fowtfd.linearize import linearize
    ev = np.linalg.eigvals(linearize(config, wind, closed_loop=True).A)
    ev = ev[(ev.imag >= 0) & (np.abs(ev) / (2 * np.pi) > f_min_hz)]
    return float(np.min(-ev.real / np.abs(ev)))


def test_floating_closed_loop_is_damped_across_rated(config):
    """Every closed-loop mode above 0.01 Hz is damped from rated to cut-out (the slow surge mode,
    225-340 s, is left out: above rated dThrust/dU < 0 gives it negative damping in a model
    linearized without its quadratic drag, README).  The earlier tuning (constant power,
    0.15 rad/s) was unstable near rated: the platform-pitch/controller mode at -42 %."""
    for wind in (11.5, 12.0, 14.0, 16.0, 20.0, 25.0):
        assert _worst_damping(config, wind) > 0.0, wind
    old = _controller(config, above_rated="constant_power", pitch_natural_frequency_rad_s=0.15)
    assert _worst_damping(old, 11.5) < -0.3


def test_plant_run_through_rated_stays_smooth(config):
    """A wind ramp 10.5 -> 13 m/s over 500 s, no waves: no pitch step above 0.15 deg per 0.1 s
    (1.5 deg/s, the DTU limit is 10 deg/s), rotor speed within 3 % and electrical power within
    3 % of rated, and no limit cycle once the ramp ends (the pitch within 0.5 deg of its steady
    value at 13 m/s over the last 100 s; the limit cycle of the earlier tuning swung 0.5-9 deg)."""
    from fowtfd.models.simulate import Plant
    t = np.arange(9000) * 0.1
    wind = np.interp(t, [0, 200, 700, 900], [10.5, 10.5, 13.0, 13.0])
    res = Plant(config).run(wind=wind, duration_s=900.0)
    pitch = np.degrees(res.outputs["blade_pitch"])
    om = res.outputs["rotor_speed"]
    c, k = config.controller, t >= 100            # after the start from the mean wind's state
    p_el = res.outputs["generator_torque"] * om * config.drivetrain.gearbox_ratio \
        * c.generator_efficiency
    assert res.status == "ok"
    assert np.max(np.abs(np.diff(pitch[k]))) < 0.15
    assert np.max(om[k]) * 30 / math.pi < 1.03 * c.rated_rotor_speed_rpm
    assert np.max(p_el[k]) < 1.03 * c.rated_power_W
    op = operating_points(config, [13.0])[0]
    assert np.max(np.abs(pitch[t >= 800] - math.degrees(op.blade_pitch_rad))) < 0.5


def test_rotor_model_keeps_the_schedule(config):
    d = rotor_model(config).design
    assert len(d.min_pitch_wind_m_s) == len(d.min_pitch_table_rad) > 50
    assert d.wind_filter_s == 12.5 and not d.constant_power
