"""Which part of OpenFAST's model makes a difference fowtfd's plant does not (issue 26: "where a
target is missed, find which part of the model causes it by switching that part off in
OpenFAST, and measure each part's share").

The attribution runs of ``benchmarks/openfast/reference_runs.py`` (split "attribution") repeat a
reference case with one part of OpenFAST's model switched off, everything else, the wind and the
waves included, the same: ``st16_<tag>`` the steady 16 m/s case, ``h16_s1_<tag>`` the turbulent
one.  For a quantity ``q`` with OpenFAST's value ``of`` (the full model), ``of_off`` (the part
off) and fowtfd's ``fw``, the part's share of the difference is

.. math::  \\text{share} = (of - of_{off}) / (of - fw),

1 when switching the part off brings OpenFAST to fowtfd, 0 when it changes nothing, negative when
it moves OpenFAST away.  The parts (:data:`PARTS`): ElastoDyn's tower and blade flexibility (the
four tower and three blade DOFs off, fowtfd's turbine being rigid), each alone, and ROSCO's
pitch actuator filter (``PA_Mode`` 0; fowtfd commands the pitch directly).
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import h5py
import numpy as np

from .openfast_decay import STEADY_CHANNELS, openfast_steady

__all__ = ["PARTS", "MODELLED", "attribution", "variants_present"]

#: tag -> the part of OpenFAST's model that the variant switches off
PARTS = {"rigid": "tower and blade flexibility (ElastoDyn TwFADOF1-2, TwSSDOF1-2, FlapDOF1-2, "
                  "EdgeDOF False)",
         "notower": "tower flexibility (TwFADOF1-2, TwSSDOF1-2 False)",
         "noblade": "blade flexibility (FlapDOF1-2, EdgeDOF False)",
         "pa0": "ROSCO's second-order pitch actuator (DISCON.IN PA_Mode 0)",
         "notwraero": "AeroDyn's tower drag (TwrAero False)",
         "noshear": "the wind's shear (InflowWind PLexp 0: the rotor's tilt moment, the tower's "
                    "drag profile)",
         "dbemt0": "AeroDyn's dynamic inflow (DBEMT_Mod 0)"}
#: the parts fowtfd models too: the configuration without them, for a like-for-like check (the
#: part's effect in fowtfd against its effect in OpenFAST); ``None`` when ``cfg`` has not the part
MODELLED = {
    "notwraero": lambda cfg: None if not cfg.platform.tower_drag_elevation_m else _replace(
        cfg, "platform", tower_drag_elevation_m=(), tower_drag_diameter_m=(),
        tower_drag_coefficient=()),
    "noshear": lambda cfg: None if not cfg.platform.tower_drag_elevation_m else _replace(
        cfg, "inflow", shear_exponent=0.0),
    "pa0": lambda cfg: None if cfg.controller.pitch_actuator == "none" else _replace(
        cfg, "controller", pitch_actuator="none"),
}


def _replace(cfg, section: str, **changes):
    return dataclasses.replace(cfg, **{section: dataclasses.replace(getattr(cfg, section),
                                                                    **changes)})
#: the turbulent statistics compared: OpenFAST channel -> (fowtfd quantity, factor to its unit)
TURBULENT = {"PtfmSurge": ("surge", 1.0), "PtfmPitch": ("pitch", 1.0),
             "RotSpeed": ("rotor_speed", 1.0), "BldPitch1": ("blade_pitch", 1.0)}


def _share(of: float, off: float, fw: float) -> float | None:
    gap = of - fw
    return None if abs(gap) < 1e-12 else (of - off) / gap


def _like_for_like(row: dict, fw_off: float | None) -> None:
    """Add fowtfd's value with the part off and the ratio of the part's effects,
    ``(fw - fw_off) / (of - of_off)`` (1: fowtfd's part does what OpenFAST's does)."""
    if fw_off is None:
        return
    d_of = row["openfast"] - row["openfast_part_off"]
    row["fowtfd_part_off"] = fw_off
    row["effect_ratio"] = None if abs(d_of) < 1e-12 else (row["fowtfd"] - fw_off) / d_of


def _steady(data: Path, base: dict, fowtfd_off: dict) -> dict:
    """Per part, the steady means of ``st16_<tag>`` beside ``base`` (the study's st16
    comparison, whose fowtfd run stands for every variant: the same wind, still water);
    ``fowtfd_off[tag]``: fowtfd's steady comparison with the part off (a modelled part)."""
    out = {}
    for tag in PARTS:
        p = data / f"st16_{tag}.h5"
        if not p.is_file():
            continue
        _, of = openfast_steady(p)
        rows = {}
        for q, v in base["rows"].items():
            off = float(np.mean(of[STEADY_CHANNELS[q]])) * (1e-3 if q == "fairlead_tension_1"
                                                            else 1.0)
            rows[q] = {"unit": v["unit"], "openfast": v["openfast"], "openfast_part_off": off,
                       "fowtfd": v["fowtfd"], "share": _share(v["openfast"], off, v["fowtfd"])}
            mine = fowtfd_off.get(tag)
            _like_for_like(rows[q], None if mine is None else mine["rows"][q]["fowtfd"])
        out[tag] = {"part": PARTS[tag], "case": f"st16_{tag}", "rows": rows,
                    "modelled_by_fowtfd": tag in fowtfd_off}
    return out


