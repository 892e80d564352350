"""The settings of the studies: one frozen keyword-only dataclass per study, checked once.

Each field is one keyword of the study's ``run_*`` function today, with its default; its
metadata says how the command line sets it (one declaration for both):

``flag``
    the ``fowtfd study`` option that sets it (``None``: no option; the CLI passes the default or
    derives the value, as the doc says);
``unit``
    its SI unit (``""``: a number without unit, a choice or a switch);
``doc``
    one line of description;
``aliases`` (only where there are some)
    older spellings of the flag, still accepted (``--turbulence-winds`` of ``--wind``);
``invert`` (only where true)
    the flag is a ``--no-...`` switch: the setting is ``not`` the flag.

The ``fowtfd study`` sub-parsers take each option's default and unit from here (there is no
second literal of them in the CLI), and build the settings object from the parsed flags
(:func:`fowtfd.cli.study.options.settings_from`).

:func:`setting_flags` gives ``{field: metadata}`` of a settings class (for the CLI), and
:meth:`StudySettings.resolve` the settings of a call ``run_*(..., settings=None, **kwargs)``
(an unknown keyword is an :class:`~fowtfd.errors.InputError` naming it and listing the
settings).  Every check is made in ``__post_init__``, before anything is designed or run; the
checks that need the configuration (the line numbers against its mooring, a wind file or
turbulence class through the wind model) stay with the study.  An error names the setting
(``paper.jobs``) and, where there is one, its option (``--jobs``) and the option's aliases.

This module imports nothing heavy at its top (the CLI may read the declarations while building
its parser); the choices defined in lower layers are imported when a settings object is made.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import ClassVar

from ..errors import InputError

__all__ = ["StudySettings", "PaperSettings", "TurbulenceSettings",
           "TurbulenceBaselineSettings", "IsolationSettings", "OpenFASTSettings", "SiteSettings",
           "setting_flags", "WINDS",
           "CLASSES"]

#: the turbulence study's mean winds [m/s]
WINDS = (12.0, 16.0, 20.0, 24.0)
#: the turbulence baseline's IEC classes
CLASSES = ("C", "B", "A")
_IEC = ("A+", "A", "B", "C")


def _setting(default, doc: str, *, flag: str | None = None, unit: str = "",
             invert: bool = False, aliases: tuple = ()):
    meta = {"flag": flag, "unit": unit, "doc": doc}
    if aliases:
        meta["aliases"] = tuple(aliases)
    if invert:
        meta["invert"] = True
    return dataclasses.field(default=default, metadata=meta)


def setting_flags(cls) -> dict:
    """``{field name: {"flag", "unit", "doc"[, "aliases"][, "invert"]}}`` of a settings class,
    in order."""
    return {f.name: dict(f.metadata) for f in dataclasses.fields(cls)}


@dataclass(frozen=True, kw_only=True)
class StudySettings:
    """The common behaviour of the studies' settings (no fields of its own)."""

    STUDY: ClassVar[str] = "study"

    @classmethod
    def resolve(cls, settings=None, kwargs: dict | None = None):
        """The settings of a call: ``settings`` (default: the defaults) with ``kwargs``'s
        fields replaced; an unknown keyword or a ``settings`` of another class is an
        :class:`InputError`."""
        kwargs = kwargs or {}
        names = [f.name for f in dataclasses.fields(cls)]
        for key in kwargs:
            if key not in names:
                raise InputError(f"{cls.STUDY} setting", key, f"one of {', '.join(names)}")
        if settings is None:
            return cls(**kwargs)
        if not isinstance(settings, cls):
            raise InputError(f"{cls.STUDY} settings", type(settings).__name__,
                             f"a {cls.__name__}")
        return dataclasses.replace(settings, **kwargs) if kwargs else settings

    def _name(self, name: str) -> str:
        meta = next(f.metadata for f in dataclasses.fields(self) if f.name == name)
        flag, aliases = meta["flag"], meta.get("aliases", ())
        alias = f", alias {', '.join(aliases)}" if aliases else ""
        return f"{self.STUDY}.{name}" + (f" ({flag}{alias})" if flag else "")

    def _fail(self, name: str, allowed: str, value=dataclasses.MISSING):
        raise InputError(self._name(name), getattr(self, name) if value is dataclasses.MISSING
                         else value, allowed)

    def _far(self) -> None:
        from ..fd import _check_far         # lazy: this module stays light for the CLI parser
        try:
            _check_far(self.far)
        except InputError as exc:
            raise InputError(self._name("far"), self.far, exc.allowed) from None

    def _int_in(self, name: str, lo: int, hi: int) -> None:
        v = getattr(self, name)
        if not (isinstance(v, int) and lo <= v <= hi):
            self._fail(name, f"an integer in [{lo}, {hi}]")

    def _workers(self) -> None:
        if self.scheduler is not None and self.jobs is not None:
            self._fail("jobs", "not with --scheduler (the cluster's workers are started by "
                       "dask worker or dask-jobqueue)")
        if self.jobs is not None:
            self._int_in("jobs", 1, 1024)

    def _choice(self, name: str, choices) -> None:
        if getattr(self, name) not in choices:
            self._fail(name, f"one of {', '.join(choices)}")


