"""`hindsight lsp`: the language server over stdio, for VS Code, Neovim, Emacs and any LSP client.

In: LSP messages on stdin. Out: LSP messages on stdout (and nothing else there: anything printed
while it serves goes to stderr). Runs until the client sends exit or closes stdin; the exit code is
0. docs/editors.md shows each editor's set-up.
"""

from __future__ import annotations

import argparse
import os
import sys
from typing import BinaryIO, cast

DESCRIPTION = (
    "Serve the Language Server Protocol over stdin and stdout, for VS Code, Neovim, Emacs and any LSP "
    "client: diagnostics, hover, completion, go to definition, quick fixes and the outline of missions, "
    "maps and scenarios (docs/editors.md)."
)


def add_parser(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `lsp` subcommand."""
    parser = subparsers.add_parser(
        "lsp", help="the language server (LSP over stdio) for editors", description=DESCRIPTION
    )
    parser.add_argument(
        "--stdio", action="store_true", help="speak over stdin and stdout (the default and only transport)"
    )


def run(args: argparse.Namespace) -> int:
    """Serve one client over stdio until it exits; return the exit code."""
    from hindsight.lsp.server import build_server

    stdin = sys.stdin.buffer
    real = sys.__stdout__
    assert real is not None
    real.flush()
    # pygls closes the stream it wrote to at exit: give it its own descriptor of stdout.
    stdout = cast(BinaryIO, os.fdopen(os.dup(real.fileno()), "wb"))
    saved = sys.stdout
    sys.stdout = sys.stderr  # a stray print must not corrupt the protocol stream
    try:
        build_server().start_io(stdin, stdout)
    finally:
        sys.stdout = saved
    return 0