def _std_after(path: Path, skip_s: float) -> dict:
    with h5py.File(path, "r") as f:
        t = f["time"][:]
        k = t >= skip_s
        return {c: float(np.std(f["channels"][c][:].astype(float)[k])) for c in TURBULENT}


def _turbulent(data: Path, rows: list, skip_s: float, fowtfd_off: dict) -> dict:
    base = next((r for r in rows if r["case"] == "h16_s1"), None)
    if base is None:
        return {}
    full = _std_after(data / "h16_s1.h5", skip_s)
    out = {}
    for tag in PARTS:
        p = data / f"h16_s1_{tag}.h5"
        if not p.is_file():
            continue
        with h5py.File(p, "r") as f:
            case = json.loads(f.attrs["case"])
        off = _std_after(p, skip_s)
        res = {}
        for ch, (q, k) in TURBULENT.items():
            fw = base["stats"][q]["fowtfd"]["std"]
            res[q] = {"unit": base["stats"][q]["unit"], "openfast": full[ch] * k,
                      "openfast_part_off": off[ch] * k, "fowtfd": fw,
                      "share": _share(full[ch] * k, off[ch] * k, fw)}
            mine = fowtfd_off.get(tag)
            _like_for_like(res[q], None if mine is None else mine["stats"][q]["fowtfd"]["std"])
        out[tag] = {"part": PARTS[tag], "case": case["name"], "std": res,
                    "modelled_by_fowtfd": tag in fowtfd_off}
    return out


def variants_present(data_dir) -> dict:
    """``{"steady": tags, "turbulent": tags}`` of the attribution runs in ``data_dir``."""
    data = Path(data_dir)
    return {"steady": [t for t in PARTS if (data / f"st16_{t}.h5").is_file()],
            "turbulent": [t for t in PARTS if (data / f"h16_s1_{t}.h5").is_file()]}


def attribution(steady_st16: dict | None, data_dir, rows: list, skip_s: float,
                fowtfd_off: dict | None = None) -> dict | None:
    """The attribution runs in ``data_dir`` against the full-model cases (module docstring):
    ``steady`` per part the steady means (``st16_<tag>`` against ``steady_st16``, the study's
    :func:`.openfast_decay.steady_comparison` of st16), ``turbulent`` per part the std after
    ``skip_s`` (``h16_s1`` against ``h16_s1_<tag>``, fowtfd's from ``rows``, the study's
    compared cases); None when there are none.  ``fowtfd_off``: ``{"steady": {tag: steady
    comparison}, "turbulent": {tag: case row}}`` of fowtfd's plant with a part it models
    (:data:`MODELLED`) off, for the like-for-like ``effect_ratio``."""
    data = Path(data_dir)
    off = fowtfd_off or {}
    steady = _steady(data, steady_st16, off.get("steady", {})) if steady_st16 else {}
    turbulent = _turbulent(data, rows, skip_s, off.get("turbulent", {}))
    if not steady and not turbulent:
        return None
    return {"steady": steady, "turbulent": turbulent,
            "share": "(OpenFAST - OpenFAST with the part off) / (OpenFAST - fowtfd)",
            "effect_ratio": "(fowtfd - fowtfd with the part off) / (OpenFAST - OpenFAST with "
                            "the part off), for the parts fowtfd models"}


def _fmt(v) -> str:
    return "-" if v is None or not math.isfinite(v) else f"{v:+.2f}"


def attribution_markdown(a: dict | None) -> list[str]:
    """The attribution's tables (Markdown lines)."""
    if not a:
        return []
    lines = ["", "## Which part of OpenFAST's model makes the difference", "",
             f"Share of the difference: {a['share']}.", ""]
    for kind, key in (("steady", "rows"), ("turbulent", "std")):
        if not a[kind]:
            continue
        what = "steady 16 m/s means" if kind == "steady" else "std in turbulence (h16_s1)"
        lines += [f"{what}:", "", "| part off | quantity | OpenFAST | OpenFAST, part off | "
                  "fowtfd | share | fowtfd, part off | effect ratio |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- |"]
        for tag, v in a[kind].items():
            for q, r in v[key].items():
                off = r.get("fowtfd_part_off")
                lines.append(f"| {tag} | {q} [{r['unit']}] | {r['openfast']:.4g} | "
                             f"{r['openfast_part_off']:.4g} | {r['fowtfd']:.4g} | "
                             f"{_fmt(r['share'])} | {'-' if off is None else f'{off:.4g}'} | "
                             f"{_fmt(r.get('effect_ratio'))} |")
        lines.append("")
    return lines
