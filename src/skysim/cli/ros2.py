"""``skysim ros2 bridge|standin|send|use-apf``: the ROS 2 bridge over DDS."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from skysim.cli.options import DEFAULT_DRONES, add_swarm_options, config_from_args, print_json
from skysim.errors import BackendUnavailable, InvalidInput
from skysim.ros2.params import FRAMES

SEND_WAIT_S = 20.0
"""How long ``send`` and ``use-apf`` wait for the bridge to subscribe and acknowledge, s."""

if TYPE_CHECKING:
    from skysim.config import Config
    from skysim.ros2.bridge import Bridge


def add(commands: argparse._SubParsersAction) -> None:
    """Register the ``ros2`` subcommand and its four commands."""
    parser = commands.add_parser(
        "ros2", help="the ROS 2 bridge over DDS (no ROS install needed)",
        description="SkySim on the paper's ROS 2 topics, spoken over Cyclone DDS: bridge "
                    "(planner + swarm controller), standin (a Gazebo stand-in), send (publish "
                    "a command), use-apf (switch the filter). Config section [ros2]: "
                    "cmd_vel_frame (body | world), odom_twist_frame, odom_stale_s. See "
                    "docs/ros2.md and docs/config.md.")
    sub = parser.add_subparsers(title="ros2 commands", metavar="WHAT",
                                parser_class=type(parser))
    _add_bridge(sub)
    _add_standin(sub)
    send = sub.add_parser("send", help="publish one command on /skysim/user_command")
    send.add_argument("text", metavar="TEXT")
    _ros_options(send)
    _wait_option(send)
    send.set_defaults(handler=handle_send)
    apf = sub.add_parser("use-apf", help="switch the bridge's filter (the paper's use_apf)")
    apf.add_argument("value", choices=["on", "off"])
    _ros_options(apf)
    _wait_option(apf)
    apf.set_defaults(handler=handle_use_apf)


def _wait_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--wait", type=float, default=SEND_WAIT_S, metavar="S",
                        help="seconds to wait for the bridge to subscribe and to acknowledge "
                             f"(default {SEND_WAIT_S:g}); exit 1 if it does not")


def _add_bridge(sub: argparse._SubParsersAction) -> None:
    bridge = sub.add_parser("bridge", help="fly commands from /skysim/user_command")
    add_swarm_options(bridge)
    _ros_options(bridge)
    bridge.add_argument("--filter", metavar="NAME", help="safety filter (default apf)")
    bridge.add_argument("--command", action="append", default=[], metavar="TEXT",
                        help="fly this first (repeatable)")
    bridge.add_argument("--once", action="store_true", help="exit after the --command texts")
    bridge.add_argument("--odom-timeout", type=float, default=10.0, metavar="S",
                        help="wait this long for every drone's odometry (default 10 s)")
    bridge.add_argument("--cmd-vel-frame", choices=FRAMES,
                        help="frame of the published cmd_vel: body (turned by each drone's "
                             "yaw; default) or world ([ros2] cmd_vel_frame)")
    bridge.add_argument("--odom-stale", type=float, metavar="S",
                        help="odometry older than this is stale: that drone is stopped and "
                             "given a wider berth (default 0.5 s, [ros2] odom_stale_s)")
    bridge.add_argument("--out", metavar="DIR", help="write the run report and recording here")
    bridge.add_argument("--json", action="store_true", help="print metrics.json at the end")
    bridge.set_defaults(handler=handle_bridge)


def _add_standin(sub: argparse._SubParsersAction) -> None:
    standin = sub.add_parser("standin", help="a Gazebo stand-in: odometry out, cmd_vel in")
    standin.add_argument("--drones", "-n", type=int, default=3, metavar="N")
    standin.add_argument("--positions", metavar="JSON|FILE", help="start positions")
    _ros_options(standin)
    standin.add_argument("--rate", type=float, default=50.0, help="physics rate, Hz")
    standin.add_argument("--lag", type=float, default=0.0, help="velocity lag, s")
    standin.add_argument("--duration", type=float, metavar="S", help="stop after S seconds")
    standin.add_argument("--yaw", metavar="DEG[,DEG...]", default="0",
                         help="each drone's fixed heading, degrees (one for all, or one per "
                              "drone; default 0)")
    standin.add_argument("--cmd-vel-frame", choices=FRAMES, default="body",
                         help="frame the drones read cmd_vel in: body (turned by their yaw, "
                              "as Gazebo and the Crazyflie; default) or world")
    standin.add_argument("--silence", action="append", default=[], metavar="DRONE@T0-T1",
                         help="publish no odometry for drone index DRONE (0-based, or 'all') "
                              "from T0 to T1 s after start, as a lost link (repeatable)")
    standin.set_defaults(handler=handle_standin)


def _ros_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--domain", type=int, metavar="ID",
                        help="DDS domain (default: ROS_DOMAIN_ID or 0)")
    parser.add_argument("--names", metavar="A,B,...",
                        help="drone names (default crazyflie, crazyflie2, ...)")


def _names(args: argparse.Namespace, n: int) -> list[str]:
    from skysim.ros2.names import drone_names

    given = getattr(args, "names", None)
    return drone_names(n, given.split(",") if given else None)


def _name_range(names: list[str], shown: int = 4) -> str:
    """The drones' names for one line: all of a few, else the first and the last."""
    if len(names) <= shown:
        return ", ".join(names)
    return f"{', '.join(names[:shown - 1])}, ..., {names[-1]}"


