"""Generated C of Newman's slow drift from the wave preview, for the observers' drift inputs.

An observer of a plant with slow drift takes the drift's load as known inputs
(``slow_drift_<dof>``, :mod:`fowtfd.linearize.model`), which its caller computes from the preview
it holds: the causal FIR of :class:`fowtfd.models.hydro.qtf.SlowDriftFilter`.  This module writes
that FIR as one strict C99 file pair, ``fowtfd_slow_drift.{h,c}``, beside the observer's (the
observers' own C API is unchanged: the loads stay inputs).  The taps are ``static const`` tables
in hexadecimal floating literals (the Python numbers bit for bit), the state a caller-owned ring
buffer of the last ``K`` preview samples, no heap::

    void fowtfd_drift_init(fowtfd_drift_state *s);          /* a calm sea: the buffer zero */
    void fowtfd_drift_step(fowtfd_drift_state *s, fowtfd_drift_real preview,
                           fowtfd_drift_real load[FOWTFD_DRIFT_ND]);

``step`` pushes the sample ``preview = eta(t_k + D)`` and returns the loads at ``t_k`` [N, N m]
of the DOFs the header names, in the order of the observer's drift inputs: per DOF
``Re{z_1 conj(z_2)} = Re z_1 Re z_2 + Im z_1 Im z_2``, ``z = sum_m g_m p[k - m]`` (4 K
multiply-adds per DOF: 2,164 at K = 541).  A preview that is not finite is taken as 0 (the
buffer stays finite).  Tested against :meth:`~fowtfd.models.hydro.qtf.SlowDriftFilter.load`.
"""

from __future__ import annotations

import ctypes
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..codegen import c_table, compile_library
from ..io import atomic_path
from ..codegen import STRICT

__all__ = ["generate_drift", "build_drift", "CompiledDrift"]

_HEADER = """/* fowtfd: Newman's slow drift from the wave preview (generated); loads of @NAMES@. */
#ifndef FOWTFD_SLOW_DRIFT_H
#define FOWTFD_SLOW_DRIFT_H
#define FOWTFD_DRIFT_K @K@          /* taps: the preview @D@ s ahead, @P@ s back */
#define FOWTFD_DRIFT_ND @ND@         /* DOFs: @NAMES@ */
#define FOWTFD_DRIFT_DT @DT@
#ifdef __cplusplus
extern "C" {
#endif
typedef @REAL@ fowtfd_drift_real;
typedef struct {
    fowtfd_drift_real p[FOWTFD_DRIFT_K];   /* the last K preview samples (ring buffer) */
    long head;                             /* where the newest one is */
} fowtfd_drift_state;
void fowtfd_drift_init(fowtfd_drift_state *s);
void fowtfd_drift_step(fowtfd_drift_state *s, fowtfd_drift_real preview,
                       fowtfd_drift_real load[FOWTFD_DRIFT_ND]);
void fowtfd_drift_run(fowtfd_drift_state *s, long n, const fowtfd_drift_real *preview,
                      fowtfd_drift_real *load);
#ifdef __cplusplus
}
#endif
#endif
"""

_BODY = """
#define K FOWTFD_DRIFT_K
#define ND FOWTFD_DRIFT_ND
typedef fowtfd_drift_real dreal;

void fowtfd_drift_init(fowtfd_drift_state *s) {
    int m;
    for (m = 0; m < K; ++m) s->p[m] = (dreal)0;
    s->head = 0;
}

void fowtfd_drift_step(fowtfd_drift_state *s, dreal preview, dreal load[ND]) {
    int i, m, j;
    s->head = s->head + 1 < K ? s->head + 1 : 0;
    s->p[s->head] = isfinite(preview) ? preview : (dreal)0;
    for (i = 0; i < ND; ++i) {
        const dreal *a = G1R + i * K, *b = G1I + i * K, *c = G2R + i * K, *d = G2I + i * K;
        dreal r1 = (dreal)0, i1 = (dreal)0, r2 = (dreal)0, i2 = (dreal)0;
        for (m = 0, j = (int)s->head; m < K; ++m) {      /* tap m on p[k - m] */
            dreal v = s->p[j];
            r1 += a[m] * v; i1 += b[m] * v; r2 += c[m] * v; i2 += d[m] * v;
            j = j > 0 ? j - 1 : K - 1;
        }
        load[i] = r1 * r2 + i1 * i2;
    }
}

void fowtfd_drift_run(fowtfd_drift_state *s, long n, const dreal *preview, dreal *load) {
    long k;
    for (k = 0; k < n; ++k) fowtfd_drift_step(s, preview[k], load + k * ND);
}
"""


