"""Fuzzing the generated observer step under AddressSanitizer and UndefinedBehaviorSanitizer.

``run_fuzz`` generates the library of an observer (:mod:`fowtfd.targets.observer_c`), compiles it
with a harness (``-O2 -fsanitize=address,undefined,float-cast-overflow,float-divide-by-zero
-fno-sanitize-recover=all``: the first finding aborts the run) and drives ``fowtfd_observer_step``
and ``fowtfd_observer_run`` with seeded random inputs and measurements in episodes of a thousand
steps: realistic (the operating point plus noise), sprinkled with special values (NaN of either
sign, +-inf, +-the largest finite number, 1e30, denormals, +-0, million-sigma excursions),
sustained absurd finite values (which overflow the update), denormal-only rows, all-special rows.
After every call it checks the contract of ``fowtfd_observer.h``:

* the status is 0..3, and 2 exactly when an input is not finite (state, step count and outputs
  then untouched), 1 or 3 when an input is finite and a measurement is not;
* the state is finite after every call; status 3 leaves it at zero (the operating point);
* status 1: ``z``, ``d`` and ``alarm`` are 0; otherwise ``y_hat`` and ``z`` are finite, ``d`` is
  >= 0 and not NaN (it may be +inf when a finite residual's distance overflows), alarm 0 or 1.

The scheduled observer's library (:mod:`fowtfd.targets.scheduled_c`, the CasADi C of
its structural model inside) goes through the same generators, episodes and batch calls, with
half of the realistic rows near its last prediction (so that the nonlinear model runs, not only
the linear fallback beyond the gate) and restarts at random or absurd winds; the contract of
``fowtfd_sched.h``:

* the status is 0..3; a non-finite input or measurement gives 1 (prediction only) or 3;
* the state, the scheduling wind and the CUSUM are finite after every call, the CUSUM >= 0, the
  step counted, ``wind_hat`` the state's wind before the step, ``g`` and ``alarm`` the state's
  CUSUM and ``g > threshold``; ``y_hat`` finite;
* 1 and 3 hold the CUSUM; 1 gives ``z`` = 0; 3 (and ``init``, whatever its wind) leaves the state
  at the operating point of a wind inside the grid; 0 and 2 give a finite ``0 <= d2 <= 1e12``
  and finite ``z``, no CUSUM before ``settle_steps``; 2 only with the nonlinear prediction.

It is compiled without ``float-divide-by-zero`` (:data:`SANITIZE_SCHED`: CasADi's runtime divides
0 / 0 on purpose).

The harness prints one JSON line (status counts, largest state magnitude); the C++ check compiles
the header with ``g++ -std=c++11 -pedantic -fsyntax-only`` and links a C++ caller to the C library.
"""

from __future__ import annotations

import json
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from ..errors import FowtfdError
from ..fd.cusum import CusumParams
from ..linearize.noise import DEFAULT_TUNING
from ..observer.scheduled import RESET_D2, ScheduledObserver
from .observer_c import generate
from .scheduled_c import generate_scheduled

__all__ = ["run_fuzz", "check_cplusplus", "SANITIZE", "SANITIZE_SCHED"]

SANITIZE = ("-fsanitize=address,undefined,float-cast-overflow,float-divide-by-zero",
            "-fno-sanitize-recover=all", "-fno-omit-frame-pointer")
#: the scheduled library's: CasADi's runtime divides by zero on purpose (IEEE 754, defined in C's
#: Annex F; not part of -fsanitize=undefined): its Householder step ``casadi_house`` evaluates
#: both arms of ``casadi_if_else``, one of them ``-sigma / (v0 + s)``, 0 / 0 whenever a column
#: has nothing below its diagonal and a negative pivot (every Newton step of the catenaries),
#: and keeps the other
SANITIZE_SCHED = ("-fsanitize=address,undefined,float-cast-overflow", "-fno-sanitize-recover=all",
                  "-fno-omit-frame-pointer")

