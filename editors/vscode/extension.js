// The VS Code side of wrlc: starts `wrlc lsp` for VRML97 documents and offers the server's
// commands (encode all, decode all, analyze a file) on the active document or a file in the
// explorer, and encode / decode of the nodes under the active editor's selection. A status bar
// item shows the active document's state (plain, coded nodes, checking, server down), and
// Preview Scene shows the file in X_ITE beside the editor (`wrlc preview`). Everything else
// (diagnostics, hover, folding, symbols, navigation, completion, code actions) comes from the
// server through vscode-languageclient.
'use strict';

const childProcess = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');
const vscode = require('vscode');
const { LanguageClient, ExecuteCommandRequest, State } = require('vscode-languageclient/node');

/**
 * The server's workspace/executeCommand names; each takes the document's URI, and `encode` and
 * `decode` an LSP range after it (the nodes it overlaps; an empty one, the node around it).
 */
const SERVER_COMMANDS = {
  encodeAll: 'wrlc.encodeAll',
  decodeAll: 'wrlc.decodeAll',
  analyzeFile: 'wrlc.analyzeFile',
  encode: 'wrlc.encode',
  decode: 'wrlc.decode',
};

/** The server's own request for the status bar: `{ version, codedNodes }` of a document. */
const DOCUMENT_STATE = 'wrlc/documentState';

/** Where a platform package carries its server (editors/vscode/package.sh puts it there). */
const BUNDLED_SERVER = path.join('server', process.platform === 'win32' ? 'wrlc.exe' : 'wrlc');

/** How to get a server when there is none: shown with every failure to start one. */
const INSTALL_HINT =
  'Install wrlc with "cargo install --path server/cli" from the wrlc sources, or set wrlc.server.path to a wrlc binary.';

/** Typing pauses this long before the status bar asks the server again. */
const STATUS_DELAY_MS = 300;

let client;
let output;
let extensionContext;
let statusItem;
let statusTimer;
// Counts the status bar's questions, so that only the latest answer is shown.
let statusTicket = 0;

/** A path setting of `wrlc`: `~` expanded, a relative path taken from the workspace; a URL,
 * and a bare name when `bareIsCommand` (looked up on the PATH), as it is. */
function configuredPath(key, { bareIsCommand }) {
  const configured = (vscode.workspace.getConfiguration('wrlc').get(key) || '').trim();
  if (!configured || /^https?:\/\//.test(configured)) {
    return configured || undefined;
  }
  let p = configured.replace(/^~(?=$|[\\/])/, os.homedir());
  const bare = bareIsCommand && !p.includes('/') && !p.includes('\\');
  if (!bare && !path.isAbsolute(p)) {
    const folder = vscode.workspace.workspaceFolders && vscode.workspace.workspaceFolders[0];
    if (folder && folder.uri.scheme === 'file') {
      p = path.join(folder.uri.fsPath, p);
    }
  }
  return p;
}

/** The `wrlc.server.path` setting. */
function configuredServer() {
  return configuredPath('server.path', { bareIsCommand: true });
}

/**
 * The server binary and where it came from: the setting when it is set, else the server this
 * package carries, else `wrlc` on the PATH. A bundled server is made executable here, since
 * unpacking a .vsix does not always keep the file's mode.
 */
function chooseServer() {
  const configured = configuredServer();
  if (configured) {
    return { command: configured, source: 'setting' };
  }
  const bundled = extensionContext && extensionContext.asAbsolutePath(BUNDLED_SERVER);
  if (bundled && fs.existsSync(bundled)) {
    try {
      fs.accessSync(bundled, fs.constants.X_OK);
    } catch {
      try {
        fs.chmodSync(bundled, 0o755);
      } catch (e) {
        output.appendLine(`could not make ${bundled} executable: ${e}`);
      }
    }
    return { command: bundled, source: 'bundled' };
  }
  return { command: 'wrlc', source: 'PATH' };
}

/** Where the server came from, for the output channel. */
const SOURCE_NAMES = { setting: 'wrlc.server.path', bundled: 'the bundled server', PATH: 'from the PATH' };

