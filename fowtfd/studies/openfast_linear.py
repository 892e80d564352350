r"""OpenFAST's own linearization of the VolturnUS-S against fowtfd's linear model (issue 27, item 3).

The reference is OpenFAST 4.1.2's ``Linearize`` of the IEA 15 MW / VolturnUS-S deck in steady
uniform wind and still water, MBC-transformed and averaged over the rotor azimuth
(``benchmarks/openfast/linearize_runs.py``; one HDF5 per wind and DOF set,
``lin_<wind>[_rigid].h5``: A as COO, B, C, D, names, operating point; docs/openfast_linearization.md).
This module

* reads a reference (:func:`load_reference`) and computes its modes (:func:`openfast_modes`):
  eigenvalues of A, natural frequency :math:`|\lambda|/2\pi`, damping ratio
  :math:`-\mathrm{Re}\,\lambda/|\lambda|`, each named after the ElastoDyn DOF (or HydroDyn /
  MoorDyn state group) with the largest participation factor :math:`|v_{ik} w_{ki}|`, with its
  shape on the ElastoDyn DOFs;
* matches fowtfd's rigid-body and rotor modes to OpenFAST's by mode shape (:func:`match_modes`):
  the modal assurance criterion :math:`|\phi_a^H \phi_b|^2 / (\phi_a^H\phi_a\,\phi_b^H\phi_b)`
  (Allemang and Brown 1982) on the platform DOFs both models share (the six displacements,
  rotations times :data:`ROTATION_LENGTH`), the pairing that maximizes the summed MAC
  (:func:`scipy.optimize.linear_sum_assignment`), not a sort by frequency; the rotor-speed mode
  (real) with OpenFAST's real mode of the largest rotor-speed participation;
* compares the Bode magnitudes of blade pitch -> rotor speed, wind -> rotor speed and wave
  elevation -> platform pitch over 0.01-0.5 Hz (:func:`bode_differences`).

fowtfd's model is linearized with the plant's quadratic drag dropped (``drag_linearization="none"``:
OpenFAST linearizes HydroDyn's and MoorDyn's quadratic drag at zero velocity, where its slope is
zero) and without slow-drift inputs; below rated, OpenFAST's ServoDyn (``VSContrl`` 1) feeds the
generator torque back as :math:`k\Omega^2`, so the same slope :math:`2k\Omega` closes fowtfd's torque
input there (:func:`fowtfd_model`).
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np
import scipy.sparse as sp
from scipy.optimize import linear_sum_assignment
from scipy.sparse.linalg import splu

__all__ = [
    "TARGETS",
    "OpenFASTLinear",
    "bode_differences",
    "compare_linearizations",
    "compare_wind",
    "fowtfd_model",
    "fowtfd_modes",
    "frequency_response",
    "load_reference",
    "match_modes",
    "mode_rows",
    "openfast_modes",
    "openfast_rotor_modes",
    "openfast_rotor_state",
    "without_azimuth",
    "write_modes",
]

PLATFORM = ("surge", "sway", "heave", "roll", "pitch", "yaw")
#: ElastoDyn's internal DOF names (ElastoDyn.f90 DOF_*) -> readable names
ED_DOFS = {"DOF_Sg": "surge", "DOF_Sw": "sway", "DOF_Hv": "heave", "DOF_R": "roll",
           "DOF_P": "pitch", "DOF_Y": "yaw", "DOF_TFA1": "tower FA1", "DOF_TSS1": "tower SS1",
           "DOF_TFA2": "tower FA2", "DOF_TSS2": "tower SS2", "DOF_GeAz": "rotor",
           "DOF_DrTr": "drivetrain"}
#: m: rotations enter the MAC as hub-height displacements (ElastoDyn TowerHt 144.386 + Twr2Shft
#: 4.3495 + overhang rise, 150 m: benchmarks/openfast/reference_runs.py HUB_HEIGHT)
ROTATION_LENGTH = 150.0
#: issue 27's targets against OpenFAST's linearization
TARGETS = {"frequency": 0.03, "damping": 0.02, "bode_db": 2.0}
BAND_HZ = (0.01, 0.5)
#: dB: a frequency's response counts as significant within this of the path's largest in the band
SIGNIFICANT_DB = 40.0
#: (fowtfd input, fowtfd output, reference input key, OpenFAST output prefix, output to SI)
PATHS = {"pitch->rotor_speed": ("blade_pitch", "rotor_speed", "blade_pitch", "ED RotSpeed",
                                math.pi / 30),
         "wind->rotor_speed": ("wind_speed", "rotor_speed", "wind_speed", "ED RotSpeed",
                               math.pi / 30),
         "wave->pitch": ("wave_elevation_preview", "pitch", "wave_elevation", "ED PtfmPitch",
                         math.pi / 180)}


@dataclass
class OpenFASTLinear:
    """One committed OpenFAST linearization (azimuth-averaged, MBC): ``x' = A x + B u``,
    ``y = C x + D u`` in OpenFAST's units (the names carry them)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state_names: list
    input_names: list
    input_keys: list
    output_names: list
    x_op: np.ndarray
    y_op: np.ndarray
    attrs: dict = field(default_factory=dict)
    rotor_speed_rad_s: float = math.nan
    modes: list | None = None  # the writer's modes (:func:`write_modes`), else computed

    @property
    def wind_speed(self) -> float:
        return float(self.attrs["wind_speed_m_s"])

    @property
    def rigid(self) -> bool:
        return bool(self.attrs["rigid"])

    @property
    def variant(self) -> str:
        """ElastoDyn's DOF set: ``deck``, ``rigid`` (tower and blades off), ``notower``, ``noblade``."""
        return str(self.attrs.get("variant", "rigid" if self.rigid else "deck"))


