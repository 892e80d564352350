"""Stochastic linearization of the quadratic drag (fowtfd.linearize.drag).

Checked against what fowtfd did not write: the closed forms of a Gaussian's mean Jacobian
(Borgman's sqrt(8/pi) sigma; the isotropic 2-D value), Borgman's closed form of a quadratically
damped oscillator in white noise, a time-domain simulation of that oscillator in a JONSWAP force
(its velocity std and its dissipated power), and a Gaussian regression of the plant's own drag
expressions (Stein's lemma: the least-squares linear fit of a function of a Gaussian is its mean
Jacobian).
"""

from __future__ import annotations

import dataclasses
import math

import casadi as ca
import numpy as np
import pytest
from scipy.optimize import brentq

from fowtfd.config import load_config
from fowtfd.errors import ConfigError
from fowtfd.linearize.drag import (SQRT_8_PI, DragTerm, drag_terms, equivalent_damping,
                                   fixed_point, gaussian_mean_jacobian,
                                   response_covariance)
from fowtfd.models.waves import jonswap

# a 1-DOF surge-like oscillator: 1e7 kg, 0.5 rad/s, 0.5 % linear damping, Bquad 2e7 N s^2/m^2
M, WN, BQ = 1.0e7, 0.5, 2.0e7
K, BLIN = M * WN**2, 2 * 0.005 * M * WN
A1 = np.array([[-BLIN / M, -K / M], [1.0, 0.0]])
B1 = np.array([[1.0 / M], [0.0]])
TERM = DragTerm("oscillator", np.eye(1), np.eye(1), BQ)


def test_gaussian_mean_jacobian_closed_forms_and_monte_carlo():
    assert gaussian_mean_jacobian([[0.04]])[0, 0] == pytest.approx(SQRT_8_PI * 0.2, rel=1e-14)
    # isotropic N(0, s^2 I): E|v| = s sqrt(pi/2), E[v v^T/|v|] = E|v| I / 2
    s = 0.3
    assert gaussian_mean_jacobian(s**2 * np.eye(2)) == pytest.approx(
        1.5 * s * math.sqrt(math.pi / 2) * np.eye(2), rel=1e-12)
    # a degenerate 2-D velocity (along x only) is Borgman's 1-D along x, E|v_x| = s sqrt(2/pi)
    # across it
    K2 = gaussian_mean_jacobian(np.diag([s**2, 0.0]))
    assert K2 == pytest.approx(np.diag([SQRT_8_PI * s, s * math.sqrt(2 / math.pi)]), rel=1e-4)
    # anisotropic and correlated against 400k seeded samples
    S = np.array([[0.05, 0.012], [0.012, 0.01]])
    v = np.random.default_rng(3).multivariate_normal([0, 0], S, size=400_000)
    r = np.hypot(v[:, 0], v[:, 1])
    mc = r.mean() * np.eye(2) + (v / r[:, None]).T @ v / len(v)
    assert gaussian_mean_jacobian(S) == pytest.approx(mc, rel=5e-3, abs=5e-3 * np.abs(mc).max())


def test_fixed_point_is_borgmans_closed_form_in_white_noise():
    """White force noise S0 on m x'' + (b + Bq |x'|) x' + k x: sigma_v^2 = pi S0 / (2 m b_eq),
    b_eq = b + sqrt(8/pi) Bq sigma_v; the band [1e-3, 50] rad/s loses < 0.3 % of it."""
    S0 = 1.0e11
    fp = fixed_point(A1, B1, [0], [(B1[:, 0], lambda w: np.full_like(w, S0), (1e-3, 50.0))],
                     [TERM], tolerance=1e-5)
    closed = brentq(lambda s: s**2 - math.pi * S0 / (2 * M * (BLIN + SQRT_8_PI * BQ * s)),
                    1e-6, 10.0)
    assert fp.converged and fp.iterations <= 12
    assert fp.sigmas[0][0] == pytest.approx(closed, rel=5e-3)
    assert fp.damping[0, 0] == pytest.approx(SQRT_8_PI * BQ * fp.sigmas[0][0], rel=1e-12)