/** The error message for a server that did not start. */
function startFailure(server, error) {
  const why = error && error.message ? error.message : String(error);
  const what = {
    setting: `the server set in wrlc.server.path, "${server.command}", did not start`,
    bundled: `the server that came with the extension, ${server.command}, did not start`,
    PATH: 'this extension has no bundled server, and "wrlc" from the PATH did not start',
  }[server.source];
  return `wrlc: ${what} (${why}). ${INSTALL_HINT}`;
}

function makeClient(command) {
  const serverOptions = {
    run: { command, args: ['lsp'] },
    debug: { command, args: ['lsp'] },
  };
  const clientOptions = {
    documentSelector: [
      { scheme: 'file', language: 'vrml' },
      { scheme: 'untitled', language: 'vrml' },
    ],
    // didChangeConfiguration on every change of a `wrlc.*` setting; the server then reads
    // them again with workspace/configuration.
    synchronize: { configurationSection: 'wrlc' },
    outputChannel: output,
  };
  return new LanguageClient('wrlc', 'wrlc', serverOptions, clientOptions);
}

async function start() {
  const server = chooseServer();
  output.appendLine(`starting ${server.command} lsp (${SOURCE_NAMES[server.source]})`);
  client = makeClient(server.command);
  client.onDidChangeState(() => refreshStatus());
  try {
    await client.start();
  } catch (e) {
    refreshStatus();
    const choice = await vscode.window.showErrorMessage(startFailure(server, e), 'Open settings', 'Show output');
    if (choice === 'Open settings') {
      vscode.commands.executeCommand('workbench.action.openSettings', 'wrlc.server.path');
    } else if (choice === 'Show output') {
      output.show(true);
    }
    return;
  }
  refreshStatus();
}

async function stop() {
  if (client && client.state !== State.Stopped) {
    try {
      await client.stop();
    } catch (e) {
      output.appendLine(`stopping the server: ${e}`);
    }
  }
  client = undefined;
}

/** The URI a command works on: its argument (explorer, editor title) or the active editor's. */
function targetUri(arg) {
  if (arg instanceof vscode.Uri) {
    return arg;
  }
  const editor = vscode.window.activeTextEditor;
  if (editor && editor.document.languageId === 'vrml') {
    return editor.document.uri;
  }
  return undefined;
}

function serverOffers(command) {
  const caps = client && client.initializeResult && client.initializeResult.capabilities;
  const offered = caps && caps.executeCommandProvider && caps.executeCommandProvider.commands;
  return Array.isArray(offered) && offered.includes(command);
}

/** Sends one of the server's commands with `args`; errors become messages. */
async function sendServerCommand(command, args) {
  if (!client || client.state !== State.Running) {
    vscode.window.showWarningMessage('wrlc: the language server is not running.');
    return undefined;
  }
  if (!serverOffers(command)) {
    vscode.window.showWarningMessage(`wrlc: this server does not offer ${command}; a newer wrlc may.`);
    return undefined;
  }
  try {
    return await client.sendRequest(ExecuteCommandRequest.type, { command, arguments: args });
  } catch (e) {
    vscode.window.showErrorMessage(`wrlc: ${e && e.message ? e.message : e}`);
    return undefined;
  }
}

/** Sends one of the server's commands with the URI as its argument. */
async function runServerCommand(command, arg, { needsOpen }) {
  const uri = targetUri(arg);
  if (!uri) {
    vscode.window.showWarningMessage('wrlc: open a VRML file first.');
    return undefined;
  }
  if (!client || client.state !== State.Running) {
    vscode.window.showWarningMessage('wrlc: the language server is not running.');
    return undefined;
  }
  if (needsOpen && serverOffers(command)) {
    // The server codes documents it has open; opening one sends didOpen first.
    const doc = await vscode.workspace.openTextDocument(uri);
    await vscode.window.showTextDocument(doc, { preview: false });
  }
  return sendServerCommand(command, [uri.toString()]);
}