def handle_bridge(args: argparse.Namespace) -> int:
    import contextlib

    from skysim.cli.interrupts import interrupt_once
    from skysim.ros2.bridge import Bridge
    from skysim.ros2.dds import DdsSwarmLink
    from skysim.telemetry.run_recording import RunRecording

    config = _ros2_config(config_from_args(args), args)
    n = args.drones or DEFAULT_DRONES
    names = _names(args, n)
    out = Path(args.out) if args.out else None
    mcap = RunRecording(out / "recording.mcap", background=True) if out else None
    stream = sys.stderr if args.json else sys.stdout
    # SIGTERM stops a flight as Ctrl-C does, and a second one waits for the report
    with interrupt_once():
        with mcap or contextlib.nullcontext():
            bridge = Bridge(config, n, names=names, odom_timeout_s=args.odom_timeout,
                            link_factory=lambda names: DdsSwarmLink(names, args.domain),
                            attach=mcap.attach if mcap else None,
                            progress=lambda line: print(line, flush=True, file=stream))
            print(f"bridge up: {n} drones ({_name_range(names)}), listening on "
                  "/skysim/user_command, /skysim/use_apf", file=sys.stderr, flush=True)
            try:
                bridge.serve(args.command, once=args.once)
            except KeyboardInterrupt:
                print("bridge stopping: closing the links"
                      + (f", then writing the report to {out}" if out else ""),
                      file=sys.stderr, flush=True)
            finally:
                bridge.close()
        if out is not None:
            _write_bridge_report(out, bridge, config, args.json)
    outcomes = bridge.session.outcomes
    return 0 if outcomes and all(o.outcome == "converged" for o in outcomes) else 5


def _ros2_config(config: Config, args: argparse.Namespace) -> Config:
    """``config`` with the bridge's --cmd-vel-frame and --odom-stale applied (validated)."""
    from dataclasses import replace

    updates = {key: value for key, value in (("cmd_vel_frame", args.cmd_vel_frame),
                                             ("odom_stale_s", args.odom_stale))
               if value is not None}
    return replace(config, ros2=replace(config.ros2, **updates)).validate() if updates else config


def _write_bridge_report(out: Path, bridge: Bridge, config: Config, as_json: bool) -> None:
    """metrics.json, trajectory.csv and events.json of the bridge's flight, as `skysim run`."""
    from skysim.run import run_settings
    from skysim.telemetry.metrics import compute_metrics
    from skysim.telemetry.report import write_report

    recording = bridge.memory.recording()
    if recording.ticks == 0:
        return
    metrics = compute_metrics(recording, config.sim, config.apf)
    metrics.update(run_settings(config, bridge.session))
    write_report(out, recording, metrics, plots=False)
    if as_json:
        print_json(metrics)


