"""Issue 28 against OpenFAST: the wind from off the x axis and a steady current, fowtfd against
OpenFAST 4.1.2 runs of the VolturnUS-S deck (benchmarks/openfast/reference_cases.py, split "site";
committed means of the last 342 s, three surge periods of 114 s; docs/wind_direction.md and
docs/sea.md "Current" have the tables).

* st12_wd30_ny30: steady 12 m/s, still water, InflowWind ``PropagationDir = -30`` (the wind
  travels towards +30 deg from +x towards +y), ElastoDyn ``NacYaw = 30`` (the rotor faces it);
  st12_wd30: the same wind with the nacelle at 0 (a 30 deg yaw error).  fowtfd: the deck as
  imported, tower and blades rigid (``[yaw]`` is modelled on the rigid turbine only), ``[yaw]
  mode = "fixed"`` at the run's angles, the steady state at 12 m/s.
* cur0 / cur60: no wind, no waves, a 1 m/s depth-independent current to 0 / 60 deg on hull and
  lines (SeaState CurrDIV, MoorDyn WaterKin SEASTATE); cur0_hull: on the hull alone.  The deck's
  hull has no Morison members (HydroDyn NMembers 0; its drag is AddBQuad on the body's velocity),
  so the lines carry all of the current's load.  fowtfd: the MoorDyn plant's lines (MoorDyn-C,
  Currents = 1, the deck's line type) held at OpenFAST's equilibrium pose: the horizontal load
  the current's drag adds must cancel the mooring's restoring there.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import h5py
import numpy as np
import pytest

from fowtfd.config import BladesConfig, TowerConfig
from fowtfd.models.fowt import POSE, fowt_model
from fowtfd.models.steady import steady_state

DATA = Path(__file__).resolve().parent / "data" / "openfast"
AVERAGE_S = 342.0


def means(case: str) -> dict:
    with h5py.File(DATA / f"{case}.h5", "r") as f:
        t = f["time"][:]
        keep = t >= t[-1] - AVERAGE_S
        return {k: float(np.mean(f["channels"][k][:][keep])) for k in f["channels"]}


def yawed(cfg, wind_direction_deg: float, nacelle_yaw_deg: float):
    cfg = dataclasses.replace(cfg, tower=TowerConfig(), blades=BladesConfig())
    return dataclasses.replace(cfg, yaw=dataclasses.replace(
        cfg.yaw, mode="fixed", wind_direction_deg=wind_direction_deg,
        nacelle_yaw_deg=nacelle_yaw_deg))


def steady(cfg, wind: float = 12.0) -> dict:
    m = fowt_model(cfg)
    s = steady_state(m, wind)
    p = s.x[POSE]
    out = {"PtfmSurge": p[0], "PtfmSway": p[1], "PtfmYaw": math.degrees(p[5])}
    for i in range(m.n_fault // 2):
        out[f"FAIRTEN{i + 1}"] = s.y[7 + i]
    return out


def offset_error(fw: dict, of: dict) -> float:
    """|fowtfd's horizontal offset - OpenFAST's| / |OpenFAST's|."""
    d = math.hypot(fw["PtfmSurge"] - of["PtfmSurge"], fw["PtfmSway"] - of["PtfmSway"])
    return d / math.hypot(of["PtfmSurge"], of["PtfmSway"])


def tension_errors(fw: dict, of: dict) -> list[float]:
    return [fw[f"FAIRTEN{i}"] / of[f"FAIRTEN{i}"] - 1.0 for i in (1, 2, 3)]


@pytest.fixture(scope="module")
def deck(iea15_v4_config):
    return iea15_v4_config[0]


