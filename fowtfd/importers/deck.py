"""Reading the files of an OpenFAST deck: ``weio`` where it reads them, errors that name the file
and the line.

Readers and their limits (measured on the IEA 15 MW / VolturnUS-S decks of OpenFAST 3.5 and 4.x):

* ``weio.fast_input_file.FASTInputFile`` reads the ``.fst``, ElastoDyn (main, blade, tower),
  AeroDyn15 (main, blade, polars), SeaState, ServoDyn and the 3.5 HydroDyn files.  It does not
  parse HydroDyn's 6x6 additional stiffness and damping matrices into keys (they are read here, by
  label), and it gives a table shorter than its count without complaint (counts are checked here).
  It fails on the 4.x HydroDyn file (``Variable `NCoefDpth` not found``: 4.1 renamed the member
  tables), which :func:`read_keyed` reads.
* ``weio.rosco_discon_file.ROSCODISCONFile`` reads ROSCO's ``DISCON.IN`` (``FASTInputFile``
  refuses its ``!`` comments).
* MoorDyn v2: no reader in the venv (``weio`` takes it for "not a FAST input file"):
  :mod:`.moordyn_file`, by hand.
* ``openfast-io`` is not used: its newest readers expect input lines the 3.5 deck lacks.
"""

from __future__ import annotations

import re
from pathlib import Path

from ..errors import InputError

__all__ = ["DeckFile", "labels", "line_of", "read_discon", "read_fast", "read_keyed", "resolve"]

_LABEL = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\(\d+\))?$")


def line_of(path: Path, label: str) -> int:
    """1-based line of the first line of ``path`` whose label (second token, or the third after
    a ``!``: ROSCO's ``VALUE ! KEY``) is ``label``; 0 if none."""
    try:
        for n, raw in enumerate(Path(path).read_text(errors="replace").splitlines(), 1):
            tok = raw.split()
            if len(tok) >= 2 and tok[1] == label or len(tok) >= 3 and tok[1] == "!" \
                    and tok[2] == label:
                return n
    except OSError:
        pass
    return 0


def labels(path: Path) -> dict[str, tuple[int, str]]:
    """``{key: (1-based line, value token)}`` of the ``VALUE KEY - description`` lines of an
    OpenFAST input file (the first occurrence of each key).  A quoted value may hold spaces."""
    out: dict[str, tuple[int, str]] = {}
    for n, raw in enumerate(Path(path).read_text(errors="replace").splitlines(), 1):
        s = raw.strip()
        if s.startswith(("--", "==")):                  # a section's title line
            continue
        if s.startswith('"'):
            end = s.find('"', 1)
            if end < 0:
                continue
            value, rest = s[:end + 1], s[end + 1:].split()
            key = rest[0] if rest else ""
        else:
            tok = s.split()
            if len(tok) < 2:
                continue
            value, key = tok[0], tok[1]
        if _LABEL.match(key) and key not in out:
            out[key] = (n, value)
    return out


class DeckFile:
    """One input file of the deck: its values by key, each error naming ``file:line key``."""

    def __init__(self, path: Path, data, role: str):
        self.path, self.data, self.role = Path(path), data, role

    def where(self, key: str) -> str:
        n = line_of(self.path, key)
        return f"{self.path.name}:{n} {key}" if n else f"{self.path.name} {key}"

    def __contains__(self, key: str) -> bool:
        try:
            return key in self.data.keys()
        except Exception:                    # noqa: BLE001  (weio's key lookup)
            return False

    def get(self, key: str, default=None):
        return self.data[key] if key in self else default

    def __getitem__(self, key: str):
        if key not in self:
            raise InputError(f"{self.path.name} {key}", None,
                             f"a {self.role} file that sets {key}", "truncated or not this kind "
                             "of file?")
        return self.data[key]

    def number(self, key: str, default=None, lo=None, hi=None) -> float:
        v = self.get(key, None)
        if v is None or (isinstance(v, str) and v.strip('"').lower() == "default"):
            if default is not None:
                return float(default)
            raise InputError(self.where(key), v, "a number")
        try:
            x = float(v)
        except (TypeError, ValueError):
            raise InputError(self.where(key), v, "a number") from None
        if (lo is not None and x < lo) or (hi is not None and x > hi):
            raise InputError(self.where(key), x, f"in [{lo}, {hi}]")
        return x

    def file(self, key: str) -> Path:
        """The file named by ``key``, relative to this file's folder; must exist."""
        return resolve(self, key, self[key])


