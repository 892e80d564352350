"""Excitation identification: the four steps on a known non-causal rational system."""

import numpy as np
import pytest

from fowtfd import InputError
from fowtfd.identify.excitation import causal_delay, era, fit_excitation, impulse_response, integrate
from fowtfd.models.hydro import HydroDatabase

TRUE_POLES = np.sort_complex(np.roots(np.polymul(np.polymul([1, 0.3, 0.25], [1, 0.8, 1.2]),
                                                 [1, 0.5])))


def synthetic(advance=5.0, n=100):
    """X(s) = s / D(s) e^{+advance s}: zero at DC, decaying like 1/w^4, non-causal."""
    w = np.linspace(0.02, 2.5, n)
    s = 1j * w
    base = s / np.polyval(np.polymul(np.polymul([1, 0.3, 0.25], [1, 0.8, 1.2]), [1, 0.5]), s)
    X = np.zeros((n, 6), complex)
    X[:, 0], X[:, 2], X[:, 4] = 1e6 * base, 3e5 * base, -2e7 * base
    X = X * np.exp(advance * s)[:, None]
    db = HydroDatabase(omega=w, added_mass=np.zeros((n, 6, 6)),
                       radiation_damping=np.zeros((n, 6, 6)), added_mass_inf=np.zeros((6, 6)),
                       excitation=X, hydrostatic_stiffness=np.eye(6), rho=1025.0, g=9.80665,
                       water_depth=np.inf)
    return db


def test_impulse_response_and_delay():
    db = synthetic()
    t, x = impulse_response(db.omega, db.excitation[:, [0]])
    td = causal_delay(t, x)
    assert 5.0 <= td < 6.0                 # the advance, plus the 1 % threshold's margin
    # the response of an advanced causal system vanishes before -advance (to the threshold)
    assert np.abs(x[t < -6.0]).max() < 0.01 * np.abs(x).max()
    # integral of the impulse response of s G(s) is G's impulse response: ends near zero
    y = integrate(t[1] - t[0], x)
    assert abs(y[-1, 0]) < 1e-3 * np.abs(y).max()


def test_era_recovers_a_discrete_system():
    rng = np.random.default_rng(1)
    A = np.diag([0.9, 0.5]) + np.array([[0, 0.3], [-0.3, 0]])
    B, C = rng.normal(size=(2, 1)), rng.normal(size=(3, 2))
    y = np.array([(C @ np.linalg.matrix_power(A, k) @ B)[:, 0] for k in range(60)])
    Ad, Bd, Cd = era(y, 2)
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(Ad)),
                               np.sort_complex(np.linalg.eigvals(A)), atol=1e-10)
    yhat = np.array([(Cd @ np.linalg.matrix_power(Ad, k) @ Bd)[:, 0] for k in range(60)])
    np.testing.assert_allclose(yhat, y, atol=1e-10)


def test_fit_recovers_true_order_and_poles():
    """Each DOF is identified on its own: three blocks, each of the true order 5 with the true
    poles."""
    db = synthetic()
    m = fit_excitation(db, delay_s=5.0, target_r2=0.9999)
    assert m.states == 15
    for k in range(3):
        block = m.A[5 * k:5 * k + 5, 5 * k:5 * k + 5]
        np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(block)), TRUE_POLES,
                                   atol=0.02)
        assert np.all(m.A[5 * k:5 * k + 5, :5 * k] == 0)
    assert min(m.fit_r2.values()) > 0.9999
    # the differentiator: zero response at zero frequency
    assert np.abs(m.frequency_response(np.array([1e-6]))).max() < 1e-4 * np.abs(db.excitation).max()


def test_heave_like_dof_by_frequency_fit():
    """A DOF that does not vanish at w = 0 (like heave, X3(0) = rho g A_wp) is fitted in the
    frequency domain with relative weights: true order and poles, static value kept."""
    db = synthetic()
    w = db.omega
    s = 1j * w
    X = db.excitation.copy()
    X[:, 2] = 5e6 * 1.2 * 0.25 * 0.5 / np.polyval(
        np.polymul(np.polymul([1, 0.3, 0.25], [1, 0.8, 1.2]), [1, 0.5]), s) * np.exp(5.0 * s)
    db = HydroDatabase(omega=w, added_mass=db.added_mass, radiation_damping=db.radiation_damping,
                       added_mass_inf=db.added_mass_inf, excitation=X,
                       hydrostatic_stiffness=db.hydrostatic_stiffness, rho=1025.0, g=9.80665,
                       water_depth=np.inf)
    m = fit_excitation(db, delay_s=5.0, target_r2=0.9999)
    heave = m.A[5:10, 5:10]
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(heave)), TRUE_POLES, atol=0.02)
    H0 = m.frequency_response(np.array([1e-6]))[0, 2]
    assert abs(H0 / 5e6 - 1) < 1e-3
    assert m.fit_r2[3] > 0.9999


def test_paper_sea_time_domain_loads():
    """On the shipped database, the excitation model driven by the previewed elevation of the
    paper's sea (JONSWAP Hs 2.66 m, Tp 7.42 s) reproduces the superposed loads with
    variance-accounted-for >= 95 % for surge, heave and pitch: a wave-band check the grid R^2,
    dominated by the low frequencies, cannot make (heave's |X3| there is 1e-3 of its static)."""
    import scipy.signal as sig
    from fowtfd.models.hydro.database import load_database
    from fowtfd.models.waves import elevation_at, excitation_record, wave_components
    db = load_database()
    e = fit_excitation(db)
    waves = wave_components(2.66, 7.42, seed=3, record_s=2000.0,
                            omega_band=(db.omega[0], db.omega[-1]))
    eta, F = excitation_record(waves, db, 0.1)
    t = np.arange(len(eta)) * 0.1
    u = elevation_at(waves, t + e.delay_s)
    Ad, Bd, Cd, Dd, _ = sig.cont2discrete((e.A, e.B, e.C, e.D), 0.1, method="zoh")
    x, Y = np.zeros(e.states), np.empty((len(t), 6))
    for k in range(len(t)):
        Y[k] = Cd @ x + Dd[:, 0] * u[k]
        x = Ad @ x + Bd[:, 0] * u[k]
    for j in (0, 2, 4):
        vaf = 1 - np.var(Y[500:, j] - F[500:, j]) / np.var(F[500:, j])
        assert vaf >= 0.95, (j, vaf)


def test_fit_with_automatic_delay_meets_the_target():
    m = fit_excitation(synthetic(), target_r2=0.97)
    assert min(m.fit_r2.values()) >= 0.97 and np.all(np.linalg.eigvals(m.A).real < 0)
    assert 5.0 <= m.delay_s < 6.0


def test_bad_input():
    db = synthetic()
    with pytest.raises(InputError, match="non-zero"):
        fit_excitation(db, dofs=(0, 1))
