// @ts-check
// Drive `hindsight lsp` with the extension's own client (client.js), from Node alone.
//
// Usage: node smoke.js JOB.json. The job names the server command, a document (uri, text), an edit to
// send after opening it, and positions to ask completion and definition at. Prints one JSON object:
// the server's capabilities, the diagnostics published after the open and after the edit, the
// completion labels, the definition and the code actions at the first diagnostic after the edit.
"use strict";

const fs = require("fs");
const { Client, CAPABILITIES } = require("../client.js");

async function main() {
  const job = JSON.parse(fs.readFileSync(process.argv[2], "utf8"));
  const client = new Client(job.command[0], job.command.slice(1), { cwd: job.cwd });
  let stderr = "";
  client.onStderr = (text) => { stderr += text; };
  /** @type {{ uri: string, version?: number, diagnostics: any[] }[]} */
  const published = [];
  /** @type {(() => void) | null} */
  let wake = null;
  client.on("textDocument/publishDiagnostics", (/** @type {(typeof published)[number]} */ params) => {
    published.push(params);
    if (wake) wake();
  });
  /**
   * The diagnostics published for a version of a document, when they come.
   * @param {string} uri
   * @param {number} version
   * @returns {Promise<any[]>}
   */
  const next = (uri, version) => new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error("no diagnostics within 60 s: " + stderr)), 60000);
    const look = () => {
      const found = published.find((p) => p.uri === uri && p.version === version);
      if (found) { clearTimeout(timer); wake = null; resolve(found.diagnostics); } else { wake = look; }
    };
    look();
  });
  client.start();
  const initialized = await client.initialize(job.rootUri, CAPABILITIES);
  const document = { uri: job.uri };
  client.notify("textDocument/didOpen", { textDocument: { uri: job.uri, languageId: "hindsight", version: 1, text: job.text } });
  const opened = await next(job.uri, 1);
  client.notify("textDocument/didChange", {
    textDocument: { uri: job.uri, version: 2 },
    contentChanges: [job.change],
  });
  const changed = await next(job.uri, 2);
  const completion = await client.request("textDocument/completion", { textDocument: document, position: job.completionAt });
  const definition = await client.request("textDocument/definition", { textDocument: document, position: job.definitionAt });
  const actions = changed.length === 0 ? [] : await client.request("textDocument/codeAction", {
    textDocument: document,
    range: changed[0].range,
    context: { diagnostics: [changed[0]] },
  });
  await client.stop();
  const items = Array.isArray(completion) ? completion : completion.items;
  process.stdout.write(JSON.stringify({
    capabilities: initialized.capabilities,
    opened: opened,
    changed: changed,
    completion: items.map((/** @type {{ label: string, kind?: number }} */ item) => ({ label: item.label, kind: item.kind })),
    definition: definition,
    actions: actions,
  }) + "\n");
}

main().catch((error) => {
  process.stderr.write(String(error && error.stack || error) + "\n");
  process.exit(1);
});
