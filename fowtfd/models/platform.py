r"""The platform's mass model and the hydrostatic-plus-gravity restoring of the whole FOWT.

Mass budget (``[platform]`` in the configuration; the paper gives geometry and displacement only,
and no public TripleSpar mass data was found), item by item, each a point mass with its own
inertia about its centre of gravity, in the platform frame (SWL origin, x downwind, z up):

* rotor: three blades (mass integrated from ``DTU_10MW_RWT_Blade_st.dat``) and the hub, at the
  rotor centre (with ``rotor_cog_with_cone``, as an imported deck has it: upwind of it by the
  coned blades' centre of mass, ElastoDyn's straight blades on the precone); about the shaft the blades' inertia ``J_blades`` (drivetrain module), about the two
  transverse axes ``J_blades / 2`` (a rotor of three or more blades is an axisymmetric inertia);
* nacelle: mass, CoG and inertias of the DTU 10MW HAWC2 model's tower-top concentrated mass;
* tower: the DTU 10MW land tower from ``tower_base_height_m`` (25 m) up to its top (115.63 m),
  mass per length from ``DTU_10MW_RWT_Tower_st.dat`` (the bottom 25 m, the heaviest, are dropped:
  the hub stays at 119 m); a slender beam about its CoG;
* columns: reinforced-concrete shells of wall ``t`` from the keel (-56 m) to +10 m, bottom slab and
  top cap; thin-walled cylinder and disk inertias;
* deck: the steel transition from the column tops to the tower base, a point mass;
* ballast: the mass that closes the vertical balance at the neutral pose,
  ``m_total g = rho g V - F_z,mooring``, placed on the bottom slabs of the three columns as solid
  cylinders of the ballast's density.

The restoring of the whole system (as HydroDyn and ElastoDyn apply it): buoyancy linear about the
mean waterline, ``F_b = rho g V e_z - C_hst xi`` with ``C_hst`` the buoyancy-only stiffness of the
hydrodynamic database (waterplane and centre-of-buoyancy terms), plus the exact Jacobian of the
gravity load of the whole mass, ``K_grav = -d/dxi [m g; (R r_G) x m g]``; ``K_grav[3,3] =
K_grav[4,4] = -m g z_G`` at the neutral pose.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..config import Config
from ..errors import InputError
from .hydro.database import database_for
from .kinematics import rotation_matrix
from .mooring import MooringSystem
from .rotor.blade import data_dir, read_st
from .rotor.drivetrain import drivetrain, mass_distribution

__all__ = ["MassItem", "MassBudget", "mass_budget", "gravity_load", "buoyancy_load",
           "gravity_stiffness", "tower_mass_per_length",
           "restoring_stiffness", "natural_periods", "natural_periods_with_added_mass",
           "platform_report"]


@dataclass(frozen=True)
class MassItem:
    name: str
    mass_kg: float
    cog_m: np.ndarray                     # (3,) platform frame
    inertia_kg_m2: np.ndarray             # (3, 3) about the item's own CoG

    def to_dict(self) -> dict:
        return {"name": self.name, "mass_kg": self.mass_kg, "cog_m": self.cog_m.tolist(),
                "inertia_diag_kg_m2": np.diag(self.inertia_kg_m2).tolist()}


@dataclass(frozen=True)
class MassBudget:
    items: tuple[MassItem, ...]
    mooring_vertical_force_N: float
    ballast_fill_height_m: float
    details: dict = field(default_factory=dict)

    @property
    def total_mass_kg(self) -> float:
        return float(sum(i.mass_kg for i in self.items))

    @property
    def cog_m(self) -> np.ndarray:
        return sum(i.mass_kg * i.cog_m for i in self.items) / self.total_mass_kg

    def inertia_about(self, point=(0.0, 0.0, 0.0)) -> np.ndarray:
        """3x3 inertia tensor of the whole mass about ``point`` (parallel-axis theorem)."""
        p = np.asarray(point, float)
        total = np.zeros((3, 3))
        for it in self.items:
            d = it.cog_m - p
            total += it.inertia_kg_m2 + it.mass_kg * (d @ d * np.eye(3) - np.outer(d, d))
        return total

    def rigid_body_mass_matrix(self) -> np.ndarray:
        """6x6 mass matrix about the reference point (SWL, centre line), DOFs surge..yaw."""
        m, r = self.total_mass_kg, self.cog_m
        S = np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])
        M = np.zeros((6, 6))
        M[:3, :3] = m * np.eye(3)
        M[:3, 3:] = -m * S
        M[3:, :3] = m * S
        M[3:, 3:] = self.inertia_about()
        return M

    def to_dict(self) -> dict:
        return {"total_mass_kg": self.total_mass_kg, "cog_m": self.cog_m.tolist(),
                "inertia_about_reference_kg_m2": self.inertia_about().tolist(),
                "mooring_vertical_force_N": self.mooring_vertical_force_N,
                "ballast_fill_height_m": self.ballast_fill_height_m,
                "items": [i.to_dict() for i in self.items], **self.details}


def _cylinder_shell(m, R, L):
    """Thin-walled cylinder (axis z) about its CoG."""
    ixx = m * (R**2 / 2 + L**2 / 12)
    return np.diag([ixx, ixx, m * R**2])


def _solid_cylinder(m, R, L):
    ixx = m * (3 * R**2 + L**2) / 12
    return np.diag([ixx, ixx, m * R**2 / 2])


def tower_mass_per_length(config: Config) -> tuple[np.ndarray, np.ndarray]:
    """The tower's stations [m above SWL] and mass per length [kg/m]: ``[platform]
    tower_mass_file``, else the DTU 10MW land tower's st file."""
    p = config.platform
    if p.tower_mass_file:
        return mass_distribution(p.tower_mass_file, "tower")
    st = read_st(data_dir() / "DTU_10MW_RWT_Tower_st.dat")
    return st[:, 0], st[:, 1]


