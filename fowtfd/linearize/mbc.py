r"""The multi-blade coordinate (MBC) transform of a three-bladed rotor's linear model.

Implemented from its published definition: G. Bir, "Multi-Blade Coordinate Transformation and
its Application to Wind Turbine Analysis", AIAA 2008-1300 / NREL/CP-500-42553 (2008), eqs. 1-31.
A rotating-frame quantity of blade ``b`` (``b = 1, 2, 3``, azimuth
:math:`\psi_b = \psi + 2\pi (b - 1)/3`, :math:`\psi` blade 1's) is expanded into the collective,
cosine-cyclic and sine-cyclic non-rotating coordinates

.. math::  q_b = q_0 + q_c \cos\psi_b + q_s \sin\psi_b , \qquad
    q_{rot} = t_1(\psi)\, q_{nr},\quad t_1 = [1,\ \cos\psi_b,\ \sin\psi_b]_{b=1..3}

For a first-order model ``x' = A x + B u`` whose states hold second-order DOFs as
(displacement, velocity) pairs, with the rotor at constant speed :math:`\Omega`,

.. math::  x = T x_{nr},\quad T = \begin{bmatrix} t_1 & 0\\ \Omega t_2 & t_1\end{bmatrix},\quad
    \dot T = \begin{bmatrix} \Omega t_2 & 0\\ \Omega^2 t_3 & \Omega t_2\end{bmatrix}

with :math:`t_2 = dt_1/d\psi = [0, -\sin\psi_b, \cos\psi_b]`,
:math:`t_3 = dt_2/d\psi = [0, -\cos\psi_b, -\sin\psi_b]`, so that

.. math::  A_{nr} = T^{-1}(A T - \dot T),\quad B_{nr} = T^{-1} B\, T_u,\quad
    C_{nr} = T_y^{-1} C\, T,\quad D_{nr} = T_y^{-1} D\, T_u

(first-order rotating states take :math:`t_1` and :math:`\Omega t_2` alone; rotating inputs and
outputs :math:`t_1`).  A rotor whose blades are isotropic gives an ``A_nr`` independent of the
azimuth; otherwise the average over azimuths is the usual time-invariant approximation (Bir 2008,
section "MBC-based analysis").  Pure numpy.
"""

from __future__ import annotations

import numpy as np

__all__ = ["Triplet", "mbc_transform", "t1", "t2", "t3"]

_OFFSETS = 2 * np.pi * np.arange(3) / 3


def _angles(psi: float) -> np.ndarray:
    return psi + _OFFSETS


def t1(psi: float) -> np.ndarray:
    """``t_1(psi)``: rotating = t_1 @ [collective, cosine, sine] (3 x 3, rows the blades)."""
    a = _angles(psi)
    return np.column_stack([np.ones(3), np.cos(a), np.sin(a)])


def t2(psi: float) -> np.ndarray:
    """``d t_1 / d psi``."""
    a = _angles(psi)
    return np.column_stack([np.zeros(3), -np.sin(a), np.cos(a)])


def t3(psi: float) -> np.ndarray:
    """``d t_2 / d psi``."""
    a = _angles(psi)
    return np.column_stack([np.zeros(3), -np.cos(a), -np.sin(a)])


class Triplet(tuple):
    """Indices of one rotating quantity on blades 1, 2, 3 and, for a second-order DOF, of its
    velocity states: ``Triplet((p1, p2, p3), (v1, v2, v3))`` or ``Triplet((x1, x2, x3), None)``."""

    def __new__(cls, pos, vel=None):
        return super().__new__(cls, (tuple(int(i) for i in pos),
                                     None if vel is None else tuple(int(i) for i in vel)))


def _state_transform(n: int, triplets, psi: float, omega: float):
    """``T`` and ``dT/dt`` (n x n) for the rotating state ``triplets`` at azimuth ``psi``."""
    T, Td = np.eye(n), np.zeros((n, n))
    a1, a2, a3 = t1(psi), t2(psi), t3(psi)
    for pos, vel in triplets:
        p = np.array(pos)
        T[np.ix_(p, p)] = a1
        Td[np.ix_(p, p)] = omega * a2
        if vel is not None:
            v = np.array(vel)
            T[np.ix_(v, v)] = a1
            T[np.ix_(v, p)] = omega * a2
            Td[np.ix_(v, v)] = omega * a2
            Td[np.ix_(v, p)] = omega ** 2 * a3
    return T, Td


def _signal_transform(n: int, triplets, psi: float) -> np.ndarray:
    """``T_u`` or ``T_y``: rotating inputs/outputs (triplets of indices) take ``t_1``."""
    T = np.eye(n)
    for idx in triplets:
        i = np.array(idx)
        T[np.ix_(i, i)] = t1(psi)
    return T


def mbc_transform(A, B, C, D, psi: float, omega: float, states=(), inputs=(), outputs=()):
    """The non-rotating ``(A, B, C, D)`` of a model linearized at blade-1 azimuth ``psi`` [rad]
    and rotor speed ``omega`` [rad/s] (module docstring).

    ``states``: :class:`Triplet` s of the rotating states; ``inputs``, ``outputs``: triplets of
    indices of rotating inputs and outputs (blades 1, 2, 3).  After the transform, the first index
    of each triplet holds the collective coordinate, the second the cosine, the third the sine
    one.  ``B``, ``C``, ``D`` may be ``None``."""
    A = np.asarray(A, float)
    n = A.shape[0]
    T, Td = _state_transform(n, states, psi, omega)
    Ti = np.linalg.inv(T)
    An = Ti @ (A @ T - Td)
    Tu = None if B is None and D is None else _signal_transform(
        (B if B is not None else D).shape[1], inputs, psi)
    Bn = None if B is None else Ti @ np.asarray(B, float) @ Tu
    Tyi = None if C is None and D is None else np.linalg.inv(_signal_transform(
        (C if C is not None else D).shape[0], outputs, psi))
    Cn = None if C is None else Tyi @ np.asarray(C, float) @ T
    Dn = None if D is None else Tyi @ np.asarray(D, float) @ Tu
    return An, Bn, Cn, Dn
