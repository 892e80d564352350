"""BEM: the ideal actuator-disc limit, the DTU 10MW at 16 m/s (HAWCStab2), polar blending."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from fowtfd import InputError
from fowtfd.models.rotor import BEMSettings, Blade, PolarSet, bem, dtu10mw_blade


def ideal_blade(tsr, n_blades=3, n=80, alpha_design=math.radians(6)):
    """Drag-free blade twisted and tapered for a = 1/3 everywhere at ``tsr`` (Betz design)."""
    R, Rh = 50.0, 1.0
    s = np.linspace(0, R - Rh, n)
    r = Rh + s
    lam_r = tsr * r / R
    a = 1 / 3
    ap = (-1 + np.sqrt(1 + 4 * a * (1 - a) / lam_r**2)) / 2      # a'(1 + a') lam_r^2 = a (1 - a)
    phi = np.arctan((1 - a) / ((1 + ap) * lam_r))
    cl = 2 * np.pi * alpha_design
    chord = 2 * np.sin(phi) ** 2 * 2 * np.pi * r / (n_blades * cl * np.cos(phi))   # k = 1/2
    alpha = np.linspace(-np.pi, np.pi, 2001)
    tab = np.clip(2 * np.pi * alpha, -3, 3)[None, :].repeat(2, 0)
    polars = PolarSet(t_c=np.array([0.2, 0.3]), alpha_rad=alpha, cl=tab, cd=0 * tab,
                      names=("thin", "thin"))
    return Blade(span_m=s, chord_m=chord, t_c=np.full(n, 0.25), twist_rad=phi - alpha_design,
                 hub_radius_m=Rh, n_blades=n_blades, cone_rad=0.0, tilt_rad=0.0, polars=polars)


@pytest.mark.parametrize("tsr", [8.0, 16.0])
def test_actuator_disc_limit(tsr):
    """No drag, no losses: the design induction a = 1/3 is recovered and Cp -> 16/27 (Betz) from
    below as the tip-speed ratio grows (wake rotation costs O(1/tsr^2))."""
    blade = ideal_blade(tsr)
    U = 10.0
    loads = bem(blade, U, tsr * U / blade.tip_radius_m, 0.0,
                BEMSettings(tip_loss=False, hub_loss=False, drag=False))
    np.testing.assert_allclose(loads.axial_induction, 1 / 3, atol=1e-6)
    betz = 16 / 27
    assert loads.cp < betz
    hub_share = (blade.hub_radius_m / blade.tip_radius_m) ** 2
    assert loads.cp > betz * (1 - hub_share) * (1 - 2.5 / tsr**2)
    assert loads.ct == pytest.approx(8 / 9 * (1 - hub_share), rel=1e-2)   # Ct = 4 a (1 - a)


def test_dtu10mw_at_16_m_s_against_hawcstab2():
    """Bak et al. (2013), HAWCStab2 at 16 m/s: 9.6 rpm, 11.74 deg pitch, 10.60 MW, 832 kN.
    Targets (issue 3): pitch within 1 deg and thrust within 8 % at that aerodynamic power."""
    blade = dtu10mw_blade()
    omega = 9.6 * 2 * np.pi / 60
    pitch = brentq(lambda p: bem(blade, 16.0, omega, p).power_W - 10.60e6,
                   math.radians(5), math.radians(20), xtol=1e-8)
    loads = bem(blade, 16.0, omega, pitch)
    assert abs(math.degrees(pitch) - 11.74) < 1.0
    assert loads.thrust_N == pytest.approx(832e3, rel=0.08)


def test_dtu10mw_peak_power_coefficient():
    """Below rated the DTU 10MW is designed for tip-speed ratio 7.5 at zero pitch (Bak et al.)."""
    blade = dtu10mw_blade()
    R = blade.tip_radius_m * math.cos(blade.cone_rad)
    cps = {lam: bem(blade, 8.0, lam * 8.0 / R, 0.0).cp for lam in (6.5, 7.0, 7.5, 8.0, 8.5)}
    best = max(cps, key=cps.get)
    assert best in (7.0, 7.5, 8.0)
    assert 0.44 < cps[best] < 16 / 27


def test_polar_thickness_blending():
    p = dtu10mw_blade().polars
    cl, cd = p.section_tables([p.t_c[1], 0.5 * (p.t_c[1] + p.t_c[2]), 2.0])
    np.testing.assert_array_equal(cl[0], p.cl[1])
    np.testing.assert_allclose(cl[1], 0.5 * (p.cl[1] + p.cl[2]))
    np.testing.assert_array_equal(cd[2], p.cd[-1])           # beyond the thickest set: the cylinder
    assert p.names[0].startswith("FFA-W3-241") and p.t_c[-1] == 1.0


@pytest.mark.parametrize("kw, name", [({"wind_m_s": -1.0}, "wind_m_s"),
                                      ({"rotor_speed_rad_s": 0.0}, "rotor_speed_rad_s"),
                                      ({"pitch_rad": float("nan")}, "pitch_rad")])
def test_bem_bad_input(kw, name):
    args = {"wind_m_s": 10.0, "rotor_speed_rad_s": 1.0, "pitch_rad": 0.0, **kw}
    with pytest.raises(InputError) as err:
        bem(dtu10mw_blade(), **args)
    assert err.value.parameter == name


def test_malformed_blade_data(tmp_path):
    from fowtfd import ConfigError
    from fowtfd.models.rotor.blade import read_ae, read_pc, read_st

    bad = tmp_path / "bad.dat"
    bad.write_text("1\n1 40\n0.0 5.38\n")
    with pytest.raises(ConfigError, match="bad.dat"):
        read_ae(bad)
    bad.write_text("header\n6\n 1 105 24.1 FFA\n-180 0 0\n")
    with pytest.raises(ConfigError, match="bad.dat"):
        read_pc(bad)
    with pytest.raises(ConfigError, match="no structural set"):
        read_st(bad)
    with pytest.raises(ConfigError, match="not found"):
        read_ae(tmp_path / "missing.dat")


def test_zero_prebend_is_the_straight_blade_bit_for_bit():
    """The DTU 10MW has no prebend in fowtfd: a zero prebend column gives the same bits as none."""
    import dataclasses
    blade = dtu10mw_blade()
    zero = dataclasses.replace(blade, prebend_m=np.zeros(len(blade.span_m)))
    assert zero.rotor_radius_m == blade.rotor_radius_m == blade.tip_radius_m * math.cos(
        blade.cone_rad)
    for args in [(10.0, 0.9, 0.0), (25.0, 1.0, 0.4)]:
        a, b = bem(blade, *args), bem(zero, *args)
        assert (a.thrust_N, a.torque_Nm) == (b.thrust_N, b.torque_Nm)
        np.testing.assert_array_equal(a.axial_induction, b.axial_induction)


def test_linear_prebend_is_a_larger_cone():
    """A blade rooted at the apex with prebend ``s tan(d)`` at cone ``c`` is the straight blade of
    length ``s / cos(d)`` at cone ``c + d``: same local cone, distance to the shaft and arc length,
    hence the same loads (the hub loss off: its root radius is then zero)."""
    import dataclasses
    dtu = dtu10mw_blade()
    s, c, d = dtu.span_m[1:], dtu.cone_rad, math.radians(5.0)
    bent = dataclasses.replace(dtu, span_m=s, chord_m=dtu.chord_m[1:], t_c=dtu.t_c[1:],
                               twist_rad=dtu.twist_rad[1:], hub_radius_m=0.0,
                               prebend_m=s * math.tan(d))
    straight = dataclasses.replace(bent, span_m=s / math.cos(d), cone_rad=c + d, prebend_m=None)
    assert bent.rotor_radius_m == pytest.approx(straight.rotor_radius_m, rel=1e-13)
    st = BEMSettings(hub_loss=False)
    for U, om in [(8.0, 0.75), (16.0, 1.0)]:
        a, b = bem(bent, U, om, 0.05, st), bem(straight, U, om, 0.05, st)
        assert a.thrust_N == pytest.approx(b.thrust_N, rel=1e-9)
        assert a.torque_Nm == pytest.approx(b.torque_Nm, rel=1e-9)
    # and the prebend matters: 5 deg more cone is cos^2-ish less thrust than the unbent blade
    flat = bem(dataclasses.replace(bent, prebend_m=None), 16.0, 1.0, 0.05, st)
    assert bem(bent, 16.0, 1.0, 0.05, st).thrust_N < 0.995 * flat.thrust_N


def test_wind_factor_checked():
    blade = dtu10mw_blade()
    with pytest.raises(InputError, match="wind_factor"):
        bem(blade, 10.0, 0.9, 0.0, wind_factor=np.ones(3))
    n = len(blade.span_m)
    assert bem(blade, 10.0, 0.9, 0.0, wind_factor=np.ones(n)).thrust_N == bem(
        blade, 10.0, 0.9, 0.0).thrust_N
