r"""Exact Jacobians of the flexible models by the chain rule through the mooring.

The model is ``f(x, u, d, p) = rest(x, u, d, F_m(pose, p), T_m(pose, p))``
(:func:`.fowt._assemble`): an SX function ``rest`` (:attr:`.fowt.FowtModel.rigid`) of the
mooring's force ``F_m`` and fairlead tensions ``T_m``, whose implicit catenary is an MX
rootfinder.  CasADi's own Jacobian of ``f`` runs either forward mode, one sweep of the whole
graph per column, or reverse mode, whose adjoint of the catenary gives NaNs in the pose's columns
(the note in :func:`fowtfd.linearize.model._jacobian_function`).  Here each part is differentiated
in its cheap mode and the two composed by the chain rule,

.. math:: \frac{\partial [\dot x; y]}{\partial x} = \frac{\partial\,\mathrm{rest}}{\partial x}
    + \Big(\frac{\partial\,\mathrm{rest}}{\partial F_m}\frac{\partial F_m}{\partial \xi}
    + \frac{\partial\,\mathrm{rest}}{\partial T_m}\frac{\partial T_m}{\partial \xi}\Big) E_\xi,

``rest`` in reverse mode (one adjoint sweep per row asked for: with the blades on, 28 rows of
the linearization instead of 40 forward sweeps of its columns), the mooring in forward mode (the
six pose directions).  Both are CasADi's exact derivatives; the product is a numpy matrix
product.  Equal to CasADi's Jacobian of ``f`` to rounding (``tests/test_linearize_speed.py``).
Used for the models with flexible modes only, whose ``rest`` is large (66 000 SX instructions
on the imported IEA 15 MW with the tower's and the blades' modes); the rigid model keeps its
own path bit for bit.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from .fowt import POSE, FowtModel
from .mooring.system import line_set, mooring_loads

__all__ = ["composed_jacobian", "mooring_jacobian", "rest_jacobian"]


def mooring_jacobian(model: FowtModel) -> ca.Function:
    """``(pose, p) -> (force (6), tensions (n), d [force; tensions] / d pose (6 + n, 6))``: the
    model's own mooring expression (:func:`.mooring.system.mooring_loads`), forward mode."""
    if "composed_mooring" not in model.cache:
        pose, p = ca.MX.sym("pose", 6), ca.MX.sym("p", model.n_fault)
        m = mooring_loads(line_set(model.config), pose, p)
        out = ca.vertcat(m["force_6dof"], m["fairlead_tension"])
        # ad_weight 0: forward mode (the catenary's reverse mode gives NaNs)
        jac = ca.jacobian(out, pose, {"helper_options": {"ad_weight": 0}})
        model.cache["composed_mooring"] = ca.Function(
            "composed_mooring", [pose, p], [m["force_6dof"], m["fairlead_tension"], jac])
    return model.cache["composed_mooring"]


def rest_jacobian(model: FowtModel, rows: tuple[int, ...]) -> ca.Function:
    """``(x, u, d, f_moor, tension) -> (z, dz / d[x; u; d; f_moor; tension])`` of the rows
    ``rows`` of ``z = [xdot; y]`` of the model's SX part, reverse mode."""
    key = ("composed_rest", rows)
    if key not in model.cache:
        n_lines = model.n_fault // 2
        args = [ca.MX.sym("x", model.nx), ca.MX.sym("u", len(model.input_names)),
                ca.MX.sym("d", 12), ca.MX.sym("f_moor", 6), ca.MX.sym("tension", n_lines)]
        xdot, y = model.rigid(*args)
        z = ca.vertcat(xdot, y)
        z = ca.vertcat(*[z[i] for i in rows])
        # ad_weight 1: reverse mode, one sweep per row
        jac = ca.jacobian(z, ca.vertcat(*args), {"helper_options": {"ad_weight": 1}})
        model.cache[key] = ca.Function("composed_rest", args, [z, jac])
    return model.cache[key]


def composed_jacobian(model: FowtModel, rows: tuple[int, ...], x, u, d, p
                      ) -> tuple[np.ndarray, np.ndarray]:
    """``(z, dz / d[x; u; d])`` of the rows ``rows`` of ``[xdot; y]`` (indices into the
    concatenation: ``model.nx`` + the output's index for an output) at ``(x, u, d, p)``.

    Columns: the ``model.nx`` states, the inputs, then the 12 hydrodynamic inputs."""
    x = np.asarray(x, float)
    force, tension, dm = mooring_jacobian(model)(x[POSE], p)
    z, J = rest_jacobian(model, tuple(rows))(x, u, d, force, tension)
    z, J, dm = np.asarray(z).ravel(), np.asarray(J), np.asarray(dm)
    ncol = model.nx + len(model.input_names) + 12
    out = J[:, :ncol].copy()
    out[:, POSE] += J[:, ncol:] @ dm                 # through the mooring's force and tensions
    return z, out
