// The VS Code side of wrlc: starts `wrlc lsp` for VRML97 documents and offers the server's
// commands (encode all, decode all, analyze a file) on the active document or a file in the
// explorer, and encode / decode of the nodes under the active editor's selection. Everything
// else (diagnostics, hover, folding, symbols, navigation, completion, code actions) comes from
// the server through vscode-languageclient.
'use strict';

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

let client;
let output;

/** The configured server binary: `~` expanded, a relative path taken from the workspace. */
function serverPath() {
  const configured = (vscode.workspace.getConfiguration('wrlc').get('server.path') || 'wrlc').trim();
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

function makeClient() {
  const command = serverPath();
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
  client = makeClient();
  try {
    await client.start();
  } catch (e) {
    const choice = await vscode.window.showErrorMessage(
      `wrlc: could not start the language server "${serverPath()} lsp": ${e && e.message ? e.message : e}`,
      'Open settings',
    );
    if (choice === 'Open settings') {
      vscode.commands.executeCommand('workbench.action.openSettings', 'wrlc.server.path');
    }
  }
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

function activate(context) {
  output = vscode.window.createOutputChannel('wrlc');
  context.subscriptions.push(output);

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
  return stop();
}

module.exports = { activate, deactivate };
