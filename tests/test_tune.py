"""``fowtfd tune`` (:mod:`fowtfd.control`, issue 30): the design against independent numbers.

* the closed loop assembled from the open-loop plant and the linearized controller is fowtfd's own
  ``linearize(closed_loop=True)`` (eigenvalues to 1e-9), and a changed gain breaks it;
* the pitch gains are ROSCO's ``second_order_PI`` on the rotor row found by central finite
  differences of the nonlinear model, and they place the poles where asked (a flipped sign does
  not);
* on the IEA 15 MW / VolturnUS-S deck, the gains against the deck's own DISCON.IN ``PC_GS_KP``,
  ``PC_GS_KI`` (ROSCO's tuning for the same omega_pc = 0.2 rad/s, zeta_pc = 1), with the stated
  tolerance, which a 25 % different omega_pc fails;
* the floating gain reaches its platform-pitch damping target, and 10 % less does not;
* the disk margin against python-control's, the Nyquist count against the eigenvalues, also on a
  loop made unstable;
* the exported DISCON.IN re-imports through fowtfd's reader with the tuned values, the TOML loads
  with them, and ROSCO's compiled controller reads the file (when its library is here), and fails
  on a broken one.

The deck is imported on a coarse BEM grid (tip-speed ratio 3-11, pitch -2-28 deg: about 3 s), with
a small stand-in identification (the pitch loop's rotor row does not depend on it) and the drag
linearization off (its stochastic damping costs 1.5 s a wind; it does not enter the rotor row).
"""

from __future__ import annotations

import dataclasses
import json
import re
import subprocess
import sys
from pathlib import Path

import control
import numpy as np
import pytest
from threadpoolctl import threadpool_limits

from fowtfd.config import load_config
from fowtfd.control.checks import (
    OMEGA,
    LoopResponse,
    check_wind,
    disk_margin,
    loop_at_pitch,
    nyquist_count,
)
from fowtfd.control.discon_export import (
    discon_values,
    export_discon,
    export_toml,
    toml_values,
)
from fowtfd.control.floating import (
    _affine,
    design_with,
    floating_design,
    platform_pitch_mode,
)
from fowtfd.control.pitch import deck_pitch_gains, pitch_schedule, rosco_pitch_gains
from fowtfd.control.plant import closed_loop, design_of, operating_models
from fowtfd.control.settings import TuneSettings
from fowtfd.control.tune import tune
from fowtfd.errors import InputError
from fowtfd.importers.deck import read_discon
from fowtfd.linearize import linearize
from fowtfd.models.fowt import fowt_model
from fowtfd.models.steady import steady_state

SEMI = Path(__file__).parent / "data" / "iea15mw" / "OpenFAST" / "IEA-15-240-RWT-UMaineSemi"
FST = SEMI / "IEA-15-240-RWT-UMaineSemi.fst"
DISCON = SEMI / "IEA-15-240-RWT-UMaineSemi_DISCON.IN"
ROSCO_LIB = Path("/work/of_runs/rosco_lib/rosco/lib/libdiscon.so")   # rosco==2.10.6's wheel
#: ROSCO's steady-pitch winds of the DISCON.IN's schedule: linspace(v_rated, v_max, 31)[1:]
#: (Controller.tune_controller), v_rated = 10.74 m/s (the break of the same file's PS_WindSpeeds)
DECK_WINDS = np.linspace(10.74, 25.0, 31)[1:]


@pytest.fixture(autouse=True, scope="module")
def _one_blas_thread():
    with threadpool_limits(limits=1, user_api="blas"):    # as the CLI does (cli.main)
        yield


@pytest.fixture(scope="module")
def dtu():
    return load_config()