def _tower(config: Config) -> MassItem:
    p = config.platform
    z_land, m_land = tower_mass_per_length(config)
    # the floating tower is the land tower's part above tower_base_height_m, heights unchanged
    # the st file has duplicated stations at wall-thickness steps: the trapezoid rule over the
    # stations as listed integrates the step exactly
    above = z_land >= p.tower_base_height_m
    zz = np.concatenate([[p.tower_base_height_m], z_land[above]])
    mm = np.concatenate([[np.interp(p.tower_base_height_m, z_land, m_land)], m_land[above]])
    mass = float(np.trapezoid(mm, zz))
    zc = float(np.trapezoid(mm * zz, zz) / mass)
    ixx = float(np.trapezoid(mm * (zz - zc) ** 2, zz))
    return MassItem("tower", mass, np.array([0.0, 0.0, zc]), np.diag([ixx, ixx, 0.0]))


def mass_budget(config: Config, mooring_vertical_force_N: float | None = None) -> MassBudget:
    """The budget of the module docstring; the ballast closes the vertical balance."""
    p, rot, env = config.platform, config.rotor, config.environment
    if mooring_vertical_force_N is None:
        mooring_vertical_force_N = -float(MooringSystem(config).evaluate().force_6dof[2])
    dt = drivetrain(config)
    hub = np.array(rot.hub_position_body_m())
    j_blades = rot.n_blades * dt.blade_inertia_kg_m2
    m_rotor = rot.n_blades * dt.blade_mass_kg + p.hub_mass_kg
    if p.rotor_cog_with_cone:       # the coned blades' mass upwind of the rotor centre
        tilt = math.radians(rot.tilt_deg)
        hub = hub + (rot.n_blades * dt.blade_mass_kg * dt.blade_cog_upwind_m / m_rotor
                     * np.array([-math.cos(tilt), 0.0, math.sin(tilt)]))
    rotor = MassItem("rotor (blades + hub)", m_rotor, hub,
                     np.diag([dt.rotor_inertia_kg_m2, j_blades / 2, j_blades / 2]))
    nacelle = MassItem("nacelle", p.nacelle_mass_kg,
                       np.array([p.nacelle_cog_downwind_m, 0.0,
                                 p.tower_top_height_m + p.nacelle_cog_above_tower_top_m]),
                       np.diag(p.nacelle_inertia_kg_m2))
    tower = _tower(config)
    if p.mass_model == "rigid":
        return _rigid_budget(config, [rotor, nacelle, tower], mooring_vertical_force_N)
    R, t, T = p.column_radius_m, p.column_wall_thickness_m, p.draft_m
    H = T + p.column_height_above_swl_m
    ri = R - t
    rc = p.concrete_density_kg_m3
    m_shell = rc * math.pi * (R**2 - ri**2) * H
    m_slab = rc * math.pi * ri**2 * p.column_bottom_slab_m
    m_cap = rc * math.pi * ri**2 * p.column_top_cap_m
    headings = config.mooring.headings_rad()
    centres = [np.array([p.column_distance_m * math.cos(h), p.column_distance_m * math.sin(h), 0.0])
               for h in headings]
    items = [rotor, nacelle, tower,
             MassItem("deck / transition piece", p.deck_mass_kg,
                      np.array([0.0, 0.0, p.deck_cog_height_m]), np.zeros((3, 3)))]
    for k, c in enumerate(centres):
        items.append(MassItem(f"column {k + 1} shell", m_shell, c + [0, 0, -T + H / 2],
                              _cylinder_shell(m_shell, R - t / 2, H)))
        items.append(MassItem(f"column {k + 1} slab and cap", m_slab + m_cap,
                              c + [0, 0, (m_slab * (-T + p.column_bottom_slab_m / 2) + m_cap
                                          * (p.column_height_above_swl_m - p.column_top_cap_m / 2))
                                   / (m_slab + m_cap)], np.zeros((3, 3))))
    total = env.water_density_kg_m3 * p.displacement_m3 - mooring_vertical_force_N / env.gravity_m_s2
    structure = sum(i.mass_kg for i in items)
    ballast = total - structure
    if ballast <= 0:
        raise InputError("platform (mass budget)", round(structure),
                         f"a structure lighter than the {total:.6g} kg the buoyancy carries",
                         "no ballast would be left; reduce masses or increase displacement")
    fill = ballast / len(centres) / (p.ballast_density_kg_m3 * math.pi * ri**2)
    if fill > H - p.column_bottom_slab_m - p.column_top_cap_m:
        raise InputError("platform.ballast_density_kg_m3", p.ballast_density_kg_m3,
                         f"a density whose ballast ({ballast:.4g} kg) fits in the columns",
                         f"it would fill {fill:.1f} m")
    z_b = -T + p.column_bottom_slab_m + fill / 2
    for k, c in enumerate(centres):
        m_b = ballast / len(centres)
        items.append(MassItem(f"column {k + 1} ballast", m_b, c + [0, 0, z_b],
                              _solid_cylinder(m_b, ri, fill)))
    return MassBudget(items=tuple(items), mooring_vertical_force_N=mooring_vertical_force_N,
                      ballast_fill_height_m=fill,
                      details={"ballast_mass_kg": ballast, "structure_mass_kg": structure,
                               "turbine_mass_kg": rotor.mass_kg + nacelle.mass_kg + tower.mass_kg,
                               "hull_mass_kg": 3 * (m_shell + m_slab + m_cap)})


