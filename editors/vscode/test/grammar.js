// The TextMate grammar under VS Code's own tokenizer (vscode-textmate on vscode-oniguruma), with
// VS Code's JavaScript grammar (from tm-grammars) for the scripts it embeds:
// `node test/grammar.js [coded.wrl]` (run by server/cli/tests/editor_packages.rs, which passes a
// scene coded by `wrlc encode`, with its JavaScript decoders in Script urls). Each case checks
// the scopes of the tokens a user sees; prints one line a case and "grammar: N passed, 0 failed",
// or the failures and exits 1.
'use strict';

const assert = require('assert');
const fs = require('fs');
const path = require('path');
const textmate = require('vscode-textmate');
const oniguruma = require('vscode-oniguruma');

const root = path.join(__dirname, '..');
const manifest = require(path.join(root, 'package.json'));
const [language] = manifest.contributes.languages;
const [contributed] = manifest.contributes.grammars;
const JS_SCOPE = 'source.js';
const javascriptGrammar = require.resolve('tm-grammars/grammars/javascript.json');

async function loadGrammar() {
  const wasm = fs.readFileSync(require.resolve('vscode-oniguruma/release/onig.wasm'));
  await oniguruma.loadWASM(wasm.buffer.slice(wasm.byteOffset, wasm.byteOffset + wasm.byteLength));
  const files = {
    [contributed.scopeName]: path.join(root, contributed.path),
    [JS_SCOPE]: javascriptGrammar,
  };
  const registry = new textmate.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
      createOnigString: (s) => new oniguruma.OnigString(s),
    }),
    loadGrammar: async (scope) => (files[scope] ? textmate.parseRawGrammar(fs.readFileSync(files[scope], 'utf8'), files[scope]) : null),
  });
  // The embedded languages as VS Code registers them from package.json: each scope to a number.
  const embedded = Object.fromEntries(Object.keys(contributed.embeddedLanguages || {}).map((scope, i) => [scope, i + 2]));
  return registry.loadGrammarWithConfiguration(contributed.scopeName, 1, { embeddedLanguages: embedded });
}

// Every token of `text`, line by line: { line, text, scopes } (scopes without the grammar's own).
function tokenize(grammar, text) {
  let state = textmate.INITIAL;
  const out = [];
  text.split('\n').forEach((line, n) => {
    const r = grammar.tokenizeLine(line, state);
    assert(!r.stoppedEarly, `line ${n + 1} stopped early`);
    for (const t of r.tokens) out.push({ line: n, text: line.slice(t.startIndex, t.endIndex), scopes: t.scopes.slice(1) });
    state = r.ruleStack;
  });
  return out;
}

const innermost = (t) => t.scopes[t.scopes.length - 1] || '(none)';
const show = (tokens) => tokens.map((t) => `  ${JSON.stringify(t.text)} ${t.scopes.join(' ')}`).join('\n');

// The non-blank tokens of `text` are exactly `expected`: [text, innermost scope] pairs.
function scopes(grammar, text, expected) {
  const tokens = tokenize(grammar, text).filter((t) => t.text.trim() !== '');
  const got = tokens.map((t) => [t.text, innermost(t)]);
  assert.deepStrictEqual(got, expected, `tokens of ${JSON.stringify(text)}:\n${show(tokens)}`);
}

const cases = [];
const test = (name, fn) => cases.push({ name, fn });

