"""The IEA 15 MW / VolturnUS-S deck of tests/data/iea15mw (README there) as the importer tests
share it: its paths, the coarse BEM grid they import on, a module-scoped import (fixtures ``iea15_imported``, ``iea15_cfg``:
this module is a plugin of tests/conftest.py), and the copy-
and-edit helpers of the bad-deck tests.  The deck is imported once per test module (about 6 s)."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from fowtfd.config import load_config

DECK = Path(__file__).parent / "data" / "iea15mw" / "OpenFAST"
SEMI = DECK / "IEA-15-240-RWT-UMaineSemi"
FST = SEMI / "IEA-15-240-RWT-UMaineSemi.fst"
DATA = Path(__file__).parent.parent / "fowtfd" / "data" / "iea15mw"
# the coarse grid (1 in tip-speed ratio, 2 deg in pitch): the steady pitch at 4-25 m/s is within
# 0.02 deg of the default 0.25 x 0.5 deg grid's
TSR = np.arange(2.0, 16.0 + 1e-9, 1.0)
PITCH = np.radians(np.arange(-4.0, 32.0 + 1e-9, 2.0))


def import_deck(fst, out, **kw):
    """``import_openfast`` on the coarse grid."""
    from fowtfd.importers.openfast import import_openfast
    return import_openfast(fst, out, tsr=TSR, pitch_rad=PITCH, **kw)


@pytest.fixture(scope="module")
def iea15_imported(tmp_path_factory):
    """``(folder, summary)`` of the deck imported once per module that asks."""
    out = tmp_path_factory.mktemp("iea15") / "cfg"
    summary = import_deck(FST, out)
    return out, summary


@pytest.fixture(scope="module")
def iea15_cfg(iea15_imported):
    """The imported configuration."""
    return load_config(iea15_imported[0] / "fowtfd.toml")


def copy_deck(tmp_path) -> Path:
    """A copy of the deck under ``tmp_path``; the path of its ``.fst``."""
    dst = tmp_path / "OpenFAST"
    shutil.copytree(DECK, dst)
    return dst / "IEA-15-240-RWT-UMaineSemi" / "IEA-15-240-RWT-UMaineSemi.fst"


def edit_file(path: Path, old: str, new: str) -> None:
    """Replace the first ``old`` of ``path`` by ``new`` (``old`` must be there)."""
    text = path.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new, 1))