def test_the_wind_from_30_deg_with_the_rotor_facing_it(deck):
    """Measured: offset 2.9 % of OpenFAST's 22.2 m (surge 16.59 against 16.77 m, sway 13.93
    against 14.54 m), its direction 40.0 against 40.9 deg, fairlead tensions -1.0 / +0.2 / -0.5 %.
    Negative control: the same wind along +x (today's model) misses the offset by 66 %."""
    of = means("st12_wd30_ny30")
    fw = steady(yawed(deck, -30.0, 30.0))
    assert offset_error(fw, of) < 0.05, (fw, of)
    ang = math.degrees(math.atan2(fw["PtfmSway"], fw["PtfmSurge"]))
    assert abs(ang - math.degrees(math.atan2(of["PtfmSway"], of["PtfmSurge"]))) < 2.0
    assert max(abs(e) for e in tension_errors(fw, of)) < 0.02
    along_x = steady(dataclasses.replace(deck, tower=TowerConfig(), blades=BladesConfig()))
    assert offset_error(along_x, of) > 0.5


def test_a_30_deg_yaw_error_surge_and_tensions(deck):
    """The nacelle at 0 in the wind from 30 deg: the cosine model's thrust (U cos gamma) puts the
    surge and the tensions where OpenFAST has them.  Measured: surge 19.75 against 19.93 m
    (-0.9 %), tensions -0.9 / +2.7 / -2.6 %."""
    of = means("st12_wd30")
    fw = steady(yawed(deck, -30.0, 0.0))
    assert abs(fw["PtfmSurge"] / of["PtfmSurge"] - 1.0) < 0.03
    assert max(abs(e) for e in tension_errors(fw, of)) < 0.04


@pytest.fixture(scope="module")
def deck_yaw(deck, tmp_path_factory):
    """The deck with the committed in-plane load tables of its rotor (the flexible blades; the
    yaw error's and the shear's; tests/data/iea15mw_v4_yaw_loads.h5,
    benchmarks/yaw_loads_table.py)."""
    from fowtfd.models.rotor.tables import load_tables, save_tables
    with h5py.File(DATA.parent / "iea15mw_v4_yaw_loads.h5", "r") as f:
        d = {k: f[k][()] for k in ("yaw_tsr", "yaw_pitch_rad", "yaw_sin2_skew", "yaw_loads",
                                   "yaw_shear_loads")}
    t = dataclasses.replace(load_tables(deck.rotor.tables_file), **d)
    path = save_tables(tmp_path_factory.mktemp("yaw_table") / "rotor_tables.h5", t)
    return dataclasses.replace(deck, rotor=dataclasses.replace(deck.rotor, tables_file=str(path)))


def with_inplane(cfg):
    return dataclasses.replace(cfg, yaw=dataclasses.replace(cfg.yaw, inplane_loads="bem"))


def test_a_30_deg_yaw_error_sway_and_yaw(deck_yaw):
    """With the yawed rotor's in-plane loads ([yaw] inplane_loads = "bem", the flexible blades'
    tables) the platform sways 2.33 m against OpenFAST's 2.45 (-4.9 %; tolerance 10 %) and yaws
    1.87 against 1.80 deg (tolerance 0.5 deg); surge -1.3 %, tensions -1.1 / +0.4 / +0.1 %.
    Negative control: without them (the cosine model's thrust along the shaft, until part 2 a
    strict xfail here) 0.43 m and -0.19 deg."""
    of = means("st12_wd30")
    fw = steady(with_inplane(yawed(deck_yaw, -30.0, 0.0)))
    assert abs(fw["PtfmSway"] - of["PtfmSway"]) < 0.1 * abs(of["PtfmSway"])
    assert abs(fw["PtfmYaw"] - of["PtfmYaw"]) < 0.5
    assert abs(fw["PtfmSurge"] / of["PtfmSurge"] - 1.0) < 0.03
    assert max(abs(e) for e in tension_errors(fw, of)) < 0.04
    off = steady(yawed(deck_yaw, -30.0, 0.0))
    assert abs(off["PtfmSway"] - of["PtfmSway"]) > 0.5 * abs(of["PtfmSway"])
    assert abs(off["PtfmYaw"] - of["PtfmYaw"]) > 1.5