// ---- ROUTE ----------------------------------------------------------------------------------
// A ROUTE's Node.event, after ROUTE or TO.
const routeEnd = (node, event) => [
  [node, 'variable.other.node.vrml'], ['.', 'punctuation.accessor.vrml'], [event, 'variable.other.event.vrml'],
];
test('ROUTE on one line', (g) => scopes(g, 'ROUTE Clock.fraction_changed TO Mover.set_fraction', [
  ['ROUTE', 'keyword.control.route.vrml'], ...routeEnd('Clock', 'fraction_changed'),
  ['TO', 'keyword.control.route.vrml'], ...routeEnd('Mover', 'set_fraction'),
]));
test('ROUTE with a comment before TO on the next line', (g) => scopes(g, 'ROUTE A.x # c\n  TO B.y', [
  ['ROUTE', 'keyword.control.route.vrml'], ...routeEnd('A', 'x'),
  ['#', 'punctuation.definition.comment.vrml'], [' c', 'comment.line.number-sign.vrml'],
  ['TO', 'keyword.control.route.vrml'], ...routeEnd('B', 'y'),
]));
test('ROUTE with every word on its own line, then the next statement', (g) => scopes(g, 'ROUTE # from\n  Clock.isActive\n  # to\n  TO\n  Lamp.on\nDEF Lamp2 PointLight {}', [
  ['ROUTE', 'keyword.control.route.vrml'], ['#', 'punctuation.definition.comment.vrml'], [' from', 'comment.line.number-sign.vrml'],
  ...routeEnd('Clock', 'isActive'), ['#', 'punctuation.definition.comment.vrml'], [' to', 'comment.line.number-sign.vrml'],
  ['TO', 'keyword.control.route.vrml'], ...routeEnd('Lamp', 'on'),
  ['DEF', 'keyword.other.def.vrml'], ['Lamp2', 'variable.other.definition.vrml'], ['PointLight', 'entity.name.type.node.vrml'],
  ['{', 'punctuation.section.block.begin.vrml'], ['}', 'punctuation.section.block.end.vrml'],
]));
test('ROUTE in a node body, with names of digits and dashes and a space before a dot', (g) => scopes(g, 'Group { ROUTE Time_102.fraction_changed TO pos-1 .set_fraction }', [
  ['Group', 'entity.name.type.node.vrml'], ['{', 'punctuation.section.block.begin.vrml'],
  ['ROUTE', 'keyword.control.route.vrml'], ...routeEnd('Time_102', 'fraction_changed'),
  ['TO', 'keyword.control.route.vrml'], ...routeEnd('pos-1', 'set_fraction'),
  ['}', 'punctuation.section.block.end.vrml'],
]));
test('a half-typed ROUTE does not take the next statement', (g) => scopes(g, 'ROUTE A.x TO\n}\nTransform {}', [
  ['ROUTE', 'keyword.control.route.vrml'], ...routeEnd('A', 'x'), ['TO', 'keyword.control.route.vrml'],
  ['}', 'punctuation.section.block.end.vrml'],
  ['Transform', 'entity.name.type.node.vrml'], ['{', 'punctuation.section.block.begin.vrml'], ['}', 'punctuation.section.block.end.vrml'],
]));

// ---- X3D statements -------------------------------------------------------------------------
test('PROFILE and COMPONENT name:level', (g) => scopes(g, 'PROFILE Immersive\nCOMPONENT H-Anim:1 COMPONENT\n  Geospatial:2', [
  ['PROFILE', 'keyword.other.x3d.vrml'], ['Immersive', 'entity.name.namespace.profile.vrml'],
  ['COMPONENT', 'keyword.other.x3d.vrml'], ['H-Anim', 'entity.name.namespace.component.vrml'],
  [':', 'punctuation.separator.level.vrml'], ['1', 'constant.numeric.level.vrml'],
  ['COMPONENT', 'keyword.other.x3d.vrml'], ['Geospatial', 'entity.name.namespace.component.vrml'],
  [':', 'punctuation.separator.level.vrml'], ['2', 'constant.numeric.level.vrml'],
]));
test('IMPORT Inline.exported AS local, and without AS', (g) => scopes(g, 'IMPORT Inl.Light AS OtherLight\nIMPORT Inl.Clock # c\nDEF T Transform {}', [
  ['IMPORT', 'keyword.other.x3d.vrml'], ['Inl', 'variable.other.node.vrml'], ['.', 'punctuation.accessor.vrml'],
  ['Light', 'variable.other.exported.vrml'], ['AS', 'keyword.other.x3d.vrml'], ['OtherLight', 'variable.other.definition.vrml'],
  ['IMPORT', 'keyword.other.x3d.vrml'], ['Inl', 'variable.other.node.vrml'], ['.', 'punctuation.accessor.vrml'],
  ['Clock', 'variable.other.exported.vrml'], ['#', 'punctuation.definition.comment.vrml'], [' c', 'comment.line.number-sign.vrml'],
  ['DEF', 'keyword.other.def.vrml'], ['T', 'variable.other.definition.vrml'], ['Transform', 'entity.name.type.node.vrml'],
  ['{', 'punctuation.section.block.begin.vrml'], ['}', 'punctuation.section.block.end.vrml'],
]));
test('EXPORT local AS exported, across lines, and without AS', (g) => scopes(g, 'EXPORT Local\n  AS Shared\nEXPORT Other\nTransform {}', [
  ['EXPORT', 'keyword.other.x3d.vrml'], ['Local', 'variable.other.node.vrml'],
  ['AS', 'keyword.other.x3d.vrml'], ['Shared', 'variable.other.definition.vrml'],
  ['EXPORT', 'keyword.other.x3d.vrml'], ['Other', 'variable.other.node.vrml'],
  ['Transform', 'entity.name.type.node.vrml'], ['{', 'punctuation.section.block.begin.vrml'], ['}', 'punctuation.section.block.end.vrml'],
]));