@dataclass(frozen=True, kw_only=True)
class PaperSettings(StudySettings):
    """The paper's case study (:func:`fowtfd.studies.paper.run_paper_study`)."""

    STUDY: ClassVar[str] = "paper"

    wind: float = _setting(16.0, "mean wind speed", flag="--wind", unit="m/s")
    seed: int = _setting(1, "wave seed of the test runs (calibration seed + 1000 + i, Monte "
                         "Carlo seed + 2000 + i)", flag="--seed")
    lines: tuple = _setting((1, 2), "lines whose two faults are run (1-based; checked against "
                            "the configuration's mooring)", flag="--lines")
    far: float = _setting(0.01, "design false-alarm rate per sample", flag="--far")
    theta: float = _setting(150.0, "anchor slide of the lines beyond the paper's two",
                            flag="--theta", unit="m")
    healthy_runs: int = _setting(0, "Monte Carlo healthy runs (empirical false-alarm rate)",
                                 flag="--healthy-runs")
    calibration_runs: int = _setting(2, "healthy calibration runs", flag="--calibration-runs")
    duration_s: float = _setting(1600.0, "length of every run", unit="s")
    fault_time_s: float = _setting(1500.0, "time of the faults", unit="s")
    settle_s: float = _setting(200.0, "start skipped by the observer's statistics", unit="s")
    method: str = _setting("chebyshev", "threshold method: chebyshev or chi2", flag="--method")
    persistence: int = _setting(1, "consecutive samples above the threshold for an alarm",
                                flag="--persistence")
    sensor_noise: bool = _setting(True, "seeded Gaussian sensor noise on the measurements",
                                  flag="--no-sensor-noise", invert=True)
    check_c: bool = _setting(True, "run the generated C observer against the Python one",
                             flag="--no-c-check", invert=True)
    progress: bool = _setting(True, "progress messages on stderr")
    mooring: str = _setting("quasi-static", "plant mooring: quasi-static or moordyn",
                            flag="--mooring")
    segments: int = _setting(80, "MoorDyn: segments of the suspended section", flag="--segments")
    moordyn_dt: float = _setting(2e-3, "MoorDyn internal step", flag="--moordyn-dt", unit="s")
    grounded_m: float = _setting(250.0, "MoorDyn: length of the grounded section",
                                 flag="--grounded", unit="m")
    anchor_fault: str = _setting("grounded", "MoorDyn anchor fault: grounded or whole-line",
                                 flag="--anchor-fault")
    jobs: int | None = _setting(None, "local dask workers for the plant runs (None: by the "
                                "number of runs)", flag="--jobs")
    turbulence: str | None = _setting(None, "IEC turbulence class of the plant's wind (None: "
                                      "constant)", flag="--turbulence")
    turbulence_seed: int | None = _setting(None, "turbulence seed (None: seed), offset per run "
                                           "as the wave seed", flag="--turbulence-seed")
    ti: float | None = _setting(None, "hub turbulence intensity", flag="--ti")
    wind_file: str | None = _setting(None, "TurbSim .bts file of the wind", flag="--wind-file")
    observer_wind: str = _setting("rews", "the wind the observer is given", flag="--observer-wind")
    scheduler: str | None = _setting(None, "dask scheduler address of the plant runs",
                                     flag="--scheduler")
    float32: bool = _setting(False, "also run the float32 C library against the float64 one",
                             flag="--float32")

    def __post_init__(self):
        from ..runs.signals import WIND_SOURCES     # lazy: this module stays light for the CLI
        self._far()
        if not (math.isfinite(self.fault_time_s)
                and self.settle_s < self.fault_time_s < self.duration_s):
            self._fail("fault_time_s", f"a fault time after the settling time {self.settle_s} s "
                       f"and before the end {self.duration_s} s")
        self._int_in("healthy_runs", 0, 1000)
        self._int_in("calibration_runs", 1, 100)
        self._workers()
        self._choice("observer_wind", WIND_SOURCES)
        self._choice("mooring", ("quasi-static", "moordyn"))
        self._choice("method", ("chebyshev", "chi2"))
        if not (isinstance(self.persistence, int) and self.persistence >= 1):
            self._fail("persistence", "an integer >= 1")


