r"""The flexible tower: its bending modes coupled with the platform's six DOFs, by Lagrange.

Optional (``[tower] fore_aft_modes``, ``side_side_modes``; off by default, the paper's turbine is
rigid).  The modes are ElastoDyn's assumed modes (Jonkman, *Dynamics modeling and loads analysis
of an offshore floating wind turbine*, NREL/TP-500-41958, 2007, ch. 3; OpenFAST's
``ElastoDyn.f90``, ``Coeff``): a mode shape ``phi(h) = sum_{k=2..6} c_k (h/L)^k`` over the
flexible length ``L`` (tower base to top), one generalized coordinate ``q`` per mode.

Positions, written symbolically (CasADi differentiates them).  Tower station ``j`` (a lumped mass
at the midpoint of element ``j``, ``[tower] elements`` of them, as ElastoDyn's ``TwrNodes``) at
height ``h_j`` above the base ``z_b``:

.. math:: r_j = r_O + R(\xi)\,\big(u_{FA}(h_j)\,e_x + u_{SS}(h_j)\,e_y
          + (z_b + h_j - w(h_j))\,e_z\big),\quad
          u_{FA} = \sum_{FA\,i} \phi_i q_i,\quad
          w(h) = \tfrac12 \sum_{i,k} q_i q_k \int_0^h \phi_i'\phi_k'\,dh

(``w`` the axial foreshortening, ElastoDyn's ``AxRedTFA``/``AxRedTSS``, same direction pairs
only; the integral exact for the polynomial shapes).  The rotor-nacelle assembly (rotor, nacelle,
yaw bearing: one rigid body, its mass, CoG and inertia from the mass budget) is carried by the
tower-top frame ``R_n = R(\xi) R_y(\theta_{FA}) R_x(-\theta_{SS})``, ``theta = u'(L)`` the top
slopes, at the tower top ``r_t = r_j(h = L)``.  The platform (every other item of the budget) is
the rigid body of :mod:`.fowt`.

Energies: ``T = 1/2 nu^T R6 M_p R6^T nu + sum_j 1/2 m_j |r_j'|^2 + 1/2 m_n |r_n'|^2 +
1/2 omega_n^T R_n I_n R_n^T omega_n``; gravity ``V_g = g (m_p z_p + sum m_j z_j + m_n z_n)`` at
the exact positions (the foreshortening gives the geometric softening, ElastoDyn's ``KTFAGrav``);
strain ``V_s = 1/2 q^T K q``, ``K_ik = int EI phi_i'' phi_k'' dh`` (midpoint rule over the
elements, times ElastoDyn's tuners ``sqrt(t_i t_k)``); structural damping ``-C q'``,
``C_ik = zeta_k K_ik / (pi f_k)`` with ``f_k`` the mode's frequency without gravity and tower-top
mass (ElastoDyn's ``CTFA``).  Lagrange's equations, ``p = dT/dq'``:

.. math:: (M(q) + A_\infty)\,\ddot q = Q - \Big(\frac{\partial p}{\partial q}\dot q
          - \frac{\partial T}{\partial q}\Big) - \frac{\partial V}{\partial q} - C\dot q

with ``M = dp/dq'`` exact (the platform-tower coupling through it), and the applied loads by
virtual work: the platform's wrench ``G^T F``, the hub force ``J_hub^T f`` (``J_hub = dr_hub'/dq'``,
the deflected hub) and the moments on the nacelle ``J_omega^T m`` (``J_omega = d omega_n/dq'``).

The accelerometer (:func:`accelerometer_function`): the tower-top point's acceleration along the
tower-top frame's x and y, gravity excluded, as ElastoDyn's ``YawBrTAxp``/``YawBrTAyp``
(``DOT_PRODUCT(LinAccEO, b1)``, ``-DOT_PRODUCT(LinAccEO, b3)``; ``YawBrTAgxp`` adds gravity).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..config import Config
from ..errors import ConfigError, InputError
from .kinematics import DirectSums, PointSums, rotation_matrix
from .blades import BladeModes, blade_modes, blade_points, kane_blade_terms
from .platform import MassBudget, MassItem, tower_mass_per_length

__all__ = ["TowerModes", "tower_modes", "FlexibleTurbine", "flexible_turbine", "RNA_ITEMS",
           "shape_polynomial", "read_stiffness", "spd_solve"]

#: the budget's items carried by the tower top (one rigid body); "tower" is the flexible tower
RNA_ITEMS = ("rotor (blades + hub)", "nacelle", "yaw bearing")
TOWER_ITEM = "tower"


def shape_polynomial(coefficients) -> np.ndarray:
    """ElastoDyn's mode shape as polynomial coefficients in ``x = h/L``, lowest power first
    (``[0, 0, c2, .., c6]``)."""
    return np.concatenate([[0.0, 0.0], np.asarray(coefficients, float)])


def read_stiffness(path: str) -> np.ndarray:
    """The tower stiffness CSV (``#`` comments; height_m above SWL, fore-aft EI, side-side EI
    [N m^2]), rows ``(N, 3)``."""
    try:
        data = np.loadtxt(path, delimiter=",", comments="#", ndmin=2)
    except (OSError, ValueError) as exc:
        raise ConfigError(f"tower.stiffness_file {path}: {exc}") from None
    if data.shape[1] != 3 or len(data) < 2 or np.any(np.diff(data[:, 0]) < 0) \
            or not np.all(np.isfinite(data)) or np.any(data[:, 1:] <= 0):
        raise ConfigError(f"tower.stiffness_file {path}: needs >= 2 rows of (height_m, "
                          "fore_aft_EI_Nm2 > 0, side_side_EI_Nm2 > 0), heights increasing")
    return data


@dataclass(frozen=True)
class TowerModes:
    """The discretized tower and its modes (every array in the state order of ``names``)."""

    names: tuple[str, ...]
    direction: tuple[int, ...]        # 0 fore-aft (x), 1 side-side (y)
    base_m: float                     # tower base above SWL
    length_m: float                   # flexible length L
    h_m: np.ndarray                   # (N,) element midpoints above the base
    mass_kg: np.ndarray               # (N,) element masses
    phi: np.ndarray                   # (n, N) shapes at the midpoints
    phi_top: np.ndarray               # (n,)
    slope_top: np.ndarray             # (n,) phi'(L) [1/m]
    axial: np.ndarray                 # (n, n, N) int_0^h phi_i' phi_k' dh [1/m]
    axial_top: np.ndarray             # (n, n)
    stiffness: np.ndarray             # (n, n) K [N/m]
    damping: np.ndarray               # (n, n) C [N s/m]
    modal_mass_kg: np.ndarray         # (n,) sum m_j phi_j^2 (the tower alone)
    frequency_hz: np.ndarray          # (n,) sqrt(K_ii / modal mass) / 2 pi (ElastoDyn FreqTFA(:,1))

    @property
    def n(self) -> int:
        return len(self.names)


def tower_modes(config: Config) -> TowerModes | None:
    """The modes of ``config``'s tower, or ``None`` when it is rigid (the default)."""
    tw, p = config.tower, config.platform
    if not tw.flexible:
        return None
    base, top = p.tower_base_height_m, p.tower_top_height_m
    L = top - base
    if L <= 0:
        raise InputError("platform.tower_top_height_m", top, f"> tower_base_height_m = {base} "
                         "for a flexible tower")
    N = tw.elements
    dh = L / N
    h = (np.arange(N) + 0.5) * dh
    z_m, mu = tower_mass_per_length(config)
    mass = np.interp(base + h, z_m, mu) * dh
    ei = read_stiffness(tw.stiffness_file)
    ei_dir = [np.interp(base + h, ei[:, 0], ei[:, 1]), np.interp(base + h, ei[:, 0], ei[:, 2])]
    modes = tw.modes()
    n = len(modes)
    P = [np.polynomial.Polynomial(shape_polynomial(c)) for _, _, c in modes]
    x = h / L
    phi = np.array([pk(x) for pk in P])
    d1 = [pk.deriv() for pk in P]
    d2 = [pk.deriv(2) for pk in P]
    phi_top = np.array([pk(1.0) for pk in P])
    slope_top = np.array([dk(1.0) / L for dk in d1])
    axial = np.zeros((n, n, N))
    axial_top = np.zeros((n, n))
    K = np.zeros((n, n))
    direction = tuple(d for _, d, _ in modes)
    for i in range(n):
        for k in range(n):
            if direction[i] != direction[k]:
                continue
            prim = (d1[i] * d1[k]).integ()          # int_0^x phi_i'(x) phi_k'(x) dx (x-space)
            axial[i, k] = prim(x) / L
            axial_top[i, k] = prim(1.0) / L
            K[i, k] = float(np.sum(ei_dir[direction[i]] * d2[i](x) * d2[k](x))) * dh / L**4
    tuners = [tw.fore_aft_stiffness_tuners, tw.side_side_stiffness_tuners]
    zeta = [tw.fore_aft_damping_percent, tw.side_side_damping_percent]
    order = [int(name[-1]) - 1 for name, _, _ in modes]          # mode 1 or 2 of its direction
    t = np.array([tuners[direction[i]][order[i]] for i in range(n)])
    K = K * np.sqrt(np.outer(t, t))
    modal_mass = np.array([float(np.sum(mass * phi[i] ** 2)) for i in range(n)])
    freq = np.sqrt(np.diag(K) / modal_mass) / (2 * math.pi)
    z = np.array([zeta[direction[k]][order[k]] * 0.01 for k in range(n)])
    C = K * (z / (math.pi * freq))[None, :]
    return TowerModes(names=tuple(name for name, _, _ in modes), direction=direction,
                      base_m=base, length_m=L, h_m=h, mass_kg=mass, phi=phi, phi_top=phi_top,
                      slope_top=slope_top, axial=axial, axial_top=axial_top, stiffness=K,
                      damping=C, modal_mass_kg=modal_mass, frequency_hz=freq)


