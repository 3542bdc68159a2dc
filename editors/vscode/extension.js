// @ts-check
// The Hindsight extension for VS Code: runs `hindsight lsp` and joins it to the editor.
//
// Plain JavaScript with no dependencies and no build step: client.js speaks the protocol, this file
// turns VS Code's events and provider calls into its messages and the answers into VS Code's types.
// Missions (*.spec), maps (*.map.yaml) and scenarios (*.scenario.yaml) get diagnostics, completion,
// hover, go to definition, quick fixes and the outline.
"use strict";

const vscode = require("vscode");
const { Client, CAPABILITIES } = require("./client");

// What the server sends, in LSP's shapes (only the fields this file reads).
/** @typedef {{ line: number, character: number }} LspPosition */
/** @typedef {{ start: LspPosition, end: LspPosition }} LspRange */
/** @typedef {{ uri: string, range: LspRange }} LspLocation */
/**
 * @typedef {{ range: LspRange, message: string, severity?: 1 | 2 | 3 | 4, source?: string, code?: string | number,
 *   relatedInformation?: { location: LspLocation, message: string }[] }} LspDiagnostic
 */
/**
 * @typedef {{ name: string, detail?: string, kind?: number, range: LspRange, selectionRange: LspRange,
 *   children?: LspSymbol[] }} LspSymbol
 */
/**
 * @typedef {{ label: string, kind?: number, detail?: string, sortText?: string, insertText?: string,
 *   insertTextFormat?: number }} LspCompletionItem
 */
/** @typedef {{ changes?: Record<string, { range: LspRange, newText: string }[]> }} LspWorkspaceEdit */
/** @typedef {{ title: string, edit?: LspWorkspaceEdit, isPreferred?: boolean }} LspCodeAction */

const SELECTOR = [
  { scheme: "file", pattern: "**/*.spec" },
  { scheme: "file", pattern: "**/*.map.yaml" },
  { scheme: "file", pattern: "**/*.scenario.yaml" },
];
/** @type {Record<number, vscode.DiagnosticSeverity>} */
const SEVERITY = {
  1: vscode.DiagnosticSeverity.Error,
  2: vscode.DiagnosticSeverity.Warning,
  3: vscode.DiagnosticSeverity.Information,
  4: vscode.DiagnosticSeverity.Hint,
};

/** @type {InstanceType<typeof Client> | null} */
let client = null;

/** @param {vscode.TextDocument} document */
function handled(document) {
  return vscode.languages.match(SELECTOR, document) > 0;
}

/** @param {LspRange} r */
function range(r) {
  return new vscode.Range(r.start.line, r.start.character, r.end.line, r.end.character);
}

/**
 * @param {vscode.Range} r
 * @returns {LspRange}
 */
function lspRange(r) {
  return {
    start: { line: r.start.line, character: r.start.character },
    end: { line: r.end.line, character: r.end.character },
  };
}

/** @param {LspLocation} found */
function location(found) {
  return new vscode.Location(vscode.Uri.parse(found.uri), range(found.range));
}

/** @param {LspDiagnostic} d */
function diagnostic(d) {
  const made = new vscode.Diagnostic(range(d.range), d.message, SEVERITY[d.severity || 1]);
  made.source = d.source;
  if (d.code !== undefined) made.code = d.code;
  if (d.relatedInformation) {
    made.relatedInformation = d.relatedInformation.map(
      (r) => new vscode.DiagnosticRelatedInformation(location(r.location), r.message)
    );
  }
  return made;
}

/**
 * @param {LspSymbol} s
 * @returns {vscode.DocumentSymbol}
 */
function symbol(s) {
  const kind = Math.max(0, (s.kind || 1) - 1); // LSP's SymbolKind counts from 1, VS Code's from 0
  const made = new vscode.DocumentSymbol(s.name, s.detail || "", kind, range(s.range), range(s.selectionRange));
  made.children = (s.children || []).map(symbol);
  return made;
}

/** @param {LspCompletionItem} item */
function completionItem(item) {
  const kind = Math.max(0, (item.kind || 1) - 1); // CompletionItemKind: the same shift
  const made = new vscode.CompletionItem(item.label, kind);
  made.detail = item.detail;
  made.sortText = item.sortText;
  if (item.insertText) {
    made.insertText = item.insertTextFormat === 2 ? new vscode.SnippetString(item.insertText) : item.insertText;
  }
  return made;
}

/** @param {LspWorkspaceEdit} edit */
function workspaceEdit(edit) {
  const made = new vscode.WorkspaceEdit();
  for (const [uri, edits] of Object.entries(edit.changes || {})) {
    for (const e of edits) made.replace(vscode.Uri.parse(uri), range(e.range), e.newText);
  }
  return made;
}

/** @param {vscode.TextDocument} document */
function textDocument(document) {
  return { uri: document.uri.toString() };
}

/**
 * @param {vscode.TextDocument} document
 * @param {vscode.Position} position
 */