_COMMON = r"""
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "@HEADER@"
#include "fuzz_op.h"

#define FAIL(msg) do { fprintf(stderr, "contract violated at step %ld: %s\n", k, msg); \
                       exit(3); } while (0)

static unsigned long long rs;
static unsigned long long rnd(void) {                    /* splitmix64 */
    unsigned long long z = (rs += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}
static double unif(void) { return (double)(rnd() >> 11) * (1.0 / 9007199254740992.0); }
static double gauss(void) {
    double u1 = unif(), u2 = unif();
    if (u1 < 1e-300) u1 = 1e-300;
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}
static int finite_(fuzz_real v) { return v == v && v - v == 0; }

static fuzz_real special(double nominal, double scale) {
    switch (rnd() % 11) {
    case 0: return (fuzz_real)NAN;
    case 1: return (fuzz_real)-NAN;
    case 2: return (fuzz_real)INFINITY;
    case 3: return (fuzz_real)-INFINITY;
    case 4: return (rnd() & 1) ? FUZZ_BIG : -FUZZ_BIG;
    case 5: return (fuzz_real)(1e30 * gauss());
    case 6: return FUZZ_DENORMAL * (fuzz_real)(rnd() % 1000);
    case 7: return (fuzz_real)nominal + FUZZ_DENORMAL;
    case 8: return (fuzz_real)0.0;
    case 9: return (fuzz_real)-0.0;
    default: return (fuzz_real)(nominal + scale * 1e6 * gauss());
    }
}
static fuzz_real normal(double nominal, double scale) {
    return (fuzz_real)(nominal + scale * gauss());
}
/* mode 0 realistic, 1 sprinkled with special values, 2 absurd finite, 3 denormal, 4 special */
static fuzz_real value(int mode, double nominal, double scale) {
    switch (mode) {
    case 1: return (rnd() % 20 == 0) ? special(nominal, scale) : normal(nominal, scale);
    case 2: return (rnd() & 1) ? FUZZ_BIG * (fuzz_real)unif() : (fuzz_real)(1e30 * gauss());
    case 3: return FUZZ_DENORMAL * (fuzz_real)(rnd() % 7);
    case 4: return special(nominal, scale);
    default: return normal(nominal, scale);
    }
}
static int episode_mode(void) {            /* episodes of 1000 steps */
    unsigned long long r = rnd() % 100;
    return r < 55 ? 0 : r < 80 ? 1 : r < 88 ? 2 : r < 94 ? 3 : 4;
}
"""

_MAIN_OBSERVER = r"""
#define NX FOWTFD_OBSERVER_NX
#define NU FOWTFD_OBSERVER_NU
#define NY FOWTFD_OBSERVER_NY

int main(int argc, char **argv) {
    long steps = argc > 1 ? atol(argv[1]) : 100000, k = 0, count[4] = {0, 0, 0, 0};
    static fowtfd_observer_t s, before;
    fowtfd_real u[NU], y[NY], yh[NY], z[NY], d, big = 0;
    static fowtfd_real ub[64 * NU], yb[64 * NY], yhb[64 * NY], zb[64 * NY], db[64];
    int alarm, i, mode = 0, st, bad_u, bad_y, ab[64], sb[64];
    rs = argc > 2 ? strtoull(argv[2], NULL, 10) : 1;
    fowtfd_observer_init(&s);
    for (k = 0; k < steps; ++k) {
        int with_d = (k % 17) != 0;
        if (k % 1000 == 0) mode = episode_mode();
        if (mode == 2 && k % 1000 > 50) mode = 0;           /* absurd values in bursts */
        for (i = 0; i < NU; ++i) u[i] = value(mode, FUZZ_U_OP[i], FUZZ_U_SCALE[i]);
        for (i = 0; i < NY; ++i) y[i] = value(mode, FUZZ_Y_OP[i], FUZZ_Y_SCALE[i]);
        bad_u = bad_y = 0;
        for (i = 0; i < NU; ++i) bad_u |= !finite_(u[i]);
        for (i = 0; i < NY; ++i) bad_y |= !finite_(y[i]);
        memcpy(&before, &s, sizeof s);
        for (i = 0; i < NY; ++i) yh[i] = z[i] = (fowtfd_real)12345;
        d = (fowtfd_real)12345;
        alarm = 12345;
        st = fowtfd_observer_step(&s, u, y, yh, z, with_d ? &d : NULL, with_d ? &alarm : NULL);
        if (st < 0 || st > 3) FAIL("status outside 0..3");
        count[st]++;
        for (i = 0; i < NX; ++i) {
            if (!finite_(s.x[i])) FAIL("non-finite state");
            if (fabs((double)s.x[i]) > (double)big) big = (fowtfd_real)fabs((double)s.x[i]);
        }
        if (bad_u != (st == FOWTFD_OBSERVER_BAD_U)) FAIL("status 2 <=> a non-finite input");
        if (st == FOWTFD_OBSERVER_BAD_U) {
            if (memcmp(&before, &s, sizeof s) != 0 && memcmp(before.x, s.x, sizeof s.x) != 0)
                FAIL("status 2 changed the state");
            if (before.steps != s.steps) FAIL("status 2 counted a step");
            for (i = 0; i < NY; ++i)
                if (yh[i] != 12345 || z[i] != 12345) FAIL("status 2 wrote an output");
            continue;
        }
        if (s.steps != before.steps + 1) FAIL("step not counted");
        if (bad_y && st == FOWTFD_OBSERVER_OK) FAIL("status 0 with a non-finite measurement");
        if (st == FOWTFD_OBSERVER_RESET)
            for (i = 0; i < NX; ++i) if (s.x[i] != 0) FAIL("status 3 without a reset");
        for (i = 0; i < NY; ++i) if (!finite_(yh[i])) FAIL("non-finite y_hat");
        if (st == FOWTFD_OBSERVER_BAD_Y) {
            for (i = 0; i < NY; ++i) if (z[i] != 0) FAIL("status 1 with z != 0");
            if (with_d && (d != 0 || alarm != 0)) FAIL("status 1 with d or alarm != 0");
        } else if (!bad_y) {
            for (i = 0; i < NY; ++i) if (!finite_(z[i])) FAIL("non-finite z");
            if (with_d && (d != d || d < 0 || (alarm != 0 && alarm != 1))) FAIL("bad d or alarm");
        }
        if (k % 5000 == 4999) {                              /* the batch entry point */
            long n = (long)(rnd() % 65), j;
            for (j = 0; j < n * NU; ++j) ub[j] = value(1, FUZZ_U_OP[j % NU], FUZZ_U_SCALE[j % NU]);
            for (j = 0; j < n * NY; ++j) yb[j] = value(1, FUZZ_Y_OP[j % NY], FUZZ_Y_SCALE[j % NY]);
            fowtfd_observer_run(&s, n, ub, yb, yhb, zb, (rnd() & 1) ? db : NULL, ab,
                                (rnd() & 1) ? sb : NULL);
            for (i = 0; i < NX; ++i) if (!finite_(s.x[i])) FAIL("non-finite state after run");
        }
    }
    printf("{\"steps\": %ld, \"status_0\": %ld, \"status_1\": %ld, \"status_2\": %ld, "
           "\"status_3\": %ld, \"max_abs_state\": %.6g}\n", steps, count[0], count[1],
           count[2], count[3], (double)big);
    return 0;
}
"""