def test_a_20_deg_yaw_error_at_16_m_s(deck, deck_yaw):
    """st16_wd20_loads (16 m/s, wind from 20 deg, nacelle 0): OpenFAST's rotor carries no yaw
    moment here (0.01 MN m).  fowtfd with the in-plane loads: sway 0.35 against 0.31 m, yaw
    -0.08 against -0.19 deg; the cosine model alone 0.51 m, -0.27 deg (tolerances 0.5 m,
    0.5 deg; surge 3 %).  With the rigid blades' table (and the rigid shear tilt moment) the
    yaw was -1.54 deg."""
    of = means("st16_wd20_loads")
    for cfg in (yawed(deck, -20.0, 0.0), with_inplane(yawed(deck_yaw, -20.0, 0.0))):
        fw = steady(cfg, wind=16.0)
        assert abs(fw["PtfmYaw"] - of["PtfmYaw"]) < 0.5
        assert abs(fw["PtfmSway"] - of["PtfmSway"]) < 0.5
        assert abs(fw["PtfmSurge"] / of["PtfmSurge"] - 1.0) < 0.03


def test_the_aligned_rotor_yaw_with_inplane_loads(deck_yaw):
    """The wind along the rotor at 12 m/s (st12_loads = st12): OpenFAST's rotor has a yaw moment
    of 3.27 MN m (the shear's 1P load on the flexible blades) and the platform yaws 0.54 deg;
    fowtfd with the in-plane loads 0.49 deg (tolerance 0.5 deg).  Negative control: without
    them -0.23 deg."""
    of = means("st12_loads")
    assert abs(steady(with_inplane(yawed(deck_yaw, 0.0, 0.0)))["PtfmYaw"] - of["PtfmYaw"]) < 0.5
    assert abs(steady(yawed(deck_yaw, 0.0, 0.0))["PtfmYaw"] - of["PtfmYaw"]) > 0.5


@pytest.mark.xfail(strict=True, reason="measured: the wind from 30 deg with the rotor facing it "
                   "(st12_wd30_ny30): fowtfd with the in-plane loads yaws -0.20 against "
                   "OpenFAST's 0.56 deg (without them -0.91)")
def test_the_wind_from_30_deg_rotor_facing_it_yaw_with_inplane_loads(deck_yaw):
    of = means("st12_wd30_ny30")
    fw = steady(with_inplane(yawed(deck_yaw, -30.0, 30.0)))
    assert abs(fw["PtfmYaw"] - of["PtfmYaw"]) < 0.5


def shaft_loads(case: str) -> tuple[np.ndarray, np.ndarray]:
    """AeroDyn's rotor force and moment (RtFld*h, about the hub, the rotating hub system) in the
    non-rotating shaft frame: turned back by ElastoDyn's Azimuth, then averaged (the means of the
    last 342 s; the same as the inertial RtFld*i turned into the shaft frame to 0.1 %)."""
    with h5py.File(DATA / f"{case}.h5", "r") as f:
        t = f["time"][:]
        keep = t >= t[-1] - AVERAGE_S
        c = {k: f["channels"][k][:][keep].astype(float) for k in f["channels"]}
    psi = np.radians(c["Azimuth"])
    out = []
    for q in ("F", "M"):
        y, z = c[f"RtFld{q}yh"], c[f"RtFld{q}zh"]
        out.append(np.array([c[f"RtFld{q}xh"].mean(), (y * np.cos(psi) - z * np.sin(psi)).mean(),
                             (y * np.sin(psi) + z * np.cos(psi)).mean()]))
    return out[0], out[1]