def load_reference(path: str | Path) -> OpenFASTLinear:
    """Read ``lin_<wind>[_rigid].h5`` (written by ``benchmarks/openfast/linearize_runs.py``).

    Parameters
    ----------
    path : str or Path
        The reference file.

    Returns
    -------
    OpenFASTLinear
        The model with A dense.
    """
    with h5py.File(path, "r") as h:
        n = tuple(int(k) for k in h["A"].attrs["shape"])
        A = np.zeros(n)
        A[h["A/row"][()], h["A/col"][()]] = h["A/value"][()]
        names = {k: [v.decode() if isinstance(v, bytes) else str(v) for v in h[k][()]]
                 for k in ("state_names", "input_names", "input_keys", "output_names")}
        attrs = {k: (v.item() if hasattr(v, "item") else v) for k, v in h.attrs.items()}
        omega = float(np.mean(h["azimuths/rotor_speed_rad_s"][()]))
        modes = _read_modes(h["modes"]) if "modes" in h else None
        return OpenFASTLinear(A=A, B=h["B"][()], C=h["C"][()], D=h["D"][()], x_op=h["x_op"][()],
                              y_op=h["y_op"][()], attrs=attrs, rotor_speed_rad_s=omega,
                              modes=modes, **names)


#: modes the reference files keep: up to this natural frequency [Hz] ...
KEEP_FMAX = 1.0
#: ... with at least this share of their participation in ElastoDyn's DOFs
KEEP_ED_SHARE = 0.3


def write_modes(group, modes) -> None:
    """Store the ElastoDyn-dominated modes of :func:`openfast_modes` (up to :data:`KEEP_FMAX`,
    ElastoDyn share >= :data:`KEEP_ED_SHARE`) in the HDF5 ``group``: eigenvalues, names,
    participation per group, shapes and the MAC vectors."""
    keep = [m for m in modes if m["frequency_hz"] <= KEEP_FMAX and sum(
        v for g, v in m["participation"].items() if g not in ("hydrodynamics", "mooring"))
        >= KEEP_ED_SHARE]
    groups, dofs = list(modes[0]["participation"]), list(modes[0]["shape"])
    s = h5py.string_dtype()
    group.attrs["description"] = ("modes of A (numpy.linalg.eig), those up to 1 Hz with >= 0.3 of "
                                  "their participation in ElastoDyn DOFs")
    group.create_dataset("eigenvalue", data=np.array([complex(*m["eigenvalue"]) for m in keep]))
    group.create_dataset("name", data=np.array([m["name"] for m in keep], dtype=s))
    group.create_dataset("groups", data=np.array(groups, dtype=s))
    group.create_dataset("participation", data=np.array(
        [[m["participation"][g] for g in groups] for m in keep]))
    group.create_dataset("shape_dofs", data=np.array(dofs, dtype=s))
    group.create_dataset("shape", data=np.array([[m["shape"][d] for d in dofs] for m in keep]))
    group.create_dataset("shared", data=np.array([m["shared"] for m in keep]))


