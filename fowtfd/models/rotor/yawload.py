r"""The yawed rotor's hub loads by BEM resolved in azimuth: side force, tilt and yaw moments.

A rotor in a wind ``gamma`` off its axis (a yaw error) and tilted by ``tilt`` sees at each blade
station a wind that changes round the revolution; averaged over the azimuth its blades load the
hub not only along the shaft (the thrust, :mod:`.yaw`'s cosine model) but across it: an in-plane
force and moments about the two in-plane axes.  This module computes them with fowtfd's BEM
(:func:`.bem.bem`) at each of ``azimuths`` blade positions, the geometry and the wind written out
per station:

* the non-rotating shaft frame ``(x_s, y_s, z_s)``: ``x_s`` downwind along the shaft, ``z_s`` up
  in the vertical plane of the shaft, ``y_s = z_s x x_s``; the nacelle-frame wind
  ``U [cos gamma, sin gamma, 0]`` (``gamma`` positive about +z, OpenFAST's sense) is there
  ``U [cos gamma cos tilt, sin gamma, cos gamma sin tilt]`` (the nose-up tilt ``tilt``);
* a blade at azimuth ``psi`` (0 up; the rotor turns positively about ``x_s``, clockwise seen from
  upwind as OpenFAST's) points along ``e_r = [0, -sin psi, cos psi]`` and moves along
  ``e_t = x_s x e_r = [0, -cos psi, -sin psi]``; a station at distance ``r`` from the shaft,
  ``o`` upwind of the rotor plane (precone and prebend, :meth:`.Blade.geometry`), local cone ``c``,
  sits at ``r e_r - o x_s`` and its blade-normal direction is ``n = cos c x_s + sin c e_r``;
* the station's wind ``V`` (the hub's times the power law ``(z / z_hub)^alpha`` of its height);
  the BEM's axial wind is ``V . n`` (the cone turns part of the in-plane wind into the axial
  one) and the in-plane wind against the blade's motion, ``-V . e_t``, adds to ``Omega r``;
* optionally the skewed wake (``skew = True``): Pitt and Peters' (1981) redistribution of the
  axial induction, larger towards the disc's downwind side, as AeroDyn 15's legacy BEM applies it
  (``Skew_Mod = 1``, ``SkewRedistr_Mod = 1``, factor ``15 pi / 32``):
  ``a (1 + 15 pi/32 (r / R) tan(chi / 2) cos(psi - psi_dw))``, ``chi = (0.6 a + 1) chi0``,
  ``chi0`` the angle of the hub's wind from the shaft, ``psi_dw`` the azimuth the in-plane wind
  points to (AeroDyn BEMTUncoupled.f90, ApplySkewedWakeCorrection; Moriarty and Hansen 2005,
  AeroDyn theory manual, NREL/TP-500-36881, section 4.4);
* the station's loads per length, ``N'`` along ``n`` and ``T'`` along ``e_t`` (:func:`.bem.bem`),
  integrated along the blade by its trapezoidal rule; force ``B <int N' n + T' e_t>`` and moment
  about the rotor apex ``B <int (r e_r - o x_s) x (N' n + T' e_t)>``, ``<.>`` the mean over the
  azimuths (equally spaced: exact for the harmonics below ``azimuths``).

Quasi-steady (no dynamic inflow, no unsteady aerodynamics; a frozen wake is an option): the
rigid rotor's loads are AeroDyn's quasi-steady ones to 1 % (OpenFAST case st12_wd30_loads_qs).
The flexible blades (``modes``) respond quasi-statically at each azimuth: their 1P deflection's
velocity turns the in-plane moment and carries OpenFAST's yaw moment under a yaw error and in
shear (docs/wind_direction.md, part 2).  The in-plane wind's component along the blade (spanwise
flow) is left out as in AeroDyn's BEM.
"""

from __future__ import annotations

import dataclasses
import math

import casadi as ca
import numpy as np

from ...errors import ConvergenceError, InputError
from .bem import BEMSettings, bem
from .blade import Blade

