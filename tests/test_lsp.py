"""`hindsight lsp` end to end: a real LSP client (pytest-lsp) talks to `python -m hindsight lsp` over stdio.

One server for the module (start-up is most of the time); each test opens its own copy of a mission
or map, so the tests do not depend on each other's edits.
"""

from __future__ import annotations

import asyncio
import shutil
import sys
from collections.abc import AsyncIterator, Callable
from pathlib import Path

import pytest
import pytest_lsp
from lsprotocol import types
from pygls.uris import from_fs_path
from pytest_lsp import ClientServerConfig, LanguageClient, client_capabilities

from hindsight.analysis.queries import gr1_lines, sentence_lines
from hindsight.compiler.pipeline import compile_file

SPECS = Path(__file__).resolve().parent.parent / "specs"
PUBLISHED = types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS
pytestmark = pytest.mark.asyncio(loop_scope="module")


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("missions")
    shutil.copytree(SPECS / "maps", root / "maps")
    shutil.copy(SPECS / "firefighting.spec", root / "firefighting.spec")
    return root


@pytest_lsp.fixture(  # type: ignore[untyped-decorator]
    scope="module", config=ClientServerConfig(server_command=[sys.executable, "-m", "hindsight", "lsp"])
)
async def client(lsp_client: LanguageClient) -> AsyncIterator[None]:
    result = await lsp_client.initialize_session(
        types.InitializeParams(capabilities=client_capabilities("visual-studio-code"))
    )
    lsp_client.initialized_result = result  # type: ignore[attr-defined]
    yield
    await lsp_client.shutdown_session()


async def open_document(client: LanguageClient, path: Path, text: str) -> list[types.Diagnostic]:
    """Open a document and return the diagnostics the server publishes for it."""
    waiting = client.protocol.wait_for_notification_async(PUBLISHED)
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(types.TextDocumentItem(uri(path), "hindsight", 1, text))
    )
    params = await waiting
    assert params.uri == uri(path)
    return list(params.diagnostics)


async def change(
    client: LanguageClient, path: Path, version: int, edit: types.TextEdit
) -> list[types.Diagnostic]:
    """Send one incremental change and return the diagnostics published after it."""
    waiting = client.protocol.wait_for_notification_async(PUBLISHED)
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            types.VersionedTextDocumentIdentifier(version=version, uri=uri(path)),
            [types.TextDocumentContentChangePartial(range=edit.range, text=edit.new_text)],
        )
    )
    params = await waiting
    assert params.uri == uri(path) and params.version == version
    return list(params.diagnostics)


def uri(path: Path) -> str:
    found = from_fs_path(str(path))
    assert isinstance(found, str)
    return found


def at(text: str, needle: str, within: int = 0) -> types.Position:
    """The position of `needle` (the first, plus `within` characters) in an ASCII text."""
    offset = text.index(needle) + within
    line = text.count("\n", 0, offset)
    return types.Position(line, offset - (text.rfind("\n", 0, offset) + 1))


def mission(folder: Path, name: str) -> tuple[Path, str]:
    path = folder / f"{name}.spec"
    shutil.copy(folder / "firefighting.spec", path)
    return path, path.read_text(encoding="utf-8")


async def test_initialize_announces_every_feature(client: LanguageClient) -> None:
    result: types.InitializeResult = client.initialized_result  # type: ignore[attr-defined]
    capabilities = result.capabilities
    assert result.server_info is not None and result.server_info.name == "hindsight"
    assert capabilities.completion_provider is not None
    assert capabilities.hover_provider and capabilities.definition_provider
    assert capabilities.code_action_provider and capabilities.document_symbol_provider