@pytest.fixture(scope="module")
def iea(tmp_path_factory):
    """The deck imported coarsely, a stand-in identification, no drag linearization."""
    from fowtfd.identify import Identification
    from fowtfd.identify.excitation import ExcitationModel
    from fowtfd.identify.radiation import RadiationModel
    from fowtfd.importers.openfast import import_openfast
    from fowtfd.models.hydro.database import database_for

    out = tmp_path_factory.mktemp("iea15_tune") / "cfg"
    import_openfast(FST, out, tsr=np.arange(3.0, 11.01, 1.0),
                    pitch_rad=np.radians(np.arange(-2.0, 28.01, 2.0)))
    cfg = load_config(out / "fowtfd.toml")
    db = database_for(cfg)
    rad = RadiationModel(A=-0.5 * np.eye(6), B=np.eye(6),
                         C=np.diag([1e5, 1e5, 1e5, 1e8, 1e8, 1e8]))
    exc = ExcitationModel(A=-np.eye(1), B=np.ones((1, 1)),
                          C=np.array([[1e5], [0], [1e5], [0], [1e6], [0]]), D=np.zeros((6, 1)),
                          delay_s=5.0, fit_r2={})
    Identification(radiation=rad, excitation=exc, seconds=0.0,
                   hydro_fingerprint=db.fingerprint()).to_hdf5(out / "small_ident.h5")
    toml = out / "fowtfd.toml"
    text = toml.read_text().replace("[platform]\n", '[platform]\nidentification_file = '
                                    '"small_ident.h5"\n', 1)
    # the blades rigid, as the importer leaves them: the tuner reads the rotor row of the linear
    # model as a rigid rotor's (ROSCO's toolbox too); with the blades' modes that row carries the
    # edge and flap couplings (test_the_tuners_rotor_row_with_the_blades_flexible below)
    assert "flap_modes = 0" in text and "edge_modes = 0" in text
    toml.write_text(text.replace('drag_linearization = "stochastic"',
                                 'drag_linearization = "none"'))
    return load_config(toml)


@pytest.fixture(scope="module")
def iea_models(iea):
    return operating_models(iea, DECK_WINDS)


# --- the linear models -------------------------------------------------------------------------

def test_closed_loop_is_fowtfds_closed_loop_linearization(dtu):
    """Plant + linearized controller = ``linearize(closed_loop=True)``, below and above rated;
    the negative control: 10 % more integral gain moves the eigenvalues by > 1e-4."""
    d = design_of(dtu)
    for wind in (8.0, 16.0):
        m = operating_models(dtu, [wind])[0]
        ref = np.sort_complex(np.linalg.eigvals(linearize(dtu, wind, closed_loop=True).A))
        got = np.sort_complex(np.linalg.eigvals(closed_loop(d, m).A))
        assert np.max(np.abs(got - ref)) < 1e-9
    bad = dataclasses.replace(d, ki=tuple(1.1 * k for k in d.ki))
    got = np.sort_complex(np.linalg.eigvals(closed_loop(bad, m).A))
    assert np.max(np.abs(got - ref)) > 1e-4


