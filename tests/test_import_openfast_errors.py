"""``fowtfd import openfast`` on bad copies of the IEA 15 MW / VolturnUS-S deck: each error names
the file, the line or key and the range; nothing is written.  And OpenFAST's state-space files."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from iea15_deck_support import (
    SEMI,
    copy_deck,
    edit_file,
    import_deck,
)

from fowtfd.config import load_config
from fowtfd.errors import InputError


@pytest.fixture(scope="module")
def cfg(iea15_cfg):
    return iea15_cfg


# --- bad decks ----------------------------------------------------------------------------------

def test_fl_mode_1_is_the_translational_feedback_and_3_an_error(tmp_path):
    """ROSCO's ``Fl_Mode = 1`` (the nacelle's translational velocity) is imported with its gain
    (it was left out before); ROSCO accepts no ``Fl_Mode`` above 2 (``ReadSetParameters.f90``),
    nor does the importer: an error naming the file and line, nothing written."""
    fst = copy_deck(tmp_path)
    discon = fst.parent / "IEA-15-240-RWT-UMaineSemi_DISCON.IN"
    edit_file(discon, "2                   ! Fl_Mode", "1                   ! Fl_Mode")
    s = import_deck(fst, tmp_path / "cfg")
    assert not any("Fl_Mode" in w for w in s["warnings"])
    c = load_config(tmp_path / "cfg" / "fowtfd.toml").controller
    assert c.floating_feedback_signal == "translational"
    assert c.floating_feedback_gain_s == pytest.approx((9.1984,))      # -Fl_Kp of the deck
    edit_file(discon, "1                   ! Fl_Mode", "3                   ! Fl_Mode")
    with pytest.raises(InputError, match=r"DISCON\.IN:\d+ Fl_Mode.*0, 1 or 2"):
        import_deck(fst, tmp_path / "cfg3")
    assert not (tmp_path / "cfg3").exists()


@pytest.mark.parametrize("changes, match", [
    ({"setpoint_smoother_corner_rad_s": 0.0}, "setpoint_smoother_corner_rad_s"),
    ({"setpoint_smoother_torque_gain": -1.0}, "setpoint_smoother_torque_gain"),
    ({"setpoint_smoother_pitch_gain": float("nan")}, "setpoint_smoother_pitch_gain"),
    ({"setpoint_smoothing": 1}, "setpoint_smoothing"),
    ({"floating_feedback_notch_beta_den": (0.25, 0.1)}, "floating_feedback_notch_beta_num"),
    ({"floating_feedback_notch_rad_s": (-3.0,)}, "floating_feedback_notch_rad_s"),
])
def test_smoother_and_notch_settings_out_of_range(cfg, changes, match):
    with pytest.raises(InputError, match=match):
        dataclasses.replace(cfg.controller, **changes)


@pytest.mark.parametrize("old, new, match", [
    ("1                   ! SS_Mode", "2                   ! SS_Mode", "SS_Mode"),
    ("1                   ! F_TwrTopNotch_Ind", "2                   ! F_TwrTopNotch_Ind",
     "F_TwrTopNotch_Ind"),
])
def test_bad_smoother_or_notch_in_discon_names_its_key(tmp_path, old, new, match):
    from fowtfd.importers import rosco
    from fowtfd.importers.deck import read_discon

    discon = copy_deck(tmp_path).parent / "IEA-15-240-RWT-UMaineSemi_DISCON.IN"
    edit_file(discon, old, new)

    class Sink:
        def set(self, *args):
            pass

    with pytest.raises(InputError, match=match):
        dc = read_discon(discon)
        rosco._setpoint_smoother(dc, Sink())
        rosco._tower_top_notches(dc, Sink())


def test_missing_file_names_the_key_and_line_and_writes_nothing(tmp_path):
    fst = copy_deck(tmp_path)
    (fst.parent / "IEA-15-240-RWT-UMaineSemi_MoorDyn.dat").unlink()
    out = tmp_path / "cfg"
    with pytest.raises(InputError, match=r"IEA-15-240-RWT-UMaineSemi\.fst:\d+ MooringFile"):
        import_deck(fst, out)
    assert not out.exists() and not list(tmp_path.glob(".cfg.*"))


def test_table_shorter_than_its_count(tmp_path):
    fst = copy_deck(tmp_path)
    blade = fst.parent.parent / "IEA-15-240-RWT" / "IEA-15-240-RWT_AeroDyn15_blade.dat"
    lines = blade.read_text().splitlines()
    blade.write_text("\n".join(lines[:-3]) + "\n")              # 3 of 50 nodes cut off
    with pytest.raises(InputError, match=r"IEA-15-240-RWT_AeroDyn15_blade\.dat:4 NumBlNds"):
        import_deck(fst, tmp_path / "cfg")
    assert not (tmp_path / "cfg").exists()


@pytest.mark.parametrize("edit, match", [
    (("IEA-15-240-RWT-UMaineSemi.fst", "      1   CompElast", "      2   CompElast"),
     r"\.fst:\d+ CompElast .*BeamDyn"),
    (("IEA-15-240-RWT-UMaineSemi.fst", "      0   CompSub", "      1   CompSub"),
     r"\.fst:\d+ CompSub .*SubDyn"),
    (("IEA-15-240-RWT-UMaineSemi_HydroDyn.dat", "\t   1     NBody", "\t   2     NBody"),
     r"HydroDyn\.dat:\d+ NBody .*multi-body"),
    (("IEA-15-240-RWT-UMaineSemi_MoorDyn.dat", "---------------------- SOLVER OPTIONS",
      "---------------------- BODIES ----\nID Attachment X0 Y0 Z0 r0 p0 y0 Mass CG* I* Volume "
      "CdA* Ca*\n(#) (word) (m) (m) (m) (deg) (deg) (deg) (kg) (m) (kg-m^2) (m^3) (m^2) (-)\n"
      "1 coupled 0 0 0 0 0 0 0 0 0 0 0 0\n---------------------- SOLVER OPTIONS"),
     r"MoorDyn\.dat:\d+ \(BODIES\).*bodies"),
    (("IEA-15-240-RWT-UMaineSemi_MoorDyn.dat", "3     main       6         5     850.00",
      "3     main       6         5     860.00"), r"MoorDyn\.dat:\d+ .*identical"),
])
def test_unsupported_features_are_errors_naming_file_and_line(tmp_path, edit, match):
    fst = copy_deck(tmp_path)
    name, old, new = edit
    edit_file(fst.parent / name, old, new)
    with pytest.raises(InputError, match=match):
        import_deck(fst, tmp_path / "cfg")
    assert not (tmp_path / "cfg").exists()


def test_cli_import_json(tmp_path, capsys):
    from fowtfd.cli import main

    fst = copy_deck(tmp_path)
    (fst.parent / "IEA-15-240-RWT-UMaineSemi_HydroDyn.dat").unlink()
    assert main(["import", "openfast", str(fst), "--out", str(tmp_path / "c"), "--json"]) == 2
    err = json.loads(capsys.readouterr().out)
    assert err["error_type"] == "InputError" and "HydroFile" in err["error"]


def test_openfast_state_space_files_read_and_their_conventions():
    """OpenFAST's own radiation (.ss, 60 states) and excitation (.ssexctn, 38 states, t_c 12 s)
    models, read by hand and compared with the WAMIT data they were fitted to: the .ss output is
    the radiation force -mu (R^2 of -H against K above 0.94 for every DOF, below 0 for +H), the
    .ssexctn response times e^{jw t_c} follows X in heave and -X in surge and pitch."""
    from fowtfd.identify.radiation import retardation_frf
    from fowtfd.identify.vectfit import r2_complex
    from fowtfd.importers.openfast_ss import read_ss_excitation, read_ss_radiation
    from fowtfd.models.hydro.wamit import read_wamit

    base = SEMI / "HydroData" / "IEA-15-240-RWT-UMaineSemi"
    db = read_wamit(base, rho=1025.0, g=9.81, water_depth=200.0)
    rad, exc = read_ss_radiation(base.with_suffix(".ss")), read_ss_excitation(
        base.with_suffix(".ssexctn"))
    assert rad.states == 60 and rad.states_per_dof == (14, 14, 6, 10, 10, 6)
    assert exc.states == 38 and exc.time_offset_s == 12.0
    assert np.all(np.linalg.eigvals(rad.A).real < 0) and np.all(np.linalg.eigvals(exc.A).real < 0)
    K, H = retardation_frf(db), rad.frequency_response(db.omega)
    for d in range(6):
        assert r2_complex(K[:, d, d], -H[:, d, d]) > 0.94
        assert r2_complex(K[:, d, d], H[:, d, d]) < 0
    X, Hx = db.excitation, exc.frequency_response(db.omega)[:, :, 0]
    assert r2_complex(X[:, 2], Hx[:, 2]) > 0.85
    assert r2_complex(X[:, 0], -Hx[:, 0]) > 0.8 and r2_complex(X[:, 4], -Hx[:, 4]) > 0.85


def test_short_state_space_file_names_its_line(tmp_path):
    from fowtfd.importers.openfast_ss import read_ss_radiation

    lines = (SEMI / "HydroData" / "IEA-15-240-RWT-UMaineSemi.ss").read_text().splitlines()
    bad = tmp_path / "short.ss"
    bad.write_text("\n".join(lines[:-2]) + "\n")               # C loses its last two rows
    with pytest.raises(InputError, match=r"short\.ss:129 .*6 rows of a matrix \(4 read\)"):
        read_ss_radiation(bad)


