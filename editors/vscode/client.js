// @ts-check
// A small Language Server Protocol client over stdio, plain Node.js with no dependencies.
//
// It starts the server (`hindsight lsp`), frames JSON-RPC messages with Content-Length headers,
// matches responses to requests, and hands notifications and server requests to handlers. It knows
// nothing of VS Code: extension.js joins it to the editor, test/smoke.js drives it from Node alone.
"use strict";

/**
 * A JSON-RPC message as it travels: a request (id and method), a notification (method only) or a
 * response (id, and result or error).
 * @typedef {{ id?: number, method?: string, params?: unknown, result?: unknown, error?: { code: number, message: string } }} Message
 */
/**
 * A request waiting for its response.
 * @typedef {{ resolve: (result: any) => void, reject: (error: Error) => void, method: string }} Pending
 */

const { spawn } = require("child_process");

class Client {
  /**
   * @param {string} command the program
   * @param {string[]} args its arguments
   * @param {import("child_process").SpawnOptions} [options] spawn options (cwd, env)
   */
  constructor(command, args, options) {
    this.command = command;
    this.args = args;
    this.options = options || {};
    this.nextId = 1;
    /** @type {Map<number, Pending>} */
    this.pending = new Map();
    /** @type {Map<string, (params: any) => unknown>} */
    this.handlers = new Map(); // a notification's or a server request's method: its handler
    this.buffer = Buffer.alloc(0);
    /** @type {import("child_process").ChildProcessWithoutNullStreams | null} */
    this.process = null;
    /** @type {(text: string) => void} */
    this.onStderr = function () {};
    /** @type {(code: number | null, signal: NodeJS.Signals | null) => void} */
    this.onExit = function () {};
  }

  start() {
    const child = /** @type {import("child_process").ChildProcessWithoutNullStreams} */ (
      spawn(this.command, this.args, Object.assign({}, this.options, { stdio: "pipe" }))
    );
    this.process = child;
    child.stdout.on("data", (/** @type {Buffer} */ chunk) => this.receive(chunk));
    child.stderr.on("data", (/** @type {Buffer} */ chunk) => this.onStderr(chunk.toString("utf8")));
    child.on("error", (error) => this.fail(error));
    child.on("exit", (code, signal) => {
      this.fail(new Error(`the language server exited (${signal || code})`));
      this.onExit(code, signal);
    });
    return this;
  }

  /** @param {Error} error */
  fail(error) {
    for (const waiting of this.pending.values()) waiting.reject(error);
    this.pending.clear();
  }

  /** @param {Message} message */
  send(message) {
    if (!this.process || this.process.exitCode !== null) return;
    const body = Buffer.from(JSON.stringify(Object.assign({ jsonrpc: "2.0" }, message)), "utf8");
    this.process.stdin.write(`Content-Length: ${body.length}\r\n\r\n`);
    this.process.stdin.write(body);
  }

  /**
   * @param {string} method
   * @param {unknown} params
   * @returns {Promise<any>} the response's result
   */
  request(method, params) {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, method });
      this.send({ id, method, params });
    });
  }

  /**
   * @param {string} method
   * @param {unknown} params
   */
  notify(method, params) {
    this.send({ method, params });
  }

  /**
   * @param {string} method
   * @param {(params: any) => unknown} handler
   */
  on(method, handler) {
    this.handlers.set(method, handler);
  }

  /** @param {Buffer} chunk */
  receive(chunk) {
    this.buffer = Buffer.concat([this.buffer, chunk]);
    for (;;) {
      const end = this.buffer.indexOf("\r\n\r\n");
      if (end < 0) return;
      const header = this.buffer.subarray(0, end).toString("ascii");
      const found = /Content-Length:\s*(\d+)/i.exec(header);
      if (!found) {
        this.buffer = this.buffer.subarray(end + 4); // not a message: skip the header
        continue;
      }
      const length = Number(found[1]);
      if (this.buffer.length < end + 4 + length) return;
      const body = this.buffer.subarray(end + 4, end + 4 + length).toString("utf8");
      this.buffer = this.buffer.subarray(end + 4 + length);
      this.dispatch(JSON.parse(body));
    }
  }

  /** @param {Message} message */
  dispatch(message) {
    if (message.method === undefined) {
      const waiting = message.id === undefined ? undefined : this.pending.get(message.id);
      if (!waiting || message.id === undefined) return;
      this.pending.delete(message.id);
      if (message.error) waiting.reject(new Error(`${waiting.method}: ${message.error.message}`));
      else waiting.resolve(message.result);
      return;
    }
    const handler = this.handlers.get(message.method);
    if (message.id !== undefined) {
      // a request from the server (window/workDoneProgress/create, ...): answer it, null by default
      Promise.resolve(handler ? handler(message.params) : null).then(
        (result) => this.send({ id: message.id, result: result === undefined ? null : result }),
        (error) => this.send({ id: message.id, error: { code: -32603, message: String(error) } })
      );
    } else if (handler) {
      handler(message.params);
    }
  }

  // initialize, then initialized; resolves to the server's InitializeResult.
  /**
   * @param {string | null} rootUri
   * @param {object} capabilities
   * @returns {Promise<any>}
   */
  async initialize(rootUri, capabilities) {
    const result = await this.request("initialize", {
      processId: process.pid,
      clientInfo: { name: "hindsight-vscode" },
      rootUri: rootUri,
      capabilities: capabilities,
    });
    this.notify("initialized", {});
    return result;
  }

  async stop() {
    const child = this.process;
    if (!child || child.exitCode !== null) return;
    const exited = new Promise((resolve) => child.once("exit", resolve));
    try {
      await this.request("shutdown", null);
      this.notify("exit", null);
    } catch (error) {
      child.kill();
    }
    await exited;
  }
}

// The capabilities the extension uses: what the server offers, in UTF-16 positions (VS Code's).
const CAPABILITIES = {
  general: { positionEncodings: ["utf-16"] },
  textDocument: {
    synchronization: { didSave: true, dynamicRegistration: false },
    publishDiagnostics: { relatedInformation: true, versionSupport: true },
    completion: { completionItem: { snippetSupport: true } },
    hover: { contentFormat: ["markdown", "plaintext"] },
    definition: {},
    codeAction: { codeActionLiteralSupport: { codeActionKind: { valueSet: ["quickfix"] } } },
    documentSymbol: { hierarchicalDocumentSymbolSupport: true },
  },
};

module.exports = { Client, CAPABILITIES };
