"""``fowtfd detect`` end to end on logs it did not make: fowtfd simulate's ``sim.h5`` of the
built-in DTU 10 MW (healthy seeds 1-2 for calibration, 3 held out; seed 4 with line 1 parted at
its fairlead at 600 s), and its errors (the JSON contract: one object, exit code 2, the file or
channel named, nothing written)."""

from __future__ import annotations

import json
import math
import shutil

import pytest

from fowtfd.cli import main


def _cli(capsys, *args):
    rc = main([*map(str, args), "--json"])
    out, err = capsys.readouterr()
    return rc, json.loads(out), err


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    d = tmp_path_factory.mktemp("detect_logs")
    runs = {"h1": (1, ()), "h2": (2, ()), "h3": (3, ()), "f1": (4, ("--fault", "1:fairlead@600"))}
    for name, (seed, extra) in runs.items():
        assert main(["simulate", "--turbulence", "B", "--wind", "16", "--duration", "900",
                     "--seed", str(seed), *extra, "--out", str(d / f"{name}.h5"), "--no-plot",
                     "-q", "--json"]) == 0
    return d


def test_paper_detector_calibrated_on_healthy_logs_finds_the_parted_line(capsys, logs, tmp_path):
    det = tmp_path / "paper.json"
    rc, cal, _ = _cli(capsys, "detect", "--calibrate", logs / "h1.h5", logs / "h2.h5",
                      "--detector", det, "--kind", "paper", "--skip", 100)
    assert rc == 0, cal
    # each log: 0-899.9 s at 0.1 s, less the skip, the preview's horizon and the warm-up
    n = math.floor((899.9 - 100 - cal["preview_s"]) / 0.1 + 1e-9) + 1
    assert cal["healthy_seconds"] == pytest.approx(2 * (n * 0.1 - 60), abs=1e-6)
    rc, out, _ = _cli(capsys, "detect", logs / "h3.h5", logs / "f1.h5", "--detector", det,
                      "--skip", 100, "--out", tmp_path / "out")
    assert rc == 0, out
    healthy, fault = out["logs"]
    assert fault["first_alarm_s"] is not None and fault["first_alarm_s"] > 600
    iso = fault["alarms"][0]["isolation"]
    assert iso["status"] in ("isolated", "partial", "undetermined")
    if iso["status"] != "undetermined":
        assert iso["line"] == 1 and (iso["answer"] in (None, "1:fairlead"))
    for name in ("detect.h5", "detect.json"):
        assert (tmp_path / "out" / name).is_file()
    assert (tmp_path / "out" / f"{fault['group']}.png").is_file()
    assert healthy["first_alarm_s"] is None or healthy["first_alarm_s"] > 0   # reported, not judged


def test_detect_errors_keep_the_contract(capsys, logs, tmp_path):
    det = tmp_path / "d.json"
    rc, out, _ = _cli(capsys, "detect", logs / "h1.h5", "--calibrate", logs / "h2.h5",
                      "--detector", det)
    assert rc == 2 and "--calibrate" in out["error"]
    rc, out, _ = _cli(capsys, "detect", "--detector", det)
    assert rc == 2 and "LOG" in out["error"]
    rc, out, _ = _cli(capsys, "detect", logs / "h1.h5", "--detector", det)
    assert rc == 2 and "d.json" in out["error"]
    det.write_text("{not json")
    rc, out, _ = _cli(capsys, "detect", logs / "h1.h5", "--detector", det)
    assert rc == 2 and "fowtfd-detector/1" in out["error"]
    det.write_text(json.dumps({"format": "something-else"}))
    rc, out, _ = _cli(capsys, "detect", logs / "h1.h5", "--detector", det)
    assert rc == 2 and "something-else" in out["error"]
    rc, out, _ = _cli(capsys, "detect", "--calibrate", tmp_path / "none.h5", "--detector",
                      tmp_path / "x.json")
    assert rc == 2 and "none.h5" in out["error"] and not (tmp_path / "x.json").exists()
    rc, out, _ = _cli(capsys, "detect", "--calibrate", logs / "h1.h5", "--detector",
                      tmp_path / "y.json", "--kind", "lidar")
    assert rc == 2 and "lidar" in out["error"]
    for extra, what in ((("--rotor-speed-lowpass", 3.0), "rotor_speed_lowpass_hz"),
                        (("--kind", "paper", "--rotor-speed-lowpass", 0.16), "paper"),
                        (("--kind", "paper", "--statistic", "platform"), "statistic"),
                        (("--outputs", "rotor_speed", "--statistic", "platform"), "statistic"),
                        (("--statistic", "rotor"), "rotor")):
        rc, out, _ = _cli(capsys, "detect", "--calibrate", logs / "h1.h5", "--detector",
                          tmp_path / "z.json", *extra)
        assert rc == 2 and what in out["error"], (extra, out)
        assert not (tmp_path / "z.json").exists()


