"""A reader of MAP++ input files (OpenFAST ``CompMooring = 1``), written by hand: no reader in the
venv reads them (``weio`` has no MAP++ reader; MoorPy reads MoorDyn files only).

The format, from MAP++'s documentation (map-plus-plus.readthedocs.io, "Input File") and its
initialization code (``mapinit.c``): four sections by their header line (``---- NAME ----``),

* ``LINE DICTIONARY``: ``LineType Diam MassDenInAir EA CB CIntDamp Ca Cdn Cdt``;
* ``NODE PROPERTIES``: ``Node Type X Y Z M B FX FY FZ``, ``Type`` one of ``fix`` (anchor),
  ``vessel`` (fairlead, in the vessel frame) or ``connect`` (a free node); ``Z = depth`` puts the
  node on the seabed (the water depth is the calling program's, OpenFAST's ``WtrDpth``); a ``#``
  before a number marks it as an initial guess (connect nodes);
* ``LINE PROPERTIES``: ``Line LineType UnstrLen NodeAnch NodeFair Flags``;
* ``SOLVER OPTIONS``: one option a row; a row that starts with a space is a comment.

Each table has two header rows (names, then units in parentheses) and no count row.  The option
``repeat A1 A2 ...`` [deg] copies every node and line once per angle, turned about the z axis as
``mapinit.c`` does (``x' = x cos A + y sin A``, ``y' = -x sin A + y cos A``: a heading ``h``
becomes ``h - A``), numbered after the originals (node ``k`` of copy ``i`` is
``i n_nodes + k``).  MAP++ numbers nodes and lines by their row, so they must be 1, 2, ... here.

The result is the MoorDyn reader's :class:`~.moordyn_file.MoorDynFile` (``kind = "MAP++"``),
which :func:`fowtfd.importers.mooring.mooring` turns into the catenary model.  What the
catenary model cannot hold is an :class:`InputError` naming ``file:line`` (``LINEAR_SPRING`` and
``OMIT_CONTACT`` lines, ``REF_POSITION`` off the origin, unknown node types, negative ``CB``) or
a warning in ``MoorDynFile.warnings`` (``DAMAGE_TIME``, ``LM_MODEL``, node masses, buoyancies
and forces on anchors or fairleads, unknown flags and options).  MAP's ``CIntDamp``, ``Ca``,
``Cdn`` and ``Cdt`` are its lumped-mass option's and are not read.
"""

from __future__ import annotations

import math
from pathlib import Path

from ..errors import InputError
from .deck import is_number as _is_number
from .moordyn_file import MoorDynFile, MoorDynLine, MoorDynLineType, MoorDynPoint

__all__ = ["read_map"]

_SECTIONS = ("LINE DICTIONARY", "NODE PROPERTIES", "LINE PROPERTIES", "SOLVER OPTIONS")
_COLUMNS = {"LINE DICTIONARY": "LineType Diam MassDenInAir EA CB CIntDamp Ca Cdn Cdt",
            "NODE PROPERTIES": "Node Type X Y Z M B FX FY FZ",
            "LINE PROPERTIES": "Line LineType UnstrLen NodeAnch NodeFair"}
_KINDS = {"FIX": "fixed", "VESSEL": "vessel", "CONNECT": "free"}
# output flags (MAP++ docs, "Flags"): they only add columns to MAP's output
_OUTPUT_FLAGS = {"GX_POS", "GY_POS", "GZ_POS", "GX_A_POS", "GY_A_POS", "GZ_A_POS", "GX_FORCE",
                 "GY_FORCE", "GZ_FORCE", "H_FAIR", "H_ANCH", "V_FAIR", "V_ANCH", "TENSION_FAIR",
                 "TENSION_ANCH", "X_EXCURSION", "Z_EXCURSION", "AZIMUTH", "ALTITUDE",
                 "ALTITUDE_ANCH", "LINE_TENSION", "LAY_LENGTH", "DIAGNOSTIC"}
_UNSUPPORTED_FLAGS = {"LINEAR_SPRING": "a linear-spring line (fowtfd's lines are catenaries)",
                      "OMIT_CONTACT": "a line without seabed contact (fowtfd's catenary lies on "
                                      "the seabed)"}
# solver settings of MAP's own solve: fowtfd solves its catenary itself
_SOLVER_OPTIONS = {"HELP", "INNER_FTOL", "INNER_GTOL", "INNER_XTOL", "INNER_MAX_ITS",
                   "OUTER_MAX_ITS", "OUTER_TOL", "OUTER_EPSILON", "INTEGRATION_DT", "OUTER_CD",
                   "OUTER_BD", "OUTER_FD", "POWELL", "PG_COOKED", "KRYLOV_ACCELERATOR",
                   "WAVE_KINEMATICS", "KB_DEFAULT", "CB_DEFAULT"}


def _num(path, n, tok, what, guess_ok=False) -> float:
    s = tok[1:] if guess_ok and tok.startswith("#") else tok
    try:
        x = float(s)
    except ValueError:
        raise InputError(f"{path}:{n} {what}", tok, "a number" + (" (or #number, an initial "
                         "guess)" if guess_ok else "")) from None
    if not math.isfinite(x):
        raise InputError(f"{path}:{n} {what}", tok, "a finite number")
    return x


