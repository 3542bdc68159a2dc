"""`hindsight studio [FOLDER] [--port N] [--no-browser]`: serve the Studio on 127.0.0.1.

In: the folder whose missions, maps and scenarios the Studio may open (default: the working
directory). Out: a local web server (uvicorn) on 127.0.0.1 only, and its URL with a fresh session
token printed on stdout (and opened in the browser unless --no-browser). Runs until interrupted.
"""

from __future__ import annotations

import argparse
import secrets
import sys
import threading
import webbrowser

from hindsight.compiler.options import memory_option, timeout_option

HOST = "127.0.0.1"  # never another interface: the token is the only guard on the files


def add_parser(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `studio` subcommand and its options."""
    parser = subparsers.add_parser(
        "studio", help="write, check, synthesize, simulate and play missions in the browser"
    )
    parser.add_argument(
        "folder", metavar="FOLDER", nargs="?", default=".", help="the folder to work in (default: .)"
    )
    parser.add_argument(
        "--port", type=_port, default=8765, help="the port on 127.0.0.1 (default 8765; 0 picks a free one)"
    )
    parser.add_argument("--no-browser", action="store_true", help="print the URL only, do not open a browser")
    parser.add_argument(  # numeric options are read as every command reads them (hindsight/common.py)
        "--timeout",
        type=timeout_option,
        default=120.0,
        metavar="SECONDS",
        help="stop a solve or run after this long",
    )
    parser.add_argument(
        "--max-memory",
        type=memory_option,
        default=4096,
        metavar="MB",
        help="the memory a solve or run may use",
    )


def _port(text: str) -> int:
    if not text.isdigit() or not 0 <= int(text) <= 65535:
        raise argparse.ArgumentTypeError(f"not a port number: '{text}'")
    return int(text)


def run(args: argparse.Namespace) -> int:
    """Serve the Studio until interrupted; return the exit code."""
    import socket

    import uvicorn

    from hindsight.studio.files import FileRefused, Folder
    from hindsight.studio.jobs import Jobs
    from hindsight.studio.server import create_app

    try:
        folder = Folder.at(args.folder)
    except FileRefused as refused:
        print(f"hindsight studio: error: {refused}", file=sys.stderr)
        return 2
    token = secrets.token_urlsafe(24)
    jobs = Jobs(timeout=args.timeout, max_memory=args.max_memory)
    app = create_app(folder, token, jobs)
    listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        listener.bind((HOST, args.port))
    except OSError as error:
        print(
            f"hindsight studio: error: cannot listen on {HOST}:{args.port}: {error.strerror}", file=sys.stderr
        )
        return 2
    port = listener.getsockname()[1]
    url = f"http://{HOST}:{port}/?token={token}"
    print(f"Hindsight Studio on {folder.root}\n  {url}\n(Ctrl-C stops it)", flush=True)
    if not args.no_browser:
        threading.Timer(0.5, lambda: webbrowser.open(url)).start()
    config = uvicorn.Config(app, log_level="warning", lifespan="on")
    server = uvicorn.Server(config)
    try:
        server.run(sockets=[listener])
    finally:
        jobs.shutdown()
    return 0


def main(argv: list[str] | None = None) -> int:
    """Run `hindsight studio` alone (also `python -m hindsight.studio_command`)."""
    parser = argparse.ArgumentParser(prog="hindsight")
    add_parser(parser.add_subparsers(dest="command", required=True))
    return run(parser.parse_args(["studio", *(sys.argv[1:] if argv is None else argv)]))


if __name__ == "__main__":
    sys.exit(main())