def test_pitch_gains_are_roscos_formula_on_finite_differences(dtu):
    """The rotor row by central differences of the nonlinear model (steps 1e-4 rad/s, 1e-5 rad)
    through ROSCO's formula equals the schedule (1e-5), and the first-order loop closed with it
    has the poles -zeta w_n +- w_n sqrt(zeta^2 - 1); the gains' sign flipped, a pole in the right
    half plane."""
    winds = [14.0, 18.0, 22.0]
    models = operating_models(dtu, winds)
    d = design_of(dtu)
    wn, z = 0.1, 0.7
    ps = pitch_schedule(models, natural_frequency_rad_s=wn, damping_ratio=z,
                        gearbox_ratio=d.gearbox_ratio, constant_power=d.constant_power,
                        rated_mech_power_W=d.rated_mech_power_W, linear_fit=False)
    fm = fowt_model(dtu)
    p = np.r_[np.ones(dtu.mooring.n_lines), np.zeros(dtu.mooring.n_lines)]
    for k, u in enumerate(winds):
        ss = steady_state(fm, u, p=p)
        f = lambda x, uu: float(np.asarray(fm.f(x, uu, np.zeros(12), p)[0]).ravel()[0])
        ex, eu = np.eye(len(ss.x))[0] * 1e-4, np.eye(len(ss.u))[0] * 1e-5
        A = (f(ss.x + ex, ss.u) - f(ss.x - ex, ss.u)) / 2e-4
        B = (f(ss.x, ss.u + eu) - f(ss.x, ss.u - eu)) / 2e-5
        kp, ki = rosco_pitch_gains(A, d.gearbox_ratio * B, z, wn)
        assert ps.rosco_kp[k] == pytest.approx(float(kp), rel=1e-5)
        assert ps.rosco_ki[k] == pytest.approx(float(ki), rel=1e-5)
        for sign, stable in ((1.0, True), (-1.0, False)):
            M = np.array([[A + B * sign * ps.kp_s[k], B * sign * ps.ki[k]], [1.0, 0.0]])
            lam = np.sort_complex(np.linalg.eigvals(M))
            if stable:
                want = np.sort_complex(np.roots([1.0, 2 * z * wn, wn**2]))
                assert np.allclose(lam, want, atol=1e-5)
            else:
                assert lam.real.max() > 0


def test_gains_against_the_decks_discon(iea, iea_models):
    """At ROSCO's own 30 winds: ROSCO's formula with its straight-line fit over wind, on fowtfd's
    exact rotor row, against the DISCON.IN's PC_GS_KP / PC_GS_KI.  Measured: PC_GS_KI within
    12.5 %, PC_GS_KP within 0.14 s; the cause is the rotor, fowtfd's dOmega'/dbeta 10-12 %
    smaller than ROSCO's (the implied B_beta = omega_pc^2 / KI): mostly the inertia, the
    DISCON.IN's WE_Jtot 11.3 % below ElastoDyn's rotor inertia (docs/tune.md, "Why the tuned KP
    is 24 % above the deck's").  Stated
    tolerances 15 % and 0.16 s; omega_pc 25 % higher (0.25 rad/s) fails them."""
    ang, kp, ki = deck_pitch_gains(read_discon(DISCON))
    d = design_of(iea)
    c = iea.controller
    assert (c.pitch_natural_frequency_rad_s, c.pitch_damping_ratio) == (0.2, 1.0)   # the yaml's

    def sched(wn):
        return pitch_schedule(iea_models, natural_frequency_rad_s=wn, damping_ratio=1.0,
                              gearbox_ratio=d.gearbox_ratio, constant_power=d.constant_power,
                              rated_mech_power_W=d.rated_mech_power_W, linear_fit=True)
    ps = sched(0.2)
    assert np.array_equal(ps.wind_m_s, DECK_WINDS) and len(ang) == 30
    assert np.max(np.abs(ps.rosco_ki / ki - 1)) < 0.15
    assert np.max(np.abs(ps.rosco_kp - kp)) < 0.16
    ratio = ps.B_pitch / (0.2**2 / ki)
    assert np.all((ratio > 0.85) & (ratio < 0.95)), ratio
    assert np.max(np.abs(np.degrees(ps.pitch_rad - ang))) < 1.0        # the same operating pitch
    off = sched(0.25)
    assert (np.max(np.abs(off.rosco_ki / ki - 1)) > 0.15 or np.max(np.abs(off.rosco_kp - kp))
            > 0.16)


# --- the floating gain and the checks ----------------------------------------------------------

