"""TurbSim .bts reader/writer: against weio's independent writer and reader, a hand-packed file
(orientation and layout), the spatial/temporal interpolation, and every bad-input path."""

import struct

import numpy as np
import pytest

from fowtfd.errors import InputError
from fowtfd.models.inflow.bts import (TurbSimField, check_covers, interpolate, read_bts,
                                      write_bts)

NY, NZ, NT, DY, DZ, DT, ZB = 9, 7, 200, 4.0, 5.0, 0.05, 70.0
Y = (np.arange(NY) - 4) * DY
Z = ZB + DZ * np.arange(NZ)
T = np.arange(NT) * DT


def analytic():
    """A smooth field, asymmetric in y and z (a flip or transposition changes it)."""
    t, y, z = np.meshgrid(T, Y, Z, indexing="ij")
    u = 10 + 0.3 * y + 0.05 * (z - 85) + np.sin(2 * np.pi * t / 3 + 0.1 * y)
    v = 0.5 * np.cos(2 * np.pi * t / 2) - 0.02 * y * z / 100
    w = 0.2 * np.sin(0.3 * y + 0.2 * z + t)
    return u, v, w


def ours(u, v, w, periodic=False, **kw):
    return TurbSimField(time_s=T[:u.shape[0]], y_m=Y, z_m=Z, u=u, v=v, w=w, hub_height_m=85.0,
                        u_hub_m_s=10.0, dt_s=DT, periodic=periodic, **kw)


@pytest.fixture
def weio_file(tmp_path):
    tsf = pytest.importorskip("weio.turbsim_file")
    ts = tsf.TurbSimFile()
    ts["u"] = np.stack(analytic())
    ts.update(y=Y, z=Z, t=T, zRef=85.0, uRef=10.0, ID=7)
    ts.write(str(tmp_path / "weio.bts"))
    return tmp_path / "weio.bts", tsf


def test_reads_weio_file(weio_file):
    path, tsf = weio_file
    f = read_bts(path)
    assert f.u.shape == f.v.shape == f.w.shape == (NT, NY, NZ)
    np.testing.assert_allclose(f.y_m, Y, atol=1e-6)
    np.testing.assert_allclose(f.z_m, Z, atol=1e-6)
    np.testing.assert_allclose(f.time_s, T, atol=1e-6)
    assert f.dt_s == pytest.approx(DT, rel=1e-6) and f.hub_height_m == 85.0
    assert f.u_hub_m_s == 10.0 and not f.periodic and f.path == str(path)
    for k, (c, exact) in enumerate(zip((f.u, f.v, f.w), analytic())):
        # weio truncates (astype int16) instead of rounding: its error is < 1 step, not 1/2.
        assert np.max(np.abs(c - exact)) <= f.resolution_m_s[k] * (1 + 1e-6)
    ref = tsf.TurbSimFile(str(path))["u"]       # weio's own reading: the same numbers
    np.testing.assert_allclose(np.stack([f.u, f.v, f.w]), ref, rtol=0, atol=1e-9)


def test_weio_reads_our_file_and_round_trip(tmp_path):
    tsf = pytest.importorskip("weio.turbsim_file")
    exact = analytic()
    path = write_bts(tmp_path / "sub" / "ours.bts", ours(*exact, description="test field"))
    assert path.is_file() and not list(path.parent.glob(".*part*"))
    f = read_bts(path)
    ts = tsf.TurbSimFile(str(path))
    assert ts["ID"] == 7 and ts["info"] == f.description == "test field"
    np.testing.assert_allclose(ts["y"], Y, atol=1e-6)
    np.testing.assert_allclose(ts["z"], Z, atol=1e-6)
    assert ts["dt"] == pytest.approx(DT) and ts["zRef"] == 85.0 and ts["uRef"] == 10.0
    for k, c in enumerate((f.u, f.v, f.w)):
        tol = 0.5 * f.resolution_m_s[k] * (1 + 1e-3)       # our writer rounds
        assert np.max(np.abs(ts["u"][k] - exact[k])) <= tol
        assert np.max(np.abs(c - exact[k])) <= tol
    again = read_bts(write_bts(tmp_path / "again.bts", f))   # our own round trip
    for k, c in enumerate("uvw"):
        assert np.max(np.abs(getattr(again, c) - getattr(f, c))) <= 0.5 * f.resolution_m_s[k] * 1.01


