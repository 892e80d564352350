"""The scheduled observer's rotor-speed low-pass (fowtfd.observer.lowpass): the measured signal's
Tustin filter against the continuous filter's exact response, the augmented model's transfer
function against the product of the two, and on fowtfd's own plant: a 1.75 Hz line on the
measured rotor speed (OpenFAST's blade line, docs/detect.md) that the plain observer's residual
cannot stand and the filtered one does not see."""

import math
from pathlib import Path

import numpy as np
import pytest
import scipy.signal

from fowtfd.errors import InputError
from fowtfd.observer.lowpass import SpeedLowpass, insert_lowpass, lowpass_for, measured_lowpass

ROSCO_HZ = 1.0081 / (2 * math.pi)        # VolturnUS-S DISCON.IN F_LPFCornerFreq [rad/s]


def _exact(lp: SpeedLowpass, f: float, t: np.ndarray) -> np.ndarray:
    """The continuous filter's steady response to sin(2 pi f t): |H| sin(2 pi f t + arg H)."""
    h = lp.omega_c ** 2 / ((2j * math.pi * f) ** 2 + 2 * lp.zeta * lp.omega_c * 2j * math.pi * f
                           + lp.omega_c ** 2)
    return abs(h) * np.sin(2 * math.pi * f * t + np.angle(h))


@pytest.mark.parametrize("f, tol", [(0.036, 2e-4), (0.1, 5e-4), (0.3, 2e-3), (1.75, 2e-3)])
def test_the_measured_filter_follows_the_continuous_one(f, tol):
    """Tustin at 0.1 s against the exact steady response (after 600 s): to 5e-4 of the input's
    amplitude at the wave frequencies, no half-step lag (at 1.75 Hz Tustin's frequency warping
    passes 0.63 % where the continuous filter passes 0.79 %).  A zero-order hold discretization of
    the same filter is off by more (its lag of dt/2), which is why Tustin is used."""
    lp, dt = SpeedLowpass(index=0, omega_c=2 * math.pi * ROSCO_HZ, zeta=0.7), 0.1
    t = np.arange(0, 1200, dt)
    y = measured_lowpass(np.sin(2 * math.pi * f * t)[:, None], lp, dt)[:, 0]
    k = t > 600
    assert np.max(np.abs(y[k] - _exact(lp, f, t[k]))) < tol
    if f == 0.1:
        Ad, Bd, Cd, Dd, _ = scipy.signal.cont2discrete(lp.continuous() + (np.zeros((1, 1)),), dt)
        _, yz, _ = scipy.signal.dlsim((Ad, Bd, Cd, Dd, dt), np.sin(2 * math.pi * f * t))
        assert np.max(np.abs(yz[k, 0] - _exact(lp, f, t[k]))) > 5 * tol


def test_the_blade_line_is_cut_and_the_platform_kept():
    lp = lowpass_for(("rotor_speed", "surge"), ROSCO_HZ, 0.7, 0.1)
    t = np.arange(0, 600, 0.1)
    amp = [np.max(np.abs(measured_lowpass(np.column_stack([np.sin(2 * math.pi * f * t), t]),
                                          lp, 0.1)[3000:, 0])) for f in (1.75, 0.036)]
    assert amp[0] < 0.01 and amp[1] > 0.998


def test_a_gap_is_held_not_spread():
    """A NaN sample gives a NaN output and the filter keeps its state: the next output is what
    the filter gives for the samples it saw; one gap does not poison the rest (lfilter's would)."""
    lp = lowpass_for(("rotor_speed",), ROSCO_HZ, 0.7, 0.1)
    y = np.ones((200, 1))
    y[50:53] = np.nan
    out = measured_lowpass(y, lp, 0.1)[:, 0]
    assert np.all(np.isnan(out[50:53])) and np.all(np.isfinite(np.delete(out, [50, 51, 52])))
    assert np.allclose(np.delete(out, [50, 51, 52]), 1.0)       # at rest on 1, stays there


