r"""Where fowtfd's linear model and OpenFAST's linearization differ, part by part (issue 27, item 4).

Both linear models (:mod:`.openfast_linear`: OpenFAST's MBC-transformed, azimuth-averaged
``.lin`` of the VolturnUS-S, fowtfd's ``linearize`` of the imported deck at OpenFAST's operating
point) are brought to the same 13 states ``[Omega, xi' (6), xi (6)]`` by **residualization**
(singular perturbation at zero frequency, Skogestad and Postlethwaite 2005, sec. 11.4): every
other state ``x_f`` is set to its quasi-static value ``x_f = -A_ff^{-1} (A_fs x_s + B_f u)``.
On OpenFAST's side those are the blade and tower DOFs (0.25-0.9 Hz), MoorDyn's 882 line-node
states and HydroDyn's radiation states; on fowtfd's the tower modes and the radiation states.
The wave-excitation states (driven by the wave input alone) and OpenFAST's azimuth (its MBC
columns couple it only to the blade rows) are dropped.  The reduced models keep the platform
modes within a few percent of the full ones (checked by the tests), so their blocks are each
model's parts in the same coordinates:

* ``A_vq = -M^{-1} K`` (restoring: hydrostatics, mooring, gravity, aerodynamic stiffness),
* ``A_vv = -M^{-1} C`` (damping: the rotor's aerodynamic damping; radiation is residualized
  at zero frequency, where its damping vanishes),
* the rotor row ``[dQ/dOmega, dQ/dxi', dQ/dxi] / J`` and column ``M^{-1} dF/dOmega``,
* ``B`` (wind, pitch, torque).

:func:`part_swaps` puts one of fowtfd's blocks into OpenFAST's reduced model and recomputes the
modes: the block that moves OpenFAST's mode onto fowtfd's is where the difference is.
:func:`platform_mass` recovers each model's platform mass matrix ``M`` (with added mass at
infinite frequency and the other DOFs free) from the radiation coupling ``A_{v,r} = -M^{-1} C_r``
and the radiation model's output matrix (OpenFAST: the deck's ``HydroData/*.ss`` file, which
HydroDyn reads; fowtfd: its identification), so that ``K = -M A_vq`` and the aerodynamic
derivatives are compared in SI units (:func:`parts`).
"""

from __future__ import annotations

import math
from pathlib import Path

import casadi as ca
import numpy as np

from ..models.mooring.system import line_set, mooring_loads
from .openfast_linear import PLATFORM, OpenFASTLinear, _ed_index

__all__ = [
    "INPUTS",
    "fowtfd_mooring_stiffness",
    "hydrostatic_stiffness_hst",
    "part_swaps",
    "parts",
    "platform_mass",
    "read_ss_radiation",
    "reduced_fowtfd",
    "reduced_modes",
    "reduced_openfast",
]

#: the reduced models' inputs, in this order
INPUTS = ("blade_pitch", "wind_speed", "generator_torque")
_R, _V, _Q = [0], list(range(1, 7)), list(range(7, 13))
#: the blocks :func:`part_swaps` exchanges (rows, columns of the 13-state reduced A)
BLOCKS = {"restoring (A_vq)": [(_V, _Q)], "damping (A_vv)": [(_V, _V)],
          "rotor (row and column)": [(_R, _R + _V + _Q), (_V, _R)]}


def _residualize(A, B, keep, drop=()):
    """``(A_r, B_r)`` on the states ``keep`` with every other state (but ``drop``, removed)
    quasi-static: ``A_ss - A_sf A_ff^{-1} A_fs``, ``B_s - A_sf A_ff^{-1} B_f``."""
    n = A.shape[0]
    f = np.setdiff1d(np.arange(n), list(keep) + list(drop))
    X = np.linalg.solve(A[np.ix_(f, f)], np.hstack([A[np.ix_(f, keep)], B[f]]))
    Ar = A[np.ix_(keep, keep)] - A[np.ix_(keep, f)] @ X[:, :len(keep)]
    Br = B[keep] - A[np.ix_(keep, f)] @ X[:, len(keep):]
    return Ar, Br


def reduced_openfast(ref: OpenFASTLinear):
    """OpenFAST's model on ``[rotor speed, platform velocities (6), platform displacements (6)]``
    (module docstring) and its ``B`` for :data:`INPUTS` (OpenFAST's SI state units: rad, rad/s)."""
    ed = _ed_index(ref.state_names)
    keep = [ed["rotor"][1]] + [ed[d][1] for d in PLATFORM] + [ed[d][0] for d in PLATFORM]
    drop = [ed["rotor"][0]] + [i for i, s in enumerate(ref.state_names) if s.startswith("HD Exctn")]
    B = ref.B[:, [ref.input_keys.index(k) for k in INPUTS]]
    return _residualize(ref.A, B, keep, drop)


