"""Inflow: turbulent wind fields (generated or read from TurbSim), reduced to the rotor-effective
wind speed the rotor model takes (:mod:`.turbulence`, :mod:`.bts`, :mod:`.wind`)."""

from .turbulence import (IEC_I_REF, TurbulenceSpec, WindField, generate_field, iec_sigma,
                         length_scale, rotor_points)

__all__ = ["IEC_I_REF", "TurbulenceSpec", "WindField", "generate_field", "iec_sigma",
           "length_scale", "rotor_points"]
