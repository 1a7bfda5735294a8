// Builds decoders/dist/<script>.js for each Script (sources.js: one for each interpolator type,
// two for the mesh): its source files joined and minified by terser into one line of ECMAScript 5 with no trailing newline. Only
// the top-level `initialize` keeps its name; the Script's fields (version, key, interp, ...)
// are free names and are never renamed. The output depends only on the sources and on the
// terser version pinned in package-lock.json, so it is reproducible byte for byte.
//
//   node build.mjs           build, print the sizes, write them into README.md
//   node build.mjs --check   build in memory; exit 1 if dist/ (or README.md's sizes) differ
//   --budget                 also exit 1 if the three (the version 1-2 mesh Script and the two
//                            interpolator Scripts), gzipped together, exceed 4,924 bytes
import { readFileSync, writeFileSync, existsSync, mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { gzipSync } from 'node:zlib';
import { createRequire } from 'node:module';
import { minify } from 'terser';
import * as acorn from 'acorn';

const require = createRequire(import.meta.url);
const sources = require('./sources.js');
const here = dirname(fileURLToPath(import.meta.url));
const check = process.argv.includes('--check');
const strictBudget = process.argv.includes('--budget');
const BUDGET = 4924;

// Short names from one fixed sequence, the same in every Script: terser's default orders the
// letters by their frequency in each output, so the Scripts' shared code (fieldValues, the
// error report, the number checks) came out under different names in each, which gzip, over
// the Scripts of one file together, could not match.
const NAME_LETTERS = 'eonrtufailcksdvhgpxymbwjqzEONRTUFAILCKSDVHGPXYMBWJQZ';
const names = {
  get(n) {
    let s = NAME_LETTERS[n % NAME_LETTERS.length];
    for (n = Math.floor(n / NAME_LETTERS.length); n > 0; n = Math.floor(n / NAME_LETTERS.length)) {
      n--;
      s += NAME_LETTERS[n % NAME_LETTERS.length];
    }
    return s;
  },
};

const terserOptions = {
  ecma: 5,
  toplevel: true,
  compress: { passes: 3, top_retain: ['initialize'] },
  mangle: { reserved: ['initialize'], nth_identifier: names },
  format: { ecma: 5, ascii_only: true },
};

// Minified code must be plain ES5 with a top-level function initialize.
function verify(type, code) {
  if (/[\r\n]/.test(code)) throw new Error(`${type}: the minified code has a line break`);
  const ast = acorn.parse(code, { ecmaVersion: 5, sourceType: 'script' });
  const init = ast.body.some((s) => s.type === 'FunctionDeclaration' && s.id.name === 'initialize');
  if (!init) throw new Error(`${type}: no top-level function initialize`);
}

// The joined sources inside one function: X_ITE runs a Script's text inside
// `with (globalObject) { eval(text) }`, so every name at the Script's top level is looked up
// through that object (WAIST.wrl's mesh: 3.5 s to decode that way, 0.25 s as local names).
// The top-level initialize calls the sources' own; the globals used in loops come in as
// parameters, so they too are local names.
function wrap(text) {
  return `function initialize() {\n(function (Math, isFinite, Error) {\n${text}\ninitialize();\n})(Math, isFinite, Error);\n}\n`;
}

async function build(type) {
  const files = sources.files(type);
  const missing = sources.missing(type);
  if (missing.length) return { type, missing };
  const text = wrap(sources.concat(files));
  acorn.parse(text, { ecmaVersion: 5, sourceType: 'script' });
  const out = await minify(text, terserOptions);
  const code = out.code.replace(/;$/, '');
  verify(type, code);
  return { type, files, code };
}

const gz = (s) => gzipSync(Buffer.from(s), { level: 9 }).length;

// The sizes: each file minified and gzipped, and the three in one text as a coded file carries
// them (embedded, or in the wrlc-decoders.wrl that extern: names), gzipped together: with the
// version 1-2 mesh Script (the budget), and with the version 1-3 one, which only files with
// version 3 nodes carry. The two interpolator Scripts are one text, which a file carrying both
// stores about once.
function sizeTable(built) {
  const rows = ['| file | minified bytes | gzipped bytes (zlib level 9) |', '|---|---:|---:|'];
  for (const b of built) rows.push(`| dist/${b.type}.js | ${b.code.length} | ${gz(b.code)} |`);
  const pick = (names) => names.map((n) => built.find((b) => b.type === n));
  const budgeted = pick(sources.BUDGETED);
  const sum = budgeted.reduce((n, b) => n + gz(b.code), 0);
  const raw = budgeted.reduce((n, b) => n + b.code.length, 0);
  const joined = gz(budgeted.map((b) => b.code).join('\n'));
  // A file carries a type's version 3 Script only when it has a version 3 node of that type.
  const together = (names) => {
    const set = pick(names);
    return [set.reduce((n, b) => n + b.code.length, 0), gz(set.map((b) => b.code).join('\n'))];
  };
  const [rawMesh3, joined3] = together(['CodedIndexedFaceSet-v3', 'CodedPositionInterpolator', 'CodedOrientationInterpolator']);
  const [rawInterp3, joinedInterp3] = together(['CodedIndexedFaceSet', 'CodedPositionInterpolator-v3', 'CodedOrientationInterpolator-v3']);
  const [rawAll3, joinedAll3] = together(['CodedIndexedFaceSet-v3', 'CodedPositionInterpolator-v3', 'CodedOrientationInterpolator-v3']);
  rows.push(`| the three (mesh versions 1–2), each gzipped on its own, summed | ${raw} | ${sum} |`);
  rows.push(`| the three (mesh versions 1–2) in one text, gzipped together (the budget: a file with all three types) | ${raw} | ${joined} |`);
  rows.push(`| the three with the mesh Script of versions 1–3 in one text, gzipped together (a file with a version 3 mesh) | ${rawMesh3} | ${joined3} |`);
  rows.push(`| the three with the interpolator Scripts of versions 1 and 3 in one text, gzipped together (a file with version 3 interpolators) | ${rawInterp3} | ${joinedInterp3} |`);
  rows.push(`| the three Scripts that read version 3 in one text, gzipped together (a file with version 3 meshes and interpolators; wrlc-decoders.wrl) | ${rawAll3} | ${joinedAll3} |`);
  return { text: rows.join('\n'), sum, joined, raw, joined3, joinedAll3 };
}

const BEGIN = '<!-- sizes: written by build.mjs -->';
const END = '<!-- end of sizes -->';

function withSizes(readme, table) {
  const a = readme.indexOf(BEGIN);
  const b = readme.indexOf(END);
  if (a < 0 || b < a) return readme;
  return readme.slice(0, a + BEGIN.length) + '\n' + table + '\n' + readme.slice(b);
}

const results = [];
for (const type of sources.scripts) results.push(await build(type));
let failed = false;
const built = results.filter((r) => r.code !== undefined);
for (const r of results) {
  if (r.missing) {
    const msg = `${r.type}: missing ${r.missing.map((n) => 'src/' + n).join(', ')}`;
    if (check) {
      console.error(`error: ${msg}`);
      failed = true;
    } else {
      console.warn(`warning: ${msg}; dist/${r.type}.js left as it is`);
    }
  }
}
for (const b of built) {
  const file = join(here, 'dist', b.type + '.js');
  if (check) {
    const old = existsSync(file) ? readFileSync(file, 'utf8') : null;
    if (old !== b.code) {
      console.error(`error: dist/${b.type}.js differs from a fresh build (run node build.mjs, commit dist/ and README.md)`);
      failed = true;
    }
  } else {
    mkdirSync(dirname(file), { recursive: true });
    writeFileSync(file, b.code);
  }
  console.log(`${b.type}: ${b.code.length} bytes, gzip -9 ${gz(b.code)} (${b.files.join(' ')})`);
}
if (built.length === sources.scripts.length) {
  const t = sizeTable(built);
  console.log(`together: ${t.raw} bytes; in one text gzipped ${t.joined}, each gzipped and summed ${t.sum} (budget ${BUDGET}); with the version 3 mesh Script ${t.joined3}, with all three version 3 Scripts ${t.joinedAll3}, ${t.joinedAll3 - BUDGET} over the budget`);
  if (t.joined > BUDGET) {
    console.error(`${strictBudget ? 'error' : 'warning'}: the three decoders take ${t.joined} bytes gzipped together, over the budget of ${BUDGET}`);
    if (strictBudget) failed = true;
  }
  const readmePath = join(here, 'README.md');
  if (existsSync(readmePath)) {
    const readme = readFileSync(readmePath, 'utf8');
    const updated = withSizes(readme, t.text);
    if (check && updated !== readme) {
      console.error('error: the sizes in README.md are not those of this build (run node build.mjs, commit dist/ and README.md)');
      failed = true;
    } else if (!check && updated !== readme) {
      writeFileSync(readmePath, updated);
    }
  }
}
if (check && !failed) console.log('dist/ is up to date');
process.exit(failed ? 1 : 0);
