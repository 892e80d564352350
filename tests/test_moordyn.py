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
    m = MoorDynMooring(config, segments=20, grounded_m=0.0)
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


OFFSET_16 = np.array([68.05, -8.25, -0.095, 0.00335, 0.01889, -0.02915])   # the 16 m/s pose


def test_anchor_drag_lowers_the_tension_as_the_catenary_says(config):
    """The paper's case 2 (line 1's anchor slides 150 m towards the platform) at the 16 m/s
    offset, where line 1 is the taut upwind line: MoorDyn's ramped lengthening, settled, lowers
    its fairlead tension to the quasi-static catenary's value with the anchor moved (within 3 %,
    the default discretization) and leaves the other lines alone (within 3 %)."""
    from fowtfd.models.mooring.faults import Fault, FaultKind
    qs = MooringSystem(config)
    before = np.array([ln.fairlead_tension_N for ln in qs.evaluate(OFFSET_16).lines])
    fault = Fault(line=1, kind=FaultKind.ANCHOR, magnitude_m=150.0)
    after = np.array([ln.fairlead_tension_N for ln in qs.evaluate(OFFSET_16, [fault]).lines])
    assert after[0] < 0.8 * before[0]            # the fault matters in the oracle itself
    m = MoorDynMooring(config)
    try:
        _, T0 = m.start(OFFSET_16, settle_s=100.0)
        assert T0[0] == pytest.approx(before[0], rel=0.02)
        m.drag_anchor(1, 150.0, ramp_s=5.0)
        for _ in range(2400):    # the slack grounded chain slides back over ~200 s
            _, T = m.step(OFFSET_16, np.zeros(6), 0.1)
    finally:
        m.close()
    assert T[0] == pytest.approx(after[0], rel=0.03)
    np.testing.assert_allclose(T[1:], T0[1:], rtol=0.03)


def test_anchor_fault_modes(config):
    """Lengthening every segment (``whole-line``, as a uniform MoorDyn line does) lets the hanging
    part sag at once; lengthening the grounded section (the default) releases the line as the
    grounded chain slides back: after 1 s the whole-line fault has removed most of line 1's
    830 kN horizontal pull, the grounded one less than half of it (measured 610 and 200 kN).
    Uniform lines cannot take the grounded mode."""
    dfx = {}
    for mode in ("grounded", "whole-line"):
        m = MoorDynMooring(config)
        try:
            F0, _ = m.start(OFFSET_16, settle_s=100.0)
            m.drag_anchor(1, 150.0, ramp_s=5.0, mode=mode)
            for _ in range(10):
                F, _ = m.step(OFFSET_16, np.zeros(6), 0.1)
            for _ in range(50):              # past the ramp: the line is exactly theta longer
                m.step(OFFSET_16, np.zeros(6), 0.1)
            md = m.md
            added = sum(md.GetLineUnstretchedLength(md.GetLine(m.system, i)) for i in (1, 4))
            assert added == pytest.approx(707.0 + 150.0, abs=1e-9)
        finally:
            m.close()
        dfx[mode] = F[0] - F0[0]
    assert dfx["whole-line"] > 5e5 and 0 < dfx["grounded"] < 4e5
    m = MoorDynMooring(config, segments=10, grounded_m=0.0)
    try:
        with pytest.raises(FowtfdError, match="graded"):
            m.drag_anchor(1, 150.0)
    finally:
        m.close()


def test_missing_moordyn_names_the_extra(monkeypatch, capfd):
    """Without the package: a FowtfdError naming the extra, and from the CLI one JSON error
    object with exit status 2, not a traceback."""
    import json
    import sys
    from fowtfd.cli import main
    monkeypatch.setitem(sys.modules, "moordyn", None)     # import moordyn now raises ImportError
    with pytest.raises(FowtfdError, match=r"fowtfd\[moordyn\]"):
        MoorDynMooring(config=None)
    rc = main(["simulate", "--mooring", "moordyn", "--duration", "10", "--json"])
    js = json.loads(capfd.readouterr().out)
    assert rc == 2 and "fowtfd[moordyn]" in js["error"]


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
    assert nodes.shape == (20, 3, 58, 3)    # 1 s sampling, 3 lines, 5 grounded + 52 segments
    js_md = js["moordyn"]
    assert js_md["segments_grounded"] == [5, 5, 5] and js_md["segments_suspended"] == [52] * 3
    assert max(js_md["junction_max_height_m"]) < 0.1   # the coarse section stays on the seabed
    np.testing.assert_allclose(nodes[0, 2, 0, 2], -180.0, atol=1e-6)   # the anchor on the seabed
    assert (tmp_path / "md_lines.png").exists() and (tmp_path / "md.png").exists()


def _decay(time, y):
    """Periods (upward zero crossings about the final mean) and each cycle's peak-to-peak."""
    y = y - np.mean(y[len(y) // 2:])
    z = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    tz = time[z] - y[z] * (time[z + 1] - time[z]) / (y[z + 1] - y[z])
    return np.diff(tz), np.array([np.ptp(y[a:b + 1]) for a, b in zip(z[:-1], z[1:])])


@pytest.mark.slow
def test_surge_free_decay_against_the_quasi_static_plant(config):
    """Parked, still water, 10 m surge offset, 1900 s (three periods): MoorDyn's lines give the
    surge period of the quasi-static plant within 3 % (measured -1.0 %) and, with their drag and
    inertia, more damping: every cycle's peak-to-peak below the quasi-static one (measured 2.6 %
    lower in the first cycle, 4.9 % after four)."""
    from fowtfd.models.simulate import Plant
    from fowtfd.models.simulate_moordyn import MoorDynPlant
    from fowtfd.models.steady import steady_state
    runs = {}
    for name, cls in (("qs", Plant), ("md", MoorDynPlant)):
        pl = cls(config, aerodynamics=False, closed_loop=False)
        x0 = steady_state(pl.model, None).x.copy()
        x0[7] += 10.0
        r = pl.run(wind=0.0, duration_s=1900.0, hs=0.0, x0=x0)
        assert r.status == "ok"
        runs[name] = _decay(r.time, r.outputs["surge"])
    (p_qs, a_qs), (p_md, a_md) = runs["qs"], runs["md"]
    assert len(p_qs) >= 2 and len(p_md) >= 2
    np.testing.assert_allclose(p_md[:2], p_qs[:2], rtol=0.03)
    n = min(len(a_qs), len(a_md))
    assert np.all(a_md[:n] < a_qs[:n])
    assert np.all(np.diff(a_md[:n]) < 0)                   # and it decays


def test_a_lifted_junction_is_reported(config, capfd):
    """A grounded section longer than the line's grounded length (400 m at rated wind, where the
    thrust is largest: 84.7 m surge) puts line 1's junction in the water column (measured 6.7 m
    up): the run says so, in its record and on stderr."""
    from fowtfd.models.simulate_moordyn import MoorDynPlant
    r = MoorDynPlant(config, grounded_m=400.0).run(wind=11.5, duration_s=5.0)
    lift = r.extra["moordyn"]["junction_max_height_m"]
    assert lift[0] > 1.0 and max(lift[1:]) < 0.1
    assert "lifted" in capfd.readouterr().err