def _read_modes(g) -> list[dict]:
    dec = lambda a: [v.decode() if isinstance(v, bytes) else str(v) for v in a]
    groups, dofs, names = dec(g["groups"][()]), dec(g["shape_dofs"][()]), dec(g["name"][()])
    out = []
    for k, lam in enumerate(g["eigenvalue"][()]):
        f = abs(lam) / (2 * math.pi)
        out.append({"name": names[k], "eigenvalue": [float(lam.real), float(lam.imag)],
                    "frequency_hz": f, "damping_ratio": float(-lam.real / abs(lam)) if abs(lam)
                    else 1.0, "participation": dict(zip(groups, map(float, g["participation"][k]))),
                    "shape": dict(zip(dofs, map(complex, g["shape"][k]))),
                    "shared": g["shared"][k]})
    return out


def _ed_index(state_names) -> dict:
    """ElastoDyn DOF name -> (displacement index, velocity index) in ``state_names``."""
    pos, vel = {}, {}
    for i, s in enumerate(state_names):
        m = re.search(r"internal DOF index = (DOF_[A-Za-z0-9]+(\([^)]*\))?)", s)
        if not s.startswith("ED ") or m is None:
            continue
        key = m[1]
        name = ED_DOFS.get(key) or key.replace("DOF_BF", "flap").replace("DOF_BE", "edge")
        (vel if "First time derivative" in s else pos)[name] = i
    return {k: (pos[k], vel[k]) for k in pos if k in vel}


def _participation(V: np.ndarray) -> np.ndarray:
    """Participation factors ``|v_ik w_ki|`` (rows states, columns modes), columns summing to 1."""
    P = np.abs(V * np.linalg.inv(V).T)
    return P / P.sum(axis=0, keepdims=True)


def _shared(vec: np.ndarray, idx: dict) -> np.ndarray:
    """The shared quantities of eigenvector ``vec`` for the MAC: the six platform displacements,
    rotations scaled by :data:`ROTATION_LENGTH`; ``idx``: DOF name -> state index."""
    w = [1.0, 1.0, 1.0, ROTATION_LENGTH, ROTATION_LENGTH, ROTATION_LENGTH]
    return np.array([vec[idx[k]] * s for k, s in zip(PLATFORM, w)])


def _modes(A, groups: dict, shared_idx: dict, shape_idx: dict, fmax: float) -> list[dict]:
    lam, V = np.linalg.eig(A)
    P = _participation(V)
    out = []
    for k, l in enumerate(lam):
        f = abs(l) / (2 * math.pi)
        if l.imag < -1e-9 or f > fmax:
            continue
        part = {g: float(P[ix, k].sum()) for g, ix in groups.items()}
        name = max(part, key=part.get)
        ix = list(shape_idx.values())
        v = V[:, k] / V[ix[int(np.argmax(np.abs(V[ix, k])))], k]  # largest shape component 1
        out.append({"name": name, "eigenvalue": [float(l.real), float(l.imag)],
                    "frequency_hz": f, "damping_ratio": float(-l.real / abs(l)) if abs(l) else 1.0,
                    "participation": part, "shared": _shared(v, shared_idx),
                    "shape": {d: complex(v[i]) for d, i in shape_idx.items()}})
    return sorted(out, key=lambda m: m["frequency_hz"])


