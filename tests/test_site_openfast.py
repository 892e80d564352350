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
    """The deck with the committed in-plane load table of its rotor (blades deflected by their
    mean loads; tests/data/iea15mw_v4_yaw_loads.h5, benchmarks/yaw_loads_table.py)."""
    from fowtfd.models.rotor.tables import load_tables, save_tables
    with h5py.File(DATA.parent / "iea15mw_v4_yaw_loads.h5", "r") as f:
        d = {k: f[k][()] for k in ("yaw_tsr", "yaw_pitch_rad", "yaw_sin2_skew", "yaw_loads")}
    t = dataclasses.replace(load_tables(deck.rotor.tables_file), **d)
    path = save_tables(tmp_path_factory.mktemp("yaw_table") / "rotor_tables.h5", t)
    return dataclasses.replace(deck, rotor=dataclasses.replace(deck.rotor, tables_file=str(path)))


def with_inplane(cfg):
    return dataclasses.replace(cfg, yaw=dataclasses.replace(cfg.yaw, inplane_loads="bem"))


@pytest.mark.xfail(strict=True, reason="measured: with a 30 deg yaw error OpenFAST's platform "
                   "sways 2.45 m and yaws 1.80 deg; fowtfd with the yawed rotor's in-plane "
                   "loads ([yaw] inplane_loads = 'bem') 1.62 m and 1.33 deg (without: 0.43 m, "
                   "-0.19 deg): its side force is -7 kN against OpenFAST's +29 kN")
def test_a_30_deg_yaw_error_sway_and_yaw(deck_yaw):
    of = means("st12_wd30")
    fw = steady(with_inplane(yawed(deck_yaw, -30.0, 0.0)))
    assert abs(fw["PtfmSway"] - of["PtfmSway"]) < 0.1 * abs(of["PtfmSway"])
    assert abs(fw["PtfmYaw"] - of["PtfmYaw"]) < 0.5


def test_a_30_deg_yaw_error_platform_yaw_with_inplane_loads(deck_yaw):
    """The platform's yaw with the yawed rotor's in-plane loads: 1.33 against OpenFAST's
    1.80 deg (tolerance 0.5 deg, the xfail's above), the sway 1.62 against 2.45 m, the surge and
    tensions still within 3 % / 4 %.  Negative control: without them (the cosine model's thrust
    along the shaft) the yaw misses by 1.99 deg."""
    of = means("st12_wd30")
    fw = steady(with_inplane(yawed(deck_yaw, -30.0, 0.0)))
    assert abs(fw["PtfmYaw"] - of["PtfmYaw"]) < 0.5
    assert abs(fw["PtfmSurge"] / of["PtfmSurge"] - 1.0) < 0.03
    assert max(abs(e) for e in tension_errors(fw, of)) < 0.04
    assert 1.0 < fw["PtfmSway"] < of["PtfmSway"]
    off = steady(yawed(deck_yaw, -30.0, 0.0))
    assert abs(off["PtfmYaw"] - of["PtfmYaw"]) > 1.5


def test_a_20_deg_yaw_error_at_16_m_s_without_inplane_loads(deck):
    """st16_wd20_loads (16 m/s, wind from 20 deg, nacelle 0): OpenFAST's rotor carries no yaw
    moment here (8 kN m), and the cosine model alone puts the platform where OpenFAST has it:
    sway 0.51 against 0.31 m, yaw -0.27 against -0.19 deg, surge -0.4 %."""
    of = means("st16_wd20_loads")
    fw = steady(yawed(deck, -20.0, 0.0), wind=16.0)
    assert abs(fw["PtfmYaw"] - of["PtfmYaw"]) < 0.5
    assert abs(fw["PtfmSway"] - of["PtfmSway"]) < 0.5
    assert abs(fw["PtfmSurge"] / of["PtfmSurge"] - 1.0) < 0.03


@pytest.mark.xfail(strict=True, reason="measured: at 16 m/s with a 20 deg yaw error the BEM's "
                   "yaw moment is -2.8 MN m against OpenFAST's 0.0: the platform yaws -1.41 "
                   "against OpenFAST's -0.19 deg (without the in-plane loads -0.27)")
def test_a_20_deg_yaw_error_at_16_m_s_with_inplane_loads(deck_yaw):
    of = means("st16_wd20_loads")
    fw = steady(with_inplane(yawed(deck_yaw, -20.0, 0.0)), wind=16.0)
    assert abs(fw["PtfmYaw"] - of["PtfmYaw"]) < 0.5


