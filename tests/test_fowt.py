"""The assembled nonlinear FOWT model: rigid-body dynamics, loads, exact derivatives, equilibria."""

import dataclasses

import casadi as ca
import numpy as np
import pytest

from fowtfd.models.fowt import (_drag_load, fowt_model, mooring_with_stiffness,
                                rigid_body_function, rigid_body_lagrange)
from fowtfd.models.mooring import MooringSystem
from fowtfd.models.mooring.system import line_set, mooring_loads
from fowtfd.models.rotor.operating import operating_point
from fowtfd.models.steady import steady_state


@pytest.fixture(scope="module")
def open_model(config):
    return fowt_model(config)


@pytest.fixture(scope="module")
def steady16(open_model):
    return steady_state(open_model, 16.0)


def test_newton_euler_equals_lagrange(open_model):
    """Two derivations of the rigid-body equations (Newton-Euler in code, Lagrange by CasADi AD
    of the kinetic energy) agree at large angles and rates."""
    Mb = open_model.budget.rigid_body_mass_matrix()
    a = rigid_body_function(Mb, open_model.added_mass_inf)
    b = rigid_body_lagrange(Mb, open_model.added_mass_inf)
    rng = np.random.default_rng(0)
    for _ in range(10):
        xi = rng.normal(size=6) * [10, 10, 1, 0.4, 0.4, 1.5]
        dxi = rng.normal(size=6) * [1, 1, 1, 0.3, 0.3, 0.3]
        F = rng.normal(size=6) * 1e7
        ra, rb = (np.asarray(f(xi, dxi, F)[0]).ravel() for f in (a, b))
        assert np.max(np.abs(ra - rb)) <= 1e-9 * np.max(np.abs(rb))


def test_free_rigid_body_conserves_energy_and_momentum(open_model):
    """No loads, no added mass, a tumbling body: kinetic energy and linear momentum are invariants
    of the exact equations (RK4, 20 s at 2 ms: conserved to 1e-7)."""
    Mb = open_model.budget.rigid_body_mass_matrix()
    rb = rigid_body_function(Mb, np.zeros((6, 6)))
    xi, dxi = ca.SX.sym("xi", 6), ca.SX.sym("dxi", 6)
    f = ca.Function("f", [xi, dxi], [ca.vertcat(dxi, rb(xi, dxi, ca.DM.zeros(6))[0])])
    from fowtfd.models.kinematics import angular_velocity, rotation_matrix
    c_b = Mb[3:6, 0:3][[2, 0, 1], [1, 2, 0]] / Mb[0, 0]

    def invariants(s):
        x, v = s[:6], s[6:]
        R = np.asarray(rotation_matrix(*x[3:6]))
        w = np.asarray(angular_velocity(ca.DM(x), ca.DM(v))).ravel()
        R6 = np.block([[R, np.zeros((3, 3))], [np.zeros((3, 3)), R]])
        nu = np.concatenate([v[:3], w])
        T = 0.5 * nu @ R6 @ Mb @ R6.T @ nu
        p = Mb[0, 0] * (v[:3] + np.cross(w, R @ c_b))
        return T, p

    s = np.concatenate([np.zeros(6), [0.2, -0.1, 0.05, 0.15, -0.1, 0.3]])
    T0, p0 = invariants(s)
    h = 2e-3
    for _ in range(10000):
        k1 = np.asarray(f(s[:6], s[6:])).ravel()
        k2 = np.asarray(f(*np.split(s + h / 2 * k1, 2))).ravel()
        k3 = np.asarray(f(*np.split(s + h / 2 * k2, 2))).ravel()
        k4 = np.asarray(f(*np.split(s + h * k3, 2))).ravel()
        s = s + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    T1, p1 = invariants(s)
    assert np.max(np.abs(s[3:6])) > 1.0               # it really tumbled through large angles
    assert abs(T1 - T0) < 1e-7 * T0
    assert np.max(np.abs(p1 - p0)) < 1e-7 * np.max(np.abs(p0))