@dataclass(frozen=True, kw_only=True)
class TurbulenceSettings(StudySettings):
    """Fault detection in turbulence (:func:`fowtfd.studies.turbulence.run_turbulence_study`)."""

    STUDY: ClassVar[str] = "turbulence"

    winds: tuple = _setting(WINDS, "mean winds of the runs (inside the schedule)",
                            flag="--wind", aliases=("--turbulence-winds",), unit="m/s")
    turbulence_class: str = _setting("B", "IEC turbulence class", flag="--class")
    seed: int = _setting(1, "base of the wave and turbulence seeds", flag="--seed")
    duration_s: float = _setting(1600.0, "length of every run", flag="--duration", unit="s")
    settle_s: float = _setting(200.0, "start skipped by the statistics", unit="s")
    calibration_runs: int = _setting(4, "healthy CUSUM calibration runs per wind",
                                     flag="--calibration-runs",
                                     aliases=("--turbulence-calibration-runs",))
    healthy_runs: int = _setting(4, "healthy test runs per wind (the CLI derives it from "
                                 "--hours)")
    fault_seeds: int = _setting(2, "fault runs per fault and wind", flag="--seeds")
    target_years: float = _setting(1.0, "mean time between false alarms of the CUSUM threshold",
                                   flag="--target-years", unit="year")
    far: float = _setting(0.01, "design false-alarm rate of the paper's detector", flag="--far")
    jobs: int | None = _setting(None, "local dask workers (None: by the number of runs)",
                                flag="--jobs")
    preview: str | None = _setting("radar", "wave preview: perfect, radar or none (None: the "
                                   "configuration's)", flag="--preview")
    schedule_winds: object = _setting(range(8, 26), "mean winds the observer is scheduled over",
                                      flag="--schedule-winds", unit="m/s")
    observer_model: str = _setting("nonlinear", "the observer's prediction: nonlinear or linear",
                                   flag="--observer-model")
    progress: bool = _setting(True, "progress messages on stderr")
    scheduler: str | None = _setting(None, "dask scheduler address", flag="--scheduler")
    float32: bool = _setting(False, "also check the float32 C library", flag="--float32")
    observer_states: int = _setting(0, "states of the reduced observer (0: not reduced)",
                                    flag="--observer-states")

    def __post_init__(self):
        if self.turbulence_class not in _IEC:
            self._fail("turbulence_class", "an IEC class A+, A, B or C")
        grid = [float(w) for w in self.schedule_winds]
        if len(grid) < 2 or any(b <= a for a, b in zip(grid, grid[1:])) \
                or not all(math.isfinite(w) and 0.0 < w <= 50.0 for w in grid):
            self._fail("schedule_winds", "two or more increasing mean winds in (0, 50] m/s")
        for w in self.winds:
            if not grid[0] <= w <= grid[-1]:
                self._fail("winds", f"mean winds inside the scheduled envelope "
                           f"{grid[0]:g}-{grid[-1]:g} m/s", w)
        for name, least in (("calibration_runs", 1), ("healthy_runs", 0), ("fault_seeds", 0)):
            self._int_in(name, least, 10000)
        self._workers()
        self._choice("observer_model", ("nonlinear", "linear"))
        if self.preview is not None:
            self._choice("preview", ("perfect", "radar", "none"))


