"""ROSCO's compiled controller (``libdiscon.so``) driven off-line by a recorded run: the logged
rotor speed, blade pitch, generator torque and power and hub wind handed, step by step, to its
``DISCON`` through the Bladed swap array, and its debug log (``.RO.dbg``, e.g. the wind-speed
estimator's ``WE_Vw``) read back (issue 30 item 5; docs/tune.md, "The wind-speed estimate").

Open loop: ROSCO's commands are not fed back; it is told the logged pitch as the measured one, as
``tests/data/rosco_smoother/make_reference.py`` does.  ROSCO refuses a second instance in one
process ("This ROSCO dynamic library has already been loaded", see ``tests/test_tune.py``), so
every drive runs in a child process (``python -m fowtfd.control.rosco_offline``).

The swap array's entries (0-based here, 1-based in the Bladed manual, "External controller
interface", and ROSCO's ``ReadSetParameters.f90`` ``ReadAvrSWAP``): 0 status, 1 time [s], 2 step
[s], 3/32/33 blade pitch 1-3 [rad], 14 electrical power [W], 19 generator speed [rad/s], 20 rotor
speed [rad/s], 22 generator torque [N m], 26 hub wind [m/s], 48-51 the array's and the strings'
lengths, 60 number of blades.
"""

from __future__ import annotations

import math
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from ..errors import InputError
from .discon_export import replace_value

__all__ = ["drive_rosco", "read_rosco_dbg", "rosco_input_file"]

#: what ROSCO reads from the swap array, by the names of :func:`drive_rosco`
SIGNALS = ("blade_pitch", "rotor_speed", "generator_speed", "generator_torque", "power", "wind")


def rosco_input_file(src: str | Path, dst: str | Path, *, perf_file: str | Path | None = None,
                     **changes: str) -> Path:
    """A copy of the ``DISCON.IN`` ``src`` for an off-line drive: ``LoggingLevel = 1`` (the
    ``.RO.dbg`` with the estimator's columns), ``Ext_Interface = 0`` (the plain swap array),
    ``PerfFileName`` the absolute ``perf_file`` (the Cp table ``WE_Mode = 2`` reads; default: the
    file's own, made absolute against ``src``'s folder, as ROSCO resolves it); ``changes`` replace
    more keys' values."""
    src, dst = Path(src), Path(dst)
    text = src.read_text()
    if perf_file is None:
        m = re.search(r'^\s*"([^"]+)"\s+! PerfFileName', text, flags=re.MULTILINE)
        if m is None:
            raise InputError("DISCON.IN", str(src), "a file with a PerfFileName line")
        perf_file = (src.parent / m.group(1)).resolve()
    if not Path(perf_file).is_file():
        raise InputError("perf_file", str(perf_file), "ROSCO's Cp/Ct/Cq table (an existing file)")
    changes = {"LoggingLevel": "1", "Ext_Interface": "0", **changes,
               "PerfFileName": f'"{Path(perf_file).resolve()}"'}
    for key, value in changes.items():
        text = replace_value(text, key, value, str(src))
    dst.write_text(text)
    return dst


def read_rosco_dbg(path: str | Path, columns=None) -> dict[str, np.ndarray]:
    """The columns of a ROSCO ``.RO.dbg`` / ``.dbg2`` log (line 1 a title, line 2 the names,
    line 3 the units, then one row per call); ``columns`` None: all.  Units as ROSCO writes
    them (``Time`` s, ``WE_Vw`` m/s)."""
    path = Path(path)
    with open(path) as f:
        f.readline()
        names = f.readline().split()
    want = names if columns is None else list(columns)
    missing = [c for c in want if c not in names]
    if missing:
        raise InputError("ROSCO debug log", str(path), f"columns {missing} (it has {names})")
    idx = [names.index(c) for c in want]
    data = np.loadtxt(path, skiprows=3, usecols=idx, ndmin=2)
    return {c: data[:, j] for j, c in enumerate(want)}


