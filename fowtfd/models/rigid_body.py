r"""The rigid platform's equations of motion, exact at large angles (CasADi SX).

:func:`rigid_body_function` is the Newton-Euler form the FOWT model uses
(:mod:`fowtfd.models.fowt`); :func:`rigid_body_lagrange` the same dynamics from Lagrange's
equations, the independent derivation the tests hold it to (tests/test_fowt.py).  Coordinates
``xi = [surge, sway, heave, roll, pitch, yaw]`` (Tait-Bryan angles, :mod:`.kinematics`),
``nu = [r'; omega] = G(xi) xi'``.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from .kinematics import rotation_matrix

__all__ = ["rigid_body_function", "rigid_body_lagrange"]


def _frames(xi):
    R = rotation_matrix(xi[3], xi[4], xi[5])
    cp, sp, cy, sy = ca.cos(xi[4]), ca.sin(xi[4]), ca.cos(xi[5]), ca.sin(xi[5])
    E = ca.vertcat(ca.horzcat(cy * cp, -sy, 0), ca.horzcat(sy * cp, cy, 0), ca.horzcat(-sp, 0, 1))
    Z = ca.SX.zeros(3, 3)
    G = ca.vertcat(ca.horzcat(ca.SX.eye(3), Z), ca.horzcat(Z, E))
    R6 = ca.vertcat(ca.horzcat(R, Z), ca.horzcat(Z, R))
    return R, E, G, R6


def rigid_body_function(M_body: np.ndarray, A_inf: np.ndarray) -> ca.Function:
    """``xi'' = (G^T M6 G + A_inf)^-1 G^T (F - b - M6 G' xi')`` of the rigid platform (SX, exact).

    Newton-Euler about the moving reference point O: with ``nu = [v_O; omega] = G xi'``, the
    inertial spatial inertia ``M6 = R6 M_b R6^T`` and ``c = R c_b`` the CoG offset,
    ``M6 nu' + b = F``, ``b = [m omega x (omega x c); omega x (I_O omega)]``.  Projected on the
    coordinates by ``G^T`` (virtual work) these are Lagrange's equations of
    :func:`rigid_body_lagrange`, which the tests use as the independent derivation; this form
    has 6x fewer operations.  Also returns ``Q = G^T F``."""
    xi, dxi, F = ca.SX.sym("xi", 6), ca.SX.sym("dxi", 6), ca.SX.sym("F", 6)
    R, E, G, R6 = _frames(xi)
    Mb = np.asarray(M_body, float)
    m = Mb[0, 0]
    S = Mb[3:6, 0:3] / m                                    # [c_b]x in platform axes
    c = ca.mtimes(R, ca.DM([S[2, 1], S[0, 2], S[1, 0]]))
    I_O = ca.mtimes([R, ca.DM(Mb[3:6, 3:6]), R.T])
    M6 = ca.mtimes([R6, ca.DM(Mb), R6.T])
    omega = ca.mtimes(E, dxi[3:6])
    # G' xi' = [0; E' xi'_ang], E' xi'_ang by a directional derivative of E(xi) xi'_ang
    w_const = ca.SX.sym("w", 3)
    Edot_w = ca.substitute(ca.jtimes(ca.mtimes(E, w_const), xi, dxi), w_const, dxi[3:6])
    b = ca.vertcat(m * ca.cross(omega, ca.cross(omega, c)), ca.cross(omega, ca.mtimes(I_O, omega)))
    rhs = F - b - ca.mtimes(M6, ca.vertcat(ca.SX.zeros(3), Edot_w))
    Q = ca.mtimes(G.T, F)
    Mq = ca.mtimes([G.T, M6, G]) + ca.DM(A_inf)
    acc = ca.solve(Mq, ca.mtimes(G.T, rhs))
    return ca.Function("rigid_body", [xi, dxi, F], [acc, Q], ["xi", "dxi", "F"], ["acc", "Q"],
                       {"cse": True})


def rigid_body_lagrange(M_body: np.ndarray, A_inf: np.ndarray) -> ca.Function:
    """The same dynamics from Lagrange's equations, ``T = 1/2 xi'^T G^T R6 M_b R6^T G xi'``
    differentiated by CasADi: ``(M + A_inf) xi'' = G^T F - (d(M xi')/dxi xi' - dT/dxi)``
    (the reference the tests compare :func:`rigid_body_function` with)."""
    xi, dxi, F = ca.SX.sym("xi", 6), ca.SX.sym("dxi", 6), ca.SX.sym("F", 6)
    R, E, G, R6 = _frames(xi)
    Mx = ca.mtimes([G.T, R6, ca.DM(M_body), R6.T, G])
    T = 0.5 * ca.mtimes([dxi.T, Mx, dxi])
    p = ca.gradient(T, dxi)
    c = ca.mtimes(ca.jacobian(p, xi), dxi) - ca.gradient(T, xi)
    Q = ca.mtimes(G.T, F)
    acc = ca.solve(Mx + ca.DM(A_inf), Q - c)
    return ca.Function("rigid_body_lagrange", [xi, dxi, F], [acc, Q], ["xi", "dxi", "F"],
                       ["acc", "Q"])