def _rigid_budget(config: Config, turbine: list, mooring_vertical_force_N: float) -> MassBudget:
    """``mass_model = "rigid"`` (an imported deck): the turbine items plus the platform as one
    rigid mass (ElastoDyn's PtfmMass, CoG and inertias about it) and the yaw bearing at the tower
    top.  Nothing closes the vertical balance: a residual moves the mean heave, as in OpenFAST."""
    p = config.platform
    items = list(turbine)
    items.append(MassItem("platform", p.platform_mass_kg, np.array(p.platform_cog_m, float),
                          np.diag(p.platform_inertia_kg_m2)))
    if p.yaw_bearing_mass_kg > 0:
        items.append(MassItem("yaw bearing", p.yaw_bearing_mass_kg,
                              np.array([0.0, 0.0, p.tower_top_height_m]), np.zeros((3, 3))))
    return MassBudget(items=tuple(items), mooring_vertical_force_N=mooring_vertical_force_N,
                      ballast_fill_height_m=0.0,
                      details={"turbine_mass_kg": sum(i.mass_kg for i in turbine),
                               "mass_model": "rigid"})


def additional_loads(config: Config, pose, rate):
    """HydroDyn's additional preload, linear stiffness, linear and quadratic damping
    (``AddF0 - AddCLin q - AddBLin q' - AddBQuad |q'| q'``, DOF coordinates), or ``None`` when the
    configuration has none (the default)."""
    p = config.platform
    if not (p.additional_preload or p.additional_stiffness or p.additional_linear_damping
            or p.additional_quadratic_damping):
        return None
    out = ca.DM(p.additional_preload) if p.additional_preload else ca.DM.zeros(6)
    if p.additional_stiffness:
        out = out - ca.mtimes(ca.DM(p.additional_stiffness), pose)
    if p.additional_linear_damping:
        out = out - ca.mtimes(ca.DM(p.additional_linear_damping), rate)
    if p.additional_quadratic_damping:
        out = out - ca.mtimes(ca.DM(p.additional_quadratic_damping), ca.fabs(rate) * rate)
    return out