def test_the_augmented_model_is_the_filter_times_the_model():
    """``insert_lowpass`` on a random stable model with the wind last: the filtered output's
    transfer function from every input equals H(s) times the rotor speed's, the other outputs'
    are unchanged, the wind state stays last."""
    rng = np.random.default_rng(4)
    n, m, p = 6, 2, 3
    A = rng.standard_normal((n + 1, n + 1)) - 6 * np.eye(n + 1)
    A[n, :n] = 0.0                                   # the wind: a Gauss-Markov state
    B, C = rng.standard_normal((n + 1, m)), rng.standard_normal((p, n + 1))
    B[n], C[:, n] = 0.0, 0.0
    lp = SpeedLowpass(index=1, omega_c=1.0, zeta=0.7)
    Aa, Ba, Ca = insert_lowpass(A, B, C, lp)
    assert Aa.shape == (n + 3, n + 3) and np.array_equal(Aa[-1, -1:], A[n, n:])
    for w in (0.05, 0.5, 3.0):
        s = 1j * w
        G = C @ np.linalg.solve(s * np.eye(n + 1) - A, B)
        Ga = Ca @ np.linalg.solve(s * np.eye(n + 3) - Aa, Ba)
        h = lp.omega_c ** 2 / (s * s + 2 * lp.zeta * lp.omega_c * s + lp.omega_c ** 2)
        assert np.allclose(Ga[1], h * G[1], rtol=1e-10, atol=1e-12)
        assert np.allclose(np.delete(Ga, 1, 0), np.delete(G, 1, 0), rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("outputs, hz, zeta, what", [
    (("rotor_speed",), 2.6, 0.7, "rotor_speed_lowpass_hz"),
    (("rotor_speed",), -0.1, 0.7, "rotor_speed_lowpass_hz"),
    (("surge", "pitch"), 0.16, 0.7, "rotor_speed_lowpass_hz"),
    (("rotor_speed",), 0.16, 0.1, "rotor_speed_lowpass_damping")])
def test_bad_settings(outputs, hz, zeta, what):
    with pytest.raises(InputError, match=what):
        lowpass_for(outputs, hz, zeta, 0.1)
    assert lowpass_for(outputs, 0.0, zeta, 0.1) is None


@pytest.fixture(scope="module")
def plant_case(config):
    """fowtfd's plant in class-B turbulence at 16 m/s (900 s), the plain observer and the one with
    the low-pass at ROSCO's corner, on one 3-point grid, and the measured signals."""
    from fowtfd.models.inflow.wind import run_wind
    from fowtfd.models.sensors import measure
    from fowtfd.models.simulate import Plant
    from fowtfd.observer.scheduled import design_scheduled_observer
    lins = {}
    plain = design_scheduled_observer(config, winds=(14.0, 16.0, 18.0), linear_models=lins)
    filt = design_scheduled_observer(config, winds=(14.0, 16.0, 18.0), linear_models=lins,
                                     rotor_speed_lowpass_hz=ROSCO_HZ)
    field = run_wind(config, wind=16.0, duration_s=900.0, turbulence="B", turbulence_seed=3)
    run = Plant(config).run(wind=field, duration_s=900.0, hs=2.66, tp=7.42, seed=3)
    m = measure(run, config.sensors, seed=1, preview_horizon_s=plain.delay_s)
    U = np.column_stack([m["blade_pitch"], m["generator_torque"], m["wave_preview"]])
    Y = np.column_stack([m[n] for n in plain.output_names])
    return plain, filt, run, U, Y


def test_a_blade_line_on_fowtfds_plant(plant_case):
    """fowtfd's plant (rigid blades) in class-B turbulence at 16 m/s, with a 1.75 Hz line of
    0.01 rad/s (0.1 rpm) added to the measured rotor speed.  The plain observer's whitened
    residual leaves chi-square(3) (mean 39 seen, against 2.8 without the line) and its wind
    estimate degrades (error std 0.66 against 0.19 m/s); with the low-pass at ROSCO's corner the
    line changes neither by more than 1 % (seen: 2.08 and 0.303 m/s with and without it), and
    the estimate still follows the REWS (correlation 0.973).  The filtered residual's mean is
    below 3 because the design's rotor-speed noise is the unfiltered instrument's: a calibration
    on healthy logs refits it (``fowtfd detect --calibrate``)."""
    plain, filt, run, U, Y = plant_case
    assert filt.n == plain.n + 2 and filt.wind_state == filt.n - 1
    assert filt.meta["rotor_speed_lowpass_hz"] == ROSCO_HZ
    line = Y.copy()
    line[:, 0] += 0.01 * np.sin(2 * math.pi * 1.75 * plain.dt * np.arange(len(Y)))
    k = 2000
    res = {}
    for name, obs in (("plain", plain), ("filt", filt)):
        for tag, y in (("clean", Y), ("line", line)):
            o = obs.run(U, y, wind0=16.0)
            err = o["wind_hat"][k:] - run.wind[k:]
            res[name, tag] = (np.nanmean(o["d2"][k:]), np.std(err),
                              np.corrcoef(o["wind_hat"][k:], run.wind[k:])[0, 1])
    assert res["plain", "line"][0] > 5 * res["plain", "clean"][0]          # the negative control
    assert res["plain", "line"][1] > 2 * res["plain", "clean"][1]
    assert res["filt", "line"][0] == pytest.approx(res["filt", "clean"][0], rel=0.01)
    assert res["filt", "line"][1] == pytest.approx(res["filt", "clean"][1], rel=0.01)
    assert 1.5 < res["filt", "clean"][0] < 3.5 and res["filt", "clean"][2] > 0.96


def test_the_generated_c_filters_as_python_does(plant_case, tmp_path):
    """The generated library of the filtered observer (its low-pass in the state struct) against
    ``ScheduledObserver.run``: d2 and the wind estimate within 1e-9, a rotor-speed gap skipped
    (status 1) in both; the plain observer's source has no trace of the filter."""
    from fowtfd.targets.scheduled_c import generate_scheduled, run_compiled
    plain, filt, _, U, Y = plant_case
    Y = Y.copy()
    Y[4000:4003, 0] = np.nan
    o = filt.run(U, Y, wind0=16.0)
    c = run_compiled(filt, U, Y, wind0=16.0)
    ok = np.isfinite(o["d2"])
    assert np.array_equal(ok, np.isfinite(c["d2"])) and not ok[4000:4003].any()
    assert np.max(np.abs(c["d2"][ok] - o["d2"][ok])) < 1e-9 * np.max(o["d2"][ok])
    assert np.max(np.abs(c["wind_hat"] - o["wind_hat"])) < 1e-9 * 20
    assert filt.meta["lib"].lowpass             # the library's state struct has the filter's
    src = generate_scheduled(plain, None, tmp_path / "plain")
    text = Path(src["fowtfd_sched.c"]).read_text() + Path(src["fowtfd_sched.h"]).read_text()
    assert "lp_on" not in text and "@LP" not in text
    src = generate_scheduled(filt, None, tmp_path / "filt")
    assert "lp_on" in Path(src["fowtfd_sched.h"]).read_text()


def test_a_statistic_without_the_rotor_speed(plant_case, config):
    """``statistic_outputs``: the observer unchanged (its innovations and wind estimate the
    same once started), ``d2`` the marginal chi-square of the other outputs, checked against the marginal
    inverse built by hand from the full innovation covariance at the scheduling wind; the
    generated C's d2 the same (its CUSUM's constant for p = 2)."""
    from fowtfd.observer.scheduled import design_scheduled_observer
    from fowtfd.targets.scheduled_c import run_compiled
    plain, _, _, U, Y = plant_case
    lins = {}
    two = design_scheduled_observer(config, winds=(14.0, 16.0, 18.0), linear_models=lins,
                                    statistic_outputs=("surge", "pitch"))
    assert two.statistic_outputs == ("surge", "pitch") and plain.statistic_outputs == \
        plain.output_names
    o, o2 = plain.run(U, Y, wind0=16.0), two.run(U, Y, wind0=16.0)
    k = slice(2000, None)       # (the start's large d2 meets the nonlinear gate, p's, unlike)
    assert np.max(np.abs(o["wind_hat"][k] - o2["wind_hat"][k])) < 1e-6
    assert np.all(np.max(np.abs(o["z"][k] - o2["z"][k]), 0) < 1e-3 * np.std(o["z"][k], 0))
    full_inv = [np.linalg.inv(np.linalg.inv(s)) for s in plain.S_inv]    # = S_inv
    marg = [np.linalg.inv(np.linalg.inv(s)[1:, 1:]) for s in full_inv]
    want = []
    for z, v in zip(o2["z"][k], o2["wind_sched"][k]):
        i, a, _ = plain._at(v)
        want.append(z[1:] @ ((1 - a) * marg[i] + a * marg[i + 1]) @ z[1:])
    assert np.allclose(o2["d2"][k], want, rtol=1e-9)
    assert 1.6 < np.nanmean(o2["d2"][k]) < 2.4                  # chi-square(2) on average
    assert not np.allclose(o2["d2"][k], o["d2"][k], rtol=0.1)   # it is another statistic
    c = run_compiled(two, U, Y, wind0=16.0)
    assert np.nanmax(np.abs(c["d2"][k] - o2["d2"][k])) < 1e-9 * np.nanmax(o2["d2"][k])
    with pytest.raises(InputError, match="statistic_outputs"):
        design_scheduled_observer(config, winds=(14.0, 16.0), linear_models=lins,
                                  statistic_outputs=("sway",))