@pytest.fixture(scope="module")
def rotor_bem(deck):
    """The deck's blade and first flap mode, and the BEM's hub loads at a case's operating point
    (OpenFAST's rotor speed, pitch, platform pitch and yaw; the power-law shear 0.14 about 150 m;
    the frozen wake with Pitt and Peters' skew, fowtfd.models.rotor.yawload.hub_loads)."""
    from fowtfd.importers.openfast import deck_blade
    from fowtfd.models.blades import blade_modes
    from fowtfd.models.rotor.yawload import hub_loads
    blade = deck_blade(DATA.parent / "iea15mw_v4" / "IEA-15-240-RWT-UMaineSemi"
                       / "IEA-15-240-RWT-UMaineSemi.fst")
    modes = blade_modes(dataclasses.replace(deck, blades=dataclasses.replace(deck.blades,
                                                                           flap_modes=1)))

    def at(case, heading_deg, wind, deflected=True):
        m = means(case)
        h = hub_loads(blade, wind, m["RotSpeed"] * math.pi / 30, math.radians(m["BldPitch1"]),
                      math.radians(heading_deg - m["PtfmYaw"]),
                      tilt_rad=math.radians(deck.rotor.tilt_deg + m["PtfmPitch"]),
                      shear_exponent=0.14, hub_height_m=150.0, azimuths=8,
                      modes=modes if deflected else None)
        return h["force_N"], h["moment_Nm"]
    return at


def test_yawed_rotor_yaw_moment_against_openfast(rotor_bem):
    """st12_wd30_loads (12 m/s, a 30 deg yaw error): OpenFAST's rotor carries a yaw moment of
    10.37 MN m about the hub, the BEM with the flexible blades (quasi-static at each azimuth: tip
    10.9 m downwind, +-1.7 m at 1P) 10.55 MN m: within 15 % of OpenFAST's in-plane moment
    (12.1 MN m; measured 1.5 %); thrust and torque within 2 % (measured +0.5 %, 0.0 %).
    Negative control: the rigid blades' 2.3 MN m miss it by 8.1 MN m."""
    F, M = shaft_loads("st12_wd30_loads")
    f, m = rotor_bem("st12_wd30_loads", 30.0, 12.0)
    scale = float(np.hypot(M[1], M[2]))
    assert abs(m[2] - M[2]) < 0.15 * scale, (m, M)
    assert abs(f[0] / F[0] - 1.0) < 0.02 and abs(m[0] / M[0] - 1.0) < 0.02
    _, m_rigid = rotor_bem("st12_wd30_loads", 30.0, 12.0, deflected=False)
    assert abs(m_rigid[2] - M[2]) > 0.4 * scale


@pytest.mark.parametrize("case, heading, wind", [("st12_wd30_loads", 30.0, 12.0),
                                                 ("st16_wd20_loads", 20.0, 16.0)])
def test_yawed_rotor_inplane_moment_against_openfast(rotor_bem, case, heading, wind):
    """The in-plane moment vector (tilt and yaw) of the BEM with the flexible blades against
    OpenFAST's, within 15 % of its magnitude: measured 1.9 % at 12 m/s 30 deg (6.19, 10.55
    against 6.33, 10.37 MN m), 7.5 % at 16 m/s 20 deg (7.62, 0.50 against 7.37, 0.01 MN m).
    With the blades deflected by their mean loads alone (no 1P response) it was 38 % and 40 %."""
    _, M = shaft_loads(case)
    _, m = rotor_bem(case, heading, wind)
    assert float(np.hypot(*(m[1:] - M[1:]))) < 0.15 * float(np.hypot(*M[1:]))


@pytest.mark.parametrize("case, heading, wind", [
    ("st12_wd30_loads", 30.0, 12.0),
    pytest.param("st16_wd20_loads", 20.0, 16.0, marks=pytest.mark.xfail(
        strict=True, reason="measured: at 16 m/s 20 deg the BEM's in-plane force (-8.2, +10.8 kN) "
        "misses OpenFAST's (-13.1, +20.1 kN) by 44 % of its magnitude"))])
def test_yawed_rotor_inplane_force_against_openfast(rotor_bem, case, heading, wind):
    """The in-plane (side and vertical) force within 15 % of OpenFAST's magnitude: measured
    4.1 % at 12 m/s 30 deg (+27.4, -24.3 against +28.7, -25.2 kN; the rigid blades' -13, +24)."""
    F, _ = shaft_loads(case)
    f, _ = rotor_bem(case, heading, wind)
    assert float(np.hypot(*(f[1:] - F[1:]))) < 0.15 * float(np.hypot(*F[1:]))