def drive_rosco(lib: str | Path, discon: str | Path, *, time: np.ndarray, signals: dict,
                dt: float | None = None, perf_file: str | Path | None = None,
                columns=("Time", "WE_Vw"), changes: dict | None = None,
                pitch_floor_rad: float = 1e-6,
                timeout_s: float = 3600.0) -> dict[str, np.ndarray]:
    """ROSCO's ``DISCON`` (the library ``lib``) on a copy of the ``DISCON.IN`` ``discon``,
    stepped at ``dt`` (default the log's step) over ``time`` [s], told ``signals`` (SI:
    ``blade_pitch`` rad, ``rotor_speed``, ``generator_speed`` rad/s, ``generator_torque`` N m,
    ``power`` W, ``wind`` m/s; each (N,), interpolated linearly onto the steps).  Returns
    ``columns`` of its ``.RO.dbg``.

    ROSCO 2.10 takes its own previous pitch command as the measured pitch after the first call
    (``ReadAvrSWAP``: "usually feedback back the previous pitch command helps for numerical
    stability") and its own last torque command as the torque its estimator sees
    (``VS_LastGenTrq``); open loop those would be ROSCO's, not the log's.  So the copy runs
    ROSCO's open-loop mode (``OL_Mode = 1``): its pitch command at each step is the logged pitch
    one step later (what it reads as measured at the next call, as in the loop), its torque
    command the logged torque, ``PA_Mode = 0`` (its actuator model off: the log's pitch is the
    actuator's output).  Everything else (the estimator's tables, filters, gains) is the file's,
    but for ``changes`` (more keys replaced, as :func:`rosco_input_file`).

    A logged pitch below ``pitch_floor_rad`` is raised to it: in the loop ROSCO's own commands,
    which it reads as the measured pitch, approach its fine pitch (0) from above (down to
    7.9e-7 rad on the reference run h12_s4), and a log's resolution rounds them to exactly 0
    (OpenFAST's ``.outb`` stores int16 steps, 3.2e-6 rad on that run's pitch); fed a pitch of
    exactly 0 ROSCO 2.10.6's estimator stopped following the wind (h12_s4 at 721.6 s: off-line
    and in-loop 0.26 m/s apart after it, 0.017 m/s with the floor; measured,
    docs/tune.md).  1e-6 rad is below any log's step; ``0`` turns it off.

    Raises :class:`InputError` for a missing library or signal and ROSCO's own failure message.
    """
    lib, discon = Path(lib), Path(discon)
    if not lib.is_file():
        raise InputError("ROSCO library", str(lib), "ROSCO's compiled libdiscon.so (an existing "
                         "file; pip download --no-deps rosco==2.10.6)")
    t = np.asarray(time, float)
    if t.ndim != 1 or t.size < 2 or np.any(np.diff(t) <= 0):
        raise InputError("time", f"shape {t.shape}", "increasing times, at least two")
    step = float(np.median(np.diff(t))) if dt is None else float(dt)
    if not (0 < step <= 1.0):
        raise InputError("dt", step, "in (0, 1] s")
    missing = [k for k in SIGNALS if k not in signals]
    if missing:
        raise InputError("signals", sorted(signals), f"every one of {SIGNALS} (missing {missing})")
    tk = t[0] + np.arange(int(np.floor((t[-1] - t[0]) / step + 1e-9)) + 1) * step
    if not (pitch_floor_rad >= 0 and math.isfinite(pitch_floor_rad)):
        raise InputError("pitch_floor_rad", pitch_floor_rad, "a finite value >= 0 rad")
    signals = {**signals, "blade_pitch": np.maximum(np.asarray(signals["blade_pitch"], float),
                                                    pitch_floor_rad)}
    u = np.column_stack([np.interp(tk, t, np.asarray(signals[k], float)) for k in SIGNALS])
    # the open-loop table on the log's own samples (ROSCO interpolates it linearly, and its
    # look-up scans the table at every call: a table per step would cost twice as much)
    pitch = np.asarray(signals["blade_pitch"], float)
    pitch_next = np.interp(t + step, t, pitch)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        ol = tmp / "open_loop.dat"
        np.savetxt(ol, np.column_stack([t, np.asarray(signals["generator_torque"], float),
                                            pitch_next, pitch_next, pitch_next]),
                   fmt="%.9e", comments="!", header="Time GenTq BldPitch1 BldPitch2 BldPitch3\n"
                   "(s) (N m) (rad) (rad) (rad)")
        infile = rosco_input_file(discon, tmp / "DISCON.IN", perf_file=perf_file, PA_Mode="0",
                                  OL_Mode="1", OL_Filename=f'"{ol}"', Ind_Breakpoint="1",
                                  Ind_GenTq="2", Ind_BldPitch="3 4 5", **(changes or {}))
        np.save(tmp / "u.npy", np.column_stack([tk, u]))
        r = subprocess.run([sys.executable, "-m", "fowtfd.control.rosco_offline", str(lib),
                            str(infile), str(tmp / "u.npy"), str(tmp / "run"), repr(step)],
                           capture_output=True, text=True, timeout=timeout_s, check=False)
        if r.returncode != 0:
            raise InputError("ROSCO off-line drive", str(discon),
                             f"a run ROSCO accepts; it said: {(r.stderr or r.stdout)[-800:]}")
        return read_rosco_dbg(tmp / "run.RO.dbg", columns)


def _worker(lib: str, infile: str, inputs: str, outname: str, step: str) -> None:
    """The child process: load the library, step it over the saved inputs."""
    import ctypes

    u = np.load(inputs)
    dt = float(step)
    discon = ctypes.cdll.LoadLibrary(lib)
    name, out = infile.encode(), outname.encode()
    fail, msg = ctypes.c_int32(0), ctypes.create_string_buffer(1000)
    swap = np.zeros(500, np.float32)
    for k, (t, pitch, omega, omega_g, torque, power, wind) in enumerate(u):
        swap[0], swap[1], swap[2] = (0 if k == 0 else 1), t, dt       # status, time, step
        swap[3] = swap[32] = swap[33] = pitch
        swap[14], swap[19], swap[20] = power, omega_g, omega
        swap[22], swap[26], swap[60] = torque, wind, 3
        swap[27] = 1                              # Ptch_Cntrl: individual (open-loop pitch)
        swap[48:52] = 500, len(name), len(out), 1000
        discon.DISCON(swap.ctypes.data_as(ctypes.POINTER(ctypes.c_float)), ctypes.byref(fail),
                      name, out, msg)
        if fail.value < 0:
            sys.exit(f"t = {t:.3f} s: " + msg.value.decode(errors="replace").strip())
    swap[0] = -1                                  # the last call: ROSCO closes its files
    discon.DISCON(swap.ctypes.data_as(ctypes.POINTER(ctypes.c_float)), ctypes.byref(fail),
                  name, out, msg)


if __name__ == "__main__":
    _worker(*sys.argv[1:6])
