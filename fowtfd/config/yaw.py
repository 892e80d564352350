"""Configuration section ``[yaw]``: the wind's direction and the nacelle's yaw (issue 28).

Off by default (``mode = "off"``): the wind blows along +x and the rotor's axis is the platform's
x axis, the paper's model, bit for bit.  ``"fixed"``: the wind along ``wind_direction_deg``, the
nacelle held at ``nacelle_yaw_deg`` on the platform; ``"follow"``: the same, and in the
time-domain plant a yaw controller turns the nacelle towards the wind
(:mod:`fowtfd.models.rotor.yaw`, docs/wind_direction.md).

Signs are OpenFAST's, in its frame (x downwind of the default wind, z up): ``wind_direction_deg``
is InflowWind's ``PropagationDir`` (the direction the wind travels, positive rotating from +x
towards **-y**), ``nacelle_yaw_deg`` ElastoDyn's ``NacYaw`` (positive about +z, from +x towards
**+y**).  A nacelle aligned with a wind of ``PropagationDir = d`` on an unyawed platform has
``NacYaw = -d``.
"""

from __future__ import annotations

from ..errors import InputError
from .schema import param, section

__all__ = ["YawConfig"]

_IFW = ("OpenFAST InflowWind PropagationDir: \"Direction of wind propagation (meteorological "
        "rotation from aligned with X (positive rotates towards -Y) -- degrees)\"")
_ROSCO = "ROSCO 2.6.0 DISCON.IN (docs/source/api_change.rst, 'Updated yaw control')"


@section("yaw", note="Wind direction and the nacelle's yaw (fowtfd.models.rotor.yaw, "
         "docs/wind_direction.md).  mode = \"off\" (the default) is the paper's wind along +x "
         "with the rotor facing it; signs are OpenFAST's (PropagationDir, NacYaw).")
class YawConfig:
    """The wind direction, the nacelle's yaw on the platform and its yaw controller."""

    mode: str = param(
        "off", unit="", choices=("off", "fixed", "follow"),
        doc="off: wind along +x, rotor along the platform's x (the paper's); fixed: the wind "
        "along wind_direction_deg, the nacelle at nacelle_yaw_deg; follow: as fixed, and the "
        "plant's yaw controller turns the nacelle into the wind",
        source="off: the paper's model (one wind direction, the rotor facing it)")
    wind_direction_deg: float = param(
        0.0, unit="deg", lo=-180.0, hi=180.0,
        doc="the direction the wind travels, OpenFAST's PropagationDir (positive from +x "
        "towards -y)", bound="0 when mode = off", source=f"0: the paper's wind along +x; {_IFW}")
    nacelle_yaw_deg: float = param(
        0.0, unit="deg", lo=-180.0, hi=180.0,
        doc="the nacelle's yaw on the platform, ElastoDyn's NacYaw (positive about +z); "
        "follow: its value at the operating point (the linear model's) and the plant's start",
        bound="0 when mode = off",
        source="0: the rotor along the platform's x axis; ElastoDyn NacYaw (its sign)")
    inplane_loads: str = param(
        "off", unit="", choices=("off", "bem"),
        doc="the yawed rotor's in-plane hub loads (side force, tilt and yaw moments of a rotor "
        "whose wind is skewed from its shaft by the yaw error and the tilt): off, the thrust "
        "along the shaft only (the cosine model); bem, from the rotor table's yaw_loads "
        "(azimuth-resolved BEM with Pitt and Peters' skewed wake, fowtfd.models.rotor.yawload)",
        bound="off when mode = off",
        source="off: the cosine model of part 1; bem: docs/wind_direction.md, against OpenFAST "
        "st12_wd30_loads / st16_wd20_loads")
    dead_band_deg: float = param(
        8.0, unit="deg", lo=0.0, hi=45.0,
        doc="follow: the nacelle yaws only while the filtered yaw error exceeds this",
        source=f"{_ROSCO}: Y_ErrThresh = 4.0 8.0 deg (below/above Y_uSwitch; Y_uSwitch = 0 uses "
        "one value); 8 deg taken")
    filter_time_constant_s: float = param(
        5.57, unit="s", lo=0.0, hi=600.0, lo_open=True,
        doc="follow: time constant of the first-order low-pass filter on the yaw error",
        source=f"{_ROSCO}: F_YawErr = 0.17952 rad/s corner frequency, 1/0.17952 = 5.57 s")
    rate_deg_s: float = param(
        0.5, unit="deg/s", lo=0.0, hi=10.0, lo_open=True,
        doc="follow: the nacelle's yaw rate while it yaws",
        source=f"{_ROSCO}: Y_Rate = 0.00870 rad/s = 0.498 deg/s")

    def _check_relations(self):
        if self.mode == "off":
            for name in ("wind_direction_deg", "nacelle_yaw_deg"):
                if getattr(self, name) != 0.0:
                    raise InputError(f"yaw.{name}", getattr(self, name),
                                     "0 when yaw.mode = 'off'",
                                     "set yaw.mode = 'fixed' or 'follow' to turn the wind "
                                     "or the nacelle")
            if self.inplane_loads != "off":
                raise InputError("yaw.inplane_loads", self.inplane_loads,
                                 "'off' when yaw.mode = 'off'",
                                 "set yaw.mode = 'fixed' or 'follow' for the yawed rotor's loads")

    @property
    def on(self) -> bool:
        """Whether the wind direction and nacelle yaw are modelled (``mode != "off"``)."""
        return self.mode != "off"
