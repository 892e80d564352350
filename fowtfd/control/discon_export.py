"""The tuned controller written out: a ``DISCON.IN`` ROSCO reads and fowtfd's own TOML.

* ``DISCON.IN``: the deck's file, line for line, with the values of the tuned keys replaced (the
  ``VALUE ! KEY - description`` lines ROSCO reads, ``ROSCO/src/ReadSetParameters.f90``): the pitch
  schedule ``PC_GS_n``, ``PC_GS_angles``, ``PC_GS_KP``, ``PC_GS_KI`` (``PC_GS_KD``, ``PC_GS_TF``
  zeros of the new length), the torque controller ``VS_KP``, ``VS_KI``, ``VS_Rgn2K``,
  ``VS_TSRopt``, and the floating feedback ``Fl_Mode`` (1 or 2: its signal), ``Fl_n``,
  ``Fl_Kp``, ``Fl_U``; every other line as it was (the set-point smoother, the minimum-pitch table, the filters).  Written atomically
  (:func:`fowtfd.io.atomic_path`) with a unified diff of what changed beside it.
* ``fowtfd.toml``: the configuration's file with the ``[controller]`` keys of the tuned
  controller set (the explicit pitch schedule, the torque PI and optimal gain, the floating gain
  schedule) and its relative data-file paths made absolute, so that it loads from anywhere.
"""

from __future__ import annotations

import difflib
import math
import re
from pathlib import Path

import numpy as np

from ..config import load_config
from ..config.loader import _PATH_FIELDS
from ..errors import InputError
from ..io import atomic_path

__all__ = ["discon_values", "export_discon", "export_toml", "toml_values"]

#: the DISCON.IN keys ``export_discon`` writes
DISCON_KEYS = ("PC_GS_n", "PC_GS_angles", "PC_GS_KP", "PC_GS_KI", "PC_GS_KD", "PC_GS_TF",
               "VS_Rgn2K", "VS_KP", "VS_KI", "VS_TSRopt", "Fl_Mode", "Fl_n", "Fl_Kp", "Fl_U")


def _fmt(v) -> str:
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return f"{float(v):.8g}"
    return "  ".join(_fmt(x) for x in v)


def discon_values(result) -> dict:
    """``{DISCON key: value}`` of a :class:`~fowtfd.control.tune.TuneResult` (ROSCO's signs and
    shafts)."""
    ps, td, fd = result.pitch, result.torque, result.floating
    n = len(ps.pitch_rad)
    out = {"PC_GS_n": n, "PC_GS_angles": ps.pitch_rad, "PC_GS_KP": ps.rosco_kp,
           "PC_GS_KI": ps.rosco_ki, "PC_GS_KD": np.zeros(n), "PC_GS_TF": np.zeros(n),
           "VS_Rgn2K": td.rosco_rgn2k, "VS_KP": td.vs_kp, "VS_KI": td.vs_ki,
           "VS_TSRopt": td.tsr_opt}
    if fd is not None:
        out.update({"Fl_Mode": 1 if result.design.floating_signal == "translational" else 2,
                    "Fl_n": len(fd.gain_s), "Fl_Kp": fd.fl_kp, "Fl_U": fd.wind_m_s})
    return out


def replace_value(text: str, key: str, value: str, where: str) -> str:
    """``text`` (a ROSCO DISCON.IN) with the value of its ``VALUE ! key`` line replaced by
    ``value``; an :class:`InputError` naming ``where`` and ``key`` if there is no such line."""
    pat = re.compile(rf"^(\s*)(\S.*?)(\s+!\s*{re.escape(key)}\b.*)$", re.MULTILINE)
    new, n = pat.subn(lambda m: f"{m.group(1)}{value}{m.group(3)}", text, count=1)
    if n != 1:
        raise InputError(f"{where} {key}", None, f"a DISCON.IN line 'VALUE ! {key}'",
                         "not a ROSCO DISCON.IN of a version that has the key")
    return new