// ---- headers --------------------------------------------------------------------------------
const header = (kind, version, encoding, rest) => [
  ['#', 'punctuation.definition.header.vrml'], [kind, 'keyword.other.header.vrml'], [version, 'constant.numeric.version.vrml'],
  ...(encoding ? [[encoding, 'constant.language.encoding.vrml']] : []),
  ...(rest ? [[rest, 'comment.line.number-sign.vrml']] : []),
];
const firstLine = new RegExp(language.firstLine);
for (const [line, expected] of [
  ['#VRML V2.0 utf8', header('VRML', 'V2.0', 'utf8')],
  ['#VRML V2.0', header('VRML', 'V2.0')],
  ['#X3D V3.3 utf8', header('X3D', 'V3.3', 'utf8')],
  ['#X3D V4.0 utf8 made by hand', header('X3D', 'V4.0', 'utf8', ' made by hand')],
]) {
  test(`header ${line}, and package.json's firstLine takes it`, (g) => {
    scopes(g, `${line}\nShape {}`, [...expected, ['Shape', 'entity.name.type.node.vrml'], ['{', 'punctuation.section.block.begin.vrml'], ['}', 'punctuation.section.block.end.vrml']]);
    assert(firstLine.test(line), `firstLine ${language.firstLine} does not take ${line}`);
  });
}
test('a header after the first line is a comment; firstLine takes no other first line', (g) => {
  scopes(g, 'Shape {}\n#VRML V2.0 utf8', [['Shape', 'entity.name.type.node.vrml'], ['{', 'punctuation.section.block.begin.vrml'], ['}', 'punctuation.section.block.end.vrml'],
    ['#', 'punctuation.definition.comment.vrml'], ['VRML V2.0 utf8', 'comment.line.number-sign.vrml']]);
  for (const line of ['#VRML V1.0 ascii', '# VRML V2.0 utf8', '#VRML V2.00', 'Shape {}']) assert(!firstLine.test(line), `firstLine takes ${line}`);
});

