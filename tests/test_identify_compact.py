"""The compact identification: common-pole fits and their balanced truncation recover the minimal
order of known systems; on the IEA 15 MW deck (tests/data/iea15mw) it beats OpenFAST's own
state-space files (.ss 60 states, .ssexctn 38 states at 12 s) with fewer states."""

from pathlib import Path

import numpy as np
import pytest

from fowtfd import InputError
from fowtfd.errors import ConfigError
from fowtfd.identify import identify
from fowtfd.identify.compact import fit_excitation_compact, fit_radiation_compact
from fowtfd.identify.radiation import retardation_frf
from fowtfd.identify.vectfit import RationalModel, r2_complex, vector_fit_common
from fowtfd.models.hydro import HydroDatabase

BASE = (Path(__file__).parent / "data" / "iea15mw" / "OpenFAST" / "IEA-15-240-RWT-UMaineSemi"
        / "HydroData" / "IEA-15-240-RWT-UMaineSemi")


def kernel(a, b, c):
    """``c s / (s^2 + a s + b)``: positive real (Re = c a w^2 / |b - w^2 + j a w|^2), K(0) = 0,
    relative degree one: a radiation kernel of two states."""
    return lambda s: c * s / (s * s + a * s + b)


def synthetic(n=120, advance=5.0):
    """Surge-pitch block ``k1 v1 v1^T + k2 v2 v2^T`` (passive, minimal order 4 though each entry
    has 4 poles and the common-pole block 8 states), heave and yaw one 2-state kernel each; the
    excitation a known order-6 system advanced by ``advance`` seconds in surge, heave, pitch."""
    w = np.linspace(0.02, 3.0, n)
    s = 1j * w
    k1, k2 = kernel(0.3, 0.36, 1e5)(s), kernel(0.8, 1.44, 4e5)(s)
    v1, v2 = np.array([1.0, -20.0]), np.array([1.0, 35.0])
    K = np.zeros((n, 6, 6), complex)
    blk = k1[:, None, None] * np.outer(v1, v1) + k2[:, None, None] * np.outer(v2, v2)
    K[np.ix_(range(n), [0, 4], [0, 4])] = blk
    K[np.ix_(range(n), [1, 3], [1, 3])] = blk * np.array([[1, -1], [-1, 1]])
    K[:, 2, 2] = kernel(0.5, 0.25, 3e5)(s)
    K[:, 5, 5] = kernel(0.4, 0.64, 2e8)(s)
    A_inf = np.diag([1e6, 1e6, 1e6, 1e9, 1e9, 1e9])
    den = np.polyval(np.polymul(np.polymul([1, 0.3, 0.25], [1, 0.8, 1.2]), [1, 0.5, 0.3]), s)
    X = np.zeros((n, 6), complex)
    X[:, 0], X[:, 2], X[:, 4] = 1e6 * s / den, 3e5 / den, -2e7 * s / den
    X = X * np.exp(advance * s)[:, None]
    return HydroDatabase(omega=w, added_mass=A_inf[None] + K.imag / w[:, None, None],
                         radiation_damping=K.real, added_mass_inf=A_inf, excitation=X,
                         hydrostatic_stiffness=np.eye(6), rho=1025.0, g=9.80665,
                         water_depth=np.inf)


def test_common_pole_fit_recovers_shared_poles():
    poles = np.array([-0.1 + 0.8j, -0.1 - 0.8j, -0.3 + 1.5j, -0.3 - 1.5j, -0.5])
    w = np.linspace(0.02, 3, 150)
    cols = [RationalModel(poles, np.array([2 + 1j, 2 - 1j, -1 + 0.5j, -1 - 0.5j, 0.7])),
            RationalModel(poles, np.array([-3e4j, 3e4j, 1e4, 1e4, 0.0]))]
    H = np.column_stack([m(1j * w) for m in cols])
    fits = vector_fit_common(w, H, 5)
    for f, h in zip(fits, H.T):
        np.testing.assert_allclose(np.sort_complex(f.poles), np.sort_complex(poles), atol=1e-8)
        assert r2_complex(h, f(1j * w)) > 1 - 1e-12
    # four shared poles cannot hold both columns: the fit says so
    assert min(r2_complex(h, f(1j * w)) for f, h in
               zip(vector_fit_common(w, H, 3), H.T)) < 0.999