__all__ = ["PITT_PETERS", "TABLE_LOADS", "deflected_blade", "hub_loads", "shear_load_interpolant",
           "shear_load_table", "with_yaw_loads", "yaw_load_interpolant",
           "yaw_load_table"]

#: Pitt and Peters' skewed-wake factor, AeroDyn's ``SkewRedistrFactor`` default ``15 pi / 32``
PITT_PETERS = 15.0 * math.pi / 32.0


def _trapezoid(y, ds):
    return np.add.reduce(ds[:, None] * (y[1:] + y[:-1]) / 2.0, axis=0)


def hub_loads(blade: Blade, wind_m_s: float, rotor_speed_rad_s: float, pitch_rad: float,
              gamma_rad: float, *, tilt_rad: float | None = None, shear_exponent: float = 0.0,
              hub_height_m: float | None = None, skew: bool = True, azimuths: int = 12,
              frozen: bool = False, settings: BEMSettings | None = None,
              modes=None, iterations: int = 4) -> dict:
    """Azimuth-averaged aerodynamic loads on the hub of ``blade``'s rotor in the non-rotating
    shaft frame (module docstring): ``force_N`` ``[Fx (thrust), Fy, Fz]`` and ``moment_Nm``
    ``[Mx (aerodynamic torque), My (tilt), Mz (yaw)]`` about the rotor apex, numpy arrays.

    ``tilt_rad`` defaults to the blade's (the shaft's) tilt; ``shear_exponent`` > 0 needs
    ``hub_height_m``.  ``frozen``: the wake's axial and tangential induction at each station
    held at their mean over the revolution (the skew's redistribution on top), the limit of
    AeroDyn's dynamic wake (``DBEMT_Mod``; its time constant, 1.1 R / U over the induction's
    1 - 1.3 a, about 19 s at 12 m/s on the IEA 15 MW, is well above the 8 s revolution), which
    it filters before the skew correction (BEMT.f90); off by default: the quasi-steady BEM is
    AeroDyn's to 1 % (docs/wind_direction.md).  ``modes`` (:class:`fowtfd.models.blades.BladeModes`): the
    flexible blades, quasi-static at each azimuth (their flap frequency, 0.54 Hz on the IEA
    15 MW, is 4.4 times the revolution's): each azimuth's blade deflected by that azimuth's loads
    (:func:`deflected_blade`) and moving downwind at ``Omega d(deflection)/d(psi)`` (its flap
    velocity, by the azimuthal Fourier series), which the axial wind loses; ``iterations``
    passes from the rigid blade (``tip_deflection_m``: the mean and the 1P amplitude)."""
    if not (np.isfinite(gamma_rad) and abs(gamma_rad) < math.pi / 2):
        raise InputError("gamma_rad", gamma_rad, "a yaw error in (-pi/2, pi/2) rad")
    if shear_exponent and not (hub_height_m and hub_height_m > blade.rotor_radius_m):
        raise InputError("hub_height_m", hub_height_m, "> the rotor radius (a sheared wind)")
    n = int(azimuths)
    if n < 3:
        raise InputError("azimuths", azimuths, "an integer >= 3")
    tilt = blade.tilt_rad if tilt_rad is None else float(tilt_rad)
    args = (wind_m_s, rotor_speed_rad_s, pitch_rad, gamma_rad, tilt, shear_exponent,
            hub_height_m, skew, frozen, BEMSettings() if settings is None else settings)
    blades, vflap = [blade] * n, [0.0] * n
    out = _rotor_loads(blades, vflap, *args)
    if modes is None:
        return out
    p0 = np.zeros(len(blade.span_m)) if blade.prebend_m is None else np.asarray(blade.prebend_m)
    for _ in range(int(iterations)):
        blades = [deflected_blade(blade, modes, out["normal_N_m"][k], out["tangential_N_m"][k],
                                  rotor_speed_rad_s) for k in range(n)]
        d = np.array([p0 - b.prebend_m for b in blades])        # downwind, (azimuth, station)
        harm = np.arange(n // 2 + 1)[:, None]
        vflap = list(np.fft.irfft(1j * harm * np.fft.rfft(d, axis=0), n=n, axis=0)
                     * rotor_speed_rad_s)
        out = _rotor_loads(blades, vflap, *args)
    return {**out, "tip_deflection_m": (float(d[:, -1].mean()), float(np.ptp(d[:, -1]) / 2))}


def _rotor_loads(blades, vflap, wind_m_s, rotor_speed_rad_s, pitch_rad, gamma_rad, tilt,
                 shear_exponent, hub_height_m, skew, frozen, s) -> dict:
    """:func:`hub_loads` with azimuth ``k`` (of ``len(blades)``) seen by ``blades[k]`` moving
    downwind at ``vflap[k]`` (per station); per azimuth its stations' loads."""
    n = len(blades)
    cg, sg, ct, st = math.cos(gamma_rad), math.sin(gamma_rad), math.cos(tilt), math.sin(tilt)
    v_hub = wind_m_s * np.array([cg * ct, sg, cg * st])
    v_ip = math.hypot(v_hub[1], v_hub[2])
    chi0 = math.atan2(v_ip, v_hub[0])
    e_dw = v_hub[1:] / v_ip if v_ip > 0 else np.zeros(2)
    up = np.array([-st, 0.0, ct])                        # the vertical in the shaft frame
    x_s = np.array([1.0, 0.0, 0.0])
    stations = []
    for k, psi in enumerate(2 * np.pi * np.arange(n) / n):
        blade = blades[k]
        rho, r, cone, ds = blade.geometry()
        p = np.zeros(len(rho)) if blade.prebend_m is None else np.asarray(blade.prebend_m, float)
        off = rho * np.sin(blade.cone_rad) + p * np.cos(blade.cone_rad)   # upwind of the apex
        e_r = np.array([0.0, -math.sin(psi), math.cos(psi)])
        e_t = np.array([0.0, -math.cos(psi), -math.sin(psi)])
        pos = r[:, None] * e_r - off[:, None] * x_s
        nrm = np.cos(cone)[:, None] * x_s + np.sin(cone)[:, None] * e_r
        f = np.ones(len(r)) if not shear_exponent else (
            (hub_height_m + pos @ up) / hub_height_m) ** shear_exponent
        V = f[:, None] * v_hub
        kw = {"wind_factor": (np.einsum("ij,ij->i", V, nrm) - vflap[k])
              / (wind_m_s * np.cos(cone)), "inplane_m_s": -(V @ e_t),
              "skew": (chi0, PITT_PETERS * r / r[-1] * float(e_r[1:] @ e_dw)) if skew else None}
        # the axial wind is passed per station
        stations.append((dataclasses.replace(blade, tilt_rad=0.0), e_t, pos, nrm, ds, kw))
    induction = None
    if frozen:   # the wake's induction at each station its mean over the revolution
        qs = [bem(b, wind_m_s, rotor_speed_rad_s, pitch_rad, s, **{**kw, "skew": None})
              for b, *_, kw in stations]
        induction = (np.mean([x.axial_induction for x in qs], axis=0),
                     np.mean([x.tangential_induction for x in qs], axis=0))
    force, moment, normal, tangential = np.zeros(3), np.zeros(3), [], []
    for b, e_t, pos, nrm, ds, kw in stations:
        loads = bem(b, wind_m_s, rotor_speed_rad_s, pitch_rad, s, induction=induction, **kw)
        fl = loads.normal_load_N_m[:, None] * nrm + loads.tangential_load_N_m[:, None] * e_t
        force += _trapezoid(fl, ds)
        moment += _trapezoid(np.cross(pos, fl), ds)
        normal.append(loads.normal_load_N_m)
        tangential.append(loads.tangential_load_N_m)
    k = blades[0].n_blades / n
    return {"force_N": k * force, "moment_Nm": k * moment, "normal_N_m": normal,
            "tangential_N_m": tangential}


def deflected_blade(blade: Blade, modes, normal_N_m, tangential_N_m, rotor_speed_rad_s: float):
    r"""``blade`` with its stations moved out of the rotor plane by the blade modes' static
    response to the loads per length ``normal_N_m`` (out of the plane, downwind) and
    ``tangential_N_m`` (along the motion) at the aerodynamic stations.

    ``modes`` (:class:`fowtfd.models.blades.BladeModes`, ElastoDyn's assumed modes): the
    generalized forces ``f_i = int (N' u1_i - T' u2_i) ds`` (``u2`` is against the rotation),
    the stiffness ``K`` plus the centrifugal stiffening ``Omega^2 int S(s) phi_i' phi_k' ds``,
    ``S(s) = int_s^L m(s') (R_hub + s') ds'`` (the blade's tension per ``Omega^2``; the
    untwisted slopes, as ElastoDyn's ``KBFCent``), ``q = K^-1 f``; the stations' prebend (upwind)
    less ``sum q_i u1_i``.  Gravity (in the rotor plane, averaging out) and the deflection's
    in-plane part are left out."""
    bm = modes
    s_ae = np.asarray(blade.span_m, float)
    sm = bm.s_m
    ds = bm.length_m / len(sm)
    u1 = np.array([np.interp(sm, s_ae, normal_N_m), np.interp(sm, s_ae, tangential_N_m)])
    f = np.array([np.sum(u1[0] * bm.u1[i] - u1[1] * bm.u2[i]) * ds for i in range(bm.n)])
    m = bm.mass_kg * (bm.hub_radius_m + sm)
    S = np.cumsum(m[::-1])[::-1] - 0.5 * m                     # tension at the midpoints / Omega^2
    Kc = rotor_speed_rad_s**2 * np.einsum("j,ij,kj->ik", S * ds, bm.slope, bm.slope)
    q = np.linalg.solve(bm.stiffness + Kc, f)
    # the deflection at the aerodynamic stations (0 at the root, the last element's slope on)
    x = np.concatenate([[0.0], sm, [bm.length_m]])
    d = q @ bm.u1
    d = np.concatenate([[0.0], d, [d[-1] + (d[-1] - d[-2]) / ds * (bm.length_m - sm[-1])]])
    p0 = np.zeros(len(s_ae)) if blade.prebend_m is None else np.asarray(blade.prebend_m, float)
    return dataclasses.replace(blade, prebend_m=p0 - np.interp(s_ae, x, d))


# ----------------------------------------------------------------------------- the table
#: the table's loads, in the frame of the in-plane wind (module docstring of the table below)
TABLE_LOADS = ("cf_par", "cf_perp", "cm_par", "cm_perp")
#: default grid: tip-speed ratio, pitch and the squared sine of the skew (wind to shaft)
#: (the IEA 15 MW's operating range with a yaw error: tsr 6 at 16 m/s, 9 at 8.5 m/s; pitch to
#: 17.5 deg; the skew to 45 deg)
YAW_TSR = np.arange(5.0, 10.0 + 1e-9, 1.0)
YAW_PITCH_RAD = np.radians(np.arange(-2.5, 17.5 + 1e-9, 2.5))
YAW_SIN2_SKEW = np.sin(np.radians([0.0, 15.0, 30.0, 45.0])) ** 2
#: the skew at which the table's row of zero skew is taken (its limit, ``load / sin(skew)``)
_SMALL_SKEW = math.radians(2.0)


def yaw_load_table(blade: Blade, tsr=YAW_TSR, pitch_rad=YAW_PITCH_RAD,
                   sin2_skew=YAW_SIN2_SKEW, *, skew: bool = True, frozen: bool = False,
                   azimuths: int = 8, settings: BEMSettings | None = None,
                   wind_m_s: float = 10.0, modes=None, log=None,
                   rigid_nodes: list | None = None,
                   rotor_speed_rad_s: float | None = None) -> np.ndarray:
    r"""The in-plane hub loads of a rotor in a skewed wind over ``tsr`` x ``pitch_rad`` x
    ``sin2_skew``, shape ``(4, n_tsr, n_pitch, n_skew)`` in the order :data:`TABLE_LOADS`.

    Without shear the rotor is axisymmetric, so its in-plane loads in a wind skewed by ``chi``
    from the shaft turn with the in-plane wind's direction ``e_ip``: the force is
    ``F_par e_ip + F_perp (x_s x e_ip)``, the moment likewise.  Tabulated, at the in-plane wind
    along ``y_s`` (:func:`hub_loads` at ``gamma = chi``, no tilt, no shear), as
    ``C = load / (rho/2 pi R^2 U^2 [R] sin chi)``, ``U`` the wind's magnitude, ``tsr = Omega R / U``
    (with ``modes``, the flexible blades, whose deflection is dimensional: each ``tsr`` node at
    ``rotor_speed_rad_s``, the wind ``Omega R / tsr``, the variable-speed rotor's schedule above
    rated; at a node where their iteration fails, far off the operating range, the rigid
    blades' value, its index appended to ``rigid_nodes``)
    (``sin chi = 0``: the limit, taken at 2 deg); the model's load is then
    ``rho/2 pi R^2 [R] |w| (C_par w_ip + C_perp x_s x w_ip)``, smooth in the wind ``w``."""
    s = BEMSettings() if settings is None else settings
    R = blade.rotor_radius_m
    tsr, pitch_rad, s2 = (np.asarray(a, float) for a in (tsr, pitch_rad, sin2_skew))
    if np.any(s2 < 0) or np.any(s2 >= 1) or np.any(np.diff(s2) <= 0):
        raise InputError("sin2_skew", s2.tolist(), "increasing values in [0, 1)")
    out = np.zeros((4, len(tsr), len(pitch_rad), len(s2)))
    for i, lam in enumerate(tsr):
        if rotor_speed_rad_s is not None:
            wind_m_s = rotor_speed_rad_s * R / lam
        q = 0.5 * s.air_density_kg_m3 * math.pi * R**2 * wind_m_s**2
        if log:
            log(f"[rotor tables] yawed rotor's in-plane loads, tsr {lam:.2f} ({i + 1}/{len(tsr)})")
        for j, th in enumerate(pitch_rad):
            for k, x in enumerate(s2):
                chi = max(math.asin(math.sqrt(x)), _SMALL_SKEW)
                kw = {"tilt_rad": 0.0, "skew": skew, "frozen": frozen, "azimuths": azimuths,
                      "settings": s}
                try:
                    h = hub_loads(blade, wind_m_s, lam * wind_m_s / R, th, chi, modes=modes, **kw)
                except (InputError, ConvergenceError):
                    if modes is None:
                        raise
                    # off the operating range (high tsr and pitch: the blades pushed upwind,
                    # the flap velocity reversing the tip's axial wind): the rigid blades there
                    h = hub_loads(blade, wind_m_s, lam * wind_m_s / R, th, chi, **kw)
                    if rigid_nodes is not None:
                        rigid_nodes.append((i, j, k))
                f, m = h["force_N"], h["moment_Nm"]
                out[:, i, j, k] = np.array([f[1], f[2], m[1] / R, m[2] / R]) / (q * math.sin(chi))
    return out


def yaw_load_interpolant(tsr, pitch_rad, sin2_skew, table) -> ca.Function:
    """Cubic B-spline ``yawload: [tsr; pitch_rad; sin2_skew] -> 4 coefficients``
    (:data:`TABLE_LOADS`)."""
    grid = [np.asarray(g, float).tolist() for g in (tsr, pitch_rad, sin2_skew)]
    # CasADi's multi-output layout: the output index fastest, then the grid's first axis
    return ca.interpolant("yawload", "bspline", grid,
                          np.asarray(table, float).ravel(order="F").tolist())


def with_yaw_loads(tables, blade: Blade, tsr=YAW_TSR, pitch_rad=YAW_PITCH_RAD,
                   sin2_skew=YAW_SIN2_SKEW, *, shear_hub_height_m: float | None = None,
                   shear_exponent: float = 0.14, **kw):
    """``tables`` (:class:`.tables.RotorTables`) with the in-plane load table of ``blade``
    (:func:`yaw_load_table`, ``kw`` passed on: ``modes``, ``rotor_speed_rad_s``, ``azimuths``;
    the BEM settings the table's own) and, given ``shear_hub_height_m``, the shear's
    (:func:`shear_load_table` at ``shear_exponent``)."""
    s = BEMSettings(**tables.bem_settings)
    grid = tuple(np.asarray(g, float) for g in (tsr, pitch_rad, sin2_skew))
    shear = None
    if shear_hub_height_m is not None:
        shear = shear_load_table(blade, grid[0], grid[1], hub_height_m=shear_hub_height_m,
                                 shear_exponent=shear_exponent, settings=s,
                                 **{k: v for k, v in kw.items()
                                    if k in ("modes", "rotor_speed_rad_s", "azimuths", "log")})
    return dataclasses.replace(tables, yaw_tsr=grid[0], yaw_pitch_rad=grid[1],
                               yaw_sin2_skew=grid[2],
                               yaw_loads=yaw_load_table(blade, *grid, settings=s, **kw),
                               yaw_shear_loads=shear)


def shear_load_table(blade: Blade, tsr=YAW_TSR, pitch_rad=YAW_PITCH_RAD, *, hub_height_m: float,
                     shear_exponent: float = 0.14, modes=None,
                     rotor_speed_rad_s: float | None = None, azimuths: int = 8,
                     settings: BEMSettings | None = None, wind_m_s: float = 10.0,
                     log=None) -> np.ndarray:
    """The in-plane hub loads the power-law shear adds to the aligned, untilted rotor, per unit
    shear exponent, over ``tsr`` x ``pitch_rad``: shape ``(4, n_tsr, n_pitch)``, ``(Fy, Fz) /
    (rho/2 pi R^2 U^2)`` and ``(My, Mz) / (rho/2 pi R^3 U^2)`` in the shaft frame (``z_s`` up),
    the loads at ``shear_exponent`` less those without shear, over ``shear_exponent``.  With the
    flexible blades (``modes``; each ``tsr`` at ``rotor_speed_rad_s``) the shear's 1P load makes
    a 1P flap response whose velocity turns part of the tilt moment into a yaw moment.  Added to
    :func:`yaw_load_table`'s in the model: the shear's and the skew's effects superposed (at
    st12_wd30 the shear's share with a 30 deg yaw error is within 1 MN m of the aligned one)."""
    s = BEMSettings() if settings is None else settings
    R = blade.rotor_radius_m
    out = np.zeros((4, len(tsr), len(pitch_rad)))
    for i, lam in enumerate(np.asarray(tsr, float)):
        if rotor_speed_rad_s is not None:
            wind_m_s = rotor_speed_rad_s * R / lam
        q = 0.5 * s.air_density_kg_m3 * math.pi * R**2 * wind_m_s**2
        if log:
            log(f"[rotor tables] the shear's in-plane loads, tsr {lam:.2f} ({i + 1}/{len(tsr)})")
        for j, th in enumerate(np.asarray(pitch_rad, float)):
            kw = {"tilt_rad": 0.0, "azimuths": azimuths, "settings": s, "modes": modes,
                  "hub_height_m": hub_height_m}
            om = lam * wind_m_s / R
            h1 = hub_loads(blade, wind_m_s, om, th, 0.0, shear_exponent=shear_exponent, **kw)
            h0 = hub_loads(blade, wind_m_s, om, th, 0.0, **kw)
            df, dm = h1["force_N"] - h0["force_N"], h1["moment_Nm"] - h0["moment_Nm"]
            out[:, i, j] = np.array([df[1], df[2], dm[1] / R, dm[2] / R]) / (q * shear_exponent)
    return out


def shear_load_interpolant(tsr, pitch_rad, table) -> ca.Function:
    """Cubic B-spline ``yawshear: [tsr; pitch_rad] -> 4 coefficients`` (:func:`shear_load_table`)."""
    grid = [np.asarray(g, float).tolist() for g in (tsr, pitch_rad)]
    return ca.interpolant("yawshear", "bspline", grid,
                          np.asarray(table, float).ravel(order="F").tolist())