def openfast_modes(ref: OpenFASTLinear, fmax: float = 1.0, recompute: bool = False) -> list[dict]:
    """OpenFAST's modes up to ``fmax`` [Hz] (module docstring), one per complex pair; the ones
    stored in the reference file (:func:`write_modes`) unless ``recompute``.

    Parameters
    ----------
    ref : OpenFASTLinear
        The reference.
    fmax : float
        Highest natural frequency kept [Hz].
    recompute : bool
        Decompose A even where the file holds the modes.

    Returns
    -------
    list of dict
        ``name`` (ElastoDyn DOF, ``rotor`` for the generator speed, ``azimuth`` for its
        position, ``hydrodynamics`` or ``mooring``), ``frequency_hz``,
        ``damping_ratio``, ``eigenvalue``, ``participation`` per group, ``shape`` (complex
        displacement per ElastoDyn DOF and the rotor speed, the largest of them 1) and ``shared`` (for the MAC).
    """
    if ref.modes is not None and not recompute:
        return ref.modes
    ed = _ed_index(ref.state_names)
    groups = {d: list(ix) for d, ix in ed.items() if d != "rotor"}
    # the rotor: its speed apart from its azimuth (a near-zero integrator mode)
    groups |= {"rotor": [ed["rotor"][1]], "azimuth": [ed["rotor"][0]]}
    groups["hydrodynamics"] = [i for i, s in enumerate(ref.state_names) if s.startswith("HD ")]
    groups["mooring"] = [i for i, s in enumerate(ref.state_names) if s.startswith("MD ")]
    shared = {d: ed[d][0] for d in PLATFORM} | {"rotor": ed["rotor"][1]}
    shape = {d: ix[0] for d, ix in ed.items() if d != "rotor"} | {"rotor speed": ed["rotor"][1]}
    return _modes(ref.A, groups, shared, shape, fmax)


def fowtfd_modes(lin, fmax: float = 1.0) -> list[dict]:
    """fowtfd's modes, as :func:`openfast_modes` (groups: ``rotor``, the six DOFs,
    ``radiation``, ``excitation``)."""
    names = list(lin.state_names)
    groups = {"rotor": [names.index("rotor_speed")]}
    groups |= {d: [names.index(f"{d}_rate"), names.index(d)] for d in PLATFORM}
    groups |= {t: [names.index(f"{t}_rate"), names.index(t)] for t in names
               if t.startswith("tower_") and f"{t}_rate" in names}
    groups |= {b: list(range(sl.start, sl.stop)) for b, sl in lin.blocks.items()
               if b != "structural"}
    shared = {d: names.index(d) for d in PLATFORM} | {"rotor": names.index("rotor_speed")}
    shape = {d: names.index(d) for d in PLATFORM} | {"rotor speed": names.index("rotor_speed")}
    return _modes(lin.A, groups, shared, shape, fmax)


def _mac(a: np.ndarray, b: np.ndarray) -> float:
    den = np.vdot(a, a).real * np.vdot(b, b).real
    return float(abs(np.vdot(a, b)) ** 2 / den) if den > 0 else 0.0


