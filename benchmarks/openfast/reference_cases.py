"""The case table of the OpenFAST reference runs (``reference_runs.py`` runs them): what each case
is (wind, seeds, duration, failure, split, deck edits), the sea state per wind and the output
channels. Kept apart from the driver so that adding a case is a change to this file only;
``reference_runs`` re-exports every name here.
"""

from __future__ import annotations

import dataclasses

import numpy as np

# Normal sea state per mean wind speed at hub height: DTU 10 MW offshore design load basis as given
# in WEIS's docs/dlc_generator.rst (metocean_conditions: wind_speed, wave_height_NSS, wave_period_NSS).
SEA_STATES = {  # U [m/s]: (Hs [m], Tp [s])
    11.0: (1.34, 6.3), 13.0: (1.58, 6.1), 15.0: (1.82, 6.2), 17.0: (2.08, 6.2),
    19.0: (2.34, 6.7), 21.0: (2.66, 7.1), 23.0: (2.98, 7.1), 25.0: (3.28, 7.7),
}

# name -> (module, unit as OpenFAST writes it, description after OutListParameters.xlsx).  The brief's
# channels plus the platform velocities (observer ground truth), azimuth, side-to-side tower and
# IMU channels; left out as redundant (each channel costs ~0.29 MB per simulated hour): BldPitch2/3
# (collective pitch, DISCON.IN IPC_ControlMode 0), NacYaw (YawDOF False), RotTorq (= GenTq / GenEff
# in steady state), RtFldCp/Ct/TSR (derived), RtFldFxh (RotThrust).
CHANNELS = {
    "Wind1VelX": ("IfW", "m/s", "wind velocity x (inertial) at hub height point (0, 0, 150) m"),
    "Wind1VelY": ("IfW", "m/s", "wind velocity y (inertial) at hub height point (0, 0, 150) m"),
    "RtVAvgxh": ("AD", "m/s", "rotor-disk-averaged relative wind velocity, x hub"),
    "BldPitch1": ("ED", "deg", "blade 1 pitch angle"),
    "Azimuth": ("ED", "deg", "rotor azimuth angle"),
    "RotSpeed": ("ED", "rpm", "rotor (low-speed shaft) speed"),
    "GenSpeed": ("ED", "rpm", "generator (high-speed shaft) speed"),
    "RotThrust": ("ED", "kN", "low-speed shaft thrust force (LSShftFxa)"),
    "PtfmSurge": ("ED", "m", "platform surge (xi)"),
    "PtfmSway": ("ED", "m", "platform sway (yi)"),
    "PtfmHeave": ("ED", "m", "platform heave (zi)"),
    "PtfmRoll": ("ED", "deg", "platform roll tilt angle"),
    "PtfmPitch": ("ED", "deg", "platform pitch tilt angle"),
    "PtfmYaw": ("ED", "deg", "platform yaw angle"),
    "PtfmTVxi": ("ED", "m/s", "platform surge velocity (inertial xi)"),
    "PtfmTVyi": ("ED", "m/s", "platform sway velocity (inertial yi)"),
    "PtfmRVyt": ("ED", "deg/s", "platform pitch angular velocity (yt)"),
    "PtfmRVxt": ("ED", "deg/s", "platform roll angular velocity (xt)"),
    "PtfmRVzt": ("ED", "deg/s", "platform yaw angular velocity (zt)"),
    "YawBrTAxp": ("ED", "m/s^2", "tower-top / yaw bearing fore-aft translational acceleration (xp)"),
    "YawBrTAyp": ("ED", "m/s^2", "tower-top / yaw bearing side-to-side translational acceleration (yp)"),
    "NcIMUTAxs": ("ED", "m/s^2", "nacelle IMU translational acceleration, shaft x (xs)"),
    "NcIMUTAys": ("ED", "m/s^2", "nacelle IMU translational acceleration, shaft y (ys)"),
    "NcIMUTAzs": ("ED", "m/s^2", "nacelle IMU translational acceleration, shaft z (zs)"),
    "TTDspFA": ("ED", "m", "tower-top fore-aft deflection (relative to undeflected)"),
    "TTDspSS": ("ED", "m", "tower-top side-to-side deflection (relative to undeflected)"),
    "TwrBsMxt": ("ED", "kN-m", "tower base side-to-side (roll) moment"),
    "TwrBsMyt": ("ED", "kN-m", "tower base fore-aft (pitch) moment"),
    "GenPwr": ("SrvD", "kW", "electrical generator power"),
    "GenTq": ("SrvD", "kN-m", "electrical generator torque"),
    "Wave1Elev": ("SeaSt", "m", "wave elevation at (0, 0)"),
    "FAIRTEN1": ("MD", "N", "line 1 fairlead (end B) tension"),
    "FAIRTEN2": ("MD", "N", "line 2 fairlead (end B) tension"),
    "FAIRTEN3": ("MD", "N", "line 3 fairlead (end B) tension"),
    "ANCHTEN1": ("MD", "N", "line 1 anchor (end A) tension"),
    "ANCHTEN2": ("MD", "N", "line 2 anchor (end A) tension"),
    "ANCHTEN3": ("MD", "N", "line 3 anchor (end A) tension"),
}
# issue 28: the rotor, tower and platform loads a case with ``loads=True`` writes besides
# :data:`CHANNELS` (OutListParameters.xlsx of OpenFAST v4.1.2; AeroDyn's "h" system is the hub's,
# which turns with the rotor, "i" the inertial one; ElastoDyn's "p" the yaw bearing's, "s" the
# non-rotating shaft's, "t" the tower base's).  The tower's drag per unit length at AeroDyn tower
# nodes TWR_OUT_NODES (AeroDyn15 NTwOuts / TwOutNd; TwrAero True in the deck; NacelleDrag False).
TWR_OUT_NODES = (1, 3, 5, 7, 8, 9, 10, 11)  # of the deck's 11 (15 to 144.386 m)
LOAD_CHANNELS = {
    **{f"RtFld{c}": ("AD", "N" if c[0] == "F" else "N-m",
                     (f"rotor aerodynamic {'force' if c[0] == 'F' else 'moment'} {c[1]} "
                      f"({'hub, rotating' if c[2] == 'h' else 'inertial'} system)"))
       for c in ("Fxh", "Fyh", "Fzh", "Mxh", "Myh", "Mzh", "Fxi", "Fyi", "Fzi", "Mxi", "Myi", "Mzi")},
    "RtSkew": ("AD", "deg", "rotor inflow skew angle"),
    "RtVAvgyh": ("AD", "m/s", "rotor-disk-averaged relative wind velocity, y hub"),
    "RtVAvgzh": ("AD", "m/s", "rotor-disk-averaged relative wind velocity, z hub"),
    **{f"TwN{k}Fd{a}": ("AD", "N/m", (f"tower drag per unit length at AeroDyn tower "
                                       f"node {n}, {a} (tower system)"))
       for k, n in enumerate(TWR_OUT_NODES, 1) for a in ("x", "y")},
    **{f"YawBr{c}p": ("ED", "kN" if c[0] == "F" else "kN-m",
                      f"tower-top / yaw bearing {'force' if c[0] == 'F' else 'moment'} {c[1]} (p)")
       for c in ("Fx", "Fy", "Fz", "Mx", "My", "Mz")},
    **{f"TwrBs{c}t": ("ED", "kN" if c[0] == "F" else "kN-m",
                      f"tower base {'force' if c[0] == 'F' else 'moment'} {c[1]} (t)")
       for c in ("Fx", "Fy", "Fz", "Mz")},
    **{f"LSShft{c}s": ("ED", "kN", f"low-speed shaft force {c[1]} (non-rotating s)")
       for c in ("Fy", "Fz")},
    **{f"LSSTip{c}s": ("ED", "kN-m", f"low-speed shaft tip moment {c[1]} (non-rotating s)")
       for c in ("My", "Mz")},
    **{f"Hydro{c}i": ("HD", "N" if c[0] == "F" else "N-m",
                      (f"total hydrodynamic {'force' if c[0] == 'F' else 'moment'} {c[1]} "
                       "(inertial, platform reference point)"))
       for c in ("Fx", "Fy", "Mz")},
}
ALL_CHANNELS = {**CHANNELS, **LOAD_CHANNELS}
# the reduced set of the raw smoke files (tests/data/openfast/raw/, size limit ~300 kB each)
SMOKE_CHANNELS = ("Wind1VelX", "BldPitch1", "RotSpeed", "GenSpeed", "GenPwr", "GenTq", "PtfmSurge",
                  "PtfmPitch", "Wave1Elev", "FAIRTEN1", "FAIRTEN2", "FAIRTEN3")


