"""MAP++ input (``CompMooring = 1``): the reader against the deck's MoorDyn file of the same
system, and its bad-input errors (file:line, nothing written)."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from fowtfd.errors import InputError
from fowtfd.importers.map_file import read_map
from fowtfd.importers.moordyn_file import read_moordyn

DECK = Path(__file__).parent / "data" / "iea15mw" / "OpenFAST"
SEMI = DECK / "IEA-15-240-RWT-UMaineSemi"
MAP = SEMI / "IEA-15-240-RWT-UMaineSemi_MAP.dat"
MOORDYN = SEMI / "IEA-15-240-RWT-UMaineSemi_MoorDyn.dat"
DEPTH = 200.0            # the .fst's WtrDpth, which MAP++'s `depth` takes


def _ends(f):
    """(anchor xyz, fairlead xyz, length, type) of each line, in the file's order."""
    out = []
    for ln in f.lines:
        a, b = f.points[ln.point_a], f.points[ln.point_b]
        anc, fair = (a, b) if a.kind == "fixed" else (b, a)
        out.append((np.array(anc.xyz_m), np.array(fair.xyz_m), ln.unstretched_length_m,
                    f.line_types[ln.line_type]))
    return out


def test_map_file_describes_the_moordyn_files_system():
    """The deck's two mooring files, line by line: MAP++'s one line and its `repeat 120 240`
    copies land on MoorDyn's three lines (same headings, same order), same fairleads, lengths,
    diameter, mass and EA.  The one difference: MAP's anchor radius is 837.8 m, MoorDyn's 837.6 m
    (the published files differ; MoorDyn's other anchors are rounded to 1e-3 m)."""
    m, d = read_map(MAP, DEPTH), read_moordyn(MOORDYN)
    assert m.kind == "MAP++" and m.warnings == ()
    assert len(m.lines) == len(d.lines) == 3
    for (am, fm, lm, tm), (ad, fd, ld, td) in zip(_ends(m), _ends(d)):
        assert math.atan2(am[1], am[0]) == pytest.approx(math.atan2(ad[1], ad[0]), abs=1e-5)
        assert np.hypot(*am[:2]) == pytest.approx(837.8, abs=1e-9)
        assert np.hypot(*ad[:2]) == pytest.approx(837.6, abs=1e-3)
        assert am[2] == ad[2] == -DEPTH
        np.testing.assert_allclose(fm, fd, atol=1e-3)          # MoorDyn's 50.229 is rounded
        assert lm == ld == 850.0
        assert (tm.diameter_m, tm.mass_per_length_kg_m, tm.axial_stiffness_N) == \
            (td.diameter_m, td.mass_per_length_kg_m, td.axial_stiffness_N)
        assert tm.seabed_friction == 1.0 and td.seabed_friction is None


def test_repeat_turns_the_copies_as_map_does(tmp_path):
    """MAP++'s mapinit.c: x' = x cos A + y sin A, y' = -x sin A + y cos A (heading h -> h - A);
    a node at heading 30 deg copied at 90 lands at -60 deg, not at 120."""
    text = MAP.read_text().replace("-837.800     0.0", "725.5560832906  418.9") \
        .replace("-58.000     0.0", "50.2294734195  29.0").replace("repeat 120 240", "repeat 90")
    f = read_map(_write(tmp_path, "turned.dat", text), DEPTH)
    heads = [math.degrees(math.atan2(p.xyz_m[1], p.xyz_m[0])) for p in f.points.values()]
    np.testing.assert_allclose(heads, [30.0, 30.0, -60.0, -60.0], atol=1e-9)
    assert [(ln.point_a, ln.point_b) for ln in f.lines] == [(1, 2), (3, 4)]


def _write(folder: Path, name: str, text: str) -> Path:
    p = folder / name
    p.write_text(text)
    return p


