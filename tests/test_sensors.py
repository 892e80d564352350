"""The instruments: noise and sampling as configured, independent seeded channels, the nacelle
anemometer's induction bias, the wave preview's error against its stated coherence."""

import dataclasses
import math

import numpy as np
import pytest

from fowtfd.config import load_config
from fowtfd.errors import ConfigError, InputError
from fowtfd.models.inflow.wind import run_wind
from fowtfd.models.sensors import measure, noiseless
from fowtfd.models.simulate import Plant


@pytest.fixture(scope="module")
def runs():
    config = load_config()
    plant = Plant(config)
    calm = plant.run(wind=16.0, duration_s=600.0, hs=2.66, tp=7.42, seed=3)
    field = run_wind(config, wind=16.0, duration_s=600.0, turbulence="B", turbulence_seed=3)
    turb = plant.run(wind=field, duration_s=600.0, hs=2.66, tp=7.42, seed=3)
    return config, calm, turb


def test_noise_levels_sampling_and_seeds(runs):
    config, calm, _ = runs
    s = config.sensors
    m = measure(calm, seed=1, run_id=2)
    for name, std in (("rotor_speed", s.rotor_speed_std_rad_s),
                      ("surge", s.gnss_horizontal_std_m), ("heave", s.gnss_vertical_std_m),
                      ("pitch", math.radians(s.imu_roll_pitch_std_deg)),
                      ("yaw", math.radians(s.gnss_yaw_std_deg)),
                      ("blade_pitch", math.radians(s.blade_pitch_std_deg) / math.sqrt(3)),
                      ("generator_torque", s.generator_torque_std_Nm)):
        err = m[name] - calm.outputs[name]
        assert np.std(err) == pytest.approx(std, rel=0.05), name
        assert abs(np.mean(err)) < 4 * std / math.sqrt(len(err)), name
    # independent channels, reproducible, different per run
    e1, e2 = m["surge"] - calm.outputs["surge"], m["sway"] - calm.outputs["sway"]
    assert abs(np.corrcoef(e1, e2)[0, 1]) < 0.05
    assert np.array_equal(m["surge"], measure(calm, seed=1, run_id=2)["surge"])
    assert not np.array_equal(m["surge"], measure(calm, seed=1, run_id=3)["surge"])
    # a GNSS at 2 Hz holds each reading for 5 output steps
    slow = dataclasses.replace(s, gnss_sample_s=0.5)
    g = measure(calm, slow, seed=1)["surge"]
    assert np.all(g[0:5] == g[0]) and g[5] != g[4]
    assert g[7] - g[5] == 0 and g[5] == pytest.approx(calm.outputs["surge"][5], abs=0.3)
    with pytest.raises(InputError, match="multiple of the output step"):
        measure(calm, dataclasses.replace(s, gnss_sample_s=0.25))
    # noise-free instruments read the plant exactly
    q = measure(calm, noiseless(s))
    assert np.array_equal(q["surge"], calm.outputs["surge"])
    assert np.array_equal(q["blade_pitch"], calm.outputs["blade_pitch"])


