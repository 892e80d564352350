"""The CLI's JSON contract, generated C against its CasADi source, and the mooring report."""

import json
import os
import subprocess
import sys

import h5py
import numpy as np
import pytest

from fowtfd.cli import main
from fowtfd.codegen import compile_function
from fowtfd.models.mooring import MooringSystem
from fowtfd.studies.mooring_report import run_mooring_report


def run_cli(capsys, *args):
    rc = main(list(args))
    out, err = capsys.readouterr()
    return rc, out, err


def test_mooring_json_contract(capsys):
    rc, out, _ = run_cli(capsys, "mooring", "--json", "--pose=5,0,0,0,0.02,0", "--fault", "2:anchor:250")
    assert rc == 0
    data = json.loads(out)                                     # exactly one JSON object
    assert [ln["line"] for ln in data["lines"]] == [1, 2, 3]
    for ln in data["lines"]:
        assert {"fairlead_tension_N", "H_N", "V_N", "length_on_seabed_m"} <= set(ln)
    assert len(data["force_6dof"]) == 6
    assert np.asarray(data["stiffness_6x6"]).shape == (6, 6)
    assert data["faults"] == [{"line": 2, "kind": "anchor", "magnitude_m": 250.0, "time_s": 0.0}]
    assert data["lines"][1]["H_N"] == 0.0                      # the slid anchor leaves line 2 slack


def test_mooring_json_error(capsys):
    rc, out, err = run_cli(capsys, "mooring", "--json", "--fault", "5:fairlead")
    assert rc == 2
    data = json.loads(out)
    assert data["error_type"] == "InputError" and "1..3" in data["error"]
    assert "Traceback" not in err


def test_config_option(capsys, tmp_path):
    f = tmp_path / "c.toml"
    f.write_text("[mooring]\nunstretched_length_m = 690.0\n")
    _, out_d, _ = run_cli(capsys, "mooring", "--json")
    _, out_c, _ = run_cli(capsys, "mooring", "--json", "--config", str(f))
    assert json.loads(out_c)["lines"][0]["H_N"] > json.loads(out_d)["lines"][0]["H_N"]


def test_console_script_runs():
    """The installed entry point answers and keeps logs off stdout."""
    proc = subprocess.run([sys.executable, "-m", "fowtfd.cli", "mooring", "--json"],
                          capture_output=True, text=True, check=True)
    assert json.loads(proc.stdout)["lines"][0]["line"] == 1


def test_generated_c_matches_casadi(tmp_path, monkeypatch, config):
    monkeypatch.setenv("FOWTFD_CACHE", str(tmp_path))
    ms = MooringSystem(config)
    f = ms.function
    comp = compile_function(f)
    assert comp.compiled_now and comp.library.exists()
    again = compile_function(f)
    assert not again.compiled_now and again.library == comp.library       # cached by source hash
    fault = ms.fault_vector()
    for pose in ([0] * 6, [12, -3, 0.5, 0.01, 0.04, 0.05], [60, 0, 0, 0, 0, 0]):
        for a, b in zip(f(pose, fault), comp.function(pose, fault)):
            np.testing.assert_allclose(np.asarray(b), np.asarray(a), rtol=1e-12, atol=1e-6)
    assert not any(p.name.endswith(".part") for p in tmp_path.iterdir())


def test_mooring_report(tmp_path, config):
    summary = run_mooring_report(config, tmp_path, n_points=9, surge_range_m=20.0, log=lambda m: None)
    json.dumps(summary)
    with h5py.File(summary["hdf5"]) as h5:
        assert json.loads(h5.attrs["config"])["mooring"]["unstretched_length_m"] == 707.0
        assert h5["sweep/surge_m"].shape == (9,)
        for case in ("healthy", "1_fairlead", "1_anchor_150m", "2_fairlead", "2_anchor_250m"):
            g = h5[f"sweep/{case}"]
            assert g["force_6dof"].shape == (9, 6) and g["force_6dof"].attrs["units"]
        Fx = h5["sweep/healthy/force_6dof"][:, 0]
        assert np.all(np.diff(Fx) < 0)                    # restoring: force falls with offset
        # after line 1 (upwind) breaks, the remaining lines pull the platform downwind
        assert h5["sweep/1_fairlead/force_6dof"][4, 0] > 0
    assert os.path.getsize(summary["figure"]) > 10_000
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_negative_pose_without_equals(capsys):
    rc, out, _ = run_cli(capsys, "mooring", "--json", "--pose", "-5,0,0,0,0,0")
    assert rc == 0 and json.loads(out)["pose"][0] == -5.0
    with pytest.raises(SystemExit):
        main(["mooring", "--pose", "1,2,3"])                 # six numbers are required


def test_rotor_report(tmp_path, config):
    from fowtfd.studies.rotor_report import run_rotor_report

    s = run_rotor_report(config, tmp_path, step_m_s=1.0, log=lambda m: None)
    json.dumps(s)
    assert 11.0 < s["rated_wind_m_s"] < 13.0
    with h5py.File(s["hdf5"]) as h5:
        assert h5["operating_points/wind_speed_m_s"].shape == (22,)
        assert h5["operating_points/thrust_N"].attrs["units"] == "N"
        assert len(h5["controller/kp_s"]) > 10
    assert os.path.getsize(s["figure"]) > 10_000


def test_direct_call_equals_the_casadi_call(tmp_path, monkeypatch):
    """DirectCall (ctypes on the compiled library, column-major numpy buffers) returns what the
    CasADi Function returns, for matrix inputs and several outputs."""
    import casadi as ca
    import numpy as np
    from fowtfd.codegen import DirectCall, compile_function
    monkeypatch.setenv("FOWTFD_CACHE", str(tmp_path))
    X, v = ca.MX.sym("X", 3, 4), ca.MX.sym("v", 4)
    f = ca.Function("dc_test", [X, v], [ca.mtimes(X, v), ca.sin(X).T, ca.sumsqr(X)])
    call = DirectCall(compile_function(f), f)
    rng = np.random.default_rng(0)
    for _ in range(3):
        a, b = rng.normal(size=(3, 4)), rng.normal(size=4)
        got = call(a, b)
        want = [np.asarray(o) for o in f(a, b)]
        for g, w in zip(got, want):
            np.testing.assert_allclose(g.reshape(w.shape), w, rtol=1e-14, atol=1e-15)
