"""The rotor's tilt moment in a sheared wind (fowtfd.models.rotor.shear) against a direct
evaluation written here: the BEM at every blade of the rotor at 24 azimuths, each blade's axial
load at its own height's power-law wind, the moment about the tilt axis summed and averaged over
the revolution (no first-order expansion), on the VolturnUS-S deck's blade at 16 m/s."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from fowtfd.config import load_config
from fowtfd.errors import ConfigError, InputError
from fowtfd.importers.openfast import deck_blade
from fowtfd.models.fowt import fowt_model
from fowtfd.models.rotor.bem import BEMSettings, bem
from fowtfd.models.rotor.shear import TABLE_ALPHA, shear_moment_table

DECK = (Path(__file__).resolve().parent / "data" / "iea15mw_v4" / "IEA-15-240-RWT-UMaineSemi"
        / "IEA-15-240-RWT-UMaineSemi.fst")
HUB = 150.0        # m: ElastoDyn TowerHt + Twr2Shft + the overhang's rise (reference_runs.py)


@pytest.fixture(scope="module")
def blade():
    return deck_blade(DECK)


def _direct(blade, wind, omega, pitch, alpha, n_psi=24):
    """Average over a revolution of the B blades' tilt moments, each blade's BEM at its own
    azimuth's sheared wind (quasi-steady), trapezoid along the blade as the BEM integrates."""
    _, r, _, ds = blade.geometry()
    total = 0.0
    for psi in np.arange(n_psi) * 2 * math.pi / n_psi:
        for k in range(blade.n_blades):
            a = psi + 2 * math.pi * k / blade.n_blades
            f = ((HUB + r * math.cos(a)) / HUB) ** alpha
            y = bem(blade, wind, omega, pitch, BEMSettings(), wind_factor=f).axial_load_N_m * r
            total += math.cos(a) * float(np.sum(ds * (y[1:] + y[:-1]) / 2))
    return total / n_psi


@pytest.mark.parametrize("tsr,pitch_deg", [(7.5, 10.0), (5.0, 20.0)])
def test_two_azimuth_moment_is_the_revolution_average(blade, tsr, pitch_deg):
    """The table's Gauss-Chebyshev quadrature (two BEM solves) against the 24-azimuth average of
    all three blades: equal within 1 %."""
    R, U = blade.rotor_radius_m, 10.0
    c = shear_moment_table(blade, [tsr], [math.radians(pitch_deg)], hub_height_m=HUB)[0, 0]
    got = c * TABLE_ALPHA * 0.5 * 1.225 * math.pi * R**3 * U**2
    ref = _direct(blade, U, tsr * U / R, math.radians(pitch_deg), TABLE_ALPHA)
    assert ref > 0                                     # the top loaded more: pitches downwind
    assert got == pytest.approx(ref, rel=0.01)


def test_moment_is_linear_in_the_shear(blade):
    """Per unit shear exponent the moment at alpha 0.07 and 0.28 (the direct average) is the
    table's within 3 %: the model scales the table by [inflow] shear_exponent."""
    R, U, tsr, th = blade.rotor_radius_m, 10.0, 7.5, math.radians(10.0)
    c = shear_moment_table(blade, [tsr], [th], hub_height_m=HUB)[0, 0]
    q = 0.5 * 1.225 * math.pi * R**3 * U**2
    for alpha in (0.07, 0.28):
        assert _direct(blade, U, tsr * U / R, th, alpha, n_psi=6) / (q * alpha) == \
            pytest.approx(c, rel=0.03)


def test_hub_below_the_disc_is_an_input_error(blade):
    with pytest.raises(InputError, match="rotor.hub_height_m"):
        shear_moment_table(blade, [7.0], [0.1], hub_height_m=100.0)


def test_the_setting_needs_the_table():
    cfg = load_config()
    cfg = dataclasses.replace(cfg, rotor=dataclasses.replace(cfg.rotor, shear_tilt_moment=True))
    with pytest.raises(ConfigError, match="cmy_shear"):
        fowt_model(cfg)