def reduced_fowtfd(lin):
    """fowtfd's linear model on the same 13 states and inputs as :func:`reduced_openfast`."""
    n = list(lin.state_names)
    keep = [n.index("rotor_speed")] + [n.index(f"{d}_rate") for d in PLATFORM] \
        + [n.index(d) for d in PLATFORM]
    drop = [i for i, s in enumerate(n) if s.startswith("excitation_")]
    B = lin.B[:, [lin.input_names.index(k) for k in INPUTS]]
    return _residualize(lin.A, B, keep, drop)


def reduced_modes(A) -> dict:
    """The modes of a 13-state reduced ``A``: per platform DOF the oscillatory mode of largest
    displacement in it (rotations times 150 m), ``(natural frequency [Hz], damping ratio)``, and
    ``rotor``: the real mode of largest rotor-speed share."""
    lam, V = np.linalg.eig(A)
    out, best = {}, {}
    for l, v in zip(lam, V.T):
        f = abs(l) / (2 * math.pi)
        if abs(l.imag) <= 1e-9:
            share = abs(v[0]) / np.abs(v).sum()
            if l.real < 0 and share > best.get("rotor", 0.0):
                best["rotor"], out["rotor"] = share, (f, 1.0)
            continue
        if l.imag < 0:
            continue
        w = np.abs(v[7:13]) * np.array([1, 1, 1, 150, 150, 150])
        d = PLATFORM[int(np.argmax(w))]
        share = w.max() / w.sum()
        if share > best.get(d, 0.0):
            best[d], out[d] = share, (f, float(-l.real / abs(l)))
    return out


def part_swaps(of_red, fw_red) -> dict:
    """OpenFAST's reduced modes, fowtfd's, and OpenFAST's with each of fowtfd's
    :data:`BLOCKS` in place of its own (``{name: reduced_modes}``)."""
    Ao, Af = of_red[0], fw_red[0]
    out = {"openfast": reduced_modes(Ao), "fowtfd": reduced_modes(Af)}
    for name, blocks in BLOCKS.items():
        A = Ao.copy()
        for r, c in blocks:
            A[np.ix_(r, c)] = Af[np.ix_(r, c)]
        out[f"openfast with fowtfd's {name}"] = reduced_modes(A)
    return out


def read_ss_radiation(path: str | Path):
    """``(A, B, C)`` of a radiation state-space file (SS_Fitting's ``.ss``, as HydroDyn's
    ``SS_Radiation`` reads it: a title, the enabled DOFs, the number of states, the states per
    DOF, then A (n x n), B (n x 6) and C (6 x n) row by row)."""
    lines = Path(path).read_text().splitlines()
    n = int(lines[2].split()[0])
    v = np.array(" ".join(lines[4:]).split(), float)
    if v.size != n * n + 12 * n:
        raise ValueError(f"{path}: {v.size} numbers, expected {n * n + 12 * n} for {n} states")
    return (v[:n * n].reshape(n, n), v[n * n:n * n + 6 * n].reshape(n, 6),
            v[n * n + 6 * n:].reshape(6, n))


def platform_mass(A_vr: np.ndarray, C_r: np.ndarray) -> np.ndarray:
    """The 6x6 platform mass matrix ``M`` [kg, kg m, kg m^2] (inertia, added mass at infinite
    frequency, the other DOFs free) from the radiation coupling ``A_vr`` (platform accelerations
    per radiation state, 6 x n) and the radiation model's output matrix ``C_r`` (6 x n):
    ``A_vr = -+ M^{-1} C_r`` solved by least squares; the sign (each code's convention for the
    memory force) is the one that makes ``M`` positive definite."""
    X = A_vr @ np.linalg.pinv(C_r)
    X = X if np.trace(X) > 0 else -X
    return np.linalg.inv(X)


def _openfast_mass(ref: OpenFASTLinear, ss_file) -> np.ndarray:
    ed = _ed_index(ref.state_names)
    rad = [i for i, s in enumerate(ref.state_names) if s.startswith("HD Rdtn")]
    return platform_mass(ref.A[np.ix_([ed[d][1] for d in PLATFORM], rad)], read_ss_radiation(ss_file)[2])