def export_discon(source: str | Path, out: str | Path, result) -> dict:
    """Write ``out``, the deck's DISCON.IN with the tuned values, and ``out.diff``.

    Parameters
    ----------
    source : str or Path
        The deck's DISCON.IN.
    out : str or Path
        The tuned file (written atomically, :func:`fowtfd.io.atomic_path`).
    result : TuneResult
        The design (:func:`discon_values`).

    Returns
    -------
    dict
        ``{"file", "diff", "changed_keys"}``.

    Raises
    ------
    InputError
        A key missing from ``source`` (not a ROSCO DISCON.IN of a version that has it).
    """
    source, out = Path(source), Path(out)
    text = source.read_text()
    new = text
    vals = discon_values(result)
    for key, v in vals.items():
        new = replace_value(new, key, _fmt(v), source.name)
    diff = "".join(difflib.unified_diff(text.splitlines(True), new.splitlines(True),
                                        fromfile=str(source), tofile=str(out)))
    with atomic_path(out) as tmp:
        tmp.write_text(new)
    diff_path = out.with_name(out.name + ".diff")
    with atomic_path(diff_path) as tmp:
        tmp.write_text(diff)
    return {"file": str(out), "diff": str(diff_path), "changed_keys": list(vals)}


def toml_values(result) -> dict:
    """``{[controller] field: value}`` of the tuned controller (fowtfd's signs and shafts)."""
    ps, td, fd = result.pitch, result.torque, result.floating
    gb = td.gearbox_ratio
    out = {"pitch_schedule_deg": [math.degrees(v) for v in ps.pitch_rad],
           "pitch_kp_s": [float(v) for v in ps.kp_s], "pitch_ki": [float(v) for v in ps.ki],
           "optimal_torque_gain_Nm_s2": td.optimal_gain_lss_Nm_s2,
           "torque_pi_kp_Nm_s": abs(td.vs_kp) * gb**2, "torque_pi_ki_Nm": abs(td.vs_ki) * gb**2}
    if fd is not None:
        out["floating_feedback_signal"] = result.design.floating_signal
        out["floating_feedback_gain_s"] = [float(v) for v in fd.gain_s]
        out["floating_feedback_wind_m_s"] = ([float(v) for v in fd.wind_m_s]
                                             if len(fd.gain_s) > 1 else [])
    return out


def _toml(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml(x) for x in v) + "]"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return repr(float(v))


def _strip_keys(lines: list[str], section: str, keys) -> list[str]:
    """``lines`` without the ``key = ...`` lines of ``keys`` in ``[section]`` (and the indented
    source comment under each)."""
    out, cur, skip = [], None, False
    for ln in lines:
        s = ln.strip()
        if s.startswith("[") and s.endswith("]"):
            cur = s[1:-1].strip()
        if skip and ln.startswith((" ", "\t")) and s.startswith("#"):
            continue
        skip = cur == section and "=" in s and s.split("=", 1)[0].strip() in keys
        if not skip:
            out.append(ln)
    return out


def export_toml(config, out: str | Path, result, note: str) -> dict:
    """Write ``out``: ``config``'s TOML (the built-in default: a file of ``[controller]`` only)
    with the tuned ``[controller]`` values and absolute data-file paths; checked by loading it
    back.  ``note``: the source comment of the tuned lines."""
    vals = toml_values(result)
    src = Path(config.source) if config.source != "built-in default" else None
    lines = src.read_text().splitlines() if src is not None else []
    lines = _strip_keys(lines, "controller", set(vals))
    if src is not None:                    # relative data files, from the new place
        for sec, key in _PATH_FIELDS:
            lines = _strip_keys(lines, sec, {key})
            v = getattr(getattr(config, sec), key)
            if v:
                lines = _insert(lines, sec, [f"{key} = {_toml(str(v))}"])
    block = []
    for k, v in vals.items():
        block += [f"{k} = {_toml(v)}", f"    # {note}"]
    lines = _insert(lines, "controller", block)
    out = Path(out)
    with atomic_path(out) as tmp:
        tmp.write_text("\n".join(lines) + "\n")
    load_config(out)                       # it must load (a ConfigError otherwise)
    return {"file": str(out), "fields": list(vals)}


def _insert(lines: list[str], section: str, block: list[str]) -> list[str]:
    """``block`` after the ``[section]`` header (a new section at the end if none)."""
    for i, ln in enumerate(lines):
        if ln.strip() == f"[{section}]":
            return lines[:i + 1] + block + lines[i + 1:]
    return lines + ["", f"[{section}]"] + block
