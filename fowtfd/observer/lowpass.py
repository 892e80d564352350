r"""The rotor-speed low-pass of the scheduled observer: the measurement filtered, the filter modelled.

**Why.**  OpenFAST's rotor speed carries a line near 1.75 Hz from the flexible blades
(``docs/detect.md``, "Why the fresh hours false-alarm": 75 % of the rotor-speed innovation's
variance lies in 1.5-3 Hz, and in gusts it rings at 6-7 times its run level, which is what
alarmed two fresh healthy hours).  fowtfd's model has rigid blades, so no noise model makes that
line white: it is a model error with a time-varying level.  A turbine's controller faces the
same signal and low-passes it; ROSCO filters the generator speed with a second-order low-pass
(``F_LPFType 2``) at ``F_LPFCornerFreq`` with damping ``F_LPFDamping`` (the VolturnUS-S
DISCON.IN: 1.0081 rad/s, 0.7).

**How.**  The observer does what the controller does, and says so in its model:

.. math::  \ddot y_f = \omega_c^2\,(\Omega - y_f) - 2\zeta\omega_c\,\dot y_f

two states, ``[y_f, \dot y_f]``, driven by the model's rotor speed ``\Omega`` and inserted before
the wind state (which stays last); the rotor-speed row of ``C`` reads ``y_f``.  The measured
rotor speed passes through the same filter discretized by Tustin's rule at the observer's step
(:func:`measured_lowpass`), which follows the continuous filter driven by the continuous signal
to second order in ``dt`` with no half-step lag (a zero-order hold of the samples would lag by
``dt/2``).  The filter is exact, so its states get no process noise beyond the design's floor.
At 1.75 Hz the default corner passes 0.8 % of the line's amplitude; at the platform's pitch
frequency (0.036 Hz) 99.9 %.  Tests: ``tests/test_lowpass.py`` (the Tustin filter against the
continuous filter's exact response, the augmented model's steady state and transfer function).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.signal

from ..errors import InputError

__all__ = ["SpeedLowpass", "insert_lowpass", "lowpass_for", "lowpass_op", "measured_lowpass"]

#: the output the low-pass filters (the observers' rotor-speed output, rad/s)
FILTERED_OUTPUT = "rotor_speed"


@dataclass(frozen=True)
class SpeedLowpass:
    """A second-order low-pass on output ``index`` (corner ``omega_c`` [rad/s], damping ``zeta``)."""

    index: int
    omega_c: float
    zeta: float

    def continuous(self):
        """``(A, B, C)`` of the filter alone, state ``[y_f, y_f']``, input the unfiltered signal."""
        w, z = self.omega_c, self.zeta
        return (np.array([[0.0, 1.0], [-w * w, -2 * z * w]]), np.array([[0.0], [w * w]]),
                np.array([[1.0, 0.0]]))

    def tustin(self, dt: float):
        """The filter discretized by Tustin's rule at ``dt``: ``(b, a)`` of a difference equation."""
        w, z = self.omega_c, self.zeta
        return scipy.signal.bilinear([w * w], [1.0, 2 * z * w, w * w], fs=1.0 / dt)

    def discrete(self, dt: float):
        """:meth:`tustin` in state space, ``s+ = A s + B y``, output ``C s + D y``: ``(A (2, 2),
        B (2,), C (2,), D, s0 (2,))`` with ``s0`` the state at rest on a unit input (the
        generated C's tables are these)."""
        A, B, C, D = (np.asarray(m, float) for m in scipy.signal.tf2ss(*self.tustin(dt)))
        return A, B[:, 0], C[0], float(D[0, 0]), np.linalg.solve(np.eye(2) - A, B[:, 0])


def lowpass_for(output_names, corner_hz: float, damping: float, dt: float) -> SpeedLowpass | None:
    """The low-pass of an observer measuring ``output_names`` (None if ``corner_hz`` is 0).

    ``corner_hz`` must lie in (0, 1 / (4 dt)): below half the observer's Nyquist frequency, so
    that Tustin's frequency warping stays under 25 % at the corner; ``damping`` in [0.3, 2].
    """
    if corner_hz == 0:
        return None
    if not 0 < corner_hz < 0.25 / dt:
        raise InputError("rotor_speed_lowpass_hz", corner_hz,
                         f"0 (off) or (0, {0.25 / dt:g}) Hz: below a quarter of the observer's "
                         f"sample rate ({1 / dt:g} Hz)")
    if not 0.3 <= damping <= 2.0:
        raise InputError("rotor_speed_lowpass_damping", damping, "[0.3, 2]")
    names = list(output_names)
    if FILTERED_OUTPUT not in names:
        raise InputError("rotor_speed_lowpass_hz", corner_hz,
                         f"0: the observer does not measure {FILTERED_OUTPUT!r} (it measures "
                         f"{', '.join(names)})")
    return SpeedLowpass(index=names.index(FILTERED_OUTPUT), omega_c=2 * math.pi * corner_hz,
                        zeta=float(damping))


def insert_lowpass(Aa: np.ndarray, Ba: np.ndarray, Ca: np.ndarray, lp: SpeedLowpass):
    """The continuous wind-augmented model ``(Aa, Ba, Ca)`` (wind state last) with the low-pass's
    two states inserted before the wind state and the filtered output read from them."""
    n = Aa.shape[0] - 1                           # states before the wind's
    Af, Bf, Cf = lp.continuous()
    A = np.zeros((n + 3, n + 3))
    A[:n, :n], A[:n, n + 2], A[n + 2, :n], A[n + 2, n + 2] = (
        Aa[:n, :n], Aa[:n, n], Aa[n, :n], Aa[n, n])
    A[n:n + 2, n:n + 2] = Af
    A[n:n + 2, :n] = Bf @ Ca[lp.index:lp.index + 1, :n]   # driven by the model's rotor speed
    A[n:n + 2, n + 2:] = Bf @ Ca[lp.index:lp.index + 1, n:]
    B = np.vstack([Ba[:n], np.zeros((2, Ba.shape[1])), Ba[n:]])
    C = np.hstack([Ca[:, :n], np.zeros((Ca.shape[0], 2)), Ca[:, n:]])
    C[lp.index] = 0.0
    C[lp.index, n:n + 2] = Cf
    return A, B, C


def lowpass_op(x_op: np.ndarray, y_op: np.ndarray, lp: SpeedLowpass | None) -> np.ndarray:
    """The operating point of the filter's states after ``x_op`` (none without a filter): at rest
    on the operating rotor speed (unit DC gain), so that scheduling moves them consistently."""
    return x_op if lp is None else np.concatenate([x_op, [y_op[lp.index], 0.0]])


def measured_lowpass(Y: np.ndarray, lp: SpeedLowpass, dt: float) -> np.ndarray:
    """``Y`` (N, p) with column ``lp.index`` filtered (Tustin, :meth:`SpeedLowpass.tustin`),
    starting at rest on its first finite sample.  A non-finite sample gives a non-finite output
    and leaves the filter's state where it was (the observer predicts over it)."""
    Y = np.array(Y, float)
    y = Y[:, lp.index]
    ok = np.isfinite(y)
    if not ok.any():
        return Y
    Ad, Bd, Cd, Dd, s0 = lp.discrete(dt)
    s = s0 * y[np.argmax(ok)]
    out = np.full_like(y, np.nan)
    for k in range(len(y)):
        if ok[k]:
            out[k] = Cd @ s + Dd * y[k]
            s = Ad @ s + Bd * y[k]
    Y[:, lp.index] = out
    return Y