/** A VS Code range (or selection) as an LSP one: zero-based lines, UTF-16 columns. */
function protocolRange(range) {
  const converter = client && client.code2ProtocolConverter;
  if (converter && typeof converter.asRange === 'function') {
    return converter.asRange(range);
  }
  return {
    start: { line: range.start.line, character: range.start.character },
    end: { line: range.end.line, character: range.end.character },
  };
}

/**
 * Sends `wrlc.encode` or `wrlc.decode` with the active VRML editor's URI and selection (an
 * empty selection: the node around the cursor). The editor's context menu passes that
 * editor's URI, which is the active one, so the argument is not needed.
 */
async function runOnSelection(command) {
  const editor = vscode.window.activeTextEditor;
  if (!editor || editor.document.languageId !== 'vrml') {
    vscode.window.showWarningMessage('wrlc: put the cursor in a VRML editor first.');
    return undefined;
  }
  return sendServerCommand(command, [editor.document.uri.toString(), protocolRange(editor.selection)]);
}

/** Shows what `wrlc.analyzeFile` answered in the output channel. */
function showAnalysis(uri, result) {
  if (result === undefined || result === null) {
    vscode.window.setStatusBarMessage('wrlc: file analysed', 3000);
    return;
  }
  output.appendLine(`Analysis of ${uri ? uri.fsPath || uri.toString() : 'the file'}:`);
  output.appendLine(typeof result === 'string' ? result : JSON.stringify(result, null, 2));
  output.show(true);
}

/** The active editor's document when it is a VRML one. */
function activeVrmlDocument() {
  const editor = vscode.window.activeTextEditor;
  return editor && editor.document.languageId === 'vrml' ? editor.document : undefined;
}

function showStatus(text, tooltip) {
  statusItem.text = text;
  statusItem.tooltip = `${tooltip}\nClick for the wrlc output.`;
  statusItem.show();
}

function serverRunning() {
  return client !== undefined && client.state === State.Running;
}

/** The count of coded nodes, as the status bar shows it. */
function codedText(n) {
  if (n === 0) {
    return { text: 'wrlc: plain', tooltip: 'No coded nodes in this document.' };
  }
  const nodes = n === 1 ? '1 coded node' : `${n} coded nodes`;
  return { text: `wrlc: ${nodes}`, tooltip: `${nodes} in this document.` };
}

/**
 * Asks the server for the active document's state and shows it; hidden for other documents.
 * Only the answer to the latest question is shown.
 */
async function refreshStatus() {
  if (!statusItem) {
    return;
  }
  clearTimeout(statusTimer);
  const ticket = ++statusTicket;
  const doc = activeVrmlDocument();
  if (!doc) {
    statusItem.hide();
    return;
  }
  if (client && client.state === State.Starting) {
    showStatus('$(sync~spin) wrlc: starting…', 'The wrlc language server is starting.');
    return;
  }
  if (!serverRunning()) {
    showStatus('$(error) wrlc: server down', 'The wrlc language server is not running.');
    return;
  }
  showStatus('$(sync~spin) wrlc: checking…', 'The server is reading this version of the document.');
  let state;
  try {
    state = await client.sendRequest(DOCUMENT_STATE, { textDocument: { uri: doc.uri.toString() } });
  } catch (e) {
    if (ticket === statusTicket) {
      const down = !serverRunning();
      showStatus(down ? '$(error) wrlc: server down' : 'wrlc', down ? 'The wrlc language server is not running.' : `The server did not report the document's state: ${e && e.message ? e.message : e}`);
    }
    return;
  }
  if (ticket === statusTicket && state && typeof state.codedNodes === 'number') {
    const shown = codedText(state.codedNodes);
    showStatus(shown.text, shown.tooltip);
  }
}

/** After an edit: "checking…" until typing pauses, then the server's answer. */
function statusAfterEdit(event) {
  const doc = activeVrmlDocument();
  if (!statusItem || !doc || event.document !== doc || !serverRunning()) {
    return;
  }
  statusTicket++;
  showStatus('$(sync~spin) wrlc: checking…', 'The server is reading this version of the document.');
  clearTimeout(statusTimer);
  statusTimer = setTimeout(refreshStatus, STATUS_DELAY_MS);
}