def test_compact_radiation_finds_the_minimal_order():
    db = synthetic()
    K = retardation_frf(db)
    model = fit_radiation_compact(db, target_r2=0.9999)
    # each entry of the surge-pitch block needs 4 common poles (8 states realized per input
    # copy); the block's minimal order is 4: 4 + 4 (sway-roll) + 2 + 2
    assert model.fitted_states == 8 + 8 + 2 + 2
    assert model.states == 12
    assert model.stable and model.passive
    assert set(model.pair_r2) == {(0, 0), (4, 4), (0, 4), (4, 0), (1, 1), (3, 3), (1, 3),
                                  (3, 1), (2, 2), (5, 5)}
    assert all(v > 0.9999 for v in model.pair_r2.values())
    H = model.frequency_response(db.omega)
    np.testing.assert_allclose(H[:, 0, 4], K[:, 0, 4], atol=1e-3 * np.abs(K[:, 0, 4]).max())
    assert np.abs(model.C @ np.linalg.solve(model.A, model.B)).max() < 1e-9 * np.abs(K).max()


def test_compact_excitation_finds_the_advance_and_the_order():
    db = synthetic()
    exc = fit_excitation_compact(db, target_r2=0.9999, max_order=10)
    assert exc.delay_s == 5.0                       # the advance, on the 1 s grid
    assert exc.states == 3 * 6                      # the true order of each DOF
    X, H = db.excitation, exc.frequency_response(db.omega)
    for d in (0, 2, 4):
        assert exc.fit_r2[d + 1] == pytest.approx(r2_complex(X[:, d], H[:, d]))
        assert exc.fit_r2[d + 1] > 0.9999
    assert np.all(np.linalg.eigvals(exc.A).real < 0)
    # a delay too short for the advance costs fit or states
    short = fit_excitation_compact(db, target_r2=0.9999, delay_s=2.0, max_order=10)
    assert short.states > exc.states or min(short.fit_r2.values()) < 0.9999


def test_identify_method_and_bad_input():
    db = synthetic()
    ident = identify(db, method="compact")
    assert ident.method == "compact" and ident.summary()["method"] == "compact"
    assert ident.targets == (0.985, 0.95)
    with pytest.raises(ConfigError, match="compact"):
        identify(db, method="smallest")
    with pytest.raises(InputError, match="delay_s"):
        fit_excitation_compact(db, delay_s=-1.0)
    with pytest.raises(InputError, match="target_r2"):
        fit_radiation_compact(db, target_r2=1.5)


def _deck():
    from fowtfd.importers.openfast_ss import read_ss_excitation, read_ss_radiation
    from fowtfd.models.hydro.wamit import read_wamit
    db = read_wamit(BASE, rho=1025.0, g=9.81, water_depth=200.0)     # the deck's HydroDyn
    return db, read_ss_radiation(BASE.with_suffix(".ss")), read_ss_excitation(
        BASE.with_suffix(".ssexctn"))


def test_deck_excitation_beats_the_ssexctn_at_its_own_delay():
    """At the .ssexctn's 12 s (equal terms: the same preview), fewer states than its 38 and a
    better R^2 on each DOF (the .ssexctn follows -X in surge and pitch, the x-mirrored heading)."""
    db, _, of = _deck()
    exc = fit_excitation_compact(db, target_r2=0.95, delay_s=of.time_offset_s)
    X = db.excitation
    ours = exc.frequency_response(db.omega)
    theirs = of.frequency_response(db.omega)[:, :, 0] * np.array([-1, 1, 1, 1, -1, 1])
    assert exc.states < of.states == 38
    for d in (0, 2, 4):
        assert r2_complex(X[:, d], ours[:, d]) > r2_complex(X[:, d], theirs[:, d]) + 0.05


@pytest.mark.slow
def test_deck_radiation_beats_the_ss_with_fewer_states():
    """~2 min: the compact radiation model of the deck's WAMIT data has fewer states than the
    .ss's 60, is passive, and fits every significant pair better (R^2 against the same K with
    the WAMIT file's A_inf; the .ss output is -mu)."""
    db, of, _ = _deck()
    model = fit_radiation_compact(db, target_r2=0.985)
    K = retardation_frf(db)
    ours, theirs = model.frequency_response(db.omega), -of.frequency_response(db.omega)
    assert model.states < of.states == 60
    assert model.passive and model.stable
    for (i, j) in model.pair_r2:
        assert r2_complex(K[:, i, j], ours[:, i, j]) > r2_complex(K[:, i, j], theirs[:, i, j])