_MAIN_SCHED = r"""
#define NX FOWTFD_SCHED_NX
#define NU FOWTFD_SCHED_NU
#define NY FOWTFD_SCHED_NY

int main(int argc, char **argv) {
    long steps = argc > 1 ? atol(argv[1]) : 100000, k = 0, count[4] = {0, 0, 0, 0}, reinit = 0;
    static fowtfd_sched_state s, before;
    fuzz_real u[NU], y[NY], yh[NY], z[NY], d2, wh, g, big = 0, last[NY];
    static fuzz_real ub[64 * NU], yb[64 * NY], yhb[64 * NY], zb[64 * NY], db[64], wb[64], gb[64];
    int alarm, i, mode = 0, st, bad, ab[64], sb[64];
    rs = argc > 2 ? strtoull(argv[2], NULL, 10) : 1;
    fowtfd_sched_init(&s, (fuzz_real)FUZZ_WIND0);
    for (i = 0; i < NY; ++i) last[i] = (fuzz_real)FUZZ_Y_OP[i];
    for (k = 0; k < steps; ++k) {
        if (k % 1000 == 0) {
            mode = episode_mode();
            if (rnd() % 4 == 0) {        /* a restart at a random (or absurd) wind */
                fowtfd_sched_init(&s, value(rnd() % 3 ? 0 : 4, FUZZ_WIND0, 8.0));
                ++reinit;
                if (s.k != 0 || s.g != 0 || !(s.vs >= FUZZ_WMIN && s.vs <= FUZZ_WMAX)
                    || s.x[NX - 1] != s.vs) FAIL("init: not at a grid wind's operating point");
                for (i = 0; i < NX; ++i) if (!finite_(s.x[i])) FAIL("init: non-finite state");
            }
        }
        if (mode == 2 && k % 1000 > 50) mode = 0;           /* absurd values in bursts */
        for (i = 0; i < NU; ++i) u[i] = value(mode, FUZZ_U_OP[i], FUZZ_U_SCALE[i]);
        for (i = 0; i < NY; ++i)          /* realistic: near the last prediction (so that the */
            y[i] = mode == 0 && (k & 1)   /* nonlinear model runs), or near the operating point */
                   ? normal((double)last[i], FUZZ_Y_SIGMA[i])
                   : value(mode, FUZZ_Y_OP[i], FUZZ_Y_SCALE[i]);
        bad = 0;
        for (i = 0; i < NU; ++i) bad |= !finite_(u[i]);
        for (i = 0; i < NY; ++i) bad |= !finite_(y[i]);
        memcpy(&before, &s, sizeof s);
        for (i = 0; i < NY; ++i) yh[i] = z[i] = (fuzz_real)12345;
        d2 = wh = g = (fuzz_real)12345;
        alarm = 12345;
        st = fowtfd_sched_step(&s, u, y, yh, z, &d2, &wh, &g, &alarm);
        if (st < 0 || st > 3) FAIL("status outside 0..3");
        count[st]++;
        for (i = 0; i < NX; ++i) {
            if (!finite_(s.x[i])) FAIL("non-finite state");
            if (fabs((double)s.x[i]) > (double)big) big = (fuzz_real)fabs((double)s.x[i]);
        }
        if (!finite_(s.vs) || !finite_(s.g) || s.g < 0) FAIL("scheduling wind or CUSUM");
        if (s.k != before.k + 1) FAIL("step not counted");
        if (wh != before.x[NX - 1]) FAIL("wind_hat is not the state's wind");
        if (g != s.g || (alarm != 0 && alarm != 1) || alarm != (s.g > FUZZ_THRESHOLD))
            FAIL("CUSUM outputs");
        for (i = 0; i < NY; ++i) if (!finite_(yh[i])) FAIL("non-finite y_hat");
        if (bad && st != FOWTFD_SCHED_BAD_INPUT && st != FOWTFD_SCHED_RESET)
            FAIL("a non-finite input or measurement updated the state");
        if (st == FOWTFD_SCHED_BAD_INPUT || st == FOWTFD_SCHED_RESET) {
            if (s.g != before.g) FAIL("the CUSUM moved without an update");
        }
        if (st == FOWTFD_SCHED_BAD_INPUT)
            for (i = 0; i < NY; ++i) if (z[i] != 0) FAIL("status 1 with z != 0");
        if (st == FOWTFD_SCHED_RESET
            && (!(s.vs >= FUZZ_WMIN && s.vs <= FUZZ_WMAX) || s.x[NX - 1] != s.vs))
            FAIL("status 3: not restarted at a grid wind's operating point");
        if (st == FOWTFD_SCHED_OK || st == FOWTFD_SCHED_LINEAR) {
            if (!finite_(d2) || d2 < 0 || d2 > FUZZ_RESET_D2) FAIL("d2 after an update");
            for (i = 0; i < NY; ++i) if (!finite_(z[i])) FAIL("non-finite z");
            if (before.k < FUZZ_SETTLE && s.g != before.g) FAIL("CUSUM before settling");
        }
        if (st == FOWTFD_SCHED_LINEAR && !FUZZ_NONLINEAR) FAIL("status 2 of a linear library");
        if (st != FOWTFD_SCHED_RESET) for (i = 0; i < NY; ++i) last[i] = yh[i];
        if (k % 5000 == 4999) {                              /* the batch entry point */
            long n = (long)(rnd() % 65), j;
            for (j = 0; j < n * NU; ++j) ub[j] = value(1, FUZZ_U_OP[j % NU], FUZZ_U_SCALE[j % NU]);
            for (j = 0; j < n * NY; ++j) yb[j] = value(1, FUZZ_Y_OP[j % NY], FUZZ_Y_SCALE[j % NY]);
            fowtfd_sched_run(&s, n, ub, yb, yhb, zb, db, wb, gb, ab, sb);
            for (j = 0; j < n; ++j) if (sb[j] < 0 || sb[j] > 3) FAIL("run: status");
            for (i = 0; i < NX; ++i) if (!finite_(s.x[i])) FAIL("non-finite state after run");
        }
    }
    printf("{\"steps\": %ld, \"status_0\": %ld, \"status_1\": %ld, \"status_2\": %ld, "
           "\"status_3\": %ld, \"max_abs_state\": %.6g, \"restarts\": %ld}\n", steps, count[0],
           count[1], count[2], count[3], (double)big, reinit);
    return 0;
}
"""

