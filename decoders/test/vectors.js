#!/usr/bin/env node
// Runs the JavaScript decoders over test vectors written by the Rust side and compares value
// for value, as f32 bit patterns.
//
//   node decoders/test/vectors.js [--no-dist] [--show N] [--timeout MS] FILE.jsonl...
//
// A vector file has one JSON object a line (docs: decoders/README.md):
//   {"id": ..., "type": "CodedPositionInterpolator", "in": {...}, "out": {...}}
//   {"id": ..., "type": ..., "in": {...}, "error": "the Rust decoder's message"}
// Each vector runs through
//   core:          the core decoder (src/, joined as build.mjs joins it, run in a vm context);
//   dist/<script>.js vrml97: each Script of the type (sources.js) in a VRML97 stand-in
//                  (portable API only; the version 1-2 mesh Script must refuse version 3);
//   dist/<script>.js xite: the same in an X_ITE-like stand-in (typed-array getValue/setValue).
// Where "error" is given, the core must throw and the Script must report
// "<type>: <reason>" with Browser.print and leave its node empty; elsewhere neither may happen
// and every output array must equal "out". Prints "N vectors, M mismatches" per type and the
// first mismatches; exits 1 on any mismatch, or if a file holds no vector. The decoders' loops
// are bounded by their input, so no call can hang; --timeout MS (off by default, it costs a
// watchdog thread per call) turns a call that runs longer into a mismatch.
'use strict';
var fs = require('fs');
var path = require('path');
var readline = require('readline');
var vm = require('vm');
var sources = require('../sources.js');
var Env = require('./script-env.js').Env;

var DIST = path.join(__dirname, '..', 'dist');
var FLOAT_FIELDS = { key: 1, keyValue: 1, coord: 1, texCoord: 1, color: 1, normal: 1 };

var args = process.argv.slice(2);
var opts = { dist: true, show: 10, timeout: 0, files: [] };
for (var ai = 0; ai < args.length; ai++) {
  if (args[ai] === '--no-dist') opts.dist = false;
  else if (args[ai] === '--show') opts.show = +args[++ai];
  else if (args[ai] === '--timeout') opts.timeout = +args[++ai];
  else opts.files.push(args[ai]);
}
if (!opts.files.length) {
  console.error('usage: node decoders/test/vectors.js [--no-dist] [--show N] [--timeout MS] FILE.jsonl...');
  process.exit(2);
}

var f32bits = new Float32Array(1);
var u32bits = new Uint32Array(f32bits.buffer);
function bitsOf(x) {
  f32bits[0] = x;
  return u32bits[0];
}
function valueOfBits(b) {
  u32bits[0] = b;
  return f32bits[0];
}
function hex(b) {
  return '0x' + ('00000000' + b.toString(16)).slice(-8);
}

// The first difference between the expected "out" and what a decoder gave, or null.
function compare(expected, actual, exactF32) {
  var keys = Object.keys(expected), k, e, a, i, isFloat;
  for (var ki = 0; ki < keys.length; ki++) {
    k = keys[ki];
    e = expected[k];
    a = actual ? actual[k] : undefined;
    isFloat = FLOAT_FIELDS[k] === 1;
    if (e === null) {
      if (a != null) return k + ': expected null, got ' + a.length + ' numbers';
      continue;
    }
    if (a == null) return k + ': expected ' + e.length + ' numbers, got ' + a;
    if (typeof a.length !== 'number') return k + ': not an array';
    for (i = 0; i < Math.min(a.length, e.length); i++) {
      if (typeof a[i] !== 'number') return k + '[' + i + ']: ' + typeof a[i] + ', not a number';
      if (isFloat) {
        if (exactF32 && !(Math.fround(a[i]) === a[i] || a[i] !== a[i])) return k + '[' + i + '] = ' + a[i] + ' is not an f32 value';
        if (bitsOf(a[i]) !== e[i]) return k + '[' + i + ']: got ' + a[i] + ' (' + hex(bitsOf(a[i])) + '), expected ' + valueOfBits(e[i]) + ' (' + hex(e[i]) + ')';
      } else if (a[i] !== e[i]) {
        return k + '[' + i + ']: got ' + a[i] + ', expected ' + e[i];
      }
    }
    if (a.length !== e.length) return k + ': ' + a.length + ' numbers, expected ' + e.length + (a.length > e.length ? '' : ' (the first ' + a.length + ' agree)');
  }
  return null;
}

