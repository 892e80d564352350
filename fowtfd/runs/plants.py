"""This process's compiled plants, one per (configuration, mooring model, plant options), built on
first use and kept: what the campaign's tasks and the studies' engine runs share on a worker.

A plant's C library comes from fowtfd's on-disk cache (:mod:`fowtfd.codegen`), so a second
process pays only the load.  ``config_hash`` names a configuration by its content.
"""

from __future__ import annotations

import hashlib
import json
import time

from ..config import Config
from ..models.simulate import Plant
from ..models.simulate_moordyn import MoorDynPlant

__all__ = ["config_hash", "plant_for", "warm_plant", "clear_plants"]

_PLANTS: dict = {}              # (config hash, mooring, options) -> Plant


def config_hash(config: Config) -> str:
    """sha256 of the configuration's content (``to_dict`` without its ``source`` path)."""
    d = config.to_dict()
    d.pop("source", None)
    return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()


def plant_for(config, chash: str, mooring: str, options: tuple = ()):
    """This process's plant of this configuration, mooring model and plant options (keyword
    arguments of the plant's class as sorted ``(name, value)`` pairs; a campaign's tasks use
    none), built on first use and kept."""
    key = (chash, mooring, options)
    if key not in _PLANTS:
        if mooring == "moordyn":
            _PLANTS[key] = MoorDynPlant(config, **dict(options))
        else:
            _PLANTS[key] = Plant(config, **dict(options))
    return _PLANTS[key]


def warm_plant(config, chash: str, mooring: str, options: tuple = ()) -> float:
    """Build (load) the plant on this worker ahead of its first task; returns the seconds."""
    t0 = time.perf_counter()
    plant_for(config, chash, mooring, options)
    return time.perf_counter() - t0


def clear_plants() -> None:
    """Forget this process's plants (the tests' clean slate)."""
    _PLANTS.clear()