def match_modes(of_modes, fw_modes, min_share: float = 0.2, fmax: float = 0.3,
                min_mac: float = 0.5, rotor_modes=None) -> list[dict]:
    """Pair each of fowtfd's rigid-body and rotor modes with one of OpenFAST's by mode shape.

    Parameters
    ----------
    of_modes, fw_modes : list of dict
        :func:`openfast_modes` and :func:`fowtfd_modes`.
    min_share : float
        OpenFAST candidates: modes whose platform and rotor states hold at least this share of
        the participation.
    fmax : float
        Candidates up to this natural frequency [Hz].
    min_mac : float
        A pair with a lower MAC is reported unmatched (``openfast_name`` None): OpenFAST has no
        mode of that shape and type.  Oscillatory (complex) modes pair only with oscillatory ones,
        real with real.
    rotor_modes : list of dict, optional
        OpenFAST's candidates for the rotor-speed mode (default ``of_modes``;
        :func:`openfast_rotor_modes`: without the azimuth's coupling).

    Returns
    -------
    list of dict
        Per fowtfd mode (the one with the largest participation of each of ``rotor`` and the six
        DOFs): both frequencies and damping ratios, the MAC, the frequency error
        (fowtfd - OpenFAST) / OpenFAST and the damping difference.
    """
    keys = PLATFORM + ("rotor",)
    fw = []
    for d in PLATFORM:
        own = [m for m in fw_modes if m["name"] == d]
        if own:
            fw.append(max(own, key=lambda m: m["participation"][d]))
    cand = [m for m in of_modes if 1e-6 < m["frequency_hz"] <= fmax
            and sum(m["participation"].get(d, 0.0) for d in PLATFORM) >= min_share]
    rotor = _match_rotor(of_modes if rotor_modes is None else rotor_modes, fw_modes)
    if not fw or not cand:
        return rotor
    osc = lambda m: abs(m["eigenvalue"][1]) > 1e-9        # an oscillatory (complex) mode
    M = np.array([[_mac(a["shared"], b["shared"]) if osc(a) == osc(b) else 0.0 for b in cand]
                  for a in fw])
    rows, cols = linear_sum_assignment(-M)
    out = [{"mode": a["name"], "openfast_name": None, "mac": 0.0,
            "fowtfd_frequency_hz": a["frequency_hz"], "fowtfd_damping_ratio": a["damping_ratio"]}
           for i, a in enumerate(fw) if i not in rows]
    for i, j in zip(rows, cols):
        a, b = fw[i], cand[j]
        if M[i, j] < min_mac:
            out.append({"mode": a["name"], "openfast_name": None, "mac": float(M[i, j]),
                        "fowtfd_frequency_hz": a["frequency_hz"],
                        "fowtfd_damping_ratio": a["damping_ratio"]})
            continue
        out.append({"mode": a["name"], "openfast_name": b["name"], "mac": float(M[i, j]),
                    "openfast_frequency_hz": b["frequency_hz"],
                    "fowtfd_frequency_hz": a["frequency_hz"],
                    "frequency_error": (a["frequency_hz"] - b["frequency_hz"]) / b["frequency_hz"],
                    "openfast_damping_ratio": b["damping_ratio"],
                    "fowtfd_damping_ratio": a["damping_ratio"],
                    "damping_difference": a["damping_ratio"] - b["damping_ratio"]})
    return sorted(out + rotor, key=lambda r: keys.index(r["mode"]))


def _pair(a: dict, b: dict, mac: float) -> dict:
    return {"mode": a["name"], "openfast_name": b["name"], "mac": mac,
            "openfast_frequency_hz": b["frequency_hz"], "fowtfd_frequency_hz": a["frequency_hz"],
            "frequency_error": (a["frequency_hz"] - b["frequency_hz"]) / b["frequency_hz"],
            "openfast_damping_ratio": b["damping_ratio"], "fowtfd_damping_ratio": a["damping_ratio"],
            "damping_difference": a["damping_ratio"] - b["damping_ratio"]}


def _match_rotor(of_modes, fw_modes) -> list[dict]:
    """fowtfd's rotor-speed mode (real) against OpenFAST's real mode with the largest
    participation of the generator DOF (its rotor speed), not counting the azimuth integrator
    (natural frequency below 1e-3 Hz); ``mac`` holds that participation."""
    fw = [m for m in fw_modes if m["name"] == "rotor"]
    of = [m for m in of_modes if abs(m["eigenvalue"][1]) <= 1e-9 and m["frequency_hz"] > 1e-3]
    if not fw or not of:
        return []
    a = max(fw, key=lambda m: m["participation"]["rotor"])
    b = max(of, key=lambda m: m["participation"].get("rotor", 0.0))
    return [_pair(a, b, float(b["participation"].get("rotor", 0.0)))]


