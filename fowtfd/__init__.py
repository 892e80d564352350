"""fowtfd: control-oriented modelling and mooring fault detection of floating offshore wind turbines.

Subpackages follow the workflow: :mod:`fowtfd.models` (symbolic physics in CasADi, the plant),
:mod:`fowtfd.identify` (hydrodynamic state-space models), :mod:`fowtfd.linearize` (the
wave-excited linear model, sweeps), :mod:`fowtfd.studies` (reports and case studies);
configuration in :mod:`fowtfd.config`.
"""

from .errors import ConfigError, ConvergenceError, FowtfdError, InputError

from .version import __version__

__all__ = ["ConfigError", "ConvergenceError", "FowtfdError", "InputError", "__version__",
           "linear_model", "sweep", "load_config"]


def __getattr__(name):
    """Lazy top-level API: ``fowtfd.linear_model(config, wind_speed)`` (the wave-excited linear
    model, :func:`fowtfd.linearize.linearize`), ``fowtfd.sweep(config, wind_speeds)``,
    ``fowtfd.load_config(path)``.  (``fowtfd.linearize`` is the subpackage.)"""
    # lazy: start-up time; ``import fowtfd`` (and every ``import fowtfd.x``, which runs this
    # file first) stays cheap: the linearize layer pulls in casadi, scipy and the models
    if name == "linear_model":
        from .linearize import linearize  # lazy: start-up time (see above)
        return linearize
    if name == "sweep":
        from .linearize import sweep  # lazy: start-up time (see above)
        return sweep
    if name == "load_config":
        from .config import load_config  # lazy: start-up time (see above)
        return load_config
    raise AttributeError(f"module 'fowtfd' has no attribute {name!r}")