def test_floating_gain_reaches_the_damping_target(iea, iea_models):
    """``A(k)`` is affine in the floating gain (against a direct linearization at k = 7 s); the
    gain chosen gives the platform-pitch mode its 0.2 damping, 10 % less gain does not."""
    d0 = design_of(iea)
    models = [m for m in iea_models if abs(m.wind_m_s - 16.0) < 0.3 or abs(m.wind_m_s - 21.2) < 0.3]
    ps = pitch_schedule(iea_models, natural_frequency_rad_s=0.2, damping_ratio=1.0,
                        gearbox_ratio=1.0, constant_power=False,
                        rated_mech_power_W=d0.rated_mech_power_W)
    d = design_with(d0, pitch=(ps.pitch_rad, ps.kp_s, ps.ki))
    A0, dA = _affine(d, models[0])
    direct = closed_loop(design_with(d, floating=((models[0].wind_m_s,), (7.0,))), models[0]).A
    exc = models[0].lin.blocks["excitation"]
    keep = np.setdiff1d(np.arange(direct.shape[0]), np.arange(exc.start, exc.stop))
    assert np.allclose(A0 + 7.0 * dA, direct[np.ix_(keep, keep)], atol=1e-10)
    fd = floating_design(d, models, target=0.2, gain_max_s=40.0, points=41)
    assert np.all(fd.reached) and np.all(fd.damping >= 0.2 - 1e-6)
    assert np.all(fd.damping_without < 0.2)
    for m, g in zip(models, fd.gain_s):
        A0, dA = _affine(d, m)
        assert platform_pitch_mode(A0 + 0.9 * g * dA)[0] < 0.2


def test_floating_gain_keeps_the_disk_margin(iea, iea_models):
    """With a disk-margin constraint the gain chosen keeps the pitch loop's margin wherever a
    stable gain does: the margin of the affine loop (``_Disk``) is the direct loop's at a gain
    between the two it is built from, and the constraint binds (without it a gain of smaller
    margin is chosen at some wind; with it every margin is at or above the target)."""
    from fowtfd.control.floating import _Disk

    d0 = design_of(iea)
    models = [m for m in iea_models if m.wind_m_s < 19.0][::3]
    ps = pitch_schedule(iea_models, natural_frequency_rad_s=0.2, damping_ratio=1.0,
                        gearbox_ratio=1.0, constant_power=False,
                        rated_mech_power_W=d0.rated_mech_power_W)
    d = design_with(d0, pitch=(ps.pitch_rad, ps.kp_s, ps.ki))
    disk = _Disk(d, models[0])
    direct = disk_margin(LoopResponse(loop_at_pitch(
        design_with(d, floating=((models[0].wind_m_s,), (6.3,))), models[0])))
    assert disk(6.3) == pytest.approx(direct, rel=1e-8)
    free = floating_design(d, models, target=0.3, gain_max_s=40.0, points=41)
    margins = [_Disk(d, m)(g) for m, g in zip(models, free.gain_s)]
    dt = float(np.median(margins))             # a target the free design misses somewhere
    assert min(margins) < dt
    tied = floating_design(d, models, target=0.3, gain_max_s=40.0, points=41, disk_target=dt)
    ok = [c in ("reached", "best_damping") for c in tied.choice]
    assert any(ok)
    assert np.all(tied.disk_margin[ok] >= dt - 1e-9)
    assert np.all(tied.damping[ok] > 0.0)
    for m, g, c in zip(models, tied.gain_s, tied.choice):   # the record is the loop's own
        if c != "unstable":
            assert _Disk(d, m)(g) == pytest.approx(tied.disk_margin[models.index(m)])


def test_margins_and_nyquist(iea, iea_models):
    """At 16 m/s: the disk margin is python-control's (skew 0); the Nyquist count agrees with the
    eigenvalues; the loop's gain times 8 is unstable and the count says so."""
    d = design_of(iea)
    m = min(iea_models, key=lambda x: abs(x.wind_m_s - 16.0))
    L = loop_at_pitch(d, m)
    dm = disk_margin(LoopResponse(L))
    assert dm == pytest.approx(float(control.disk_margins(L, OMEGA)[0]), rel=1e-6)
    c = check_wind(d, m, min_hz=0.01, damping_target=0.05, disk_target=0.5)
    assert c.nyquist["consistent"] and c.nyquist["closed_loop_unstable_nyquist"] == 0
    assert c.rhp_zeros and 0.1 < abs(complex(*c.rhp_zeros[0])) < 0.5    # near the platform pitch
    big = control.ss(L.A, L.B, 8 * L.C, 0.0)
    lam = np.linalg.eigvals(big.A - big.B @ big.C)        # closed: u = -y
    ny = nyquist_count(LoopResponse(big), lam)
    assert ny["closed_loop_unstable_seen"] > 0 and ny["consistent"]


