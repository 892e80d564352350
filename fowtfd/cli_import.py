"""``fowtfd import openfast MODEL.fst --out DIR``: the command line of
:mod:`fowtfd.importers.openfast` (:func:`add_import_parser` adds it to the subparsers of
:func:`fowtfd.cli.build_parser`; the function follows :mod:`fowtfd.cli`'s convention)."""

from __future__ import annotations

import argparse
import sys

__all__ = ["add_import_parser"]

_HELP = """\
Read an OpenFAST deck (ElastoDyn, AeroDyn15, HydroDyn with WAMIT files, MoorDyn or MAP++, ServoDyn with
ROSCO's DISCON.IN) and write DIR/fowtfd.toml, every value annotated with the deck file and key it
came from, with the data files it needs (rotor_tables.h5 from a BEM over the AeroDyn blade and
polars, hydro.h5 from the WAMIT files, blade and tower mass CSVs) and DIR/import.json (files read,
readers, warnings). Then run any command with --config DIR/fowtfd.toml. What fowtfd cannot
represent (BeamDyn, SubDyn, several WAMIT bodies, MoorDyn bodies or rods, non-identical lines) is
an error naming the file and line; what it leaves out (flexible tower and blades, second-order
wave forces, ROSCO features) is a warning. DIR is written complete or not at all. See
docs/import_openfast.md."""


def _grid(spec: str, what: str):
    import numpy as np

    from .errors import InputError
    try:
        a, b, s = (float(v) for v in spec.split(":"))
    except ValueError:
        raise InputError(what, spec, "START:STOP:STEP") from None
    if not (s > 0 and b > a):
        raise InputError(what, spec, "STOP > START and STEP > 0")
    return np.arange(a, b + 1e-9, s)


def _cmd_import(args) -> dict:
    import numpy as np

    from .importers.openfast import import_openfast

    s = import_openfast(args.model, args.out, force=args.force,
                        tsr=_grid(args.tsr, "--tsr"),
                        pitch_rad=np.radians(_grid(args.pitch_deg, "--pitch-deg")),
                        identify=args.identify,
                        log=lambda m: print(m, file=sys.stderr, flush=True))
    for w in s["warnings"]:
        print(f"[import] warning: {w}", file=sys.stderr)
    s["_text"] = (f"wrote {s['config']} ({len(s['warnings'])} warnings, see "
                  f"{args.out}/import.json)")
    return s


def add_import_parser(sub) -> None:
    from .cli import _common

    p = sub.add_parser("import", help="import another tool's model as a fowtfd configuration",
                       description="Import a model deck of another tool.")
    isub = p.add_subparsers(dest="import_format", required=True, metavar="FORMAT")
    q = isub.add_parser("openfast", help="an OpenFAST deck (.fst)", description=_HELP,
                        formatter_class=argparse.RawDescriptionHelpFormatter)
    q.add_argument("model", metavar="MODEL.fst", help="the OpenFAST main input file")
    q.add_argument("--out", required=True, metavar="DIR", help="output folder (new or empty)")
    q.add_argument("--force", action="store_true", help="replace DIR if it is not empty")
    q.add_argument("--tsr", default="2:16:0.25", metavar="START:STOP:STEP",
                   help="tip-speed-ratio grid of the BEM table (default 2:16:0.25)")
    q.add_argument("--pitch-deg", default="-4:32:0.5", metavar="START:STOP:STEP",
                   help="pitch grid of the BEM table [deg] (default -4:32:0.5)")
    q.add_argument("--identify", action="store_true",
                   help="also fit the radiation and excitation models of the imported database "
                   "into DIR/ident.h5 ([platform] identification_file): about 4 min on the "
                   "VolturnUS-S, which every later command on DIR/fowtfd.toml then skips")
    _common(q)
    q.set_defaults(func=_cmd_import)
