"""Directional and two-peaked seas (issue 28): the [sea] section, the cos-2s spreading, the
components, the excitation per heading, and the default's bit-for-bit identity with today's sea."""

import dataclasses
import math

import numpy as np
import pytest
from scipy.special import gammaln

from fowtfd.config import ConfigError, SeaConfig, load_config
from fowtfd.errors import InputError
from fowtfd.models.hydro.database import load_database
from fowtfd.models.hydro.headings import HeadingTable, expand_symmetry
from fowtfd.models.sea_directional import (
    cos2s,
    directional_components,
    directional_record,
    spreading_weights,
)
from fowtfd.models.waves import (
    at_reference_point,
    elevation_at,
    excitation_record,
    jonswap,
    wave_components,
)

HS, TP, GAMMA = 2.66, 7.42, 3.3      # the paper's sea (section 4)
#: measured on the shipped table (benchmarks/hydro_headings.py, docs/sea.md), with a margin:
#: heading 0 against the 1.5 m database 0.91 % (surge) of the band's largest force; 90 deg
#: solved against its symmetry image 0.04 %; 7.5 and 32.5 deg against the interpolation 0.90 %;
#: the parked plant's wave-band surge and pitch at 90 deg 0.25 and 0.26 of the head sea's (the
#: hull's X(omega, 90) has a surge and a pitch part: three columns are not mirror-symmetric about
#: x = 0; the plant matches the RAO with it)
BOUNDS = {"heading0": 0.012, "symmetry": 0.002, "interpolation": 0.012,
          "beam_surge_pitch": 0.3}
REC = 2100.0
DT_F = 0.025                          # the plant's RK4 half substep (0.1 s / 2 substeps / 2)


@pytest.fixture(scope="module")
def db():
    return load_database()


@pytest.fixture(scope="module")
def band(db):
    return (float(db.omega[0]), float(db.omega[-1]))


def isotropic_table(db) -> HeadingTable:
    """The heading-0 excitation turned with the heading every 5 deg: the table of a hull whose
    excitation is isotropic (a C3 hull's in the long-wave limit; a check table, not the
    TripleSpar's)."""
    h, X, worst = expand_symmetry([0.0], db.excitation[:, None, :], rotations=72, mirror=True)
    assert worst < 1e-9           # sway, roll, yaw at heading 0 are BEM noise (~1e-11 of surge)
    return HeadingTable(omega=db.omega, headings_deg=h, excitation=X, periodic=True,
                        source="isotropic check table")


# ----------------------------------------------------------------------------- the section
def test_sea_section_defaults_are_the_paper_sea():
    cfg = load_config()
    assert cfg.sea == SeaConfig() and cfg.sea.is_default
    assert not dataclasses.replace(cfg.sea, heading_deg=30.0).is_default
    assert not dataclasses.replace(cfg.sea, directions=5).is_default
    assert not dataclasses.replace(cfg.sea, swell_hs_m=1.0).is_default


def test_sea_section_ranges(tmp_path):
    with pytest.raises(InputError, match="sea.heading_deg"):
        SeaConfig(heading_deg=200.0)
    with pytest.raises(InputError, match="sea.directions"):
        SeaConfig(directions=0)
    p = tmp_path / "c.toml"
    p.write_text("[sea]\nswell_hs_m = -1.0\n")
    with pytest.raises(ConfigError, match="swell_hs_m"):
        load_config(p)
    p.write_text("[sea]\nheading_deg = 90.0\ndirections = 9\nexcitation_headings_file = 'x.h5'\n")
    c = load_config(p)
    assert c.sea.heading_deg == 90.0 and c.sea.directions == 9
    assert c.sea.excitation_headings_file == str(tmp_path / "x.h5")     # relative to the file


# ----------------------------------------------------------------------------- spreading
@pytest.mark.parametrize("s", [0.5, 1.0, 4.0, 10.0, 25.0, 75.0])
def test_cos2s_is_normalised_and_has_its_circular_moment(s):
    """DNV-RP-C205 3.5.8.4: int D = 1 over the circle; the first circular moment of
    cos^2s(theta/2) is s / (s + 1) (int cos^2s(x) cos 2x over |x| <= pi/2)."""
    th = np.linspace(-math.pi, math.pi, 400001)
    d = cos2s(th, s)
    assert np.trapezoid(d, th) == pytest.approx(1.0, abs=1e-9)
    assert np.trapezoid(d * np.cos(th), th) == pytest.approx(s / (s + 1), abs=1e-9)
    # negative control: the full-angle cos^2s normalised as the half-angle one is not a density
    wrong = math.exp(gammaln(s + 1) - gammaln(s + 0.5)) / (2 * math.sqrt(math.pi)) \
        * np.cos(th / 1) ** 2 * np.cos(th) ** (2 * s - 2)
    assert abs(np.trapezoid(np.where(np.abs(th) <= math.pi / 2, wrong, 0), th) - 1) > 1e-2


