"""The configuration's declarations: the shipped TOML and the docs page are what they generate, the
loaded default is the one before the schema, field by field, and the validator's messages."""

import dataclasses
import json
import tomllib
from pathlib import Path

import pytest

from fowtfd import ConfigError, InputError
from fowtfd.config import (PAPER_SEA, SECTIONS, Config, ControllerConfig, LinearizeConfig,
                           ObserverConfig, SeaState, default_config_path, load_config)
from fowtfd.config.render import docs_path, render_markdown, render_toml, stale, toml_value
from fowtfd.config.schema import kind_of, param, section, specs

DATA = Path(__file__).parent / "data"


def test_shipped_default_toml_is_the_rendered_one():
    """``fowtfd/data/default.toml`` is generated: ``python -m fowtfd.config --write``."""
    assert default_config_path().read_text() == render_toml()


def test_configuration_docs_are_up_to_date():
    """``docs/configuration.md`` is generated: ``python -m fowtfd.config --write``."""
    assert docs_path().read_text() == render_markdown()
    assert stale() == []


#: fields added after the snapshot, each off by default (its default given): the explicit
#: pitch-gain schedule of ``fowtfd tune`` (issue 30); ROSCO's pitch actuator, AeroDyn's tower
#: drag, the rotor's tilt moment in shear and the coned blades' mass (issue 26)
ADDED_SINCE_V0 = {"controller": {"pitch_schedule_deg": (), "pitch_kp_s": (), "pitch_ki": (),
                                 "pitch_actuator": "none", "pitch_actuator_corner_rad_s": 1.5708,
                                 "pitch_actuator_damping": 0.707,
                                 # issue 30: ROSCO's Fl_Mode 1 beside 2 (2, as before)
                                 "floating_feedback_signal": "rotational"},
                  "rotor": {"shear_tilt_moment": False},
                  # issue 28: the excitation model at the sea's heading, off = the database's
                  "linearize": {"excitation_heading": "database"},
                  "platform": {"rotor_cog_with_cone": False, "tower_drag_elevation_m": (),
                               "tower_drag_diameter_m": (), "tower_drag_coefficient": ()}}
#: sections added after the snapshot, rigid/off by default: the tower's and the blades' bending
#: modes (issue 27)
SECTIONS_ADDED_SINCE_V0 = {"tower": ("fore_aft_modes", "side_side_modes"),
                           "blades": ("flap_modes", "edge_modes")}
#: sections added after the snapshot whose "off" is not 0: the sea's directions and swell (issue
#: 28): long-crested (one direction), heading 0, no swell
SECTIONS_OFF_SINCE_V0 = {"sea": {"heading_deg": 0.0, "directions": 1, "swell_hs_m": 0.0,
                                 "current_speed_m_s": 0.0},   # issue 28: no current
                         # issue 28: the wind's direction and the nacelle's yaw, off
                         "yaw": {"mode": "off", "wind_direction_deg": 0.0,
                                 "nacelle_yaw_deg": 0.0,
                                 # the yawed rotor's in-plane loads, off
                                 "inplane_loads": "off"}}
#: fields added after the snapshot with a value, unused by the default: the nacelle accelerometer
#: (read only from a flexible tower's plant, issue 27)
ADDED_WITH_DEFAULTS = {"sensors": {"accelerometer_std_m_s2": 0.01, "accelerometer_sample_s": 0.1}}


def test_loaded_default_is_unchanged_field_by_field():
    """``load_config()`` against its ``to_dict()`` before the declarations (commit c6cf154):
    the same values, types (int/float) and order, and every sequence a tuple."""
    d = load_config().to_dict()
    before = json.loads((DATA / "default_config_v0.json").read_text())
    for sec, names in ADDED_SINCE_V0.items():      # new fields: off by default, nothing else
        for name, off in names.items():
            assert d[sec].pop(name) == off
    for sec, names in ADDED_WITH_DEFAULTS.items():   # new instruments, read only when present
        for name, value in names.items():
            assert d[sec].pop(name) == value
    for sec, off in SECTIONS_ADDED_SINCE_V0.items():  # new sections: off by default
        added = d.pop(sec)
        assert all(added[name] == 0 for name in off), added
    for sec, off in SECTIONS_OFF_SINCE_V0.items():
        added = d.pop(sec)
        assert all(added[name] == value for name, value in off.items()), added
    assert json.dumps(d) == json.dumps(before)

    def lists(x):
        return (isinstance(x, list) or any(lists(v) for v in x.values()) if isinstance(x, dict)
                else isinstance(x, list) or (isinstance(x, tuple) and any(lists(v) for v in x)))
    assert not lists(d)


def test_dataclass_defaults_are_the_shipped_defaults():
    """One declaration: constructing the sections directly gives the loaded default (the TOML and
    the dataclasses disagreed on observer.states and the minimum-pitch table before)."""
    assert Config() == dataclasses.replace(load_config(), source="built-in default")
    assert ObserverConfig().states == 45
    assert len(ControllerConfig().min_pitch_table_wind_m_s) == 7


def test_rendered_toml_reads_back_as_the_defaults():
    data = tomllib.loads(render_toml())
    assert list(data) == list(SECTIONS)
    for name, cls in SECTIONS.items():
        assert list(data[name]) == [f.name for f in dataclasses.fields(cls)]
        assert cls(**data[name]) == cls()
        for key, value in data[name].items():
            default = getattr(cls(), key)
            assert type(value) is (list if isinstance(default, tuple) else type(default)), key


def test_every_field_is_declared():
    for cls in (*SECTIONS.values(), SeaState):
        for f, spec in specs(cls):
            assert spec.doc and spec.source, f"{cls.SECTION}.{f.name}"
            assert kind_of(f) in ("number", "int", "bool", "str", "numbers", "matrix")
            if kind_of(f) in ("number", "numbers", "matrix"):
                assert spec.unit, f"{cls.SECTION}.{f.name} has no unit"