def generate_drift(f, out_dir, *, float32: bool = False) -> dict:
    """Write ``fowtfd_slow_drift.h`` and ``.c`` for the filter ``f``
    (:class:`~fowtfd.models.hydro.qtf.SlowDriftFilter`) into ``out_dir``; returns the paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    K, nd = f.taps.shape[1], len(f.dofs)
    names = ", ".join(f.names)
    head = (_HEADER.replace("@K@", str(K)).replace("@ND@", str(nd)).replace("@NAMES@", names)
            .replace("@D@", f"{f.preview_s:g}").replace("@P@", f"{(K - 1) * f.dt - f.preview_s:g}")
            .replace("@DT@", repr(f.dt)).replace("@REAL@", "float" if float32 else "double"))
    tab = "".join(c_table(k, v, float32=float32, per_line=4).replace("const float", "const dreal")
                  .replace("const double", "const dreal")
                  for k, v in (("G1R", f.taps_signed.real), ("G1I", f.taps_signed.imag),
                               ("G2R", f.taps.real), ("G2I", f.taps.imag)))
    body = _BODY.replace("typedef fowtfd_drift_real dreal;\n",
                         "typedef fowtfd_drift_real dreal;\n" + tab)
    src = ("/* fowtfd: Newman's slow drift from the wave preview (generated). */\n"
           "#include <math.h>\n#include \"fowtfd_slow_drift.h\"\n" + body)
    files = {"fowtfd_slow_drift.h": head, "fowtfd_slow_drift.c": src}
    for name, text in files.items():
        with atomic_path(out / name) as tmp:
            tmp.write_text(text)
    return {k: str(out / k) for k in files}


@dataclass
class CompiledDrift:
    library: Path
    K: int
    nd: int
    compiled_now: bool

    def __post_init__(self):
        self._lib = ctypes.CDLL(str(self.library))

    def run(self, preview) -> np.ndarray:
        """The loads (N, nd) of the preview series from ``fowtfd_drift_init`` (a calm sea)."""
        class State(ctypes.Structure):
            _fields_ = [("p", ctypes.c_double * self.K), ("head", ctypes.c_long)]
        p = np.ascontiguousarray(preview, np.float64)
        out = np.empty((len(p), self.nd))
        st = State()
        dp = lambda a: a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))     # noqa: E731
        self._lib.fowtfd_drift_init(ctypes.byref(st))
        self._lib.fowtfd_drift_run(ctypes.byref(st), ctypes.c_long(len(p)), dp(p), dp(out))
        return out


def build_drift(f, *, flags=STRICT) -> CompiledDrift:
    """Generate, compile with the strict flags (cached by the source's hash) and load."""
    with tempfile.TemporaryDirectory() as d:
        paths = generate_drift(f, d)
        unit = Path(d) / ".fowtfd_slow_drift_unit.c"
        unit.write_text(Path(paths["fowtfd_slow_drift.c"]).read_text().replace(
            '#include "fowtfd_slow_drift.h"', Path(paths["fowtfd_slow_drift.h"]).read_text()))
        lib, now = compile_library(unit, name="fowtfd_slow_drift", flags=tuple(flags))
    return CompiledDrift(library=lib, K=f.taps.shape[1], nd=len(f.dofs), compiled_now=now)
