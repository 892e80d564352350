r"""The rotor's aerodynamic tilt moment in a sheared wind, by BEM, and its CasADi interpolant.

A rotor in the power-law profile ``U(z) = U (z / z_hub)^alpha`` loads its upper half more than its
lower half: the thrust's line of action lies above the hub, a moment about the rotor's transverse
(tilt) axis that pitches the platform downwind.  A model driven by one hub-height or rotor-effective
wind has no such moment; OpenFAST's AeroDyn, which sees the wind at every blade node, has it
(issue 26: fowtfd's steady platform pitch fell short of OpenFAST's by 0.16, 0.18 and 0.27 deg at
16, 20 and 25 m/s while the surge, the blade pitch and the rotor speed agreed; OpenFAST with
``PLexp = 0`` measures the part, ``st16_noshear``).

Azimuth-averaged moment, quasi-steady.  A blade at azimuth ``psi`` (0 pointing up) with its station
``r`` (distance to the shaft) at height ``z_hub + r cos(psi)`` carries the axial load per length
``N'(r, psi)`` of the BEM at the local wind; its moment about the tilt axis is
``m(psi) = cos(psi) int N' r ds``, a function ``g(cos psi)`` of the azimuth's cosine only.  The
rotor's moment averaged over a revolution is ``B`` times the average of ``g``,

.. math::  M = \frac{B}{\pi}\int_0^\pi g(\cos\psi)\,d\psi
    = \frac{B}{\pi}\int_{-1}^{1}\frac{g(c)}{\sqrt{1-c^2}}\,dc
    \approx \frac{B}{3}\big(m(30^\circ) + m(150^\circ)\big),

three-point Gauss-Chebyshev quadrature (nodes ``cos 30, cos 90, cos 150 deg``; ``g(0) = 0``),
exact for ``g`` a polynomial of degree five in ``cos psi``: two BEM solves per point, no derivative
taken (a two-point up/down formula leaves the power law's cubic term, 3.6 % at the IEA 15 MW's
tip, ``tests/test_rotor_shear.py``).  Tabulated as ``C_my = M / (rho/2 pi R^3 U^2)`` per unit
``alpha`` (the moment is linear in the shear to within 3 % over alpha 0.07-0.28, so the table
serves the configuration's ``[inflow] shear_exponent``) over tip-speed ratio and pitch; the model
applies ``M = rho/2 pi R^3 U_rel^2 C_my(tsr, pitch) alpha`` about the rotor's tilt axis.  The
station heights neglect the shaft tilt's and the cone's few percent (``cos 6 deg = 0.995``).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from ...errors import ConvergenceError, InputError
from .bem import BEMSettings, bem
from .blade import Blade

__all__ = ["shear_moment_table", "shear_moment_interpolant", "TABLE_ALPHA"]

#: the shear exponent the table is computed at (IEC 61400-3-1's offshore 0.14); stored per unit
TABLE_ALPHA = 0.14


#: the quadrature's azimuths with a moment arm (Gauss-Chebyshev, three nodes; 90 deg has none)
_NODES = (math.radians(30.0), math.radians(150.0))


def _moment(blade: Blade, wind: float, omega: float, pitch: float, factors, r, ds, settings):
    m = 0.0
    for psi, f in zip(_NODES, factors):
        loads = bem(blade, wind, omega, pitch, settings, wind_factor=f)
        y = loads.axial_load_N_m * r
        m += math.cos(psi) * float(np.add.reduce(ds * (y[1:] + y[:-1]) / 2.0))
    return blade.n_blades * m / 3.0


def shear_moment_table(blade: Blade, tsr, pitch_rad, *, hub_height_m: float,
                       settings: BEMSettings = BEMSettings(), wind_m_s: float = 10.0,
                       log=None) -> np.ndarray:
    """``C_my`` per unit shear exponent over the grid ``tsr`` x ``pitch_rad`` (module docstring),
    computed at ``alpha =`` :data:`TABLE_ALPHA` about ``hub_height_m``."""
    _, r, _, ds = blade.geometry()
    R = blade.rotor_radius_m
    if not hub_height_m > R:
        raise InputError("rotor.hub_height_m", hub_height_m, f"> the rotor radius {R:.4g} m (the "
                         "sheared profile needs the whole disc above the sea)")
    factors = tuple(((hub_height_m + r * math.cos(psi)) / hub_height_m) ** TABLE_ALPHA
                    for psi in _NODES)
    q = 0.5 * settings.air_density_kg_m3 * np.pi * R**3 * wind_m_s**2
    tsr, pitch_rad = np.asarray(tsr, float), np.asarray(pitch_rad, float)
    out = np.zeros((len(tsr), len(pitch_rad)))
    for i, lam in enumerate(tsr):
        if log and (i % max(1, len(tsr) // 5) == 0):
            log(f"[rotor tables] shear tilt moment, tsr {lam:.2f} ({i + 1}/{len(tsr)})")
        for j, th in enumerate(pitch_rad):
            try:
                M = _moment(blade, wind_m_s, lam * wind_m_s / R, th, factors, r, ds, settings)
            except ConvergenceError as exc:
                raise ConvergenceError(f"shear moment at tsr={lam}, pitch={th} rad: {exc}") \
                    from None
            out[i, j] = M / q / TABLE_ALPHA
    return out


def shear_moment_interpolant(tsr, pitch_rad, cmy) -> ca.Function:
    """Cubic B-spline ``cmy: [tsr; pitch_rad] -> C_my`` per unit shear exponent."""
    grid = [np.asarray(tsr, float).tolist(), np.asarray(pitch_rad, float).tolist()]
    return ca.interpolant("cmy", "bspline", grid, np.asarray(cmy, float).ravel(order="F").tolist())
