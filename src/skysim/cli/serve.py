"""``skysim serve``: the browser ground station around one live session."""

from __future__ import annotations

import argparse
import socket
import sys
import threading
import webbrowser

from skysim.cli.options import add_swarm_options, config_from_args
from skysim.errors import BackendUnavailable, InvalidInput

LOCAL_HOSTS = ("127.0.0.1", "localhost")


def add(commands: argparse._SubParsersAction) -> None:
    """Register the ``serve`` subcommand."""
    parser = commands.add_parser(
        "serve", help="the browser ground station (live 3D swarm, commands, drawing, plots)",
        description="Start a local web app around one live swarm flying at 20 Hz in real "
                    "time; open the printed address in a browser. Binds 127.0.0.1 unless "
                    "--host says otherwise. API docs: /api/openapi.json.")
    parser.add_argument("--host", default="127.0.0.1",
                        help="address to bind (default 127.0.0.1: this machine only)")
    parser.add_argument("--port", type=int, default=8765, help="port (default 8765)")
    add_swarm_options(parser)
    parser.add_argument("--filter", metavar="NAME", help="safety filter: apf (default), none")
    parser.add_argument("--backend", metavar="NAME", help="backend: kinematic (default)")
    parser.add_argument("--time-scale", type=float, default=1.0, metavar="X",
                        help="simulated seconds per wall second (default 1: real time)")
    parser.add_argument("--open", action="store_true", help="open the page in a browser")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Build the live session and the app, then serve until interrupted."""
    try:
        import uvicorn

        from skysim.web.app import create_app
    except ImportError as error:
        raise BackendUnavailable(f"skysim serve needs {error.name}, which is not installed: "
                                 "pip install 'skysim[web]'") from None
    from skysim.inputs import parse_positions
    from skysim.web.controls import apply_settings
    from skysim.web.live import LiveSession

    _check_port(args.host, args.port)
    config = config_from_args(args)
    positions = parse_positions(args.positions) if args.positions else None
    n = args.drones or (len(positions) if positions is not None else 10)
    live = LiveSession(config, n, positions=positions)
    apply_settings(live, {"time_scale": args.time_scale})
    hosts = ("*",) if args.host in ("0.0.0.0", "::") else (*LOCAL_HOSTS, args.host)
    app = create_app(live, allowed_hosts=hosts)
    url = f"http://{'127.0.0.1' if hosts == ('*',) else args.host}:{args.port}/"
    print(f"SkySim ground station: {url}  ({live.session.n} drones; Ctrl-C to stop)",
          file=sys.stderr)
    if args.host not in LOCAL_HOSTS:
        print(f"warning: bound to {args.host}: anyone who can reach it can command the swarm",
              file=sys.stderr)
    if args.open:
        threading.Timer(1.0, webbrowser.open, (url,)).start()
    uvicorn.run(app, host=args.host, port=args.port, log_level="warning",
                ws_max_size=64 * 1024)
    return 0


def _check_port(host: str, port: int) -> None:
    """Refuse a bad or busy port up front, with a one-line reason."""
    if not 0 < port < 65536:
        raise InvalidInput(f"--port must be in 1..65535, got {port}")
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as uvicorn does
        try:
            probe.bind((host, port))
        except OSError as error:
            raise InvalidInput(f"cannot listen on {host}:{port}: {error.strerror}; "
                               "try another --port") from None