_CPP_OBSERVER = r"""// C++ caller of the generated C library (extern "C" in the header).
#include <cstdio>
#include "fowtfd_observer.h"
int main() {
    fowtfd_observer_t s;
    fowtfd_real u[FOWTFD_OBSERVER_NU] = {}, y[FOWTFD_OBSERVER_NY] = {};
    fowtfd_real yh[FOWTFD_OBSERVER_NY], z[FOWTFD_OBSERVER_NY], d;
    int alarm;
    fowtfd_observer_init(&s);
    int st = fowtfd_observer_step(&s, u, y, yh, z, &d, &alarm);
    std::printf("%d %lu\n", st, fowtfd_observer_size());
    return st > 3;
}
"""

_CPP_SCHED = r"""// C++ caller of the generated C library (extern "C" in the header).
#include <cstdio>
#include "fowtfd_sched.h"
int main() {
    fowtfd_sched_state s;
    fowtfd_sched_real u[FOWTFD_SCHED_NU] = {}, y[FOWTFD_SCHED_NY] = {};
    fowtfd_sched_real yh[FOWTFD_SCHED_NY], z[FOWTFD_SCHED_NY], d2, w, g;
    int alarm;
    fowtfd_sched_init(&s, 16);
    int st = fowtfd_sched_step(&s, u, y, yh, z, &d2, &w, &g, &alarm);
    std::printf("%d %lu\n", st, (unsigned long)sizeof s);
    return st > 3;
}
"""