# --- the export --------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def tuned(iea, tmp_path_factory):
    """``tune`` on 9-25 m/s (the coarse table's tip-speed ratios), with the deck's DISCON.IN,
    exported."""
    res = tune(iea, TuneSettings(wind_min_m_s=9.0, wind_step_m_s=2.0),
               discon=read_discon(DISCON))
    out = tmp_path_factory.mktemp("tuned")
    info = export_discon(DISCON, out / "DISCON.IN", res)
    toml = export_toml(iea, out / "fowtfd.toml", res, "test")
    return res, out, info, toml


def test_exported_discon_reimports_with_the_tuned_values(tuned):
    res, out, info, _ = tuned
    dc = read_discon(out / "DISCON.IN")
    for key, v in discon_values(res).items():
        got = np.atleast_1d(np.asarray(dc[key], float))
        assert np.allclose(got, np.atleast_1d(v), rtol=1e-7, atol=1e-12), key
    diff = Path(info["diff"]).read_text()
    changed = {ln.split("!")[1].split()[0] for ln in diff.splitlines()
               if ln.startswith("+") and "!" in ln and not ln.startswith("+++")}
    assert changed <= set(info["changed_keys"]) and "PC_GS_KP" in changed
    assert len(diff.splitlines()) < 60                # the rest of the file is untouched


def test_exported_toml_loads_with_the_tuned_controller(tuned):
    res, _, _, toml = tuned
    cfg = load_config(toml["file"])
    c = cfg.controller
    want = toml_values(res)
    assert c.pitch_kp_s == pytest.approx(want["pitch_kp_s"])
    assert c.floating_feedback_gain_s == pytest.approx(want["floating_feedback_gain_s"])
    d = design_of(cfg)                           # the explicit schedule is what runs
    assert d.kp_s == pytest.approx(tuple(res.pitch.kp_s))
    assert Path(cfg.rotor.tables_file).is_absolute()


def _rosco_input(src: Path, dst: Path, **changes) -> None:
    """ROSCO 2.10.6 run offline (tests/data/rosco_smoother/make_reference.py): the plain swap
    array, no wind estimator, F_VSRefSpdCornerFreq added; ``changes`` replace more values."""
    text = src.read_text()
    for key, value in {"LoggingLevel": "0", "Ext_Interface": "0", "WE_Mode": "0",
                       **changes}.items():
        text, n = re.subn(rf"^\S+(\s+! {key}\b)", rf"{value}\1", text, count=1, flags=re.MULTILINE)
        assert n == 1, key
    text = re.sub(r"^(.*! F_FlpCornerFreq.*)$", r"\1\n0.20944             ! F_VSRefSpdCornerFreq",
                  text, count=1, flags=re.MULTILINE)
    dst.write_text(text)


#: ROSCO's DISCON on a DISCON.IN, 20 steps at 16 m/s, pitch 12 deg, the rotor 5 % over rated
#: speed; prints ``[fail flag, message, pitch commands]``.  In a child process: ROSCO refuses a
#: second instance in one process ("This ROSCO dynamic library has already been loaded").
_ROSCO_RUN = """
import ctypes, json, sys
import numpy as np
lib = ctypes.cdll.LoadLibrary(sys.argv[1])
name, outname = sys.argv[2].encode(), (sys.argv[2] + ".ro").encode()
fail, msg = ctypes.c_int32(0), ctypes.create_string_buffer(1000)
swap = np.zeros(500, np.float32)
pitch, out = np.radians(12.0), []
for k in range(20):
    swap[0], swap[1], swap[2] = (0 if k == 0 else 1), 0.025 * k, 0.025
    swap[3] = swap[32] = swap[33] = pitch
    swap[19] = swap[20] = 0.7917 * 1.05
    swap[14], swap[22], swap[26], swap[60] = 15e6, 19.8e6, 16.0, 3
    swap[48:52] = 500, len(name), len(outname), 1000
    lib.DISCON(swap.ctypes.data_as(ctypes.POINTER(ctypes.c_float)), ctypes.byref(fail), name,
               outname, msg)
    if fail.value < 0:
        break
    out.append(float(swap[41]))
    pitch = swap[41]
print(json.dumps([fail.value, msg.value.decode(errors="replace"), out]))
"""


