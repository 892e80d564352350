"""The Kalman observer: design, consistency, and its generated C against the numpy observer."""

import subprocess

import numpy as np
import pytest
import scipy.signal as sig

from fowtfd.errors import InputError
from fowtfd.linearize import linearize
from fowtfd.models.simulate import Plant
from fowtfd.observer import DetectorParams, design_observer
from fowtfd.targets.observer_c import build, generate
from fowtfd.runs.signals import measured


@pytest.fixture(scope="module")
def lin(config):
    return linearize(config, 16.0)


@pytest.fixture(scope="module")
def obs(lin):
    return design_observer(lin)


@pytest.fixture(scope="module")
def paper_run(config):
    return Plant(config).run(wind=16.0, duration_s=1600.0, hs=2.66, tp=7.42, seed=21)


def test_design(lin, obs):
    Ad, Bd, *_ = sig.cont2discrete((lin.A, lin.B, lin.C, lin.D), 0.1, method="zoh")
    np.testing.assert_allclose(obs.A, Ad, atol=1e-10)
    np.testing.assert_allclose(obs.B, Bd, rtol=1e-8, atol=1e-12 * np.abs(Bd).max())
    assert obs.L.shape == (lin.n_states, 3)
    assert obs.spectral_radius < 1
    assert np.max(np.abs(np.linalg.eigvals(obs.A - obs.L @ obs.C))) == pytest.approx(
        obs.spectral_radius)
    with pytest.raises(InputError, match="dt"):
        design_observer(lin, dt=0.0)


def test_innovation_consistency(obs, paper_run):
    """With the sensor noise of the tuning, the normalised innovation squared of the healthy
    paper case averages close to 3 (the number of outputs): the default Q and R are consistent."""
    import scipy.linalg
    lin_C = obs.C
    R = np.diag(obs.tuning.measurement_std(obs.output_names) ** 2)
    # the a-priori covariance of the predictor: P = A P A^T + Q - A P C^T S^-1 C P A^T
    n = obs.n
    q = np.full(n, obs.tuning.state_floor)
    acc = np.r_[obs.tuning.rotor_accel_std, obs.tuning.platform_accel_std]
    q[:7] = (acc * obs.dt) ** 2
    P = scipy.linalg.solve_discrete_are(obs.A.T, lin_C.T, np.diag(q), R)
    S = lin_C @ P @ lin_C.T + R
    U, Y = measured(paper_run, obs, seed=5, run_id=0, sensor_noise=True)
    z = obs.run(U, Y)["z"][2000:]
    nis = np.mean(np.einsum("ki,ij,kj->k", z, np.linalg.inv(S), z))
    assert 2.7 < nis < 3.3


