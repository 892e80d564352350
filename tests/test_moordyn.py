"""MoorDyn lumped-mass mooring (issue 10, first step): input file from the configuration, static
tensions against the quasi-static catenary, a line break, a clean stdout."""

import numpy as np
import pytest

from fowtfd.errors import FowtfdError
from fowtfd.models.mooring import MooringSystem
from fowtfd.models.mooring.moordyn import MoorDynMooring, moordyn_available

pytestmark = pytest.mark.skipif(not moordyn_available(),
                                reason="moordyn not installed (pip install 'fowtfd[moordyn]')")


def test_static_tensions_match_the_catenary_and_a_break_unloads_the_line(config, capfd):
    """Neutral pose, 20 segments: MoorDyn's static fairlead tensions within 2 % of the implicit
    catenary (measured -1.4 %; 40 segments +0.9 %, 10 segments -11 %: the lumped top segment's
    tension is taken at its middle).  After BreakLine the broken line exerts nothing."""
    qs = MooringSystem(config).evaluate(np.zeros(6))
    m = MoorDynMooring(config, segments=20)
    try:
        F, T = m.start(np.zeros(6), settle_s=0.0)
        ref = np.array([ln.fairlead_tension_N for ln in qs.lines])
        np.testing.assert_allclose(T, ref, rtol=0.02)
        assert F[2] == pytest.approx(qs.force_6dof[2], rel=0.02)
        for _ in range(20):
            F, T = m.step(np.zeros(6), np.zeros(6), 0.1)
        m.break_fairlead(1)
        for _ in range(10):
            F, T = m.step(np.zeros(6), np.zeros(6), 0.1)
        assert T[0] == 0.0 and T[1] > 0.5 * ref[1]
        assert F[0] > 0          # lines 2 and 3 (downwind) now pull the platform downwind
    finally:
        m.close()
    out = capfd.readouterr().out
    assert out == ""             # MoorDyn's own printing goes to stderr, never to stdout


def test_bad_parameters(config):
    with pytest.raises(FowtfdError, match="segments"):
        MoorDynMooring(config, segments=1)
    with pytest.raises(FowtfdError, match="dt_internal"):
        MoorDynMooring(config, dt_internal=1.0)


def test_short_coupled_simulation_keeps_stdout_clean(tmp_path, capfd):
    """The plant with MoorDyn's lines: 20 s of the paper's sea through the CLI, one JSON object on
    stdout (MoorDyn prints every step; that goes to stderr), the lines loaded, a fairlead break
    at 10 s unloading line 1."""
    import json
    from fowtfd.cli import main
    out = tmp_path / "md.h5"
    rc = main(["simulate", "--mooring", "moordyn", "--duration", "20", "--seed", "2",
               "--fault", "1:fairlead@10", "--out", str(out), "--save-lines", "--json"])
    assert rc == 0
    js = json.loads(capfd.readouterr().out)
    assert js["mooring"] == "moordyn" and js["status"] == "ok" and js["samples"] == 200
    import h5py
    with h5py.File(out) as h:
        t1 = h["outputs/fairlead_tension_1"][()]
        t3 = h["outputs/fairlead_tension_3"][()]
        nodes = h["lines/nodes"][()]
    assert t1[50] > 1e6 and np.all(t1[110:] == 0) and np.all(t3 > 5e5)
    assert nodes.shape == (20, 3, 41, 3)             # 1 s sampling, 3 lines, 40 segments
    np.testing.assert_allclose(nodes[0, 2, 0, 2], -180.0, atol=1e-6)   # the anchor on the seabed
    assert (tmp_path / "md_lines.png").exists() and (tmp_path / "md.png").exists()
