"""The ``fowtfd`` command line (the console script ``fowtfd = "fowtfd.cli:main"``).

:mod:`.main` holds the top parser, the dispatch table and the JSON contract; :mod:`.common` the
shared options; one module per command (``add_parser(sub)``, ``run(args) -> dict``) and the
:mod:`.study` package one module per study.  See docs/cli.md.
"""

from .main import build_parser, main

__all__ = ["build_parser", "main"]