#: a CUSUM for the scheduled library's fuzz (fast to alarm, so that alarms occur)
_FUZZ_CUSUM = dict(p=3, variance_ratio=4.0, threshold=20.0, target_mtbfa_s=1.0, beta=1.0, u=0.0,
                   rate_above_u_per_s=0.0, healthy_seconds=0.0, excursions=0,
                   extrapolation_factor=0.0, max_healthy=0.0)
_FUZZ_SETTLE = 200


@dataclass(frozen=True)
class _Target:
    """One generated library the harness drives: its files, the harness's main, the C++
    caller, how to generate it, and the signals' scales (``fuzz_op.h``)."""

    stem: str
    main: str
    cpp: str
    generate: Callable
    op: Callable
    sanitize: tuple = SANITIZE


def _arr(name, v):
    return f"static const double {name}[] = {{{', '.join(map(repr, map(float, v)))}}};\n"


def _reals(float32: bool) -> str:
    t = "float" if float32 else "double"
    big = "FLT_MAX" if float32 else "DBL_MAX"
    den = "1.4e-45f" if float32 else "4.9e-324"
    return f"#define FUZZ_BIG (({t}){big})\n#define FUZZ_DENORMAL (({t}){den})\n"


def _target(obs) -> _Target:
    """The observer's library (:mod:`.observer_c`) or the scheduled one's (:mod:`.scheduled_c`)."""
    if isinstance(obs, ScheduledObserver):
        cus = CusumParams(**_FUZZ_CUSUM)
        j = len(obs.winds) // 2
        sigma = DEFAULT_TUNING.measurement_std(obs.output_names)

        def op(float32):
            lit = (lambda v: float(np.float32(v)).hex() + "f") if float32 else float.hex
            # inputs: pitch rad, torque N m, elevation m; measurements: 50 sigma (the waves)
            return ("typedef fowtfd_sched_real fuzz_real;\n" + _reals(float32)
                    + _arr("FUZZ_U_OP", obs.u_op[j]) + _arr("FUZZ_U_SCALE", [0.02, 2e3, 1.0])
                    + _arr("FUZZ_Y_OP", obs.y_op[j]) + _arr("FUZZ_Y_SCALE", 50 * sigma)
                    + _arr("FUZZ_Y_SIGMA", sigma)
                    + f"#define FUZZ_WIND0 {float(obs.winds[j])!r}\n"
                    f"#define FUZZ_WMIN ((fuzz_real){lit(obs.winds[0])})\n"
                    f"#define FUZZ_WMAX ((fuzz_real){lit(obs.winds[-1])})\n"
                    f"#define FUZZ_THRESHOLD ((fuzz_real){lit(cus.threshold)})\n"
                    f"#define FUZZ_RESET_D2 ((fuzz_real){lit(RESET_D2)})\n"
                    f"#define FUZZ_SETTLE {_FUZZ_SETTLE}\n"
                    f"#define FUZZ_NONLINEAR {int(obs.nonlinear)}\n")
        return _Target("fowtfd_sched", _MAIN_SCHED, _CPP_SCHED,
                       lambda d, float32: generate_scheduled(obs, cus, d, float32=float32,
                                                             settle_steps=_FUZZ_SETTLE), op,
                       SANITIZE_SCHED)

    def op(float32):
        # realistic spread of each signal (inputs: pitch rad, wind m/s, torque N m, elevation m;
        # measurements: the tuning's sensor standard deviations, times 50 for the waves' motion)
        u_scale = [0.02, 1.0, 2e3, 1.0]
        y_scale = list(50 * obs.tuning.measurement_std(obs.output_names))
        return ("typedef fowtfd_real fuzz_real;\n" + _reals(float32)
                + _arr("FUZZ_U_OP", obs.u_op) + _arr("FUZZ_U_SCALE", u_scale[:len(obs.u_op)])
                + _arr("FUZZ_Y_OP", obs.y_op) + _arr("FUZZ_Y_SCALE", y_scale))
    return _Target("fowtfd_observer", _MAIN_OBSERVER, _CPP_OBSERVER,
                   lambda d, float32: generate(obs, d, float32=float32), op)


