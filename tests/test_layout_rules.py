"""The layout rules of issue 29, read from the source with :mod:`ast` (no import of fowtfd):

* an import of a fowtfd module inside a function says why it is not at module top: a comment
  ``# lazy: <reason>`` on its (first) line or on the line just above it;
* no module of fowtfd is longer than 600 lines;
* no function (or method) is longer than 120 lines, its decorators and docstring included.

Strict: no allow-list."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "fowtfd"
MAX_MODULE_LINES = 600
MAX_FUNCTION_LINES = 120
SOURCES = sorted(PACKAGE.rglob("*.py"))


def _rel(path: Path) -> str:
    return str(path.relative_to(PACKAGE.parent))


def _functions(tree: ast.AST):
    return [n for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))]


def _is_fowtfd(node: ast.Import | ast.ImportFrom) -> bool:
    if isinstance(node, ast.ImportFrom):
        return node.level > 0 or (node.module or "").split(".")[0] == "fowtfd"
    return any(a.name.split(".")[0] == "fowtfd" for a in node.names)


def _has_reason(lines: list[str], lineno: int) -> bool:
    here = lines[lineno - 1]
    above = lines[lineno - 2].strip() if lineno > 1 else ""
    return "# lazy:" in here or above.startswith("# lazy:")


def lazy_imports_without_reason(path: Path) -> list[str]:
    """``path:line`` of each in-function import of a fowtfd module without a ``# lazy:`` reason."""
    src = path.read_text()
    lines = src.splitlines()
    seen, bad = set(), []
    for fn in _functions(ast.parse(src)):
        for node in ast.walk(fn):
            if (isinstance(node, (ast.Import, ast.ImportFrom)) and id(node) not in seen
                    and _is_fowtfd(node)):
                seen.add(id(node))
                if not _has_reason(lines, node.lineno):
                    bad.append(f"{_rel(path)}:{node.lineno}: {lines[node.lineno - 1].strip()}")
    return bad


def long_functions(path: Path, limit: int = MAX_FUNCTION_LINES) -> list[str]:
    """``path:line name (n lines)`` of each function longer than ``limit`` lines."""
    bad = []
    for fn in _functions(ast.parse(path.read_text())):
        first = min([fn.lineno] + [d.lineno for d in fn.decorator_list])
        n = fn.end_lineno - first + 1
        if n > limit:
            bad.append(f"{_rel(path)}:{fn.lineno} {fn.name} ({n} lines)")
    return bad


def test_sources_found():
    assert len(SOURCES) > 50 and PACKAGE / "__init__.py" in SOURCES


def test_in_function_imports_of_fowtfd_state_a_reason():
    bad = [b for p in SOURCES for b in lazy_imports_without_reason(p)]
    assert not bad, ("imports of fowtfd inside a function without a '# lazy: <reason>' comment "
                     "(move them to module top or state why):\n" + "\n".join(bad))


def test_modules_at_most_600_lines():
    bad = [f"{_rel(p)} ({n} lines)" for p in SOURCES
           if (n := len(p.read_text().splitlines())) > MAX_MODULE_LINES]
    assert not bad, f"modules over {MAX_MODULE_LINES} lines:\n" + "\n".join(bad)


def test_functions_at_most_120_lines():
    bad = [b for p in SOURCES for b in long_functions(p)]
    assert not bad, f"functions over {MAX_FUNCTION_LINES} lines:\n" + "\n".join(bad)


# negative controls: the checks see what they must
def test_checks_catch_violations(tmp_path):
    f = tmp_path / "m.py"
    f.write_text("def f():\n    from .x import y\n    import fowtfd.io\n"
                 "    # lazy: optional\n    from .z import w\n"
                 "    from . import (a,  # lazy: start-up\n                   b)\n"
                 "    import numpy\n"
                 "def g():\n" + "    pass\n" * MAX_FUNCTION_LINES)
    orig = PACKAGE
    try:
        globals()["PACKAGE"] = tmp_path
        bad = lazy_imports_without_reason(f)
        assert [b.split(":")[1] for b in bad] == ["2", "3"]
        assert [b.split()[1] for b in long_functions(f)] == ["g"]
        assert long_functions(f, limit=MAX_FUNCTION_LINES + 1) == []
    finally:
        globals()["PACKAGE"] = orig