async def test_an_error_is_published_at_its_range_in_one_change(client: LanguageClient, folder: Path) -> None:
    path, text = mission(folder, "typo")
    opened = await open_document(client, path, text)
    assert not [d for d in opened if d.severity == types.DiagnosticSeverity.Error]
    start = at(text, "Visit deck", len("Visit "))
    end = types.Position(start.line, start.character + len("deck"))
    [diagnostic] = await change(client, path, 2, types.TextEdit(types.Range(start, end), "dek"))
    assert diagnostic.range == types.Range(start, types.Position(start.line, start.character + 3))
    assert diagnostic.code == "unknown-name" and diagnostic.severity == types.DiagnosticSeverity.Error
    assert diagnostic.message == "unknown name 'dek'\nhint: did you mean 'deck'?"

    actions = await client.text_document_code_action_async(
        types.CodeActionParams(
            types.TextDocumentIdentifier(uri(path)),
            diagnostic.range,
            types.CodeActionContext(diagnostics=[diagnostic]),
        )
    )
    assert actions is not None
    [action] = actions
    assert isinstance(action, types.CodeAction) and action.title == "Change 'dek' to 'deck'"
    assert action.edit is not None and action.edit.changes is not None
    [edit] = action.edit.changes[uri(path)]
    assert edit.range == diagnostic.range and edit.new_text == "deck"
    fixed = await change(client, path, 3, edit)
    assert not [d for d in fixed if d.severity == types.DiagnosticSeverity.Error]


async def test_completion_lists_the_regions_of_the_map(client: LanguageClient, folder: Path) -> None:
    path, text = mission(folder, "complete")
    await open_document(client, path, text)
    result = await client.text_document_completion_async(
        types.CompletionParams(
            types.TextDocumentIdentifier(uri(path)), at(text, "Go to kitchen", len("Go to "))
        )
    )
    assert isinstance(result, types.CompletionList)
    labels = {item.label: item for item in result.items}
    regions = ["porch", "deck", "living", "kitchen", "bedroom", "hallway"]  # maps/firefighting.map.yaml
    assert all(labels[name].kind == types.CompletionItemKind.Value for name in regions)
    assert {"person", "fire", "pick_up", "carrying_item"} <= set(labels)
    assert "fireplace" not in labels  # an obstacle is no name of the language
    start = await client.text_document_completion_async(
        types.CompletionParams(types.TextDocumentIdentifier(uri(path)), at(text, "Go to kitchen"))
    )
    assert isinstance(start, types.CompletionList)
    templates = [item for item in start.items if item.kind == types.CompletionItemKind.Snippet]
    assert "Visit ${1:region}" in {item.insert_text for item in templates}


async def test_definition_of_a_region_lands_on_its_polygon(client: LanguageClient, folder: Path) -> None:
    path, text = mission(folder, "define")
    await open_document(client, path, text)
    found = await client.text_document_definition_async(
        types.DefinitionParams(types.TextDocumentIdentifier(uri(path)), at(text, "Go to kitchen", 8))
    )
    assert isinstance(found, types.Location)
    map_path = folder / "maps" / "firefighting.map.yaml"
    assert found.uri == uri(map_path)
    lines = map_path.read_text(encoding="utf-8").split("\n")
    assert lines[found.range.start.line] == "  - name: kitchen"
    assert lines[found.range.start.line + 1].lstrip().startswith("points:")

    group_path = folder / "groups.spec"
    group_text = (
        "map: maps/example1.map.yaml\nsensors: []\nactions: []\n---\nGroup Rooms is r0, r1\nVisit all Rooms\n"
    )
    await open_document(client, group_path, group_text)
    group = await client.text_document_definition_async(
        types.DefinitionParams(types.TextDocumentIdentifier(uri(group_path)), at(group_text, "all Rooms", 5))
    )
    assert isinstance(group, types.Location)
    assert group.uri == uri(group_path) and group.range.start == at(group_text, "Rooms")


