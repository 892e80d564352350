"""What ``tests/test_cli_contract.py`` and ``tests/data/make_cli_inventory.py`` share: the library
functions a command line ends in, replaced by recorders, and the plain (JSON) form of the
arguments they receive.

A command line is run through ``main`` with the library functions of :data:`PATCHES` replaced:
each records its arguments and, for ``stop``, raises :class:`Stop` (nothing is computed).  The
inventory holds what the pre-refactor CLI recorded; the contract test records the new CLI and
compares.  Paths under the working directory are written ``{CWD}``.
"""

from __future__ import annotations

import contextlib
import dataclasses
import enum
import hashlib
import importlib
import io
import json
import os
from pathlib import Path
from types import SimpleNamespace

import numpy as np

import fowtfd
from fowtfd.studies import settings as study_settings
from fowtfd.studies.settings import StudySettings

#: the fowtfd package's directory (``{PKG}`` in a case's command line)
PKG = str(Path(fowtfd.__file__).parent)

#: The input files a case may name, created (empty) in the working directory.
FILES = ("cfg.toml", "ident.h5", "box.bts", "design.toml", "MODEL.fst", "db.h5")

#: target -> how it is replaced: "stop" (record, raise Stop), "dict" (record, return {}),
#: "method" (a method: record without self, raise Stop), "plant" (a fake plant class),
#: "field" (record, return a sentinel wind field), "design" (record, return a fake design).
PATCHES = {
    "fowtfd.studies.paper:run_paper_study": "stop",
    "fowtfd.studies.turbulence:run_turbulence_study": "stop",
    "fowtfd.studies.turbulence_baseline:run_turbulence_baseline": "stop",
    "fowtfd.studies.isolation:run_isolation_study": "stop",
    "fowtfd.studies.mooring_report:run_mooring_report": "dict",
    "fowtfd.studies.rotor_report:run_rotor_report": "dict",
    "fowtfd.studies.hydro_convergence:run_convergence": "stop",
    "fowtfd.studies.openfast:run_openfast_comparison": "stop",
    "fowtfd.studies.site:run_site_study": "stop",
    "fowtfd.models.rotor:operating_points": "stop",
    "fowtfd.models.mooring:MooringSystem.evaluate": "method",
    "fowtfd.models.rotor:compute_tables": "stop",
    "fowtfd.models.hydro.bem:compute_database": "stop",
    "fowtfd.models.hydro:HydroDatabase.from_hdf5": "stop",
    "fowtfd.models.platform:platform_report": "stop",
    "fowtfd.identify:identify": "stop",
    "fowtfd.models.simulate:Plant": "plant",
    "fowtfd.models.simulate_moordyn:MoorDynPlant": "plant",
    "fowtfd.models.inflow.wind:run_wind": "field",
    "fowtfd.linearize:linearize": "stop",
    "fowtfd.linearize:sweep": "stop",
    "fowtfd.fd.isolability:fault_model": "stop",
    "fowtfd.studies.campaign:load_design": "design",
    "fowtfd.studies.campaign:run_campaign": "stop",
    "fowtfd.studies.campaign:write_report": "stop",
    "fowtfd.importers.openfast:import_openfast": "stop",
}

#: command (its first one or two words) -> the targets replaced while it runs
COMMAND_PATCHES = {
    "mooring": ["fowtfd.models.mooring:MooringSystem.evaluate"],
    "study": ["fowtfd.studies.paper:run_paper_study",
              "fowtfd.studies.turbulence:run_turbulence_study",
              "fowtfd.studies.turbulence_baseline:run_turbulence_baseline",
              "fowtfd.studies.isolation:run_isolation_study",
              "fowtfd.studies.mooring_report:run_mooring_report",
              "fowtfd.studies.rotor_report:run_rotor_report",
              "fowtfd.studies.hydro_convergence:run_convergence",
              "fowtfd.studies.openfast:run_openfast_comparison",
              "fowtfd.studies.site:run_site_study"],
    "operating-point": ["fowtfd.models.rotor:operating_points"],
    "rotor tables": ["fowtfd.models.rotor:compute_tables"],
    "hydro compute": ["fowtfd.models.hydro.bem:compute_database"],
    "hydro info": ["fowtfd.models.hydro:HydroDatabase.from_hdf5"],
    "hydro convergence": ["fowtfd.studies.hydro_convergence:run_convergence"],
    "platform": ["fowtfd.models.platform:platform_report"],
    "identify": ["fowtfd.identify:identify"],
    "simulate": ["fowtfd.models.simulate:Plant", "fowtfd.models.simulate_moordyn:MoorDynPlant",
                 "fowtfd.models.inflow.wind:run_wind"],
    "linearize": ["fowtfd.linearize:linearize"],
    "sweep": ["fowtfd.linearize:sweep"],
    "codegen": ["fowtfd.linearize:linearize"],
    "isolability": ["fowtfd.fd.isolability:fault_model"],
    "campaign run": ["fowtfd.studies.campaign:load_design",
                     "fowtfd.studies.campaign:run_campaign"],
    "campaign report": ["fowtfd.studies.campaign:write_report"],
    "import openfast": ["fowtfd.importers.openfast:import_openfast"],
    "config": [],
}


