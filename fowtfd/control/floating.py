r"""The floating feedback gain (ROSCO's ``Fl_Kp``, ``Fl_Mode = 2`` or ``1``) chosen on the coupled linear
model: rotor, platform, hydrodynamics and the closed pitch loop (:func:`.plant.closed_loop`).

ROSCO's toolbox sets ``Fl_Kp`` from the rotor alone, ``Kp_float = (dtau/dv) / (dtau/dbeta) N_g
H_tower`` (``rosco/toolbox/controller.py``, ``tune_Fl``): the pitch that cancels the thrust's
change with the nacelle's fore-aft speed.  Here it is chosen on the coupled closed loop instead,
at every above-rated wind, for a damping target of the platform-pitch mode.

The feedback adds ``k_f(U) v`` to the pitch command (``k_f = -Fl_Kp``, ``v`` the filtered
platform pitch rate, :mod:`fowtfd.models.rotor.controller`).  Above rated the pitch is not at a
limit, so the closed loop's state matrix is affine in the gain, exactly:
``A(k) = A(0) + k (A(1) - A(0))`` (two exact linearizations).  The wave-excitation states feed the
structure but take nothing back (a block-triangular ``A``): their eigenvalues are the
excitation fit's at every gain and are left out of the search.

The platform-pitch mode is the oscillatory eigenvalue of largest participation factor
``|v_i w_i|`` in the platform pitch and its rate (:func:`fowtfd.linearize.model.dominant_groups`'
measure) below 0.5 Hz.  The gain chosen is the smallest on the grid ``0 .. floating_gain_max_s``
whose platform-pitch damping reaches the target, refined by bisection between grid points; where
no gain reaches it, the gain of the largest damping.  Every other closed-loop mode is checked
afterwards (:mod:`.checks`).

With a disk-margin target (``fowtfd tune`` passes ``[tune] disk_margin_target``) only gains whose
pitch loop keeps that balanced disk margin (:func:`.checks.disk_margin`, the loop broken at the
pitch command with the floating feedback inside it) are candidates: the smallest reaching the
damping target, else the one of largest damping among them; where no gain of positive damping
keeps the margin, the stable gain of the largest margin (then the gain of the largest damping).
The margin is not monotonic in the gain: on the imported VolturnUS-S with its tower modes it dips
to 0.03-0.2 where the platform-pitch mode crosses zero damping near the pitch loop's crossover,
and falls again at large gains (12 m/s: 0.13 at 0, 0.03 at 10 s, 0.40 at 30 s, 0.18 at 40 s;
docs/tune.md), so the grid is searched whole.  Without the constraint the damping target alone
chose 22 s at 14 m/s (disk margin 0.42) where 15 s gives damping 0.23 and margin 0.61.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import control
import numpy as np

from ..models.rotor.controller import ControllerDesign
from .checks import LoopResponse, disk_margin, loop_at_pitch
from .plant import PITCH_RATE_STATE, PITCH_STATE, OperatingModel, closed_loop

__all__ = [
    "FloatingDesign",
    "design_with",
    "floating_design",
    "platform_pitch_mode",
    "rosco_float_gain",
]


@dataclass(frozen=True)
class FloatingDesign:
    """The floating feedback gain at each above-rated wind and what it achieves."""

    wind_m_s: np.ndarray
    gain_s: np.ndarray                  # fowtfd's k_f = -Fl_Kp [s]
    damping: np.ndarray                 # platform-pitch mode's damping ratio with it
    frequency_hz: np.ndarray
    damping_without: np.ndarray         # with k_f = 0
    reached: np.ndarray                 # bool: the target reached
    target: float
    grid_s: np.ndarray                  # the searched gains ...
    grid_damping: np.ndarray            # ... and the damping at each (winds, gains)
    rosco_fl_kp: np.ndarray | None = None   # ROSCO's toolbox formula on fowtfd's rotor row
    disk_margin: np.ndarray | None = None   # the pitch loop's with the chosen gain
    disk_target: float | None = None        # the constraint (None: none)
    choice: tuple[str, ...] = ()            # per wind: how the gain was chosen (``_pick``)

    @property
    def fl_kp(self) -> np.ndarray:
        """ROSCO's ``Fl_Kp`` [s] (the sign of ROSCO's pitch command)."""
        return -self.gain_s

    def to_dict(self) -> dict:
        return {"wind_m_s": self.wind_m_s.tolist(), "Fl_Kp_s": self.fl_kp.tolist(),
                "platform_pitch_damping": self.damping.tolist(),
                "platform_pitch_frequency_hz": self.frequency_hz.tolist(),
                "platform_pitch_damping_without": self.damping_without.tolist(),
                "target": self.target, "reached": self.reached.tolist(),
                "rosco_toolbox_Fl_Kp_s": (None if self.rosco_fl_kp is None
                                          else self.rosco_fl_kp.tolist()),
                "disk_margin": None if self.disk_margin is None else self.disk_margin.tolist(),
                "disk_margin_target": self.disk_target, "choice": list(self.choice)}


def rosco_float_gain(models: list[OperatingModel], tower_height_m: float) -> np.ndarray:
    """ROSCO's toolbox's own ``Fl_Kp`` at each pitch-regulated wind of ``models``, on fowtfd's
    rotor row: ``Kp_float = (dtau/dv) / (dtau/dbeta) N_g H_tower`` (``Fl_Mode = 2``;
    ``rosco/toolbox/controller.py``, ``tune_Fl``), ``= (dOmega'/dU) / (dOmega'/dbeta) H_tower``
    [s], ``H_tower`` ElastoDyn's ``TowerHt`` (``[platform] tower_top_height_m``); for
    ``Fl_Mode = 1`` (the translational signal) the toolbox leaves ``H_tower`` out (the caller
    divides by it)."""
    return np.array([m.lin.B[0, 1] / m.lin.B[0, 0] * tower_height_m for m in models
                     if m.region == 3])


def design_with(d: ControllerDesign, *, pitch=None, floating=None) -> ControllerDesign:
    """``d`` with a pitch schedule (``(angles_rad, kp, ki)``) and/or a floating gain schedule
    (``(winds, gains)``) replaced."""
    if pitch is not None:
        d = dataclasses.replace(d, schedule_pitch_rad=tuple(map(float, pitch[0])),
                                kp_s=tuple(map(float, pitch[1])), ki=tuple(map(float, pitch[2])))
    if floating is not None:
        u, k = (tuple(map(float, v)) for v in floating)
        d = dataclasses.replace(d, floating_gain_s=k, floating_wind_m_s=u if len(k) > 1 else ())
    return d


def platform_pitch_mode(A: np.ndarray, max_hz: float = 0.5) -> tuple[float, float]:
    """``(damping ratio, frequency [Hz])`` of the platform-pitch mode of ``A`` (module
    docstring)."""
    lam, V = np.linalg.eig(A)
    W = np.linalg.inv(V).T
    part = np.abs(V[[PITCH_RATE_STATE, PITCH_STATE]] * W[[PITCH_RATE_STATE, PITCH_STATE]]).sum(0)
    part = part / np.abs(V * W).sum(0)
    ok = (lam.imag > 1e-6) & (np.abs(lam) < 2 * np.pi * max_hz)
    k = int(np.argmax(np.where(ok, part, -1.0)))
    return float(-lam[k].real / abs(lam[k])), float(abs(lam[k]) / (2 * np.pi))


def _affine(d: ControllerDesign, m: OperatingModel) -> tuple[np.ndarray, np.ndarray]:
    """``(A(0), A(1) - A(0))`` of the closed loop without the excitation states."""
    A = [closed_loop(design_with(d, floating=((m.wind_m_s,), (g,))), m).A for g in (0.0, 1.0)]
    exc = m.lin.blocks.get("excitation")
    keep = np.arange(A[0].shape[0])
    if exc is not None:
        keep = np.setdiff1d(keep, np.arange(exc.start, exc.stop))
    A = [a[np.ix_(keep, keep)] for a in A]
    return A[0], A[1] - A[0]


def _refine(A0, dA, lo: float, hi: float, target: float, steps: int = 12) -> float:
    """The smallest gain in ``[lo, hi]`` reaching ``target`` (bisection; ``hi`` reaches it)."""
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        if platform_pitch_mode(A0 + mid * dA)[0] >= target:
            hi = mid
        else:
            lo = mid
    return hi


class _Disk:
    """The balanced disk margin of the pitch loop at ``m``'s wind as a function of the floating
    gain, each value computed once, when asked for.

    The loop (:func:`.checks.loop_at_pitch`) is affine in the gain, as the closed loop is (module
    docstring; with ROSCO's pitch actuator among the controller's states the gain reaches its
    state matrix too): two loops a wind, ``L(k) = L(0) + k (L(1) - L(0))`` matrix by matrix,
    then one eigen-decomposition a gain (:class:`.checks.LoopResponse`)."""

    def __init__(self, d: ControllerDesign, m: OperatingModel):
        loops = [loop_at_pitch(design_with(d, floating=((m.wind_m_s,), (g,))), m)
                 for g in (0.0, 1.0)]
        self._mats = [(np.asarray(a.A), np.asarray(a.B), np.asarray(a.C)) for a in loops]
        self._cache: dict[float, float] = {}

    def __call__(self, g: float) -> float:
        g = float(g)
        if g not in self._cache:
            A, B, C = (x0 + g * (x1 - x0) for x0, x1 in zip(*self._mats))
            self._cache[g] = disk_margin(LoopResponse(control.ss(A, B, C, 0.0)))
        return self._cache[g]


def _pick(z: np.ndarray, grid: np.ndarray, disk, target: float,
          disk_target: float | None) -> tuple[int, str]:
    """The grid index chosen and why (module docstring): ``reached`` (the smallest gain reaching
    the damping target within the margin), ``best_damping`` (none reaches it: the largest damping
    within the margin), ``best_margin`` (no gain of positive damping keeps the margin: the stable
    gain of the largest margin), ``unstable`` (none is stable: the largest damping).  ``disk``
    (a :class:`_Disk`) is asked only for the candidates in the order of preference."""
    if disk_target is None:
        reach = np.flatnonzero(z >= target)
        return (int(reach[0]), "reached") if reach.size else (int(np.argmax(z)), "best_damping")
    for i in np.flatnonzero(z >= target):
        if disk(grid[i]) >= disk_target:
            return int(i), "reached"
    stable = np.flatnonzero(z > 0.0)
    for i in stable[np.argsort(-z[stable], kind="stable")]:
        if disk(grid[i]) >= disk_target:
            return int(i), "best_damping"
    if stable.size:
        return int(stable[np.argmax([disk(grid[i]) for i in stable])]), "best_margin"
    return int(np.argmax(z)), "unstable"


def floating_design(d: ControllerDesign, models: list[OperatingModel], *, target: float,
                    gain_max_s: float, points: int,
                    disk_target: float | None = None) -> FloatingDesign:
    """The floating gain at each pitch-regulated wind of ``models``, with ``d``'s pitch loop.

    Parameters
    ----------
    d : ControllerDesign
        The controller with the tuned pitch schedule and the floating feedback's filters (any
        gain: it is replaced).
    models : list of OperatingModel
        The open-loop linear models.
    target : float
        The platform-pitch mode's damping ratio sought.
    gain_max_s : float
        The largest gain searched (fowtfd's sign, ``-Fl_Kp``).
    points : int
        The search grid's points on ``0 .. gain_max_s`` (then bisection).
    disk_target : float, optional
        The pitch loop's balanced disk margin every candidate gain must keep (module docstring);
        None: no constraint.

    Returns
    -------
    FloatingDesign

    Notes
    -----
    Module docstring: the state matrix is affine in the gain above rated.
    """
    above = [m for m in models if m.region == 3]
    grid = np.linspace(0.0, gain_max_s, points)
    gains, zs, fs, z0s, hit, table, dms, why = [], [], [], [], [], [], [], []
    for m in above:
        A0, dA = _affine(d, m)
        z = np.array([platform_pitch_mode(A0 + g * dA)[0] for g in grid])
        disk = None if disk_target is None else _Disk(d, m)
        table.append(z)
        i, how = _pick(z, grid, disk, target, disk_target)
        g = float(grid[i])
        if how == "reached" and i > 0:
            g = _refine(A0, dA, grid[i - 1], grid[i], target)
            if disk is not None and disk(g) < disk_target:
                g = float(grid[i])
        zg, fg = platform_pitch_mode(A0 + g * dA)
        gains.append(g), zs.append(zg), fs.append(fg), z0s.append(z[0])
        hit.append(how == "reached"), why.append(how)
        dms.append(disk(g) if disk is not None else np.nan)
    return FloatingDesign(wind_m_s=np.array([m.wind_m_s for m in above]), gain_s=np.array(gains),
                          damping=np.array(zs), frequency_hz=np.array(fs),
                          damping_without=np.array(z0s), reached=np.array(hit), target=target,
                          grid_s=grid, grid_damping=np.array(table),
                          disk_margin=None if disk_target is None else np.array(dms),
                          disk_target=disk_target, choice=tuple(why))