var coreCache = {};
function core(type) {
  if (coreCache[type]) return coreCache[type];
  var c = { type: type };
  if (!sources.TYPES[type]) c.unavailable = 'unknown type ' + type;
  else if (sources.missing(type).filter(function (n) { return !/-script\.js$/.test(n); }).length) c.unavailable = 'core sources missing: ' + sources.missing(type).join(', ');
  else {
    c.ctx = vm.createContext({});
    c.ctx.__core = new vm.Script(sources.enclosed(sources.coreFiles(type), ['decode' + type]), { filename: type + '.core.js' }).runInContext(c.ctx);
    c.call = new vm.Script('__result = __core.decode' + type + '(__input)', { filename: 'call' });
  }
  coreCache[type] = c;
  return c;
}

function runCore(type, input) {
  var c = core(type);
  if (c.unavailable) return { problem: c.unavailable };
  c.ctx.__input = input;
  c.ctx.__result = undefined;
  try {
    c.call.runInContext(c.ctx, opts.timeout ? { timeout: opts.timeout } : {});
  } catch (e) {
    if (e && e.code === 'ERR_SCRIPT_EXECUTION_TIMEOUT') return { problem: 'no result within ' + opts.timeout + ' ms' };
    return { error: e && e.message !== undefined ? e.message : String(e) };
  }
  return { out: c.ctx.__result };
}

// Script globals and nodes for a vector, per type.
var PROTO_DEFAULTS = {
  CodedIndexedFaceSet: { version: 1, coord: null, coordIndex: [], pos: 0, pred: 0, texCoord: null, texCoordIndex: [], tex: 0, iso: 0, dup: [], order: [], plain: [], color: null, colorIndex: [], colorPerVertex: true, normal: null, normalIndex: [], normalPerVertex: true, nrm: 0, data: '' },
  CodedPositionInterpolator: { version: 1, key: [], ks: 0, keyValue: [], pos: 0, data: '' },
  CodedOrientationInterpolator: { version: 1, key: [], ks: 0, keyValue: [], axs: 0, ang: 0, data: '' },
  CodedPointSet: { version: 3, coord: null, pos: 0, data: '' },
};
var MESH_NODES = { coord: ['Coordinate', 'point', 'MFVec3f'], texCoord: ['TextureCoordinate', 'point', 'MFVec2f'], color: ['Color', 'color', 'MFColor'], normal: ['Normal', 'vector', 'MFVec3f'] };
var MESH_MF = { coordIndex: 'MFInt32', texCoordIndex: 'MFInt32', dup: 'MFInt32', order: 'MFInt32', plain: 'MFString', colorIndex: 'MFInt32', normalIndex: 'MFInt32' };

// The Script's fields as the PROTO body gives them: the coded node's Coordinate as the Script
// field coord; its texCoord, color and normal as the nodes of the body's IndexedFaceSet ifs
// (IS'd there), which has no coord until the Script gives it one. A plain attribute is an
// untouchable node (any use is a problem), whatever "in" holds for it.
function setUp(env, type, input) {
  var g = {}, d = PROTO_DEFAULTS[type], names = Object.keys(d), held = {};
  names.forEach(function (n) {
    g[n] = input[n] === undefined ? d[n] : input[n];
  });
  g.__plain = g.plain || [];
  if (type === 'CodedIndexedFaceSet') {
    Object.keys(MESH_NODES).forEach(function (n) {
      var m = MESH_NODES[n], fields = {}, values = {}, plain = n !== 'coord' && g.__plain.indexOf(n) >= 0;
      fields[m[1]] = m[2];
      values[m[1]] = g[n] || [];
      held[n] = g[n] === null && !plain ? null : env.node(m[0], fields, values, plain);
      delete g[n];
    });
    Object.keys(MESH_MF).forEach(function (n) {
      g[n] = env.mf(MESH_MF[n], g[n]);
    });
    g.coord = held.coord;
    g.ifs = env.node('IndexedFaceSet', { coord: 'SFNode', coordIndex: 'MFInt32', texCoord: 'SFNode', texCoordIndex: 'MFInt32', color: 'SFNode', colorIndex: 'MFInt32', normal: 'SFNode', normalIndex: 'MFInt32' }, { texCoord: held.texCoord, color: held.color, normal: held.normal });
    g.__held = held;
  } else if (type === 'CodedPointSet') {
    // The coded node's Coordinate, and the body's PointSet, which has none until the Script
    // gives it that one.
    g.coord = g.coord === null ? null : env.node('Coordinate', { point: 'MFVec3f' }, { point: g.coord });
    g.__held = g.coord;
    g.ps = env.node('PointSet', { coord: 'SFNode', color: 'SFNode' }, {});
  } else {
    var kv = type === 'CodedPositionInterpolator' ? 'MFVec3f' : 'MFRotation';
    g.key = env.mf('MFFloat', g.key);
    g.keyValue = env.mf(kv, g.keyValue);
    g.interp = env.node(type.slice(5), { key: 'MFFloat', keyValue: kv });
  }
  return g;
}