def test_spreading_weights():
    o, w, held = spreading_weights(10.0, 1)
    assert o.tolist() == [0.0] and w.tolist() == [1.0] and held == 1.0
    o, w, held = spreading_weights(10.0, 9, 360.0)
    assert w.sum() == pytest.approx(1.0, abs=1e-14) and held == pytest.approx(1.0, abs=1e-12)
    assert o[4] == 0.0 and np.allclose(o, -o[::-1]) and np.allclose(w, w[::-1])
    assert w.argmax() == 4
    # the bins' mean direction: s / (s + 1) when the bins are fine (9 bins of 40 deg: 0.891, the
    # cos of a bin's centre against its mean over the bin)
    o, w, _ = spreading_weights(10.0, 61, 360.0)
    assert np.sum(w * np.cos(np.radians(o))) == pytest.approx(10 / 11, abs=1e-3)
    o, w, held = spreading_weights(1.0, 5, 90.0)        # a narrow range of a broad spread
    assert held < 0.6 and w.sum() == pytest.approx(1.0)


# ----------------------------------------------------------------------------- components
def test_one_direction_at_heading_0_is_todays_sea_bit_for_bit(db, band):
    """The directional synthesis with one direction, heading 0, no swell draws today's
    components, and its record (summed over directions first) is today's, bit for bit."""
    today = wave_components(HS, TP, seed=5, record_s=REC, omega_band=band, gamma=GAMMA)
    sea = SeaConfig()
    same = directional_components(sea, HS, TP, seed=5, record_s=REC, omega_band=band,
                                  gamma=GAMMA)
    for k in ("omega", "amplitude", "phase"):
        assert np.array_equal(getattr(today, k), getattr(same, k)), k
    e0, F0 = excitation_record(today, db, DT_F)
    e1, F1 = excitation_record(same, db, DT_F, HeadingTable.from_database(db))
    assert np.array_equal(e0, e1) and np.array_equal(F0, F1)
    # negative control: another seed is another sea
    other = directional_components(sea, HS, TP, seed=6, record_s=REC, omega_band=band,
                                   gamma=GAMMA)
    assert not np.array_equal(other.phase, today.phase)


def test_spread_and_swell_variance_and_independent_phases(db, band):
    sea = SeaConfig(directions=9, heading_deg=30.0, swell_hs_m=1.5, swell_tp_s=14.0,
                    swell_heading_deg=-90.0)
    w = directional_components(sea, HS, TP, seed=5, record_s=REC, omega_band=band, gamma=GAMMA)
    n_k = len(wave_components(HS, TP, seed=5, record_s=REC, omega_band=band).omega)
    assert len(w.omega) == 2 * 9 * n_k
    m0 = 0.5 * np.sum(w.amplitude ** 2)
    om = np.linspace(band[0], band[1], 400001)
    want = np.trapezoid(jonswap(om, HS, TP, GAMMA) + jonswap(om, 1.5, 14.0, GAMMA), om)
    assert m0 == pytest.approx(want, rel=1e-3)
    wind = w.direction_deg[: 9 * n_k]
    assert set(np.round(np.unique(wind) - 30.0, 9) % 360) == set(np.arange(-4, 5) * 40.0 % 360)
    assert np.all((wind > -180) & (wind <= 180))
    # the swell leaves the wind sea's phases as they were
    alone = directional_components(dataclasses.replace(sea, swell_hs_m=0.0), HS, TP, seed=5,
                                   record_s=REC, omega_band=band, gamma=GAMMA)
    assert np.array_equal(alone.phase, w.phase[: 9 * n_k])
    # the elevation at the reference point: the sum of all components, collapsed per frequency
    t = np.arange(0, 200, 0.7)
    ref = sum(a * np.cos(om * t + ph) for om, a, ph in zip(w.omega, w.amplitude, w.phase))
    assert np.allclose(elevation_at(w, t), ref, atol=1e-9)
    assert len(at_reference_point(w).omega) == n_k


