"""The language server: LSP requests in, answers from `hindsight.analysis` out (the analysis Studio uses).

In: a client's messages (pygls reads and writes them; `command.py` runs it over stdio). Out:
diagnostics published on open, change and save of a spec, map or scenario (the command line's, with
code, range and hint; a problem in another file, such as a spec's map, is shown at the line that
names that file, with the other file's place as related information), and answers to completion,
hover, definition, code action and document symbol requests. Open documents are read from the
editor, not the disk, when a spec names them (an edited map is checked before it is saved). A changed
document is analysed in a worker thread, so the server keeps reading while it compiles, and a burst of
changes is analysed once at its latest text.
"""

from __future__ import annotations

import asyncio
import os
from pathlib import Path

from lsprotocol import types
from pygls.lsp.server import LanguageServer
from pygls.uris import from_fs_path, to_fs_path

import hindsight
from hindsight.analysis import queries
from hindsight.analysis.document import Analysis, Place, analyze, kind_of, read_confined
from hindsight.compiler.diagnostics import Diagnostic
from hindsight.lsp.positions import offset, span_range

_SEVERITY = {"error": types.DiagnosticSeverity.Error, "warning": types.DiagnosticSeverity.Warning}
_COMPLETION_KIND = {
    "region": types.CompletionItemKind.Value,
    "group": types.CompletionItemKind.Enum,
    "sensor": types.CompletionItemKind.Variable,
    "action": types.CompletionItemKind.Function,
    "custom": types.CompletionItemKind.Variable,
    "obstacle": types.CompletionItemKind.Value,
    "keyword": types.CompletionItemKind.Keyword,
    "setting": types.CompletionItemKind.Property,
    "template": types.CompletionItemKind.Snippet,
}
_SYMBOL_KIND = {
    "header": types.SymbolKind.Namespace,
    "setting": types.SymbolKind.Property,
    "group": types.SymbolKind.Array,
    "sentence": types.SymbolKind.String,
    "region": types.SymbolKind.Struct,
    "obstacle": types.SymbolKind.Object,
}


class HindsightServer(LanguageServer):
    """A pygls server that keeps the analysis of each open document's current text."""

    def __init__(self) -> None:
        super().__init__("hindsight", hindsight.__version__)
        self._analyses: dict[str, tuple[str, Analysis]] = {}  # uri -> (the text analysed, its analysis)
        self._running: set[str] = set()  # documents being analysed off the event loop
        self._stale: set[str] = set()  # ... and changed again meanwhile

    @property
    def encoding(self) -> str:
        return str(self.workspace.position_encoding or types.PositionEncodingKind.Utf16)

    def analysis(self, uri: str) -> Analysis | None:
        """Return the analysis of an open document's current text (None: not a file Hindsight reads)."""
        document = self.workspace.get_text_document(uri)
        path = to_fs_path(uri) or document.path
        if kind_of(path) is None:
            return None
        text = document.source
        kept = self._analyses.get(uri)
        if kept is None or kept[0] != text:
            kept = (text, analyze(path, text, self.read))
            self._analyses[uri] = kept
        return kept[1]

    def read(self, path: Path) -> str:
        """Read a file a spec names: the editor's text when it is open there, else the file."""
        uri = from_fs_path(os.path.abspath(path))
        if uri is not None and uri in self.workspace.text_documents:
            return self.workspace.get_text_document(uri).source
        return read_confined(path)

    def forget(self, uri: str) -> None:
        self._analyses.pop(uri, None)

    async def refresh(self, uri: str) -> None:
        """Analyse a changed document in a worker thread, then publish its diagnostics and its dependents'.

        Changes that arrive while it is analysed are coalesced: it is analysed once more, at its latest
        text, and only that is published (a burst of keystrokes costs two analyses, not one each).
        """
        if uri in self._running:
            self._stale.add(uri)
            return
        self._running.add(uri)
        try:
            while True:
                self._stale.discard(uri)
                if uri not in self.workspace.text_documents:
                    return  # closed meanwhile
                await asyncio.to_thread(self.analysis, uri)
                if uri not in self._stale:
                    break
            if uri not in self.workspace.text_documents:
                self.forget(uri)  # closed while it was analysed: its diagnostics are cleared
                return
            self.publish(uri)
            for other in self.dependents(uri):
                self.forget(other)
                self.publish(other)
        finally:
            self._running.discard(uri)

    def publish(self, uri: str) -> None:
        """Publish the diagnostics of an open document."""
        analysis = self.analysis(uri)
        found = [] if analysis is None else [self.diagnostic(analysis, d) for d in analysis.diagnostics]
        version = self.workspace.get_text_document(uri).version
        self.text_document_publish_diagnostics(
            types.PublishDiagnosticsParams(uri=uri, diagnostics=found, version=version)
        )

    def diagnostic(self, analysis: Analysis, diagnostic: Diagnostic) -> types.Diagnostic:
        """Return a compiler diagnostic as an LSP one, in this document (another file's at the anchor)."""
        text = analysis.source.text
        message = diagnostic.message + (f"\nhint: {diagnostic.hint}" if diagnostic.hint else "")
        source, span = diagnostic.source, diagnostic.span
        related = None
        if source is not None and span is not None and _same_file(source.path, analysis.source.path):
            where = span_range(text, span, self.encoding)
        else:
            where = span_range(text, analysis.anchor, self.encoding)
            if source is not None:
                shown = os.path.relpath(source.path, os.path.dirname(analysis.source.path) or ".")
                if span is not None:
                    line, col = source.line_col(span.start)
                    shown = f"{shown}:{line}:{col}"
                    related = [
                        types.DiagnosticRelatedInformation(
                            self.location(Place(source, span)), diagnostic.message
                        )
                    ]
                message = f"{shown}: {message}"
        return types.Diagnostic(
            range=where,
            message=message,
            severity=_SEVERITY[diagnostic.severity],
            code=diagnostic.code,
            source="hindsight",
            related_information=related,
        )

    def location(self, place: Place) -> types.Location:
        uri = from_fs_path(os.path.abspath(place.source.path)) or place.source.path
        return types.Location(uri, span_range(place.source.text, place.span, self.encoding))

    def dependents(self, uri: str) -> list[str]:
        """Return the other open documents whose analysis read this one (specs of an edited map)."""
        path = to_fs_path(uri)
        found = []
        for other, (_, analysis) in list(self._analyses.items()):
            if other != uri and path and any(_same_file(read, path) for read in analysis.reads):
                found.append(other)
        return found


