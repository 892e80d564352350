"""The settings of a detector calibrated on recorded logs (``fowtfd detect``'s options): one
frozen keyword-only dataclass, each field with its unit, range, default and source
(:func:`fowtfd.config.schema.param`), checked when made.  Light to import: the command line
reads it while building its parser."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from ..config.schema import param, validate
from ..errors import InputError

__all__ = ["KINDS", "OUTPUTS", "PAPER_OUTPUTS", "PREVIEWS", "DetectorSettings"]

KINDS = ("cusum", "paper")
#: the wave previews of :mod:`fowtfd.runs.recorded` (its ``PREVIEWS``; a test holds them equal)
PREVIEWS = ("perfect", "radar")
#: the outputs an observer may measure: those with a measurement noise in the observer's tuning
#: (:data:`fowtfd.linearize.noise.MEASURED_OUTPUTS`; a test holds them equal)
OUTPUTS = ("rotor_speed", "surge", "sway", "heave", "roll", "pitch", "yaw",
           "nacelle_acceleration_fa", "nacelle_acceleration_ss")
#: the paper's (:data:`fowtfd.linearize.names.PAPER_OUTPUTS`)
PAPER_OUTPUTS = ("rotor_speed", "surge", "pitch")


@dataclass(frozen=True, kw_only=True)
class DetectorSettings:
    """How a detector is calibrated and run (the ``fowtfd detect`` options)."""

    SECTION: ClassVar[str] = "detect"

    kind: str = param("cusum", unit="", choices=KINDS,
                      doc="the wind-estimating scheduled observer with its CUSUM, or the "
                          "paper's observer of the mean wind with its Chebyshev threshold",
                      source="fowtfd.fd.cusum; Liu et al. section 3")
    target_years: float = param(1.0, unit="year", lo=1e-6, hi=1e6,
                                doc="mean time between false alarms the CUSUM threshold is "
                                    "set for", source="an operator's per-year alarm budget")
    variance_ratio: float = param(4.0, unit="-", lo=1.0, lo_open=True, hi=1e3,
                                  doc="the CUSUM's alternative: the residual covariance times "
                                      "this", source="fowtfd.fd.cusum (a doubled amplitude)")
    far: float = param(0.01, unit="-", lo=0.0, lo_open=True, hi=0.5,
                       doc="the paper detector's design false-alarm rate per sample",
                       source="Liu et al. section 4 (the paper study's --far)")
    skip_s: float = param(0.0, unit="s", lo=0.0, hi=1e7,
                          doc="the start of every log left out (a simulation's start-up "
                              "transient)", source="0: a turbine's record has none")
    warmup_s: float = param(60.0, unit="s", lo=0.0, hi=3600.0,
                            doc="the observer's own start transient: no statistic before it",
                            source="the observer's slowest healthy mode settles in ~30 s "
                                   "(the 10 s scheduling filter and the wind state), doubled")
    outputs: tuple[str, ...] = param(
        PAPER_OUTPUTS, unit="", choices=OUTPUTS,
        doc="the observer's measured outputs (the log's channels of those names), each with "
            "its measurement noise from the configured instruments, then fitted",
        source="Liu et al.'s rotor speed, surge and pitch; any GNSS/IMU gives sway, heave, "
               "roll and yaw too (issue 26)")
    preview: str = param("perfect", unit="", choices=PREVIEWS,
                         doc="the wave preview from the logged elevation: exact, or with the "
                             "radar's error model", source="fowtfd.runs.recorded")
    sensor_noise: bool = param(False, unit="",
                               doc="read the logs through the configuration's instruments (their "
                                   "sample times and noise): for a simulation's noise-free output",
                               source="fowtfd.models.sensors; a turbine's record has its own")
    fit_noise: bool = param(True, unit="",
                            doc="identify the observer's noise model from the healthy logs "
                                "before setting the threshold", source="issue 26")
    fit_platform: str = param("factor", unit="", choices=("factor", "per_dof"),
                              doc="noise fit: the platform's six acceleration variances as one "
                                  "factor on the design's profile, or each its own",
                              source="fowtfd.observer.noise_fit.FIT_TERMS (one factor: rotor "
                                     "speed, surge and pitch do not tell the DOFs apart)")
    noise_model: str = param("one", unit="", choices=("one", "per_wind"),
                             doc="noise fit: one noise model for every wind, or one per "
                                 "calibration wind (the healthy logs grouped by their median "
                                 "wind estimate), interpolated over the scheduling grid",
                             source="issue 26: one model left the normalised innovation "
                                    "squared rising with the wind (docs/detect.md)")
    fit_iterations: int = param(6, unit="", lo=1, hi=20,
                                doc="noise fit: fit-redesign passes at most",
                                source="fowtfd.observer.noise_fit.calibrate_noise's max_iter "
                                       "(5 on fowtfd's own plant)")
    isolate: bool = param(True, unit="",
                          doc="calibrate the isolator on the healthy logs and run it after the "
                              "first alarm of a log", source="fowtfd.monitor.isolate")
    turbulence_class: str = param("B", unit="", choices=("A+", "A", "B", "C"),
                                  doc="the IEC class of the wind state's shaping filter",
                                  source="IEC 61400-1 ed. 4 (the turbulence study's class)")
    rotor_speed_lowpass_hz: float = param(
        0.0, unit="Hz", lo=0.0, hi=2.5,
        doc="the CUSUM observer's second-order low-pass (damping 0.7) on the measured rotor "
            "speed, modelled as two observer states; 0 off. 0.16 Hz is ROSCO's on the "
            "VolturnUS-S generator speed",
        source="docs/detect.md (the fresh hours' 1.75 Hz blade line); ROSCO DISCON.IN "
               "F_LPFCornerFreq 1.0081 rad/s, F_LPFDamping 0.7 (fowtfd.observer.lowpass)")
    statistic: str = param(
        "all", unit="", choices=("all", "platform"),
        doc="the CUSUM's residual: every measured output, or all but the rotor speed (the "
            "observer still measures it, as its wind sensor); its marginal chi-square",
        source="docs/detect.md (25 Dec 2026: the rotor speed's gust-time model error, not a "
               "mooring's, made the fresh hours' false alarms)")
    seed: int = param(0, unit="", lo=0, hi=2**32 - 1,
                      doc="seed of the radar preview's error and of the instruments' noise",
                      source="bit-reproducible runs")

    def __post_init__(self):
        validate(self)

    def _check_relations(self):
        """The settings only the wind-estimating observer has (:func:`validate` calls it)."""
        if self.rotor_speed_lowpass_hz and self.kind != "cusum":
            raise InputError("rotor_speed_lowpass_hz", self.rotor_speed_lowpass_hz,
                             "0 for the paper's detector (its observer models no filter)")
        if self.statistic != "all" and (self.kind != "cusum"
                                        or not set(self.outputs) - {"rotor_speed"}):
            raise InputError("statistic", self.statistic,
                             "'all' for the paper's detector or an observer of the rotor speed alone")

    @property
    def statistic_outputs(self) -> tuple[str, ...] | None:
        """The outputs of the CUSUM's residual (None: all the measured ones)."""
        if self.statistic == "all":
            return None
        return tuple(o for o in self.outputs if o != "rotor_speed")