def gravity_load(budget: MassBudget, g: float, pose):
    """6-DOF gravity load on the whole FOWT about the reference point for ``pose`` (CasADi)."""
    m = budget.total_mass_kg
    R = rotation_matrix(pose[3], pose[4], pose[5])
    r = ca.mtimes(R, ca.DM(budget.cog_m))
    f = ca.DM([0.0, 0.0, -m * g])
    return ca.vertcat(f, ca.cross(r, f))


def buoyancy_load(db, pose):
    """Hydrostatic load, linear as HydroDyn applies it, but about the platform's own yaw.

    The buoyancy of the neutral pose (force ``rho g V`` up at the centre of buoyancy) minus the
    linear restoring ``C_hst xi'``, where ``xi' = [0, 0, heave, roll, pitch, 0]`` are the heave and
    tilt in the yawed frame (the Tait-Bryan roll and pitch are exactly that) and the load is rotated
    by the yaw into inertial axes.  Buoyancy does not depend on where the platform points: applying
    ``C_hst xi`` in inertial axes (HydroDyn's form) at a mean yaw ``psi`` adds an antisymmetric
    roll-pitch stiffness ``~ m g z_G psi`` against the exactly rotated gravity (320 MN m/rad at the
    TripleSpar's 2 deg mean yaw at 16 m/s), a circulatory load that made the near-equal roll and
    pitch modes flutter.  At zero yaw the two forms are identical."""
    f0 = db.rho * db.g * db.displaced_volume_m3
    xb, yb, _ = db.center_of_buoyancy
    local = ca.vertcat(0.0, 0.0, pose[2], pose[3], pose[4], 0.0)
    load = ca.DM([0.0, 0.0, f0, f0 * yb, -f0 * xb, 0.0]) - ca.mtimes(ca.DM(db.hydrostatic_stiffness),
                                                                    local)
    c, s = ca.cos(pose[5]), ca.sin(pose[5])
    Rz = ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))
    return ca.vertcat(ca.mtimes(Rz, load[0:3]), ca.mtimes(Rz, load[3:6]))


def gravity_stiffness(budget: MassBudget, g: float, pose=None) -> np.ndarray:
    """``-d(gravity_load)/d(pose)`` (exact, CasADi) at ``pose`` (default neutral)."""
    x = ca.MX.sym("pose", 6)
    J = ca.Function("Kg", [x], [-ca.jacobian(gravity_load(budget, g, x), x)])
    return np.asarray(J(np.zeros(6) if pose is None else pose))


def restoring_stiffness(budget: MassBudget, hydrostatic_stiffness: np.ndarray, g: float,
                        mooring_stiffness: np.ndarray | None = None) -> np.ndarray:
    """Total restoring stiffness: buoyancy (database) + gravity (+ mooring, if given)."""
    K = np.asarray(hydrostatic_stiffness) + gravity_stiffness(budget, g)
    return K if mooring_stiffness is None else K + mooring_stiffness


