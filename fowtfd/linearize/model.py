r"""The wave-excited linear model (the paper's eq. ssmodel) by exact linearization.

At the steady operating point of a mean wind speed (:mod:`fowtfd.models.steady`) the nonlinear
model ``x' = f(x, u, d, p)`` (:mod:`fowtfd.models.fowt`) is differentiated by CasADi, through the
mooring's implicit catenary, into

* ``A_1 = df/dx``, ``B_1 = df/du`` (structural states ``[Omega, xi' (6), xi (6)]``; open loop
  ``u = [blade pitch, wind speed, generator torque]``),
* ``B_2 = df/dmu`` and ``B_3 = df/dF_wave``, the columns of the radiation-memory and wave loads,

and the identified hydrodynamics (:mod:`fowtfd.identify`) are appended as in the paper:

.. math::  \begin{bmatrix}\dot x_s\\ \dot x_r\\ \dot x_w\end{bmatrix} =
    \begin{bmatrix}A_1 & B_2 C_r & B_3 C_w\\ [0\ B_r\ 0] & A_r & 0\\ 0 & 0 & A_w\end{bmatrix}
    \begin{bmatrix}x_s\\ x_r\\ x_w\end{bmatrix} +
    \begin{bmatrix}B_1 & B_3 D_w\\ 0 & 0\\ 0 & B_w\end{bmatrix}
    \begin{bmatrix}u\\ \eta(t + t_d)\end{bmatrix}

``B_r`` acts on the platform velocities.  The model uses the infinite-frequency added mass *plus*
the identification's ``added_mass_inf_correction`` (the radiation fit's high-frequency term).  The
wave input is the elevation at the platform ``t_d = delay_s`` seconds **ahead** (the excitation
model is causal only with that preview, :mod:`fowtfd.identify.excitation`), named
``wave_elevation_preview``.  Every state, input and output is a deviation from the operating
point (``x_op``, ``u_op``, ``y_op``).  A plant with Newman's slow drift
(``[plant] second_order = "newman"``) adds the drift's load as known inputs ``slow_drift_<dof>``
(``B_3``'s columns), computed from the preview
(:class:`fowtfd.models.hydro.qtf.SlowDriftFilter`).  Outputs by default the paper's: rotor
speed, surge, pitch (``C`` selects them, ``D = 0``); any output of the nonlinear model can be
asked for.

``[linearize] excitation_heading = "sea"`` replaces the identification's excitation model by the
one at the wind sea's mean heading ``[sea] heading_deg`` (:mod:`fowtfd.identify.heading`: every
DOF the heading loads, its own preview ``delay_s``); the default, the database's own heading, is
the paper's model unchanged.

``closed_loop=True`` linearizes the model with the baseline controller's four states instead
(inputs: wind speed and the wave preview), for studies of the controller's effect on the modes.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import h5py
import numpy as np
import scipy.io
import scipy.linalg

from ..config import Config, load_config
from ..errors import InputError
from ..identify import identification_for, load_identification
from ..identify.heading import at_heading
from ..io import atomic_path, dataset, provenance
from ..models.composed import composed_jacobian
from ..models.fowt import DOFS, POSE, RATES, FowtModel, fowt_model
from ..models.hydro.database import database_for
from ..models.hydro.headings import heading_table_for
from ..models.hydro.qtf import drift_dofs, drift_input_names, load_mean_drift
from ..models.mooring.faults import fault_parameters
from ..models.steady import steady_state
from .drag import stochastic_damping
from .names import PAPER_OUTPUTS, WAVE_INPUT

__all__ = ["LinearModel", "linearize", "PAPER_OUTPUTS", "mode_table"]



@dataclass(frozen=True)
class LinearModel:
    """``dx/dt = A x + B u``, ``y = C x + D u`` about an operating point; named signals."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    output_names: tuple[str, ...]
    x_op: np.ndarray
    u_op: np.ndarray
    y_op: np.ndarray
    wind_speed_m_s: float
    delay_s: float
    operating_point: dict
    closed_loop: bool = False
    blocks: dict = field(default_factory=dict)     # name -> slice of the state vector
    meta: dict = field(default_factory=dict)
    noise_input: np.ndarray | None = None          # (n, 7) process noise; None: states 0..6
    noise_floor_shape: np.ndarray | None = None    # (n, n) the state floor's shape; None: I

    @property
    def n_states(self) -> int:
        return self.A.shape[0]

    def to_statespace(self):
        """A python-control ``StateSpace`` with the signal names."""
        import control  # lazy: start-up time (python-control takes about a second to import)
        return control.ss(self.A, self.B, self.C, self.D, states=list(self.state_names),
                          inputs=list(self.input_names), outputs=list(self.output_names),
                          name=f"fowtfd_{self.wind_speed_m_s:g}mps")

    def discretize(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """Zero-order-hold ``(A_d, B_d)`` at sample time ``dt`` (matrix exponential of the
        augmented ``[[A, B], [0, 0]]``): exact for inputs held over each sample."""
        n, m = self.B.shape
        M = np.zeros((n + m, n + m))
        M[:n, :n], M[:n, n:] = self.A, self.B
        E = scipy.linalg.expm(M * dt)
        return E[:n, :n], E[:n, n:]

    def simulate(self, u: np.ndarray, dt: float, x0: np.ndarray | None = None) -> np.ndarray:
        """Outputs (N, p) for input deviations ``u`` (N, m) held over samples of ``dt``
        (ZOH), from ``x0`` (default the operating point: zero deviation)."""
        Ad, Bd = self.discretize(dt)
        u = np.asarray(u, float)
        x = np.zeros(self.n_states) if x0 is None else np.array(x0, float)
        y = np.empty((len(u), self.C.shape[0]))
        for k in range(len(u)):
            y[k] = self.C @ x + self.D @ u[k]
            x = Ad @ x + Bd @ u[k]
        return y

    def modes(self) -> list[dict]:
        return mode_table(self.A, self.state_names, self.blocks)

    def summary(self) -> dict:
        """The model in a JSON-able dict.  ``stable``: every eigenvalue in the open left half
        plane; where not, ``unstable_modes`` (a positive real part) and ``marginal_modes``
        (a zero eigenvalue, e.g. the torque integrator a closed loop freezes above rated) say
        which."""
        modes = self.modes()
        brief = lambda m: {k: m[k] for k in ("name", "frequency_hz", "damping_ratio",
                                             "participation")}
        zero = [m for m in modes if abs(complex(*m["eigenvalue"])) <= 1e-12]
        return {"wind_speed_m_s": self.wind_speed_m_s, "states": list(self.state_names),
                "inputs": list(self.input_names), "outputs": list(self.output_names),
                "n_states": self.n_states, "delay_s": self.delay_s,
                "closed_loop": self.closed_loop, "operating_point": self.operating_point,
                "modes": [m for m in modes if m["name"] not in ("excitation", "radiation")],
                "unstable_modes": [brief(m) for m in modes
                                   if m["eigenvalue"][0] > 0 and m not in zero],
                "marginal_modes": [brief(m) for m in zero],
                **{f"{b}_states": self.blocks[b].stop - self.blocks[b].start
                   for b in ("radiation", "excitation", "balanced") if b in self.blocks},
                "stable": bool(np.all(np.linalg.eigvals(self.A).real < 0)),
                **({"drag_linearization": self.meta["drag_linearization"]}
                   if "drag_linearization" in self.meta else {})}

    # ---------------------------------------------------------------- files
    def to_hdf5(self, path: str | Path) -> Path:
        with atomic_path(path) as tmp, h5py.File(tmp, "w") as h:
            _write_matrices(h, self)
            for k in ("noise_input", "noise_floor_shape"):
                if getattr(self, k) is not None:
                    dataset(h, k, getattr(self, k), units="SI (see state_names)",
                            description=_DESCRIPTIONS[k])
            _write_names(h, self)
            h.attrs.update({"wind_speed_m_s": self.wind_speed_m_s, "delay_s": self.delay_s,
                            "closed_loop": self.closed_loop,
                            "operating_point": json.dumps(self.operating_point),
                            "blocks": json.dumps({k: [v.start, v.stop]
                                                  for k, v in self.blocks.items()}),
                            "meta": json.dumps(self.meta),
                            "units": "SI: rad, rad/s, m, m/s, N, N m; deviations from the "
                                     "operating point", **provenance()})
        return Path(path)

    @classmethod
    def from_hdf5(cls, path: str | Path) -> "LinearModel":
        with h5py.File(path, "r") as h:
            arr = {k: h[k][()] for k in ("A", "B", "C", "D", "x_op", "u_op", "y_op")}
            for k in ("noise_input", "noise_floor_shape"):
                if k in h:
                    arr[k] = h[k][()]
            names = {k: tuple(v.decode() if isinstance(v, bytes) else str(v) for v in h[k][()])
                     for k in ("state_names", "input_names", "output_names")}
            a = dict(h.attrs)
        return cls(**arr, **names, wind_speed_m_s=float(a["wind_speed_m_s"]),
                   delay_s=float(a["delay_s"]), closed_loop=bool(a["closed_loop"]),
                   operating_point=json.loads(a["operating_point"]),
                   blocks={k: slice(*v) for k, v in json.loads(a["blocks"]).items()},
                   meta=json.loads(a.get("meta", "{}")))

    def to_mat(self, path: str | Path) -> Path:
        """MATLAB file with A, B, C, D, x_op, u_op, y_op and the names as cell arrays."""
        data = {k: getattr(self, k) for k in ("A", "B", "C", "D", "x_op", "u_op", "y_op")}
        for k in ("state_names", "input_names", "output_names"):
            data[k] = np.array(getattr(self, k), dtype=object)
        data["wind_speed_m_s"] = self.wind_speed_m_s
        data["delay_s"] = self.delay_s
        with atomic_path(path) as tmp:
            with open(tmp, "wb") as fh:
                scipy.io.savemat(fh, data)
        return Path(path)


def dominant_groups(A: np.ndarray, blocks: dict, state_names=()):
    """Eigen-decomposition of ``A`` and, per eigenvalue, the group of states with the largest
    participation factor ``|v_i w_i|``: ``(lam, V, names, shares)``.  A tower or blade mode in
    ``state_names`` (``tower_fa1`` and ``tower_fa1_rate``) is a group of its own."""
    lam, V = np.linalg.eig(A)
    P = np.abs(V * np.linalg.inv(V).T)        # participation of state i in mode k: P[i, k]
    groups = {"rotor": [0]}
    for k, d in enumerate(DOFS):
        groups[d] = [RATES.start + k, POSE.start + k]
    names = list(state_names)
    for name in names:
        if name.startswith(("tower_", "blade_")) and f"{name}_rate" in names:
            groups[name] = [names.index(f"{name}_rate"), names.index(name)]
    for name, sl in blocks.items():
        if name != "structural":
            groups[name] = list(range(sl.start, sl.stop))
    names, shares = [], []
    for k in range(len(lam)):
        part = {g: float(P[idx, k].sum()) for g, idx in groups.items()}
        name = max(part, key=part.get)
        names.append(name)
        shares.append(part[name] / sum(part.values()))
    return lam, V, names, shares


def mode_table(A: np.ndarray, state_names, blocks: dict) -> list[dict]:
    """Eigenvalues of ``A`` as modes, each named after the group of states with the largest
    participation factor (:func:`dominant_groups`): ``rotor``, a DOF (its velocity and
    position), a tower mode (``tower_fa1``, ...), ``controller``, ``radiation`` or ``excitation``.  One entry per complex pair;
    sorted by natural frequency."""
    lam, _, names, shares = dominant_groups(A, blocks, state_names)
    out = []
    for l, name, share in zip(lam, names, shares):
        if l.imag < -1e-12:
            continue
        wn = abs(l)
        out.append({"name": name, "eigenvalue": [float(l.real), float(l.imag)],
                    "frequency_hz": float(wn / (2 * np.pi)),
                    "damped_frequency_hz": float(abs(l.imag) / (2 * np.pi)),
                    "damping_ratio": float(-l.real / wn) if wn > 0 else 1.0,
                    "participation": round(share, 4)})
    return sorted(out, key=lambda m: m["frequency_hz"])


def _drift_dofs(config, slow_drift: bool | None) -> tuple[int, ...]:
    """The DOFs of the slow-drift inputs: none unless asked for or the plant has the drift."""
    newman = config.plant.second_order == "newman"
    if slow_drift is None:
        slow_drift = newman
    if not slow_drift:
        return ()
    if not newman:
        raise InputError("slow_drift", True, "only with [plant] second_order = 'newman' "
                         "(the mean-drift coefficients)")
    return drift_dofs(load_mean_drift(config.plant.mean_drift_file))


def _jacobian_function(model: FowtModel, outputs: tuple[str, ...]) -> ca.Function:
    key = ("linearize", outputs)
    if key not in model.cache:
        x, u = ca.MX.sym("x", model.nx), ca.MX.sym("u", len(model.input_names))
        d, p = ca.MX.sym("d", 12), ca.MX.sym("p", model.n_fault)
        xdot, y = model.f(x, u, d, p)
        idx = [model.output_index(n) for n in outputs]
        ysel = ca.vertcat(*[y[i] for i in idx])
        if model.n_tower == 0:
            model.cache[key] = ca.Function(
                "linearize", [x, u, d, p],
                [ca.jacobian(xdot, x), ca.jacobian(xdot, u), ca.jacobian(xdot, d),
                 ca.jacobian(ysel, x), ca.jacobian(ysel, u), ysel])
        else:
            # the outputs' rows with the states' (one forward sweep): the accelerometer reads the
            # mooring force, and the catenary's reverse-mode derivative alone gives NaNs there
            nx = model.nx
            Jx = ca.jacobian(ca.vertcat(xdot, ysel), x)
            Ju = ca.jacobian(ca.vertcat(xdot, ysel), u)
            model.cache[key] = ca.Function(
                "linearize", [x, u, d, p],
                [Jx[:nx, :], Ju[:nx, :], ca.jacobian(xdot, d), Jx[nx:, :], Ju[nx:, :], ysel])
    return model.cache[key]


def _jacobians(model: FowtModel, outputs: tuple[str, ...], x, u, p) -> tuple[np.ndarray, ...]:
    """``(A_1, B_1, [B_3 B_2], C_x, D_u, y)`` at ``(x, u)``, no hydrodynamic input.  The rigid
    model's by :func:`_jacobian_function` (bit for bit as before); with flexible modes by the
    chain rule through the mooring (:func:`fowtfd.models.composed.composed_jacobian`: 3x
    cheaper with the blades on, equal to :func:`_jacobian_function` to rounding)."""
    if model.n_modal == 0:
        return tuple(np.asarray(v) for v in _jacobian_function(model, outputs)(
            x, u, np.zeros(12), p))
    nx, nu = model.nx, len(model.input_names)
    rows = tuple(range(nx)) + tuple(nx + model.output_index(n) for n in outputs)
    z, J = composed_jacobian(model, rows, x, u, np.zeros(12), p)
    return (J[:nx, :nx], J[:nx, nx:nx + nu], J[:nx, nx + nu:], J[nx:, :nx],
            J[nx:, nx:nx + nu], z[nx:].reshape(-1, 1))


def linearize(config: Config | None = None, wind_speed: float = 16.0, *, ident=None, db=None,
              closed_loop: bool = False, outputs: tuple[str, ...] = PAPER_OUTPUTS,
              faults=(), drag_linearization: str | None = None,
              slow_drift: bool | None = None, rotor_operating_point=None) -> LinearModel:
    """The wave-excited linear model at mean ``wind_speed`` [m/s] (module docstring).

    ``ident``: an :class:`fowtfd.identify.Identification` or an ``ident.h5`` path (default: the
    identification of ``db``, cached); ``db``: the hydrodynamic database (default: shipped).
    ``faults``: mooring faults applied (a faulted linear model, e.g. to study detectability).
    ``drag_linearization``: ``"none"`` or ``"stochastic"`` (default: the configuration's
    ``[linearize] drag_linearization``): the plant's quadratic drag dropped, or replaced by its
    equivalent linear damping (:mod:`.drag`).
    ``slow_drift`` (default: when the plant has it, ``[plant] second_order = "newman"``): the
    slow-drift load as known inputs ``slow_drift_<dof>`` after the preview, one per DOF with a
    drift (:func:`fowtfd.models.hydro.qtf.drift_dofs`), through the wave load's columns ``B_3``;
    the caller computes them from the preview
    (:func:`~fowtfd.models.hydro.qtf.slow_drift_inputs`).
    ``rotor_operating_point`` (open loop only; default: the controller's steady state):
    ``(rotor speed [rad/s], blade pitch [rad], generator torque [N m])`` to linearize at, the
    platform's pose solved there (:func:`fowtfd.models.steady.steady_state`'s ``rotor``)."""
    t0 = time.perf_counter()
    config = config if config is not None else load_config()
    drag_mode = config.linearize.drag_linearization if drag_linearization is None \
        else drag_linearization
    if drag_mode not in ("none", "stochastic"):
        raise InputError("drag_linearization", drag_mode, "'none' or 'stochastic'")
    if rotor_operating_point is not None and (
            closed_loop or np.shape(rotor_operating_point) != (3,)
            or not np.all(np.isfinite(rotor_operating_point))):
        raise InputError("rotor_operating_point", rotor_operating_point,
                         "three finite numbers (rad/s, rad, N m), open loop only")
    db = db if db is not None else database_for(config)
    if ident is None:
        ident = identification_for(db, config.platform.identification_file)
    elif isinstance(ident, (str, Path)):
        ident = load_identification(ident, db)
    elif ident.hydro_fingerprint and ident.hydro_fingerprint != db.fingerprint():
        raise InputError("ident", "an identification of another hydrodynamic database",
                         f"one fitted to this database (fingerprint {db.fingerprint()})")
    if config.linearize.excitation_heading == "sea":        # issue 28: the sea's heading
        ident = at_heading(ident, db, heading_table_for(config, db), config.sea.heading_deg)
    model = fowt_model(config, closed_loop=closed_loop, db=db,
                       added_mass_inf_correction=ident.radiation.added_mass_inf_correction)
    bad = [n for n in outputs if n not in model.output_names]
    if bad:
        raise InputError("outputs", bad, f"names from {list(model.output_names)}")
    p = fault_parameters(faults, config.mooring.n_lines)
    steady = steady_state(model, wind_speed, p=p) if rotor_operating_point is None else \
        steady_state(model, wind_speed, p=p, rotor=rotor_operating_point)
    A1, B1, Bd, Cx, Du, y0 = _jacobians(model, tuple(outputs), steady.x, steady.u, p)
    rad, exc = ident.radiation, ident.excitation
    ns, nr, nw = model.nx, rad.states, exc.states
    n = ns + nr + nw
    B3, B2 = Bd[:, 0:6], Bd[:, 6:12]
    A = np.zeros((n, n))
    A[:ns, :ns] = A1
    A[:ns, ns:ns + nr] = B2 @ rad.C
    A[:ns, ns + nr:] = B3 @ exc.C
    A[ns:ns + nr, RATES] = rad.B
    A[ns:ns + nr, ns:ns + nr] = rad.A
    A[ns + nr:, ns + nr:] = exc.A
    nu = B1.shape[1]
    drift = _drift_dofs(config, slow_drift)
    B = np.zeros((n, nu + 1 + len(drift)))
    B[:ns, :nu] = B1
    B[:ns, nu] = (B3 @ exc.D).ravel()
    B[ns + nr:, nu] = exc.B.ravel()
    B[:ns, nu + 1:] = B3[:, list(drift)]        # the slow drift: a load on the platform DOFs
    C = np.zeros((len(outputs), n))
    C[:, :ns] = Cx
    D = np.zeros((len(outputs), B.shape[1]))
    D[:, :nu] = Du
    names = (model.state_names + tuple(f"radiation_{k + 1}" for k in range(nr))
             + tuple(f"excitation_{k + 1}" for k in range(nw)))
    nst = model.n_structural
    blocks = {"structural": slice(0, nst), "radiation": slice(ns, ns + nr),
              "excitation": slice(ns + nr, n)}
    if closed_loop:
        blocks["controller"] = slice(nst, ns)
    meta = {}
    if drag_mode == "stochastic":       # Borgman's equivalent damping, -B_F B_eq xi' (.drag)
        D_eq, meta["drag_linearization"] = stochastic_damping(
            config, wind_speed, B3[:nst], steady.x[POSE], db=db,
            closed_loop=lambda: linearize(config, wind_speed, ident=ident, db=db,
                                          closed_loop=True, faults=faults,
                                          drag_linearization="none"))
        A[:ns, RATES] -= B3 @ D_eq
    x_op = np.concatenate([steady.x, np.zeros(nr + nw)])
    u_op = np.concatenate([steady.u, [0.0], np.zeros(len(drift))])
    op = steady.to_dict(model)
    return LinearModel(A=A, B=B, C=C, D=D, state_names=names,
                       input_names=tuple(model.input_names) + (WAVE_INPUT,)
                       + drift_input_names(drift),
                       output_names=tuple(outputs), x_op=x_op, u_op=u_op, y_op=y0.ravel(),
                       wind_speed_m_s=float(wind_speed), delay_s=float(exc.delay_s),
                       operating_point=op, closed_loop=closed_loop, blocks=blocks,
                       meta={"config": config.source, "hydro_fingerprint": db.fingerprint(),
                             "radiation_states": nr, "excitation_states": nw,
                             "faults": [str(f) for f in faults], **meta,
                             **({"slow_drift_dofs": list(drift)} if drift else {}),
                             "seconds": time.perf_counter() - t0})


_DESCRIPTIONS = {
    "A": "state matrix of x' = A x + B u (deviations from the operating point)",
    "B": "input matrix of x' = A x + B u",
    "C": "output matrix of y = C x + D u",
    "D": "feedthrough matrix of y = C x + D u",
    "x_op": "the operating point's states",
    "u_op": "the operating point's inputs",
    "y_op": "the operating point's outputs",
    "noise_input": "process noise input matrix (states, 7)",
    "noise_floor_shape": "the shape of the process-noise floor on the states (states, states)",
    "state_names": "names of the states, in order", "input_names": "names of the inputs, in order",
    "output_names": "names of the outputs, in order"}
_MATRIX_UNITS = {"A": "SI (1/s, see state_names)", "B": "SI (see state_names, input_names)",
                 "C": "SI (see output_names, state_names)",
                 "D": "SI (see output_names, input_names)", "x_op": "SI (see state_names)",
                 "u_op": "SI (see input_names)", "y_op": "SI (see output_names)"}


def _write_matrices(group, m: LinearModel) -> None:
    """``A, B, C, D`` and the operating point of ``m`` as datasets of ``group`` (with units)."""
    for k in ("A", "B", "C", "D", "x_op", "u_op", "y_op"):
        dataset(group, k, getattr(m, k), units=_MATRIX_UNITS[k], description=_DESCRIPTIONS[k])


def _write_names(group, m: LinearModel) -> None:
    """The state, input and output names of ``m`` as string datasets of ``group``."""
    import h5py
    for k, names in (("state_names", m.state_names), ("input_names", m.input_names),
                     ("output_names", m.output_names)):
        dataset(group, k, np.array(names, dtype=h5py.string_dtype()), units="1",
                description=_DESCRIPTIONS[k])
