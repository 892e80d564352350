"""``python -m fowtfd.config [--write | --check] [--json]``: the generated configuration files.

``--write`` writes ``fowtfd/data/default.toml`` and ``docs/configuration.md`` from the
declarations; ``--check`` (the default) exits 1 if either differs from what they give.  With
``--json`` one JSON object on stdout: ``{"written": [...]}`` or ``{"stale": [...]}``; errors as
``{"error": ..., "error_type": ...}`` with exit 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ..errors import FowtfdError
from .render import stale, write


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m fowtfd.config", description=__doc__.split("\n")[0])
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--write", action="store_true", help="write the default TOML and the docs")
    mode.add_argument("--check", action="store_true", help="exit 1 if either is out of date")
    ap.add_argument("--default-toml", type=Path, default=None,
                    help="the default TOML's path (default: the package's data/default.toml)")
    ap.add_argument("--docs", type=Path, default=None,
                    help="the reference page's path (default: docs/configuration.md of this tree)")
    ap.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    args = ap.parse_args(argv)
    try:
        if args.write:
            out = {"written": write(args.default_toml, args.docs)}
        else:
            out = {"stale": stale(args.default_toml, args.docs)}
    except (FowtfdError, OSError) as exc:
        if args.json:
            print(json.dumps({"error": str(exc), "error_type": type(exc).__name__}))
        else:
            print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(out))
    else:
        for key, paths in out.items():
            for p in paths:
                print(f"{key}: {p}", file=sys.stderr)
    return 1 if out.get("stale") else 0


if __name__ == "__main__":
    sys.exit(main())