// What the Script left in its nodes, in the shape of "out" (a plain attribute as null, as the
// Rust decoder gives it). The attribute nodes must still be those the IndexedFaceSet held, and
// its coord the coded node's Coordinate: the values are written in place.
function results(env, type, g) {
  if (type === 'CodedPointSet') {
    if (g.ps.coord && g.ps.coord !== g.__held) env.problems.push('ps.coord is not the coded node\'s Coordinate');
    return { coord: g.ps.coord ? env.values(g.ps.coord, 'point') : null };
  }
  if (type !== 'CodedIndexedFaceSet') return { key: env.values(g.interp, 'key'), keyValue: env.values(g.interp, 'keyValue') };
  var ifs = g.ifs, r = {};
  r.coordIndex = env.values(ifs, 'coordIndex');
  // A plain coord (another node's points) is left as it is: null, as the Rust decoder gives it.
  r.coord = ifs.coord && g.__plain.indexOf('coord') < 0 ? env.values(ifs.coord, 'point') : null;
  if (ifs.coord && ifs.coord !== g.__held.coord) env.problems.push('ifs.coord is not the coded node\'s Coordinate');
  Object.keys(MESH_NODES).forEach(function (n) {
    if (n === 'coord') return;
    var node = ifs[n];
    if (node !== g.__held[n]) env.problems.push('ifs.' + n + ' is not the node it held');
    r[n] = node && g.__plain.indexOf(n) < 0 ? env.values(node, MESH_NODES[n][1]) : null;
    r[n + 'Index'] = env.values(ifs, n + 'Index');
  });
  return r;
}

var distCache = {};
function dist(script, flavour) {
  var id = script + ' ' + flavour;
  if (distCache[id]) return distCache[id];
  var d = { script: script, flavour: flavour }, file = path.join(DIST, script + '.js');
  if (!fs.existsSync(file)) d.unavailable = 'dist/' + script + '.js does not exist';
  else {
    d.env = new Env(flavour);
    d.ctx = d.env.context();
    // As X_ITE does, inside a function: the Script's own top-level names are locals there.
    d.ctx.__initialize = new vm.Script('(function () {\n' + fs.readFileSync(file, 'utf8') + '\n;return initialize;\n})()', { filename: 'dist/' + script + '.js' }).runInContext(d.ctx);
    d.call = new vm.Script('__initialize()', { filename: 'call' });
  }
  distCache[id] = d;
  return d;
}

// Runs a Script; the outcome: { out } or { printed } (its error reports), or { problem }.
function runDist(script, type, flavour, input) {
  var d = dist(script, flavour);
  if (d.unavailable) return { problem: d.unavailable };
  var env = d.env, g;
  env.problems = [];
  env.printed = [];
  try {
    g = setUp(env, type, input);
  } catch (e) {
    return { problem: 'the test could not set up the Script: ' + (e && e.message) };
  }
  Object.keys(g).forEach(function (n) {
    if (!/^__/.test(n)) d.ctx[n] = g[n];
  });
  try {
    d.call.runInContext(d.ctx, opts.timeout ? { timeout: opts.timeout } : {});
  } catch (e) {
    if (e && e.code === 'ERR_SCRIPT_EXECUTION_TIMEOUT') return { problem: 'initialize() did not return within ' + opts.timeout + ' ms' };
    return { problem: 'initialize() threw: ' + (e && e.message !== undefined ? e.message : e) };
  }
  var out;
  try {
    out = results(env, type, g);
  } catch (e) {
    return { problem: 'reading the results: ' + (e && e.message) };
  }
  if (env.problems.length) return { problem: 'Script API misuse: ' + env.problems[0] };
  return { out: out, printed: env.printed.slice() };
}

// A node that did not decode: no coord, and no index written (its attribute nodes are the
// instance's, left as they were).
function isEmptyOut(out) {
  return Object.keys(out).every(function (k) {
    return out[k] === null || out[k].length === 0 || (MESH_NODES[k] && k !== 'coord');
  });
}