class Stop(BaseException):
    """Raised by a recorder: the command line reached the library, nothing is computed (a
    BaseException, as KeyboardInterrupt, so that no ``except Exception`` of the CLI takes it)."""


class _Field:
    """The sentinel wind field a replaced ``run_wind`` returns."""


#: configuration fields added after the inventory was written (issue 30's explicit pitch-gain
#: schedule); a configuration holding them at their empty default hashes as it did before
CONFIG_FIELDS_ADDED = {"controller": ("pitch_schedule_deg", "pitch_kp_s", "pitch_ki"),
                       "platform": ("tower_drag_elevation_m", "tower_drag_diameter_m",
                                    "tower_drag_coefficient")}
#: fields and sections added since with a default that changes nothing: the nacelle accelerometer
#: (read only from a flexible tower) and the rigid tower's [tower] (issue 27)
CONFIG_DEFAULTS_ADDED = {"sensors": {"accelerometer_std_m_s2": 0.01,
                                     "accelerometer_sample_s": 0.1},
                         # issue 26's parts of an imported deck, off by default: ROSCO's pitch
                         # actuator, the shear's tilt moment, the coned blades' mass, tower drag
                         "controller": {"pitch_actuator": "none",
                                        "pitch_actuator_corner_rad_s": 1.5708,
                                        "pitch_actuator_damping": 0.707,
                                        # issue 30: ROSCO's Fl_Mode 1 beside 2 (2 as before)
                                        "floating_feedback_signal": "rotational"},
                         "rotor": {"shear_tilt_moment": False},
                         # issue 28: the excitation model at the sea's heading, off
                         "linearize": {"excitation_heading": "database"},
                         "platform": {"rotor_cog_with_cone": False}}
CONFIG_SECTIONS_ADDED = ("tower", "blades", "sea",   # the sea: long-crested, heading 0, no swell
                         "yaw")                       # issue 28: wind along +x, nacelle 0


def plain(v, cwd: str):
    """A JSON form of ``v`` that tells a tuple from a list and a Path from a str; the working
    directory is written ``{CWD}`` and the fowtfd package's directory ``{PKG}``."""
    if v is None or isinstance(v, (bool, int, float)):
        return v
    if isinstance(v, str):
        return v.replace(PKG, "{PKG}").replace(cwd, "{CWD}")
    if isinstance(v, Path):
        return {"Path": plain(str(v), cwd)}
    if isinstance(v, enum.Enum):
        return {"enum": str(v.value)}
    if isinstance(v, tuple):
        return {"tuple": [plain(x, cwd) for x in v]}
    if isinstance(v, list):
        return [plain(x, cwd) for x in v]
    if isinstance(v, dict):
        return {str(k): plain(x, cwd) for k, x in v.items()}
    if isinstance(v, range):
        return {"range": [v.start, v.stop, v.step]}
    if isinstance(v, np.ndarray):
        return {"ndarray": plain(v.tolist(), cwd), "dtype": str(v.dtype)}
    if isinstance(v, np.generic):
        return {"numpy": v.item()}
    if isinstance(v, _Field):
        return "<wind field>"
    if type(v).__name__ == "Config":
        d = v.to_dict()
        for sec, names in CONFIG_FIELDS_ADDED.items():  # at their (empty) defaults: as before
            for name in names:
                if d.get(sec, {}).get(name) in ((), []):
                    d[sec].pop(name)
        for sec, fields in CONFIG_DEFAULTS_ADDED.items():
            for name, value in fields.items():
                if d.get(sec, {}).get(name) == value:
                    d[sec].pop(name)
        for sec in CONFIG_SECTIONS_ADDED:               # rigid (the default): as before
            if sec in d and dataclasses.asdict(type(getattr(v, sec))()) == d[sec]:
                d.pop(sec)
        text = json.dumps(plain(d, cwd), sort_keys=True)
        return {"Config": hashlib.sha256(text.encode()).hexdigest()[:16]}
    if dataclasses.is_dataclass(v) and not isinstance(v, type):
        text = json.dumps(plain({f.name: getattr(v, f.name) for f in dataclasses.fields(v)},
                                cwd), sort_keys=True)
        if len(text) > 2000 and not isinstance(v, StudySettings):     # settings: in full
            return {type(v).__name__: hashlib.sha256(text.encode()).hexdigest()[:16]}
        return {type(v).__name__: json.loads(text)}
    if callable(v):
        return "<callable>"
    return {"type": type(v).__name__}