def _same_file(first: str, second: str) -> bool:
    return os.path.normpath(os.path.abspath(first)) == os.path.normpath(os.path.abspath(second))


def build_server() -> HindsightServer:
    """Return the language server with every feature registered."""
    server = HindsightServer()

    @server.feature(types.TEXT_DOCUMENT_DID_OPEN)
    async def did_open(ls: HindsightServer, params: types.DidOpenTextDocumentParams) -> None:
        await server.refresh(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_CHANGE)
    async def did_change(ls: HindsightServer, params: types.DidChangeTextDocumentParams) -> None:
        await server.refresh(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_SAVE)
    async def did_save(ls: HindsightServer, params: types.DidSaveTextDocumentParams) -> None:
        server.forget(params.text_document.uri)  # a scenario reads its spec from the disk
        await server.refresh(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_CLOSE)
    def did_close(ls: HindsightServer, params: types.DidCloseTextDocumentParams) -> None:
        uri = params.text_document.uri
        readers = server.dependents(uri)  # the specs that read its text from the editor: now the disk
        server.forget(uri)
        server.text_document_publish_diagnostics(types.PublishDiagnosticsParams(uri=uri, diagnostics=[]))
        for other in readers:
            server.forget(other)
            server.publish(other)

    @server.feature(types.TEXT_DOCUMENT_COMPLETION, types.CompletionOptions())
    def completion(ls: HindsightServer, params: types.CompletionParams) -> types.CompletionList | None:
        found = _at(server, params.text_document.uri, params.position)
        if found is None:
            return None
        analysis, at = found
        items = []
        for number, item in enumerate(queries.completions(analysis, at)):
            items.append(
                types.CompletionItem(
                    label=item.label,
                    kind=_COMPLETION_KIND[item.kind],
                    detail=item.detail,
                    sort_text=f"{number:04d}",
                    insert_text=item.snippet,
                    insert_text_format=types.InsertTextFormat.Snippet if item.snippet else None,
                )
            )
        return types.CompletionList(is_incomplete=False, items=items)

    @server.feature(types.TEXT_DOCUMENT_HOVER)
    def hover(ls: HindsightServer, params: types.HoverParams) -> types.Hover | None:
        found = _at(server, params.text_document.uri, params.position)
        if found is None:
            return None
        analysis, at = found
        answer = queries.hover(analysis, at)
        if answer is None:
            return None
        content = types.MarkupContent(types.MarkupKind.Markdown, answer.markdown)
        return types.Hover(content, span_range(analysis.source.text, answer.span, server.encoding))

    @server.feature(types.TEXT_DOCUMENT_DEFINITION)
    def definition(ls: HindsightServer, params: types.DefinitionParams) -> types.Location | None:
        found = _at(server, params.text_document.uri, params.position)
        if found is None:
            return None
        place = queries.definition(*found)
        return server.location(place) if place is not None else None

    @server.feature(
        types.TEXT_DOCUMENT_CODE_ACTION,
        types.CodeActionOptions(code_action_kinds=[types.CodeActionKind.QuickFix]),
    )
    def code_action(ls: HindsightServer, params: types.CodeActionParams) -> list[types.CodeAction] | None:
        uri = params.text_document.uri
        analysis = server.analysis(uri)
        if analysis is None:
            return None
        text = analysis.source.text
        start = offset(text, params.range.start, server.encoding)
        end = offset(text, params.range.end, server.encoding)
        actions = []
        for fix in queries.fixes(analysis, start, end):
            edit = types.TextEdit(span_range(text, fix.span, server.encoding), fix.replacement)
            actions.append(
                types.CodeAction(
                    title=fix.title,
                    kind=types.CodeActionKind.QuickFix,
                    diagnostics=[server.diagnostic(analysis, fix.diagnostic)],
                    edit=types.WorkspaceEdit(changes={uri: [edit]}),
                    is_preferred=True,
                )
            )
        return actions

    @server.feature(types.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
    def document_symbol(
        ls: HindsightServer, params: types.DocumentSymbolParams
    ) -> list[types.DocumentSymbol]:
        analysis = server.analysis(params.text_document.uri)
        if analysis is None:
            return []
        text = analysis.source.text
        return [_symbol(text, symbol, server.encoding) for symbol in queries.symbols(analysis)]

    return server


def _at(server: HindsightServer, uri: str, where: types.Position) -> tuple[Analysis, int] | None:
    analysis = server.analysis(uri)
    if analysis is None:
        return None
    return analysis, offset(analysis.source.text, where, server.encoding)


def _symbol(text: str, symbol: queries.Symbol, encoding: str) -> types.DocumentSymbol:
    return types.DocumentSymbol(
        name=symbol.name,
        kind=_SYMBOL_KIND[symbol.kind],
        detail=symbol.detail or None,
        range=span_range(text, symbol.span, encoding),
        selection_range=span_range(text, symbol.selection, encoding),
        children=[_symbol(text, child, encoding) for child in symbol.children] or None,
    )
