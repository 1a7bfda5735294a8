// Loads the bundled extension of an unpacked .vsix, `node test/load-bundle.js DIR` where DIR
// is the package's `extension/` folder (run by server/cli/tests/vscode_bundle). Only the
// `vscode` module is given (a fake, as VS Code gives the real one): everything else the
// extension needs must be inside its one bundled file. Prints "bundle: ok" or throws.
'use strict';

const assert = require('assert');
const Module = require('module');
const path = require('path');

const dir = path.resolve(process.argv[2] || '');
const manifest = require(path.join(dir, 'package.json'));
const main = require.resolve(path.join(dir, manifest.main));

// Any API name the language client reads while it loads: an empty class.
const vscode = new Proxy({}, {
  get(t, k) {
    if (typeof k !== 'string' || k === 'then' || k === '__esModule') return undefined;
    if (!(k in t)) t[k] = class {};
    return t[k];
  },
});
const resolve = Module._resolveFilename;
const asked = [];
Module._resolveFilename = function (request, ...rest) {
  asked.push(request);
  return request === 'vscode' ? 'vscode' : resolve.call(this, request, ...rest);
};
require.cache.vscode = { id: 'vscode', filename: 'vscode', loaded: true, exports: vscode };

const extension = require(main);
assert.strictEqual(typeof extension.activate, 'function', 'the bundle exports activate');
assert.strictEqual(typeof extension.deactivate, 'function', 'the bundle exports deactivate');
// What it loaded: itself, and Node's own modules; no file outside the package.
const loaded = Object.keys(require.cache).filter((f) => f !== 'vscode' && f !== __filename);
const outside = loaded.filter((f) => !f.startsWith(dir + path.sep));
assert.deepStrictEqual(outside, [], 'the bundle loaded files from outside the package');
assert(!loaded.some((f) => f.includes(`${path.sep}node_modules${path.sep}`)), `node_modules loaded: ${loaded}`);
const packages = asked.filter((r) => r !== 'vscode' && !r.startsWith('.') && !path.isAbsolute(r) && !Module.builtinModules.includes(r.replace(/^node:/, '')));
assert.deepStrictEqual(packages, [], 'the bundle requires packages it does not carry');
console.log(`bundle: ok (${path.relative(dir, main)}, ${loaded.length} files loaded)`);