@pytest.mark.parametrize("value, text", [
    (1e-9, "1.0e-9"), (2.76696e9, "2.76696e9"), (10.0e6, "1.0e7"), (7.8e-05, "7.8e-5"),
    (325700.0, "325700.0"), (0.001, "0.001"), (-1.0, "-1.0"), (3, "3"), (True, "true"),
    ("", '""'), ((), "[]"), (((1.0, 2.0),), "[[1.0, 2.0]]")])
def test_toml_values_read_back_exactly(value, text):
    assert toml_value(value) == text
    def as_toml(v):
        return [as_toml(x) for x in v] if isinstance(v, tuple) else v
    back = tomllib.loads(f"x = {text}")["x"]
    assert back == as_toml(value) and type(back) is type(as_toml(value))


@pytest.mark.parametrize("section_name, key, value, message", [
    ("environment", "gravity_m_s2", 0.0, "environment.gravity_m_s2 = 0.0 is not allowed: > 0.0"),
    ("mooring", "max_strain", 2.0, "mooring.max_strain = 2.0 is not allowed: <= 1.0"),
    ("mooring", "max_strain", 0.0, "mooring.max_strain = 0.0 is not allowed: > 0.0 and <= 1.0"),
    ("rotor", "n_blades", 0, "rotor.n_blades = 0 is not allowed: an integer >= 1"),
    ("controller", "rated_rotor_speed_rpm", 5.0,
     "controller.rated_rotor_speed_rpm = 5.0 is not allowed: > 6.0"),
    ("controller", "above_rated", "x",
     "controller.above_rated = 'x' is not allowed: 'constant_power' or 'constant_torque'"),
    ("controller", "min_pitch_table_deg", (0.0, 40.0, 1.0, 1.0, 1.0, 1.0, 1.0),
     "controller.min_pitch_table_deg = 40.0 is not allowed: <= 30.0"),
    ("platform", "column_wall_thickness_m", 4.0,
     "platform.column_wall_thickness_m = 4.0 is not allowed: <= 3.75"),
    ("plant", "substeps", 65, "plant.substeps = 65 is not allowed: an integer in [1, 64]"),
    ("sensors", "gnss_sample_s", 0.0,
     "sensors.gnss_sample_s = 0.0 is not allowed: > 0.0 and <= 60.0"),
    ("sensors", "tension_cells", 1, "sensors.tension_cells = 1 is not allowed: true or false"),
    ("observer", "states", -3, "observer.states = -3 is not allowed: 0 (the full model) or a "
     "number of states in [1, 10000]"),
    ("linearize", "drag_tolerance", 0.0,
     "linearize.drag_tolerance = 0.0 is not allowed: >= 1e-09 and <= 0.1"),
])
def test_declared_ranges_name_the_field_value_and_range(section_name, key, value, message):
    cfg = load_config()
    with pytest.raises(InputError) as exc:
        dataclasses.replace(getattr(cfg, section_name), **{key: value})
    assert str(exc.value) == message


def test_bad_field_in_a_file_is_a_config_error(tmp_path):
    f = tmp_path / "c.toml"
    f.write_text("[sensors]\nwave_preview = \"sonar\"\n")
    with pytest.raises(ConfigError, match=r"sensors.wave_preview = 'sonar' is not allowed: "
                       r"'perfect' \(the paper's\), 'radar' or 'none'"):
        load_config(f)


def test_paper_sea_is_the_one_source():
    from fowtfd.models.simulate import Plant, simulate
    from fowtfd.models.waves import jonswap, wave_components
    from fowtfd.observer import DEFAULT_TUNING
    import inspect

    assert (PAPER_SEA.hs_m, PAPER_SEA.tp_s, PAPER_SEA.gamma) == (2.66, 7.42, 3.3)
    lin = LinearizeConfig()
    assert (lin.drag_sea_hs_m, lin.drag_sea_tp_s, lin.drag_sea_gamma) == \
        (PAPER_SEA.hs_m, PAPER_SEA.tp_s, PAPER_SEA.gamma)
    for fn in (Plant.run, simulate, jonswap, wave_components):
        assert inspect.signature(fn).parameters["gamma"].default == PAPER_SEA.gamma
    s = load_config().sensors
    assert (DEFAULT_TUNING.rotor_speed_std, DEFAULT_TUNING.surge_std) == \
        (s.rotor_speed_std_rad_s, s.gnss_horizontal_std_m)
    with pytest.raises(InputError, match="sea.hs_m"):
        SeaState(hs_m=-1.0)


def test_a_section_needs_every_field_declared():
    with pytest.raises(TypeError, match="not declared"):
        @section("bad")
        class Bad:
            x: float = 1.0
    with pytest.raises(TypeError, match="immutable"):
        param([1.0], unit="m", doc="d", source="s")


def test_write_default_and_check_cli(tmp_path, capsys):
    from fowtfd.config.__main__ import main

    toml, docs = tmp_path / "d.toml", tmp_path / "c.md"
    assert main(["--check", "--json", "--default-toml", str(toml), "--docs", str(docs)]) == 1
    assert json.loads(capsys.readouterr().out) == {"stale": [str(toml), str(docs)]}
    assert main(["--write", "--json", "--default-toml", str(toml), "--docs", str(docs)]) == 0
    assert json.loads(capsys.readouterr().out) == {"written": [str(toml), str(docs)]}
    assert toml.read_text() == render_toml() and docs.read_text() == render_markdown()
    assert main(["--json", "--default-toml", str(toml), "--docs", str(docs)]) == 0
    assert json.loads(capsys.readouterr().out) == {"stale": []}