@dataclasses.dataclass(frozen=True)
class Case:
    """One reference run. ``kind``: healthy | failure | steady | decay; ``split``: cal | test."""
    name: str
    kind: str
    wind: float  # m/s, mean at hub height
    ts_seed: int  # TurbSim RandSeed1 (0 = no turbulence field)
    wave_seed: int  # SeaState WaveSeed(1) (0 = still water)
    duration: float  # s, TMax
    fail_line: int = 0  # MoorDyn line whose fairlead fails (0 = none)
    fail_time: float = 0.0  # s
    split: str = "cal"
    raw: bool = False  # also write text output (OutFileFmt 3) and copy trimmed raw files
    init: tuple = ()  # decay: ((ElastoDyn key, value), ...)
    edits: tuple = ()  # attribution variant: ((module, key, value), ...), set after all else
    discon_file: str = ""  # a DISCON.IN (repository-relative) replacing the deck's (before edits)
    loads: bool = False  # also write LOAD_CHANNELS (issue 28)

    @property
    def sea_state(self):
        return sea_state(self.wind) if self.wave_seed else (0.0, 0.0)


def expected_channels(case: Case) -> tuple[str, ...]:
    """The channels ``case``'s output holds: :data:`SMOKE_CHANNELS` for the raw smoke case, else
    :data:`CHANNELS` (and :data:`LOAD_CHANNELS` if ``case.loads``), without those of InflowWind, AeroDyn and ServoDyn for a decay case (the
    three modules are off: CompInflow, CompAero, CompServo 0)."""
    names = SMOKE_CHANNELS if case.raw else tuple(CHANNELS)
    if case.loads:
        names += tuple(LOAD_CHANNELS)
    if case.kind == "decay":
        names = tuple(n for n in names if ALL_CHANNELS[n][0] not in ("IfW", "AD", "SrvD"))
    return names