def test_openfast_blades_flexibility_makes_the_sway_and_yaw():
    """The reference itself: st12_wd30_loads with the blades rigid (ElastoDyn FlapDOF1/2,
    EdgeDOF off; st12_wd30_loads_noblade) sways 0.47 m and yaws 0.65 deg instead of 2.45 m and
    1.80 deg; its rotor's yaw moment falls from 10.3 to 3.5 MN m, its side force turns from +29
    to -31 kN.  The yawed rotor's sway and yaw are the flexible blades' (their mean downwind
    deflection turns the upwind cone's axial share of the in-plane wind round)."""
    flex, rigid = means("st12_wd30_loads"), means("st12_wd30_loads_noblade")
    assert flex["PtfmSway"] - rigid["PtfmSway"] > 1.5
    assert flex["PtfmYaw"] - rigid["PtfmYaw"] > 1.0
    (Ff, Mf), (Fr, Mr) = shaft_loads("st12_wd30_loads"), shaft_loads("st12_wd30_loads_noblade")
    assert Mf[2] - Mr[2] > 5.0e6 and Ff[1] > 0 > Fr[1]


def test_rigid_yawed_rotor_against_openfast_with_rigid_blades(rotor_bem):
    """The BEM's rigid rotor against OpenFAST's with rigid blades (st12_wd30_loads_noblade):
    yaw moment 2.8 against 3.5 MN m, within 15 % of OpenFAST's in-plane moment (16.3 MN m;
    measured 4.7 %); thrust and torque within 2 % (measured -0.2 %, 0.0 %)."""
    F, M = shaft_loads("st12_wd30_loads_noblade")
    f, m = rotor_bem("st12_wd30_loads_noblade", 30.0, 12.0, deflected=False)
    assert abs(m[2] - M[2]) < 0.15 * float(np.hypot(M[1], M[2])), (m, M)
    assert abs(f[0] / F[0] - 1.0) < 0.02 and abs(m[0] / M[0] - 1.0) < 0.02


def test_bem_is_aerodyn_quasi_steady():
    """fowtfd's BEM is AeroDyn's: OpenFAST with the rotor as the BEM sees it (rigid blades,
    DBEMT_Mod 0, UA_Mod 0, TwrPotent and TwrShadow 0: st12_wd30_loads_qs) against the rigid
    BEM at its operating point: thrust -0.2 %, torque -0.6 %, the in-plane force and moment
    vectors 1.2 % of their magnitude (-13.4, +24.0 kN, 13.39, 2.78 MN m against -13.3, +24.3 kN,
    13.44, 2.62 MN m); tolerance 5 %."""
    from fowtfd.importers.openfast import deck_blade
    from fowtfd.models.rotor.yawload import hub_loads
    blade = deck_blade(DATA.parent / "iea15mw_v4" / "IEA-15-240-RWT-UMaineSemi"
                       / "IEA-15-240-RWT-UMaineSemi.fst")
    m = means("st12_wd30_loads_qs")
    F, M = shaft_loads("st12_wd30_loads_qs")
    h = hub_loads(blade, 12.0, m["RotSpeed"] * math.pi / 30, math.radians(m["BldPitch1"]),
                  math.radians(30.0 - m["PtfmYaw"]),
                  tilt_rad=math.radians(6.0 + m["PtfmPitch"]), shear_exponent=0.14,
                  hub_height_m=150.0, azimuths=8)
    f, mm = h["force_N"], h["moment_Nm"]
    assert abs(f[0] / F[0] - 1) < 0.05 and abs(mm[0] / M[0] - 1) < 0.05
    assert float(np.hypot(*(f[1:] - F[1:]))) < 0.05 * float(np.hypot(*F[1:]))
    assert float(np.hypot(*(mm[1:] - M[1:]))) < 0.05 * float(np.hypot(*M[1:]))