def _sections(path: Path, text: str) -> dict[str, list[tuple[int, str]]]:
    out: dict[str, list[tuple[int, str]]] = {}
    current = None
    for n, raw in enumerate(text.splitlines(), 1):
        s = raw.strip()
        if s.startswith("--"):
            name = " ".join(s.strip("-").split()).upper()
            if name not in _SECTIONS:
                raise InputError(f"{path}:{n}", s, f"a MAP++ section header, one of {_SECTIONS}")
            if name in out:
                raise InputError(f"{path}:{n}", s, "each section once")
            current = name
            out[current] = []
        elif s and current is not None:
            out[current].append((n, raw))
        elif s:
            raise InputError(f"{path}:{n}", s, "a section header (---- LINE DICTIONARY ----) "
                             "before any entry")
    last = max((n for n, raw in enumerate(text.splitlines(), 1) if raw.strip()), default=0)
    for name in _SECTIONS:
        if name not in out:
            raise InputError(f"{path}:{last}", f"the file ends before its {name} section",
                             "a MAP++ input file with LINE DICTIONARY, NODE PROPERTIES, "
                             "LINE PROPERTIES, SOLVER OPTIONS", "truncated?")
    return out


def _entries(path: Path, name: str, rows) -> list[tuple[int, list[str]]]:
    """A table's entries after its two header rows (names; units in parentheses), each with all
    the table's columns."""
    ncol = len(_COLUMNS[name].split())
    if len(rows) < 2 or not all(t.startswith("(") for t in rows[1][1].split()):
        n = rows[1][0] if len(rows) >= 2 else (rows[0][0] if rows else "end")
        raise InputError(f"{path}:{n} ({name})", rows[1][1].strip() if len(rows) >= 2 else None,
                         f"two header rows: {_COLUMNS[name]}, then their units in parentheses")
    out = []
    for n, raw in rows[2:]:
        tok = raw.split()
        if len(tok) < ncol:
            raise InputError(f"{path}:{n} ({name})", raw.strip(), f"{ncol} columns: "
                             f"{_COLUMNS[name]}", "a truncated row")
        out.append((n, tok))
    if not out:
        raise InputError(f"{path} ({name})", 0, "at least one entry")
    return out


def _numbered(path, n, tok, k, what) -> None:
    if tok != str(k):
        raise InputError(f"{path}:{n} {what}", tok, f"{k} (MAP++ numbers its {what.lower()}s "
                         "by their row: 1, 2, ...)")