def _run_rosco(infile: Path) -> tuple[int, str, list[float]]:
    """``(fail flag, message, pitch commands)`` of ROSCO's DISCON on ``infile``
    (:data:`_ROSCO_RUN`)."""
    r = subprocess.run([sys.executable, "-c", _ROSCO_RUN, str(ROSCO_LIB), str(infile)],
                       capture_output=True, text=True, timeout=60, check=True)
    return tuple(json.loads(r.stdout.strip().splitlines()[-1]))


@pytest.mark.skipif(not ROSCO_LIB.exists(), reason="ROSCO's libdiscon.so (pip download --no-deps "
                    "rosco==2.10.6) is not on this machine")
def test_roscos_compiled_controller_reads_the_exported_discon(tuned, tmp_path):
    """ROSCO reads the exported file and pitches to feather at an overspeed; the negative
    control: PC_GS_n = 40 with 15 values is an error ROSCO reports."""
    _, out, _, _ = tuned
    good = tmp_path / "good" / "DISCON.IN"
    good.parent.mkdir()
    _rosco_input(out / "DISCON.IN", good)
    fail, msg, pitch = _run_rosco(good)
    assert fail >= 0, msg
    assert len(pitch) == 20 and pitch[-1] > np.radians(12.0)
    bad = tmp_path / "bad" / "DISCON.IN"
    bad.parent.mkdir()
    _rosco_input(out / "DISCON.IN", bad, PC_GS_n="40")
    fail, msg, _ = _run_rosco(bad)
    assert fail < 0 and "PC_GS" in msg, msg


def test_pitch_plant_rosco_table_gives_the_decks_gains(iea, tuned, tmp_path):
    """``pitch_plant = "rosco_table"``: the pitch PI from ROSCO's own model of the DISCON.IN's Cp
    table (fowtfd.control.rosco_table) is the deck's ``PC_GS_*`` to 1e-4; the default's (fowtfd's
    linearization) is not (measured: 24 % more ``|KP|`` at the first point, docs/tune.md); without
    a DISCON.IN it is an InputError naming the setting."""
    deck = tmp_path / "semi"
    deck.mkdir()
    (tmp_path / "IEA-15-240-RWT").mkdir()       # the file's PerfFileName, ../IEA-15-240-RWT/...
    (deck / DISCON.name).write_text(DISCON.read_text())
    perf = Path(__file__).parent / "data" / "openfast" / "rosco_we" / "Cp_Ct_Cq.IEA15MW.txt"
    (tmp_path / "IEA-15-240-RWT" / perf.name).write_text(perf.read_text())
    dc = read_discon(deck / DISCON.name)
    s = TuneSettings(wind_min_m_s=9.0, wind_step_m_s=2.0, pitch_plant="rosco_table",
                     floating=False)
    res = tune(iea, s, discon=dc)
    ang, kp, ki = deck_pitch_gains(dc)
    assert np.max(np.abs(res.pitch.pitch_rad - ang)) < 2e-6
    assert np.max(np.abs(res.pitch.rosco_kp - kp)) < 2e-4
    assert np.max(np.abs(res.pitch.rosco_ki / ki - 1)) < 1e-4
    own = tuned[0].pitch                          # the default, the same grid
    assert abs(np.interp(own.pitch_rad[0], ang, kp) / own.rosco_kp[0] - 1) > 0.1
    with pytest.raises(InputError, match="tune.pitch_plant"):
        tune(iea, s)