def test_anemometer_sees_the_hub_point_slowed_by_induction(runs):
    """Against the hub-point wind relative to the nacelle, the noise-free anemometer reads
    (1 - a) of it, with a = (1 - sqrt(1 - C_T)) / 2 of the run's thrust: computed here from the
    thrust and the rotor radius independently; and its turbulence is the point's, not the REWS's."""
    config, _, turb = runs
    s = dataclasses.replace(noiseless(config.sensors), anemometer_distance_constant_m=0.0)
    m = measure(turb, s)
    o = turb.outputs
    from fowtfd.models.inflow.wind import rotor_radius
    R = rotor_radius(config)
    ct = o["thrust"] / (0.5 * 1.225 * math.pi * R**2 * o["wind_relative"] ** 2)
    a = 0.5 * (1 - np.sqrt(1 - ct))
    rel = turb.wind_hub - (turb.wind - o["wind_relative"])
    np.testing.assert_allclose(m["anemometer"], (1 - a) * rel, rtol=1e-12)
    bias = np.mean(m["anemometer"]) / np.mean(turb.wind_hub) - 1
    assert -0.10 < bias < -0.02                            # 16 m/s: C_T ~ 0.21, a ~ 0.06
    assert np.std(turb.wind_hub) > 1.3 * np.std(turb.wind)  # a point is more turbulent
    # free stream (induction off, no lag): the hub point relative to the moving nacelle
    free = measure(turb, dataclasses.replace(s, anemometer_induction_fraction=0.0))
    np.testing.assert_allclose(free["anemometer"], rel, rtol=1e-12)
    # the cup's lag smooths: a 2.5 m distance constant at 16 m/s is a 0.16 s time constant
    cup = measure(turb, dataclasses.replace(s, anemometer_distance_constant_m=2.5))
    assert np.std(np.diff(cup["anemometer"])) < np.std(np.diff(m["anemometer"]))


def test_wave_preview_error_grows_with_the_horizon(runs):
    """Radar preview: correlation with the true future elevation exp(-horizon / T_c) and error
    variance (1 - g^2) of the sea's; perfect is exact; none is zero."""
    config, calm, _ = runs
    s = dataclasses.replace(config.sensors, wave_preview="radar", wave_preview_coherence_s=60.0)
    k = calm.time > 100
    for horizon in (5.0, 14.0, 40.0):
        true = calm.elevation_at(calm.time + horizon)
        g = math.exp(-horizon / 60.0)
        corr, err = [], []
        for seed in range(20):           # the error sea nu is random: average over 20 of them
            p = measure(calm, s, seed=seed, preview_horizon_s=horizon)["wave_preview"]
            corr.append(np.corrcoef(p[k], true[k])[0, 1])
            err.append(np.var(p[k] - true[k]) / np.var(true[k]))
        # E|p - eta|^2 = (1 - g)^2 var(eta) + (1 - g^2) m0, m0 = sum a^2 / 2 the sea's variance
        # (a 500 s window of this one sea holds var(eta) != m0; the error sea averages to m0)
        m0 = 0.5 * np.sum(calm.waves.amplitude ** 2)
        expected = ((1 - g) ** 2 * np.var(true[k]) + (1 - g * g) * m0) / np.var(true[k])
        assert np.mean(corr) == pytest.approx(g * math.sqrt(np.var(true[k]) / (
            g * g * np.var(true[k]) + (1 - g * g) * m0)), abs=0.03)
        assert np.mean(err) == pytest.approx(expected, rel=0.06)
    perfect = measure(calm, preview_horizon_s=14.0)["wave_preview"]
    np.testing.assert_array_equal(perfect, calm.elevation_at(calm.time + 14.0))
    none = measure(calm, dataclasses.replace(s, wave_preview="none"), preview_horizon_s=14.0)
    assert not np.any(none["wave_preview"])


def test_tension_cells_and_bad_settings(runs, tmp_path):
    config, calm, _ = runs
    with pytest.raises(InputError, match="tension_cells"):
        measure(calm)["fairlead_tension_1"]
    m = measure(calm, dataclasses.replace(config.sensors, tension_cells=True))
    err = m["fairlead_tension_1"] - calm.outputs["fairlead_tension_1"]
    assert np.std(err) == pytest.approx(config.sensors.tension_std_N, rel=0.05)
    bad = tmp_path / "bad.toml"
    bad.write_text('[sensors]\nwave_preview = "lidar"\n')
    with pytest.raises(ConfigError, match="wave_preview"):
        load_config(bad)
    bad.write_text("[sensors]\ngnss_horizontal_std_m = -1.0\n")
    with pytest.raises(ConfigError, match="gnss_horizontal_std_m"):
        load_config(bad)
