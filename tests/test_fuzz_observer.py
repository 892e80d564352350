"""The generated observer step fuzzed under ASan + UBSan (issue 20 item 5, the fast version;
benchmarks/fuzz_observer.py is the long one) and its header compiled as C++."""

import numpy as np
import pytest

from fowtfd.errors import FowtfdError
from fowtfd.linearize import linearize
from fowtfd.observer import DetectorParams, design_observer
from fowtfd.targets.fuzz import check_cplusplus, run_fuzz


@pytest.fixture(scope="module")
def obs(config):
    det = DetectorParams(z_mean=np.array([1e-4, 0.01, 1e-5]), sigma_inv=np.diag([1e6, 400, 3e7]),
                         threshold=5.0)
    return design_observer(linearize(config, 16.0)).with_detector(det)


@pytest.mark.parametrize("float32", [False, True])
def test_fuzzed_step_keeps_its_contract(obs, tmp_path, float32):
    """20 000 steps of random, extreme, NaN, inf and denormal rows: no sanitizer finding, the
    state always finite, every status code of the header seen and consistent with its inputs."""
    r = run_fuzz(obs, tmp_path, steps=20_000, seed=7, float32=float32)
    assert r["steps"] == 20_000
    assert all(r[f"status_{k}"] > 0 for k in range(4)), r
    assert np.isfinite(r["max_abs_state"])


def test_fuzz_catches_a_broken_library(obs, tmp_path):
    """Without the overflow reset, absurd finite inputs leave a non-finite state: the harness
    must say so (so the test above can fail)."""
    with pytest.raises(FowtfdError, match="non-finite state|contract"):
        run_fuzz(obs, tmp_path, steps=20_000, seed=7,
                 edit=lambda src: src.replace("if (!fowtfd_finite(q)) {", "if (0) {"))
    with pytest.raises(FowtfdError, match="out of bounds|AddressSanitizer"):   # past the end
        run_fuzz(obs, tmp_path, steps=2_000, seed=7,
                 edit=lambda src: src.replace("for (i = 0; i < NX; ++i) s->x[i] = xn[i];",
                                              "for (i = 0; i <= NX + 200; ++i) s->x[i] = xn[i];"))


def test_header_compiles_as_cplusplus(obs, tmp_path):
    r = check_cplusplus(obs, tmp_path)
    assert r["header_compiles_as_cplusplus"] and r["cplusplus_caller_output"].startswith("0 ")
