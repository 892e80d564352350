"""The layout as a contract (docs/architecture.md): layers that run one way and no import circle,
checked by import-linter from the contracts in pyproject.toml's ``[tool.importlinter]``, on
every import of the package, those inside functions included (grimp reads them all)."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _lint(tree: Path) -> subprocess.CompletedProcess:
    """``lint-imports`` on the package under ``tree`` with the repository's contracts."""
    code = ("import sys; from importlinter.cli import lint_imports; "
            f"sys.exit(lint_imports(config_filename={str(ROOT / 'pyproject.toml')!r}, "
            "no_cache=True, no_logo=True))")
    return subprocess.run([sys.executable, "-c", code], cwd=tree, capture_output=True,
                          text=True, env={"PYTHONPATH": str(tree), "PATH": "/usr/bin:/bin"},
                          timeout=300)


def test_contracts_kept():
    r = _lint(ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "2 kept, 0 broken" in r.stdout


def _copy_sources(tmp_path: Path) -> Path:
    """The package's Python sources alone (no data files), to break on purpose."""
    dst = tmp_path / "tree"
    shutil.copytree(ROOT / "fowtfd", dst / "fowtfd",
                    ignore=shutil.ignore_patterns("data", "__pycache__", "*.so"))
    return dst


@pytest.mark.parametrize("module, line, broken", [
    # an upward import: a physics builder reaching for a study
    ("models/waves.py", "from ..studies import paper", "Layers run one way"),
    # an upward import hidden in a function, as 208 of them were before the layout step
    ("linearize/reduce.py", "def _f():\n    from ..observer import kalman", "Layers run one way"),
    # a circle inside one layer: the run layer's engine and its signals importing each other
    ("runs/signals.py", "from . import engine", "No import circle"),
])
def test_contracts_catch_what_they_forbid(tmp_path, module, line, broken):
    tree = _copy_sources(tmp_path)
    if module == "runs/signals.py":      # the circle needs both directions
        with open(tree / "fowtfd/runs/engine.py", "a") as f:
            f.write("\nfrom . import signals\n")
    with open(tree / "fowtfd" / module, "a") as f:
        f.write("\n" + line + "\n")
    r = _lint(tree)
    assert r.returncode != 0
    assert f"{broken}" in r.stdout and "BROKEN" in r.stdout, r.stdout
