r"""Steady blade-element momentum (BEM) theory of a rigid rotor.

The single-equation formulation of Ning (2014, "A simple solution method for the blade element
momentum equations with guaranteed convergence", Wind Energy 17): at each station the inflow angle
:math:`\phi` is the root of

.. math::  R(\phi) = \frac{\sin\phi}{1 - a(\phi)} - \frac{V_x}{V_y}\frac{\cos\phi}{1 + a'(\phi)} = 0,

bracketed in :math:`(0, \pi/2]` in normal operation (then the propeller-brake and windmill
intervals), so ``scipy.optimize.brentq`` always converges.  Included: Prandtl tip and hub losses,
Buhl's (2005) high-induction correction of the Glauert region (``a > 0.4`` where ``k > 2/3``), cone,
prebend and tilt, and polars interpolated in angle of attack and thickness as HAWC2 does
(:mod:`.blade`).  Each station has its local cone angle ``gamma`` (precone plus the prebend's
slope, :meth:`.Blade.geometry`) and its distance ``r`` to the shaft on the curved blade: the axial
inflow is ``U cos(tilt) cos(gamma)`` (the in-plane component of the tilted flow averages out over a
revolution), the in-plane one ``Omega r``, as in CCBlade (Ning 2013) and AeroDyn.  Solidity and the
Prandtl factors use ``r`` and the tip's and root's ``r`` (CCBlade uses the pitch-axis distance
there: 0.35 % less torque on the IEA 15 MW).

Thrust is the sum of the blade-normal loads projected on the shaft, ``T = B int N' cos(gamma) ds``;
torque ``Q = B int T' r ds``; power ``P = Q Omega``; ``ds`` along the curved blade.  Integration by
the trapezoidal rule over the aerodynamic stations, the loads forced to zero at the tip by the tip
loss.  ``wind_factor`` (per station) gives a steady non-uniform inflow at one azimuth (a sheared
profile, for instance); the coefficients stay normalised by ``wind_m_s``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ...errors import ConvergenceError, InputError
from .blade import Blade

__all__ = ["BEMSettings", "RotorLoads", "bem"]


@dataclass(frozen=True, kw_only=True)
class BEMSettings:
    tip_loss: bool = True
    hub_loss: bool = True
    high_induction: bool = True      # Buhl's correction; False: plain momentum a = k / (1 + k)
    drag: bool = True                # include Cd in the normal and tangential coefficients
    air_density_kg_m3: float = 1.225  # IEC 61400-1 standard air (Bak et al. 2013 use 1.225)


@dataclass(frozen=True)
class RotorLoads:
    thrust_N: float
    torque_Nm: float
    power_W: float
    cp: float
    ct: float
    cq: float
    axial_induction: np.ndarray
    tangential_induction: np.ndarray
    alpha_rad: np.ndarray
    #: per station: the blade's load per length along the shaft [N/m] (normal load times the
    #: local cone's cosine) and the station's distance to the shaft [m]
    axial_load_N_m: np.ndarray | None = None
    radius_m: np.ndarray | None = None
    #: per station: the load per length normal to the coned blade [N/m] (downwind) and along the
    #: blade's motion [N/m] (the driving force), the two the hub loads of :mod:`.yawload` sum
    normal_load_N_m: np.ndarray | None = None
    tangential_load_N_m: np.ndarray | None = None


def _inductions(phi, sigma, cn, ct, F, high_induction):
    """Axial induction a and kp = a' / (1 + a') (Ning 2014, with Buhl's correction)."""
    s, c = np.sin(phi), np.cos(phi)
    k = sigma * cn / (4 * F * s * s)
    kp = sigma * ct / (4 * F * s * c)
    if phi > 0:
        if k <= 2 / 3 or not high_induction:
            a = k / (1 + k)
        else:                                    # Buhl (2005), continuous with momentum at 2/3
            g1 = 2 * F * k - (10 / 9 - F)
            g2 = max(2 * F * k - F * (4 / 3 - F), 0.0)
            g3 = 2 * F * k - (25 / 9 - 2 * F)
            a = 1 - 1 / (2 * np.sqrt(g2)) if abs(g3) < 1e-6 else (g1 - np.sqrt(g2)) / g3
    else:                                        # propeller brake region
        a = k / (k - 1) if k > 1 else 0.0
    return a, kp


def _trapezoid(y, ds):
    """Trapezoidal rule with segment lengths ``ds`` (``numpy.trapezoid``'s own arithmetic)."""
    return np.add.reduce(ds * (y[1:] + y[:-1]) / 2.0)


def bem(blade: Blade, wind_m_s: float, rotor_speed_rad_s: float, pitch_rad: float,
        settings: BEMSettings = BEMSettings(), wind_factor=None,
        inplane_m_s=0.0, skew=None, induction=None) -> RotorLoads:
    """Thrust, torque and power of ``blade``'s rotor at a steady operating condition (free wind
    ``wind_m_s``, times ``wind_factor[i]`` at station ``i`` if given; ``inplane_m_s`` an in-plane
    wind against the blades' motion added to ``Omega r``, one value or one per station: one
    azimuth of a yawed rotor, :func:`.yaw.bem_yawed`, :mod:`.yawload`).

    ``skew = (chi0, gain)``: the skewed wake's correction of the axial induction after the solve,
    ``a (1 + gain[i] tan(chi / 2))`` with ``chi = (0.6 a + 1) chi0`` (Pitt and Peters 1981 as
    AeroDyn applies it, ``SkewRedistr_Mod = 1``; ``gain[i]`` the factor ``15 pi / 32``, ``r / R``
    and the cosine of the azimuth from the disc's most downwind point, :mod:`.yawload`), the inflow
    angle and the loads then taken at the corrected induction.  ``induction = (a, a')`` (one per
    station): no solve, the loads at these inductions (a frozen wake, :mod:`.yawload`)."""
    if not (wind_m_s > 0 and np.isfinite(wind_m_s)):
        raise InputError("wind_m_s", wind_m_s, "> 0 m/s")
    if not (rotor_speed_rad_s > 0 and np.isfinite(rotor_speed_rad_s)):
        raise InputError("rotor_speed_rad_s", rotor_speed_rad_s, "> 0 rad/s")
    if not np.isfinite(pitch_rad):
        raise InputError("pitch_rad", pitch_rad, "a finite angle in rad")
    B, Rh = blade.n_blades, blade.hub_radius_m
    _, r, cone, ds = blade.geometry()               # to the shaft; local cone; segment lengths
    p0 = 0.0 if blade.prebend_m is None else float(blade.prebend_m[0])
    R, Rhub = r[-1], Rh * np.cos(blade.cone_rad) - p0 * np.sin(blade.cone_rad)
    Vx = wind_m_s * np.cos(blade.tilt_rad) * np.cos(cone)
    if wind_factor is not None:
        wind_factor = np.asarray(wind_factor, float)
        if wind_factor.shape != r.shape or not np.all(np.isfinite(wind_factor) & (wind_factor > 0)):
            raise InputError("wind_factor", wind_factor.tolist(), f"{len(r)} finite factors > 0, "
                             "one per blade station")
        Vx = Vx * wind_factor
    cl_tab, cd_tab = blade.polars.section_tables(blade.t_c)
    alpha_grid = blade.polars.alpha_rad
    n = len(r)
    inplane = np.broadcast_to(np.asarray(inplane_m_s, float), r.shape)
    Np, Tp, A, AP, AL = (np.zeros(n) for _ in range(5))
    for i in range(n - 1 if settings.tip_loss else n):   # tip loss zeroes the tip station
        Vy = rotor_speed_rad_s * r[i] + inplane[i]
        sigma = B * blade.chord_m[i] / (2 * np.pi * r[i])
        theta = blade.twist_rad[i] + pitch_rad

        def coeffs(phi):
            alpha = phi - theta
            cl = np.interp(alpha, alpha_grid, cl_tab[i])
            cd = np.interp(alpha, alpha_grid, cd_tab[i]) if settings.drag else 0.0
            s, c = np.sin(phi), np.cos(phi)
            F = 1.0
            if settings.tip_loss:
                F *= 2 / np.pi * np.arccos(np.exp(-B / 2 * (R - r[i]) / (r[i] * abs(s))))
            if settings.hub_loss and r[i] > Rhub:
                F *= 2 / np.pi * np.arccos(np.exp(-B / 2 * (r[i] - Rhub) / (Rhub * abs(s))))
            return alpha, cl * c + cd * s, cl * s - cd * c, max(F, 1e-12)

        def residual(phi):
            _, cn, ct, F = coeffs(phi)
            a, kp = _inductions(phi, sigma, cn, ct, F, settings.high_induction)
            # cos(phi) / (1 + a') written as cos(phi) (1 - kp): finite at every bracket end
            one_a = 1 - a if a != 1 else 1e-300
            return np.sin(phi) / one_a - Vx[i] / Vy * np.cos(phi) * (1 - kp)

        eps = 1e-6
        phi = None
        brackets = ((eps, np.pi / 2), (-np.pi / 4, -eps), (np.pi / 2, np.pi - eps))
        if Vy < 0:  # the in-plane wind reverses the flow (a yawed rotor's root): phi past pi/2
            brackets = brackets[2:] + brackets[:2]
        for lo, hi in (brackets if induction is None else ()):
            if residual(lo) * residual(hi) < 0:
                phi = brentq(residual, lo, hi, xtol=1e-12, rtol=1e-12, maxiter=200)
                break
        if induction is not None:     # the inductions given (a frozen wake, .yawload)
            a, ap = float(induction[0][i]), float(induction[1][i])
            alpha, cn, ct, F = coeffs(np.arctan2(Vx[i] * (1 - a), Vy * (1 + ap)))
        else:
            if phi is None:
                raise ConvergenceError(f"BEM: no inflow angle bracketed at station {i} (r = "
                                       f"{r[i]:.2f} m, U = {wind_m_s}, Omega = {rotor_speed_rad_s})")
            alpha, cn, ct, F = coeffs(phi)
            a, kp = _inductions(phi, sigma, cn, ct, F, settings.high_induction)
            ap = kp / (1 - kp)
        if skew is not None:
            a, (alpha, cn, ct, F) = _skewed(a, ap, skew[0], skew[1][i], Vx[i], Vy, coeffs)
        W2 = (Vx[i] * (1 - a)) ** 2 + (Vy * (1 + ap)) ** 2
        q = 0.5 * settings.air_density_kg_m3 * W2 * blade.chord_m[i]
        Np[i], Tp[i], A[i], AP[i], AL[i] = q * cn, q * ct, a, ap, alpha
    thrust = B * _trapezoid(Np * np.cos(cone), ds)
    torque = B * _trapezoid(Tp * r, ds)
    power = torque * rotor_speed_rad_s
    area = np.pi * R**2
    qdyn = 0.5 * settings.air_density_kg_m3 * wind_m_s**2
    return RotorLoads(thrust_N=float(thrust), torque_Nm=float(torque), power_W=float(power),
                      cp=float(power / (qdyn * area * wind_m_s)), ct=float(thrust / (qdyn * area)),
                      cq=float(torque / (qdyn * area * R)), axial_induction=A,
                      tangential_induction=AP, alpha_rad=AL, axial_load_N_m=Np * np.cos(cone),
                      radius_m=r, normal_load_N_m=Np, tangential_load_N_m=Tp)


def _skewed(a, ap, chi0, gain, vx, vy, coeffs):
    """The skew-corrected induction and the section's coefficients at the inflow angle it gives
    (AeroDyn BEMTUncoupled ApplySkewedWakeCorrection, legacy BEM_Mod 1: ``|chi| > pi/2`` held
    at ``tan(pi/4)``)."""
    chi = (0.6 * a + 1.0) * chi0
    t = np.sign(chi) if abs(chi) > np.pi / 2 else np.tan(chi / 2)
    a = a * (1.0 + gain * t)
    return a, coeffs(np.arctan2(vx * (1 - a), vy * (1 + ap)))
