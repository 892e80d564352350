"""Generated, dependency-free C99 for the observer step (``fowtfd codegen``).

Layout of the output directory::

    fowtfd_observer.h   the API: sizes and status codes as #defines, fowtfd_observer_t (state and
                        work arrays, caller-owned: no heap, no global mutable state), init /
                        reset / step / run / size; compiles as C++ too (extern "C")
    fowtfd_observer.c   the observer's matrices as constant tables and the step as dense loops
    main.c              example: a few steps at the operating point
    replay.c            reads rows "u1..um y1..yp" from stdin, writes "y_hat_1..p z_1..p d alarm"
    Makefile            gcc -std=c99 -Wall -Wextra -Werror -pedantic -O2

Signals are physical (SI: blade pitch rad, wind m/s, generator torque N m on the high-speed
shaft, previewed wave elevation m; rotor speed rad/s, surge m, pitch rad): the operating point is
subtracted inside.  ``fowtfd_observer_step`` returns 0 after a normal update, 1 when a measurement
(or its residual) was not finite (prediction only: the state is not poisoned; ``z``, ``d`` and
``alarm`` are 0), 2 when an input was not finite (nothing is updated), 3 when finite but absurd
inputs overflowed the update (the state is reset to the operating point): the state is finite
after every call.

The step is the one of :meth:`fowtfd.observer.Observer.step_function`: ``y_hat = C x``,
``z = y - y_op - y_hat``, ``x+ = [A B L] [x; u - u_op; valid z]`` and the Mahalanobis distance of
``z``.  The tables are hexadecimal floating literals (the Python numbers bit for bit, or rounded
once to float with ``float32``); ``[A B L]`` is stored in blocks of ``RB`` rows, column-major
inside a block, so that the product is ``n + m + p`` updates of ``RB`` contiguous accumulators: a
fixed-length loop without a reduction, which compilers vectorise at ``-O2`` with no fast-math
(the summation order of every row is the plain column order, so a vectorised build and a scalar
one, e.g. a Cortex-M4F's, give the same bits).  CasADi's SX code of the same function (one
straight-line multiply-add per matrix entry, every entry an immediate) cost 3.4 instructions per
multiply-add and would not fit a microcontroller's flash; ``benchmarks/bench_observer.py``
measures this one.
"""

from __future__ import annotations

import ctypes
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..codegen import c_table, compile_library
from ..errors import FowtfdError
from . import DetectorParams

__all__ = ["generate", "CompiledObserver", "build"]

STRICT = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2")


#: rows per block of the state update: 16 accumulators (eight SSE2 / four AVX registers of
#: doubles, sixteen of a Cortex-M4F's 32 single registers), a fixed-length axpy per column
RB = 16