def handle_standin(args: argparse.Namespace) -> int:
    from skysim.inputs import parse_positions
    from skysim.ros2.dds import DdsDroneLink
    from skysim.ros2.standin import run_standin, stop_on_sigterm
    from skysim.spawn import spawn_grid

    start = parse_positions(args.positions) if args.positions else spawn_grid(args.drones)
    if len(start) != args.drones:
        raise InvalidInput(f"--positions holds {len(start)} drones but --drones is "
                           f"{args.drones}")
    yaw = _yaw_rad(args.yaw, args.drones)
    silence = [_silence(text, args.drones) for text in args.silence]
    link = DdsDroneLink(_names(args, args.drones), args.domain)
    print(f"standin up: {args.drones} drones at {args.rate:g} Hz", file=sys.stderr, flush=True)
    try:
        run_standin(link, start, rate_hz=args.rate, velocity_lag_s=args.lag,
                    duration_s=args.duration, should_stop=stop_on_sigterm(), yaw_rad=yaw,
                    cmd_vel_frame=args.cmd_vel_frame, silence=silence)
    except KeyboardInterrupt:
        pass
    finally:
        link.close()
    return 0


def _yaw_rad(text: str, n: int) -> list[float]:
    """``--yaw DEG[,DEG...]`` as n headings, rad; a wrong count or word is InvalidInput."""
    import math

    try:
        degrees = [float(part) for part in text.split(",")]
    except ValueError:
        raise InvalidInput(f"--yaw must be degrees, e.g. 90 or 0,90,180; got {text!r}") from None
    if len(degrees) not in (1, n) or not all(map(math.isfinite, degrees)):
        raise InvalidInput(f"--yaw needs one finite heading or {n} (one per drone), got {text!r}")
    return [math.radians(d) for d in (degrees * n if len(degrees) == 1 else degrees)]


def _silence(text: str, n: int) -> tuple[int | None, float, float]:
    """``--silence DRONE@T0-T1`` as (index or None for all, T0 s, T1 s)."""
    try:
        drone, window = text.split("@")
        start, end = (float(part) for part in window.split("-"))
        index = None if drone == "all" else int(drone)
    except ValueError:
        raise InvalidInput(f"--silence must be DRONE@T0-T1 (e.g. 1@3-5 or all@7-9), got "
                           f"{text!r}") from None
    if index is not None and not 0 <= index < n:
        raise InvalidInput(f"--silence drone {index} is not one of 0..{n - 1}")
    if not 0 <= start < end:
        raise InvalidInput(f"--silence needs 0 <= T0 < T1, got {text!r}")
    return index, start, end


def _publish_once(topic: str, make: str, value: object, domain: int | None,
                  wait_s: float = SEND_WAIT_S) -> int:
    """Publish one message once a subscriber matched, and wait until it acknowledged it.
    A message nobody received is an error, never a silent exit 0: with 1000 drones on the
    domain, discovery alone can take seconds."""
    from cyclonedds.util import duration

    from skysim.ros2.dds import DdsNode, domain_id

    node = DdsNode(domain)
    try:
        writer = node.writer(topic, getattr(node.types, make))
        give_up = time.monotonic() + wait_s
        while not writer.get_matched_subscriptions():
            if time.monotonic() >= give_up:
                raise BackendUnavailable(f"nobody subscribes to {topic} on DDS domain "
                                         f"{domain_id(domain)} after {wait_s:g} s: is the "
                                         "bridge running there? (--domain, ROS_DOMAIN_ID)")
            time.sleep(0.05)
        writer.write(getattr(node.types, make)(value))
        left = max(give_up - time.monotonic(), 1.0)
        if not writer.wait_for_acks(duration(seconds=left)):
            raise BackendUnavailable(f"the subscriber on {topic} did not acknowledge the "
                                     f"message within {left:.1f} s")
    finally:
        node.close()
    return 0


def handle_send(args: argparse.Namespace) -> int:
    from skysim.ros2.names import COMMAND_TOPIC

    return _publish_once(COMMAND_TOPIC, "String_", args.text, args.domain, args.wait)


def handle_use_apf(args: argparse.Namespace) -> int:
    from skysim.ros2.names import USE_APF_TOPIC

    return _publish_once(USE_APF_TOPIC, "Bool_", args.value == "on", args.domain, args.wait)