def test_casadi_step_equals_numpy(obs):
    det = DetectorParams(z_mean=np.array([1e-4, 0.01, 1e-5]), sigma_inv=np.diag([1e6, 400, 3e7]),
                         threshold=5.0)
    o = obs.with_detector(det)
    f = o.step_function()
    rng = np.random.default_rng(0)
    U = o.u_op + rng.normal(size=(200, 4)) * [0.01, 0.5, 1e3, 1.0]
    Y = o.y_op + rng.normal(size=(200, 3)) * [1e-3, 0.1, 1e-3]
    ref = o.run(U, Y)
    x = np.zeros(o.n)
    for k in range(200):
        xn, yh, z, d, al = (np.asarray(v).ravel() for v in f(x, U[k], Y[k], 1.0))
        # summation order differs (straight-line SX vs BLAS): rounding at the 1e-10 level
        np.testing.assert_allclose(x, ref["x_hat"][k], rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(yh, ref["y_hat"][k], rtol=1e-12)
        assert d[0] == pytest.approx(ref["d"][k], rel=1e-10)
        assert int(al[0]) == ref["alarm"][k]
        x = xn


@pytest.fixture(scope="module")
def compiled(obs):
    return build(obs)


def test_generated_c_matches_numpy_and_survives_nan(obs, compiled, paper_run):
    """Over a whole 1600 s run, with non-finite measurements injected: the compiled C and the
    numpy observer agree to 1e-10 on states and outputs; a bad measurement only skips the update
    (status 1) and the state stays finite; a bad input changes nothing (status 2)."""
    U, Y = measured(paper_run, obs, seed=3, run_id=0)
    Y = Y.copy()
    Y[5000, 1], Y[6000, 0], Y[6001, 2] = np.nan, np.inf, -np.inf
    ref = obs.run(U, Y)
    compiled.reset()
    out = compiled.run(U, Y)
    for k in ("y_hat", "z", "d"):
        assert np.max(np.abs(out[k] - ref[k])) < 1e-10, k
    assert np.max(np.abs(compiled.state() - ref["x_final"])) < 1e-10
    assert list(np.flatnonzero(out["status"])) == [5000, 6000, 6001]
    assert np.all(out["status"][[5000, 6000, 6001]] == 1)
    assert np.all(np.isfinite(out["y_hat"]))
    # a non-finite input: status 2, nothing updated
    compiled.reset()
    U2 = U[:3].copy()
    U2[1, 3] = np.nan
    o2 = compiled.run(U2, Y[:3])
    assert list(o2["status"]) == [0, 2, 0]


def test_float32_build_error(obs, paper_run):
    U, Y = measured(paper_run, obs, seed=3, run_id=0)
    ref = obs.run(U, Y)
    out = build(obs, float32=True).run(U, Y)
    for k in ("y_hat", "z"):
        err = np.max(np.abs(out[k].astype(float) - ref[k]) / np.std(ref[k], axis=0))
        assert err < 0.01, k            # measured 0.2 % of each residual's std


def test_generated_files_build_strict_and_replay(obs, tmp_path):
    """The written library builds with its Makefile (-std=c99 -Wall -Wextra -Werror -pedantic),
    the example runs, and replay reproduces the numpy observer on piped rows."""
    generate(obs, tmp_path)
    proc = subprocess.run(["make", "-C", str(tmp_path)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-2000:]
    ex = subprocess.run([str(tmp_path / "example")], capture_output=True, text=True)
    assert ex.returncode == 0 and "status 0" in ex.stdout
    rng = np.random.default_rng(1)
    U = obs.u_op + rng.normal(size=(50, 4)) * [0.01, 0.5, 1e3, 1.0]
    Y = obs.y_op + rng.normal(size=(50, 3)) * [1e-3, 0.1, 1e-3]
    rows = "\n".join(" ".join(repr(float(v)) for v in np.r_[u, y]) for u, y in zip(U, Y))
    rep = subprocess.run([str(tmp_path / "replay")], input=rows, capture_output=True, text=True)
    got = np.array([[float(v) for v in line.split()] for line in rep.stdout.strip().splitlines()])
    ref = obs.run(U, Y)
    np.testing.assert_allclose(got[:, :3], ref["y_hat"], rtol=1e-12)
    np.testing.assert_allclose(got[:, 3:6], ref["z"], rtol=1e-9, atol=1e-13)


@pytest.mark.parametrize("n", [13, 22])
def test_generated_c_block_layouts(obs, tmp_path, n):
    """Orders whose rows end in a short block (13 states: one block of 16 rows; 22: 24 + 8) and
    whose blocks have zero columns (runs of columns): the compiled C against the numpy observer,
    and the scalar build (-DFOWTFD_SCALAR, the Cortex-M4F's code) against the vectorised one
    bit for bit."""
    import dataclasses
    rng = np.random.default_rng(n)
    A = rng.normal(size=(n, n)) * 0.3 / np.sqrt(n)
    A[:, n // 3:n // 2] = 0
    A[n // 2:, :n // 4] = 0
    B = rng.normal(size=(n, 4)) * 1e-3
    B[:, 1] = 0
    C = rng.normal(size=(3, n))
    C[:, n // 3:n // 2] = 0
    L = rng.normal(size=(n, 3)) * 0.01
    small = dataclasses.replace(obs, A=A, B=B, C=C, L=L, x_op=np.zeros(n))
    assert np.max(np.abs(np.linalg.eigvals(A - L @ C))) < 0.5          # a stable error
    U = obs.u_op + rng.normal(size=(300, 4)) * [0.01, 0.5, 1e3, 1.0]
    Y = obs.y_op + rng.normal(size=(300, 3)) * [1e-3, 0.1, 1e-3]
    Y[100, 1] = np.nan
    ref = small.run(U, Y)
    out = build(small).run(U, Y)
    for k in ("y_hat", "z", "d"):
        assert np.max(np.abs(out[k] - ref[k])) < 1e-10 * max(1.0, np.max(np.abs(ref[k]))), k
    assert list(np.flatnonzero(out["status"])) == [100]
    generate(small, tmp_path)
    rows = "\n".join(" ".join(repr(float(v)) for v in np.r_[u, y]) for u, y in zip(U, Y))
    got = []
    for extra in ([], ["-DFOWTFD_SCALAR"]):
        exe = tmp_path / f"replay{len(extra)}"
        subprocess.run(["gcc", "-std=c99", "-O2", *extra, "-o", str(exe),
                        str(tmp_path / "replay.c"), str(tmp_path / "fowtfd_observer.c"), "-lm"],
                       check=True)
        got.append(subprocess.run([str(exe)], input=rows, capture_output=True, text=True,
                                  check=True).stdout)
    assert got[0] == got[1] and got[0].count("\n") == 300


def test_codegen_cli(tmp_path, capsys):
    from fowtfd.cli import main
    import json
    assert main(["codegen", "--out", str(tmp_path), "--no-detector", "--json"]) == 0
    js = json.loads(capsys.readouterr().out)
    header = (tmp_path / "fowtfd_observer.h").read_text()
    assert f"#define FOWTFD_OBSERVER_NX {js['states']}\n" in header
    assert "#define FOWTFD_OBSERVER_NU 4\n" in header and "#define FOWTFD_OBSERVER_NY 3\n" in header
    assert (tmp_path / "replay.c").exists() and (tmp_path / "Makefile").exists()
    assert js["inputs"] == ["blade_pitch", "wind_speed", "generator_torque",
                            "wave_elevation_preview"]