def test_spread_loads_sum_over_directions(db, band):
    """The record of a spread sea equals the sum of the records of its directions taken one at a
    time (each a long-crested sea at its heading): the summing over directions is exact."""
    table = isotropic_table(db)
    sea = SeaConfig(directions=5, heading_deg=20.0, spreading_exponent=4.0)
    w = directional_components(sea, HS, TP, seed=2, record_s=REC, omega_band=band, gamma=GAMMA)
    n = round(REC / DT_F)
    _, F = directional_record(w, db, n, table)
    acc = np.zeros_like(F)
    for beta in np.unique(w.direction_deg):
        sel = w.direction_deg == beta
        one = dataclasses.replace(w, omega=w.omega[sel], amplitude=w.amplitude[sel],
                                  phase=w.phase[sel], direction_deg=w.direction_deg[sel])
        acc += directional_record(one, db, n, table)[1]
    assert np.allclose(F, acc, rtol=0, atol=1e-9 * np.abs(F).max())
    assert np.std(F[:, 1]) > 0.2 * np.std(F[:, 0])          # sway appears off the x axis


# ----------------------------------------------------------------------------- heading tables
def write_table(path, headings, X, *, rotations=1, mirror=False, omega=None, db=None):
    import h5py
    with h5py.File(path, "w") as h:
        h["omega"] = db.omega if omega is None else omega
        h["headings_deg"] = np.asarray(headings, float)
        h["excitation"] = X
        h.attrs["symmetry_rotations"] = rotations
        h.attrs["symmetry_mirror"] = mirror
    return path


def test_heading_table_interpolation_and_range(db):
    t = isotropic_table(db)
    assert np.array_equal(t.on_grid(0.0), db.excitation)                   # a stored heading
    assert np.array_equal(t.on_grid(-30.0), t.on_grid(330.0))               # periodic
    mid = t.on_grid(2.5)
    assert np.allclose(mid, 0.5 * (t.on_grid(0.0) + t.on_grid(5.0)))        # linear, complex
    one = HeadingTable.from_database(db)
    assert np.array_equal(one.on_grid(360.0), db.excitation)
    with pytest.raises(InputError, match="wave heading"):
        one.on_grid(30.0)
    part = HeadingTable(omega=db.omega, headings_deg=np.array([0.0, 90.0]),
                        excitation=t.excitation[:, [0, 18]], periodic=False)
    assert np.allclose(part.on_grid(-270.0), part.on_grid(90.0))
    with pytest.raises(InputError, match="0..90"):
        part.on_grid(120.0)


def test_symmetry_expansion_turns_and_mirrors(db):
    """C3 + mirror from a 0..60 domain: the image of 60 (itself, and -60 turned by 120) agree for
    a table that has the symmetry, and not for one that does not (negative control)."""
    h, X, worst = expand_symmetry([0.0], db.excitation[:, None, :], rotations=4, mirror=False)
    assert h.tolist() == [0.0, 90.0, 180.0, 270.0] and worst == 0.0
    assert np.allclose(X[:, 1, 1], X[:, 0, 0]) and np.allclose(X[:, 1, 3], -X[:, 0, 4])
    assert np.allclose(X[:, 2, 0], -X[:, 0, 0]) and np.allclose(X[:, 2, 2], X[:, 0, 2])
    iso = isotropic_table(db)
    dom = iso.excitation[:, :13]                                 # 0..60 deg
    h, X, worst = expand_symmetry(np.arange(0, 61, 5.0), dom, rotations=3, mirror=True)
    assert len(h) == 72 and worst < 1e-12
    assert np.allclose(X, iso.excitation, atol=1e-9 * np.abs(dom).max())
    bad = dom.copy()
    bad[:, 12, 1] += 0.1 * np.abs(dom[..., 0]).max()      # a sway at 60 deg its mirror lacks
    assert expand_symmetry(np.arange(0, 61, 5.0), bad, rotations=3, mirror=True)[2] > 0.05


def test_heading_table_file_checks(tmp_path, db):
    from fowtfd.models.hydro.headings import load_heading_table
    p = write_table(tmp_path / "t.h5", [0.0], db.excitation[:, None, :], rotations=72,
                    mirror=True, db=db)
    t = load_heading_table(p, db)
    assert t.periodic and len(t.headings_deg) == 72
    q = write_table(tmp_path / "q.h5", [0.0], db.excitation[:-1, None, :], db=db,
                    omega=db.omega[:-1])
    with pytest.raises(ConfigError, match="frequencies"):
        load_heading_table(q, db)
    with pytest.raises(ConfigError, match="not found"):
        load_heading_table(tmp_path / "none.h5", db)