def frequency_response(A, B, C, D, freqs_hz) -> np.ndarray:
    """``C (j 2 pi f I - A)^-1 B + D`` (shape ``(len(f), outputs, inputs)``): by sparse LU per
    frequency for a large sparse ``A`` (OpenFAST's, mostly MoorDyn's banded node states), else
    through the eigen-decomposition of ``A``, checked against a direct solve at the band's ends
    (falling back to direct solves where they differ by more than 1e-6)."""
    s = 2j * np.pi * np.asarray(freqs_hz, float)
    if A.shape[0] > 300:
        As, eye = sp.csc_matrix(A), sp.identity(A.shape[0], format="csc")
        return np.array([C @ splu((z * eye - As).tocsc()).solve(B.astype(complex)) + D for z in s])
    lam, V = np.linalg.eig(A)
    W, CV = np.linalg.solve(V, B), C @ V
    H = np.einsum("ok,fk,ki->foi", CV, 1.0 / (s[:, None] - lam[None, :]), W) + D[None]
    n = A.shape[0]
    for k in (0, len(s) - 1):
        ref = C @ np.linalg.solve(s[k] * np.eye(n) - A, B) + D
        if np.abs(ref - H[k]).max() > 1e-6 * max(np.abs(ref).max(), 1e-30):
            return np.array([C @ np.linalg.solve(z * np.eye(n) - A, B) + D for z in s])
    return H


def _db(h) -> np.ndarray:
    return 20 * np.log10(np.maximum(np.abs(h), 1e-300))


def bode_differences(ref: OpenFASTLinear, lin, n: int = 60) -> dict:
    """Per path of :data:`PATHS`: fowtfd's and OpenFAST's magnitudes [dB, SI units] on ``n``
    log-spaced frequencies over :data:`BAND_HZ`, and the largest |difference|."""
    f = np.geomspace(*BAND_HZ, n)
    usable = {p: v for p, v in PATHS.items() if v[2] in ref.input_keys}
    i_in = [ref.input_keys.index(v[2]) for v in usable.values()]
    i_out = [next(i for i, s in enumerate(ref.output_names) if s.startswith(v[3]))
             for v in usable.values()]
    Hof = frequency_response(ref.A, ref.B[:, i_in], ref.C[i_out], ref.D[np.ix_(i_out, i_in)], f)
    fi = [lin.input_names.index(v[0]) for v in usable.values()]
    fo = [lin.output_names.index(v[1]) for v in usable.values()]
    Hfw = frequency_response(lin.A, lin.B[:, fi], lin.C[fo], lin.D[np.ix_(fo, fi)], f)
    out = {"frequency_hz": f.tolist()}
    for k, (p, v) in enumerate(usable.items()):
        a, b = _db(Hfw[:, k, k]), _db(Hof[:, k, k] * v[4])
        out[p] = {"fowtfd_db": a.tolist(), "openfast_db": b.tolist(),
                  "max_abs_difference_db": float(np.max(np.abs(a - b))),
                  "frequency_of_max_hz": float(f[np.argmax(np.abs(a - b))]),
                  "median_abs_difference_db": float(np.median(np.abs(a - b))),
                  # where OpenFAST's response is within 40 dB of its largest in the band
                  "max_abs_difference_db_significant": float(np.max(np.abs(a - b)[
                      b >= b.max() - SIGNIFICANT_DB]))}
    return out


def _region2_slope(ref: OpenFASTLinear) -> float:
    """dT/dOmega [N m s/rad] of ServoDyn's simple variable-speed law at the reference's rotor
    speed: ``2 k Omega`` in region 2 (below ``VS_RtGnSp/(1 + VS_SlPc/100)``), else 0 (region 3,
    constant torque; ServoDyn.f90 of v4.1.2)."""
    edits = {k: v for m, k, v in json.loads(ref.attrs["deck_edits"]) if m == "SrvD"}
    rpm = ref.rotor_speed_rad_s * 30 / math.pi
    if not edits or rpm >= float(edits["VS_RtGnSp"]) / (1 + float(edits["VS_SlPc"]) / 100):
        return 0.0
    k = float(edits["VS_Rgn2K"]) * (30 / math.pi) ** 2      # N m / rpm^2 -> N m / (rad/s)^2
    return 2 * k * ref.rotor_speed_rad_s


