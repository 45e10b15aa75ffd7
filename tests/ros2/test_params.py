"""The [ros2] config section: frames and the odometry watchdog's threshold."""

from __future__ import annotations

import pytest

from skysim.config import Config, config_from_dict, load_config
from skysim.errors import ConfigError
from skysim.ros2.params import Ros2Params


def test_defaults_body_frames_and_half_a_second():
    assert Config().ros2 == Ros2Params("body", "body", 0.5)


def test_toml_section_is_read(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('[ros2]\ncmd_vel_frame = "world"\nodom_stale_s = 2\n')
    params = load_config(path).ros2
    assert params.cmd_vel_frame == "world" and params.odom_stale_s == 2.0
    assert params.odom_twist_frame == "body"


@pytest.mark.parametrize(
    ("data", "message"),
    [({"cmd_vel_frame": "map"}, r"^ros2.cmd_vel_frame must be one of body, world, got 'map'$"),
     ({"odom_twist_frame": "odom"}, "ros2.odom_twist_frame must be one of body, world"),
     ({"odom_stale_s": 0}, r"^ros2.odom_stale_s must be > 0, got 0.0$"),
     ({"odom_stale_s": "soon"}, "ros2.odom_stale_s must be float"),
     ({"stale": 1.0}, "unknown field ros2.stale; valid: cmd_vel_frame")],
)
def test_bad_values_are_one_line_errors_naming_the_field(data, message):
    with pytest.raises(ConfigError, match=message):
        config_from_dict({"ros2": data})


def test_bridge_flags_override_the_section():
    from skysim.cli import build_parser
    from skysim.cli.ros2 import _ros2_config

    args = build_parser().parse_args(["ros2", "bridge", "--cmd-vel-frame", "world",
                                      "--odom-stale", "1.5"])
    params = _ros2_config(Config(), args).ros2
    assert (params.cmd_vel_frame, params.odom_stale_s) == ("world", 1.5)
    args = build_parser().parse_args(["ros2", "bridge", "--odom-stale", "-1"])
    with pytest.raises(ConfigError, match="ros2.odom_stale_s"):
        _ros2_config(Config(), args)