def _map_deck(tmp_path) -> Path:
    """A copy of the test deck with the .fst switched to its MAP++ file."""
    dst = tmp_path / "OpenFAST"
    shutil.copytree(DECK, dst)
    fst = dst / "IEA-15-240-RWT-UMaineSemi" / "IEA-15-240-RWT-UMaineSemi.fst"
    text = fst.read_text()
    for old, new in (("      3   CompMooring", "      1   CompMooring"),
                     ('"IEA-15-240-RWT-UMaineSemi_MoorDyn.dat"      MooringFile',
                      '"IEA-15-240-RWT-UMaineSemi_MAP.dat"      MooringFile')):
        assert old in text
        text = text.replace(old, new, 1)
    fst.write_text(text)
    return fst


@pytest.mark.parametrize("edit, match", [
    # a truncated table: the file cut inside the node table (the line's fairlead node is gone)
    (lambda s: s[:s.index("2   Vessel")], r"MAP\.dat:8 .*ends before its LINE PROPERTIES"),
    # a truncated row
    (lambda s: s.replace("1       main     850.00        1         2", "1       main     850.00"),
     r"MAP\.dat:13 \(LINE PROPERTIES\).*5 columns"),
    # a line whose node is missing
    (lambda s: s.replace("850.00        1         2", "850.00        1         7"),
     r"MAP\.dat:13 NodeFair = '7'.*1\.\.2"),
    # an unknown line type
    (lambda s: s.replace("1       main     850.00", "1       chain    850.00"),
     r"MAP\.dat:13 LineType = 'chain'.*\['main'\]"),
    # a bad repeat angle: 360 puts a copy on the original line; 120 twice likewise; not a number
    (lambda s: s.replace("repeat 120 240", "repeat 120 360"), r"MAP\.dat:\d+ repeat = '360'"),
    (lambda s: s.replace("repeat 120 240", "repeat 120 480"), r"MAP\.dat:\d+ repeat = '480'"),
    (lambda s: s.replace("repeat 120 240", "repeat 120 two"), r"MAP\.dat:\d+ repeat = 'two'"),
    # what the catenary model cannot hold
    (lambda s: s.replace("850.00        1         2", "850.00        1         2  OMIT_CONTACT"),
     r"MAP\.dat:13 Flags = 'OMIT_CONTACT'.*seabed contact"),
    (lambda s: s.replace("2   Vessel", "2   Buoy  "), r"MAP\.dat:9 Type = 'Buoy'"),
    (lambda s: s.replace("repeat 120 240", "repeat 120 240\nref_position 5 0 0"),
     r"MAP\.dat:\d+ ref_position"),
], ids=["truncated-table", "truncated-row", "missing-node", "unknown-line-type", "repeat-360",
        "repeat-twice", "repeat-not-a-number", "omit-contact", "node-type", "ref-position"])
def test_bad_map_file_names_its_line_and_writes_nothing(tmp_path, edit, match):
    from fowtfd.importers.openfast import import_openfast

    fst = _map_deck(tmp_path)
    mp = fst.parent / MAP.name
    mp.write_text(edit(mp.read_text()))
    out = tmp_path / "cfg"
    with pytest.raises(InputError, match=match):
        import_openfast(fst, out, tsr=[6.0, 8.0], pitch_rad=[0.0, 0.1])
    assert not out.exists() and not list(tmp_path.glob(".cfg.*"))


def test_what_map_reads_but_the_model_leaves_out_is_warned(tmp_path):
    text = MAP.read_text().replace("850.00        1         2", "850.00        1         2  "
                                   "TENSION_FAIR DAMAGE_TIME 30").replace(
        "outer_tol 1e-5", " outer_tol 1e-5\nlm_model")
    f = read_map(_write(tmp_path, "warned.dat", text), DEPTH)
    w = "\n".join(f.warnings)
    assert "warned.dat:13 line 1 DAMAGE_TIME" in w and "TENSION_FAIR" not in w
    assert "warned.dat:18 'outer_tol 1e-5': starts with a space" in w
    assert "warned.dat:19 LM_MODEL" in w
    assert len(f.lines) == 3                                  # the lines are still read