def _layout(obs):
    """``G = [[A B L]; C [A B L]]`` (``n + p`` rows: the new state and its predicted output),
    padded with zero rows to ``NP``, a multiple of ``RB``; per block of ``RB`` rows the columns
    that are not all zero (a third of ``[A B L]`` is exact zeros: the excitation and radiation
    states' blocks), each as ``RB`` contiguous numbers.  Returns ``(NP, strips, cols, start)``."""
    n, m, p = obs.n, obs.B.shape[1], obs.C.shape[0]
    G = np.hstack([obs.A, obs.B, obs.L])
    rows = np.vstack([G, obs.C @ G])
    nb = -(-(n + p) // RB)
    full = np.zeros((nb * RB, n + m + p))
    full[:n + p] = rows
    strips, cols, start = [], [], [0]
    for b in range(nb):
        blk = full[b * RB:(b + 1) * RB]
        keep = np.flatnonzero(np.any(blk != 0, axis=0))
        strips.append(blk[:, keep].T)              # [column][row]
        cols.extend(int(j) for j in keep)
        start.append(len(cols))
    return nb * RB, np.concatenate(strips), np.array(cols), np.array(start)


def _tables(obs, float32: bool) -> str:
    p = obs.C.shape[0]
    det = obs.detector or DetectorParams.none(p)
    NP, strips, cols, start = _layout(obs)
    has_det = bool(np.isfinite(det.threshold))
    thr = float(det.threshold) if has_det else 0.0
    tab = lambda name, v: c_table(name, v, float32=float32)          # noqa: E731
    ints = lambda name, v, t: (f"static const {t} {name}[{len(v)}] = {{\n    "      # noqa: E731
                               + ",".join(("\n    " if i and i % 16 == 0 else " ") + str(int(x))
                                          for i, x in enumerate(v)).strip() + "\n};\n")
    return (f"#define NP {NP}\n"
            + tab("FOWTFD_U_OP", obs.u_op) + tab("FOWTFD_Y_OP", obs.y_op)
            + tab("FOWTFD_Z_MEAN", det.z_mean) + tab("FOWTFD_SIGMA_INV", det.sigma_inv)
            + tab("FOWTFD_THRESHOLD", [thr])
            + f"static const int FOWTFD_HAS_DETECTOR = {int(has_det)};\n"
            + ints("FOWTFD_COL", cols, "unsigned short") + ints("FOWTFD_START", start, "int")
            + tab("FOWTFD_G", strips))


def _vector_kernel(nv: int, lanes: int) -> list:
    """The block's accumulators as ``nv`` vectors of ``lanes`` numbers (GNU C vector types)."""
    v = [f"v{i}" for i in range(nv)]
    gs = [f"g{i}" for i in range(nv)]
    out = ["        fowtfd_vec " + ", ".join(f"{x} = {{0}}" for x in v) + ", " + ", ".join(gs) + ";",
           "        for (k = FOWTFD_START[b]; k < FOWTFD_START[b + 1]; ++k, g += RB) {",
           "            const fowtfd_real wj = w[FOWTFD_COL[k]];"]
    out += [f"            memcpy(&{gs[i]}, g + {i * lanes}, sizeof {gs[i]});" for i in range(nv)]
    out += [f"            {v[i]} += {gs[i]} * wj;" for i in range(nv)]
    out.append("        }")
    out += [f"        memcpy(o + {i * lanes}, &{v[i]}, sizeof {v[i]});" for i in range(nv)]
    return out


def _product(float32: bool) -> str:
    """The block loop of the state update.  On a SIMD target of GCC or Clang (SSE2, AVX, AVX-512,
    NEON) the ``RB`` accumulators are vectors of the target's width (GNU C ``vector_size``: in
    registers whatever the tables hold, not left to the auto-vectoriser's cost model); elsewhere
    (a Cortex-M4F, other compilers) ``RB`` named scalar accumulators.  Both add each row's terms
    in the same order: the same bits."""
    acc = [f"a{r}" for r in range(RB)]
    size = 4 if float32 else 8
    scalar = ["        fowtfd_real " + ", ".join(f"{a} = 0" for a in acc) + ";",
              "        for (k = FOWTFD_START[b]; k < FOWTFD_START[b + 1]; ++k, g += RB) {",
              "            const fowtfd_real wj = w[FOWTFD_COL[k]];"]
    for r0 in range(0, RB, 4):
        scalar.append("            " + " ".join(f"{acc[r]} += g[{r}] * wj;"
                                                for r in range(r0, min(r0 + 4, RB))))
    scalar.append("        }")
    for r0 in range(0, RB, 4):
        scalar.append("        " + " ".join(f"o[{r}] = {acc[r]};" for r in range(r0, min(r0 + 4, RB))))
    head = ["static void fowtfd_product(const fowtfd_real *w, fowtfd_real *xn) {",
            "    int b, k;",
            "    for (b = 0; b < NP / RB; ++b) {",
            "        const fowtfd_real *g = FOWTFD_G + (long)FOWTFD_START[b] * RB;",
            "        fowtfd_real *o = xn + b * RB;"]
    tail = ["    }", "}"]
    lines = ["/* [x+; C x+] = G w: per block of RB rows, one axpy of RB accumulators per column that",
             " * is not zero in the block */",
             "#if (defined(__GNUC__) || defined(__clang__)) && (defined(__SSE2__) || "
             "defined(__ARM_NEON)) \\", "    && !defined(FOWTFD_SCALAR)"]
    for k, (cond, vbytes) in enumerate((("defined(__AVX512F__)", 64), ("defined(__AVX__)", 32),
                                        (None, 16))):
        lines.append(("#if " if k == 0 else "#elif " if cond else "#else") + (cond or ""))
        lanes = vbytes // size
        lines += [f"typedef fowtfd_real fowtfd_vec __attribute__((vector_size({vbytes})));",
                  *head, *_vector_kernel(RB // lanes, lanes), *tail]
    lines += ["#endif", "#else", *head, *scalar, *tail, "#endif", ""]
    return "\n".join(lines)


def _header(obs, real: str) -> str:
    n, m, p = obs.n, obs.B.shape[1], obs.C.shape[0]
    names_u = ", ".join(obs.input_names)
    names_y = ", ".join(obs.output_names)
    return f"""/* fowtfd observer: steady-state Kalman predictor of the wave-excited linear model at
 * {obs.wind_speed_m_s:g} m/s (sample time {obs.dt:g} s) with the Mahalanobis fault detector.
 * Generated by fowtfd; C99 (the header also compiles as C++), no dependency beyond the C
 * standard library (sqrt), no heap, no global mutable state.
 *
 * Inputs u (physical, SI): {names_u}
 *   (the wave elevation is the one {obs.delay_s:.3f} s ahead of the sample's time)
 * Measurements y (physical, SI): {names_y}
 * Outputs: y_hat (predicted y), z = y - y_hat, d (Mahalanobis distance), alarm (d > threshold).
 */
#ifndef FOWTFD_OBSERVER_H
#define FOWTFD_OBSERVER_H

#define FOWTFD_OBSERVER_NX {n}
#define FOWTFD_OBSERVER_NU {m}
#define FOWTFD_OBSERVER_NY {p}
#define FOWTFD_OBSERVER_DT {obs.dt!r}
#define FOWTFD_OBSERVER_PREVIEW_S {obs.delay_s!r}
#define FOWTFD_OBSERVER_SZ_W {n + m + p + _layout(obs)[0]}
#define FOWTFD_OBSERVER_SZ_IW 1

/* Status codes of fowtfd_observer_step (also in the status array of fowtfd_observer_run). */
#define FOWTFD_OBSERVER_OK 0          /* normal update */
#define FOWTFD_OBSERVER_BAD_Y 1       /* a measurement (or its residual) not finite: prediction
                                         only; z, d and alarm are 0 */
#define FOWTFD_OBSERVER_BAD_U 2       /* an input (or its deviation) not finite: nothing updated,
                                         no output written */
#define FOWTFD_OBSERVER_RESET 3       /* the update overflowed: the state is reset to the
                                         operating point (outputs of this step are written) */

typedef {real} fowtfd_real;

/* The caller owns this (stack, static or anywhere): state and work arrays. */
typedef struct {{
    fowtfd_real x[FOWTFD_OBSERVER_NX];      /* state estimate, deviation from the operating point */
    fowtfd_real w[FOWTFD_OBSERVER_SZ_W];    /* [x; u - u_op; z] of the step, then the new state
                                               and C times it (the next y_hat); padding */
    long iw[FOWTFD_OBSERVER_SZ_IW];         /* unused (kept for the layout of earlier versions) */
    long steps;                             /* steps taken since init/reset */
}} fowtfd_observer_t;

#ifdef __cplusplus
extern "C" {{
#endif

/* Start at the operating point (zero deviation). */
void fowtfd_observer_init(fowtfd_observer_t *s);
/* sizeof(fowtfd_observer_t), for callers that allocate it from another language. */
unsigned long fowtfd_observer_size(void);
void fowtfd_observer_reset(fowtfd_observer_t *s);

/* One sample: returns a status code above (0 after a normal update).  y_hat and z have
 * FOWTFD_OBSERVER_NY entries; d and alarm may be NULL.  The state stays finite for any input. */
int fowtfd_observer_step(fowtfd_observer_t *s, const fowtfd_real u[FOWTFD_OBSERVER_NU],
                         const fowtfd_real y[FOWTFD_OBSERVER_NY], fowtfd_real y_hat[FOWTFD_OBSERVER_NY],
                         fowtfd_real z[FOWTFD_OBSERVER_NY], fowtfd_real *d, int *alarm);

/* n samples in a row (row-major u[n][NU], y[n][NY]); outputs row-major; status may be NULL. */
void fowtfd_observer_run(fowtfd_observer_t *s, long n, const fowtfd_real *u, const fowtfd_real *y,
                         fowtfd_real *y_hat, fowtfd_real *z, fowtfd_real *d, int *alarm,
                         int *status);

#ifdef __cplusplus
}}
#endif

#endif
"""


_API = r"""
#define NX FOWTFD_OBSERVER_NX
#define NU FOWTFD_OBSERVER_NU
#define NY FOWTFD_OBSERVER_NY
#define NW (NX + NU + NY)
#define RB @RB@

static int fowtfd_finite(fowtfd_real v) { return v == v && v - v == 0; }  /* not NaN, not inf */

void fowtfd_observer_init(fowtfd_observer_t *s) {
    int i;
    for (i = 0; i < NX; ++i) s->x[i] = 0;
    for (i = 0; i < FOWTFD_OBSERVER_SZ_W; ++i) s->w[i] = 0;
    s->iw[0] = 0;
    s->steps = 0;
}

void fowtfd_observer_reset(fowtfd_observer_t *s) { fowtfd_observer_init(s); }

unsigned long fowtfd_observer_size(void) { return (unsigned long)sizeof(fowtfd_observer_t); }

@PRODUCT@
int fowtfd_observer_step(fowtfd_observer_t *s, const fowtfd_real u[NU], const fowtfd_real y[NY],
                         fowtfd_real y_hat[NY], fowtfd_real z[NY], fowtfd_real *d, int *alarm) {
    fowtfd_real *w = s->w;                 /* [x; u - u_op; z (0 when not valid)] */
    fowtfd_real *xn = s->w + NW;           /* NP: the new state, C times it, zero padding */
    fowtfd_real e[NY], q = 0, dd = 0;
    int i, j, valid = 1, status = FOWTFD_OBSERVER_OK, al = 0;
    for (i = 0; i < NU; ++i) {
        w[NX + i] = u[i] - FOWTFD_U_OP[i];
        if (!fowtfd_finite(w[NX + i])) return FOWTFD_OBSERVER_BAD_U;
    }
    for (i = 0; i < NX; ++i) w[i] = s->x[i];
    /* y_hat = C x + y_op (C x computed with the state, last step); z = (y - y_op) - C x */
    for (i = 0; i < NY; ++i) {
        const fowtfd_real yh = xn[NX + i];
        y_hat[i] = yh + FOWTFD_Y_OP[i];
        z[i] = (y[i] - FOWTFD_Y_OP[i]) - yh;
        if (!fowtfd_finite(z[i])) valid = 0;
    }
    if (valid) {                           /* the Mahalanobis distance of z */
        for (i = 0; i < NY; ++i) e[i] = z[i] - FOWTFD_Z_MEAN[i];
        for (i = 0; i < NY; ++i)
            for (j = 0; j < NY; ++j) q += e[i] * FOWTFD_SIGMA_INV[i * NY + j] * e[j];
        dd = q > 0 ? @SQRT@(q) : 0;
        al = FOWTFD_HAS_DETECTOR && dd > FOWTFD_THRESHOLD[0];
        for (i = 0; i < NY; ++i) w[NX + NU + i] = z[i];
    } else {
        for (i = 0; i < NY; ++i) z[i] = w[NX + NU + i] = 0;
        status = FOWTFD_OBSERVER_BAD_Y;
    }
    if (d) *d = dd;                        /* outputs first: nothing but the product is live */
    if (alarm) *alarm = al;                /* across its loop (the vectoriser's choices stay */
    s->steps++;                            /* the same whatever the tables hold) */
    fowtfd_product(w, xn);                 /* [x+; C x+] = G w */
    q = 0;
    for (i = 0; i < NP; ++i) q += xn[i];   /* a NaN or inf anywhere reaches the sum */
    if (!fowtfd_finite(q)) {                             /* overflow (absurd but finite inputs): start again */
        for (i = 0; i < NP; ++i) xn[i] = 0;
        status = FOWTFD_OBSERVER_RESET;
    }
    for (i = 0; i < NX; ++i) s->x[i] = xn[i];
    return status;
}

void fowtfd_observer_run(fowtfd_observer_t *s, long n, const fowtfd_real *u, const fowtfd_real *y,
                         fowtfd_real *y_hat, fowtfd_real *z, fowtfd_real *d, int *alarm,
                         int *status) {
    long k;
    for (k = 0; k < n; ++k) {
        int st = fowtfd_observer_step(s, u + k * NU, y + k * NY, y_hat + k * NY, z + k * NY,
                                      d ? d + k : 0, alarm ? alarm + k : 0);
        if (status) status[k] = st;
    }
}
"""


def _source(obs, float32: bool) -> str:
    return ("/* fowtfd observer: the step (generated by fowtfd; see fowtfd_observer.h). */\n"
            "#include <math.h>\n#include <string.h>\n#include \"fowtfd_observer.h\"\n\n" + _tables(obs, float32)
            + _API.replace("@RB@", str(RB)).replace("@SQRT@", "sqrtf" if float32 else "sqrt")
            .replace("@PRODUCT@", _product(float32)))


_MAIN = r"""/* Example: run the observer for a few samples at the operating point (built by make). */
#include <stdio.h>
#include "fowtfd_observer.h"

int main(void) {
    static const fowtfd_real u_op[FOWTFD_OBSERVER_NU] = {@U_OP@};
    static const fowtfd_real y_op[FOWTFD_OBSERVER_NY] = {@Y_OP@};
    fowtfd_observer_t obs;
    fowtfd_real y_hat[FOWTFD_OBSERVER_NY], z[FOWTFD_OBSERVER_NY], d;
    int alarm, k, status = 0;
    fowtfd_observer_init(&obs);
    for (k = 0; k < 10; ++k)
        status |= fowtfd_observer_step(&obs, u_op, y_op, y_hat, z, &d, &alarm);
    printf("after 10 steps at the operating point: y_hat[0] = %g, d = %g, alarm = %d, status %d\n",
           (double)y_hat[0], (double)d, alarm, status);
    return 0;
}
"""

_REPLAY = r"""/* replay: rows "u1..um y1..yp" on stdin -> rows "y_hat_1..p z_1..p d alarm" on stdout. */
#include <stdio.h>
#include <stdlib.h>
#include "fowtfd_observer.h"

int main(void) {
    fowtfd_observer_t obs;
    fowtfd_real u[FOWTFD_OBSERVER_NU], y[FOWTFD_OBSERVER_NY], y_hat[FOWTFD_OBSERVER_NY];
    fowtfd_real z[FOWTFD_OBSERVER_NY], d;
    int i, alarm;
    char tok[64];
    fowtfd_observer_init(&obs);
    for (;;) {
        for (i = 0; i < FOWTFD_OBSERVER_NU + FOWTFD_OBSERVER_NY; ++i) {
            double v;
            if (scanf("%63s", tok) != 1) return 0;
            v = strtod(tok, NULL);          /* accepts nan and inf */
            if (i < FOWTFD_OBSERVER_NU) u[i] = (fowtfd_real)v;
            else y[i - FOWTFD_OBSERVER_NU] = (fowtfd_real)v;
        }
        fowtfd_observer_step(&obs, u, y, y_hat, z, &d, &alarm);
        for (i = 0; i < FOWTFD_OBSERVER_NY; ++i) printf("%.17g ", (double)y_hat[i]);
        for (i = 0; i < FOWTFD_OBSERVER_NY; ++i) printf("%.17g ", (double)z[i]);
        printf("%.17g %d\n", (double)d, alarm);
    }
}
"""

_MAKEFILE = """# Builds the observer library, the example and the replay tool (strict C99).
CC ?= gcc
CFLAGS ?= -std=c99 -Wall -Wextra -Werror -pedantic -O2

all: libfowtfd_observer.a example replay

fowtfd_observer.o: fowtfd_observer.c fowtfd_observer.h
\t$(CC) $(CFLAGS) -c fowtfd_observer.c -o $@

libfowtfd_observer.a: fowtfd_observer.o
\tar rcs $@ $^

example: main.c libfowtfd_observer.a
\t$(CC) $(CFLAGS) main.c libfowtfd_observer.a -lm -o $@

replay: replay.c libfowtfd_observer.a
\t$(CC) $(CFLAGS) replay.c libfowtfd_observer.a -lm -o $@

clean:
\trm -f *.o *.a example replay

.PHONY: all clean
"""


def generate(obs, out_dir: str | Path, *, float32: bool = False) -> dict:
    """Write the C library of ``obs`` (an :class:`fowtfd.observer.Observer`, with its detector)
    into ``out_dir``; returns the paths."""
    real = "float" if float32 else "double"
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    src = _source(obs, float32)
    fmt = (lambda v: f"{v!r}f") if float32 else repr
    files = {"fowtfd_observer.h": _header(obs, real), "fowtfd_observer.c": src,
             "main.c": _MAIN.replace("@U_OP@", ", ".join(fmt(float(v)) for v in obs.u_op))
             .replace("@Y_OP@", ", ".join(fmt(float(v)) for v in obs.y_op)),
             "replay.c": _REPLAY, "Makefile": _MAKEFILE}
    for name, text in files.items():
        tmp = out / f".{name}.part"
        tmp.write_text(text)
        os.replace(tmp, out / name)
    return {k: str(out / k) for k in files}


@dataclass
class CompiledObserver:
    """The generated observer compiled and loaded with ctypes."""

    library: Path
    n: int
    m: int
    p: int
    float32: bool
    compiled_now: bool

    def __post_init__(self):
        self._lib = ctypes.CDLL(str(self.library))
        real = ctypes.c_float if self.float32 else ctypes.c_double
        self._real = real
        self._dtype = np.float32 if self.float32 else np.float64
        self._lib.fowtfd_observer_size.restype = ctypes.c_ulong
        self._state = ctypes.create_string_buffer(int(self._lib.fowtfd_observer_size()))
        self._lib.fowtfd_observer_init(self._state)

    def reset(self):
        self._lib.fowtfd_observer_reset(self._state)

    def state(self) -> np.ndarray:
        """The current state estimate (the struct's first member)."""
        return np.frombuffer(self._state, dtype=self._dtype, count=self.n).copy()

    def run(self, U: np.ndarray, Y: np.ndarray) -> dict:
        U = np.ascontiguousarray(U, self._dtype)
        Y = np.ascontiguousarray(Y, self._dtype)
        N = len(U)
        yh = np.empty((N, self.p), self._dtype)
        z = np.empty((N, self.p), self._dtype)
        d = np.empty(N, self._dtype)
        alarm = np.empty(N, np.intc)
        status = np.empty(N, np.intc)
        ptr = lambda a, t: a.ctypes.data_as(ctypes.POINTER(t))
        self._lib.fowtfd_observer_run(self._state, ctypes.c_long(N), ptr(U, self._real),
                                      ptr(Y, self._real), ptr(yh, self._real), ptr(z, self._real),
                                      ptr(d, self._real), ptr(alarm, ctypes.c_int),
                                      ptr(status, ctypes.c_int))
        return {"y_hat": yh, "z": z, "d": d, "alarm": alarm, "status": status}


def build(obs, out_dir: str | Path | None = None, *, float32: bool = False) -> CompiledObserver:
    """Generate (into ``out_dir`` or a temporary folder), compile with the strict flags (cached by
    the source's hash) and load the observer library."""
    tmp = None
    if out_dir is None:
        tmp = tempfile.TemporaryDirectory()
        out_dir = tmp.name
    paths = generate(obs, out_dir, float32=float32)
    d = Path(out_dir)
    # one translation unit for the shared library: the .c includes the header from its folder
    unit = d / ".fowtfd_observer_unit.c"
    unit.write_text(Path(paths["fowtfd_observer.c"]).read_text().replace(
        '#include "fowtfd_observer.h"', Path(paths["fowtfd_observer.h"]).read_text()))
    lib, now = compile_library(unit, name="fowtfd_observer" + ("_f32" if float32 else ""),
                               flags=STRICT)
    if tmp is not None:
        tmp.cleanup()
    if not lib.exists():
        raise FowtfdError(f"observer library {lib} missing after compilation")
    return CompiledObserver(library=lib, n=obs.n, m=obs.B.shape[1], p=obs.C.shape[0],
                            float32=float32, compiled_now=now)