async def test_hover_shows_what_a_sentence_means_its_gr1_and_a_name(
    client: LanguageClient, folder: Path
) -> None:
    path, text = mission(folder, "hover")
    await open_document(client, path, text)
    compilation = compile_file(path)

    async def hover(needle: str, within: int) -> str:
        found = await client.text_document_hover_async(
            types.HoverParams(types.TextDocumentIdentifier(uri(path)), at(text, needle, within))
        )
        assert found is not None and isinstance(found.contents, types.MarkupContent)
        return found.contents.value

    def index(start: str) -> int:
        [found] = [s.index for s in compilation.spec.sentences if s.text.startswith(start)]
        return found

    radio = await hover("Do radio if and only if", 1)
    assert radio.split("\n")[1:] == sentence_lines(compilation, index("Do radio if and only if"))
    assert "*sys safety*: what the robot keeps true at every step\n```\nperson' <-> radio'\n```" in radio
    deck = await hover("Visit deck", 1)
    assert deck.startswith("**Visit deck**\n\n*sys liveness*: what the robot makes true again and again")
    assert "\ndeck\n" in deck  # the goal as written: the region is a proposition
    encoded = [line for line in gr1_lines(compilation.spec, index("Visit deck")) if line]
    assert "\n".join(encoded) in deck and "bit0" in encoded[-1]  # then as the solver reads it
    name = await client.text_document_hover_async(
        types.HoverParams(types.TextDocumentIdentifier(uri(path)), at(text, "Go to kitchen", 7))
    )
    assert name is not None and isinstance(name.contents, types.MarkupContent)
    assert name.contents.value.startswith("**kitchen**: region of")
    assert name.range == types.Range(at(text, "kitchen"), at(text, "kitchen", len("kitchen")))


async def test_symbols_are_the_header_and_the_sentences(client: LanguageClient, folder: Path) -> None:
    path, text = mission(folder, "outline")
    await open_document(client, path, text)
    found = await client.text_document_document_symbol_async(
        types.DocumentSymbolParams(types.TextDocumentIdentifier(uri(path)))
    )
    assert found is not None
    header, *sentences = found
    assert isinstance(header, types.DocumentSymbol) and header.name == "header"
    assert [child.name for child in header.children or []] == [
        "map", "sensors", "actions", "customs", "dialect", "initial", "encoding"
    ]  # fmt: skip
    assert len(sentences) == len(compile_file(path).spec.sentences)
    assert sentences[0].name == "s1: Environment starts with false"


async def test_a_broken_map_gets_the_map_readers_diagnostics(client: LanguageClient, folder: Path) -> None:
    path = folder / "maps" / "broken.map.yaml"
    text = "regions:\n  - name: a\n    points: [[0, 0], [1, 0]]\n"
    [diagnostic] = await open_document(client, path, text)
    assert diagnostic.code == "too-few-points"
    assert diagnostic.range.start.line == 2


async def test_a_scenario_gets_the_checks_of_run(client: LanguageClient, folder: Path) -> None:
    shutil.copy(SPECS / "firefighting.scenario.yaml", folder / "firefighting.scenario.yaml")
    path = folder / "firefighting.scenario.yaml"
    text = path.read_text(encoding="utf-8").replace("start: porch", "start: cellar")
    [diagnostic] = await open_document(client, path, text)
    assert diagnostic.severity == types.DiagnosticSeverity.Error
    assert diagnostic.range == types.Range(at(text, "cellar"), at(text, "cellar", len("cellar")))
    result = await client.text_document_completion_async(
        types.CompletionParams(types.TextDocumentIdentifier(uri(path)), at(text, "cellar"))
    )
    assert isinstance(result, types.CompletionList)
    assert {"porch", "kitchen", "person"} <= {item.label for item in result.items}