def _resolve(target: str):
    mod, attr = target.split(":")
    obj = importlib.import_module(mod)
    *owners, name = attr.split(".")
    for o in owners:
        obj = getattr(obj, o)
    return obj, name


def _recorder(target: str, kind: str, calls: list, cwd: str):
    def rec(name, args, kwargs):
        calls.append({"target": name, "args": plain(tuple(args), cwd),
                      "kwargs": plain(dict(sorted(kwargs.items())), cwd)})

    if kind == "plant":
        class FakePlant:
            compile_seconds, compiled_now, dt = 0.0, False, 0.1

            def __init__(self, *args, **kwargs):
                rec(target, args, kwargs)

            def run(self, *args, **kwargs):
                rec(target + ".run", args, kwargs)
                raise Stop
        return FakePlant

    def fake(*args, **kwargs):
        rec(target, args[1:] if kind == "method" else args, kwargs)
        if kind == "dict":
            return {}
        if kind == "field":
            return _Field()
        if kind == "design":
            return SimpleNamespace(name="d", design_hash="h", tasks=[], duplicates=0,
                                   calibrations=[], config_hashes={})
        raise Stop
    return fake


def command_key(argv: list[str]) -> str:
    """The key of :data:`COMMAND_PATCHES` of a command line."""
    words = [a for a in argv if not a.startswith("-")]
    two = " ".join(words[:2])
    return two if two in COMMAND_PATCHES else words[0]


@contextlib.contextmanager
def patched(targets, calls: list, cwd: str):
    """Replace ``targets`` by recorders appending to ``calls`` (restored on exit)."""
    saved = []
    try:
        for t in targets:
            owner, name = _resolve(t)
            saved.append((owner, name, owner.__dict__[name]))
            setattr(owner, name, _recorder(t, PATCHES[t], calls, cwd))
        yield
    finally:
        for owner, name, old in reversed(saved):
            setattr(owner, name, old)


def record(main, argv: list[str], cwd: str) -> dict:
    """Run ``main(argv)`` with the command's library functions replaced; the calls and outcome."""
    calls: list = []
    out, err = io.StringIO(), io.StringIO()
    with patched(COMMAND_PATCHES[command_key(argv)], calls, cwd), \
            contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            outcome = f"exit {main(list(argv))}"
        except Stop:
            outcome = "stop"
        except SystemExit as exc:
            outcome = f"SystemExit {exc.code}"
        except Exception as exc:                    # noqa: BLE001 - recorded, compared
            outcome = f"exception {type(exc).__name__}"
    return {"calls": calls, "outcome": outcome}


def make_files(cwd: str | os.PathLike) -> None:
    """The (empty) input files of :data:`FILES` in ``cwd``."""
    for name in FILES:
        Path(cwd, name).write_text("")


def expand(argv: list[str]) -> list[str]:
    """A case's command line with ``{PKG}`` replaced by the package's directory."""
    return [a.replace("{PKG}", PKG) for a in argv]


#: the study functions -> their settings class
STUDY_SETTINGS = {
    "fowtfd.studies.paper:run_paper_study": "PaperSettings",
    "fowtfd.studies.turbulence:run_turbulence_study": "TurbulenceSettings",
    "fowtfd.studies.turbulence_baseline:run_turbulence_baseline": "TurbulenceBaselineSettings",
    "fowtfd.studies.isolation:run_isolation_study": "IsolationSettings",
    "fowtfd.studies.site:run_site_study": "SiteSettings",
}


def settings_form(call: dict) -> dict:
    """A recorded study call with its settings in full: ``run_*(cfg, out, **kwargs)`` (the CLI
    before) and ``run_*(cfg, out, settings=XSettings(...))`` (now) both as the plain fields of
    the settings the study resolves (``XSettings.resolve``: the defaults, then the keywords),
    a field declared ``tuple`` as a tuple (the CLI before passed some lists, which the study
    only iterates; the CLI now makes them tuples).  Any other call is returned as it is."""
    name = STUDY_SETTINGS.get(call["target"])
    if name is None:
        return call
    cls = getattr(study_settings, name)
    kwargs = dict(call["kwargs"])
    if "settings" in kwargs:
        given = kwargs.pop("settings")
        assert set(given) == {name} and isinstance(given[name], dict), given
        fields = dict(given[name])
    else:
        fields = {f.name: plain(f.default, "\0") for f in dataclasses.fields(cls)}
    fields.update(kwargs)
    for f in dataclasses.fields(cls):
        if f.type == "tuple" and isinstance(fields.get(f.name), list):
            fields[f.name] = {"tuple": fields[f.name]}
    return {"target": call["target"], "args": call["args"], "settings": {name: fields}}