def _fowtfd_mass(lin, C_r) -> np.ndarray:
    n = list(lin.state_names)
    sl = lin.blocks["radiation"]
    return platform_mass(lin.A[np.ix_([n.index(f"{d}_rate") for d in PLATFORM],
                                      range(sl.start, sl.stop))], C_r)


def _derivatives(M, A, B) -> dict:
    """SI parts of one reduced model with platform mass ``M``."""
    J = -1.0 / B[0, 2]                       # generator torque on the rotor: -1/J
    K = -M @ A[np.ix_(_V, _Q)]
    C = -M @ A[np.ix_(_V, _V)]
    F_omega = M @ A[_V, 0]                   # the platform load per rotor speed
    F_u = M @ B[_V, :]                       # ... per pitch, wind, torque
    return {"M": M, "K": K, "C": C, "rotor_inertia_kg_m2": J,
            "dQ_dOmega_Nms": A[0, 0] * J, "dQ_dU_Ns": B[0, 1] * J, "dQ_dpitch_Nm": B[0, 0] * J,
            "dT_dOmega_Ns": F_omega[0], "dT_dU_Ns_m": F_u[0, 1], "dT_dpitch_N": F_u[0, 0],
            "dMy_dOmega_Nms": F_omega[4]}


def fowtfd_mooring_stiffness(config, pose) -> np.ndarray:
    """fowtfd's quasi-static mooring stiffness ``-dF_moor/dxi`` (6x6, CasADi's exact Jacobian of
    :func:`fowtfd.models.mooring.system.mooring_loads` through the implicit catenary) at ``pose``,
    the lines intact."""
    lines = line_set(config)
    x = ca.MX.sym("pose", 6)
    fault = ca.DM(np.concatenate([np.ones(lines.n_lines), np.zeros(lines.n_lines)]))
    F = mooring_loads(lines, x, fault)["force_6dof"]
    return -np.asarray(ca.Function("K_moor", [x], [ca.jacobian(F, x)])(np.asarray(pose, float)))


def hydrostatic_stiffness_hst(path: str | Path, rho: float, g: float, ulen: float = 1.0) -> np.ndarray:
    """HydroDyn's hydrostatic restoring (6x6) from WAMIT's ``.hst`` file (``i j C_ij``,
    non-dimensional): ``rho g C ulen^k`` with ``k`` = 2 (heave), 3 (heave-rotation), 4
    (rotations) (WAMIT User Manual v7, sec. 4.2)."""
    K = np.zeros((6, 6))
    for line in Path(path).read_text().splitlines():
        if line.strip():
            i, j, c = line.split()
            i, j = int(i) - 1, int(j) - 1
            k = 2 + (i >= 3) + (j >= 3)
            K[i, j] = rho * g * float(c) * ulen ** k
    return K


def parts(ref: OpenFASTLinear, lin, ss_file, C_r, config=None) -> dict:
    """Each part of OpenFAST's and fowtfd's reduced models in SI units: the platform mass matrix
    ``M``, restoring ``K = -M A_vq``, damping ``C = -M A_vv``, the rotor inertia
    ``J = -1/B[Omega, torque]``, the aerodynamic derivatives (torque and thrust per rotor speed,
    wind and pitch: ``J A[Omega, Omega]``, ``J B[Omega, .]``, the surge component of
    ``M A[v, Omega]`` and ``M B[v, .]``).  ``ss_file``: the deck's radiation ``.ss``; ``C_r``:
    fowtfd's radiation output matrix (its identification's ``radiation.C``).  With ``config``
    also fowtfd's mooring stiffness (``K_mooring``) and OpenFAST's mooring stiffness inferred
    as its restoring minus fowtfd's non-mooring restoring (``K_mooring_inferred``: hydrostatics,
    gravity and aerodynamic stiffness taken as fowtfd's, which the tests hold against
    HydroDyn's ``.hst`` and ElastoDyn's masses)."""
    of, fw = reduced_openfast(ref), reduced_fowtfd(lin)
    out = {"openfast": _derivatives(_openfast_mass(ref, ss_file), *of),
           "fowtfd": _derivatives(_fowtfd_mass(lin, C_r), *fw), "swaps": part_swaps(of, fw)}
    if config is not None:     # fowtfd's mooring share, and OpenFAST's if the rest were fowtfd's
        n = list(lin.state_names)
        Km = fowtfd_mooring_stiffness(config, [lin.x_op[n.index(d)] for d in PLATFORM])
        out["fowtfd"]["K_mooring"] = Km
        out["openfast"]["K_mooring_inferred"] = out["openfast"]["K"] - out["fowtfd"]["K"] + Km
    return out
