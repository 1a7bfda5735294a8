// The VS Code side of wrlc: starts `wrlc lsp` for VRML97 documents and offers the server's
// commands (encode all, decode all, analyze a file) on the active document or a file in the
// explorer, and encode / decode of the nodes under the active editor's selection. A status bar
// item shows the active document's state (plain, coded nodes, checking, server down). Everything
// else (diagnostics, hover, folding, symbols, navigation, completion, code actions) comes from
// the server through vscode-languageclient.
'use strict';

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

/** The `wrlc.server.path` setting: `~` expanded, a relative path taken from the workspace. */
function configuredServer() {
  const configured = (vscode.workspace.getConfiguration('wrlc').get('server.path') || '').trim();
  if (!configured) {
    return undefined;
  }
  let p = configured.replace(/^~(?=$|[\\/])/, os.homedir());
  const bare = !p.includes('/') && !p.includes('\\');
  if (!bare && !path.isAbsolute(p)) {
    const folder = vscode.workspace.workspaceFolders && vscode.workspace.workspaceFolders[0];
    if (folder && folder.uri.scheme === 'file') {
      p = path.join(folder.uri.fsPath, p);
    }
  }
  return p;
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
  return stop();
}

module.exports = { activate, deactivate };