/** The first line `wrlc preview` prints: the page's address. */
const PREVIEW_ADDRESS = /^http:\/\/127\.0\.0\.1:[0-9]+\/$/;

/** The open previews by file path: `{ panel, child, url }`, or the promise of one starting. */
const previews = new Map();

/**
 * Starts `wrlc preview FILE --no-open --port 0` and resolves with the process and the address
 * it prints; rejects with what it wrote on stderr when it ends first.
 */
function startPreviewServer(command, file, xite) {
  const args = ['preview', file, '--no-open', '--port', '0'];
  if (xite) {
    args.push('--xite', xite);
  }
  output.appendLine(`starting ${command} ${args.join(' ')}`);
  return new Promise((resolve, reject) => {
    const child = childProcess.spawn(command, args, { stdio: ['ignore', 'pipe', 'pipe'] });
    let stdout = '';
    let stderr = '';
    child.stdout.setEncoding('utf8');
    child.stderr.setEncoding('utf8');
    child.stdout.on('data', (chunk) => {
      stdout += chunk;
      const end = stdout.indexOf('\n');
      if (end < 0) {
        return;
      }
      const line = stdout.slice(0, end).trim();
      if (PREVIEW_ADDRESS.test(line)) {
        resolve({ child, url: line });
      } else {
        child.kill();
        reject(new Error(`it printed "${line}", not the page's address`));
      }
    });
    child.stderr.on('data', (chunk) => {
      stderr += chunk;
      output.append(chunk);
    });
    child.on('error', reject);
    child.on('exit', (code, signal) => reject(new Error(stderr.trim() || `it ended (${signal || `exit code ${code}`})`)));
  });
}