@dataclass(frozen=True, kw_only=True)
class TurbulenceBaselineSettings(StudySettings):
    """The paper's detector in turbulence
    (:func:`fowtfd.studies.turbulence_baseline.run_turbulence_baseline`)."""

    STUDY: ClassVar[str] = "turbulence_baseline"

    winds: tuple = _setting((12.0, 16.0, 20.0), "mean winds", flag="--wind",
                            aliases=("--winds",), unit="m/s")
    classes: tuple = _setting(CLASSES, "IEC turbulence classes", flag="--classes")
    seed: int = _setting(1, "wave and turbulence seed", flag="--seed")
    duration_s: float = _setting(1600.0, "length of every run", flag="--duration", unit="s")
    settle_s: float = _setting(200.0, "start skipped by the statistics", unit="s")
    far: float = _setting(0.01, "design false-alarm rate per sample", flag="--far")
    progress: bool = _setting(True, "progress messages on stderr")

    def __post_init__(self):
        self._far()
        for c in self.classes:
            if c not in _IEC:
                self._fail("classes", "IEC classes among A+, A, B, C", c)
        if not (math.isfinite(self.duration_s) and self.settle_s < self.duration_s <= 36000):
            self._fail("duration_s", f"in ({self.settle_s}, 36000] s")


@dataclass(frozen=True, kw_only=True)
class OpenFASTSettings(StudySettings):
    """fowtfd's plant beside OpenFAST on the same wind and waves
    (:func:`fowtfd.studies.openfast.run_openfast_comparison`)."""

    STUDY: ClassVar[str] = "openfast"

    data_dir: str = _setting("tests/data/openfast", "folder of the OpenFAST reference runs "
                             "(<case>.h5) and their REWS (rews/<field>.h5)",
                             flag="--openfast-data")
    cases: tuple = _setting((), "reference cases compared (empty: every healthy case whose "
                            "wind field's REWS is there)", flag="--openfast-cases")
    duration_s: float | None = _setting(None, "length compared (None: each case's own)",
                                        flag="--duration", unit="s")
    skip_s: float = _setting(200.0, "start-up transient skipped by the statistics", unit="s")
    progress: bool = _setting(True, "progress messages on stderr")

    def __post_init__(self):
        if not (isinstance(self.skip_s, (int, float)) and 0 <= self.skip_s <= 3600):
            self._fail("skip_s", "in [0, 3600] s")
        d = self.duration_s
        if d is not None and not (math.isfinite(d) and self.skip_s + 60 <= d <= 36000):
            self._fail("duration_s", f"in [{self.skip_s + 60:g}, 36000] s (the skipped start "
                       "plus at least 60 s)")


@dataclass(frozen=True, kw_only=True)
class IsolationSettings(StudySettings):
    """Isolation and identification after the alarm
    (:func:`fowtfd.studies.isolation.run_isolation_study`)."""

    STUDY: ClassVar[str] = "isolation"

    winds: tuple = _setting((12.0, 16.0, 20.0), "mean winds", flag="--wind",
                            aliases=("--winds",), unit="m/s")
    inflows: tuple = _setting(("constant", "B"), "constant and/or IEC turbulence classes",
                              flag="--inflows")
    lines: tuple = _setting((1, 2, 3), "faulted lines", flag="--isolation-lines")
    drags: tuple = _setting((50.0, 100.0, 150.0, 250.0), "anchor drags", flag="--drags",
                            unit="m")
    seeds: int = _setting(3, "fault runs per case (seeds seed + i)", flag="--seeds")
    seed: int = _setting(1, "base seed (calibration: seed + 1000)", flag="--seed")
    sensors: tuple = _setting(("platform6", "paper"), "measurement sets", flag="--sensors")
    window_s: float = _setting(60.0, "data after the alarm the decision may use", flag="--window",
                               unit="s")
    steps_s: tuple = _setting((10.0, 20.0, 30.0, 45.0), "decision windows before window_s",
                              unit="s")
    size_window_s: float = _setting(240.0, "data after the alarm a drag is sized on",
                                    flag="--size-window", unit="s")
    fault_time_s: float = _setting(400.0, "time of the fault", unit="s")
    max_delay_s: float = _setting(30.0, "longest detection delay for isolating", unit="s")
    calibration_s: float = _setting(1000.0, "length of the healthy calibration run", unit="s")
    settle_s: float = _setting(200.0, "start skipped by the calibration", unit="s")
    far: float = _setting(0.01, "design false-alarm rate per sample", flag="--far")
    jobs: int | None = _setting(None, "local dask workers (None: by the number of runs)",
                                flag="--jobs")
    scheduler: str | None = _setting(None, "dask scheduler address", flag="--scheduler")
    progress: bool = _setting(True, "progress (done, rate, ETA) on stderr")

    def __post_init__(self):
        from ..fd.isolability import SENSOR_SETS    # lazy: this module stays light for the CLI
        self._far()
        for s in self.sensors:
            if s not in SENSOR_SETS:
                self._fail("sensors", f"among {', '.join(SENSOR_SETS)}", s)
        for inf in self.inflows:
            if inf not in ("constant", *_IEC):
                self._fail("inflows", "constant or an IEC class (A+, A, B, C)", inf)
        for ln in self.lines:
            if ln not in (1, 2, 3):
                self._fail("lines", "lines among 1, 2, 3", ln)
        self._int_in("seeds", 1, 100)
        if not (math.isfinite(self.fault_time_s)
                and self.settle_s + 60 <= self.fault_time_s <= 3600):
            self._fail("fault_time_s", f"a fault time in [{self.settle_s + 60}, 3600] s")
        if not (math.isfinite(self.size_window_s) and self.window_s <= self.size_window_s <= 600):
            self._fail("size_window_s", f"[{self.window_s:g}, 600] s after the alarm")
        self._workers()


