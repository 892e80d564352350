"""Turbulent inflow: the generated field's rotor-effective wind against the IEC model computed here
independently, a TurbSim file written by another writer read back, determinism and bad input."""

import json
import math

import numpy as np
import pytest
from scipy.integrate import quad

from fowtfd.cli import main
from fowtfd.errors import InputError
from fowtfd.models.inflow import TurbulenceSpec, generate_field, rotor_points
from fowtfd.models.inflow.wind import field_from_bts, rotor_radius, run_wind

V, ZH = 16.0, 119.0


def _theory_psd(f, sigma, y, z, w, v=V, lam=42.0):
    """IEC 61400-1 ed. 4: Kaimal (L = 8.1 Lambda_1) times sum_ij w_i w_j coh(r_ij, f)."""
    L = 8.1 * lam
    s = 4 * sigma**2 * (L / v) / (1 + 6 * f * L / v) ** (5 / 3)
    r = np.hypot(y[:, None] - y[None, :], z[:, None] - z[None, :])
    coh = np.exp(-12 * np.sqrt((f * r / v) ** 2 + (0.12 * r / L) ** 2))
    return s * float(w @ coh @ w)


def _disc(config):
    inf = config.inflow
    return rotor_points(rotor_radius(config), ZH, inf.rings, inf.points_per_ring)


def test_rews_std_matches_the_rotor_averaged_iec_kaimal_value(config):
    y, z, w = _disc(config)
    sigma = 0.14 * (0.75 * V + 5.6)                       # class B NTM
    var_theory = quad(lambda f: _theory_psd(f, sigma, y, z, w), 0, np.inf, limit=400)[0]
    R = rotor_radius(config)
    var = [generate_field(TurbulenceSpec(turbulence_class="B", seed=s), V, duration_s=1600.0,
                          dt_s=0.1, radius_m=R, hub_height_m=ZH).rews.var() for s in range(12)]
    std, std_theory = math.sqrt(np.mean(var)), math.sqrt(var_theory)
    assert std_theory == pytest.approx(1.549, abs=0.01)   # well below the point's 2.46 m/s
    assert std == pytest.approx(std_theory, rel=0.05)


def test_rews_spectrum_within_10_percent_in_0005_to_03_hz(config):
    """Periodograms of 40 records of 4000 s at 0.5 s, in 8 log-spaced bands.  The generator
    scales each point to exactly sigma over the band a record holds (1/T to Nyquist), as Veers'
    method in TurbSim does; the theory here is the IEC spectrum with that scaling."""
    y, z, w = _disc(config)
    T, dt, n_seeds = 4000.0, 0.5, 40
    sigma = 0.14 * (0.75 * V + 5.6)
    tau = 8.1 * 42.0 / V
    kai = lambda f: 4 * tau / (1 + 6 * f * tau) ** (5 / 3)       # noqa: E731 (unit variance)
    scale = 1.0 / quad(kai, 1 / T, 0.5 / dt, limit=400)[0]
    R, P = rotor_radius(config), 0.0
    for s in range(n_seeds):
        r = generate_field(TurbulenceSpec(turbulence_class="B", seed=100 + s), V, duration_s=T,
                           dt_s=dt, radius_m=R, hub_height_m=ZH).rews
        X = np.fft.rfft(r - r.mean())
        P = P + 2 * np.abs(X) ** 2 * dt / len(r) / n_seeds
    f = np.fft.rfftfreq(int(T / dt), dt)
    edges = np.geomspace(0.005, 0.3, 9)
    for a, b in zip(edges[:-1], edges[1:]):
        m = (f >= a) & (f < b)
        th = np.mean([_theory_psd(fk, sigma, y, z, w) for fk in f[m]]) * scale
        assert P[m].mean() == pytest.approx(th, rel=0.10), (a, b)