def test_bad_settings_are_input_errors():
    with pytest.raises(InputError, match="tune.platform_damping_target"):
        TuneSettings(platform_damping_target=0.0)
    with pytest.raises(InputError, match="tune.wind_step_m_s"):
        TuneSettings(wind_step_m_s=-1.0)
    with pytest.raises(InputError, match="tune.pitch_plant"):
        TuneSettings(pitch_plant="openfast")


# --- the command line --------------------------------------------------------------------------

def _cli(argv, capsys):
    from fowtfd.cli import main

    rc = main(argv)
    out = capsys.readouterr().out
    assert len(out.strip().splitlines()) == 1           # exactly one JSON object
    return rc, json.loads(out)


def test_cli_tune_on_the_default_dtu10mw(tmp_path, capsys):
    """``fowtfd tune --json`` on the built-in DTU 10 MW (no floating feedback, no DISCON.IN):
    one JSON object, the TOML written and loading with the tuned schedule."""
    rc, out = _cli(["tune", "--json", "--no-plot", "--out", str(tmp_path / "t")], capsys)
    assert rc == 0, out
    assert out["floating"] is None and "discon" not in out
    assert out["winds_m_s"][0] == 4.0 and out["winds_m_s"][-1] == 25.0
    cfg = load_config(out["toml"]["file"])
    gb = cfg.drivetrain.gearbox_ratio                   # ROSCO's gains: generator speed
    assert cfg.controller.pitch_kp_s == pytest.approx([-gb * k for k in out["pitch"]["PC_GS_KP_s"]])
    assert out["seconds"]["total"] < 30.0


def test_cli_tune_bad_input_is_one_json_error(tmp_path, capsys):
    rc, out = _cli(["tune", "--json", "--wind-step", "-1", "--out", str(tmp_path)], capsys)
    assert rc == 2 and out["error_type"] == "InputError" and "tune.wind_step_m_s" in out["error"]
    rc, out = _cli(["tune", "--json", "--discon", str(tmp_path / "none.IN")], capsys)
    assert rc == 2 and "--discon" in out["error"]


def test_time_domain_proof_runs_both_tunings_on_the_same_wind(iea, tuned):
    """A short proof at 16 m/s (200 s, 50 s left out): the deck's configuration runs the
    DISCON.IN's schedule, the tuned one the tuned schedule, on the same field; the statistics
    differ (a proof that compared a controller with itself would give ratios of 1)."""
    from fowtfd.control.proof import deck_config, time_domain_proof, tuned_config

    res = tuned[0]
    dc = read_discon(DISCON)
    _, kp, _ = deck_pitch_gains(dc)
    assert design_of(deck_config(iea, dc)).kp_s == pytest.approx(tuple(-kp))
    assert design_of(tuned_config(iea, res)).kp_s == pytest.approx(tuple(res.pitch.kp_s))
    p = time_domain_proof(iea, res, dc, [16.0], duration_s=200.0, transient_s=50.0)
    r = p["winds"][0]
    assert all(np.isfinite(v) and v > 0 for v in r["ratio"].values())
    assert r["deck"]["pitch_travel_deg"] > 0.5 and abs(r["ratio"]["pitch_travel_deg"] - 1) > 1e-3
    assert set(p["winds_not_met"]) == {"rotor_speed_std", "platform_pitch_std", "pitch_travel"}


def test_roscos_own_floating_gain_formula_on_fowtfds_rotor(iea):
    """ROSCO's toolbox sets Fl_Kp = (dtau/dv)/(dtau/dbeta) N_g TowerHt at 1.05 v_rated (the
    deck's Fl_U = 11.277 m/s): on fowtfd's rotor row it gives -7.95 s against the deck's
    -9.1984 s (13.6 % smaller in magnitude, on the default BEM grid).  Tolerance 20 %."""
    from fowtfd.control.floating import rosco_float_gain

    m = operating_models(iea, [11.277])
    k = rosco_float_gain(m, iea.platform.tower_top_height_m)
    assert iea.platform.tower_top_height_m == pytest.approx(144.386)   # ElastoDyn TowerHt
    assert k.shape == (1,) and -9.1984 * 1.2 < k[0] < -9.1984 * 0.8