def _simulate(psd, band, runs=64, duration=1400.0, dt=0.1, settle=200.0, seed=7):
    """The quadratic oscillator by RK4 in random-phase realisations of ``psd`` (vectorised
    over ``runs``): its velocity samples after ``settle``."""
    n2 = int(round(duration / (dt / 2)))
    dw = 2 * math.pi / duration
    w = np.arange(1, int(band[1] / dw) + 1) * dw
    amp = np.sqrt(2 * psd(w) * dw) * (w >= band[0])
    c = np.zeros((runs, n2), complex)
    c[:, 1:len(w) + 1] = amp * np.exp(1j * np.random.default_rng(seed).uniform(
        0, 2 * math.pi, (runs, len(w))))
    F = np.fft.ifft(c, axis=1).real * n2

    def acc(x, v, f):
        return (f - BLIN * v - BQ * np.abs(v) * v - K * x) / M

    x, v, out = np.zeros(runs), np.zeros(runs), []
    for i in range(n2 // 2 - 1):
        f0, f1, f2 = F[:, 2 * i], F[:, 2 * i + 1], F[:, 2 * i + 2]
        k1x, k1v = v, acc(x, v, f0)
        k2x, k2v = v + dt / 2 * k1v, acc(x + dt / 2 * k1x, v + dt / 2 * k1v, f1)
        k3x, k3v = v + dt / 2 * k2v, acc(x + dt / 2 * k2x, v + dt / 2 * k2v, f1)
        k4x, k4v = v + dt * k3v, acc(x + dt * k3x, v + dt * k3v, f2)
        x = x + dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        v = v + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        out.append(v)
    return np.array(out[int(settle / dt):])


def test_equivalent_damping_against_the_time_domain_quadratic_oscillator():
    """A JONSWAP force peaked at the oscillator's own period (equivalent damping
    0.37 of critical): the fixed point's sigma_v within 10 % of the nonlinear simulation's (measured
    5 %: Borgman's Gaussian assumption, the response's kurtosis is 2.1), and the power the
    equivalent damper dissipates, b_eq sigma_v^2, within 5 % of the drag's b_q <|v|^3> in the
    simulation (measured 1.6 %)."""
    band = (0.05, 3.0)

    def psd(w):
        return 2.0e6**2 * jonswap(w, 1.0, 2 * math.pi / WN)

    fp = fixed_point(A1, B1, [0], [(B1[:, 0], psd, band)], [TERM])
    v = _simulate(psd, band)
    s_lin, b_eq = fp.sigmas[0][0], fp.damping[0, 0]
    assert fp.converged
    assert s_lin == pytest.approx(v.std(), rel=0.10)
    assert b_eq * s_lin**2 == pytest.approx(BQ * np.mean(np.abs(v) ** 3), rel=0.05)
    # the linear model without the drag is far off the plant: the comparison discriminates
    s0 = math.sqrt(response_covariance(A1, np.array([[1.0, 0.0]]), [(B1[:, 0], psd, band)])[0, 0])
    assert s0 > 3 * v.std()


def test_drag_terms_are_the_plants_drag_statistically_linearized(config):
    """The plant's own drag loads (the strips of fowtfd.models.fowt and HydroDyn's AddBQuad of
    fowtfd.models.platform, the IEA 15 MW's matrix put on the TripleSpar) regressed on seeded
    Gaussian DOF rates at a displaced pose: the least-squares linear fit equals B_eq of
    drag_terms/equivalent_damping, as loads per rate standard deviation, within 3 % of the
    largest of its load row."""
    from fowtfd.models.fowt import _drag_load
    from fowtfd.models.platform import additional_loads

    bq = ((923000.0, 0, 0, 0, -8920000.0, 0), (0, 923000.0, 0, 8920000.0, 0, 0),
          (0, 0, 2300000.0, 0, 0, 0), (0, 8920000.0, 0, 1.68e10, 0, 0),
          (-8920000.0, 0, 0, 0, 1.68e10, 0), (0, 0, 0, 0, 0, 4.8e10))
    cfg = dataclasses.replace(config, platform=dataclasses.replace(
        config.platform, additional_quadratic_damping=bq))
    pose = np.array([12.0, -1.0, -0.3, 0.01, 0.06, 0.03])
    q, dq = ca.SX.sym("q", 6), ca.SX.sym("dq", 6)
    load = _drag_load(cfg, q, dq, cfg.plant.drag_coefficient) + additional_loads(cfg, q, dq)
    f = ca.Function("f", [q, dq], [load])
    cov = np.diag([0.12, 0.05, 0.06, 0.002, 0.003, 0.002]) ** 2
    cov[0, 4] = cov[4, 0] = -0.6 * 0.12 * 0.003          # surge and pitch rates correlated
    x = np.random.default_rng(11).multivariate_normal(np.zeros(6), cov, size=40_000)
    F = np.asarray(f.map(len(x))(np.tile(pose, (len(x), 1)).T, x.T)).T
    D_ls = -np.linalg.lstsq(x, F, rcond=None)[0].T
    terms = drag_terms(cfg, pose)
    assert len(terms) == 6 + 3 * cfg.plant.drag_strips_per_column
    D, _ = equivalent_damping(terms, cov)
    sd = np.sqrt(np.diag(cov))                           # compare loads per rate std
    Ds, Dls = D * sd, D_ls * sd
    scale = np.abs(Ds).max(axis=1, keepdims=True)        # per load row: force and moment scales
    assert np.abs(Ds - Dls) / scale == pytest.approx(np.zeros((6, 6)), abs=0.03)


def test_the_built_in_default_is_none_and_stochastic_damps_its_surge(config):
    """The paper's model has no drag term: the default stays "none" (the linear model as
    before).  Turned on, the TripleSpar's above-rated closed-loop surge mode (16 m/s, zeta
    -1.75 % without) is damped and every oscillatory mode is stable; the fixed point converges
    in a few iterations."""
    from fowtfd.linearize import linearize

    assert config.linearize.drag_linearization == "none"
    cl0 = linearize(config, 16.0, closed_loop=True)
    cl1 = linearize(config, 16.0, closed_loop=True, drag_linearization="stochastic")
    assert "drag_linearization" not in cl0.meta

    def surge(lin):
        return [m for m in lin.modes() if m["name"] == "surge"][0]["damping_ratio"]

    assert surge(cl0) < -0.01 and surge(cl1) > 0.005
    # the summary says which modes keep a model from being stable: the growing surge without the
    # drag's damping, and the torque integrator the loop freezes above rated (a zero eigenvalue)
    s0, s1 = cl0.summary(), cl1.summary()
    assert not s0["stable"] and "surge" in {m["name"] for m in s0["unstable_modes"]}
    assert "surge" not in {m["name"] for m in s1["unstable_modes"]}
    assert [m["name"] for m in s0["marginal_modes"]] == ["controller"] == \
        [m["name"] for m in s1["marginal_modes"]]
    lam = np.linalg.eigvals(cl1.A)
    assert np.all(lam[np.abs(lam.imag) > 1e-9].real < 0)
    rep = cl1.meta["drag_linearization"]
    assert rep["iterations"] <= 10 and rep["relative_change"][-1] < 1e-3
    assert rep["rate_sigma"]["surge"] > 0.05                 # m/s, the wave-frequency motion
    # the B_eq of the open-loop model is the closed loop's (sigma from the closed loop)
    ol = linearize(config, 16.0, drag_linearization="stochastic")
    assert ol.meta["drag_linearization"]["damping_diagonal"] == pytest.approx(
        rep["damping_diagonal"], rel=1e-9)


def test_no_fixed_point_within_the_iterations_is_a_convergence_error(config):
    from fowtfd.errors import ConvergenceError
    from fowtfd.linearize import linearize

    cfg = dataclasses.replace(config, linearize=dataclasses.replace(
        config.linearize, drag_linearization="stochastic", drag_max_iterations=1,
        drag_tolerance=1e-9))
    with pytest.raises(ConvergenceError, match="drag_max_iterations"):
        linearize(cfg, 16.0, closed_loop=True)


@pytest.mark.parametrize("key, value, match", [
    ("drag_linearization", "quadratic", "linearize.drag_linearization"),
    ("drag_turbulence_class", "D", "linearize.drag_turbulence_class"),
    ("drag_sea_hs_m", -1.0, "linearize.drag_sea_hs_m"),
    ("drag_max_iterations", 0, "linearize.drag_max_iterations")])
def test_bad_linearize_settings_are_config_errors(tmp_path, key, value, match):
    p = tmp_path / "c.toml"
    p.write_text(f"[linearize]\n{key} = {value!r}\n".replace("'", '"'))
    with pytest.raises(ConfigError, match=match):
        load_config(p)


def test_schur_frequency_response_is_the_direct_solve():
    """The fallback for near-defective modes (a sweep point near rated needs it) against
    ``C (jw I - A)^-1 b`` solved directly, on a matrix with a 2x2 Jordan block."""
    from fowtfd.linearize.drag import _schur_response

    rng = np.random.default_rng(5)
    J = np.diag(-0.1 - rng.uniform(0, 1, 12))
    J[3, 4], J[4, 4] = 1.0, J[3, 3]                       # defective: one eigenvector for two
    P = rng.normal(size=(12, 12))
    A = P @ J @ np.linalg.inv(P)
    C, b, om = rng.normal(size=(3, 12)), rng.normal(size=12), np.array([0.01, 0.3, 1.0, 7.0])
    H = _schur_response(A, C, b, om)
    for k, w in enumerate(om):
        ref = C @ np.linalg.solve(1j * w * np.eye(12) - A, b)
        assert H[:, k] == pytest.approx(ref, rel=1e-9, abs=1e-12 * np.abs(ref).max())