def openfast_rotor_state(ref: OpenFASTLinear) -> tuple[float, float, float]:
    """OpenFAST's open-loop operating point: (rotor speed [rad/s], blade pitch [rad], generator
    torque [N m]), the rotor speed averaged over the linearization azimuths, the pitch and torque
    its ``ED BldPitch1`` and ``SrvD GenTq`` outputs' operating point."""
    y = {s.split(",")[0]: v for s, v in zip(ref.output_names, ref.y_op)}
    return (ref.rotor_speed_rad_s, math.radians(float(y["ED BldPitch1"])),
            1e3 * float(y["SrvD GenTq"]))


def fowtfd_model(config, ref: OpenFASTLinear, ident=None, same_operating_point: bool = True):
    """fowtfd's linear model at the reference's wind: drag off, no slow-drift inputs, at
    OpenFAST's rotor speed, blade pitch and generator torque (``same_operating_point``; else
    fowtfd's own controller steady state) and below rated the reference's generator-torque slope
    closing the torque input (module docstring)."""
    from ..linearize import linearize  # lazy: CasADi model build

    rotor = openfast_rotor_state(ref) if same_operating_point else None
    lin = linearize(config, ref.wind_speed, ident=ident, drag_linearization="none",
                    slow_drift=False, rotor_operating_point=rotor)
    slope = _region2_slope(ref)
    if slope:
        A = lin.A.copy()
        A[:, lin.state_names.index("rotor_speed")] += \
            lin.B[:, lin.input_names.index("generator_torque")] * slope
        lin = dataclasses.replace(lin, A=A, meta={**lin.meta, "generator_torque_slope_Nms": slope})
    return lin


def without_azimuth(ref: OpenFASTLinear) -> np.ndarray:
    """OpenFAST's A with the rotor azimuth's column zeroed.  In the azimuth-averaged MBC model the
    azimuth (``DOF_GeAz``) reaches only the blade rows (measured: 20-28 s^-2 into the flap and
    edge accelerations, nothing into the platform or the rotor speed): an advance of the rotor
    against the MBC's reference azimuth turns the blades' cyclic gravity sag with it.  Through
    the rotor speed it closes a loop that pairs the rotor-speed root with a slow azimuth root
    (8 m/s: 0.0128 and 0.0051 Hz, against 0.0196 Hz alone); a rotor in steady wind has no
    restoring moment on its azimuth, and fowtfd has no azimuth state, so the rotor mode is
    compared without it (issue 27, item 4)."""
    A = ref.A.copy()
    az = _ed_index(ref.state_names)["rotor"][0]
    A[:, az] = 0.0
    return A


def openfast_rotor_modes(ref: OpenFASTLinear, near_hz: float, k: int = 8) -> list[dict]:
    """OpenFAST's real modes near ``near_hz`` [Hz] of :func:`without_azimuth`'s A (sparse
    shift-invert, the left eigenvectors by one inverse iteration each), with their rotor-speed
    participation ``|v_i w_i| / sum |v w|`` (``participation["rotor"]``)."""
    from scipy.sparse.linalg import eigs

    A = sp.csc_matrix(without_azimuth(ref))
    ed = _ed_index(ref.state_names)
    i_rot = ed["rotor"][1]
    lam, V = eigs(A, k=k, sigma=-2 * math.pi * near_hz)
    eye = sp.identity(A.shape[0], format="csc")
    rng = np.random.default_rng(0)
    out = []
    for l, v in zip(lam, V.T):
        if abs(l.imag) > 1e-9 * max(1.0, abs(l)) or l.real >= 0:
            continue
        lu = splu((A - (l.real * (1 + 1e-7)) * eye).T.tocsc())
        w = rng.normal(size=A.shape[0])
        for _ in range(3):
            w = lu.solve(w)
            w /= np.linalg.norm(w)
        P = np.abs(v.real * w)
        out.append({"name": "rotor", "eigenvalue": [float(l.real), 0.0],
                    "frequency_hz": abs(l.real) / (2 * math.pi), "damping_ratio": 1.0,
                    "participation": {"rotor": float(P[i_rot] / P.sum())}})
    return out