def test_mooring_chain_rule_stiffness_equals_full_ad(config):
    lines = line_set(config)
    a = mooring_with_stiffness(lines)
    q, p = ca.MX.sym("q", 6), ca.MX.sym("p", 6)
    mo = mooring_loads(lines, q, p)
    b = ca.Function("b", [q, p], [mo["force_6dof"], mo["fairlead_tension"],
                                  ca.jacobian(mo["force_6dof"], q)])
    cases = [(np.zeros(6), [1, 1, 1, 0, 0, 0]),
             (np.r_[68, -8, -0.1, 0.003, 0.02, -0.03], [1, 1, 1, 0, 0, 0]),
             (np.r_[30, 10, 1, 0.05, -0.05, 0.2], [0, 1, 1, 0, 250, 0]),
             (np.r_[-20, 5, 0, 0, 0.1, 0], [1, 1, 1, 150, 0, 30])]
    for pose, fault in cases:
        for x, y in zip(a(pose, fault), b(pose, fault)):
            x, y = np.asarray(x), np.asarray(y)
            assert np.max(np.abs(x - y)) <= 1e-12 * np.max(np.abs(y))


def _fd_error(m, x0, u0, p, scale_x, scale_u) -> float:
    """Largest per-column relative difference between the exact Jacobians and central
    differences of the nonlinear model."""
    x, u = ca.MX.sym("x", m.nx), ca.MX.sym("u", len(u0))
    xdot = m.f(x, u, ca.DM.zeros(12), p)[0]
    A, B = (np.asarray(v) for v in ca.Function("J", [x, u], [ca.jacobian(xdot, x),
                                                            ca.jacobian(xdot, u)])(x0, u0))
    f = lambda xx, uu: np.asarray(m.f(xx, uu, np.zeros(12), p)[0]).ravel()
    worst = 0.0
    for M, base, scale, is_x in ((A, x0, scale_x, True), (B, u0, scale_u, False)):
        for j in range(M.shape[1]):
            h = 1e-5 * scale[j]
            e = np.zeros_like(base)
            e[j] = h
            if is_x:
                fd = (f(base + e, u0) - f(base - e, u0)) / (2 * h)
            else:
                fd = (f(x0, base + e) - f(x0, base - e)) / (2 * h)
            ref = max(np.max(np.abs(M[:, j])), 1e-30)
            worst = max(worst, float(np.max(np.abs(fd - M[:, j])) / ref))
    return worst


SCALE_X = np.r_[1.0, np.ones(6), 10, 10, 1, 0.01, 0.01, 0.01]
SCALE_U = np.r_[0.01, 1.0, 1e4]


def test_jacobians_match_central_differences(config):
    """A = df/dx, B = df/du of the open-loop model at the 16 m/s operating point against central
    differences of the nonlinear model: 1e-6 relative per column (the linearization target).
    Drag off here: at rest ``|v| v`` has a kink that central differences resolve only to O(h)
    (its exact derivative there is 0); the drag-on model is checked at a moving state below."""
    m = fowt_model(config, drag=False)
    s = steady_state(m, 16.0)
    assert _fd_error(m, s.x, s.u, s.p, SCALE_X, SCALE_U) <= 1e-6


def test_jacobians_with_drag_at_a_moving_state(open_model, steady16):
    s = steady16
    x0 = s.x.copy()
    x0[1:7] = [0.8, -0.3, 0.2, 0.01, -0.02, 0.004]
    assert _fd_error(open_model, x0, s.u, s.p, SCALE_X, SCALE_U) <= 1e-6


def test_hydrostatics_do_not_depend_on_yaw(config):
    """Buoyancy plus gravity: the generalized heave, roll and pitch forces are the same at any
    yaw, and their stiffness is symmetric (conservative) at a yawed pose."""
    m = fowt_model(config, aerodynamics=False, drag=False)
    rb = rigid_body_function(m.budget.rigid_body_mass_matrix(), m.added_mass_inf)
    xi, dxi, FF = ca.SX.sym("xi", 6), ca.SX.sym("dxi", 6), ca.SX.sym("F", 6)
    Minv = ca.Function("Minv", [xi], [ca.jacobian(rb(xi, dxi, FF)[0], FF)])
    pose = ca.MX.sym("pose", 6)
    x = ca.vertcat(ca.DM.zeros(7), pose)
    xdot = m.rigid(x, ca.DM([0, 0, 0]), ca.DM.zeros(12), ca.DM.zeros(6), ca.DM.zeros(3))[0]
    from fowtfd.models.fowt import _frames
    G = ca.Function("G", [xi], [_frames(xi)[2]])
    # Minv = d acc / d F = (G^T M6 G + A)^-1 G^T, so this is F (inertial axes); Q = G^T F
    Q = ca.mtimes(G(pose).T, ca.solve(Minv(pose), xdot[1:7]))
    fq = ca.Function("Q", [pose], [Q, -ca.jacobian(Q, pose)])
    forces = []
    for yaw in (0.0, 0.3, -1.0):
        Qv, K = (np.asarray(v) for v in fq([0, 0, 0.5, 0.02, -0.03, yaw]))
        forces.append(Qv.ravel()[2:5])
        # linear hydrostatics with exact gravity: symmetric to first order in the tilt (0.03 rad)
        Kh = K[2:5, 2:5]
        assert np.max(np.abs(Kh - Kh.T)) < 3e-3 * np.max(np.abs(Kh))
        # untilted: symmetric at any yaw (HydroDyn's inertial-axes form is not: it gave a
        # 320 MN m/rad antisymmetric roll-pitch coupling at 2 deg of yaw, and the modes fluttered)
        K0 = np.asarray(fq([0, 0, 0.5, 0.0, 0.0, yaw])[1])[2:5, 2:5]
        assert np.max(np.abs(K0 - K0.T)) < 1e-9 * np.max(np.abs(K0))
    for q in forces[1:]:
        assert np.allclose(q, forces[0], rtol=1e-9, atol=1e-6 * np.max(np.abs(forces[0])))