function at(document, position) {
  return { textDocument: textDocument(document), position: { line: position.line, character: position.character } };
}

/** @param {vscode.ExtensionContext} context */
async function activate(context) {
  const settings = vscode.workspace.getConfiguration("hindsight");
  const command = settings.get("server.command", "hindsight");
  /** @type {string[]} */
  const args = settings.get("server.args", ["lsp"]);
  const output = vscode.window.createOutputChannel("Hindsight");
  const diagnostics = vscode.languages.createDiagnosticCollection("hindsight");
  const folder = vscode.workspace.workspaceFolders && vscode.workspace.workspaceFolders[0];
  const server = new Client(command, args, { cwd: folder ? folder.uri.fsPath : undefined });
  client = server;
  server.onStderr = (text) => output.append(text);
  server.onExit = (code) => output.appendLine(`hindsight lsp exited (${code})`);
  server.on("textDocument/publishDiagnostics", (/** @type {{ uri: string, diagnostics: LspDiagnostic[] }} */ params) => {
    diagnostics.set(vscode.Uri.parse(params.uri), params.diagnostics.map(diagnostic));
  });
  server.on("window/logMessage", (/** @type {{ message: string }} */ params) => output.appendLine(params.message));
  server.on("window/showMessage", (/** @type {{ message: string }} */ params) => vscode.window.showInformationMessage(params.message));
  try {
    server.start();
    await server.initialize(folder ? folder.uri.toString() : null, CAPABILITIES);
  } catch (error) {
    const reason = error instanceof Error ? error.message : String(error);
    vscode.window.showErrorMessage(`Hindsight: cannot start '${command} ${args.join(" ")}': ${reason}`);
    return;
  }

  /** @param {vscode.TextDocument} document */
  const open = (document) => {
    if (!handled(document)) return;
    server.notify("textDocument/didOpen", {
      textDocument: { uri: document.uri.toString(), languageId: document.languageId, version: document.version, text: document.getText() },
    });
  };
  vscode.workspace.textDocuments.forEach(open);
  context.subscriptions.push(
    output,
    diagnostics,
    vscode.workspace.onDidOpenTextDocument(open),
    vscode.workspace.onDidChangeTextDocument((event) => {
      if (!handled(event.document) || event.contentChanges.length === 0) return;
      server.notify("textDocument/didChange", {
        textDocument: { uri: event.document.uri.toString(), version: event.document.version },
        contentChanges: event.contentChanges.map((c) => ({ range: lspRange(c.range), rangeLength: c.rangeLength, text: c.text })),
      });
    }),
    vscode.workspace.onDidSaveTextDocument((document) => {
      if (handled(document)) server.notify("textDocument/didSave", { textDocument: textDocument(document) });
    }),
    vscode.workspace.onDidCloseTextDocument((document) => {
      if (!handled(document)) return;
      server.notify("textDocument/didClose", { textDocument: textDocument(document) });
      diagnostics.delete(document.uri);
    }),
    vscode.languages.registerCompletionItemProvider(SELECTOR, {
      async provideCompletionItems(document, position) {
        const found = await server.request("textDocument/completion", at(document, position));
        if (!found) return [];
        return (Array.isArray(found) ? found : found.items).map(completionItem);
      },
    }),
    vscode.languages.registerHoverProvider(SELECTOR, {
      async provideHover(document, position) {
        const found = await server.request("textDocument/hover", at(document, position));
        if (!found) return null;
        const text = typeof found.contents === "string" ? found.contents : found.contents.value;
        return new vscode.Hover(new vscode.MarkdownString(text), found.range ? range(found.range) : undefined);
      },
    }),
    vscode.languages.registerDefinitionProvider(SELECTOR, {
      async provideDefinition(document, position) {
        const found = await server.request("textDocument/definition", at(document, position));
        if (!found) return null;
        return Array.isArray(found) ? found.map(location) : location(found);
      },
    }),
    vscode.languages.registerCodeActionsProvider(
      SELECTOR,
      {
        async provideCodeActions(document, selected) {
          const found = await server.request("textDocument/codeAction", {
            textDocument: textDocument(document),
            range: lspRange(selected),
            context: { diagnostics: [] },
          });
          /** @type {LspCodeAction[]} */
          const actions = found || [];
          return actions.flatMap((a) => {
            if (!a.edit) return [];
            const action = new vscode.CodeAction(a.title, vscode.CodeActionKind.QuickFix);
            action.edit = workspaceEdit(a.edit);
            action.isPreferred = Boolean(a.isPreferred);
            return [action];
          });
        },
      },
      { providedCodeActionKinds: [vscode.CodeActionKind.QuickFix] }
    ),
    vscode.languages.registerDocumentSymbolProvider(SELECTOR, {
      async provideDocumentSymbols(document) {
        const found = await server.request("textDocument/documentSymbol", { textDocument: textDocument(document) });
        return (found || []).map(symbol);
      },
    })
  );
}

async function deactivate() {
  if (client) await client.stop();
  client = null;
}

module.exports = { activate, deactivate };