def compare_wind(ref: OpenFASTLinear, lin, of_modes=None) -> dict:
    """One reference against fowtfd's model: matched modes (the rotor's on OpenFAST's model
    without the azimuth coupling, :func:`without_azimuth`), OpenFAST's tower and blade modes,
    fowtfd's tower modes, Bode differences."""
    of_modes = openfast_modes(ref) if of_modes is None else of_modes
    flex = [{k: m[k] for k in ("name", "frequency_hz", "damping_ratio")} for m in of_modes
            if m["name"].startswith(("tower", "flap", "edge"))]
    fw_modes = fowtfd_modes(lin, fmax=3.0)
    return {"wind_speed_m_s": ref.wind_speed, "rigid": ref.rigid, "variant": ref.variant,
            "openfast_rotor_speed_rpm": ref.rotor_speed_rad_s * 30 / math.pi,
            "fowtfd_rotor_speed_rpm": lin.operating_point["rotor_speed_rpm"],
            "modes": match_modes(of_modes, fw_modes, rotor_modes=openfast_rotor_modes(
                ref, next(m["frequency_hz"] for m in fw_modes if m["name"] == "rotor"))),
            "openfast_flexible_modes": flex,
            "fowtfd_tower_modes": [{k: m[k] for k in ("name", "frequency_hz", "damping_ratio")}
                                   for m in fw_modes if m["name"].startswith("tower_")],
            "bode": bode_differences(ref, lin)}


def _steady_rpm(config, wind: float) -> float:
    """fowtfd's own steady rotor speed [rpm] at ``wind`` (its controller's operating point)."""
    from ..models.rotor.operating import operating_point  # lazy: CasADi rotor build

    return operating_point(config, wind).rotor_speed_rad_s * 30 / math.pi


def compare_linearizations(config, data_dir, ident=None, files=None) -> list[dict]:
    """Every committed reference (``lin_*.h5`` in ``data_dir``, or ``files``) against fowtfd's
    model of ``config`` at its wind (one fowtfd linearization per wind)."""
    paths = sorted(Path(data_dir).glob("lin_*.h5")) if files is None else [Path(p) for p in files]
    cache, out = {}, []
    for p in paths:
        ref = load_reference(p)
        if ref.wind_speed not in cache:
            cache[ref.wind_speed] = fowtfd_model(config, ref, ident=ident)
        row = compare_wind(ref, cache[ref.wind_speed])
        row["file"] = p.name
        row["fowtfd_steady_rotor_speed_rpm"] = _steady_rpm(config, ref.wind_speed)
        out.append(row)
    return sorted(out, key=lambda r: (r["variant"], r["wind_speed_m_s"]))


def mode_rows(results) -> list[str]:
    """Markdown table rows: wind, DOF set, mode, frequencies, error, damping ratios, MAC."""
    rows = [("| U [m/s] | OpenFAST DOFs | mode | OpenFAST f [Hz] | fowtfd f [Hz] | error | "
            "OpenFAST zeta | fowtfd zeta | difference | MAC |"), "|" + " --- |" * 10]
    for r in results:
        for m in r["modes"]:
            if m["openfast_name"] is None:
                rows.append(f"| {r['wind_speed_m_s']:g} | {r['variant']} | {m['mode']} | none "
                            f"(best MAC {m['mac']:.2f}) | {m['fowtfd_frequency_hz']:.4f} | - | - | "
                            f"{m['fowtfd_damping_ratio']:.3f} | - | - |")
                continue
            rows.append(f"| {r['wind_speed_m_s']:g} | {r['variant']} | "
                        f"{m['mode']} | {m['openfast_frequency_hz']:.4f} | "
                        f"{m['fowtfd_frequency_hz']:.4f} | {100 * m['frequency_error']:+.1f} % | "
                        f"{m['openfast_damping_ratio']:.3f} | {m['fowtfd_damping_ratio']:.3f} | "
                        f"{m['damping_difference']:+.3f} | {m['mac']:.2f} |")
    return rows