# ----------------------------------------------------------------------------- the plant
@pytest.fixture(scope="module")
def parked_nodrag(config):
    from fowtfd.models.simulate import Plant
    return Plant(config, aerodynamics=False, closed_loop=False, drag=False)


def _with_sea(plant, **sea):
    """The same compiled plant with another [sea] (the sea is not part of the compiled code)."""
    p = object.__new__(type(plant))
    p.__dict__.update(plant.__dict__)
    p.config = dataclasses.replace(plant.config, sea=SeaConfig(**sea))
    return p


def _x_direct(path, omega, beta):
    """X(omega, beta) read from the table file at a stored heading: magnitude and unwrapped phase
    interpolated in frequency (the plant's documented interpolation), by hand."""
    import h5py
    with h5py.File(path, "r") as h:
        om, hd, X = h["omega"][()], h["headings_deg"][()], h["excitation"][()]
    j = int(np.flatnonzero(np.abs(hd - beta) < 1e-9)[0])
    return np.array([np.interp(omega, om, np.abs(X[:, j, d]))
                     * np.exp(1j * np.interp(omega, om, np.unwrap(np.angle(X[:, j, d]))))
                     for d in range(6)])


@pytest.mark.parametrize("which", ["isotropic", "shipped"])
def test_plant_load_of_one_component_at_30_deg_is_the_tables(parked_nodrag, db, tmp_path, which):
    """One regular component travelling to 30 deg: the plant's load (after its start-up ramp) is
    Re X(omega, 30) a e^{i(omega t + phi)}, X read from the table file directly (the shipped
    TripleSpar table, which stores 30 deg, and a check table); sway and roll are loaded; the
    same component at 0 deg loads them not."""
    from fowtfd.models.hydro.headings import shipped_heading_table_path
    table = shipped_heading_table_path() if which == "shipped" else write_table(
        tmp_path / "iso.h5", np.arange(0, 360, 30.0), isotropic_table(db).excitation[:, ::6],
        db=db)
    pl = _with_sea(parked_nodrag, heading_deg=30.0,
                   excitation_headings_file="" if which == "shipped" else str(table))
    rec, k = 400.0, 51                                   # omega = 0.801 rad/s
    om = 2 * math.pi * k / rec
    one = dict(omega=np.array([om]), amplitude=np.array([1.3]), phase=np.array([0.4]),
               record_s=rec, hs_m=0.0, tp_s=0.0, gamma=math.nan, seed=-1)
    from fowtfd.models.waves import WaveComponents
    w30 = WaveComponents(**one, direction_deg=np.array([30.0]))
    n_fine = 2 * pl.ns * 3000 + 1                        # 300 s
    _, eta, F = pl._wave_loads(w30, None, n_fine, 0, 0, 0, 0, 0)
    t = np.arange(n_fine) * pl.dt / (2 * pl.ns)
    late = t >= pl.config.plant.wave_ramp_s
    X = _x_direct(table, om, 30.0)
    want = (np.exp(1j * (om * t[late] + 0.4))[:, None] * 1.3 * X[None, :]).real
    scale = np.abs(want).max(axis=0)
    assert np.allclose(F[late], want, rtol=0, atol=1e-9 * scale.max())
    assert np.all(np.abs(want).max(axis=0)[[1, 3]] > 0.3 * scale[[0, 4]])   # sway, roll
    assert np.allclose(eta[late], 1.3 * np.cos(om * t[late] + 0.4), atol=1e-12)
    w0 = WaveComponents(**one, direction_deg=np.array([0.0]))
    F0 = pl._wave_loads(w0, None, n_fine, 0, 0, 0, 0, 0)[2]
    assert np.abs(F0[:, [1, 3, 5]]).max() < 1e-6 * np.abs(F0[:, 0]).max()
    assert np.allclose(F0[late], (np.exp(1j * (om * t[late] + 0.4))[:, None] * 1.3
                                  * _x_direct(table, om, 0.0)[None, :]).real,
                       rtol=0, atol=1e-9 * scale.max())
    # negative control: the table's 60 deg column is not the 30 deg load
    assert not np.allclose(F[late], (np.exp(1j * (om * t[late] + 0.4))[:, None] * 1.3
                                     * _x_direct(table, om, 60.0)[None, :]).real,
                           rtol=0, atol=1e-3 * scale.max())