// ---- scripts --------------------------------------------------------------------------------
// A token's scopes hold the one package.json maps to JavaScript: VS Code then treats the code
// as JavaScript (comment toggling, brackets) and the JavaScript grammar's scopes colour it.
const jsScope = () => {
  const mapped = Object.entries(contributed.embeddedLanguages || {}).filter(([, id]) => id === 'javascript');
  assert.strictEqual(mapped.length, 1, 'package.json maps one scope to javascript in embeddedLanguages');
  return mapped[0][0];
};
const isJs = (t) => t.scopes.includes(jsScope()) && t.scopes.includes(JS_SCOPE);
for (const protocol of ['javascript', 'ecmascript', 'vrmlscript']) {
  test(`Script url "${protocol}: ..." is JavaScript, and VRML after it`, (g) => {
    const text = `DEF S Script {\n  url "${protocol}: function set_on(v) { // toggles \\"on\\"\n    n = \\"say \\\\\\"hi\\\\\\"\\" + 'it\\'s \\"x\\"'; }"\n  eventIn SFBool set_on\n}`;
    const tokens = tokenize(g, text).filter((t) => t.text.trim() !== '');
    const at = (s) => tokens.find((t) => t.text === s) || assert.fail(`no token ${s}:\n${show(tokens)}`);
    const quotes = tokens.filter((t) => t.text === '"');
    assert.strictEqual(quotes.length, 2, show(tokens));
    assert.strictEqual(innermost(quotes[0]), 'punctuation.definition.string.begin.vrml', show(tokens));
    assert.strictEqual(innermost(quotes[1]), 'punctuation.definition.string.end.vrml', show(tokens));
    assert.strictEqual(innermost(at(protocol)), 'keyword.other.protocol.vrml');
    const code = tokens.filter((t) => t.line <= 2 && tokens.indexOf(t) > tokens.indexOf(quotes[0]) + 2 && tokens.indexOf(t) < tokens.indexOf(quotes[1]));
    assert(code.length > 10 && code.every(isJs), `the code is not all JavaScript:\n${show(code)}`);
    const expectJs = [
      ['function', 'storage.type.function.js'], ['set_on', 'entity.name.function.js'], ['v', 'variable.parameter.js'],
      [' toggles \\"on\\"', 'comment.line.double-slash.js'], ['n', 'variable.other.readwrite.js'],
      ['say ', 'string.quoted.double.js'], ['\\\\\\"', 'constant.character.escape.js'], ['hi', 'string.quoted.double.js'],
      ['+', 'keyword.operator.arithmetic.js'], ['it', 'string.quoted.single.js'], ['x', 'string.quoted.single.js'], ['}', 'punctuation.definition.block.js'],
    ];
    for (const [s, scope] of expectJs) assert.strictEqual(innermost(at(s)), scope, `${s}:\n${show(code)}`);
    const after = tokens.filter((t) => t.line >= 3);
    assert.deepStrictEqual(after.map((t) => [t.text, innermost(t)]), [
      ['eventIn', 'storage.modifier.access.vrml'], ['SFBool', 'storage.type.field.vrml'], ['set_on', 'variable.other.property.vrml'],
      ['}', 'punctuation.section.block.end.vrml'],
    ], show(after));
  });
}
test('a url that is not a script is a plain string', (g) => scopes(g, 'url [ "javascriptish.js" "http://x/a.wrl" ]', [
  ['url', 'variable.other.property.vrml'], ['[', 'punctuation.section.brackets.begin.vrml'],
  ['"', 'punctuation.definition.string.begin.vrml'], ['javascriptish.js', 'string.quoted.double.vrml'], ['"', 'punctuation.definition.string.end.vrml'],
  ['"', 'punctuation.definition.string.begin.vrml'], ['http://x/a.wrl', 'string.quoted.double.vrml'], ['"', 'punctuation.definition.string.end.vrml'],
  [']', 'punctuation.section.brackets.end.vrml'],
]));

