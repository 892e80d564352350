"""The studies' settings objects (issue 29): one declaration per study, checked once."""

import dataclasses
import inspect

import pytest

from fowtfd.errors import InputError
from fowtfd.studies.isolation import run_isolation_study
from fowtfd.studies.paper import run_paper_study
from fowtfd.studies.settings import (IsolationSettings, PaperSettings,
                                     TurbulenceBaselineSettings, TurbulenceSettings,
                                     setting_flags)
from fowtfd.studies.turbulence import run_turbulence_study
from fowtfd.studies.turbulence_baseline import run_turbulence_baseline

ALL = (PaperSettings, TurbulenceSettings, TurbulenceBaselineSettings, IsolationSettings)


@pytest.mark.parametrize("cls", ALL)
def test_every_setting_declares_flag_unit_doc(cls):
    flags = setting_flags(cls)
    assert flags and all({"flag", "unit", "doc"} <= set(m) and m["doc"] for m in flags.values())
    given = [m["flag"] for m in flags.values() if m["flag"]]
    assert len(given) == len(set(given))                # one setting per flag
    s = cls()
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.seed = 2
    with pytest.raises(TypeError):
        cls(1)                                          # keyword-only


def test_settings_and_keywords_combine():
    base = PaperSettings(calibration_runs=3)
    assert PaperSettings.resolve(base, {"seed": 4}) == PaperSettings(calibration_runs=3, seed=4)
    assert PaperSettings.resolve(base, {}) is base
    with pytest.raises(InputError, match="calibratoin_runs") as exc:
        PaperSettings.resolve(None, {"calibratoin_runs": 3})
    assert "calibration_runs" in str(exc.value)          # the settings are listed
    with pytest.raises(InputError, match="PaperSettings"):
        PaperSettings.resolve(TurbulenceSettings(), {})


@pytest.mark.parametrize("cls, kw, needle", [
    (PaperSettings, {"jobs": 0}, "paper.jobs (--jobs)"),
    (PaperSettings, {"duration_s": 1000.0}, "paper.fault_time_s"),
    (PaperSettings, {"method": "median"}, "paper.method (--method)"),
    (TurbulenceSettings, {"turbulence_class": "D"}, "turbulence.turbulence_class (--class)"),
    (TurbulenceSettings, {"fault_seeds": -1}, "turbulence.fault_seeds (--seeds)"),
    (TurbulenceBaselineSettings, {"duration_s": 100.0}, "turbulence_baseline.duration_s"),
    (IsolationSettings, {"sensors": ("lidar",)}, "isolation.sensors (--sensors)"),
    (IsolationSettings, {"jobs": 2, "scheduler": "tcp://h:1"}, "isolation.jobs"),
])
def test_bad_settings_name_the_setting(cls, kw, needle):
    with pytest.raises(InputError) as exc:
        cls(**kw)
    assert exc.value.parameter.startswith(needle.split(" ")[0]) and needle in str(exc.value)


@pytest.mark.parametrize("run, cls", [(run_paper_study, PaperSettings),
                                      (run_turbulence_study, TurbulenceSettings),
                                      (run_turbulence_baseline, TurbulenceBaselineSettings),
                                      (run_isolation_study, IsolationSettings)])
def test_studies_take_settings_or_keywords(run, cls, tmp_path):
    params = inspect.signature(run).parameters
    assert list(params)[:3] == ["config", "out_dir", "settings"] and "kwargs" in params
    with pytest.raises(InputError, match="no_such_setting"):
        run(None, tmp_path, no_such_setting=1)
    assert not any(tmp_path.iterdir())                  # refused before anything is written
