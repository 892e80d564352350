"""Issue 27's speed target: the fast paths of ``steady_state`` and ``linearize`` hold the results.

With flexible modes both Jacobians (the steady residual's and the linearization's) are now the
chain rule through the mooring (:mod:`fowtfd.models.composed`), the blades' Newton step limit is
20 m with one polishing step, and near the root the residual is evaluated alone
(:mod:`fowtfd.models.steady`).  The old path is rebuilt here: CasADi's forward-mode Jacobians of
the whole model (``steady._residual_function``, ``model._jacobian_function``) and the old Newton
loop (a 1 m step limit on every modal coordinate, the Jacobian at every iterate).  The flexible
operating point and ``A_1, B_1, B_2, B_3, C, D`` (the blocks the identified models are appended
to) equal the old ones to 1e-9 of each's largest entry; the default (DTU 10 MW, the paper's
rigid model) is the old path bit for bit.  The time itself is the benchmark's
(benchmarks/bench_linearize_flexible.py, docs/blades.md "Speed"): tests do not time things.

Uses the session's imported IEA 15 MW deck (tests/conftest.py ``iea15_v4_config``).
"""

from __future__ import annotations

import dataclasses

import casadi as ca
import numpy as np
import pytest

from fowtfd.config import load_config
from fowtfd.identify import load_identification
from fowtfd.linearize import linearize
from fowtfd.linearize.model import PAPER_OUTPUTS, _jacobian_function, _jacobians
from fowtfd.models.composed import composed_jacobian, mooring_jacobian, rest_jacobian
from fowtfd.models.fowt import POSE, fowt_model
from fowtfd.models.steady import _residual_function, steady_state

TOL = 1e-9              # of each matrix's (the operating point's) largest entry
WINDS = (5.0, 11.0, 16.0, 24.0)


@pytest.fixture(scope="module")
def flexible(iea15_v4_config):
    """The imported deck, its tower's modes as imported, the blades' collective modes on, the
    quadratic drag dropped (as benchmarks/bench_linearize_flexible.py)."""
    c, ident = iea15_v4_config
    c = dataclasses.replace(c, blades=dataclasses.replace(c.blades, flap_modes=1, edge_modes=1),
                            linearize=dataclasses.replace(c.linearize,
                                                          drag_linearization="none"))
    assert c.tower.n_modes > 0
    return c, load_identification(ident)


def old_steady_x(model, s, tol=1e-9):
    """The operating point's state by the old Newton loop (before issue 27's speed work)."""
    fun = _residual_function(model)                 # forward mode of the whole graph
    fixed = ca.DM(s.x)                              # its pose and modal entries are replaced
    pose = np.zeros(6 + model.n_modal)
    limit = np.array([20.0, 20.0, 5.0, 0.05, 0.05, 0.05] + [1.0] * model.n_modal)
    for it in range(1, 61):
        rv, J = (np.asarray(v) for v in fun(pose, fixed, s.u, s.p))
        rv = rv.ravel()
        if np.max(np.abs(rv)) < tol:
            break
        step = -np.linalg.solve(J, rv)
        scale = float(np.max(np.abs(step) / limit))
        pose = pose + (step / scale if scale > 1 else step)
    x = s.x.copy()
    x[POSE], x[model.modal_positions] = pose[:6], pose[6:]
    return x, it


def rel(a, b) -> float:
    """``max |a - b|`` over ``max |b|``."""
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(b)))


def outputs_of(model):
    """The paper's outputs, the fairlead tensions and the accelerometers (which read the
    mooring's force: the chain rule's tension and force terms both in play)."""
    return PAPER_OUTPUTS + tuple(n for n in model.output_names
                                 if n.startswith(("fairlead_tension", "nacelle_acceleration")))


def test_flexible_operating_point_and_matrices_hold(flexible):
    cfg, ident = flexible
    model = fowt_model(cfg, added_mass_inf_correction=ident.radiation.added_mass_inf_correction)
    assert model.n_blade == 2 and model.n_tower > 0
    outs = outputs_of(model)
    worst = {}
    for u in WINDS:
        s = steady_state(model, u)
        x_old, _ = old_steady_x(model, s)
        new = _jacobians(model, outs, s.x, s.u, s.p)
        old = [np.asarray(v) for v in _jacobian_function(model, outs)(x_old, s.u, np.zeros(12),
                                                                        s.p)]
        for name, a, b in zip(("A1", "B1", "B_d", "C", "D", "y"), new, old):
            worst[name] = max(worst.get(name, 0.0), rel(a, b))
        worst["x_op"] = max(worst.get("x_op", 0.0), rel(s.x, x_old))
        lin = linearize(cfg, u, ident=ident, outputs=outs)
        assert np.array_equal(lin.x_op[:model.nx], s.x)
        assert np.array_equal(lin.A[:model.nx, :model.nx], new[0])
    print("flexible: largest relative differences to the old path", worst)
    assert all(v <= TOL for v in worst.values()), worst


def test_negative_controls_would_fail(flexible):
    """The comparisons can fail: the Jacobian without the mooring's chain-rule term, and the
    old Newton loop stopped at a loose tolerance, are far outside ``TOL``."""
    cfg, ident = flexible
    model = fowt_model(cfg, added_mass_inf_correction=ident.radiation.added_mass_inf_correction)
    s = steady_state(model, 16.0)
    nx = model.nx
    rows = tuple(range(nx))
    _, J = composed_jacobian(model, rows, s.x, s.u, np.zeros(12), s.p)
    old = np.asarray(_jacobian_function(model, PAPER_OUTPUTS)(s.x, s.u, np.zeros(12), s.p)[0])
    assert rel(J[:, :nx], old) <= TOL
    force, tension, _ = mooring_jacobian(model)(s.x[POSE], s.p)
    no_chain = np.asarray(rest_jacobian(model, rows)(s.x, s.u, np.zeros(12), force, tension)[1])
    assert rel(no_chain[:, :nx], old) > 1e3 * TOL
    x_loose, _ = old_steady_x(model, s, tol=1e-3)
    assert rel(x_loose, s.x) > 100 * TOL


def test_default_is_the_old_path_bit_for_bit():
    """The paper's rigid DTU 10 MW: the same iterates, the same numbers (the residual alone near
    the root is the same graph's value)."""
    model = fowt_model(load_config())
    assert model.n_modal == 0
    for u in (4.0, 8.0, 11.4, 16.0, 25.0):
        s = steady_state(model, u)
        x_old, it = old_steady_x(model, s)
        assert np.array_equal(s.x, x_old) and s.iterations == it
        new = _jacobians(model, PAPER_OUTPUTS, s.x, s.u, s.p)
        old = _jacobian_function(model, PAPER_OUTPUTS)(s.x, s.u, np.zeros(12), s.p)
        assert all(np.array_equal(a, np.asarray(b)) for a, b in zip(new, old))