def spd_solve(M, b):
    """``M^-1 b`` for a symmetric positive definite SX ``M`` by ``L D L^T`` (no pivoting, no
    square roots): CasADi's symbolic QR takes square roots of column norms, whose derivative
    is infinite where a column is numerically zero at the operating point (a NaN in the exact
    Jacobian); the mass matrix needs no pivoting."""
    n = M.shape[0]
    L = [[None] * n for _ in range(n)]
    D = [None] * n
    for j in range(n):
        D[j] = M[j, j] - sum((L[j][k] ** 2 * D[k] for k in range(j)), ca.SX(0.0))
        for i in range(j + 1, n):
            L[i][j] = (M[i, j] - sum((L[i][k] * L[j][k] * D[k] for k in range(j)),
                                     ca.SX(0.0))) / D[j]
    y = []
    for i in range(n):
        y.append(b[i] - sum((L[i][k] * y[k] for k in range(i)), ca.SX(0.0)))
    x = [None] * n
    for i in reversed(range(n)):
        x[i] = y[i] / D[i] - sum((L[k][i] * x[k] for k in range(i + 1, n)), ca.SX(0.0))
    return ca.vertcat(*x)


def _rot_x(a):
    c, s = ca.cos(a), ca.sin(a)
    return ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, c, -s), ca.horzcat(0, s, c))