def natural_periods(M: np.ndarray, K: np.ndarray) -> dict:
    """Undamped natural periods [s] of ``(M, K)`` (6x6), each named after its dominant DOF."""
    w2, vecs = np.linalg.eig(np.linalg.solve(M, K))
    names = ("surge", "sway", "heave", "roll", "pitch", "yaw")
    out = {}
    for k in np.argsort(w2.real):
        v = np.abs(vecs[:, k].real) * np.sqrt(np.abs(np.diag(M)))   # energy-weighted dominance
        name = names[int(np.argmax(v))]
        period = 2 * math.pi / math.sqrt(w2[k].real) if w2[k].real > 0 else float("inf")
        out.setdefault(name, period)
    return out


def natural_periods_with_added_mass(M_rb: np.ndarray, K: np.ndarray, db, n_iter: int = 50) -> dict:
    """Natural periods [s] with the added mass at each mode's own frequency.

    For each DOF the mode it dominates is followed by fixed-point iteration
    ``omega -> eig((M_rb + A(omega)), K)``, ``A`` interpolated linearly in the database
    (``A_inf`` above its last frequency, its first frequency's value below)."""
    names = ("surge", "sway", "heave", "roll", "pitch", "yaw")

    def added_mass(w):
        if w >= db.omega[-1]:
            return db.added_mass_inf
        if w <= db.omega[0]:
            return db.added_mass[0]
        k = int(np.searchsorted(db.omega, w))
        f = (w - db.omega[k - 1]) / (db.omega[k] - db.omega[k - 1])
        return (1 - f) * db.added_mass[k - 1] + f * db.added_mass[k]

    out = {}
    for dof, name in enumerate(names):
        w = 0.3
        period = float("inf")
        for _ in range(n_iter):
            M = M_rb + added_mass(w)
            w2, vecs = np.linalg.eig(np.linalg.solve(M, K))
            dominance = np.abs(vecs.real) * np.sqrt(np.abs(np.diag(M)))[:, None]
            k = int(np.argmax(dominance[dof] / dominance.sum(axis=0)))
            if w2[k].real <= 0:
                break
            w_new = math.sqrt(w2[k].real)
            period = 2 * math.pi / w_new
            if abs(w_new - w) < 1e-10:
                break
            w = w_new
        out[name] = period
    return out


def platform_report(config: Config, db=None) -> dict:
    """Mass budget, restoring stiffness (buoyancy, gravity, mooring) and natural periods."""
    db = db if db is not None else database_for(config)
    moor = MooringSystem(config).evaluate()
    budget = mass_budget(config, -float(moor.force_6dof[2]))
    g = config.environment.gravity_m_s2
    K_grav = gravity_stiffness(budget, g)
    K = db.hydrostatic_stiffness + K_grav + moor.stiffness_6x6
    if config.platform.additional_stiffness:
        K = K + np.array(config.platform.additional_stiffness)
    M = budget.rigid_body_mass_matrix()
    rho = config.environment.water_density_kg_m3
    buoyancy = rho * g * config.platform.displacement_m3
    weight = budget.total_mass_kg * g
    return {"mass_budget": budget.to_dict(),
            "vertical_balance_N": {"buoyancy": buoyancy, "weight": weight,
                                   "mooring_down": budget.mooring_vertical_force_N,
                                   "residual": buoyancy - weight - budget.mooring_vertical_force_N},
            "metacentric_height_m": float((db.hydrostatic_stiffness[4, 4] + K_grav[4, 4])
                                          / weight),
            "stiffness_hydrostatic": db.hydrostatic_stiffness.tolist(),
            "stiffness_gravity": K_grav.tolist(), "stiffness_mooring": moor.stiffness_6x6.tolist(),
            "stiffness_total": K.tolist(), "rigid_body_mass_matrix": M.tolist(),
            "natural_periods_s": natural_periods_with_added_mass(M, K, db),
            "natural_periods_with_A_inf_s": natural_periods(M + db.added_mass_inf, K)}
