"""Language server latency: from an edit sent by a real client to the diagnostics published for it.

A pygls client starts `python -m hindsight lsp` over stdio, opens a spec, and sends edits that break
and fix one sentence in turn; each latency is the wall time from sending the change to receiving the
`publishDiagnostics` of that version. The peer, measured in the same run on the same texts, is the
compiler itself in this process (`compiler.pipeline.compile_source`, what `hindsight compile` runs):
the ratio is what the protocol and the analysis add. A burst sends the edits at once, as fast typing
does; the server coalesces them, so the last one's diagnostics come after about two analyses.
Specs: firefighting.spec, and bench/compile.py's generated specs of 100 and 1,000 sentences.
Out: a Markdown table on stdout.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from lsprotocol import types  # noqa: E402 - after making the repository importable
from pygls.lsp.client import LanguageClient  # noqa: E402
from pygls.uris import from_fs_path  # noqa: E402

from bench.compile import grid_map, spec_text  # noqa: E402
from hindsight.compiler.diagnostics import CompileError  # noqa: E402
from hindsight.compiler.pipeline import compile_source  # noqa: E402
from hindsight.compiler.source import Source  # noqa: E402


class _Versions:
    """The events of one document, by version."""

    def __init__(self, events: Published, uri: str) -> None:
        self.events, self.uri = events, uri

    def __getitem__(self, version: int) -> asyncio.Event:
        return self.events[(self.uri, version)]

    def __setitem__(self, version: int, event: asyncio.Event) -> None:
        self.events.setdefault((self.uri, version), event)


def compile_seconds(path: Path, text: str) -> float:
    start = time.perf_counter()
    with contextlib.suppress(CompileError):
        compile_source(Source(str(path), text))
    return time.perf_counter() - start


Published = dict[tuple[str, int], asyncio.Event]


def listen(client: LanguageClient) -> Published:
    """Return the events set when the diagnostics of a (uri, version) are published."""
    published: Published = {}

    @client.feature(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
    def on_published(params: types.PublishDiagnosticsParams) -> None:
        if params.version is not None:
            published.setdefault((params.uri, params.version), asyncio.Event()).set()

    return published


async def edits(
    client: LanguageClient, events: Published, path: Path, text: str, line: int, count: int
) -> list[float]:
    """Open the text, then break and fix its `line` `count` times; return each change's latency."""
    uri = from_fs_path(str(path)) or str(path)
    published = _Versions(events, uri)
    published[1] = asyncio.Event()
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(types.TextDocumentItem(uri, "hindsight", 1, text))
    )
    await published[1].wait()
    original = text.split("\n")[line]
    seconds = []
    for version in range(2, count + 2):
        broken = version % 2 == 0
        new, old = ("Visit nowhere", original) if broken else (original, "Visit nowhere")
        end = types.Position(line, len(old))
        change = types.TextDocumentContentChangePartial(
            range=types.Range(types.Position(line, 0), end), text=new
        )
        published[version] = asyncio.Event()
        start = time.perf_counter()
        client.text_document_did_change(
            types.DidChangeTextDocumentParams(
                types.VersionedTextDocumentIdentifier(version=version, uri=uri), [change]
            )
        )
        await published[version].wait()
        seconds.append(time.perf_counter() - start)
    return seconds


async def burst(
    client: LanguageClient, events: Published, path: Path, text: str, line: int, count: int
) -> float:
    """Send `count` edits of `line` at once (typing); return the time to the last version's diagnostics."""
    uri = from_fs_path(str(path)) or str(path)
    published = _Versions(events, uri)
    base = 1000  # versions above those of `edits`
    published[base + count] = asyncio.Event()
    original = text.split("\n")[line]
    written = original
    start = time.perf_counter()
    for version in range(base + 1, base + count + 1):
        new = original if version % 2 == 0 else "Visit nowhere"
        change = types.TextDocumentContentChangePartial(
            range=types.Range(types.Position(line, 0), types.Position(line, len(written))), text=new
        )
        client.text_document_did_change(
            types.DidChangeTextDocumentParams(
                types.VersionedTextDocumentIdentifier(version=version, uri=uri), [change]
            )
        )
        written = new
    await published[base + count].wait()
    return time.perf_counter() - start


async def measure(count: int) -> list[tuple[str, int, float, float, float]]:
    rows = []
    with tempfile.TemporaryDirectory() as directory:
        folder = Path(directory)
        (folder / "maps").mkdir()
        (folder / "maps" / "firefighting.map.yaml").write_text(
            (ROOT / "specs" / "maps" / "firefighting.map.yaml").read_text(encoding="utf-8"), encoding="utf-8"
        )
        (folder / "grid.map.yaml").write_text(grid_map(), encoding="utf-8")
        texts = [("firefighting.spec", (ROOT / "specs" / "firefighting.spec").read_text(encoding="utf-8"))]
        texts += [(f"generated_{n}.spec", spec_text(n)) for n in (100, 1_000)]
        client = LanguageClient("bench", "1")
        events = listen(client)
        await client.start_io(sys.executable, "-m", "hindsight", "lsp")
        await client.initialize_async(types.InitializeParams(capabilities=types.ClientCapabilities()))
        client.initialized(types.InitializedParams())
        for name, text in texts:
            path = folder / name
            path.write_text(text, encoding="utf-8")
            lines = text.split("\n")
            line = next(i for i, words in enumerate(lines) if words.startswith(("Visit ", "Go to ")))
            latencies = await edits(client, events, path, text, line, count)
            together = await burst(client, events, path, text, line, count)
            peers = []
            for version in range(2, count + 2):
                edited = list(lines)
                if version % 2 == 0:
                    edited[line] = "Visit nowhere"
                peers.append(compile_seconds(path, "\n".join(edited)))
            sentences = sum(
                1 for words in text.split("---", 1)[1].split("\n") if words.strip() and words[0] != "#"
            )
            rows.append((name, sentences, statistics.median(latencies), statistics.median(peers), together))
        await client.shutdown_async(None)
        client.exit(None)
        await client.stop()  # type: ignore[no-untyped-call]
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--edits", type=int, default=20, help="edits per spec (default 20)")
    args = parser.parse_args(argv)
    rows = asyncio.run(measure(args.edits))
    print(
        f"median of {args.edits} edits (break, fix, ...) per spec; a burst: {args.edits} edits sent at once\n"
    )
    print(
        "| spec | sentences | edit -> diagnostics (ms) | compile in process (ms) | ratio "
        "| burst -> last diagnostics (ms) | burst / edit |"
    )
    print("|---|---|---|---|---|---|---|")
    for name, sentences, latency, peer, together in rows:
        print(
            f"| {name} | {sentences} | {latency * 1000:.1f} | {peer * 1000:.1f} | {latency / peer:.2f} "
            f"| {together * 1000:.1f} | {together / latency:.2f} |"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