@pytest.mark.xfail(strict=True, reason="measured -3.05 s against the deck's -9.1984 s with the "
                   "blades' collective modes on (--flexible-blades): the rotor row of the "
                   "linear model then carries the edge mode's and (through the mass matrix) the "
                   "flap mode's thrust, which the tuner's rigid-rotor derivatives do not "
                   "separate; fowtfd tune is for the rigid rotor (-7.95 s, the test above)")
def test_the_tuners_rotor_row_with_the_blades_flexible(iea):
    """ROSCO's floating-gain formula on fowtfd's rotor row with the blades flexible (tolerance
    20 %, as with them rigid)."""
    import dataclasses

    from fowtfd.control.floating import rosco_float_gain

    cfg = dataclasses.replace(iea, blades=dataclasses.replace(iea.blades, flap_modes=1,
                                                              edge_modes=1))
    k = rosco_float_gain(operating_models(cfg, [11.277]), cfg.platform.tower_top_height_m)
    assert k.shape == (1,) and -9.1984 * 1.2 < k[0] < -9.1984 * 0.8


def test_torque_design(iea):
    """The optimal gain: at lambda_opt the aerodynamic torque is K Omega^2 (1e-4: the loads
    interpolate the Cq table, K the Cp table; 5e-5 measured), and
    lambda_opt +- 0.1 gives less Cp (the maximum); VS_KP, VS_KI are ROSCO's second_order_PI on
    the rotor row by central differences at the last below-rated wind (1e-5); VS_Rgn2K against
    the deck's 37.72e6 N m s^2: 14.4 % lower on fowtfd's table (tolerance 20 %)."""
    import casadi as ca

    from fowtfd.control.torque import torque_design
    from fowtfd.models.rotor.aero import aero_loads, rotor_aero

    models = operating_models(iea, [8.0, 10.0])
    td = torque_design(iea, models, natural_frequency_rad_s=0.12, damping_ratio=0.85)
    aero = rotor_aero(iea)
    U = 8.0
    om = td.tsr_opt * U / aero.radius_m
    q = float(ca.evalf(aero_loads(aero, U, om, 0.0)["torque"]))
    assert q == pytest.approx(td.optimal_gain_lss_Nm_s2 * om**2, rel=1e-4)   # Cq vs Cp table
    cp = [float(aero.cp(ca.DM([t, 0.0]))) for t in (td.tsr_opt - 0.1, td.tsr_opt + 0.1)]
    assert max(cp) < td.cp_max
    fm = fowt_model(iea)
    p = np.r_[np.ones(iea.mooring.n_lines), np.zeros(iea.mooring.n_lines)]
    ss = steady_state(fm, 10.0, p=p)
    f = lambda x, uu: float(np.asarray(fm.f(x, uu, np.zeros(12), p)[0]).ravel()[0])
    ex, eu = np.eye(len(ss.x))[0] * 1e-4, np.eye(len(ss.u))[2] * 1e3
    A = (f(ss.x + ex, ss.u) - f(ss.x - ex, ss.u)) / 2e-4
    B = iea.drivetrain.gearbox_ratio * (f(ss.x, ss.u + eu) - f(ss.x, ss.u - eu)) / 2e3
    assert td.vs_kp == pytest.approx((2 * 0.85 * 0.12 + A) / B, rel=1e-5)
    assert td.vs_ki == pytest.approx(0.12**2 / B, rel=1e-5)
    assert abs(td.rosco_rgn2k / read_discon(DISCON).number("VS_Rgn2K") - 1) < 0.2
