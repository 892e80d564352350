"""The plant with MoorDyn's lumped-mass lines in place of the quasi-static catenary.

Loose coupling at the output step (0.1 s): the compiled step of :class:`.simulate.Plant` (RK4,
radiation convolution, wave loads, controller) advances the platform with the mooring load held
at MoorDyn's value at the step's start; MoorDyn then advances its lines to the platform's new
pose and velocity (its own internal step ``dt_internal``, 2 ms by default) and returns the load
for the next step.  The quasi-static plant's per-step linearized catenary is the same kind of
hold, one order better; at 0.1 s against the 300-600 s mooring-controlled periods the hold is not
what limits the comparison (the lines' own dynamics are the point).

The lines are graded by default (:mod:`.mooring.moordyn`: 80-segment resolution where the line
hangs, a coarse grounded section); each second the plant checks that the grounded sections'
junctions stay on the seabed and warns if one lifts.  The run starts from the quasi-static
plant's steady state; MoorDyn's static solve at that pose gives its lines' initial shape.
Faults switch at their time (``BreakLine``; the anchor drag as a lengthening ramped over
``anchor_ramp_s``, of the grounded section or of the whole line, ``anchor_fault``).
"""

from __future__ import annotations

import sys

import casadi as ca
import numpy as np

from ..codegen import DirectCall, compile_function
from ..config import Config
from ..errors import FowtfdError
from .mooring.faults import FaultKind
from .mooring.moordyn import MoorDynMooring, _require, _stdout_to_stderr, check_moordyn
from .simulate import Plant

__all__ = ["MoorDynPlant"]


class MoorDynPlant(Plant):
    """:class:`.simulate.Plant` with the mooring load from MoorDyn (module docstring)."""

    def __init__(self, config: Config, *, segments: int = 80, dt_internal: float = 2e-3,
                 grounded_m: float = 250.0, anchor_ramp_s: float = 5.0,
                 anchor_fault: str = "grounded",
                 save_lines_every_s: float = 0.0, **kwargs):
        _require()
        self.segments, self.dt_internal, self.anchor_ramp_s = segments, dt_internal, anchor_ramp_s
        self.grounded_m, self.anchor_fault = grounded_m, anchor_fault
        # every option before the compilation (the lines are made only when a run starts)
        check_moordyn(config, segments=segments, dt_internal=dt_internal, grounded_m=grounded_m,
                      anchor_fault=anchor_fault)
        self.save_every = int(round(save_lines_every_s / config.plant.output_step_s)) \
            if save_lines_every_s > 0 else 0
        super().__init__(config, **kwargs)
        f = self._external_step()
        self._ext = DirectCall(compile_function(f, name="plant_step_ext"), f)

    def _external_step(self) -> ca.Function:
        """The plant's step with the mooring load an input, held over the step."""
        m, ns = self.model, self.ns
        x = ca.MX.sym("x", m.nx)
        hist = ca.MX.sym("hist", 6, self.n_hist)
        u = ca.MX.sym("u", len(m.input_names), 2 * ns + 1)
        fw = ca.MX.sym("fw", 6, 2 * ns + 1)
        fm, tm = ca.MX.sym("f_moor", 6), ca.MX.sym("tension", m.n_fault // 2)
        mu = self._memory(x, hist)
        y0 = m.rigid(x, u[:, 0], ca.vertcat(fw[:, 0], mu), fm, tm)[1]
        xk = self._rk4(x, u, fw, mu, lambda xs: (fm, tm))
        hist_next = ca.horzcat(x[1:7], hist[:, 0:self.n_hist - 1])
        return ca.Function("plant_step_ext", [x, hist, u, fw, fm, tm],
                           [xk, hist_next, ca.vertcat(y0, mu)])

    def _integrate(self, x, u_fine, F_fine, faults, t_out, progress, duration_s):
        m, ns = self.model, self.ns
        n = len(t_out)
        ny = len(m.output_names) + 6
        Y = np.full((n, ny), np.nan)
        X = np.full((n, m.nx), np.nan)
        hist = np.zeros((6, self.n_hist))
        moor = MoorDynMooring(self.config, segments=self.segments, dt_internal=self.dt_internal,
                              grounded_m=self.grounded_m)
        self.last_mooring = moor
        status = "ok"
        try:
            fm, tm = moor.start(x[7:13])
            self.static_tensions = moor.static_tensions.copy()
            self.settled_tensions = tm.copy()
            lift = moor.junction_heights()          # the highest each junction has been
            pending = sorted(faults, key=lambda f: f.time_s)
            line_t, line_nodes = [], []
            idx = np.arange(2 * ns + 1)
            with _stdout_to_stderr(quiet=True):
                for k in range(n):
                    while pending and pending[0].time_s <= t_out[k] + 1e-9:
                        f = pending.pop(0)
                        if f.kind is FaultKind.FAIRLEAD:
                            moor.break_fairlead(f.line)
                        else:
                            moor.drag_anchor(f.line, f.magnitude_m, self.anchor_ramp_s,
                                             self.anchor_fault if moor.graded else "whole-line")
                    fine = np.minimum(k * 2 * ns + idx, len(F_fine) - 1)
                    X[k] = x
                    if self.save_every and k % self.save_every == 0:
                        line_t.append(t_out[k])
                        line_nodes.append(np.stack(moor.node_positions()))
                    x_new, hist, y = self._ext(x, hist, u_fine[:, fine], F_fine[fine].T, fm, tm)
                    Y[k] = y.ravel()
                    x = x_new.ravel()
                    if not np.all(np.isfinite(x)):
                        status = f"stopped: non-finite state at t = {t_out[k]:.1f} s"
                        break
                    try:
                        fm, tm = moor.step(x[7:13], x[1:7], self.dt)
                    except FowtfdError as exc:
                        status = f"stopped: {exc}"
                        break
                    if k % 10 == 0:                     # each second: junctions still grounded?
                        lift = np.maximum(lift, moor.junction_heights())
                    if progress and k % max(1, n // 10) == 0:
                        print(f"  simulate (moordyn): {t_out[k]:7.1f} / {duration_s:.0f} s",
                              file=sys.stderr, flush=True)
        finally:
            moor.close()
        self._extra = ({"line_time": np.array(line_t), "line_nodes": np.array(line_nodes)}
                       if self.save_every and line_nodes else {})
        self._extra["moordyn"] = {
            "segments": self.segments, "dt_internal_s": self.dt_internal,
            "grounded_m": self.grounded_m, "anchor_fault": self.anchor_fault,
            "anchor_ramp_s": self.anchor_ramp_s, "segments_suspended": list(moor.n_upper),
            "segments_grounded": list(moor.n_lower),
            "static_tensions_N": self.static_tensions.tolist(),
            "settled_tensions_N": self.settled_tensions.tolist(),
            "junction_max_height_m": lift.tolist()}
        if lift.size and lift.max() > 1.0:
            print(f"[moordyn] warning: a grounded-section junction lifted {lift.max():.1f} m off "
                  "the seabed: the coarse section is then in the water column; use a smaller "
                  "grounded_m (--grounded)", file=sys.stderr)
        return Y, X, status