def read_map(path: str | Path, water_depth_m: float) -> MoorDynFile:
    """The MAP++ input file ``path`` (see the module) as a :class:`MoorDynFile`; ``depth`` in a
    node's Z is ``-water_depth_m``."""
    path = Path(path)
    try:
        text = path.read_text(errors="replace")
    except FileNotFoundError:
        raise InputError("MooringFile", str(path), "an existing MAP++ input file") from None
    sec = _sections(path, text)
    warnings: list[str] = []

    types = {}
    for n, tok in _entries(path, "LINE DICTIONARY", sec["LINE DICTIONARY"]):
        vals = [_num(path, n, t, c) for t, c in zip(tok[1:5], ("Diam", "MassDenInAir", "EA",
                                                               "CB"))]
        if vals[0] < 0 or vals[1] <= 0 or vals[2] <= 0:
            raise InputError(f"{path}:{n} {tok[0]}", vals[:3], "Diam >= 0, MassDenInAir > 0, "
                             "EA > 0")
        if vals[3] < 0:
            raise InputError(f"{path}:{n} CB", vals[3], ">= 0 (the seabed friction "
                             "coefficient)")
        if tok[0] in types:
            raise InputError(f"{path}:{n} LineType", tok[0], "a name not defined before")
        types[tok[0]] = MoorDynLineType(tok[0], vals[0], vals[1], vals[2], n,
                                        seabed_friction=vals[3])

    nodes = []                                   # (kind, x, y, z, row)
    for k, (n, tok) in enumerate(_entries(path, "NODE PROPERTIES", sec["NODE PROPERTIES"]), 1):
        _numbered(path, n, tok[0], k, "Node")
        kind = _KINDS.get(tok[1].upper())
        if kind is None:
            raise InputError(f"{path}:{n} Type", tok[1], "fix, vessel or connect")
        guess = kind == "free"
        x = _num(path, n, tok[2], "X", guess)
        y = _num(path, n, tok[3], "Y", guess)
        z = -float(water_depth_m) if tok[4].upper() == "DEPTH" else _num(path, n, tok[4], "Z",
                                                                        guess)
        if kind != "free":
            for t, c in zip(tok[5:10], ("M", "B", "FX", "FY", "FZ")):
                if t != "#" and _num(path, n, t, c, True) != 0.0:
                    warnings.append(f"{path.name}:{n} node {k} {c} = {t}: a point mass, "
                                    "buoyancy or force on an anchor or fairlead is left out")
        nodes.append((kind, x, y, z, n))

    lines = []                                   # (type, length, anchor, fairlead, row)
    for k, (n, tok) in enumerate(_entries(path, "LINE PROPERTIES", sec["LINE PROPERTIES"]), 1):
        _numbered(path, n, tok[0], k, "Line")
        if tok[1] not in types:
            raise InputError(f"{path}:{n} LineType", tok[1], f"one of {sorted(types)} (LINE "
                             "DICTIONARY)")
        length = _num(path, n, tok[2], "UnstrLen")
        if length <= 0:
            raise InputError(f"{path}:{n} UnstrLen", length, "> 0")
        ends = []
        for t, c in ((tok[3], "NodeAnch"), (tok[4], "NodeFair")):
            if not t.isdigit() or not 1 <= int(t) <= len(nodes):
                raise InputError(f"{path}:{n} {c}", t, f"a node of NODE PROPERTIES, 1..{len(nodes)}")
            ends.append(int(t))
        for f in tok[5:]:
            flag = f.upper()
            if flag in _UNSUPPORTED_FLAGS:
                raise InputError(f"{path}:{n} Flags", f, "no " + flag, _UNSUPPORTED_FLAGS[flag]
                                 + " is not modelled")
            if flag == "DAMAGE_TIME":
                warnings.append(f"{path.name}:{n} line {k} DAMAGE_TIME: MAP's timed line "
                                "failure is left out (fowtfd's mooring faults are its own, "
                                "[faults])")
            elif flag not in _OUTPUT_FLAGS and not _is_number(f):
                warnings.append(f"{path.name}:{n} line {k} flag {f}: not a MAP++ flag fowtfd "
                                "knows; ignored")
        lines.append((tok[1], length, ends[0], ends[1], n))

    options, angles = {}, []
    for n, raw in sec["SOLVER OPTIONS"][2:] if _has_headers(sec["SOLVER OPTIONS"]) \
            else sec["SOLVER OPTIONS"]:
        if raw[:1].isspace():
            warnings.append(f"{path.name}:{n} '{raw.strip()}': starts with a space, a comment "
                            "to MAP++ (ignored)")
            continue
        tok = raw.split()
        opt = tok[0].upper()
        if opt == "REPEAT":
            if len(tok) < 2:
                raise InputError(f"{path}:{n} repeat", None, "one angle or more [deg]")
            for t in tok[1:]:
                a = _num(path, n, t, "repeat")
                if not 0.0 < a % 360.0 < 360.0 or any(abs(math.remainder(a - b, 360.0)) < 1e-9
                                                      for b, _ in angles):
                    raise InputError(f"{path}:{n} repeat", t, "angles [deg] that are not "
                                     "multiples of 360 and differ from each other (mod 360)",
                                     "a copy would lie on a line already there")
                angles.append((a, n))
        elif opt == "REF_POSITION":
            ref = [_num(path, n, t, "ref_position") for t in tok[1:4]]
            if any(abs(r) > 0.0 for r in ref):
                raise InputError(f"{path}:{n} ref_position", ref, "0 0 0 (the vessel "
                                 "reference at the platform's origin)")
        elif opt == "LM_MODEL":
            warnings.append(f"{path.name}:{n} LM_MODEL: MAP's lumped-mass lines; fowtfd takes "
                            "the quasi-static catenary (and its own MoorDyn plant)")
        elif opt in _SOLVER_OPTIONS:
            options[tok[0]] = " ".join(tok[1:])
        else:
            warnings.append(f"{path.name}:{n} option {tok[0]}: not a MAP++ option fowtfd "
                            "knows; ignored")
    if angles:
        options["repeat"] = " ".join(f"{a:g}" for a, _ in angles)
    return _expand(path, types, nodes, lines, angles, options, warnings)


def _expand(path, types, nodes, lines, angles, options, warnings) -> MoorDynFile:
    """The points and lines with MAP++'s ``repeat`` copies (see the module)."""
    points, out = {}, []
    nn, nl = len(nodes), len(lines)
    for i, a in enumerate([0.0] + [a for a, _ in angles]):
        c, s = math.cos(math.radians(a)), math.sin(math.radians(a))
        for k, (kind, x, y, z, row) in enumerate(nodes, 1):
            pid = i * nn + k
            points[pid] = MoorDynPoint(pid, kind, (x * c + y * s, -x * s + y * c, z), row)
        for k, (lt, length, anch, fair, row) in enumerate(lines, 1):
            out.append(MoorDynLine(i * nl + k, lt, i * nn + anch, i * nn + fair, length, 0, row))
    return MoorDynFile(path=path, line_types=types, points=points, lines=tuple(out),
                       options=options, version=1, kind="MAP++", warnings=tuple(warnings))


def _has_headers(rows) -> bool:
    """SOLVER OPTIONS's two header rows (``Option``, ``(-)``), when the second is in
    parentheses."""
    return len(rows) >= 2 and rows[1][1].strip().startswith("(")