def test_point_statistics_classes_and_shear(config):
    """Every point has the NTM sigma of its class (exactly: deterministic amplitudes) and the
    power-law mean (alpha 0.14); the hub point is generated with the field."""
    R = rotor_radius(config)
    for cls, iref in (("A+", 0.18), ("A", 0.16), ("C", 0.12)):
        fld = generate_field(TurbulenceSpec(turbulence_class=cls, seed=1), V, duration_s=600.0,
                             dt_s=0.1, radius_m=R, hub_height_m=ZH)
        sig = iref * (0.75 * V + 5.6)
        assert fld.info["sigma_1_m_s"] == pytest.approx(sig, rel=1e-12)
        # the ensemble over the disc's points: the variance of each is sigma^2 in expectation
        assert np.sqrt(np.mean(fld.u.var(axis=0))) == pytest.approx(sig, rel=0.08)
        np.testing.assert_allclose(fld.u.mean(axis=0), V * (fld.z_m / ZH) ** 0.14, rtol=1e-9)
    ti = generate_field(TurbulenceSpec(turbulence_class=None, intensity=0.12, seed=1), V,
                        duration_s=600.0, dt_s=0.1, radius_m=R, hub_height_m=ZH)
    assert ti.info["sigma_1_m_s"] == pytest.approx(0.12 * V)


def test_equal_area_quadrature_integrates_linear_fields_and_areas():
    y, z, w = rotor_points(89.0, ZH, 4, 8)
    assert w[-1] == 0 and w.sum() == pytest.approx(1.0)
    assert w @ y == pytest.approx(0, abs=1e-9) and w @ z == pytest.approx(ZH)
    # second moment of the disc: mean r^2 over the area is R^2 / 2
    assert w @ (y**2 + (z - ZH) ** 2) == pytest.approx(89.0**2 / 2, rel=1e-12)


def test_bts_from_an_independent_writer_gives_the_same_rews(config, tmp_path):
    """A known field, bilinear in y and z, written by weio's TurbSim writer: its REWS is
    a(t) + c(t) z_hub exactly (the disc average of a bilinear field); read back to the int16
    resolution."""
    TurbSimFile = pytest.importorskip("weio.turbsim_file").TurbSimFile
    R = rotor_radius(config)
    y = np.linspace(-100, 100, 11)
    zg = np.linspace(ZH - 100, ZH + 100, 13)
    dt, nt = 0.05, 2401                                  # 120 s
    t = np.arange(nt) * dt
    a = 14 + 2 * np.sin(2 * np.pi * t / 37) + 0.5 * np.cos(2 * np.pi * t / 5.3)
    b = 0.01 * np.sin(2 * np.pi * t / 23)
    c = 0.004 * (1 + np.cos(2 * np.pi * t / 61))
    d = 1e-4 * np.sin(2 * np.pi * t / 11)
    Y, Z = np.meshgrid(y, zg - ZH, indexing="ij")
    u = (a[:, None, None] + b[:, None, None] * Y + c[:, None, None] * Z
         + d[:, None, None] * Y * Z)
    ts = TurbSimFile()
    ts["u"] = np.stack([u, 0.1 * u, -0.05 * u])          # (3, nt, ny, nz)
    ts.update(y=y, z=zg, t=t, zRef=ZH, uRef=float(a.mean()), ID=7)
    path = tmp_path / "box.bts"
    ts.write(str(path))
    fld = field_from_bts(config, path, duration_s=100.0, dt_s=0.1)
    expected = a[::2][:1000]            # REWS = a + c (z - z_hub) averaged = a(t)
    res = fld.info["resolution_m_s"][0]                   # the file's int16 step
    assert 0 < res < 2e-4
    # weio truncates to int16 (error < 1 step, not 1/2); the REWS averages the point errors
    assert np.max(np.abs(fld.rews - expected)) <= 1.0 * res
    assert fld.info["source"] == "TurbSim file" and R < 100


def _sim(tmp_path, name, *extra):
    out = tmp_path / name
    argv = ["simulate", "--duration", "60", "--hs", "1", "--out", str(out), "--no-plot",
            "--json", *extra]
    return main(argv), out


