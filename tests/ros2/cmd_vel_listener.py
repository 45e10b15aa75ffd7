"""A peer on the DDS wire, run as its own process: it records when each
``/{name}/cmd_vel`` message arrives (wall clock, ``time.monotonic()``) and writes the times
as JSON when it stops (SIGTERM or ``--duration``).

    python tests/ros2/cmd_vel_listener.py --name crazyflie --out times.json [--duration S]
        [--events events.json]   # also what /skysim/events carried (the bridge's events)

It prints "listening" on stderr once its reader exists, so a test can start the bridge.
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
import time

from skysim.ros2.dds import DdsNode
from skysim.ros2.names import EVENTS_TOPIC, cmd_vel_topic


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--name", default="crazyflie")
    parser.add_argument("--out", required=True)
    parser.add_argument("--duration", type=float, default=300.0)
    parser.add_argument("--events", help="also write what /skysim/events carried here")
    args = parser.parse_args()
    stop = {"now": False}
    signal.signal(signal.SIGTERM, lambda *_: stop.update(now=True))
    node = DdsNode()
    reader = node.reader(cmd_vel_topic(args.name), node.types.Twist_)
    events_reader = node.reader(EVENTS_TOPIC, node.types.String_)
    events: list[dict] = []
    print("listening", file=sys.stderr, flush=True)
    times: list[float] = []
    give_up = time.monotonic() + args.duration
    while not stop["now"] and time.monotonic() < give_up:
        got = [s for s in reader.take(N=64) if isinstance(s, node.types.Twist_)]
        now = time.monotonic()
        times.extend([now] * len(got))
        events += [json.loads(s.data) for s in events_reader.take(N=64)
                   if isinstance(s, node.types.String_)]
        time.sleep(0.001)
    with open(args.out, "w", encoding="utf-8") as file:
        json.dump(times, file)
    if args.events:
        with open(args.events, "w", encoding="utf-8") as file:
            json.dump(events, file)
    node.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
