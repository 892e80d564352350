"""OpenFAST's own linearization of the VolturnUS-S against fowtfd's linear model (issue 27, item 3).

The references are OpenFAST 4.1.2 linearizations of the deck in steady wind and still water,
MBC-transformed and azimuth-averaged (``tests/data/openfast/lin/lin_<wind>[_rigid].h5``, made by
``benchmarks/openfast/linearize_runs.py``; docs/openfast_linearization.md).  No OpenFAST is needed.

* the multi-blade coordinate transform on analytic cases (Bir 2008);
* the references: compact, with their provenance, their stored modes eigenvalues of their A,
  the platform pitch mode near the committed free decay's period;
* fowtfd's linear model of the imported deck against them (the rigid references: like with like,
  fowtfd's turbine is rigid): issue 27's targets (mode frequencies within 3 %, damping ratios
  within 0.02, Bode magnitudes within 2 dB over 0.01-0.5 Hz) asserted where met and strict
  xfails quoting the measured numbers where missed (never a loosened bound).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import h5py
import numpy as np
import pytest
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from fowtfd.linearize.mbc import Triplet, mbc_transform, t1, t2, t3
from fowtfd.studies.openfast_decay import decay_period
from fowtfd.studies.openfast_linear import (
    PATHS,
    PLATFORM,
    TARGETS,
    compare_linearizations,
    load_reference,
    openfast_modes,
)

ROOT = Path(__file__).resolve().parent
LIN = ROOT / "data" / "openfast" / "lin"
FILES = sorted(LIN.glob("lin_*.h5"))
RIGID = [p for p in FILES if p.stem.endswith("_rigid")]
DECK = ROOT / "data" / "iea15mw_v4" / "IEA-15-240-RWT-UMaineSemi" / "IEA-15-240-RWT-UMaineSemi.fst"

#: targets fowtfd misses today against the rigid references (measured; never loosened)
MISSED: dict[str, str] = {}


# ----------------------------------------------------------------------------- MBC, analytic
def _rotating(An, Bn, Cn, Dn, psi, omega, states, inputs, outputs):
    """The rotating-frame model whose MBC is ``(An, Bn, Cn, Dn)``: x = T x_nr, so
    A = (T An + dT/dt) T^-1, B = T Bn Tu^-1, C = Ty Cn T^-1, D = Ty Dn Tu^-1 (the inverse of the
    transform)."""
    n = An.shape[0]
    T, Td = np.eye(n), np.zeros((n, n))
    for pos, vel in states:
        p, v = np.array(pos), np.array(vel)
        T[np.ix_(p, p)] = T[np.ix_(v, v)] = t1(psi)
        T[np.ix_(v, p)] = omega * t2(psi)
        Td[np.ix_(p, p)] = Td[np.ix_(v, v)] = omega * t2(psi)
        Td[np.ix_(v, p)] = omega ** 2 * t3(psi)
    Tu, Ty = np.eye(Bn.shape[1]), np.eye(Cn.shape[0])
    for idx in inputs:
        Tu[np.ix_(idx, idx)] = t1(psi)
    for idx in outputs:
        Ty[np.ix_(idx, idx)] = t1(psi)
    Ti, Tui = np.linalg.inv(T), np.linalg.inv(Tu)
    return (T @ An + Td) @ Ti, T @ Bn @ Tui, Ty @ Cn @ Ti, Ty @ Dn @ Tui


def test_mbc_recovers_a_time_invariant_model_at_every_azimuth():
    """A non-rotating model made periodic by the inverse transform comes back exactly at any
    azimuth (one fixed DOF + one rotating DOF on three blades: 8 states, 4 inputs, 4 outputs)."""
    rng = np.random.default_rng(27)
    An, Bn, Cn = rng.normal(size=(8, 8)), rng.normal(size=(8, 4)), rng.normal(size=(4, 8))
    D = rng.normal(size=(4, 4))
    states = [Triplet((1, 2, 3), (5, 6, 7))]          # fixed DOF: states 0 and 4
    for psi in np.linspace(0.0, 2 * np.pi, 7):
        A, B, C, Dr = _rotating(An, Bn, Cn, D, psi, 0.79, states, [(1, 2, 3)], [(0, 1, 2)])
        a, b, c, d = mbc_transform(A, B, C, Dr, psi, 0.79, states=states, inputs=[(1, 2, 3)],
                                   outputs=[(0, 1, 2)])
        np.testing.assert_allclose(a, An, atol=1e-10)
        np.testing.assert_allclose(b, Bn, atol=1e-10)
        np.testing.assert_allclose(c, Cn, atol=1e-10)
        np.testing.assert_allclose(d, D, atol=1e-10)


def test_mbc_of_isotropic_blades_splits_the_cyclic_modes_by_the_rotor_speed():
    """Three identical uncoupled blade oscillators in the rotating frame (natural frequency w0,
    damping zeta): in multi-blade coordinates the collective mode keeps the blade's eigenvalue and
    the two cyclic modes are shifted by +-i Omega (the forward and backward whirl, Bir 2008 sec. 5)."""
    w0, zeta, omega = 2 * np.pi * 0.6, 0.03, 0.8
    A = np.zeros((6, 6))
    A[0:3, 3:6] = np.eye(3)
    A[3:6, 0:3] = -w0 ** 2 * np.eye(3)
    A[3:6, 3:6] = -2 * zeta * w0 * np.eye(3)
    lam = -zeta * w0 + 1j * w0 * np.sqrt(1 - zeta ** 2)
    by_imag = lambda z: z[np.argsort(z.imag)]
    want = by_imag(np.array([lam, lam.conjugate(), lam + 1j * omega, lam - 1j * omega,
                             lam.conjugate() + 1j * omega, lam.conjugate() - 1j * omega]))
    for psi in (0.0, 1.1, 4.0):
        An, *_ = mbc_transform(A, None, None, None, psi, omega,
                               states=[Triplet((0, 1, 2), (3, 4, 5))])
        np.testing.assert_allclose(by_imag(np.linalg.eigvals(An)), want, atol=1e-10)


# ----------------------------------------------------------------------------- the references
def test_references_are_compact_and_say_where_they_come_from():
    assert FILES, "no committed OpenFAST linearization"
    man = json.loads((LIN / "manifest.json").read_text())
    assert {p.name for p in FILES} == {c["file"] for c in man["cases"].values()}
    assert sum(p.stat().st_size for p in FILES) < 5e6
    for p in FILES:
        with h5py.File(p, "r") as h:
            n = int(h["A"].attrs["shape"][0])
            assert h["B"].shape[0] == h["C"].shape[1] == len(h["state_names"]) == n
            assert h.attrs["openfast_version"] == "OpenFAST v4.1.2"
            assert h.attrs["openfast_commit"].startswith("02847314")
            edits = {(m, k): v for m, k, v in json.loads(h.attrs["deck_edits"])}
            assert edits[("fst", "Linearize")] is True and edits[("SrvD", "PCMode")] == 0
            assert edits[("AD", "UA_Mod")] == 0 and edits[("HD", "RdtnMod")] == 2
            assert len(h["azimuths/azimuth_rad"]) >= 4


def test_mbc_makes_openfasts_rotating_blade_states_time_invariant():
    """On OpenFAST's own .lin files: after the MBC the ElastoDyn block barely changes over the
    azimuths (its spread relative to its mean, written by the reduction; the blade order reversed,
    1-3-2, gives 1.7 on lin20's files), so the transform's convention is OpenFAST's."""
    for p in [q for q in FILES if q not in RIGID]:
        with h5py.File(p, "r") as h:
            assert h.attrs["mbc_azimuth_spread"] < 0.02, p.name


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_stored_modes_are_eigenvalues_of_the_stored_A(path):
    """Each stored mode's eigenvalue is one of A's: inverse iteration shifted 1e-6 off it converges
    back to it (two sparse solves per mode, no decomposition of the 1020-state matrix)."""
    ref = load_reference(path)
    As = sp.csc_matrix(ref.A)
    eye = sp.identity(As.shape[0], format="csc")
    rng = np.random.default_rng(0)
    for m in openfast_modes(ref):
        lam = complex(*m["eigenvalue"])
        lu = splu((As - (lam + 1e-6 * (1 + abs(lam))) * eye).tocsc())
        x = rng.normal(size=As.shape[0]) + 0j
        for _ in range(3):
            x = lu.solve(x)
            x /= np.linalg.norm(x)
        mu = np.vdot(x, As @ x)
        assert abs(mu - lam) < 1e-5 * (1 + abs(lam)), (m["name"], lam, mu)


def _pitch_mode(path):
    return next(m for m in openfast_modes(load_reference(path)) if m["name"] == "pitch")


def test_platform_pitch_period_near_the_free_decay():
    """OpenFAST's linearized platform pitch period in wind against its own still-air free decay
    (tests/data/openfast/dec_pitch.h5: 28.9 s).  Bound 10 %: the rotor's aerodynamic pitch
    stiffness and the mooring's stiffness at the wind's offset change it (measured: see
    docs/openfast_linearization.md); a linearization of another platform would be far outside."""
    with h5py.File(ROOT / "data" / "openfast" / "dec_pitch.h5", "r") as f:
        T_dec, _ = decay_period(f["time"][:], f["channels"]["PtfmPitch"][:].astype(float))
    assert T_dec == pytest.approx(28.9, abs=0.05)
    for p in FILES:
        T = 1 / _pitch_mode(p)["frequency_hz"]
        assert abs(T - T_dec) / T_dec < 0.10, (p.name, T)


def test_flexible_references_carry_the_tower_and_blade_modes():
    for p in [q for q in FILES if q not in RIGID]:
        names = {m["name"]: m for m in openfast_modes(load_reference(p))}
        assert 0.4 < names["tower FA1"]["frequency_hz"] < 0.7
        assert 0.4 < names["tower SS1"]["frequency_hz"] < 0.7
        assert any(n.startswith("flap(") for n in names)
    for p in RIGID:
        assert not any(m["name"].startswith(("tower", "flap", "edge"))
                       for m in openfast_modes(load_reference(p)))


# ----------------------------------------------------------------------------- against fowtfd
@pytest.fixture(scope="module")
def results(iea15_v4_config):
    cfg, ident = iea15_v4_config
    return compare_linearizations(cfg, LIN, ident=ident, files=RIGID)


def test_modes_are_matched_by_shape(results):
    """Every rigid-body and rotor mode of fowtfd finds OpenFAST's of the same DOF (MAC pairing)."""
    for r in results:
        assert {m["mode"] for m in r["modes"]} == set(PLATFORM) | {"rotor"}
        for m in r["modes"]:
            if m["mode"] in ("pitch", "heave", "roll", "rotor"):
                assert m["openfast_name"] == m["mode"], (r["wind_speed_m_s"], m)


def _target(key: str):
    return pytest.param(key, marks=pytest.mark.xfail(strict=True, reason=MISSED[key])) \
        if key in MISSED else key


def _worst(results, mode, field):
    rows = [(r["wind_speed_m_s"], m) for r in results for m in r["modes"] if m["mode"] == mode]
    return max(rows, key=lambda w: abs(w[1][field]))


@pytest.mark.parametrize("mode", [_target(f"frequency_{d}") for d in PLATFORM + ("rotor",)])
def test_mode_frequency_within_3_percent(results, mode):
    u, m = _worst(results, mode.split("_", 1)[1], "frequency_error")
    assert abs(m["frequency_error"]) <= TARGETS["frequency"], (u, m)


@pytest.mark.parametrize("mode", [_target(f"damping_{d}") for d in PLATFORM])
def test_mode_damping_within_0_02(results, mode):
    u, m = _worst(results, mode.split("_", 1)[1], "damping_difference")
    assert abs(m["damping_difference"]) <= TARGETS["damping"], (u, m)


@pytest.mark.parametrize("path", [_target(f"bode_{p}") for p in PATHS])
def test_bode_magnitude_within_2_db(results, path):
    worst = max(results, key=lambda r: r["bode"][path.split("_", 1)[1]]["max_abs_difference_db"])
    b = worst["bode"][path.split("_", 1)[1]]
    assert b["max_abs_difference_db"] <= TARGETS["bode_db"], (worst["wind_speed_m_s"], b)


def test_operating_points_agree(results):
    """Both models at the same rotor speed (OpenFAST open loop at the trimmed pitch: within 1 %)."""
    for r in results:
        assert math.isclose(r["openfast_rotor_speed_rpm"], r["fowtfd_rotor_speed_rpm"],
                            rel_tol=0.01), r["wind_speed_m_s"]
