"""The paper's study pipeline end to end, on a shortened configuration."""

import json

import h5py
import numpy as np
import pytest

from fowtfd.errors import InputError
from fowtfd.studies.paper import load_cases, run_paper_study


def test_short_study_end_to_end(config, tmp_path):
    """400 s runs, fault at 300 s, one calibration run, line 1's two faults: every file written,
    the JSON contract kept, the fairlead fault detected within the paper's 6 s, no false alarm
    in the healthy run, the generated C agreeing with Python."""
    s = run_paper_study(config, tmp_path, lines=(1,), duration_s=400.0, fault_time_s=300.0,
                        settle_s=100.0, calibration_runs=1, progress=False, jobs=2, float32=True)
    for key in ("wind_speed_m_s", "seed", "far", "threshold", "healthy", "vaf_percent",
                "load_cases", "seconds"):
        assert key in s
    assert [c["case"] for c in s["load_cases"]] == [1, 2]
    c1 = s["load_cases"][0]
    assert c1["fault"] == "fairlead" and c1["theta_m"] is None
    assert c1["paper_detection_time_s"] == 6.0
    assert c1["detection_time_s"] is not None and c1["detection_time_s"] <= 6.0
    assert s["healthy"]["false_alarms"] == 0
    assert all(v > 90 for v in s["vaf_percent"].values())
    assert s["c_observer"]["alarms_identical"] and s["c_observer"]["max_abs_difference"] < 1e-9
    # the float32 library (issue 20): residuals within 1 % of their healthy std of the float64
    # library's, the same alarms and detection times
    f32 = s["c_observer"]["float32"]
    assert f32["worst"] < 0.01 and f32["alarms_identical"]
    assert f32["detection_time_s"]["case_1"] == c1["detection_time_s"]
    for name in ("results.h5", "fig3_linear_vs_plant.png", "fig4_detection.png", "summary.md"):
        assert (tmp_path / name).exists()
    with h5py.File(tmp_path / "results.h5") as h:
        assert set(h["runs"]) == {"healthy", "case_1", "case_2"}
        assert len(h["runs/case_1/d"]) == 4000
        assert json.loads(h.attrs["summary"])["threshold"] == pytest.approx(s["threshold"])
    assert "| 1 | 1 | fairlead |" in (tmp_path / "summary.md").read_text()
    # the same study in one process: bit-identical (every run is seeded)
    one = run_paper_study(config, tmp_path / "serial", lines=(1,), duration_s=400.0,
                          fault_time_s=300.0, settle_s=100.0, calibration_runs=1,
                          progress=False, check_c=False, jobs=1)
    assert one["threshold"] == s["threshold"] and one["vaf_percent"] == s["vaf_percent"]
    assert [c["d_max_after_fault"] for c in one["load_cases"]] == \
        [c["d_max_after_fault"] for c in s["load_cases"]]
    with h5py.File(tmp_path / "results.h5") as a, h5py.File(tmp_path / "serial/results.h5") as b:
        assert np.array_equal(a["runs/case_2/d"][()], b["runs/case_2/d"][()])


def test_load_case_numbering():
    cases = load_cases([1, 2, 3], 150.0, 3)
    assert [(c["case"], c["line"], c["fault"], c["theta_m"]) for c in cases] == [
        (1, 1, "fairlead", None), (2, 1, "anchor", 150.0), (3, 2, "fairlead", None),
        (4, 2, "anchor", 250.0), (5, 3, "fairlead", None), (6, 3, "anchor", 150.0)]


def test_bad_study_input(config, tmp_path):
    with pytest.raises(InputError, match="lines"):
        run_paper_study(config, tmp_path, lines=(4,), progress=False)
    with pytest.raises(InputError, match="far"):
        run_paper_study(config, tmp_path, far=1.5, progress=False)
    with pytest.raises(InputError, match="fault time"):
        run_paper_study(config, tmp_path, fault_time_s=1700.0, progress=False)
    with pytest.raises(InputError, match="jobs"):
        run_paper_study(config, tmp_path, jobs=0, progress=False)


def test_bad_turbulence_study_input(config, tmp_path):
    """The scheduled grid and the study winds are checked before anything is designed."""
    from fowtfd.studies.turbulence import run_turbulence_study
    for grid in ((10.0, 9.0), (12.0,), (8.0, float("nan")), (0.0, 10.0)):
        with pytest.raises(InputError, match="--schedule-winds"):
            run_turbulence_study(config, tmp_path, schedule_winds=grid, progress=False)
    with pytest.raises(InputError, match="--turbulence-winds"):
        run_turbulence_study(config, tmp_path, winds=(7.0,), progress=False)
    assert not any(tmp_path.iterdir())


