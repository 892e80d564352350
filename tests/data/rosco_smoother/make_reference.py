"""Make ``smoother_reference.csv``: ROSCO's own set-point smoother (its compiled controller,
``libdiscon.so`` of the ``rosco`` 2.10.6 wheel) on a wind ramp across rated, for
``tests/test_import_openfast_controller.py::test_setpoint_smoother_against_roscos_compiled_controller``.

fowtfd's plant (the imported IEA 15 MW / VolturnUS-S, set-point smoother on) runs a 9 -> 13 -> 9 m/s
ramp; its rotor speed, generator torque and power, pitch and wind are handed, step by step, to
ROSCO's ``DISCON`` through the Bladed swap array (open loop: ROSCO's commands are not fed back;
ROSCO takes its own previous pitch command as the measured pitch).  ROSCO's ``.dbg2`` log (its local
variables) gives the columns of the CSV.  The DISCON.IN is the deck's with ``LoggingLevel = 2``,
``Ext_Interface = 0`` (the plain swap array), ``WE_Mode = 0`` (no Cp table needed) and
``F_VSRefSpdCornerFreq = 0.20944`` added (2.10 requires it; the value of ROSCO 2.10's own example
deck); none of these enter the smoother.

Run (not at test time; needs the wheel, whose dependencies, WISDEM among them, are not fowtfd's):

    pip download --no-deps rosco==2.10.6 -d /tmp/w && unzip -q /tmp/w/rosco-*.whl -d /tmp/w/x
    D=tests/data/iea15mw/OpenFAST/IEA-15-240-RWT-UMaineSemi
    PYTHONPATH=. python tests/data/rosco_smoother/make_reference.py \\
        /tmp/w/x/rosco/lib/libdiscon.so DIR/fowtfd.toml $D/IEA-15-240-RWT-UMaineSemi_DISCON.IN
"""

from __future__ import annotations

import ctypes
import re
import sys
import tempfile
from pathlib import Path

import numpy as np

from fowtfd.config import load_config
from fowtfd.models.simulate import Plant
from fowtfd.models.steady import steady_state

COLUMNS = ("Time", "BlPitchCMeas", "PC_MinPit", "VS_LastGenPwr", "GenSpeed", "SS_DelOmegaF")
DURATION_S, KEEP_S = 200.0, 150.0


def wind_ramp(t):
    """9 m/s, up to 13 m/s over 20 s from t = 10 s, down again over 20 s from t = 110 s."""
    return 9.0 + 4.0 * (np.clip((t - 10) / 20, 0, 1) - np.clip((t - 110) / 20, 0, 1))


def _discon_in(deck_discon: Path, out: Path) -> None:
    text = deck_discon.read_text()
    for key, value in (("LoggingLevel", "2"), ("Ext_Interface", "0"), ("WE_Mode", "0")):
        text, n = re.subn(rf"^\S+(\s+! {key}\b)", rf"{value}\1", text, count=1, flags=re.M)
        assert n == 1, key
    text = re.sub(r"^(.*! F_FlpCornerFreq.*)$", r"\1\n0.20944             ! F_VSRefSpdCornerFreq",
                  text, count=1, flags=re.M)
    out.write_text(text)


def main(lib: str, config: str, deck_discon: str) -> None:
    cfg = load_config(config)
    plant = Plant(cfg)
    dt = plant.dt
    t = np.arange(int(round(DURATION_S / dt))) * dt
    res = plant.run(wind=wind_ramp(t), duration_s=DURATION_S, hs=0.0, seed=1,
                    x0=steady_state(plant.model, 9.0).x)
    om, pitch = res.outputs["rotor_speed"], res.outputs["blade_pitch"]
    q = res.outputs["generator_torque"]
    gb, eff = cfg.drivetrain.gearbox_ratio, cfg.controller.generator_efficiency
    discon = ctypes.cdll.LoadLibrary(lib)
    with tempfile.TemporaryDirectory() as tmp:
        _discon_in(Path(deck_discon), Path(tmp) / "DISCON.IN")
        infile, outname = str(Path(tmp) / "DISCON.IN").encode(), str(Path(tmp) / "ref").encode()
        fail, msg = ctypes.c_int32(0), ctypes.create_string_buffer(1000)
        swap = np.zeros(500, np.float32)          # the Bladed swap array (1-based in its manual)
        for k in range(len(t)):
            swap[0], swap[1], swap[2] = (0 if k == 0 else 1), t[k], dt      # iStatus, time, DT
            swap[3] = swap[32] = swap[33] = pitch[k]                     # blade pitch 1, 2, 3
            swap[14] = om[k] * gb * q[k] * eff                           # electrical power
            swap[19], swap[20] = om[k] * gb, om[k]                       # generator, rotor speed
            swap[22], swap[26], swap[60] = q[k], res.wind[k], 3          # torque, hub wind, blades
            swap[48:52] = 500, len(infile), len(outname), 1000
            discon.DISCON(swap.ctypes.data_as(ctypes.POINTER(ctypes.c_float)),
                          ctypes.byref(fail), infile, outname, msg)
            if fail.value < 0:
                sys.exit(msg.value.decode(errors="replace").strip())
        lines = (Path(tmp) / "ref.RO.dbg2").read_text().splitlines()
    names = lines[1].split()
    rows = np.array([[float(v) for v in ln.split()] for ln in lines[3:] if ln.strip()])
    cols = np.column_stack([rows[:, names.index(c)] for c in COLUMNS])
    cols = cols[cols[:, 0] <= KEEP_S + 1e-9]
    out = Path(__file__).with_name("smoother_reference.csv")
    header = (f"ROSCO 2.10.6 libdiscon.so (rosco wheel, cp311 manylinux_2_28): its .dbg2 "
              f"columns on fowtfd's plant run of the 9-13-9 m/s ramp (make_reference.py), first {KEEP_S:.0f} "
              f"s\n" + ",".join(COLUMNS))
    np.savetxt(out, cols, delimiter=",", header=header, fmt="%.7g")
    print(out, cols.shape)


if __name__ == "__main__":
    main(*sys.argv[1:4])
