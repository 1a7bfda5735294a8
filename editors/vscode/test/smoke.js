// A smoke test of extension.js without VS Code: `node test/smoke.js` (run by
// server/cli/tests/editor_packages.rs). The `vscode` module is a small fake that records what
// the extension registers; the language client is the real vscode-languageclient for the
// require check, then a fake that records how the server would be started and what requests
// the commands send. Prints "smoke: ok" or throws.
'use strict';

const assert = require('assert');
const Module = require('module');
const path = require('path');

const root = path.join(__dirname, '..');
const manifest = require(path.join(root, 'package.json'));

// ---- A fake `vscode` ----------------------------------------------------------------------
const registered = new Map();
const messages = [];
const settings = { 'server.path': '/opt/wrlc/bin/wrlc' };

class Uri {
  constructor(fsPath) {
    this.scheme = 'file';
    this.fsPath = fsPath;
  }
  toString() {
    return 'file://' + this.fsPath;
  }
  static file(p) {
    return new Uri(p);
  }
}
const disposable = { dispose() {} };
const document = { uri: Uri.file('/scenes/a.wrl'), languageId: 'vrml' };
const api = {
  Uri,
  commands: {
    registerCommand(id, fn) {
      assert(!registered.has(id), `command ${id} registered twice`);
      registered.set(id, fn);
      return disposable;
    },
    executeCommand() {
      return Promise.resolve();
    },
  },
  window: {
    activeTextEditor: { document },
    createOutputChannel: () => ({ appendLine() {}, show() {}, dispose() {} }),
    showErrorMessage: (m) => { messages.push(['error', m]); return Promise.resolve(undefined); },
    showWarningMessage: (m) => { messages.push(['warning', m]); return Promise.resolve(undefined); },
    showTextDocument: () => Promise.resolve(),
    setStatusBarMessage: () => disposable,
  },
  workspace: {
    workspaceFolders: undefined,
    getConfiguration: (section) => {
      assert.strictEqual(section, 'wrlc');
      return { get: (k) => settings[k] };
    },
    onDidChangeConfiguration: () => disposable,
    openTextDocument: (uri) => Promise.resolve({ ...document, uri }),
  },
};
// The client's modules subclass or read other API names when they load: any other name is an
// empty class.
const vscode = new Proxy(api, {
  get(t, k) {
    if (typeof k !== 'string' || k === 'then' || k === '__esModule') return undefined;
    if (!(k in t)) t[k] = class {};
    return t[k];
  },
});

// ---- The real language client loads against it -------------------------------------------
const resolve = Module._resolveFilename;
Module._resolveFilename = function (request, ...rest) {
  return request === 'vscode' ? 'vscode' : resolve.call(this, request, ...rest);
};
require.cache.vscode = { id: 'vscode', filename: 'vscode', loaded: true, exports: vscode };
const real = require('vscode-languageclient/node');
assert.strictEqual(typeof real.LanguageClient, 'function', 'vscode-languageclient/node exports LanguageClient');

// ---- Then a fake one, to see how the extension uses it ------------------------------------
const started = [];
const requests = [];
class FakeClient {
  constructor(id, name, serverOptions, clientOptions) {
    Object.assign(this, { id, name, serverOptions, clientOptions, state: real.State.Stopped });
    started.push(this);
  }
  async start() {
    this.state = real.State.Running;
    this.initializeResult = { capabilities: { executeCommandProvider: { commands: ['wrlc.encodeAll', 'wrlc.decodeAll'] } } };
  }
  async stop() {
    this.state = real.State.Stopped;
  }
  async sendRequest(type, params) {
    requests.push({ method: type.method, params });
    return null;
  }
}
const fakePath = require.resolve('vscode-languageclient/node');
require.cache[fakePath] = { id: fakePath, filename: fakePath, loaded: true, exports: { ...real, LanguageClient: FakeClient } };

(async () => {
  const extension = require(path.join(root, manifest.main));
  const context = { subscriptions: [] };
  await extension.activate(context);

  // Every command of package.json is registered, and nothing else.
  const contributed = manifest.contributes.commands.map((c) => c.command).sort();
  assert.deepStrictEqual([...registered.keys()].sort(), contributed, 'registered commands = contributed commands');

  // The server: `<wrlc.server.path> lsp`, for vrml documents, synchronising the wrlc section.
  assert.strictEqual(started.length, 1, 'one client started');
  const client = started[0];
  assert.strictEqual(client.id, 'wrlc');
  assert.deepStrictEqual(client.serverOptions.run, { command: '/opt/wrlc/bin/wrlc', args: ['lsp'] });
  assert(client.clientOptions.documentSelector.every((s) => s.language === manifest.contributes.languages[0].id));
  assert.strictEqual(client.clientOptions.synchronize.configurationSection, 'wrlc');

  // Encode all / decode all send the server's commands with the active document's URI.
  await registered.get('wrlc.client.encodeAll')();
  await registered.get('wrlc.client.decodeAll')();
  assert.deepStrictEqual(requests, [
    { method: 'workspace/executeCommand', params: { command: 'wrlc.encodeAll', arguments: ['file:///scenes/a.wrl'] } },
    { method: 'workspace/executeCommand', params: { command: 'wrlc.decodeAll', arguments: ['file:///scenes/a.wrl'] } },
  ]);
  // Analyze file, on a server that does not offer it: a warning, no request.
  await registered.get('wrlc.client.analyzeFile')(Uri.file('/scenes/big.wrl'));
  assert.strictEqual(requests.length, 2);
  assert(messages.some(([kind, m]) => kind === 'warning' && m.includes('wrlc.analyzeFile')), JSON.stringify(messages));
  // ... and on one that does: the file's URI.
  client.initializeResult.capabilities.executeCommandProvider.commands.push('wrlc.analyzeFile');
  await registered.get('wrlc.client.analyzeFile')(Uri.file('/scenes/big.wrl'));
  assert.deepStrictEqual(requests[2], { method: 'workspace/executeCommand', params: { command: 'wrlc.analyzeFile', arguments: ['file:///scenes/big.wrl'] } });

  // Restart stops the client and starts a new one.
  await registered.get('wrlc.client.restart')();
  assert.strictEqual(started.length, 2);
  assert.strictEqual(client.state, real.State.Stopped);
  await extension.deactivate();
  assert.strictEqual(started[1].state, real.State.Stopped);
  console.log('smoke: ok');
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
