"""The site's one threshold (issue 28; docs/site.md, "One threshold for the site"): the scheduled
detector's schedule down to the cut-in (``schedule_min_m_s``), its design at the run's measured
Hs (``hs_bin_m``), and the calibration by Hs strata (``threshold_model = "strata"``,
:func:`fowtfd.fd.cusum.calibrate_from_strata`, with a rough-sea calibration stratum).  Every
setting off by default: the designs, task ids and thresholds of before."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fowtfd.config import load_config
from fowtfd.errors import InputError
from fowtfd.fd.cusum import calibrate_from_excursions, calibrate_from_strata
from fowtfd.runs.turbulent import SEA, preview_error_std
from fowtfd.studies.campaign import DETECTORS, parse_design
from fowtfd.studies.campaign.scheduled import hs_bin
from fowtfd.studies.settings import SiteSettings
from fowtfd.studies.site import _design_text, _threshold, site_designs


def _plan(**kw):
    st = SiteSettings(detector="scheduled", excitation="sea", calibration_samples=3,
                      healthy_samples=1, fault_samples=0, **kw)
    return st, site_designs(load_config(), st)


def _ids(st, plan):
    rows = [c["row"] for c in plan["calibration"] + plan["healthy"]]
    return [t.task_id for t in parse_design(_design_text("x", st, rows, None)).tasks]


def test_new_settings_off_keep_the_task_ids_and_on_change_them():
    det = DETECTORS["scheduled"]
    assert "hs_bin_m" not in det.check_settings({}, "d")          # off: not in the task's id
    assert det.check_settings({"hs_bin_m": 1.0}, "d")["hs_bin_m"] == 1.0
    st0, p0 = _plan()
    text = _design_text("x", st0, [c["row"] for c in p0["calibration"]], None)
    assert "schedule_min_m_s" not in text and "hs_bin_m" not in text
    base = _ids(st0, p0)
    # explicit defaults give the same ids; each setting on changes every id (the control)
    assert _ids(*_plan(schedule_min_m_s=8.0, hs_bin_m=0.0)) == base
    for kw in ({"schedule_min_m_s": 4.0}, {"hs_bin_m": 1.0}):
        st, p = _plan(**kw)
        assert [c["condition"] for c in p["calibration"]] == \
            [c["condition"] for c in p0["calibration"]]
        assert set(_ids(st, p)).isdisjoint(base)
    with pytest.raises(InputError, match="schedule_min_m_s"):
        SiteSettings(schedule_min_m_s=4.0)                 # the sitecusum detector has none
    with pytest.raises(InputError, match="hs_bin_m"):
        SiteSettings(detector="scheduled", hs_bin_m=-1.0)
    with pytest.raises(InputError, match="detectors.scheduled.hs_bin_m"):
        det.check_settings({"hs_bin_m": 25.0}, "detectors.scheduled")


def test_preview_error_at_the_measured_hs():
    import dataclasses
    base = load_config()
    assert preview_error_std(base, 10.0, 6.0) == 0.0       # the default preview is perfect
    cfg = dataclasses.replace(base, sensors=dataclasses.replace(base.sensors,
                                                                wave_preview="radar"))
    study = preview_error_std(cfg, 10.0)
    assert preview_error_std(cfg, 10.0, SEA["hs"]) == study > 0
    # the radar's error std is proportional to Hs (sqrt(2 (1 - g)) Hs / 4)
    assert math.isclose(preview_error_std(cfg, 10.0, 2 * SEA["hs"]), 2 * study, rel_tol=1e-12)
    assert preview_error_std(cfg, 10.0, 0.0) == 0.0
    assert hs_bin(0.3, 1.0) == 0.5 and hs_bin(4.99, 1.0) == 4.5 and hs_bin(5.0, 1.0) == 5.5
    assert hs_bin(6.86, 2.0) == 7.0


def _excursions(rng, n, beta, runs=4):
    return [rng.exponential(beta, n) for _ in range(runs)]


def test_strata_threshold_follows_the_rough_tail():
    rng = np.random.default_rng(3)
    calm, rough = _excursions(rng, 400, 1.0), _excursions(rng, 400, 3.0)
    one = calibrate_from_strata([{"maxima": calm, "seconds": 4000.0, "weight": 1.0}], 3)
    ref = calibrate_from_excursions(calm, 4000.0, 3)
    assert one.model == "strata" and not one.floored
    assert math.isclose(one.threshold, ref.threshold, rel_tol=1e-9)      # one stratum: the same
    mixed = calibrate_from_strata([{"maxima": calm, "seconds": 4000.0, "weight": 0.9},
                                   {"maxima": rough, "seconds": 4000.0, "weight": 0.1}], 3)
    pooled = calibrate_from_excursions(calm + rough, 8000.0, 3)
    # the rough stratum's tail sets it: ~3 ln(rate 0.1 year) above its start, not the pool's
    assert mixed.threshold > 2.0 * one.threshold and mixed.beta == pytest.approx(3.0, rel=0.2)
    assert mixed.threshold_90[0] < mixed.threshold < mixed.threshold_90[1]
    assert len(mixed.strata) == 2 and mixed.to_dict()["model"] == "strata"
    assert "model" not in ref.to_dict()                  # the dict of before, unchanged
    # control: a weight-0 rough stratum leaves the calm one's threshold
    zero = calibrate_from_strata([{"maxima": calm, "seconds": 4000.0, "weight": 1.0},
                                  {"maxima": rough, "seconds": 4000.0, "weight": 0.0}], 3)
    assert zero.threshold == one.threshold < pooled.threshold
    with pytest.raises(InputError, match="weights"):
        calibrate_from_strata([{"maxima": calm, "seconds": 1.0, "weight": 0.5}], 3)


def test_strata_threshold_is_floored_at_the_calibration_maximum():
    rng = np.random.default_rng(4)
    calm = _excursions(rng, 400, 1.0)
    calm[0][7] = 500.0                      # one healthy excursion far above any tail's threshold
    got = calibrate_from_strata([{"maxima": calm, "seconds": 4000.0, "weight": 1.0}], 3)
    assert got.floored and got.threshold == 500.0 == got.max_healthy
    # control: the one tail of before sits below it
    assert calibrate_from_excursions(calm, 4000.0, 3).threshold < 100.0


def test_rough_sea_calibration_stratum():
    _, plan = _plan(threshold_model="strata", calibration_tail_samples=4,
                     calibration_tail_hs_m=4.0)
    cal = plan["calibration"]
    assert len(cal) == 3 + 4 and all(c["condition"]["hs_m"] >= 4.0 for c in cal[3:])
    assert 0.02 < plan["tail_share"] < 0.5                 # the site's hours with Hs >= 4 m
    _, p0 = _plan()
    assert [c["row"] for c in cal[:3]] == [c["row"] for c in p0["calibration"]]
    assert len({c["row"]["wave_seed"] for c in cal}) == 7
    with pytest.raises(InputError, match="calibration_tail_samples"):
        SiteSettings(detector="scheduled", calibration_tail_samples=3)


def test_threshold_of_the_rows_by_strata():
    """_threshold splits the calibration rows at calibration_tail_hs_m (rows as the campaign
    writes them)."""
    import json

    import pandas as pd
    rng = np.random.default_rng(5)
    rows = [{"status": "ok", "hs_m": hs, "tp_s": 9.0, "scheduled_outputs": 3,
             "scheduled_healthy_s": 800.0,
             "scheduled_excursions": json.dumps(list(rng.exponential(b, 300)))}
            for hs, b in ((1.0, 1.0), (2.0, 1.0), (5.0, 4.0), (6.0, 4.0))]
    df = pd.DataFrame(rows)
    st = SiteSettings(detector="scheduled", threshold_model="strata")
    got = _threshold(df, st, 0.1)
    assert [s["excursions"] for s in got.strata] == [600, 600]
    b_calm, b_rough = (s["beta"] for s in got.strata)          # each stratum its own tail
    assert 0.6 < b_calm < 1.5 and 2.5 < b_rough < 5.5
    assert _threshold(df, st, 0.5).threshold > got.threshold   # more rough hours: higher
    calm = _threshold(df[df["hs_m"] < 4.0], SiteSettings(detector="scheduled"))
    assert _threshold(df, st, 0.0).threshold == pytest.approx(calm.threshold, rel=1e-9)
    assert got.threshold > 2 * calm.threshold


def test_envelope_leaves_long_period_rough_seas_out():
    """--unmonitored-hs/-tp: the calibration's and the count's runs are those inside the
    envelope; off (inf, the default) every run is monitored."""
    import json

    import pandas as pd

    from fowtfd.studies.site_report import monitored
    st = SiteSettings(detector="scheduled", unmonitored_hs_m=4.0, unmonitored_tp_s=14.5)
    got = monitored([2.0, 5.0, 5.0, 3.9], [16.0, 14.0, 14.5, 20.0], st)
    assert list(got) == [True, True, False, True]
    assert monitored([30.0], [40.0], SiteSettings()).all()                  # off: all
    rng = np.random.default_rng(6)
    rows = [{"status": "ok", "hs_m": hs, "tp_s": tp, "scheduled_outputs": 3,
             "scheduled_healthy_s": 800.0,
             "scheduled_excursions": json.dumps([*rng.exponential(1.0, 300), big])}
            for hs, tp, big in ((1.0, 8.0, 0.0), (2.0, 9.0, 0.0), (5.0, 16.0, 1e6))]
    df = pd.DataFrame(rows)
    inside = _threshold(df, st)
    assert inside.max_healthy < 100.0 and inside.threshold < 100.0
    # control: without the envelope the diverged long-period run is calibrated on
    assert _threshold(df, SiteSettings(detector="scheduled")).max_healthy == 1e6
    with pytest.raises(InputError, match="unmonitored_tp_s"):
        SiteSettings(unmonitored_tp_s=-1.0)


def test_the_flags_reach_the_settings():
    from fowtfd.cli import build_parser
    from fowtfd.cli.study.options import settings_from
    from fowtfd.cli.study.site import SETTINGS, USED
    args = build_parser().parse_args(
        ["study", "site", "--detector", "scheduled", "--schedule-min", "4", "--hs-bin", "2",
         "--threshold-model", "strata", "--calibration-tail-hs", "4.5",
         "--calibration-tail-samples", "7", "--unmonitored-hs", "4", "--unmonitored-tp", "14.5"])
    st = settings_from(args, USED, SETTINGS, healthy_samples=1)
    assert (st.schedule_min_m_s, st.hs_bin_m, st.threshold_model, st.calibration_tail_hs_m,
            st.calibration_tail_samples, st.unmonitored_hs_m, st.unmonitored_tp_s) == \
        (4.0, 2.0, "strata", 4.5, 7, 4.0, 14.5)
    plain = settings_from(build_parser().parse_args(["study", "site"]), USED, SETTINGS,
                          healthy_samples=1)
    assert (plain.schedule_min_m_s, plain.hs_bin_m, plain.threshold_model) == \
        (8.0, 0.0, "exponential") and math.isinf(plain.unmonitored_hs_m)
