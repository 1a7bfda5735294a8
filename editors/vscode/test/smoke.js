// A smoke test of extension.js (the source, not the bundle) without VS Code: `node
// test/smoke.js` (run by server/cli/tests/editor_packages.rs). The `vscode` module is a small
// fake that records what the extension registers and shows; the language client is the real
// vscode-languageclient for the require check, then a fake that records how the server would
// be started (which binary: the setting, the bundled one, the PATH) and what requests the
// commands and the status bar send. Preview Scene runs the real `wrlc preview` of $WRLC_BIN
// (editor_packages.rs gives its test build) and the test fetches the page it frames. Prints
// "smoke: ok" or throws.
'use strict';

const assert = require('assert');
const fs = require('fs');
const http = require('http');
const Module = require('module');
const os = require('os');
const path = require('path');

const root = path.join(__dirname, '..');
const manifest = require(path.join(root, 'package.json'));

// ---- A fake `vscode` ----------------------------------------------------------------------
const registered = new Map();
const messages = [];
const listeners = {};
const outputShown = [];
let statusItem;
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
  static parse(s) {
    const u = new URL(s);
    return Object.assign(new Uri(u.pathname), { scheme: u.protocol.slice(0, -1), toString: () => s });
  }
}
const panels = [];
const disposable = { dispose() {} };
const document = { uri: Uri.file('/scenes/a.wrl'), languageId: 'vrml' };
// A selection as VS Code gives it: `start` before `end` whichever way it was made.
const position = (line, character) => ({ line, character, isBefore() {}, translate() {} });
const selection = (a, b) => ({ start: a, end: b, anchor: b, active: a, isEmpty: a.line === b.line && a.character === b.character });
const editor = { document, selection: selection(position(93, 4), position(95, 12)) };
const api = {
  Uri,
  StatusBarAlignment: { Left: 1, Right: 2 },
  ViewColumn: { Active: -1, Beside: -2 },
  env: {
    // Local VS Code: the address as it is.
    asExternalUri: (uri) => Promise.resolve(uri),
  },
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
    activeTextEditor: editor,
    createOutputChannel: () => ({ append() {}, appendLine() {}, show: () => outputShown.push(true), dispose() {} }),
    createStatusBarItem: (alignment, priority) => {
      statusItem = { alignment, priority, text: '', visible: false, show() { this.visible = true; }, hide() { this.visible = false; }, dispose() {} };
      return statusItem;
    },
    onDidChangeActiveTextEditor: (fn) => { listeners.activeEditor = fn; return disposable; },
    showErrorMessage: (m) => { messages.push(['error', m]); return Promise.resolve(undefined); },
    showWarningMessage: (m) => { messages.push(['warning', m]); return Promise.resolve(undefined); },
    showTextDocument: () => Promise.resolve(),
    setStatusBarMessage: () => disposable,
    showInformationMessage: (m) => { messages.push(['info', m]); return Promise.resolve(undefined); },
    createWebviewPanel(viewType, title, showOptions, options) {
      const disposeListeners = [];
      const panel = {
        viewType, title, showOptions, options, webview: { html: '' }, revealed: 0, disposed: false,
        reveal() { this.revealed++; },
        onDidDispose(fn) { disposeListeners.push(fn); return disposable; },
        dispose() {
          if (!this.disposed) {
            this.disposed = true;
            disposeListeners.forEach((fn) => fn());
          }
        },
      };
      panels.push(panel);
      return panel;
    },
  },
  languages: {
    onDidChangeDiagnostics: (fn) => { listeners.diagnostics = fn; return disposable; },
  },
  workspace: {
    workspaceFolders: undefined,
    getConfiguration: (section) => {
      assert.strictEqual(section, 'wrlc');
      return { get: (k) => settings[k] };
    },
    onDidChangeConfiguration: () => disposable,
    onDidChangeTextDocument: (fn) => { listeners.textChange = fn; return disposable; },
    openTextDocument: (uri) => Promise.resolve({ ...document, uri }),
    textDocuments: [],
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
// The status bar's `wrlc/documentState` requests, answered with `server.codedNodes` (or held
// until `release` when `server.hold` is set).
const server = { codedNodes: 0, hold: false, held: [], startError: undefined };
const stateRequests = [];
let stateWaiters = [];
const nextStateRequest = () => new Promise((resolve) => stateWaiters.push(resolve));
// Lets the extension's pending promise callbacks run (no timers involved).
const settle = () => new Promise((resolve) => setImmediate(resolve));
class FakeClient {
  constructor(id, name, serverOptions, clientOptions) {
    Object.assign(this, { id, name, serverOptions, clientOptions, state: real.State.Stopped, stateListeners: [] });
    started.push(this);
  }
  onDidChangeState(fn) {
    this.stateListeners.push(fn);
    return disposable;
  }
  setState(state) {
    const oldState = this.state;
    this.state = state;
    this.stateListeners.forEach((fn) => fn({ oldState, newState: state }));
  }
  async start() {
    if (server.startError) {
      throw new Error(server.startError);
    }
    this.setState(real.State.Running);
    this.initializeResult = { capabilities: { executeCommandProvider: { commands: ['wrlc.encodeAll', 'wrlc.decodeAll'] } } };
  }
  async stop() {
    this.setState(real.State.Stopped);
  }
  async sendRequest(type, params) {
    if (type === 'wrlc/documentState') {
      stateRequests.push(params);
      const waiters = stateWaiters;
      stateWaiters = [];
      waiters.forEach((w) => w(params));
      if (server.hold) {
        return new Promise((resolve) => server.held.push(resolve));
      }
      return { version: 1, codedNodes: server.codedNodes };
    }
    requests.push({ method: type.method, params });
    if (this.failWith) {
      throw Object.assign(new Error(this.failWith), { code: -32602 });
    }
    return null;
  }
}
const fakePath = require.resolve('vscode-languageclient/node');
require.cache[fakePath] = { id: fakePath, filename: fakePath, loaded: true, exports: { ...real, LanguageClient: FakeClient } };

(async () => {
  // manifest.main is the bundle (package.sh makes it); this tests the source it is made from.
  assert.strictEqual(manifest.main, './dist/extension.js');
  const extension = require(path.join(root, 'extension.js'));
  const extensionPath = fs.mkdtempSync(path.join(os.tmpdir(), 'wrlc-smoke-'));
  const context = { subscriptions: [], extensionPath, asAbsolutePath: (p) => path.join(extensionPath, p) };
  await extension.activate(context);
  await settle();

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

  // Encode / decode the selection, on a server that does not offer them: a warning, no request.
  await registered.get('wrlc.client.encodeSelection')();
  assert.strictEqual(requests.length, 3);
  assert(messages.some(([kind, m]) => kind === 'warning' && m.includes("wrlc.encode;")), JSON.stringify(messages));
  // ... and on one that does: the command, the active document's URI and the selection as an
  // LSP range.
  client.initializeResult.capabilities.executeCommandProvider.commands.push('wrlc.encode', 'wrlc.decode');
  await registered.get('wrlc.client.encodeSelection')();
  assert.deepStrictEqual(requests[3], {
    method: 'workspace/executeCommand',
    params: { command: 'wrlc.encode', arguments: ['file:///scenes/a.wrl', { start: { line: 93, character: 4 }, end: { line: 95, character: 12 } }] },
  });
  // An empty selection is the cursor: an empty range there.
  editor.selection = selection(position(386, 7), position(386, 7));
  await registered.get('wrlc.client.decodeSelection')();
  assert.deepStrictEqual(requests[4], {
    method: 'workspace/executeCommand',
    params: { command: 'wrlc.decode', arguments: ['file:///scenes/a.wrl', { start: { line: 386, character: 7 }, end: { line: 386, character: 7 } }] },
  });
  // With the client's converter (the real client has one), the range is the converter's.
  client.code2ProtocolConverter = { asRange: (r) => ({ start: { line: r.start.line, character: r.start.character }, end: { line: r.end.line, character: r.end.character + 1 } }) };
  await registered.get('wrlc.client.encodeSelection')();
  assert.deepStrictEqual(requests[5].params.arguments[1], { start: { line: 386, character: 7 }, end: { line: 386, character: 8 } });
  delete client.code2ProtocolConverter;
  // The server's refusal comes back as an error response: its message is shown.
  client.failWith = 'no node to encode in the range';
  const errorsBefore = messages.filter(([kind]) => kind === 'error').length;
  await registered.get('wrlc.client.encodeSelection')();
  const errors = messages.filter(([kind]) => kind === 'error');
  assert.strictEqual(errors.length, errorsBefore + 1, JSON.stringify(messages));
  assert(errors[errors.length - 1][1].includes('no node to encode in the range'), JSON.stringify(messages));
  delete client.failWith;
  // Not in a VRML editor: a warning, no request.
  const sent = requests.length;
  api.window.activeTextEditor = { document: { uri: Uri.file('/notes.txt'), languageId: 'plaintext' }, selection: editor.selection };
  await registered.get('wrlc.client.decodeSelection')();
  assert.strictEqual(requests.length, sent);
  assert(messages.some(([kind, m]) => kind === 'warning' && m.includes('VRML editor')), JSON.stringify(messages));
  api.window.activeTextEditor = editor;

  // The status bar: the active VRML document's state, from the server; a click shows the
  // output channel.
  assert.strictEqual(statusItem.command, 'wrlc.client.showOutput');
  assert.deepStrictEqual(stateRequests[0], { textDocument: { uri: 'file:///scenes/a.wrl' } });
  assert(statusItem.visible && statusItem.text.endsWith('wrlc: plain'), statusItem.text);
  await registered.get('wrlc.client.showOutput')();
  assert.strictEqual(outputShown.length, 1);
  // An edit: "checking…" at once, then, when typing pauses, the server's count.
  server.codedNodes = 3;
  listeners.textChange({ document, contentChanges: [] });
  assert(statusItem.text.includes('checking'), statusItem.text);
  await nextStateRequest();
  await settle();
  assert(statusItem.text.endsWith('wrlc: 3 coded nodes'), statusItem.text);
  server.codedNodes = 1;
  await listeners.activeEditor(editor);
  assert(statusItem.text.endsWith('wrlc: 1 coded node'), statusItem.text);
  // Diagnostics published for the active document: asked again; for another one: not.
  const asked = stateRequests.length;
  await listeners.diagnostics({ uris: [Uri.file('/scenes/other.wrl')] });
  assert.strictEqual(stateRequests.length, asked);
  server.codedNodes = 2;
  await listeners.diagnostics({ uris: [document.uri] });
  assert.strictEqual(stateRequests.length, asked + 1);
  assert(statusItem.text.endsWith('wrlc: 2 coded nodes'), statusItem.text);
  server.codedNodes = 1;
  await listeners.activeEditor(editor);
  // An answer overtaken by an edit is not shown: the status stays "checking…".
  server.hold = true;
  const answered = listeners.activeEditor(editor);
  await settle();
  listeners.textChange({ document, contentChanges: [] });
  server.held.shift()({ version: 1, codedNodes: 7 });
  await answered;
  assert(statusItem.text.includes('checking'), statusItem.text);
  server.hold = false;
  await nextStateRequest();
  await settle();
  assert(statusItem.text.endsWith('wrlc: 1 coded node'), statusItem.text);
  // Edits of another document leave it alone; another kind of editor hides it.
  listeners.textChange({ document: { uri: Uri.file('/notes.txt'), languageId: 'plaintext' }, contentChanges: [] });
  assert(statusItem.text.endsWith('wrlc: 1 coded node'), statusItem.text);
  api.window.activeTextEditor = { document: { uri: Uri.file('/notes.txt'), languageId: 'plaintext' }, selection: editor.selection };
  await listeners.activeEditor(api.window.activeTextEditor);
  assert(!statusItem.visible);
  api.window.activeTextEditor = editor;
  // The server stops: "server down".
  await client.stop();
  await settle();
  assert(statusItem.visible && statusItem.text.includes('server down'), statusItem.text);

  // Restart stops the client and starts a new one.
  await registered.get('wrlc.client.restart')();
  assert.strictEqual(started.length, 2);
  assert.strictEqual(client.state, real.State.Stopped);
  await settle();
  assert(statusItem.text.endsWith('wrlc: 1 coded node'), statusItem.text);

  // Which server: with wrlc.server.path empty, the one the package carries, made executable
  // (unpacking a .vsix may lose the mode) ...
  settings['server.path'] = '';
  const bundled = path.join(extensionPath, 'server', 'wrlc');
  fs.mkdirSync(path.dirname(bundled));
  fs.writeFileSync(bundled, '#!/bin/sh\n', { mode: 0o644 });
  await registered.get('wrlc.client.restart')();
  assert.deepStrictEqual(started[2].serverOptions.run, { command: bundled, args: ['lsp'] });
  assert.notStrictEqual(fs.statSync(bundled).mode & 0o111, 0, 'the bundled server is executable');
  // ... and without one, `wrlc` from the PATH; when that does not start, the error says how to
  // install a server or set the path, and the status bar says the server is down.
  fs.rmSync(path.join(extensionPath, 'server'), { recursive: true });
  server.startError = 'spawn wrlc ENOENT';
  const errorsBefore2 = messages.filter(([kind]) => kind === 'error').length;
  await registered.get('wrlc.client.restart')();
  assert.deepStrictEqual(started[3].serverOptions.run, { command: 'wrlc', args: ['lsp'] });
  const startErrors = messages.filter(([kind]) => kind === 'error');
  assert.strictEqual(startErrors.length, errorsBefore2 + 1, JSON.stringify(messages));
  const startError = startErrors[startErrors.length - 1][1];
  for (const part of ['spawn wrlc ENOENT', 'cargo install --path server/cli', 'wrlc.server.path', 'PATH']) {
    assert(startError.includes(part), `the start error does not mention ${part}: ${startError}`);
  }
  await settle();
  assert(statusItem.text.includes('server down'), statusItem.text);
  server.startError = undefined;
  // A set path wins over a bundled server.
  fs.mkdirSync(path.dirname(bundled));
  fs.writeFileSync(bundled, '#!/bin/sh\n', { mode: 0o755 });
  settings['server.path'] = '/opt/wrlc/bin/wrlc';
  await registered.get('wrlc.client.restart')();
  assert.deepStrictEqual(started[4].serverOptions.run, { command: '/opt/wrlc/bin/wrlc', args: ['lsp'] });

  // Preview Scene: `<server> preview FILE --no-open --port 0`, its address framed in a webview
  // beside the editor; the page it serves shows that file, read from disk.
  const wrlcBin = process.env.WRLC_BIN;
  assert(wrlcBin && fs.existsSync(wrlcBin), 'WRLC_BIN names the wrlc binary for Preview Scene');
  settings['server.path'] = wrlcBin;
  const sceneDir = fs.mkdtempSync(path.join(os.tmpdir(), 'wrlc-smoke-scene-'));
  const scene = path.join(sceneDir, 'tiny scene.wrl');
  fs.writeFileSync(scene, '#VRML V2.0 utf8\nShape { geometry Box { } }\n');
  api.workspace.textDocuments = [{ uri: Uri.file(scene), isDirty: true }];
  const preview = await registered.get('wrlc.client.previewScene')(Uri.file(scene));
  assert(preview && preview.child && preview.child.exitCode === null, 'a preview server runs');
  assert.deepStrictEqual(preview.child.spawnargs.slice(1), ['preview', scene, '--no-open', '--port', '0']);
  assert.match(preview.url, /^http:\/\/127\.0\.0\.1:[0-9]+\/$/);
  assert(messages.some(([kind, m]) => kind === 'info' && m.includes('unsaved')), 'an unsaved document: the preview says it shows the saved file');
  assert.strictEqual(panels.length, 1);
  const panel = panels[0];
  assert.strictEqual(panel.showOptions.viewColumn, api.ViewColumn.Beside);
  assert.strictEqual(panel.options.enableScripts, true);
  assert(panel.title.includes('tiny scene.wrl'), panel.title);
  const origin = preview.url.replace(/\/$/, '');
  assert(panel.webview.html.includes(`<iframe src="${preview.url}"`), panel.webview.html);
  assert(panel.webview.html.includes(`frame-src ${origin};`), panel.webview.html);
  const fetch = (url) => new Promise((resolve, reject) => {
    http.get(url, (res) => {
      let body = '';
      res.setEncoding('utf8');
      res.on('data', (c) => (body += c));
      res.on('end', () => resolve({ status: res.statusCode, body }));
    }).on('error', reject);
  });
  const page = await fetch(preview.url);
  assert.strictEqual(page.status, 200);
  assert(page.body.includes('x3d-canvas') && page.body.includes('/scene/tiny%20scene.wrl'), page.body);
  assert.deepStrictEqual(await fetch(preview.url + 'scene/tiny%20scene.wrl'), { status: 200, body: fs.readFileSync(scene, 'utf8') });
  // The same file again: the same panel comes forward, no second server.
  const again = await registered.get('wrlc.client.previewScene')(Uri.file(scene));
  assert.strictEqual(again, preview);
  assert.strictEqual(panels.length, 1);
  assert.strictEqual(panel.revealed, 1);
  // Closing the panel stops the server.
  const exited = (child) => new Promise((resolve) => (child.exitCode !== null || child.signalCode !== null ? resolve() : child.once('exit', resolve)));
  panel.dispose();
  await exited(preview.child);
  // Closed, the file previews anew.
  const second = await registered.get('wrlc.client.previewScene')(Uri.file(scene));
  assert.notStrictEqual(second.child, preview.child);
  assert.strictEqual(panels.length, 2);
  // An unsaved new document has no file to show: a warning, no server.
  await registered.get('wrlc.client.previewScene')(Object.assign(Uri.file('Untitled-1'), { scheme: 'untitled' }));
  assert(messages.some(([kind, m]) => kind === 'warning' && m.includes('save the scene')), JSON.stringify(messages));
  assert.strictEqual(panels.length, 2);
  // A server that does not start: the error says so, with what it wrote, and opens no panel.
  const missing = path.join(sceneDir, 'missing.wrl');
  const errorsBefore3 = messages.filter(([kind]) => kind === 'error').length;
  assert.strictEqual(await registered.get('wrlc.client.previewScene')(Uri.file(missing)), undefined);
  const previewErrors = messages.filter(([kind]) => kind === 'error');
  assert.strictEqual(previewErrors.length, errorsBefore3 + 1, JSON.stringify(messages));
  assert(previewErrors[previewErrors.length - 1][1].includes(`wrlc preview: ${missing}`), previewErrors[previewErrors.length - 1][1]);
  assert.strictEqual(panels.length, 2);
  settings['server.path'] = '/opt/wrlc/bin/wrlc';

  // Deactivating closes the preview still open, which stops its server.
  await extension.deactivate();
  assert.strictEqual(started[4].state, real.State.Stopped);
  await exited(second.child);
  assert(panels[1].disposed);
  fs.rmSync(sceneDir, { recursive: true });
  fs.rmSync(extensionPath, { recursive: true });
  console.log('smoke: ok');
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