def run_fuzz(obs, out_dir, *, steps: int = 100_000, seed: int = 1, float32: bool = False,
             opt: str = "-O2", edit=None) -> dict:
    """Generate the library of ``obs`` (an :class:`~fowtfd.observer.Observer` or a
    :class:`~fowtfd.observer.scheduled.ScheduledObserver`), build it with the sanitizers and
    fuzz ``steps`` steps; the harness's JSON, or a :class:`FowtfdError` with the sanitizer's or
    the contract check's report.  ``edit`` (``str -> str``, optional) changes the generated
    C file first: the tests break the library on purpose to see the harness catch it."""
    if shutil.which("gcc") is None:
        raise FowtfdError("gcc not found: the fuzz harness needs it")
    t = _target(obs)
    d = Path(out_dir)
    t.generate(d, float32)
    src = d / f"{t.stem}.c"
    if edit is not None:
        src.write_text(edit(src.read_text()))
    (d / "fuzz_op.h").write_text(t.op(float32))
    (d / "fuzz.c").write_text(_COMMON.replace("@HEADER@", f"{t.stem}.h") + t.main)
    exe = d / ("fuzz_f32" if float32 else "fuzz")
    cc = subprocess.run(["gcc", "-std=c99", opt, "-g", "-Wall", "-Wextra", "-Werror", *t.sanitize,
                         "fuzz.c", src.name, "-lm", "-o", exe.name], cwd=d,
                        capture_output=True, text=True)
    if cc.returncode != 0:
        raise FowtfdError(f"building the fuzz harness failed:\n{cc.stderr[-2000:]}")
    proc = subprocess.run([str(exe), str(steps), str(seed)], cwd=d, capture_output=True,
                          text=True, env={"ASAN_OPTIONS": "detect_leaks=1:abort_on_error=0",
                                          "UBSAN_OPTIONS": "print_stacktrace=1"})
    if proc.returncode != 0 or proc.stderr.strip():
        raise FowtfdError(f"fuzzing failed (exit {proc.returncode}):\n{proc.stderr[-3000:]}")
    return json.loads(proc.stdout)


def check_cplusplus(obs, out_dir, *, float32: bool = False) -> dict:
    """The header through ``g++ -fsyntax-only`` (C++11, -Wall -Wextra -Werror -pedantic) and a
    C++ program linked against the C library (either library, as :func:`run_fuzz`)."""
    if shutil.which("g++") is None:
        raise FowtfdError("g++ not found")
    t = _target(obs)
    d = Path(out_dir)
    t.generate(d, float32)
    (d / "caller.cpp").write_text(t.cpp)
    flags = ["-std=c++11", "-Wall", "-Wextra", "-Werror", "-pedantic"]
    steps = [["g++", *flags, "-fsyntax-only", "-x", "c++", f"{t.stem}.h"],
             ["gcc", "-std=c99", "-O2", "-c", f"{t.stem}.c", "-o", f"{t.stem}.o"],
             ["g++", *flags, "caller.cpp", f"{t.stem}.o", "-lm", "-o", "caller"],
             ["./caller"]]
    for cmd in steps:
        proc = subprocess.run(cmd, cwd=d, capture_output=True, text=True)
        if proc.returncode != 0:
            raise FowtfdError(f"{' '.join(cmd)} failed:\n{proc.stderr[-2000:]}")
    return {"header_compiles_as_cplusplus": True, "cplusplus_caller_output": proc.stdout.strip()}
