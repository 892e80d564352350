"""``fowtfd config``: print the configuration in use."""

from __future__ import annotations

from ..config import load_config
from .common import add_common


def add_parser(sub) -> None:
    p = sub.add_parser("config", help="print the configuration in use",
                       description="Print the configuration (built-in default or --config FILE).")
    add_common(p)
    p.set_defaults(func=run)


def run(args) -> dict:
    return load_config(args.config).to_dict()