async def test_a_burst_of_changes_ends_with_the_last_ones_diagnostics(
    client: LanguageClient, folder: Path
) -> None:
    path, text = mission(folder, "burst")
    await open_document(client, path, text)
    start = at(text, "Visit deck", len("Visit "))
    typed = ["d", "de", "dec", "deck", "deckx", "deck", "dec", "de", "dek"]  # typing, then a typo
    written = "deck"
    for version, word in enumerate(typed, 2):
        end = types.Position(start.line, start.character + len(written))
        client.text_document_did_change(
            types.DidChangeTextDocumentParams(
                types.VersionedTextDocumentIdentifier(version=version, uri=uri(path)),
                [types.TextDocumentContentChangePartial(range=types.Range(start, end), text=word)],
            )
        )
        written = word
    last = len(typed) + 1
    while True:  # every publication before the last version's may be skipped, none may be wrong
        params = await client.protocol.wait_for_notification_async(PUBLISHED)
        if params.uri == uri(path) and params.version == last:
            break
    [diagnostic] = params.diagnostics
    assert diagnostic.message == "unknown name 'dek'\nhint: did you mean 'deck'?"
    assert diagnostic.range == types.Range(start, types.Position(start.line, start.character + 3))


async def test_an_open_map_is_read_from_the_editor_and_its_specs_follow(
    client: LanguageClient, folder: Path
) -> None:
    map_path = folder / "maps" / "edited.map.yaml"
    shutil.copy(folder / "maps" / "firefighting.map.yaml", map_path)
    path, text = mission(folder, "follows")
    text = text.replace("maps/firefighting.map.yaml", "maps/edited.map.yaml")
    opened = await open_document(client, path, text)
    assert not [d for d in opened if d.severity == types.DiagnosticSeverity.Error]

    async def both(send: Callable[[], None]) -> dict[str, list[types.Diagnostic]]:
        """Send a notification about the map; return what is published next for the map and the spec."""
        for key in (uri(map_path), uri(path)):
            client.diagnostics.pop(key, None)  # pytest-lsp's client keeps the last publication per file
        send()
        for _ in range(3000):
            if uri(map_path) in client.diagnostics and uri(path) in client.diagnostics:
                return {key: list(client.diagnostics[key]) for key in (uri(map_path), uri(path))}
            await asyncio.sleep(0.02)
        raise AssertionError("the map's and the spec's diagnostics were not both published within 60 s")

    map_text = map_path.read_text(encoding="utf-8")
    item = types.TextDocumentItem(uri(map_path), "yaml", 1, map_text)
    await both(lambda: client.text_document_did_open(types.DidOpenTextDocumentParams(item)))
    # break the map in the editor, unsaved: the spec is checked again against the editor's text
    broken = map_text.replace("[[0, 0], [4, 0], [4, 3], [0, 3]]", "[[0, 0], [4, 0]]")  # the porch
    line = map_text.split("\n").index("    points: [[0, 0], [4, 0], [4, 3], [0, 3]]")
    changed = types.DidChangeTextDocumentParams(
        types.VersionedTextDocumentIdentifier(version=2, uri=uri(map_path)),
        [types.TextDocumentContentChangeWholeDocument(text=broken)],
    )
    published = await both(lambda: client.text_document_did_change(changed))
    [in_map] = published[uri(map_path)]
    assert in_map.code == "too-few-points" and in_map.range.start.line == line
    [in_spec] = published[uri(path)]
    assert in_spec.code == "too-few-points"
    named = "maps/edited.map.yaml"
    assert in_spec.range == types.Range(at(text, named), at(text, named, len(named)))
    assert in_spec.message.startswith(f"{named}:{line + 1}:")
    assert in_spec.related_information is not None
    [related] = in_spec.related_information
    assert related.location.uri == uri(map_path) and related.location.range.start.line == line
    # closing the map without saving it: the spec is checked against the file on disk again
    closed = types.DidCloseTextDocumentParams(types.TextDocumentIdentifier(uri(map_path)))
    cleared = await both(lambda: client.text_document_did_close(closed))
    assert cleared[uri(map_path)] == []
    assert not [d for d in cleared[uri(path)] if d.severity == types.DiagnosticSeverity.Error]
