import pytest

from skysim.config import Config, config_from_dict, load_config
from skysim.errors import ConfigError


def test_defaults_are_the_papers():
    config = Config()
    assert (config.apf.kp, config.apf.krep, config.apf.r_min, config.apf.v_max) == (
        1.0, 2.0, 0.8, 0.5)
    assert config.sim.rate_hz == 20.0 and config.sim.goal_tolerance_m == 0.1
    assert config.sim.collision_distance_m == pytest.approx(0.11)
    fence = config.geofence
    assert (fence.x_min, fence.x_max, fence.z_min, fence.z_max) == (-10, 10, 0.2, 5.0)


def test_toml_overrides_fields(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('filter = "none"\nseed = 7\n[apf]\nr_min = 1\nv_max = 0.3\n')
    config = load_config(path)
    assert config.filter == "none" and config.seed == 7
    assert config.apf.r_min == 1.0 and config.apf.v_max == 0.3 and config.apf.kp == 1.0


@pytest.mark.parametrize(
    ("data", "message"),
    [({"apf": {"v_max": -1.0}}, "apf.v_max must be > 0"),
     ({"apf": {"speed": 1.0}}, "unknown field apf.speed"),
     ({"apf": {"kp": "fast"}}, "apf.kp must be float"),
     ({"apf": {"kp": float("nan")}}, "apf.kp must be finite"),
     ({"colour": "red"}, "unknown config key 'colour'"),
     ({"geofence": {"x_min": 5.0, "x_max": 1.0}}, "geofence.x_min must be below"),
     ({"sim": {"rate_hz": 0}}, "sim.rate_hz must be > 0"),
     ({"sim": 3}, r"\[sim\] must be a table")],
)
def test_bad_fields_are_named(data, message):
    with pytest.raises(ConfigError, match=message):
        config_from_dict(data)


def test_unreadable_and_malformed_files(tmp_path):
    with pytest.raises(ConfigError, match="cannot read config"):
        load_config(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[apf\n")
    with pytest.raises(ConfigError, match="not valid TOML"):
        load_config(bad)


def test_the_documented_config_loads_and_equals_the_defaults(tmp_path):
    from pathlib import Path

    doc = (Path(__file__).parents[2] / "docs" / "config.md").read_text()
    block = doc.split("```toml\n", 1)[1].split("```", 1)[0]
    path = tmp_path / "doc.toml"
    path.write_text(block)
    assert load_config(path) == Config()


def test_registry_lists_valid_names_and_lazy_adapters_fail_clearly():
    from skysim.errors import BackendUnavailable, UnknownName
    from skysim.registry import Registry

    registry = Registry("widget")
    registry.register("a")(lambda: "made a")
    registry.register_lazy("b", "skysim_no_such_module:make")
    registry.register_lazy("c", "json:dumps")
    assert registry.create("a") == "made a"
    assert registry.create("c", [1]) == "[1]"
    assert registry.names() == ["a", "b", "c"]
    with pytest.raises(UnknownName, match="unknown widget 'z'; valid: a, b, c"):
        registry.create("z")
    with pytest.raises(BackendUnavailable, match="widget 'b' needs skysim_no_such_module"):
        registry.create("b")


def test_sim_start_is_hover_or_ground_and_a_wrong_one_is_named(tmp_path):
    assert Config().sim.start == "hover"
    path = tmp_path / "c.toml"
    path.write_text('[sim]\nstart = "ground"\n')
    assert load_config(path).sim.start == "ground"
    with pytest.raises(ConfigError, match="sim.start must be one of hover, ground, got 'air'"):
        config_from_dict({"sim": {"start": "air"}})
    with pytest.raises(ConfigError, match="sim.start must be str"):
        config_from_dict({"sim": {"start": 0}})