// Whether a browser can hold the vector's fields at all: an MFVec3f (MFRotation) holds whole
// triples (quadruples), and a point set's Coordinate whole points. Other vectors are checked on
// the core only.
var DIMS = { CodedPositionInterpolator: 3, CodedOrientationInterpolator: 4 };
function representable(v) {
  if (v.type === 'CodedPointSet') return !v.in.coord || v.in.coord.length % 3 === 0;
  return !DIMS[v.type] || !v.in.keyValue || v.in.keyValue.length % DIMS[v.type] === 0;
}

// The first problem of one vector under one check (core, or a dist/ Script in a flavour of
// browser), or null. The mesh Script of versions 1 and 2, and the interpolator Script of
// version 1, must report a version 3 node.
function check(v, which, script) {
  var r;
  if (which === 'core') {
    r = runCore(v.type, v.in);
    if (r.problem) return r.problem;
    if (v.error !== undefined) return r.error !== undefined ? null : 'decoded, but Rust says: ' + v.error;
    if (r.error !== undefined) return 'threw "' + r.error + '"';
    return compare(v.out, r.out, true);
  }
  if (!representable(v)) return null;
  r = runDist(script, v.type, which, v.in);
  if (r.problem) return r.problem;
  var prefix = v.type + ': ';
  var reports = r.printed.filter(function (s) {
    return s.indexOf(prefix) === 0;
  });
  if (reports.length !== r.printed.length) return 'printed "' + r.printed[0] + '"';
  // (A CodedPointSet has version 3 only, and its one Script reads it.)
  var refused = v.error !== undefined ? v.error : v.in.version === 3 && !/-v3$/.test(script) && v.type !== 'CodedPointSet' ? 'version 3, and this Script does not read it' : undefined;
  if (refused !== undefined) {
    if (reports.length !== 1) return 'expected one report "' + prefix + '...", printed ' + reports.length + ' (Rust says: ' + refused + ')';
    if (!isEmptyOut(r.out)) return 'reported the error but did not leave the node empty';
    return null;
  }
  if (reports.length) return 'reported "' + reports[0] + '"';
  return compare(v.out, r.out, false);
}

var stats = {};
function statsOf(type) {
  return stats[type] || (stats[type] = { vectors: 0, mismatches: 0, errors: 0, shown: [] });
}

function runVector(v, where) {
  var s = statsOf(v.type), checks = [['core']], bad = [];
  if (opts.dist) sources.scriptsOf(v.type).forEach(function (script) {
    checks.push(['vrml97', script], ['xite', script]);
  });
  s.vectors++;
  if (v.error !== undefined) s.errors++;
  for (var i = 0; i < checks.length; i++) {
    var p = check(v, checks[i][0], checks[i][1]);
    if (p) bad.push((checks[i][1] ? 'dist/' + checks[i][1] + '.js ' + checks[i][0] : 'core') + ': ' + p);
  }
  if (bad.length) {
    s.mismatches++;
    if (s.shown.length < opts.show) s.shown.push({ id: v.id, where: where, problems: bad });
  }
}

async function runFile(file) {
  var rl = readline.createInterface({ input: fs.createReadStream(file), crlfDelay: Infinity });
  var n = 0, line = 0;
  for await (var text of rl) {
    line++;
    if (!text.trim()) continue;
    var v;
    try {
      v = JSON.parse(text);
    } catch (e) {
      throw new Error(file + ':' + line + ': not JSON: ' + e.message);
    }
    if (!v.type || !v.in || (v.out === undefined) === (v.error === undefined)) throw new Error(file + ':' + line + ': a vector needs type, in, and out or error');
    runVector(v, file + ':' + line);
    n++;
  }
  return n;
}

(async function main() {
  var failed = false;
  for (var i = 0; i < opts.files.length; i++) {
    var n = await runFile(opts.files[i]);
    if (!n) {
      console.error(opts.files[i] + ': no vectors');
      failed = true;
    }
  }
  Object.keys(stats).sort().forEach(function (type) {
    var s = stats[type];
    console.log(type + ': ' + s.vectors + ' vectors, ' + s.mismatches + ' mismatches (' + s.errors + ' of the vectors expect an error)');
    s.shown.forEach(function (m) {
      console.log('  ' + m.id + ' (' + m.where + ')');
      m.problems.forEach(function (p) {
        console.log('    ' + p);
      });
    });
    if (s.mismatches) failed = true;
  });
  process.exit(failed ? 1 : 0);
})().catch(function (e) {
  console.error(e && e.stack ? e.stack : e);
  process.exit(1);
});