def test_byte_layout_and_orientation(tmp_path):
    """A hand-packed file: y varies fastest, then z bottom-up; tower points after each step."""
    ny, nz, nt = 3, 2, 2
    head = struct.pack("<h4i12fi", 8, nz, ny, 1, nt, 2.0, 3.0, 0.5, 9.0, 80.0, 79.0,
                       *(1.0, 0.0) * 3, 2) + b"hi"
    body = []
    for it in range(nt):
        body += [(100 * it + 10 * iz + iy, -(100 * it + 10 * iz + iy), 7)
                 for iz in range(nz) for iy in range(ny)]
        body.append((500 + it, 0, 0))
    (tmp_path / "hand.bts").write_bytes(head + np.array(body, "<i2").tobytes())
    f = read_bts(tmp_path / "hand.bts")
    assert f.periodic and f.description == "hi" and f.resolution_m_s == (1.0, 1.0, 1.0)
    np.testing.assert_allclose(f.y_m, [-3, 0, 3])
    np.testing.assert_allclose(f.z_m, [79, 81])
    it, iy, iz = np.meshgrid(range(nt), range(ny), range(nz), indexing="ij")
    np.testing.assert_array_equal(f.u, 100 * it + 10 * iz + iy)
    np.testing.assert_array_equal(f.v, -f.u)
    np.testing.assert_array_equal(f.w, 7)
    np.testing.assert_array_equal(f.tower_uvw[:, 0, 0], [500, 501])
    np.testing.assert_allclose(f.z_tower_m, [79])


def test_orientation_against_analytic(weio_file):
    f = read_bts(weio_file[0])
    # u grows with y (0.3 /m) and z (0.05 /m): the mean over time shows both signs.
    mean = f.u.mean(axis=0)
    assert np.all(np.diff(mean, axis=0) > 0.5 * 0.3 * DY)
    assert np.all(np.diff(mean, axis=1) > 0.5 * 0.05 * DZ)
    # at the grid points, interpolation returns the grid values
    yy, zz = np.meshgrid(Y, Z, indexing="ij")
    got = interpolate(f, yy.ravel(), zz.ravel())
    np.testing.assert_allclose(got, f.u.reshape(NT, -1), atol=1e-12)
    # bilinear: midway between the four corners is their mean
    mid = interpolate(f, [Y[2] + DY / 2], [Z[3] + DZ / 2])[:, 0]
    np.testing.assert_allclose(mid, f.u[:, 2:4, 3:5].mean(axis=(1, 2)), atol=1e-12)