def resolve(owner: DeckFile, key: str, value) -> Path:
    name = str(value).strip().strip('"').strip("'")
    p = Path(name)
    p = p if p.is_absolute() else owner.path.parent / p
    if not p.exists():
        raise InputError(owner.where(key), name, "an existing file (relative to "
                         f"{owner.path.parent})", "missing file in the deck")
    return p


def read_fast(path: Path, role: str) -> DeckFile:
    """An OpenFAST input file via ``weio``; any failure becomes an InputError naming the file."""
    from weio.fast_input_file import FASTInputFile  # lazy: optional dependency (weio, extra "openfast")

    path = Path(path)
    if not path.exists():
        raise InputError(f"{role} file", str(path), "an existing file", "no such file")
    try:
        data = FASTInputFile(str(path))
    except Exception as exc:                 # noqa: BLE001  (weio raises bare Exceptions)
        msg = str(exc).splitlines()[0][:200] if str(exc) else type(exc).__name__
        raise InputError(_where_count(path, msg), type(exc).__name__,
                         f"a readable {role} file ({msg})") from None
    return DeckFile(path, data, role)


def _where_count(path: Path, msg: str) -> str:
    """``file:line KEY`` of the count a short table announces (weio says "... lines instead of
    N"), else the file's name."""
    m = re.search(r"instead of (\d+)", msg)
    if m:
        for n, raw in enumerate(path.read_text(errors="replace").splitlines(), 1):
            tok = raw.split()
            if len(tok) >= 2 and tok[0] == m.group(1) and not is_number(tok[1]):
                return f"{path.name}:{n} {tok[1]}"
    return path.name


def is_number(tok: str) -> bool:
    """A token that reads as a float (a deck's value, not a key or a word)."""
    try:
        float(tok)
        return True
    except ValueError:
        return False


def read_keyed(path: Path, role: str) -> DeckFile:
    """An OpenFAST input file read by hand as its ``VALUE KEY - description`` lines
    (:func:`labels`; tables are read by their callers, by label): for the files ``weio`` fails on
    (the 4.x HydroDyn)."""
    path = Path(path)
    if not path.exists():
        raise InputError(f"{role} file", str(path), "an existing file", "no such file")
    return DeckFile(path, {k: v for k, (_, v) in labels(path).items()}, role)


def read_discon(path: Path) -> DeckFile:
    from weio.rosco_discon_file import ROSCODISCONFile  # lazy: optional dependency (weio, extra "openfast")

    path = Path(path)
    if not path.exists():
        raise InputError("DLL_InFile", str(path), "an existing DISCON.IN", "missing file in the deck")
    try:
        data = ROSCODISCONFile(str(path))
    except Exception as exc:                 # noqa: BLE001
        raise InputError(path.name, type(exc).__name__,
                         f"a readable ROSCO DISCON.IN ({str(exc).splitlines()[0][:200]})") from None
    return DeckFile(path, data, "ROSCO DISCON.IN")


def read_matrix(path: Path, label: str, rows: int) -> tuple[tuple[float, ...], ...]:
    """HydroDyn's labelled block (``AddF0``: 6 rows of 1, ``AddCLin``...: 6 rows of 6): the
    label sits on its first row, after the numbers."""
    lines = Path(path).read_text(errors="replace").splitlines()
    for n, raw in enumerate(lines):
        if label in raw.split():
            out = []
            for k in range(rows):
                if n + k >= len(lines):
                    raise InputError(f"{path.name}:{n + k + 1} {label}", None,
                                     f"{rows} rows", "file ends inside the block")
                tok = lines[n + k].split()
                vals = []
                for t in tok:
                    try:
                        vals.append(float(t.replace("D", "E")))
                    except ValueError:
                        break
                if not vals:
                    raise InputError(f"{path.name}:{n + k + 1} {label}", lines[n + k].strip(),
                                     f"row {k + 1} of {rows} of numbers")
                out.append(tuple(vals))
            return tuple(out)
    raise InputError(f"{path.name} {label}", None, f"a HydroDyn file with the {label} block")