@dataclass(frozen=True, kw_only=True)
class SiteSettings(StudySettings):
    """The site study's settings (:func:`run_site_study`)."""

    STUDY: ClassVar[str] = "site"

    site: str = _setting("norway5", "a shipped site (norway5) or a site file (TOML)",
                         flag="--site")
    csv: str | None = _setting(None, "a CSV of samples instead of the site's distribution "
                               "(columns wind_m_s,hs_m,tp_s; optional misalignment_deg, "
                               "current_speed_m_s with current_heading_deg, wind_direction_deg, "
                               "yaw_error_deg; docs/site.md)", flag="--csv")
    csv_wind_height_m: float = _setting(10.0, "the height of the CSV's wind", unit="m",
                                        flag="--csv-wind-height")
    seed: int = _setting(1, "the seed of every draw", flag="--seed")
    calibration_samples: int = _setting(6, "healthy runs of the CUSUM's calibration sample",
                                        flag="--calibration-samples")
    healthy_samples: int = _setting(18, "healthy test runs (the CLI derives it from --hours: "
                                    "18 of 800 s for its 4 h)")
    fault_samples: int = _setting(1, "sampled conditions per fault", flag="--fault-samples")
    duration_s: float = _setting(1000.0, "length of every run", flag="--duration", unit="s")
    settle_s: float = _setting(200.0, "start skipped by the statistics", unit="s")
    turbulence: str = _setting("B", "IEC turbulence class of every run (none: constant wind)",
                               flag="--class")
    wind_bin_m_s: float = _setting(2.0, "the hub wind is rounded to this grid (one observer "
                                   "and calibration per grid wind)", flag="--wind-bin",
                                   unit="m/s")
    misalignment_mean_deg: float = _setting(
        0.0, "mean wave heading relative to the wind where the site gives none (ASSUMPTION)",
        flag="--misalignment-mean", unit="deg")
    misalignment_std_deg: float = _setting(
        30.0, "its standard deviation (normal, wrapped; ASSUMPTION)",
        flag="--misalignment-std", unit="deg")
    target_years: float = _setting(1.0, "mean time between false alarms of the threshold",
                                   flag="--target-years", unit="year")
    whitening: str = _setting("site", "the residual's whitening from the calibration sample: "
                              "one for the site (site) or per grid wind (wind)",
                              flag="--whitening")
    detector: str = _setting("sitecusum", "the detector: sitecusum (the campaign's observer of "
                             "the grid wind, whitened by the calibration sample) or scheduled "
                             "(the turbulence study's wind-estimating scheduled observer, "
                             "whitened by its own innovation covariance)", flag="--detector")
    excitation: str = _setting("database", "the scheduled detector's excitation model: the "
                               "identification's own head sea (database) or each run's wave "
                               "heading, binned to 10 deg (sea: one observer design per bin)",
                               flag="--excitation")
    schedule_min_m_s: float = _setting(
        8.0, "the scheduled detector's lowest scheduled wind (8: the turbulence study's "
        "schedule; down to the cut-in, 4, for the site's low winds)", flag="--schedule-min",
        unit="m/s")
    hs_bin_m: float = _setting(
        0.0, "the scheduled detector's design at each run's measured Hs, binned to this width "
        "(its preview error and so its innovation covariance; 0: off, the turbulence study's "
        "Hs 2.66 m)", flag="--hs-bin", unit="m")
    threshold_model: str = _setting(
        "exponential", "the threshold's model: one exponential tail of the calibration's "
        "excursions (exponential) or one per Hs stratum (below and above "
        "--calibration-tail-hs) weighted by the site's hours and floored at the calibration's "
        "largest CUSUM (strata; fowtfd.fd.cusum.calibrate_from_strata)",
        flag="--threshold-model")
    calibration_tail_hs_m: float = _setting(
        4.0, "the Hs that divides the strata of --threshold-model strata", unit="m",
        flag="--calibration-tail-hs")
    calibration_tail_samples: int = _setting(
        0, "more calibration runs drawn from the site's conditions with Hs >= "
        "--calibration-tail-hs (only with --threshold-model strata)",
        flag="--calibration-tail-samples")
    unmonitored_hs_m: float = _setting(
        math.inf, "the detector's envelope: off in sea states with Hs at least this AND Tp at "
        "least --unmonitored-tp (their hours reported as not monitored, left out of the "
        "calibration and the false alarms; inf: off)", flag="--unmonitored-hs", unit="m")
    unmonitored_tp_s: float = _setting(
        math.inf, "the envelope's peak period (with --unmonitored-hs)",
        flag="--unmonitored-tp", unit="s")
    whitening_min_runs: int = _setting(2, "calibration runs a grid wind needs for a whitening "
                                       "of its own (else the pooled one)")
    calibration_runs: int = _setting(1, "healthy constant-wind runs per grid wind (the "
                                     "observer's whitening)")
    calibration_duration_s: float = _setting(800.0, "length of those runs", unit="s")
    jobs: int | None = _setting(None, "local dask workers (None: one per core)", flag="--jobs")
    scheduler: str | None = _setting(None, "dask scheduler address", flag="--scheduler")
    progress: bool = _setting(True, "progress messages on stderr")

    def __post_init__(self):
        self._int_in("seed", 0, 1000)
        for name, least in (("calibration_samples", 1), ("healthy_samples", 0),
                            ("fault_samples", 0)):
            self._int_in(name, least, 999)
        self._int_in("calibration_runs", 1, 100)
        self._int_in("whitening_min_runs", 1, 999)
        self._choice("whitening", ("wind", "site"))
        self._choice("detector", ("sitecusum", "scheduled"))
        self._choice("excitation", ("database", "sea"))
        if not (isinstance(self.schedule_min_m_s, (int, float)) and 3.0 <= self.schedule_min_m_s
                <= 24.0):
            self._fail("schedule_min_m_s", "a wind in [3, 24] m/s")
        if not (isinstance(self.hs_bin_m, (int, float)) and 0.0 <= self.hs_bin_m <= 20.0):
            self._fail("hs_bin_m", "a width in [0, 20] m (0: off)")
        self._int_in("calibration_tail_samples", 0, 999)
        for name in ("unmonitored_hs_m", "unmonitored_tp_s"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and v >= 0 and not math.isnan(v)):
                self._fail(name, "a number >= 0 (inf: off)")
        self._choice("threshold_model", ("exponential", "strata"))
        if not (isinstance(self.calibration_tail_hs_m, (int, float))
                and 0.0 < self.calibration_tail_hs_m <= 20.0):
            self._fail("calibration_tail_hs_m", "an Hs in (0, 20] m")
        if self.calibration_tail_samples and self.threshold_model != "strata":
            self._fail("calibration_tail_samples", "0 unless threshold_model = 'strata' (one "
                       "tail of a sample enriched in rough seas would be biased)")
        for name, off in (("schedule_min_m_s", 8.0), ("hs_bin_m", 0.0)):
            if getattr(self, name) != off and self.detector != "scheduled":
                self._fail(name, f"{off:g} unless detector = 'scheduled' (its observer's)")
        if self.excitation == "sea" and self.detector != "scheduled":
            self._fail("excitation", "'database' unless detector = 'scheduled' (the heading's "
                       "excitation model is the scheduled detector's)")
        self._choice("turbulence", ("none", *_IEC))
        for name, lo, hi in (("duration_s", self.settle_s, 36000.0),
                             ("calibration_duration_s", self.settle_s, 36000.0),
                             ("wind_bin_m_s", 0.0, 21.0), ("misalignment_std_deg", -1e-12, 180.0),
                             ("csv_wind_height_m", 0.0, 1000.0)):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and lo < v <= hi):
                self._fail(name, f"a number in ({lo:g}, {hi:g}]")
        if not -180.0 <= self.misalignment_mean_deg <= 180.0:
            self._fail("misalignment_mean_deg", "an angle in [-180, 180] deg")
        if not (math.isfinite(self.target_years) and self.target_years > 0):
            self._fail("target_years", "a positive number of years")
        self._workers()