def _rot_y(a):
    c, s = ca.cos(a), ca.sin(a)
    return ca.vertcat(ca.horzcat(c, 0, s), ca.horzcat(0, 1, 0), ca.horzcat(-s, 0, c))


def _lump(items) -> MassItem:
    """Items as one rigid body: mass, CoG, inertia about the CoG (parallel axis)."""
    m = sum(i.mass_kg for i in items)
    c = sum(i.mass_kg * i.cog_m for i in items) / m
    inertia = np.zeros((3, 3))
    for it in items:
        d = it.cog_m - c
        inertia += it.inertia_kg_m2 + it.mass_kg * (d @ d * np.eye(3) - np.outer(d, d))
    return MassItem("+".join(i.name for i in items), m, c, inertia)


class FlexibleTurbine:
    """The flexible-tower FOWT's kinematics and Lagrange's equations (module docstring).

    ``dynamics`` (the model's, :meth:`_kane`) and ``lagrange`` (the reference): ``(q (6+n),
    dq (6+n)) -> (M, b, Gt, r_hub, v_hub, J_hub, omega_n, J_omega, e_shaft, R_n,
    top_deflection)`` with ``M`` the mass matrix plus ``A_inf``, ``b`` the internal generalized
    forces (gravity, strain, structural damping, minus the velocity terms); the equations are
    ``M q'' = b + Gt F + J_hub^T f + J_omega^T m``."""

    def __init__(self, config: Config, budget: MassBudget, modes: TowerModes, A_inf,
                 blades: BladeModes | None = None):
        self.config, self.modes, self.blades = config, modes, blades
        self.n = modes.n
        self.nb = 0 if blades is None else blades.n
        #: the flexible coordinates: the tower's, then (flexible blades) the rotor angle and
        #: the blade modes; the velocities: the tower's rates, the rotor speed, the blades' rates
        self.nf = self.n + (0 if blades is None else 1 + self.nb)
        self.g = config.environment.gravity_m_s2
        p = config.platform
        items = budget.items
        self.platform_mb = MassBudget(
            items=tuple(i for i in items if i.name not in RNA_ITEMS + (TOWER_ITEM,)),
            mooring_vertical_force_N=0.0, ballast_fill_height_m=0.0)
        rna = [i for i in items if i.name in RNA_ITEMS]
        self.hub_body = np.array(config.rotor.hub_position_body_m())
        if blades is not None:      # the blades are points of their own; the hub a point mass
            rna = [i for i in rna if i.name != RNA_ITEMS[0]] + [
                MassItem("hub", p.hub_mass_kg, self.hub_body, np.zeros((3, 3)))]
        self.rna = _lump(rna)
        self.top = np.array([0.0, 0.0, p.tower_top_height_m])
        tilt = math.radians(config.rotor.tilt_deg)
        self.shaft = np.array([math.cos(tilt), 0.0, -math.sin(tilt)])
        self.A_inf = np.asarray(A_inf, float)
        K, C = np.zeros((self.nf, self.nf)), np.zeros((self.nf, self.nf))
        K[:self.n, :self.n], C[:self.n, :self.n] = modes.stiffness, modes.damping
        if blades is not None:     # B blades' modal stiffness on the collective coordinate
            B = blades.n_blades
            K[self.n + 1:, self.n + 1:] = B * blades.stiffness
            C[self.n + 1:, self.n + 1:] = B * blades.damping
        self.stiffness, self.damping = K, C
        dt = config.drivetrain
        #: the spinning parts on the shaft other than the blades: (inertia about the shaft,
        #: speed ratio to the rotor's): the hub (ElastoDyn HubIner), the generator (GenIner at
        #: GBRatio times the rotor speed)
        self.spinners = ((dt.hub_inertia_kg_m2, 1.0),
                         (dt.generator_inertia_hss_kg_m2, dt.gearbox_ratio))
        self.dynamics = self._kane()
        self.accelerometer = self._accelerometer()

    @property
    def rotor_index(self) -> int:
        """The rotor speed's index in ``dq`` (flexible blades only)."""
        return 6 + self.n

    @property
    def lagrange(self) -> ca.Function:
        """Lagrange's equations differentiated by CasADi from the energies (the reference the
        tests hold :attr:`dynamics` against; 15x more operations)."""
        if not hasattr(self, "_lagrange_fn"):
            self._lagrange_fn = self._lagrange()
        return self._lagrange_fn

    # ---------------------------------------------------------------- positions
    def deflection(self, qt, h_index=None):
        """``(u_FA, u_SS, w)`` at element ``h_index`` (``None``: the tower top)."""
        md = self.modes
        phi = md.phi_top if h_index is None else md.phi[:, h_index]
        ax = md.axial_top if h_index is None else md.axial[:, :, h_index]
        u = [ca.SX(0.0), ca.SX(0.0)]
        for i in range(self.n):
            u[md.direction[i]] += phi[i] * qt[i]
        q_t = qt[:self.n]
        w = 0.5 * ca.mtimes([q_t.T, ca.DM(ax), q_t])
        return u[0], u[1], w

    def frames(self, xi, qt):
        """Platform rotation ``R``, tower-top frame ``R_n`` and the positions (inertial) of the
        tower stations, the tower top, the RNA's CoG and the hub."""
        md = self.modes
        R = rotation_matrix(xi[3], xi[4], xi[5])
        r_O = xi[0:3]
        stations = []
        for j in range(len(md.h_m)):
            ufa, uss, w = self.deflection(qt, j)
            local = ca.vertcat(ufa, uss, md.base_m + md.h_m[j] - w)
            stations.append(r_O + ca.mtimes(R, local))
        ufa, uss, w = self.deflection(qt)
        top_local = ca.vertcat(ufa, uss, self.top[2] - w)
        th = [ca.SX(0.0), ca.SX(0.0)]
        for i in range(self.n):
            th[md.direction[i]] += md.slope_top[i] * qt[i]
        R_t = ca.mtimes(_rot_y(th[0]), _rot_x(-th[1]))
        R_n = ca.mtimes(R, R_t)
        r_top = r_O + ca.mtimes(R, top_local)
        r_rna = r_top + ca.mtimes(R_n, ca.DM(self.rna.cog_m - self.top))
        r_hub = r_top + ca.mtimes(R_n, ca.DM(self.hub_body - self.top))
        return {"R": R, "R_n": R_n, "stations": stations, "top": r_top, "rna": r_rna,
                "hub": r_hub, "top_deflection": ca.vertcat(ufa, uss)}

    # ---------------------------------------------------------------- energies
    def _energies(self, q, dq):
        xi, dxi, qt = q[0:6], dq[0:6], q[6:]
        fr = self.frames(xi, qt)
        R = fr["R"]
        pitch, yaw = xi[4], xi[5]
        cp, sp, cy, sy = ca.cos(pitch), ca.sin(pitch), ca.cos(yaw), ca.sin(yaw)
        E = ca.vertcat(ca.horzcat(cy * cp, -sy, 0), ca.horzcat(sy * cp, cy, 0),
                       ca.horzcat(-sp, 0, 1))
        nu = ca.vertcat(dxi[0:3], ca.mtimes(E, dxi[3:6]))
        Z = ca.SX.zeros(3, 3)
        R6 = ca.vertcat(ca.horzcat(R, Z), ca.horzcat(Z, R))
        Mp = ca.DM(self.platform_mb.rigid_body_mass_matrix())
        T = 0.5 * ca.mtimes([nu.T, R6, Mp, R6.T, nu])
        vel = lambda r: ca.jtimes(r, q, dq)                      # noqa: E731
        for m_j, r_j in zip(self.modes.mass_kg, fr["stations"]):
            v = vel(r_j)
            T += 0.5 * m_j * ca.dot(v, v)
        v_rna = vel(fr["rna"])
        R_n = fr["R_n"]
        dR_n = ca.reshape(vel(ca.vec(R_n)), 3, 3)
        S = ca.mtimes(dR_n, R_n.T)                               # [omega_n]x, inertial
        omega_n = ca.vertcat(S[2, 1], S[0, 2], S[1, 0])
        I_n = ca.mtimes([R_n, ca.DM(self.rna.inertia_kg_m2), R_n.T])
        T += 0.5 * self.rna.mass_kg * ca.dot(v_rna, v_rna) + 0.5 * ca.mtimes(
            [omega_n.T, I_n, omega_n])
        mp = self.platform_mb.total_mass_kg
        z_p = xi[2] + ca.mtimes(R[2, :], ca.DM(self.platform_mb.cog_m))
        V = self.g * (mp * z_p + sum(m_j * r_j[2] for m_j, r_j in zip(self.modes.mass_kg,
                                                                       fr["stations"]))
                      + self.rna.mass_kg * fr["rna"][2])
        V += 0.5 * ca.mtimes([qt.T, ca.DM(self.stiffness), qt])
        if self.blades is not None:
            e_s = ca.mtimes(R_n, ca.DM(self.shaft))
            for m_j, r_j, _, _, _ in self._blade_inertial(q, fr):
                v = vel(r_j)
                T += 0.5 * m_j * ca.dot(v, v)
                V += self.g * m_j * r_j[2]
            for J, k in self.spinners:
                w = ca.dot(e_s, omega_n) + k * dq[self.rotor_index]
                T += 0.5 * J * w**2
        return T, V, fr, omega_n, E

    def _blade_inertial(self, q, fr):
        """``[(mass, inertial position, inertial direction of rotation, thrust weight, torque
        weight)]`` of the blade elements (:func:`.blades.blade_points`)."""
        R_n, n = fr["R_n"], self.n
        hub = fr["top"] + ca.mtimes(R_n, ca.DM(self.hub_body - self.top))
        return [(m, hub + ca.mtimes(R_n, l), ca.mtimes(R_n, e_t), wt, wq) for m, l, e_t, wt, wq
                in blade_points(self.blades, q[7 + n:], q[6 + n], self.shaft)]

    def _lagrange(self) -> ca.Function:
        nq, nf = 6 + self.nf, self.nf
        q, dq = ca.SX.sym("q", nq), ca.SX.sym("dq", nq)
        T, V, fr, omega_n, E = self._energies(q, dq)
        p = ca.gradient(T, dq)
        M = ca.jacobian(p, dq) + ca.DM(np.pad(self.A_inf, ((0, nf), (0, nf))))
        c = ca.mtimes(ca.jacobian(p, q), dq) - ca.gradient(T, q)
        damp = ca.vertcat(ca.SX.zeros(6), ca.mtimes(ca.DM(self.damping), dq[6:]))
        b = -c - ca.gradient(V, q) - damp
        v_hub = ca.jtimes(fr["hub"], q, dq)
        J_hub = ca.jacobian(v_hub, dq)
        J_omega = ca.jacobian(omega_n, dq)
        Gt = ca.vertcat(ca.horzcat(ca.SX.eye(3), ca.SX.zeros(3, 3)),
                        ca.horzcat(ca.SX.zeros(3, 3), E.T), ca.SX.zeros(nf, 6))
        e_shaft = ca.mtimes(fr["R_n"], ca.DM(self.shaft))
        outs = [M, b, Gt, fr["hub"], v_hub, J_hub, omega_n, J_omega, e_shaft, fr["R_n"],
                fr["top_deflection"]]
        if self.blades is not None:
            J_w, J_Q = ca.SX.zeros(3, nq), ca.SX.zeros(1, nq)
            for _, r_j, e_t, wt, wq in self._blade_inertial(q, fr):
                J_j = ca.jacobian(ca.jtimes(r_j, q, dq), dq)
                J_w += wt * J_j
                J_Q += wq * ca.mtimes(e_t.T, J_j)
            outs += [J_w, J_Q]
        return ca.Function("tower_lagrange", [q, dq], outs, ["q", "dq"], self._out_names(),
                           {"cse": True})

    def _out_names(self):
        return ["M", "b", "Gt", "r_hub", "v_hub", "J_hub", "omega_n", "J_omega", "e_shaft",
                "R_n", "top_deflection"] + ([] if self.blades is None else ["J_w", "J_Q"])

    def _body_points(self, qt):
        """Platform-frame positions of the tower stations, the tower top, the RNA's CoG and the
        hub, and the tower-top rotation ``R_t`` (the same as :meth:`frames`, in the platform's
        own axes)."""
        md = self.modes
        stations = []
        for j in range(len(md.h_m)):
            ufa, uss, w = self.deflection(qt, j)
            stations.append(ca.vertcat(ufa, uss, md.base_m + md.h_m[j] - w))
        ufa, uss, w = self.deflection(qt)
        top = ca.vertcat(ufa, uss, self.top[2] - w)
        th = [ca.SX(0.0), ca.SX(0.0)]
        for i in range(self.n):
            th[md.direction[i]] += md.slope_top[i] * qt[i]
        R_t = ca.mtimes(_rot_y(th[0]), _rot_x(-th[1]))
        rna = top + ca.mtimes(R_t, ca.DM(self.rna.cog_m - self.top))
        hub = top + ca.mtimes(R_t, ca.DM(self.hub_body - self.top))
        return stations, top, rna, hub, R_t

    def _kane(self) -> ca.Function:
        r"""The same equations in Kane's form (d'Alembert's principle, Kane & Levinson 1985),
        with the quasi-velocities ``u = (r_O' (inertial), Omega (platform axes), q_t')``: each
        point of platform-frame position ``l(q_t)`` has the partial velocities
        ``P = [R^T, -[l]x, dl/dq_t]`` (platform axes) and the acceleration
        ``R^T r_O'' + Omega' x l + Omega x (Omega x l) + 2 Omega x l' + l''``;
        ``sum m P^T a = Q`` projected on the coordinates by ``H = diag(R^T, R^T E, I)``
        (``u = H q'``) is Lagrange's equations (:attr:`lagrange`), with the per-point sums in
        3-vectors instead of the energy's second derivatives.  With flexible blades ``q_t``
        holds the rotor angle (its speed the rotor speed) and the blade modes too."""
        n, nf = self.n, self.nf
        nq = 6 + nf
        q, dq = ca.SX.sym("q", nq), ca.SX.sym("dq", nq)
        xi, dxi, qt, dqt = q[0:6], dq[0:6], q[6:], dq[6:]
        R = rotation_matrix(xi[3], xi[4], xi[5])
        pitch, yaw = xi[4], xi[5]
        cp, sp, cy, sy = ca.cos(pitch), ca.sin(pitch), ca.cos(yaw), ca.sin(yaw)
        E = ca.vertcat(ca.horzcat(cy * cp, -sy, 0), ca.horzcat(sy * cp, cy, 0),
                       ca.horzcat(-sp, 0, 1))
        RtE = ca.mtimes(R.T, E)
        Om = ca.mtimes(RtE, dxi[3:6])                              # platform-axes omega
        w_c = ca.SX.sym("w", 3)                                    # Omega' = R^T E xi'' + kappa
        kappa = ca.substitute(ca.jtimes(ca.mtimes(RtE, w_c), xi, dxi), w_c, dxi[3:6])
        g_b = ca.mtimes(R.T, ca.DM([0.0, 0.0, -self.g]))
        # the rigid blades' model sums P^T P point by point (its equations as they were, bit for
        # bit); with the blades' many points, by blocks
        pts = PointSums(nf, g_b) if self.blades is not None else DirectSums(nq, g_b)

        def moving(m, l):
            L_j = ca.jacobian(l, qt)
            dl = ca.mtimes(L_j, dqt)
            pts.add(m, l, L_j, ca.cross(Om, ca.cross(Om, l)) + 2 * ca.cross(Om, dl)
                    + ca.jtimes(dl, qt, dqt))
            return L_j

        stations, top, rna, hub, R_t = self._body_points(qt)
        for m_j, l_j in zip(self.modes.mass_kg, stations):
            moving(m_j, l_j)
        moving(self.rna.mass_kg, rna)
        # the RNA's rotation: Omega_n = Omega + W q_t'
        dR_t = ca.reshape(ca.jtimes(ca.vec(R_t), qt, dqt), 3, 3)
        S = ca.mtimes(dR_t, R_t.T)
        W = ca.jacobian(ca.vertcat(S[2, 1], S[0, 2], S[1, 0]), dqt)
        Wd = ca.mtimes(W, dqt)
        Om_n = Om + Wd
        acc = pts.assemble()
        self._spin(acc, Om, W, Wd, ca.mtimes([R_t, ca.DM(self.rna.inertia_kg_m2), R_t.T]), qt,
                   dqt)
        maps = None if self.blades is None else kane_blade_terms(self, pts, qt, dqt, hub, R_t,
                                                                 Om, W, Wd, acc)
        if maps is not None:
            blade_sums = pts.assemble()
            acc = [acc[0] + blade_sums[0], acc[1] + blade_sums[1]]
        Mt, rhs = acc
        # the rigid platform about O (platform axes)
        Mp = self.platform_mb.rigid_body_mass_matrix()
        mp, c_p = self.platform_mb.total_mass_kg, ca.DM(self.platform_mb.cog_m)
        Mt[0:6, 0:6] += ca.DM(Mp)
        rhs[0:3] += mp * (g_b - ca.cross(Om, ca.cross(Om, c_p)))
        rhs[3:6] += mp * ca.cross(c_p, g_b) - ca.cross(Om, ca.mtimes(ca.DM(Mp[3:6, 3:6]), Om))
        # Omega' = R^T E xi'' + kappa: its velocity part moves to the right-hand side
        rhs -= ca.mtimes(Mt[:, 3:6], kappa)
        Z = ca.SX.zeros(3, 3)
        H = ca.diagcat(R.T, RtE, ca.SX.eye(nf))
        M = ca.mtimes([H.T, Mt, H]) + ca.DM(np.pad(self.A_inf, ((0, nf), (0, nf))))
        b = ca.mtimes(H.T, rhs)
        b[6:] -= ca.mtimes(ca.DM(self.stiffness), qt) + ca.mtimes(ca.DM(self.damping), dqt)
        # the applied loads' maps: platform wrench (inertial, at O), hub force, nacelle moment
        Gt = ca.vertcat(ca.horzcat(ca.SX.eye(3), Z), ca.horzcat(Z, E.T), ca.SX.zeros(nf, 6))
        L_h = ca.jacobian(hub, qt)
        P_h = ca.mtimes(R, ca.horzcat(ca.SX.eye(3), -ca.skew(hub), L_h))
        J_hub = ca.mtimes(P_h, H)
        v_hub = ca.mtimes(J_hub, dq)
        Pw = ca.horzcat(ca.SX.zeros(3, 3), ca.SX.eye(3), W)
        J_omega = ca.mtimes(ca.mtimes(R, Pw), H)
        R_n = ca.mtimes(R, R_t)
        e_shaft = ca.mtimes(R_n, ca.DM(self.shaft))
        r_hub = xi[0:3] + ca.mtimes(R, hub)
        defl = ca.vertcat(top[0], top[1])
        outs = [M, b, Gt, r_hub, v_hub, J_hub, ca.mtimes(R, Om_n), J_omega, e_shaft, R_n, defl]
        if maps is not None:            # the blades' load maps; then the rotor angle at 0
            outs += [ca.mtimes([R, maps[0], H]), ca.mtimes(maps[1], H)]
            outs = ca.substitute(outs, [qt[n]], [ca.SX(0.0)])
        return ca.Function("tower_dynamics", [q, dq], outs, ["q", "dq"], self._out_names(),
                           {"cse": True})

    def _spin(self, acc, Om, W, Wd, I_n, qt, dqt, spin=None):
        """A rigid body's rotation in Kane's sums: angular velocity ``Omega + W q_t'`` (``Wd``;
        plus ``spin``, a speed about an axis, for the parts on the shaft) and the inertia
        ``I_n`` (platform axes)."""
        w_rel, Ws = (Wd, W) if spin is None else (Wd + spin, ca.jacobian(Wd + spin, dqt))
        Pw = ca.horzcat(ca.SX.zeros(3, 3), ca.SX.eye(3), Ws)
        Om_s = Om + w_rel
        acc[0] += ca.mtimes([Pw.T, I_n, Pw])
        acc[1] -= ca.mtimes(Pw.T, ca.mtimes(I_n, ca.jtimes(w_rel, qt, dqt) + ca.cross(Om, w_rel))
                            + ca.cross(Om_s, ca.mtimes(I_n, Om_s)))

    def _accelerometer(self) -> ca.Function:
        """``(q, dq, ddq) -> (a_fa, a_ss)``: the tower top's acceleration along the tower-top
        frame's x and y [m/s^2], gravity excluded (YawBrTAxp, YawBrTAyp)."""
        nq = 6 + self.nf
        q, dq, ddq = ca.SX.sym("q", nq), ca.SX.sym("dq", nq), ca.SX.sym("ddq", nq)
        fr = self.frames(q[0:6], q[6:])
        v = ca.jtimes(fr["top"], q, dq)
        a = ca.jtimes(v, ca.vertcat(q, dq), ca.vertcat(dq, ddq))
        R_n = fr["R_n"]
        return ca.Function("tower_accelerometer", [q, dq, ddq],
                           [ca.dot(R_n[:, 0], a), ca.dot(R_n[:, 1], a)],
                           ["q", "dq", "ddq"], ["a_fa", "a_ss"], {"cse": True})

    def nacelle_fa_velocity(self, pose, rate, qt, dqt):
        """The tower top's velocity along the tower-top frame's x axis [m/s] (the integral of
        the accelerometer's ``a_fa``, :meth:`_accelerometer`; ROSCO's ``Fl_Mode = 1`` input):
        exact, the frames' positions differentiated by CasADi along ``(rate, dqt)``."""
        q, dq = ca.vertcat(pose, qt), ca.vertcat(rate, dqt)
        fr = self.frames(pose, qt)
        return ca.dot(fr["R_n"][:, 0], ca.jtimes(fr["top"], q, dq))

    def nacelle_pitch_rate(self, rate, dqt):
        """The nacelle's fore-aft rotational rate: platform pitch rate plus the top's slope rate
        (what a nacelle gyro reads, ROSCO's floating feedback input)."""
        out = rate[4]
        for i in range(self.n):
            if self.modes.direction[i] == 0:
                out += self.modes.slope_top[i] * dqt[i]
        return out


def flexible_turbine(config: Config, budget: MassBudget, A_inf) -> FlexibleTurbine | None:
    """The flexible-tower model of ``config`` (``None`` for the rigid tower, the default)."""
    modes = tower_modes(config)
    blades = blade_modes(config)
    if blades is not None and modes is None:
        raise InputError("blades.flap_modes", config.blades.flap_modes, "with a flexible tower "
                         "([tower] fore_aft_modes or side_side_modes > 0)",
                         "the blades' modes are carried by the flexible tower's equations")
    return None if modes is None else FlexibleTurbine(config, budget, modes, A_inf, blades)