def sea_state(wind: float) -> tuple[float, float]:
    """(Hs, Tp) for mean wind ``wind`` [m/s]: :data:`SEA_STATES` linearly interpolated (clamped)."""
    u = np.array(sorted(SEA_STATES))
    hs, tp = np.array([SEA_STATES[k] for k in u]).T
    return round(float(np.interp(wind, u, hs)), 2), round(float(np.interp(wind, u, tp)), 2)


STEADY_WINDS = (4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 25)  # m/s: issue 26 item 4, cut-in 3 to cut-out 25


TUNED_DISCON = "tests/data/openfast/tuned/IEA-15-240-RWT-UMaineSemi_DISCON.IN"


def _cases() -> list[Case]:
    """The queue in priority order (task brief): smoke, 16 m/s, 20 m/s, 12/24 m/s, more seeds."""
    c = [Case("smoke", "healthy", 16.0, 1699, 1699, 60.0, raw=True)]

    def block(u, seeds_h, fseed):
        h = [Case(f"h{u}_s{k}", "healthy", float(u), s, s, 900.0, split="cal" if k == 1 else "test")
             for k, s in seeds_h]
        f = [Case(f"f{u}_l{i}" + ("" if fseed % 100 == 51 else f"_s{fseed % 100 - 50}"), "failure",
                  float(u), fseed, fseed, 450.0, fail_line=i, fail_time=300.0,
                  split="cal" if fseed % 100 == 51 else "test") for i in (1, 2, 3)]
        return h, f

    for u in (16, 20):
        h, f = block(u, [(1, u * 100 + 1), (2, u * 100 + 2)], u * 100 + 51)
        c += [h[0], *f, h[1]]
    for u in (12, 24):
        c += block(u, [(1, u * 100 + 1), (2, u * 100 + 2)], u * 100 + 51)[0]
    for u in (12, 24):
        c += block(u, [], u * 100 + 51)[1]
    for u in (16, 20, 12, 24):
        c += block(u, [(3, u * 100 + 3), (4, u * 100 + 4)], u * 100 + 52)[0]
        c += block(u, [], u * 100 + 52)[1]
    # more calibration hours, a second healthy seed per wind
    c += [Case(f"h{u}_s6", "healthy", float(u), u * 100 + 6, u * 100 + 6, 900.0, split="cal")
          for u in (12, 16, 20, 24)]
    # longer held-out runs (one start-up transient per 1800 s: 1540 s of statistic each)
    c += [Case(f"h{u}_s5", "healthy", float(u), u * 100 + 5, u * 100 + 5, 1800.0, split="test")
          for u in (16, 20)]
    c += [Case("st16", "steady", 16.0, 0, 0, 600.0),
          Case("dec_surge", "decay", 0.0, 0, 0, 600.0, init=(("PtfmSurge", 10.0),)),
          Case("dec_pitch", "decay", 0.0, 0, 0, 600.0, init=(("PtfmPitch", 4.0),))]
    # the rest of item 4: steady wind over the operating range in still water, heave and yaw decays
    c += [Case(f"st{u}", "steady", float(u), 0, 0, 600.0) for u in STEADY_WINDS if u != 16]
    c += [Case("dec_heave", "decay", 0.0, 0, 0, 300.0, init=(("PtfmHeave", 2.0),)),
          Case("dec_yaw", "decay", 0.0, 0, 0, 600.0, init=(("PtfmYaw", 8.0),))]
    # attribution (issue 26: a missed comparison target traced to its part by switching that part
    # off in OpenFAST): the steady 16 m/s case and the turbulent h16_s1 with ElastoDyn's flexible
    # DOFs off (fowtfd's turbine is rigid), with the tower's or the blades' only, and with ROSCO's
    # pitch actuator filter off (DISCON.IN PA_Mode 0: fowtfd has no actuator model)
    for tag, ed in VARIANTS.items():
        c.append(Case(f"st16_{tag}", "steady", 16.0, 0, 0, 600.0, split="attribution", edits=ed))
    c.append(Case("h16_s1_rigid", "healthy", 16.0, 1601, 1601, 900.0, split="attribution",
                  edits=VARIANTS["rigid"]))
    c.append(Case("h16_s1_pa0", "healthy", 16.0, 1601, 1601, 900.0, split="attribution",
                  edits=(("DISCON", "PA_Mode", 0),)))
    # the steady pitch gap: AeroDyn's tower drag (TwrAero), which fowtfd's plant has not had; the
    # rotor-speed std gap: AeroDyn's dynamic inflow (DBEMT_Mod 0: quasi-steady induction, as
    # fowtfd's Cp/Ct tables)
    c.append(Case("st16_notwraero", "steady", 16.0, 0, 0, 600.0, split="attribution",
                  edits=(("AD", "TwrAero", False),)))
    # and the wind's shear (InflowWind PLexp 0): the rotor's tilt moment and the tower's drag
    # profile, which a single rotor-effective wind does not carry
    c.append(Case("st16_noshear", "steady", 16.0, 0, 0, 600.0, split="attribution",
                  edits=(("IfW", "PLexp", 0.0),)))
    c.append(Case("h16_s1_dbemt0", "healthy", 16.0, 1601, 1601, 900.0, split="attribution",
                  edits=(("AD", "DBEMT_Mod", 0),)))
    # calibration hours to the 3 h (8 x 900 s gave 1.38 h after the 200 s skip and the
    # 60 s warm-up): one 1800 s run per wind, a third seed
    c += [Case(f"h{u}_s7", "healthy", float(u), u * 100 + 7, u * 100 + 7, 1800.0, split="cal")
          for u in (12, 16, 20, 24)]
    # f24_l2_s2: after line 2's failure at 24 m/s the platform drifts sideways and the rotor left
    # the 420 m wide box at 440.4 s (OpenFAST: "Grid too small in Y direction. Y=-210.08"); 430 s
    # keeps 130 s after the failure, twice the worst detection time
    c = [dataclasses.replace(x, duration=430.0) if x.name == "f24_l2_s2" else x for x in c]
    # issue 30 item 4: fowtfd tune's DISCON.IN (tests/data/openfast/tuned/README.md) in OpenFAST
    # with ROSCO's library, on the fields and seas of h16_s1 and h20_s1 (split "tuned")
    c += [Case(f"h{u}_s1_tuned", "healthy", float(u), u * 100 + 1, u * 100 + 1, 900.0,
               split="tuned", discon_file=TUNED_DISCON) for u in (16, 20, 12, 24)]
    # fresh held-out hours (split "fresh"): run after the variance ratio was chosen on the "test"
    # hours, so that choice is tested on hours nobody had looked at; two 1800 s seeds per wind
    c += [Case(f"h{u}_s{k}", "healthy", float(u), u * 100 + k, u * 100 + k, 1800.0, split="fresh")
          for k in (8, 9) for u in (12, 16, 20, 24)]
    # which blade DOF makes the 1.75 Hz rotor-speed line that false-alarmed the fresh hours
    # (h16_s1_rigid and the noblade variant put it in the blades): the edgewise mode alone off,
    # then the second flap mode alone off
    c += [Case("h16_s1_noedge", "healthy", 16.0, 1601, 1601, 900.0, split="attribution",
               edits=(("ED", "EdgeDOF", False),)),
          Case("h16_s1_noflap2", "healthy", 16.0, 1601, 1601, 900.0, split="attribution",
               edits=(("ED", "FlapDOF2", False),))]
    # a second fresh held-out set (split "fresh2"), run before the rotor-speed change of the
    # 25 Dec (third session) was chosen and not read until it was: the "fresh" hours were spent
    # as a test when they showed the 1.75 Hz false alarms
    c += [Case(f"h{u}_s{k}", "healthy", float(u), u * 100 + k, u * 100 + k, 1800.0, split="fresh2")
          for k in (10, 11) for u in (12, 16, 20, 24)]
    # issue 30: the tuned controller's 0.044 Hz oscillation at 12 m/s (docs/tune.md, "The 12 m/s
    # oscillation in OpenFAST"): the tuned file with Fl_Kp held at -16 s over 11-16 m/s, and the
    # tuned file with the blades' DOFs off (fowtfd's rotor is rigid); h12_s1's box and sea
    c += [Case("h12_s1_tuned_fl16", "healthy", 12.0, 1201, 1201, 900.0, split="tuned",
               discon_file="tests/data/openfast/tuned/IEA-15-240-RWT-UMaineSemi_DISCON_fl16.IN"),
          Case("h12_s1_tuned_noblade", "healthy", 12.0, 1201, 1201, 900.0, split="attribution",
               discon_file=TUNED_DISCON, edits=VARIANTS["noblade"])]
    # issue 30: is fowtfd's 11 m/s platform instability with Fl_Kp capped at 16 s real? The deck's
    # controller, the tuned file and the capped file on one 11 m/s box and sea (seed 1101)
    c += [Case("h11_s1", "healthy", 11.0, 1101, 1101, 900.0, split="tuned"),
          Case("h11_s1_tuned", "healthy", 11.0, 1101, 1101, 900.0, split="tuned",
               discon_file=TUNED_DISCON),
          Case("h11_s1_tuned_fl16", "healthy", 11.0, 1101, 1101, 900.0, split="tuned",
               discon_file="tests/data/openfast/tuned/IEA-15-240-RWT-UMaineSemi_DISCON_fl16.IN")]
    # and in steady 11 m/s wind, still water (the linearization's one point, which turbulence
    # only visits): the deck's controller, and the tuned file capped at 16 s
    c += [Case("st11", "steady", 11.0, 0, 0, 600.0, split="tuned"),
          Case("st11_fl16", "steady", 11.0, 0, 0, 600.0, split="tuned",
               discon_file="tests/data/openfast/tuned/IEA-15-240-RWT-UMaineSemi_DISCON_fl16.IN")]
    # issue 30: which part of the capped tuned file costs the pitch travel (+63 % at 11 m/s): its
    # pitch PI gains with the deck's floating gain, and the deck's PI gains with its capped floating
    # gain (tests/data/openfast/tuned/README.md); h11_s1's box and sea
    c += [Case("h11_s1_tunedpi_deckfl", "healthy", 11.0, 1101, 1101, 900.0, split="tuned",
               discon_file="tests/data/openfast/tuned/IEA-15-240-RWT-UMaineSemi_DISCON_tunedpi_deckfl.IN"),
          Case("h11_s1_deckpi_fl16", "healthy", 11.0, 1101, 1101, 900.0, split="tuned",
               discon_file="tests/data/openfast/tuned/IEA-15-240-RWT-UMaineSemi_DISCON_deckpi_fl16.IN")]
    # issue 28: a steady current (no wind, no waves: the aerodynamic and control modules off as in a
    # decay) on the hull alone (HydroDyn's Morison drag of the deck's members) and on hull and lines
    # (MoorDyn coupled to SeaState's current, option WaterKin SEASTATE), 1 m/s depth-independent
    # (SeaState CurrMod 1, CurrDIV, CurrDIDir); the grid widened past the lines (900 m) so MoorDyn's
    # nodes sit inside SeaState's current field; CurrSSDir 0 (the unused sub-surface current's
    # heading: SeaState refuses "DEFAULT" with WaveMod 0)
    cur = (("SeaSt", "CurrMod", 1), ("SeaSt", "CurrDIV", 1.0), ("SeaSt", "CurrSSDir", 0.0),
           ("SeaSt", "X_HalfWidth", 900),
           ("SeaSt", "Y_HalfWidth", 900))
    lines_on = (("MD_OPT", "WaterKin", "SEASTATE"),)
    c += [Case("cur0_hull", "decay", 0.0, 0, 0, 800.0, split="site",
               edits=cur + (("SeaSt", "CurrDIDir", 0.0),)),
          Case("cur0", "decay", 0.0, 0, 0, 800.0, split="site",
               edits=cur + (("SeaSt", "CurrDIDir", 0.0),) + lines_on),
          Case("cur60", "decay", 0.0, 0, 0, 800.0, split="site",
               edits=cur + (("SeaSt", "CurrDIDir", 60.0),) + lines_on)]
    # issue 28: the wind from off the x axis in steady 12 m/s, still water: InflowWind
    # PropagationDir -30 deg (meteorological: positive rotates towards -y, so the wind travels
    # towards +30 deg from +x towards +y), the nacelle fixed at 0 (a 30 deg yaw error) and at +30 deg
    # (ElastoDyn NacYaw, YawDOF False, ROSCO Y_ControlMode 0: the rotor faces the wind)
    c += [Case("st12_wd30", "steady", 12.0, 0, 0, 600.0, split="site",
               edits=(("IfW", "PropagationDir", -30.0),)),
          Case("st12_wd30_ny30", "steady", 12.0, 0, 0, 600.0, split="site",
               edits=(("IfW", "PropagationDir", -30.0), ("ED", "NacYaw", 30.0)))]
    # what gives OpenFAST its side force and yaw moment under a yaw error (st12_wd30's sway and
    # platform yaw): st12_wd30 again with the rotor, tower and platform loads, and a second point,
    # steady 16 m/s with the wind from 20 deg (PropagationDir -20), the nacelle at 0
    c += [Case("st12_wd30_loads", "steady", 12.0, 0, 0, 600.0, split="site", loads=True,
               edits=(("IfW", "PropagationDir", -30.0),)),
          Case("st16_wd20_loads", "steady", 16.0, 0, 0, 600.0, split="site", loads=True,
               edits=(("IfW", "PropagationDir", -20.0),)),
          # the rotor's loads with the wind along its axis (st12 with the load channels): the
          # platform's yaw at 12 m/s differs from fowtfd's by 1.4 deg with no yaw error at all
          Case("st12_loads", "steady", 12.0, 0, 0, 600.0, split="site", loads=True),
          # and st12_wd30_loads with AeroDyn's quasi-steady induction (DBEMT_Mod 0, as fowtfd's
          # BEM): is the rotor's yaw moment the dynamic wake's lag of the 1P loading?
          Case("st12_wd30_loads_dbemt0", "steady", 12.0, 0, 0, 600.0, split="attribution",
               loads=True, edits=(("IfW", "PropagationDir", -30.0), ("AD", "DBEMT_Mod", 0))),
          # its blades rigid (ElastoDyn FlapDOF1/2, EdgeDOF off: fowtfd's yawed rotor is rigid),
          # its unsteady airfoil aerodynamics off (UA_Mod 0), and AeroDyn as fowtfd's BEM sees
          # the rotor: rigid blades, quasi-steady induction and airfoils, no tower influence
          Case("st12_wd30_loads_noblade", "steady", 12.0, 0, 0, 600.0, split="attribution",
               loads=True, edits=(("IfW", "PropagationDir", -30.0),) + _BLADE),
          Case("st12_wd30_loads_ua0", "steady", 12.0, 0, 0, 600.0, split="attribution",
               loads=True, edits=(("IfW", "PropagationDir", -30.0), ("AD", "UA_Mod", 0))),
          Case("st12_wd30_loads_qs", "steady", 12.0, 0, 0, 600.0, split="attribution",
               loads=True, edits=(("IfW", "PropagationDir", -30.0), ("AD", "DBEMT_Mod", 0),
                                  ("AD", "UA_Mod", 0), ("AD", "TwrPotent", 0),
                                  ("AD", "TwrShadow", 0)) + _BLADE)]
    return c


_TOWER = tuple(("ED", k, False) for k in ("TwFADOF1", "TwFADOF2", "TwSSDOF1", "TwSSDOF2"))
_BLADE = tuple(("ED", k, False) for k in ("FlapDOF1", "FlapDOF2", "EdgeDOF"))
VARIANTS = {"rigid": _TOWER + _BLADE, "notower": _TOWER, "noblade": _BLADE}


CASES = {c.name: c for c in _cases()}