def test_study_cli_error_json(capsys):
    from fowtfd.cli import main
    assert main(["study", "paper", "--lines", "9", "--json"]) == 2
    assert json.loads(capsys.readouterr().out)["error_type"] == "InputError"


def test_turbulent_short_study_is_seeded_and_uses_the_instruments(config, tmp_path):
    """The study in class-B turbulence, the observer given the mean wind: each run its own
    turbulence seed (offset as the wave seeds), recorded; in two processes and in one the same."""
    kw = dict(lines=(1,), duration_s=400.0, fault_time_s=300.0, settle_s=100.0,
              calibration_runs=1, progress=False, check_c=False, turbulence="B",
              turbulence_seed=5, observer_wind="mean")
    s = run_paper_study(config, tmp_path / "a", jobs=2, **kw)
    assert s["wind"]["turbulence"] == "B" and s["wind"]["observer_wind"] == "mean"
    assert s["wind"]["healthy_run"]["seed"] == 5 and s["wind"]["healthy_run"]["rews_std_m_s"] > 1
    one = run_paper_study(config, tmp_path / "b", jobs=1, **kw)
    assert one["threshold"] == s["threshold"]
    with pytest.raises(InputError, match="--turbulence"):
        run_paper_study(config, tmp_path, turbulence="E", progress=False)
    with pytest.raises(InputError, match="--observer-wind"):
        run_paper_study(config, tmp_path, observer_wind="lidar", progress=False)


def test_turbulence_baseline_study(config, tmp_path):
    """The paper's detector calibrated in constant wind, then in class-B turbulence: given the
    true REWS it false-alarms far less than given only the mean wind, and far above its design
    rate in both (the starting point of issue 16); constant wind: no false alarm."""
    from fowtfd.studies.turbulence_baseline import run_turbulence_baseline
    s = run_turbulence_baseline(config, tmp_path, winds=(16.0,), classes=("B",),
                                duration_s=800.0, progress=False)
    calm, turb = s["runs"]
    assert calm["turbulence"] == "none" and turb["turbulence"] == "B"
    assert calm["false_alarms"]["rews"]["fraction"] == 0.0
    fa = {k: v["fraction"] for k, v in turb["false_alarms"].items()}
    assert 0.02 < fa["rews"] < fa["mean"] and fa["mean"] > 0.5
    assert turb["std"]["surge"] > 10 * calm["std"]["surge"]
    for name in ("summary.json", "summary.md", "results.h5", "turbulence_baseline.png"):
        assert (tmp_path / name).exists()


@pytest.mark.slow
def test_turbulence_study_short(config, tmp_path):
    """fowtfd study turbulence, shortened (16 m/s, 800 s runs, one of each): every fairlead break
    and line 1's anchor drag found by the new detector within 60 s, the slack line 2's anchor
    drag shown by its unchanged tension; the paper's conditions; the files and the JSON."""
    from fowtfd.studies.turbulence import run_turbulence_study
    s = run_turbulence_study(config, tmp_path, winds=(16.0,), calibration_runs=2,
                             healthy_runs=1, fault_seeds=1, duration_s=800.0,
                             schedule_winds=range(12, 21), progress=False, jobs=2)
    rows = {r["fault"]: r for r in s["faults"]}
    for f in ("L1 fairlead", "L2 fairlead", "L3 fairlead", "L1 anchor 150 m"):
        assert rows[f]["cusum"]["detected"] == 1 and rows[f]["cusum"]["max_s"] < 60, f
    assert abs(rows["L2 anchor 250 m"]["fairlead_tension_change_kN"]) < 20
    assert abs(rows["L1 fairlead"]["fairlead_tension_change_kN"]) > 1000
    assert s["cusum"]["extrapolation_factor"] > 1000 and s["healthy_hours"] > 0.1
    # the same observer told the true REWS: calibrated likewise, finds the breaks too
    assert "rews" in s["cusum_given_wind"] and "cusum_rews" in s["false_alarms"]
    for f in ("L1 fairlead", "L2 fairlead", "L3 fairlead"):
        assert rows[f]["cusum_rews"]["detected"] == 1, f
    for pc in s["paper_conditions"].values():          # wind estimated, wind given
        assert pc["healthy_false_alarms"] == 0
        assert all(pc[f"case_{c}"]["detection_s"] is not None for c in (1, 2, 3))
    for name in ("summary.json", "summary.md", "results.h5", "turbulence_study.png"):
        assert (tmp_path / name).exists()
    json.loads((tmp_path / "summary.json").read_text())