def test_a_changed_configuration_is_refused(capsys, logs, tmp_path):
    """A detector is its configuration's: edit the TOML after calibrating and it is refused."""
    from fowtfd.config.loader import default_config_path

    cfg = tmp_path / "cfg.toml"
    shutil.copy(default_config_path(), cfg)
    det = tmp_path / "paper.json"
    rc, out, _ = _cli(capsys, "detect", "--calibrate", logs / "h1.h5", "--detector", det,
                      "--kind", "paper", "--skip", 100, "--config", cfg, "--no-isolate")
    assert rc == 0, out
    text = cfg.read_text()
    assert "anemometer_std_m_s = 0.1 " in text
    cfg.write_text(text.replace("anemometer_std_m_s = 0.1 ", "anemometer_std_m_s = 0.2 ", 1))
    rc, out, _ = _cli(capsys, "detect", logs / "h2.h5", "--detector", det, "--out",
                      tmp_path / "o")
    assert rc == 2 and "changed since the calibration" in out["error"]
    assert not (tmp_path / "o" / "detect.h5").exists()


def test_cusum_detector_fits_its_noise_on_healthy_logs_and_detects(capsys, logs, tmp_path):
    """The wind-estimating observer's CUSUM, its noise model fitted to two healthy logs read
    through the instruments: the normalised innovation squared of the calibration logs comes to
    within 10 % of p = 3, the held-out healthy log raises no alarm, and the parted line is
    alarmed within 60 s and isolated to line 1."""
    det = tmp_path / "cusum.json"
    rc, cal, _ = _cli(capsys, "detect", "--calibrate", logs / "h1.h5", logs / "h2.h5",
                      "--detector", det, "--skip", 100, "--sensor-noise", "--fit-iterations", 2)
    assert rc == 0, cal
    assert all(abs(n / 3 - 1) < 0.10 for n in cal["nis_after"]), cal["nis_after"]
    assert cal["noise_fit"]["iterations"] == 2 and 0 <= cal["noise_fit"]["chosen"] <= 2
    assert cal["cusum"]["extrapolation_factor"] > 1e4          # one year from ~0.4 h, said
    rc, out, _ = _cli(capsys, "detect", logs / "h3.h5", logs / "f1.h5", "--detector", det,
                      "--skip", 100, "--sensor-noise", "--out", tmp_path / "out", "--no-plot")
    assert rc == 0, out
    healthy, fault = out["logs"]
    assert healthy["alarms"] == [], healthy["alarms"]
    assert 600 <= fault["first_alarm_s"] <= 660, fault["alarms"]
    iso = fault["alarms"][0]["isolation"]
    assert iso["line"] == 1, iso


def test_cusum_detector_with_sway_and_yaw_measured(capsys, logs, tmp_path):
    """``--outputs rotor_speed,surge,pitch,sway,yaw``: the observer measures sway and yaw too
    (p = 5), the noise fit has one measurement term per output, and its normalised innovation
    squared on the calibration logs comes to within 10 % of p = 5 (chi-square(5)'s mean);
    the detector file keeps the outputs, a detection run reads them back from it, and the
    parted line 1 is alarmed within 60 s while the held-out healthy log raises none (seen: NIS
    5.07 and 5.16, held out 5.14, the alarm 1.3 s after the break).  With ``--noise-model
    per_wind``: both logs are at 16 m/s, so the schedule has the one wind, 16 m/s, and the
    detector file carries it to the detection run."""
    five = ("rotor_speed", "surge", "pitch", "sway", "yaw")
    det = tmp_path / "cusum5.json"
    rc, cal, _ = _cli(capsys, "detect", "--calibrate", logs / "h1.h5", logs / "h2.h5",
                      "--detector", det, "--skip", 100, "--sensor-noise", "--no-isolate",
                      "--outputs", ",".join(five), "--noise-model", "per_wind")
    assert rc == 0, cal
    assert all(abs(n / 5 - 1) < 0.10 for n in cal["nis_after"]), cal["nis_after"]
    saved = json.loads(det.read_text())
    assert tuple(saved["design"]["outputs"]) == five == tuple(saved["settings"]["outputs"])
    assert tuple(saved["calibration"]["outputs"]) == five
    # one measurement term per output in every fit (the answer may be the design as given:
    # ``chosen`` 0, when it is the most consistent)
    fits = saved["calibration"]["noise_fit"]["per_wind"]
    assert list(fits) == ["16"] and [w for w, *_ in saved["design"]["noise_schedule"]] == [16.0]
    assert all(set(five) <= set(h["weights"]) for h in fits["16"]["history"])
    rc, out, _ = _cli(capsys, "detect", logs / "h3.h5", logs / "f1.h5", "--detector", det,
                      "--skip", 100, "--sensor-noise", "--out", tmp_path / "out", "--no-plot")
    assert rc == 0, out
    healthy, fault = out["logs"]
    assert healthy["alarms"] == [], healthy["alarms"]
    assert 600 <= fault["first_alarm_s"] <= 660, fault["alarms"]
    rc, out, _ = _cli(capsys, "detect", logs / "h3.h5", "--detector", det, "--outputs",
                      "rotor_speed,surge,pitch", "--out", tmp_path / "o3")
    assert rc == 2 and "--outputs" in out["error"] and not (tmp_path / "o3").exists()
    rc, out, _ = _cli(capsys, "detect", "--calibrate", logs / "h1.h5", "--detector",
                      tmp_path / "z.json", "--outputs", "rotor_speed,tension")
    assert rc == 2 and "tension" in out["error"] and not (tmp_path / "z.json").exists()