def test_steady_state_16(config, open_model, steady16):
    """Rotor at its operating point; the platform's mean offset balances thrust with the mooring
    (checked with the mooring system's own evaluation at that pose)."""
    s, op = steady16, operating_point(config, 16.0)
    assert s.x[0] == pytest.approx(op.rotor_speed_rad_s, rel=1e-12)
    assert s.u[0] == pytest.approx(op.blade_pitch_rad, rel=1e-12)
    pose = s.pose()
    moor = MooringSystem(config).evaluate(pose)
    tilt = np.radians(config.rotor.tilt_deg)
    from fowtfd.models.kinematics import rotation_matrix
    R = np.asarray(rotation_matrix(*pose[3:6]))
    thrust = op.thrust_N * (R @ [np.cos(tilt), 0, -np.sin(tilt)])
    assert abs(moor.force_6dof[0] + thrust[0]) < 1e-6 * op.thrust_N
    assert abs(moor.force_6dof[1] + thrust[1]) < 1e-6 * op.thrust_N
    assert 40 < pose[0] < 100                      # the soft mooring: tens of metres downwind
    assert 0 < np.degrees(pose[4]) < 3             # thrust pitches the platform back a little
    assert s.residual < 1e-9


def test_parked_equilibrium_is_near_neutral(config):
    """No wind: the mass budget closes the vertical balance, so the platform floats within 1 mm of
    the neutral waterline; the CoG's small x offset gives the only tilt, which matches the
    linear estimate K^-1 F from the restoring stiffness."""
    m = fowt_model(config, aerodynamics=False)
    s = steady_state(m, None)
    pose = s.pose()
    assert abs(pose[2]) < 1e-3
    assert abs(pose[1]) < 1e-9 and abs(pose[3]) < 1e-9 and abs(pose[5]) < 1e-9
    g = config.environment.gravity_m_s2
    b = m.budget
    from fowtfd.models.platform import platform_report
    K = np.array(platform_report(config)["stiffness_total"])
    F = np.zeros(6)
    F[4] = b.total_mass_kg * g * b.cog_m[0]        # moment of the CoG's x offset about y
    lin = np.linalg.solve(K[np.ix_([0, 2, 4], [0, 2, 4])], F[[0, 2, 4]])
    assert pose[4] == pytest.approx(lin[2], rel=0.02)


def test_drag_strip_convergence(config):
    """Midpoint strips: 8 strips within 1.3 % of 64 on a combined surge/pitch/yaw motion."""
    q, r = ca.SX.sym("q", 6), ca.SX.sym("r", 6)
    vel = np.r_[0.5, 0.2, 0, 0.01, 0.03, 0.005]
    loads = {}
    for n in (8, 64):
        c = dataclasses.replace(config, plant=dataclasses.replace(config.plant,
                                                                  drag_strips_per_column=n))
        loads[n] = np.asarray(ca.Function("d", [q, r], [_drag_load(c, q, r, 0.6)])(
            np.zeros(6), vel)).ravel()
    nz = np.abs(loads[64]) > 0
    assert np.max(np.abs(loads[8][nz] / loads[64][nz] - 1)) < 0.013
    # drag opposes the motion: negative power
    assert loads[8] @ vel < 0