def test_newman_with_a_directional_sea_is_refused(parked_nodrag, db, tmp_path):
    table = write_table(tmp_path / "iso.h5", [0.0], db.excitation[:, None, :], rotations=72,
                        mirror=True, db=db)
    pl = _with_sea(parked_nodrag, heading_deg=45.0, excitation_headings_file=str(table))
    pl.config = dataclasses.replace(pl.config, plant=dataclasses.replace(
        pl.config.plant, second_order="newman", mean_drift_file="x.csv"))
    with pytest.raises(InputError, match="newman"):
        pl.run(wind=0.0, duration_s=10.0, hs=HS, tp=TP)


def _rao_std(pl, waves, table, beta, lo, hi):
    """The wave-band std of each DOF from the database's RAO: xi_k = Z(omega_k)^-1 X(omega_k,
    beta) a_k, Z = -w^2 (M + A) + i w B + K (the parked plant's stiffness at its equilibrium)."""
    import casadi as ca

    from fowtfd.models.steady import steady_state
    from fowtfd.models.waves import interp_complex
    m, db = pl.model, pl.db
    s = steady_state(m, None)
    pose = ca.MX.sym("pose", 6)
    xd = m.f(ca.vertcat(ca.DM(s.x[:7]), pose), s.u, ca.DM.zeros(12), s.p)[0]
    J = np.asarray(ca.Function("J", [pose], [ca.jacobian(xd[1:7], pose)])(s.x[7:13]))
    M = m.budget.rigid_body_mass_matrix()
    K = -(M + m.added_mass_inf) @ J
    Xb = table.on_grid(beta)
    var = np.zeros(6)
    for w, a in zip(waves.omega, waves.amplitude):
        if not lo <= w <= hi:
            continue
        A = np.array([[np.interp(w, db.omega, db.added_mass[:, i, j]) for j in range(6)]
                      for i in range(6)])
        B = np.array([[np.interp(w, db.omega, db.radiation_damping[:, i, j]) for j in range(6)]
                      for i in range(6)])
        X = np.array([interp_complex(np.array([w]), db.omega, Xb[:, d])[0] for d in range(6)])
        xi = np.linalg.solve(-w**2 * (M + A) + 1j * w * B + K, X * a)
        var += np.abs(xi) ** 2 / 2
    return np.sqrt(var)


def _band_std(y, dt, lo, hi):
    c = np.fft.rfft(y - y.mean())
    w = 2 * math.pi * np.fft.rfftfreq(len(y), dt)
    c[(w < lo) | (w > hi)] = 0
    return float(np.std(np.fft.irfft(c, len(y))))


@pytest.mark.parametrize("which", ["isotropic", "shipped"])
def test_beam_sea_response_matches_the_rao(parked_nodrag, db, tmp_path, which):
    """Waves travelling to 90 deg (long-crested, the paper's Hs and Tp): the parked plant's
    response in the wave band (0.3..2.3 rad/s) matches the database's RAO with X(omega, 90)
    within 5 % in every DOF that moves (above 5 % of the largest of its kind); sway and roll
    appear and surge and pitch drop against the head sea (0 deg).  Two tables: the isotropic
    check table (surge and pitch vanish at 90 deg) and the shipped TripleSpar table."""
    path = "" if which == "shipped" else str(write_table(
        tmp_path / "iso.h5", [0.0], db.excitation[:, None, :], rotations=72, mirror=True, db=db))
    lo, hi = 0.3, 2.3
    out = {}
    from fowtfd.models.hydro.headings import heading_table_for
    for beta in (0.0, 90.0):
        pl = _with_sea(parked_nodrag, heading_deg=beta, excitation_headings_file=path)
        r = pl.run(wind=0.0, duration_s=1400.0, hs=HS, tp=TP, seed=4)
        sel = r.time >= 200.0
        got = np.array([_band_std(r.outputs[k][sel], r.dt, lo, hi)
                        for k in ("surge", "sway", "heave", "roll", "pitch", "yaw")])
        want = _rao_std(pl, r.waves, heading_table_for(pl.config, pl.db), beta, lo, hi)
        out[beta] = got
        for d in range(5):
            kind = want[:3] if d < 3 else want[3:]
            if want[d] > 0.05 * kind.max():
                assert got[d] == pytest.approx(want[d], rel=0.05), (which, beta, d, got, want)
    assert out[90.0][1] > 0.9 * out[0.0][0] and out[90.0][3] > 0.5 * out[0.0][4]
    drop = 0.02 if which == "isotropic" else BOUNDS["beam_surge_pitch"]
    assert out[90.0][0] < drop * out[0.0][0] and out[90.0][4] < drop * out[0.0][4], out
    assert out[0.0][1] < 0.02 * out[90.0][1]