def test_turbulent_runs_are_bit_identical_and_recorded(tmp_path, capsys, monkeypatch):
    import h5py
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    rc1, f1 = _sim(tmp_path, "a.h5", "--turbulence", "B", "--turbulence-seed", "7")
    rc2, f2 = _sim(tmp_path, "b.h5", "--turbulence", "B", "--turbulence-seed", "7")
    rc3, f3 = _sim(tmp_path, "c.h5", "--turbulence", "B", "--turbulence-seed", "8")
    assert rc1 == rc2 == rc3 == 0
    assert f1.read_bytes() == f2.read_bytes()
    assert f1.read_bytes() != f3.read_bytes()
    out = json.loads(capsys.readouterr().out.strip().splitlines()[0])
    assert out["wind"]["seed"] == 7 and out["wind"]["turbulence_class"] == "B"
    with h5py.File(f1) as h:
        info = json.loads(h.attrs["wind"])
        rews, hub = h["inputs/wind_speed"][()], h["inputs/wind_hub"][()]
    assert info["source"] == "generated" and info["seed"] == 7
    assert info["rews_std_m_s"] == pytest.approx(rews.std()) and hub.std() > rews.std()


def test_bad_inflow_input_is_a_clear_error(config, tmp_path, capsys):
    with pytest.raises(InputError, match="turbulence"):
        TurbulenceSpec(turbulence_class="D")
    with pytest.raises(InputError, match="--ti"):
        run_wind(config, wind=16.0, duration_s=60.0, ti=1.5)
    with pytest.raises(InputError, match="--turbulence-seed"):
        TurbulenceSpec(seed=-1)
    # a grid that misses the rotor, a truncated file, a field shorter than the run
    from fowtfd.models.inflow.bts import TurbSimField, write_bts
    y, z = np.linspace(-50, 50, 5), np.linspace(70, 170, 5)
    t = np.arange(601) * 0.1
    u = np.full((601, 5, 5), 12.0) + np.sin(t)[:, None, None]
    small = write_bts(tmp_path / "small.bts", TurbSimField(
        time_s=t, y_m=y, z_m=z, u=u, v=0 * u, w=0 * u, hub_height_m=ZH, u_hub_m_s=12.0,
        dt_s=0.1))
    with pytest.raises(InputError, match="small.bts.*covers the rotor"):
        field_from_bts(config, small, duration_s=30.0, dt_s=0.1)
    yb, zb = np.linspace(-100, 100, 5), np.linspace(20, 220, 5)
    ub = np.full((601, 5, 5), 12.0) + np.sin(t)[:, None, None]
    box = write_bts(tmp_path / "box.bts", TurbSimField(
        time_s=t, y_m=yb, z_m=zb, u=ub, v=0 * ub, w=0 * ub, hub_height_m=ZH, u_hub_m_s=12.0,
        dt_s=0.1))
    with pytest.raises(InputError, match="box.bts"):
        field_from_bts(config, box, duration_s=120.0, dt_s=0.1)    # the file holds 60 s
    assert field_from_bts(config, box, duration_s=60.0, dt_s=0.1).rews.shape == (600,)
    cut = tmp_path / "cut.bts"
    cut.write_bytes(box.read_bytes()[:-1000])
    rc, out = _sim(tmp_path, "never0.h5", "--turbulence", "D")
    err = json.loads(capsys.readouterr().out)
    assert rc == 2 and "--turbulence" in err["error"] and err["error_type"] == "InputError"
    assert not out.exists()
    rc, out = _sim(tmp_path, "never.h5", "--wind-file", str(cut))
    err = json.loads(capsys.readouterr().out)
    assert rc == 2 and "cut.bts" in err["error"] and err["error_type"] == "InputError"
    assert not out.exists()
    rc, out = _sim(tmp_path, "never2.h5", "--wind-file", str(box), "--duration", "120")
    err = json.loads(capsys.readouterr().out)
    assert rc == 2 and "box.bts" in err["error"] and not out.exists()
    # non-finite samples of a given wind series
    from fowtfd.models.simulate import Plant
    series = np.full(100, 16.0)
    series[50] = np.nan
    with pytest.raises(InputError, match="non-finite"):
        Plant(config).run(wind=series, duration_s=10.0)