@pytest.mark.parametrize("periodic", [False, True])
def test_uniform_field_interpolates_to_its_time_series(tmp_path, periodic):
    big = 12.0 + 2.0 * np.sin(2 * np.pi * T / (NT * DT))
    uniform = np.broadcast_to(big[:, None, None], (NT, NY, NZ))
    zero = np.zeros((NT, NY, NZ))
    f = read_bts(write_bts(tmp_path / "uni.bts", ours(uniform, zero, zero, periodic)))
    rng = np.random.default_rng(1)
    y, z = rng.uniform(Y[0], Y[-1], 25), rng.uniform(Z[0], Z[-1], 25)
    got = interpolate(f, y, z)
    assert got.shape == (NT, 25)
    assert np.max(np.abs(got - big[:, None])) <= 0.5 * f.resolution_m_s[0] * 1.01
    tq = np.array([0.0, 0.025, 3.33, (NT - 1) * DT])
    lin = np.interp(tq, T, big)
    np.testing.assert_allclose(interpolate(f, y, z, t=tq), np.repeat(lin[:, None], 25, 1),
                               atol=0.51 * f.resolution_m_s[0])
    if periodic:   # wraps: one period later is the same; between the last and the first sample
        base = interpolate(f, [0.0], [85.0], t=tq)
        np.testing.assert_allclose(interpolate(f, [0.0], [85.0], t=tq + NT * DT), base,
                                   atol=1e-9)
        half = interpolate(f, [0.0], [85.0], t=[(NT - 0.5) * DT])[0, 0]
        assert half == pytest.approx(0.5 * (f.u[-1, 0, 0] + f.u[0, 0, 0]))
        check_covers(f, [0.0], [85.0], duration_s=10 * NT * DT)
    else:
        with pytest.raises(InputError, match="t ="):
            interpolate(f, [0.0], [85.0], t=[NT * DT])


def _good_bytes(tmp_path):
    exact = analytic()
    return write_bts(tmp_path / "good.bts", ours(*exact, description="abc")).read_bytes()


@pytest.mark.parametrize("case, what", [
    ("truncated", "truncated"), ("bad_id", "file ID"), ("header_only", "truncated"),
    ("short_header", "the header"), ("nan_slope", "finite"), ("zero_dt", "dt of"),
    ("negative_ny", "ny of"), ("trailing", "trailing")])
def test_bad_files(tmp_path, case, what):
    data = bytearray(_good_bytes(tmp_path))
    if case == "truncated":
        data = data[:-7]
    elif case == "bad_id":
        data[0:2] = struct.pack("<h", 3)
    elif case == "header_only":
        data = data[:70 + 3]
    elif case == "short_header":
        data = data[:30]
    elif case == "nan_slope":
        data[42:46] = struct.pack("<f", float("nan"))
    elif case == "zero_dt":
        data[26:30] = struct.pack("<f", 0.0)
    elif case == "negative_ny":
        data[6:10] = struct.pack("<i", -9)
    elif case == "trailing":
        data += b"\0\0"
    path = tmp_path / "bad.bts"
    path.write_bytes(bytes(data))
    with pytest.raises(InputError) as exc:
        read_bts(path)
    assert str(path) in str(exc.value) and what in str(exc.value)


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="nope.bts"):
        read_bts(tmp_path / "nope.bts")


def test_check_covers(tmp_path):
    f = read_bts(write_bts(tmp_path / "f.bts", ours(*analytic())))
    check_covers(f, [Y[0], 0.0, Y[-1]], [Z[0], 85.0, Z[-1]], duration_s=(NT - 1) * DT)
    with pytest.raises(InputError, match="y_points.*f.bts"):
        check_covers(f, [Y[-1] + 0.5], [85.0])
    with pytest.raises(InputError, match="z_points.*f.bts"):
        check_covers(f, [0.0, 0.0], [85.0, Z[0] - 1.0])
    with pytest.raises(InputError, match="duration_s.*f.bts"):
        check_covers(f, [0.0], [85.0], duration_s=NT * DT)
    with pytest.raises(InputError, match="y_points"):
        interpolate(f, [100.0], [85.0])


def test_writer_rejects_bad_fields(tmp_path):
    u, v, w = analytic()
    with pytest.raises(InputError, match="shape"):
        write_bts(tmp_path / "x.bts", ours(u[:, :, :-1], v, w))
    bad = u.copy()
    bad[3, 2, 1] = np.nan
    with pytest.raises(InputError, match="non-finite"):
        write_bts(tmp_path / "x.bts", ours(bad, v, w))
    with pytest.raises(InputError, match="centred"):
        write_bts(tmp_path / "x.bts", TurbSimField(T, Y + 1, Z, u, v, w, 85.0, 10.0, DT))
    assert not (tmp_path / "x.bts").exists()
