r"""Quasi-static elastic catenary of one mooring line, as a CasADi implicit function.

End A is the anchor, end B the fairlead (MoorPy's naming).  For a horizontal tension ``H`` and a
vertical fairlead tension ``V``, the closed-form elastic catenary (Jonkman 2007, "Dynamics modeling
and loads analysis of an offshore floating wind turbine", NREL/TP-500-41958, section 4.1; the
equations of FAST v7 and MAP++) gives the fairlead's horizontal and vertical offsets from the anchor.
With the weight per length ``w``, the unstretched length ``L`` and the axial stiffness ``EA``:

fully suspended (``V >= w L``)

.. math::
    x = \frac{H}{w}\left[\operatorname{asinh}\frac{V}{H}
        - \operatorname{asinh}\frac{V - wL}{H}\right] + \frac{H L}{EA}, \qquad
    z = \frac{\sqrt{H^2+V^2} - \sqrt{H^2+(V-wL)^2}}{w} + \frac{V L - w L^2/2}{EA}

part of the line on the seabed (``V < w L``, length on the seabed :math:`L_B = L - V/w`)

.. math::
    x = L_B + \frac{H}{w}\operatorname{asinh}\frac{V}{H} + \frac{H L}{EA}
        + \frac{C_B w}{2 EA}\left[-L_B^2 + \left(L_B - \frac{H}{C_B w}\right)
          \max\left(L_B - \frac{H}{C_B w}, 0\right)\right], \qquad
    z = \frac{\sqrt{H^2+V^2} - H}{w} + \frac{V^2}{2 EA w}

The two branches meet with equal value and slope at ``V = w L``.  The pair of equations
``x(H, V) = x_F, z(H, V) = z_F`` is solved by ``casadi.rootfinder`` with the ``fast_newton`` plugin
(the one whose C code generation works in CasADi 3.8) from Jonkman's initial guess, in the scaled
unknowns ``u(H / wL)`` (logarithmic below 1, linear above: :func:`_h_of`) and ``V / wL``, preceded
by step-limited Newton iterations (:func:`_globalized_guess`); the logarithm keeps ``H`` positive and resolves the slack
limit ``H -> 0`` without a special case in Newton.  Derivatives (the line's stiffness) come from
CasADi's implicit-function differentiation of the rootfinder, never from finite differences.

Slack limit.  Without bending stiffness, a line whose fairlead is closer to the anchor than
``L - s`` horizontally (``s`` the unstretched length that hangs vertically from the fairlead to the
seabed) carries no horizontal tension: ``H = 0``, ``V = w s``, ``L_B = L - s``.  This is the limit
``H -> 0`` of the seabed branch, handled by an explicit ``if_else`` branch so that the result is
exact and continuous there.

Part of the line in air.  A fairlead above the still-water level (the paper's 8.7 m) has its top
segment in air, where the line weighs its dry weight ``m g`` instead of the wet ``(m - rho A) g``.
The line is then solved as two catenary segments in series, the unknown unstretched length
``L_air`` of the top one fixed by the third equation "the junction lies at the water surface".
(MoorPy's ``Line.staticSolve`` instead blends the two weights over the whole line with the
*submerged* fraction of the fairlead-anchor height, where the *emergent* fraction belongs, i.e. it
uses nearly the dry weight everywhere: about 4.6 % more weight, hence the ~4 % difference in tension
seen against the plain catenary; ``tests/test_mooring_system.py`` shows both facts.)
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import NamedTuple

import casadi as ca
import numpy as np

from ...errors import ConvergenceError, InputError

__all__ = ["CatenaryResult", "catenary", "catenary_function", "line_spans", "PARAMETER_NAMES",
           "OUTPUT_NAMES", "MAX_STRAIN", "RESIDUAL_TOL"]

#: Order of the parameter vector of :func:`catenary_function`.
PARAMETER_NAMES = ("horizontal_span", "vertical_span", "unstretched_length", "wet_weight_per_length",
                   "dry_weight_per_length", "axial_stiffness", "seabed_friction",
                   "surface_height_above_anchor", "seabed")
#: Order of the output vector of :func:`catenary_function`.
OUTPUT_NAMES = ("H", "V", "anchor_H", "anchor_V", "length_on_seabed", "length_in_air", "residual")

#: Largest mean axial strain accepted by :func:`catenary` (a linear-elastic line is not trusted
#: beyond it); the mooring system takes its own limit from the configuration.
MAX_STRAIN = 0.2
#: Largest scaled residual (|geometry error| / L) accepted from the Newton iterations.
RESIDUAL_TOL = 1e-9

#: the floor of a divisor or a logarithm's argument: representable in float too (the observer's
#: float32 C, :mod:`fowtfd.targets.scheduled_c`, where 1e-300 is 0 and 0 / 0 NaN); every
#: quantity it floors is 0 or far above it, so double results are those of any smaller floor
_TINY = 1e-30


def _suspended(H, V, L, w, EA):
    """Spans (x, z) of a fully suspended elastic segment with top tensions (H, V)."""
    Vb = V - w * L
    x = H / w * (ca.asinh(V / H) - ca.asinh(Vb / H)) + H * L / EA
    z = (ca.hypot(H, V) - ca.hypot(H, Vb)) / w + (V * L - w * L**2 / 2) / EA
    return x, z


def _grounded(H, V, L, w, EA, cb):
    """Spans (x, z) and seabed length of a segment whose lower part lies on the seabed."""
    LB = L - V / w
    cbw = cb * w
    friction = (-cbw * LB**2 + ca.fmax(cbw * LB - H, 0) ** 2 / ca.fmax(cbw, _TINY)) / (2 * EA)
    x = LB + H / w * ca.asinh(V / H) + H * L / EA + friction
    z = V**2 / (w * (ca.hypot(H, V) + H)) + V**2 / (2 * EA * w)
    return x, z, LB


def _anchored(H, V, L, w, EA, cb, seabed):
    """Spans of a segment whose lower end is the anchor, touching the seabed when ``V < w L``."""
    touch = ca.logic_and(seabed > 0.5, V < w * L)
    xs, zs = _suspended(H, V, L, w, EA)
    xg, zg, LB = _grounded(H, V, L, w, EA, cb)
    return (ca.if_else(touch, xg, xs), ca.if_else(touch, zg, zs), ca.if_else(touch, LB, 0.0), touch)


def line_spans(H, V, L_air, p):
    """Fairlead offsets (x, z) of a line with an air segment of length ``L_air`` on top.

    ``p`` holds the parameters in the order of :data:`PARAMETER_NAMES`.  Returns
    ``(x, z, z_junction, length_on_seabed, touch)`` where ``z_junction`` is the height of the
    air/water junction above the anchor.
    """
    _, _, L, ww, wa, EA, cb, _, seabed = (p[i] for i in range(9))
    x_air, z_air = _suspended(H, V, L_air, wa, EA)
    x_w, z_w, LB, touch = _anchored(H, V - wa * L_air, L - L_air, ww, EA, cb, seabed)
    return x_w + x_air, z_w + z_air, z_w, LB, touch


def _slack(p):
    """The line hanging vertically from the fairlead (H = 0), the rest lying on the seabed."""
    _, zf, L, ww, wa, EA, _, zs, _ = (p[i] for i in range(9))
    z_w = ca.fmin(zf, zs)
    s_w = 2 * z_w / (1 + ca.sqrt(1 + 2 * ww * z_w / EA))       # s + w s^2 / (2 EA) = z_w
    z_a = ca.fmax(zf - zs, 0)
    b = 1 + ww * s_w / EA                                      # air part carries the wet part below
    s_a = 2 * z_a / (b + ca.sqrt(b**2 + 2 * wa * z_a / EA))
    return s_w, s_a, ww * s_w + wa * s_a


def _initial_guess(xf, zf, L, w):
    """Jonkman's (2007) initial guess for (H, V), with MAP++'s lambda = 0.2 for taut lines."""
    d2 = xf**2 + zf**2
    lam = ca.if_else(d2 >= L**2, 0.2, ca.sqrt(3 * ca.fmax((L**2 - zf**2) / xf**2 - 1, 1e-12)))
    lam = ca.fmin(lam, 1e6)
    H0 = ca.fmax(ca.fabs(w * xf / (2 * lam)), 1e-9 * w * L)
    V0 = w / 2 * (zf / ca.tanh(lam) + L)
    return H0, V0


def _h_of(u):
    """Scaled horizontal tension h = H / (w L) of the unknown u: exp(u) below 1, 1 + u above.

    The map is C1 at u = 0; the logarithmic part keeps ``H > 0`` and resolves the slack limit, the
    linear part keeps Newton steps on taut lines (h up to ~1e4) from overflowing.
    """
    return ca.if_else(u < 0, ca.exp(ca.fmin(u, 0)), 1 + u)


def _u_of(h):
    return ca.if_else(h < 1, ca.log(ca.fmax(h, _TINY)), h - 1)


def _residual_function() -> ca.Function:
    """Scaled residual r(X, p) of the line equations, X = [u(H / wL), V / wL, L_air / L]."""
    X = ca.SX.sym("X", 3)
    q = ca.SX.sym("q", 9)
    wL = q[3] * q[2]
    x, z, z_j, _, _ = line_spans(wL * _h_of(X[0]), wL * X[1], q[2] * X[2], q)
    r_air = ca.if_else(q[1] > q[7], (z_j - q[7]) / q[2], X[2])
    return ca.Function("catenary_residual", [X, q],
                       [ca.vertcat((x - q[0]) / q[2], (z - q[1]) / q[2], r_air)])


def _globalized_guess(g: ca.Function, X0, q, n_steps: int):
    """``n_steps`` Newton iterations whose step is scaled down (direction kept) to at most one unit
    in u, half a line weight (plus half the current value) in V / wL, and 0.05 in L_air / L.

    Unrolled symbolically, with no branching beyond fmin/fmax, so it generates plain C.  It brings
    Jonkman's guess into Newton's basin of attraction; ``fast_newton`` then converges
    quadratically.  (Plain Newton from Jonkman's guess diverged on ~7 % of random geometries.)
    """
    Xs = ca.SX.sym("X", 3)
    qs = ca.SX.sym("q", 9)
    r = g(Xs, qs)
    step = -ca.solve(ca.jacobian(r, Xs), r)
    lim = ca.vertcat(1.0, 0.5 + 0.5 * ca.fabs(Xs[1]), 0.05)
    alpha = ca.fmin(1.0, ca.mmin(lim / ca.fmax(ca.fabs(step), _TINY)))
    Xn = Xs + alpha * step
    Xn = ca.vertcat(Xn[0], Xn[1], ca.fmin(ca.fmax(Xn[2], 0.0), 1.0))
    damped = ca.Function("catenary_damped_step", [Xs, qs], [Xn])
    X = X0
    for _ in range(n_steps):
        X = damped(X, q)
    return X


@lru_cache(maxsize=None)
def catenary_function(n_damped: int = 12, max_iter: int = 50) -> ca.Function:
    """The catenary of one line as a CasADi ``Function`` ``catenary(p[9]) -> out[7]``.

    Parameters ``p`` are ordered as :data:`PARAMETER_NAMES` (SI units: m, N/m, N; ``seabed`` is 1
    for an anchor lying on the seabed, 0 for a line that never touches it; the surface height is
    ``inf`` when the line is fully submerged).  Outputs are ordered as :data:`OUTPUT_NAMES`:
    fairlead horizontal and vertical tension [N] (positive magnitudes), the anchor's horizontal
    tension and vertical tension [N] (positive when the line pulls the anchor upwards), the
    unstretched length on the seabed and in air [m], and the scaled residual of the solve (NaN or
    above :data:`RESIDUAL_TOL` means no convergence).  Exact derivatives of every output with
    respect to ``p`` exist (implicit function theorem through the rootfinder).
    """
    p = ca.MX.sym("p", 9)
    xf, zf, L, ww, wa, EA, cb, zs, seabed = (p[i] for i in range(9))
    g = _residual_function()
    rf = ca.rootfinder("catenary_newton", "fast_newton", g,
                       {"abstol": 1e-13, "abstolStep": 1e-15, "max_iter": max_iter,
                        "error_on_fail": False})

    # Slack set: the fairlead is nearer the anchor than the line lying on the seabed can reach.
    s_w, s_a, V_slack = _slack(p)
    x_slack = L - s_w - s_a
    slack = ca.logic_and(seabed > 0.5, xf <= x_slack)
    # Solve just outside the slack set when slack, so that Newton always has a root; that
    # solution is discarded by the if_else below.
    x_solve = ca.if_else(slack, x_slack + 1e-3 * L, ca.fmax(xf, 1e-6 * L))
    q_solve = ca.vertcat(x_solve, p[1:])
    H0, V0 = _initial_guess(x_solve, zf, L, ww)
    air0 = ca.fmax(zf - zs, 0) * ca.hypot(H0, V0) / V0 / L
    X0 = ca.vertcat(_u_of(H0 / (ww * L)), V0 / (ww * L), ca.if_else(zf > zs, air0, 0.0))
    # The root does not depend on the guess: stop_diff keeps AD from differentiating the guess
    # (without it, the forward sensitivities of the damped steps took 60 % of a stiffness call).
    X0 = ca.stop_diff(_globalized_guess(g, X0, q_solve, n_damped), 1)
    Xs = rf(X0, q_solve)
    res = ca.sqrt(ca.sumsqr(g(Xs, q_solve)))       # NaN propagates (norm_inf would drop it)

    H = ww * L * _h_of(Xs[0])
    V = ww * L * Xs[1]
    L_air = L * Xs[2]
    _, _, _, LB, touch = line_spans(H, V, L_air, q_solve)
    anchor_H = ca.if_else(touch, ca.fmax(H - cb * ww * LB, 0.0), H)
    anchor_V = ca.if_else(touch, 0.0, V - wa * L_air - ww * (L - L_air))

    out = ca.vertcat(
        ca.if_else(slack, 0.0, H),
        ca.if_else(slack, V_slack, V),
        ca.if_else(slack, 0.0, anchor_H),
        ca.if_else(slack, 0.0, anchor_V),
        ca.if_else(slack, L - s_w - s_a, LB),
        ca.if_else(slack, s_a, L_air),
        ca.if_else(slack, 0.0, res),
    )
    return ca.Function("catenary", [p], [out], ["p"], ["out"])


class CatenaryResult(NamedTuple):
    """Solution of one line; tensions are positive magnitudes [N], lengths unstretched [m]."""

    H: float
    V: float
    anchor_H: float
    anchor_V: float
    length_on_seabed: float


def _require(name: str, value, ok: bool, allowed: str, hint: str = "") -> None:
    if not ok:
        raise InputError(name, value, allowed, hint)


def check_line_inputs(horizontal_span, vertical_span, unstretched_length, weight_per_length,
                      axial_stiffness, seabed_friction, max_strain=MAX_STRAIN,
                      anchor_on_seabed=True, prefix="") -> None:
    """Raise :class:`InputError` naming the first parameter out of its allowed range."""
    vals = dict(horizontal_span=horizontal_span, vertical_span=vertical_span,
                unstretched_length=unstretched_length, weight_per_length=weight_per_length,
                axial_stiffness=axial_stiffness, seabed_friction=seabed_friction)
    for k, v in vals.items():
        _require(prefix + k, v, isinstance(v, (int, float, np.floating, np.integer))
                 and math.isfinite(float(v)), "a finite number")
    _require(prefix + "horizontal_span", horizontal_span, horizontal_span >= 0, ">= 0 m")
    if anchor_on_seabed:
        _require(prefix + "vertical_span", vertical_span, vertical_span >= 0,
                 ">= 0 m (the fairlead must not lie below the anchor on the seabed)")
    _require(prefix + "unstretched_length", unstretched_length, unstretched_length > 0, "> 0 m")
    _require(prefix + "weight_per_length", weight_per_length, weight_per_length > 0,
             "> 0 N/m (buoyant lines are not modelled)")
    _require(prefix + "axial_stiffness", axial_stiffness, axial_stiffness > 0, "> 0 N")
    _require(prefix + "seabed_friction", seabed_friction, seabed_friction >= 0, ">= 0")
    chord = math.hypot(horizontal_span, vertical_span)
    limit = unstretched_length * (1 + max_strain)
    _require(prefix + "unstretched_length", unstretched_length, chord <= limit,
             f">= {chord / (1 + max_strain):.6g} m",
             f"the fairlead-anchor distance {chord:.6g} m would stretch the line by more than "
             f"{max_strain:.0%}")


def catenary(horizontal_span: float, vertical_span: float, unstretched_length: float,
             weight_per_length: float, axial_stiffness: float, seabed_friction: float = 0.0, *,
             anchor_on_seabed: bool = True) -> CatenaryResult:
    """Solve one quasi-static elastic catenary line, anchor at end A, fairlead at end B.

    Parameters
    ----------
    horizontal_span : float
        Horizontal distance from the anchor to the fairlead [m], >= 0.
    vertical_span : float
        Height of the fairlead above the anchor [m].
    unstretched_length : float
        Unstretched line length [m], > 0.
    weight_per_length : float
        Weight per unit length in the surrounding fluid [N/m], > 0.
    axial_stiffness : float
        Axial stiffness EA [N], > 0.
    seabed_friction : float, optional
        Coefficient of static seabed friction (MoorPy's ``CB`` >= 0).
    anchor_on_seabed : bool, keyword-only
        True (default): the anchor lies on a flat seabed the line can rest on.  False: the line is
        freely suspended (MoorPy's ``CB < 0`` with the seabed out of reach).

    Returns
    -------
    CatenaryResult
        ``H, V`` at the fairlead, ``anchor_H, anchor_V`` at the anchor (``anchor_V`` > 0 when the
        line pulls the anchor up), ``length_on_seabed`` [m].  MoorPy's ``(fAH, fAV, fBH, fBV)`` are
        ``(anchor_H, anchor_V, -H, -V)``.

    Raises
    ------
    InputError
        A parameter out of range, or a line too short for the span within :data:`MAX_STRAIN`.
    ConvergenceError
        Newton's method did not reach the residual tolerance (report it: it is a bug).
    """
    check_line_inputs(horizontal_span, vertical_span, unstretched_length, weight_per_length,
                      axial_stiffness, seabed_friction, anchor_on_seabed=anchor_on_seabed)
    w = float(weight_per_length)
    p = [horizontal_span, vertical_span, unstretched_length, w, w, axial_stiffness,
         seabed_friction, math.inf, 1.0 if anchor_on_seabed else 0.0]
    out = np.asarray(catenary_function()(p)).ravel()
    if not np.all(np.isfinite(out)) or out[6] > RESIDUAL_TOL:
        raise ConvergenceError(
            f"catenary did not converge (scaled residual {out[6]:.3g}) for "
            f"horizontal_span={horizontal_span}, vertical_span={vertical_span}, "
            f"unstretched_length={unstretched_length}, weight_per_length={weight_per_length}, "
            f"axial_stiffness={axial_stiffness}, seabed_friction={seabed_friction}")
    return CatenaryResult(*(float(v) for v in out[:5]))