# ----------------------------------------------------------------------------- the shipped table
@pytest.fixture(scope="module")
def shipped(db):
    import h5py

    from fowtfd.models.hydro.headings import load_heading_table, shipped_heading_table_path
    path = shipped_heading_table_path()
    with h5py.File(path, "r") as h:
        raw = {k: h[k][()] for k in ("headings_deg", "excitation", "check_headings_deg",
                                     "check_excitation")}
        raw["attrs"] = dict(h.attrs)
    return load_heading_table(path, db), raw


def _band_error(a, b, db, lo=0.3, hi=1.6):
    """max over the sea's band (0.3..1.6 rad/s: 99 % of the paper sea's variance below 1.6) of
    |a - b|, relative to the band's largest |b| of the forces, of the moments."""
    sel = (db.omega >= lo) & (db.omega <= hi)
    scale = np.repeat([np.abs(b[sel, :3]).max(), np.abs(b[sel, 3:]).max()], 3)
    return np.abs(a[sel] - b[sel]).max(axis=0) / scale


def test_shipped_table_against_the_database_symmetry_and_interpolation(shipped, db):
    """The shipped table (benchmarks/hydro_headings.py): heading 0 against the shipped database
    (the coarser mesh's error), the symmetry (90 deg solved against its image of -30 deg turned
    by 120), the interpolation between 5-deg headings (7.5 and 32.5 deg solved); measured
    bounds (docs/sea.md)."""
    table, raw = shipped
    assert len(table.headings_deg) == 72 and table.periodic
    e0 = _band_error(table.on_grid(0.0), db.excitation, db)
    assert e0[[0, 2, 4]].max() < BOUNDS["heading0"], e0
    checks = dict(zip(raw["check_headings_deg"].tolist(), np.moveaxis(raw["check_excitation"],
                                                                          1, 0)))
    e90 = _band_error(table.on_grid(90.0), checks[90.0], db)
    assert e90.max() < BOUNDS["symmetry"], e90
    for b in (7.5, 32.5):
        e = _band_error(table.on_grid(b), checks[b], db)
        assert e.max() < BOUNDS["interpolation"], (b, e)
    # negative control: the nearest stored heading without interpolation is worse
    near = _band_error(table.on_grid(30.0), checks[32.5], db)
    assert near.max() > _band_error(table.on_grid(32.5), checks[32.5], db).max()


# ----------------------------------------------------------------------------- the command line
def test_simulate_sea_flags_map_to_the_section(capsys):
    import argparse

    from fowtfd.cli import main
    from fowtfd.cli.simulate import SEA_FLAGS, add_parser, with_sea_flags
    sub = argparse.ArgumentParser().add_subparsers()
    add_parser(sub)
    args = sub.choices["simulate"].parse_args(
        ["--wave-heading", "45", "--directions", "7", "--spreading", "4", "--swell-hs", "1.2",
         "--swell-tp", "13", "--swell-gamma", "2", "--swell-heading", "-90",
         "--swell-spreading", "30"])
    sea = with_sea_flags(load_config(), args).sea
    assert (sea.heading_deg, sea.directions, sea.spreading_exponent, sea.swell_hs_m,
            sea.swell_tp_s, sea.swell_gamma, sea.swell_heading_deg,
            sea.swell_spreading_exponent) == (45.0, 7, 4.0, 1.2, 13.0, 2.0, -90.0, 30.0)
    assert {f for _, f, _, _ in SEA_FLAGS} <= {f.name for f in dataclasses.fields(SeaConfig)}
    none = sub.choices["simulate"].parse_args([])
    assert with_sea_flags(load_config(), none).sea == SeaConfig()        # no flag: the config's
    assert main(["simulate", "--wave-heading", "200", "--duration", "10", "--json",
                 "--out", "x.h5"]) == 2
    assert "sea.heading_deg" in capsys.readouterr().out
