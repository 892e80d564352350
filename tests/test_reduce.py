"""Balanced truncation of the whole linear model (fowtfd.linearize.reduce) for a smaller observer."""

import numpy as np
import pytest

from fowtfd.config import load_config
from fowtfd.errors import ConfigError, InputError
from fowtfd.linearize import linearize, reduce_model
from fowtfd.linearize.reduce import observer_model
from fowtfd.linearize.noise import DEFAULT_TUNING
from fowtfd.observer import design_observer


@pytest.fixture(scope="module")
def lin16(config):
    return linearize(config, 16.0)


def _frf(A, B, C, w):
    n = A.shape[0]
    return np.array([C @ np.linalg.solve(1j * x * np.eye(n) - A, B) for x in w])


def test_truncation_keeps_the_response_and_the_unstable_modes(lin16):
    """At 45 states the response from wind and previewed wave to rotor speed, surge and pitch is
    within 3 % of the full model's at every frequency of 0.3-1.5 rad/s (measured 1.5 %; at 40
    states 5.8 %, so the check can fail); the slightly unstable yaw modes are kept exactly; and
    the scaled error obeys balanced truncation's bound, twice the sum of the discarded Hankel
    singular values (Glover 1984), on a grid over 0.001-10 rad/s."""
    red = reduce_model(lin16, 45)
    assert red.n_states == 45 and red.noise_input.shape == (45, 7)
    w = np.linspace(0.3, 1.5, 61)
    H, Hr = _frf(lin16.A, lin16.B[:, [1, 3]], lin16.C, w), _frf(red.A, red.B[:, [1, 3]], red.C, w)
    assert (np.abs(Hr - H) / np.abs(H)).max() < 0.03
    lam = np.linalg.eigvals(lin16.A)
    unstable = np.sort_complex(lam[lam.real >= -1e-9])
    assert len(unstable) == red.meta["unstable_states_kept"] >= 1
    lam_r = np.linalg.eigvals(red.A)
    np.testing.assert_allclose(np.sort_complex(lam_r[lam_r.real >= -1e-9]), unstable, atol=1e-10)
    # the bound, on the scaled system the truncation balanced: outputs / sensor std, every
    # column of [B, E diag(acc)] normalised as reduce_model normalises it: test it per column
    sy = DEFAULT_TUNING.measurement_std(lin16.output_names)
    g = np.geomspace(1e-3, 10.0, 300)
    bound = red.meta["discarded_hsv_bound"]
    for j in (1, 3):
        e = (_frf(lin16.A, lin16.B[:, [j]], lin16.C, g) - _frf(red.A, red.B[:, [j]], red.C, g))
        h2 = red.meta["column_gains"][j]
        assert (np.abs(e[:, :, 0]) / sy).max() / h2 <= bound * (1 + 1e-6)


def test_reduced_observer_and_configuration(lin16, tmp_path):
    """The observer of the truncated model is stable; the full order returns the model itself;
    bad orders are rejected by name, in code and in a configuration file."""
    obs = design_observer(reduce_model(lin16, 45))
    assert obs.n == 45 and obs.spectral_radius < 1
    assert reduce_model(lin16, lin16.n_states) is lin16
    cfg = load_config()
    assert cfg.observer.states == 45 and observer_model(lin16, cfg).n_states == 45
    for bad in (0, lin16.n_states + 1, 2.5):
        with pytest.raises(InputError, match="observer states"):
            reduce_model(lin16, bad)
    f = tmp_path / "c.toml"
    f.write_text("[observer]\nstates = -3\n")
    with pytest.raises(ConfigError, match="observer.states"):
        load_config(f)
    f.write_text("[observer]\nstates = 0\n")
    assert observer_model(lin16, load_config(f)) is lin16