// A scene coded by `wrlc encode`: each coded PROTO's Script carries its decoder as one long
// javascript: url. The decoder is JavaScript up to its closing quote, and the scene after it
// is VRML again.
const coded = process.argv[2];
if (coded) {
  test(`the decoders in ${path.basename(coded)} are JavaScript, the rest VRML`, (g) => {
    const text = fs.readFileSync(coded, 'utf8');
    const start = process.hrtime.bigint();
    const tokens = tokenize(g, text);
    const ms = Number(process.hrtime.bigint() - start) / 1e6;
    const lines = text.split('\n');
    const scripts = lines.map((l, n) => [l, n]).filter(([l]) => /^\s*url "javascript:/.test(l)).map(([, n]) => n);
    assert(scripts.length >= 1, 'the coded scene has no javascript: url');
    for (const n of scripts) {
      const line = tokens.filter((t) => t.line === n);
      const open = line.findIndex((t) => t.text === '"');
      const close = line.findIndex((t, i) => i > open && t.text === '"');
      assert.deepStrictEqual(line.slice(open, open + 3).map(innermost), ['punctuation.definition.string.begin.vrml', 'keyword.other.protocol.vrml', 'punctuation.separator.protocol.vrml']);
      assert.strictEqual(close, line.length - 1, `line ${n + 1}: the url's closing quote is not its last token`);
      assert.strictEqual(innermost(line[close]), 'punctuation.definition.string.end.vrml');
      const code = line.slice(open + 3, close);
      assert(code.every(isJs), `line ${n + 1}: not all JavaScript`);
      assert(code.some((t) => t.text === 'initialize' && innermost(t) === 'entity.name.function.js'), `line ${n + 1}: no function initialize`);
      assert(code.some((t) => innermost(t) === 'string.quoted.double.js'), `line ${n + 1}: no JavaScript string`);
    }
    const outside = tokens.filter((t) => !scripts.includes(t.line));
    const stray = outside.filter((t) => t.scopes.some((s) => s.endsWith('.js')));
    assert.deepStrictEqual(stray.slice(0, 5).map((t) => `${t.line + 1}: ${t.text}`), [], 'JavaScript scopes outside the scripts');
    const types = new Set(outside.map(innermost));
    for (const s of ['entity.name.type.node.vrml', 'variable.other.property.vrml', 'constant.numeric.vrml', 'storage.type.proto.vrml']) {
      assert(types.has(s), `no ${s} outside the scripts`);
    }
    const longest = Math.max(...scripts.map((n) => lines[n].length));
    return `${scripts.length} decoders (the longest ${longest} characters), ${text.length} characters in ${ms.toFixed(0)} ms`;
  });
}

// ---- long lines -----------------------------------------------------------------------------
// One line of a 174,000-character number list, and one of a long MFString: tokenized to the
// end with every value scoped. The time is printed, not asserted; so is the time for the same
// kind of line at a quarter and half the length, for a reader to see that it grows linearly.
const LONG = 174000;
const numberLine = (n) => {
  const parts = ['  point ['];
  let length = parts[0].length + 2;
  for (let i = 0; length < n; i++) {
    const value = i % 3 === 2 ? `${(i * 0.37).toFixed(3)}e-2,` : `${-(i % 997) / 8}`;
    parts.push(value);
    length += value.length + 1;
  }
  return parts.join(' ') + ' ]';
};
const stringLine = (n) => {
  const parts = ['  url ['];
  let length = parts[0].length + 2;
  for (let i = 0; length < n; i++) {
    const value = `"textures/tile ${i}.png"`;
    parts.push(value);
    length += value.length + 1;
  }
  return parts.join(' ') + ' ]';
};
const timed = (g, line) => {
  const start = process.hrtime.bigint();
  const r = g.tokenizeLine(line, textmate.INITIAL);
  return { r, ms: Number(process.hrtime.bigint() - start) / 1e6 };
};
for (const [kind, make, check] of [
  ['number list', numberLine, (line, tokens) => {
    const numbers = line.match(/-?[0-9.]+(?:e-2)?/g).length;
    const scoped = tokens.filter((t) => innermost(t) === 'constant.numeric.vrml');
    assert.strictEqual(scoped.length, numbers, 'every number is a number');
    assert(scoped.every((t) => /^-?[0-9.]+(?:e-2)?$/.test(t.text)), 'number tokens are whole numbers');
  }],
  ['MFString', stringLine, (line, tokens) => {
    const strings = line.split('"').length / 2 | 0;
    assert.strictEqual(tokens.filter((t) => innermost(t) === 'punctuation.definition.string.begin.vrml').length, strings);
    assert.strictEqual(tokens.filter((t) => /^textures\/tile [0-9]+\.png$/.test(t.text) && innermost(t) === 'string.quoted.double.vrml').length, strings);
  }],
]) {
  test(`a ${LONG}-character ${kind} line`, (g) => {
    const line = make(LONG);
    assert(line.length >= LONG && line.length < LONG + 40, `${line.length} characters`);
    const times = [LONG / 4, LONG / 2].map((n) => `${n}: ${timed(g, make(n)).ms.toFixed(0)} ms`);
    const { r, ms } = timed(g, line);
    assert(!r.stoppedEarly);
    assert.strictEqual(r.tokens[r.tokens.length - 1].endIndex, line.length, 'tokens to the end of the line');
    const tokens = r.tokens.map((t) => ({ text: line.slice(t.startIndex, t.endIndex), scopes: t.scopes.slice(1) }));
    assert.strictEqual(innermost(tokens.find((t) => t.text === 'point' || t.text === 'url')), 'variable.other.property.vrml');
    assert.strictEqual(innermost(tokens[tokens.length - 1]), 'punctuation.section.brackets.end.vrml');
    check(line, tokens);
    return `${line.length} characters, ${r.tokens.length} tokens in ${ms.toFixed(0)} ms (${times.join(', ')})`;
  });
}

(async () => {
  const grammar = await loadGrammar();
  let failed = 0;
  for (const { name, fn } of cases) {
    try {
      const note = fn(grammar);
      console.log(`ok - ${name}${note ? `: ${note}` : ''}`);
    } catch (e) {
      failed++;
      console.log(`FAILED - ${name}\n${e.message}`);
    }
  }
  console.log(`grammar: ${cases.length - failed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