function escapeAttribute(s) {
  return s.replace(/&/g, '&amp;').replace(/"/g, '&quot;').replace(/</g, '&lt;');
}

/** The webview's page: the preview's page in a frame that fills it, and nothing else allowed. */
function previewHtml(url) {
  const origin = new URL(url).origin;
  return `<!DOCTYPE html>
<html>
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="default-src 'none'; frame-src ${escapeAttribute(origin)}; style-src 'unsafe-inline';">
<style>html, body { margin: 0; padding: 0; height: 100%; overflow: hidden; } iframe { display: block; border: 0; width: 100%; height: 100vh; }</style>
</head>
<body><iframe src="${escapeAttribute(url)}" title="wrlc preview" allow="fullscreen"></iframe></body>
</html>`;
}

/**
 * Preview Scene: the file beside the editor, in a webview that frames `wrlc preview`'s page
 * (which loads the file again whenever it is saved). One preview per file; the server stops
 * when its panel closes.
 */
async function previewScene(arg) {
  const uri = targetUri(arg);
  if (!uri) {
    vscode.window.showWarningMessage('wrlc: open a VRML file first.');
    return undefined;
  }
  if (uri.scheme !== 'file') {
    vscode.window.showWarningMessage('wrlc: save the scene to a file first; the preview shows the file on disk.');
    return undefined;
  }
  const file = uri.fsPath;
  const open = previews.get(file);
  if (open) {
    const entry = await open;
    if (entry) {
      entry.panel.reveal(vscode.ViewColumn.Beside, true);
    }
    return entry;
  }
  const starting = openPreview(file);
  previews.set(file, starting);
  const entry = await starting;
  if (entry && previews.get(file) === starting) {
    previews.set(file, entry);
  } else if (!entry) {
    previews.delete(file);
  }
  return entry;
}

async function openPreview(file) {
  const doc = vscode.workspace.textDocuments.find((d) => d.uri.scheme === 'file' && d.uri.fsPath === file);
  if (doc && doc.isDirty) {
    vscode.window.showInformationMessage('wrlc: the preview shows the file as saved; your unsaved changes appear when you save.');
  }
  const server = chooseServer();
  let started;
  try {
    started = await startPreviewServer(server.command, file, configuredPath('preview.xite', { bareIsCommand: false }));
  } catch (e) {
    vscode.window.showErrorMessage(`wrlc: the preview did not start: ${server.command} preview ${file}: ${e && e.message ? e.message : e}. ${INSTALL_HINT}`);
    return undefined;
  }
  const panel = vscode.window.createWebviewPanel(
    'wrlc.preview',
    `Preview ${path.basename(file)}`,
    { viewColumn: vscode.ViewColumn.Beside, preserveFocus: true },
    // The framed page runs X_ITE; kept while hidden so that a tab switch does not reload it.
    { enableScripts: true, retainContextWhenHidden: true },
  );
  // Where VS Code runs remotely, the address the webview can reach (a forwarded port).
  const external = await vscode.env.asExternalUri(vscode.Uri.parse(started.url));
  panel.webview.html = previewHtml(external.toString(true));
  const entry = { panel, child: started.child, url: started.url };
  let closed = false;
  panel.onDidDispose(() => {
    closed = true;
    previews.delete(file);
    started.child.kill();
  });
  started.child.on('exit', (code, signal) => {
    output.appendLine(`the preview of ${file} stopped (${signal || `exit code ${code}`})`);
    if (!closed) {
      vscode.window.showWarningMessage(`wrlc: the preview server of ${path.basename(file)} stopped; see the wrlc output.`);
    }
  });
  return entry;
}

/** Closes every preview, which stops its server (the extension is going away). */
function stopPreviews() {
  return Promise.all([...previews.values()].map(async (open) => {
    const entry = await open;
    if (entry) {
      entry.panel.dispose();
    }
  }));
}

function activate(context) {
  extensionContext = context;
  output = vscode.window.createOutputChannel('wrlc');
  statusItem = vscode.window.createStatusBarItem(vscode.StatusBarAlignment.Right, 100);
  statusItem.name = 'wrlc';
  statusItem.command = 'wrlc.client.showOutput';
  context.subscriptions.push(output, statusItem);

  context.subscriptions.push(
    vscode.commands.registerCommand('wrlc.client.encodeAll', (arg) =>
      runServerCommand(SERVER_COMMANDS.encodeAll, arg, { needsOpen: true })),
    vscode.commands.registerCommand('wrlc.client.decodeAll', (arg) =>
      runServerCommand(SERVER_COMMANDS.decodeAll, arg, { needsOpen: true })),
    vscode.commands.registerCommand('wrlc.client.encodeSelection', () => runOnSelection(SERVER_COMMANDS.encode)),
    vscode.commands.registerCommand('wrlc.client.decodeSelection', () => runOnSelection(SERVER_COMMANDS.decode)),
    vscode.commands.registerCommand('wrlc.client.analyzeFile', async (arg) => {
      const result = await runServerCommand(SERVER_COMMANDS.analyzeFile, arg, { needsOpen: false });
      showAnalysis(targetUri(arg), result);
    }),
    vscode.commands.registerCommand('wrlc.client.restart', async () => {
      await stop();
      await start();
    }),
    vscode.commands.registerCommand('wrlc.client.showOutput', () => output.show(true)),
    vscode.commands.registerCommand('wrlc.client.previewScene', previewScene),
    vscode.window.onDidChangeActiveTextEditor(() => refreshStatus()),
    vscode.workspace.onDidChangeTextDocument(statusAfterEdit),
    // The server publishes diagnostics when it has checked a version: a good time to ask.
    vscode.languages.onDidChangeDiagnostics((e) => {
      const doc = activeVrmlDocument();
      return doc && e.uris.some((u) => u.toString() === doc.uri.toString()) ? refreshStatus() : undefined;
    }),
    vscode.workspace.onDidChangeConfiguration(async (e) => {
      if (e.affectsConfiguration('wrlc.server.path')) {
        await stop();
        await start();
      }
    }),
  );

  return start();
}

function deactivate() {
  clearTimeout(statusTimer);
  return Promise.all([stopPreviews(), stop()]);
}

module.exports = { activate, deactivate };