def test_openfast_puts_no_current_load_on_this_hull():
    """The reference itself: on the hull alone (cur0_hull) the platform stays where the still
    water leaves it (surge 0.44 m, as the end of dec_surge: within 0.3 m), with the lines too
    (cur0) it moves 3.78 m: the current's load on this deck is its lines'."""
    hull, both = means("cur0_hull"), means("cur0")
    assert hull["PtfmSurge"] < 0.8 and both["PtfmSurge"] > 3.0
    assert abs(hull["FAIRTEN1"] - both["FAIRTEN1"]) > 1.0e5


@pytest.mark.parametrize("case, heading", [("cur0", 0.0), ("cur60", 60.0)])
def test_moordyn_lines_carry_the_current_as_openfast(deck, case, heading):
    """At OpenFAST's equilibrium pose fowtfd's MoorDyn lines in the same current must hold the
    platform: the horizontal load left is 0.1 kN (cur0) and 3.6 kN (cur60) against the mooring's
    static restoring there without current (253.1 kN; 192.7 kN: 0.04 %, 1.9 %), tensions within
    0.06 %.  Negative control: without current the same pose leaves the whole restoring."""
    from fowtfd.models.mooring.moordyn import MoorDynMooring, moordyn_available
    if not moordyn_available():
        pytest.skip("moordyn not installed")
    of = means(case)
    pose = np.array([of["PtfmSurge"], of["PtfmSway"], of["PtfmHeave"],
                     *np.radians([of["PtfmRoll"], of["PtfmPitch"], of["PtfmYaw"]])])
    loads = {}
    for speed in (0.0, 1.0):
        c = dataclasses.replace(deck, sea=dataclasses.replace(
            deck.sea, current_speed_m_s=speed, current_heading_deg=heading))
        md = MoorDynMooring(c)
        try:
            # without current the static solve is the restoring; the current's drag on the
            # lines takes about 200 s of held dynamics to settle (20 s: 22 % left, 60 s: 5 %)
            F, T = md.start(pose, settle_s=200.0 if speed else 0.0)
        finally:
            md.close()
        loads[speed] = (np.asarray(F)[:2], np.asarray(T))
    restoring = np.linalg.norm(loads[0.0][0])
    assert restoring > 1.0e5                                   # the negative control
    assert np.linalg.norm(loads[1.0][0]) < 0.05 * restoring, loads
    ten = loads[1.0][1] / np.array([of[f"FAIRTEN{i}"] for i in (1, 2, 3)]) - 1.0
    assert np.max(np.abs(ten)) < 0.005, ten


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
    10.3 MN m about the hub, the BEM with the blades deflected by their mean loads (tip 10.8 m
    downwind) 9.5 MN m: within 15 % of OpenFAST's in-plane moment (12.1 MN m); thrust and torque
    within 2 % (measured +0.4 %, -1.1 %).  Negative control: the rigid blades' 4.8 MN m miss it
    by 5.5 MN m."""
    F, M = shaft_loads("st12_wd30_loads")
    f, m = rotor_bem("st12_wd30_loads", 30.0, 12.0)
    scale = float(np.hypot(M[1], M[2]))
    assert abs(m[2] - M[2]) < 0.15 * scale, (m, M)
    assert abs(f[0] / F[0] - 1.0) < 0.02 and abs(m[0] / M[0] - 1.0) < 0.02
    _, m_rigid = rotor_bem("st12_wd30_loads", 30.0, 12.0, deflected=False)
    assert abs(m_rigid[2] - M[2]) > 0.4 * scale


@pytest.mark.xfail(strict=True, reason="measured: the BEM's in-plane loads off OpenFAST's: at "
                   "12 m/s 30 deg the tilt moment 10.9 against 6.3 MN m and the side force -7 "
                   "against +29 kN; at 16 m/s 20 deg the yaw moment -2.8 against 0.0 MN m")
@pytest.mark.parametrize("case, heading, wind", [("st12_wd30_loads", 30.0, 12.0),
                                                 ("st16_wd20_loads", 20.0, 16.0)])
def test_yawed_rotor_inplane_moment_against_openfast(rotor_bem, case, heading, wind):
    _, M = shaft_loads(case)
    _, m = rotor_bem(case, heading, wind)
    assert float(np.hypot(*(m[1:] - M[1:]))) < 0.15 * float(np.hypot(*M[1:]))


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
    yaw moment 5.7 against 3.5 MN m, within 15 % of OpenFAST's in-plane moment (16.3 MN m);
    thrust and torque within 2 %."""
    F, M = shaft_loads("st12_wd30_loads_noblade")
    f, m = rotor_bem("st12_wd30_loads_noblade", 30.0, 12.0, deflected=False)
    assert abs(m[2] - M[2]) < 0.15 * float(np.hypot(M[1], M[2])), (m, M)
    assert abs(f[0] / F[0] - 1.0) < 0.02 and abs(m[0] / M[0] - 1.0) < 0.02
