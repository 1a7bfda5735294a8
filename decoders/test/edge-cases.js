// JavaScript-only checks of the decoders, no vectors needed:
//   node decoders/test/edge-cases.js
// - the number rules (round half away from zero, exact floor division, the key prediction with
//   |last - cur| beyond 2^53) against a BigInt reference;
// - random key fields against the same reference;
// - version 3: damaged data (cut, changed, lengthened) gives a mesh or an Error;
// - corrupt inputs (random mutations of valid nodes): the decoder returns f32 arrays no longer
//   than the input or throws an Error; it never throws anything else. (Every loop of the
//   decoders is bounded by the input's length, so a call cannot hang.)
// - the Script glue, from dist/, in the VRML97 and X_ITE stand-ins: errors are reported with
//   Browser.print and leave the node empty, nothing is thrown out of initialize(), and a
//   missing console or Browser.print does no harm.
'use strict';
var test = require('node:test');
var assert = require('node:assert');
var fs = require('fs');
var path = require('path');
var vm = require('vm');
var sources = require('../sources.js');
var Env = require('./script-env.js').Env;

var TYPES = ['CodedPositionInterpolator', 'CodedOrientationInterpolator'];
var context = vm.createContext({});
var core = new vm.Script(sources.enclosed(sources.coreFiles('CodedOrientationInterpolator'), ['rha', 'floorBy', 'predictKey', 'decodeKeys', 'decodeCodedPositionInterpolator', 'decodeCodedOrientationInterpolator']), { filename: 'core.js' }).runInContext(context);
var CoreError = new vm.Script('Error').runInContext(context);

function call(name, f) {
  return core[name](f);
}
function outcome(name, f) {
  try {
    return { out: call(name, f) };
  } catch (e) {
    return { error: e };
  }
}

// A small deterministic random generator (xorshift), so that failures repeat.
var seed = 0x2545f491;
function rnd() {
  seed ^= seed << 13;
  seed >>>= 0;
  seed ^= seed >>> 17;
  seed ^= seed << 5;
  seed >>>= 0;
  return seed / 4294967296;
}
function rint(lo, hi) {
  return lo + Math.floor(rnd() * (hi - lo + 1));
}

var LIMIT = 9007199254740992n;
function refRha(x) {
  return x < 0 ? -Math.round(-x) : Math.round(x);
}
function floorDivBig(a, b) {
  var q = a / b;
  return a % b !== 0n && (a < 0n) !== (b < 0n) ? q - 1n : q;
}
// The key field as keys.rs decodes it, with BigInt integers; null for an error.
function refKeys(key, ks) {
  var k = key.length, out = [], j;
  if (ks < 0) return null;
  var f = key.map(Math.fround);
  if (!ks || k <= 2) return f.every(isFinite) ? f : null;
  if (!isFinite(f[0]) || !isFinite(f[k - 1])) return null;
  var x0 = f[0] * ks, x1 = f[k - 1] * ks;
  if (!(Math.abs(x0) < 2 ** 53) || !(Math.abs(x1) < 2 ** 53)) return null;
  var cur = BigInt(refRha(x0)), last = BigInt(refRha(x1));
  out.push(f[0]);
  for (j = 1; j < k - 1; j++) {
    var r = f[j];
    if (!(Math.floor(r) === r && Math.abs(r) <= 2 ** 24)) return null;
    cur = cur + floorDivBig(last - cur, BigInt(k - j)) + BigInt(r);
    if (!(cur < LIMIT && -cur < LIMIT)) return null;
    out.push(Math.fround(Number(cur) / ks));
  }
  out.push(f[k - 1]);
  return out;
}

function sameF32(a, b) {
  if (a.length !== b.length) return false;
  var x = new Float32Array(a), y = new Float32Array(b), xu = new Uint32Array(x.buffer), yu = new Uint32Array(y.buffer);
  for (var i = 0; i < xu.length; i++) if (xu[i] !== yu[i]) return false;
  return true;
}
function allF32(a) {
  for (var i = 0; i < a.length; i++) if (!(typeof a[i] === 'number' && Math.fround(a[i]) === a[i])) return false;
  return true;
}

test('rha rounds half away from zero', function () {
  var cases = [[0.5, 1], [-0.5, -1], [1.5, 2], [-1.5, -2], [2.5, 3], [-2.5, -3], [0.49999999999999994, 0], [-0.49999999999999994, -0], [4503599627370495.5, 4503599627370496], [-4503599627370495.5, -4503599627370496], [1e300, 1e300]];
  cases.forEach(function (c) {
    assert.ok(Object.is(core.rha(c[0]), c[1]), 'rha(' + c[0] + ') = ' + core.rha(c[0]));
  });
});

test('exact floor division and key prediction beyond 2^53', function () {
  var big = [0, 1, -1, 2 ** 53 - 1, -(2 ** 53 - 1), 2 ** 52 + 1, -(2 ** 52) - 3, 123456789012345, -987654321098765];
  for (var n = 0; n < 2000; n++) big.push((rnd() < 0.5 ? -1 : 1) * Math.floor(rnd() * (2 ** 53 - 1)));
  for (var i = 0; i < big.length; i++) {
    var cur = big[i], last = big[(i * 7 + 3) % big.length], g = [1, 2, 3, 7, 10, 1000, 999999937][i % 7];
    var want = BigInt(cur) + floorDivBig(BigInt(last) - BigInt(cur), BigInt(g));
    assert.strictEqual(BigInt(core.predictKey(cur, last, g)), want, 'predictKey(' + cur + ', ' + last + ', ' + g + ')');
    assert.strictEqual(BigInt(core.floorBy(cur, g)), floorDivBig(BigInt(cur), BigInt(g)));
  }
});

test('random key fields decode as the BigInt reference does', function () {
  for (var n = 0; n < 20000; n++) {
    var k = rint(0, 12), ks = [0, 1, 2, 3, 5, 7, 30, 160, 1000, 99991, 100000, 2147483647, -1][rint(0, 12)];
    var span = [1, 100, 1e6, 1e9, 2e15, 3e38][rint(0, 5)];
    var key = [];
    for (var j = 0; j < k; j++) {
      var end = j === 0 || j === k - 1;
      key.push(end ? (rnd() * 2 - 1) * span : rnd() < 0.9 ? rint(-3, 3) : rnd() < 0.5 ? rint(-(2 ** 24), 2 ** 24) : [0.5, 2 ** 24 + 2, NaN, Infinity, -0][rint(0, 4)]);
    }
    var want = refKeys(key, ks);
    var got;
    try {
      got = { out: core.decodeKeys(key, ks) };
    } catch (e) {
      got = { error: e };
    }
    if (want === null) {
      if (!got.error) assert.fail('keys ' + JSON.stringify(key) + ' ks ' + ks + ' should fail, gave ' + JSON.stringify(got.out));
    } else if (got.error || !sameF32(got.out, want) || !allF32(got.out)) {
      assert.fail('keys ' + JSON.stringify(key) + ' ks ' + ks + ': ' + (got.error ? got.error.message : JSON.stringify(got.out) + ', expected ' + JSON.stringify(want)));
    }
  }
});

// Valid coded nodes to mutate: small hand-made ones.
function seeds() {
  return [
    ['decodeCodedPositionInterpolator', { key: [0, 0, 0, 1, 1], ks: 5, keyValue: [0, 0, 0, 1, 0, 0, 1, 1, 0, 1, 0, 0, 0, -1, 0], pos: 0.25 }],
    ['decodeCodedPositionInterpolator', { key: [0.1, 3, -2, 0.9], ks: 100, keyValue: [0.053, 2.077, 2.896, 0, 19, -1294, 47, 20, -1258, 0, 0, 0].map(Math.fround), pos: -3 }],
    ['decodeCodedPositionInterpolator', { key: [0, 1], keyValue: [1, 2, 3, 4, 5, 6] }],
    ['decodeCodedOrientationInterpolator', { key: [0, 0, 1], ks: 2, keyValue: [0, 0, 1, 0, 4, 0, 0, 45, 5, 3, -2, 45].map(Math.fround), axs: Math.fround(0.014250553), ang: Math.fround(0.034906585) }],
    ['decodeCodedOrientationInterpolator', { key: [0, 0.5, 1], keyValue: [0, 1, 0, 3, 1, 0, 0, -1, 0, 0, 1, 2] }],
  ];
}

var SPECIAL = [0, -0, 1, -1, 0.5, -0.5, 2 ** 24, 2 ** 24 + 2, -(2 ** 24), 2 ** 53, 1e30, -1e30, 3.4028234663852886e38, NaN, Infinity, -Infinity, 5, 6, -9, -10, 1e-45];
function mutate(f) {
  var g = JSON.parse(JSON.stringify(f, function (k, v) {
    return v;
  }));
  var names = Object.keys(f);
  var m = rint(1, 3);
  for (var i = 0; i < m; i++) {
    var name = names[rint(0, names.length - 1)], v = g[name];
    if (Array.isArray(v)) {
      var op = rint(0, 3);
      if (op === 0 && v.length) v.splice(rint(0, v.length - 1), 1);
      else if (op === 1) v.splice(rint(0, v.length), 0, SPECIAL[rint(0, SPECIAL.length - 1)]);
      else if (v.length) v[rint(0, v.length - 1)] = rnd() < 0.5 ? SPECIAL[rint(0, SPECIAL.length - 1)] : v[rint(0, v.length - 1)] + rint(-100000, 100000);
    } else {
      g[name] = rnd() < 0.3 ? undefined : SPECIAL[rint(0, SPECIAL.length - 1)];
    }
  }
  if (rnd() < 0.05) g.version = rint(-1, 3);
  return g;
}

test('corrupt nodes give f32 arrays or an Error, nothing else', function () {
  var list = seeds(), errors = 0;
  for (var n = 0; n < 30000; n++) {
    var s = list[n % list.length], f = mutate(s[1]), r = outcome(s[0], f);
    if (r.error) {
      errors++;
      if (!(r.error instanceof CoreError && typeof r.error.message === 'string' && r.error.message.length)) assert.fail(s[0] + ' ' + JSON.stringify(f) + ' threw ' + r.error);
      continue;
    }
    var dims = s[0] === 'decodeCodedPositionInterpolator' ? 3 : 4;
    var fine = r.out.keyValue.length === (f.keyValue || []).length && r.out.key.length === r.out.keyValue.length / dims;
    if (!fine || !allF32(r.out.key) || !allF32(r.out.keyValue)) assert.fail(s[0] + ' ' + JSON.stringify(f) + ' gave ' + JSON.stringify(r.out));
  }
  assert.ok(errors > 1000 && errors < 29000, errors + ' errors of 30000');
});

// Version 3: random damage to the data of the worked example (docs/coded-format.md §14.7).
// The mesh decoder reads data by the range decoder: every outcome is a mesh or an Error, and
// its time is bounded by the text (a count is never trusted: it runs out of bytes).
var meshContext = vm.createContext({});
var meshCore = new vm.Script(sources.enclosed(sources.coreFiles('CodedIndexedFaceSet'), ['decodeCodedIndexedFaceSet']), { filename: 'mesh-core.js' }).runInContext(meshContext);
var MeshError = new vm.Script('Error').runInContext(meshContext);
var CUBE_V3 = { version: 3, coord: [1, 0, 1], data: '7cJ8l/+Qo7Zs46KEgAA', pos: 1 };
var BASE64 = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/';

test('version 3: the worked example decodes, and damaged data gives a mesh or an Error', function () {
  var r = meshCore.decodeCodedIndexedFaceSet(CUBE_V3);
  // The cube: 6 quads on 8 points.
  assert.strictEqual(r.coordIndex.length, 30);
  assert.strictEqual(r.coordIndex.filter(function (i) { return i === -1; }).length, 6);
  assert.strictEqual(r.coord.length, 24);
  var decoded = 0, errors = 0;
  for (var n = 0; n < 20000; n++) {
    var d = CUBE_V3.data.split(''), op = rint(0, 3), k;
    for (k = rint(1, 3); k-- > 0; ) {
      if (op === 0) d.splice(rint(0, d.length), rint(0, 4));
      else if (op === 1) d[rint(0, d.length - 1)] = BASE64.charAt(rint(0, 63));
      else if (op === 2) d.splice(rint(0, d.length), 0, BASE64.charAt(rint(0, 63)).repeat(rint(1, 300)));
      else d[rint(0, d.length - 1)] = String.fromCharCode(rint(0, 200));
    }
    var f = Object.assign({}, CUBE_V3, { data: d.join('') });
    try {
      r = meshCore.decodeCodedIndexedFaceSet(f);
      decoded++;
      assert.ok(r.coordIndex.length <= 4 * 8 * f.data.length && r.coord.length % 3 === 0, JSON.stringify(f));
    } catch (e) {
      if (!(e instanceof MeshError && typeof e.message === 'string' && e.message.length)) assert.fail(JSON.stringify(f) + ' threw ' + e);
      errors++;
    }
  }
  assert.ok(errors > 15000, errors + ' errors of 20000');
});

test('half-way roundings, negative keys and the largest residuals', function () {
  // Decimal grid: the anchor rounds half away from zero onto the grid (D1), -0.0005 -> -1/1000.
  var r = call('decodeCodedPositionInterpolator', { key: [-1, -0.5], keyValue: [Math.fround(-0.0625), 0.5, Math.fround(-0.0005), 16777216, -16777216, 1], pos: -3 });
  assert.ok(sameF32(r.key, [-1, -0.5]));
  var a0 = Math.fround(-0.0625) * 1000, want = [Math.fround(refRha(a0) / 1000), 0.5, Math.fround(refRha(Math.fround(-0.0005) * 1000) / 1000)];
  want.push(Math.fround((refRha(a0) + 16777216) / 1000), Math.fround((500 - 16777216) / 1000), Math.fround((refRha(Math.fround(-0.0005) * 1000) + 1) / 1000));
  assert.ok(sameF32(r.keyValue, want), JSON.stringify(r.keyValue) + ' vs ' + JSON.stringify(want));
  assert.strictEqual(want[0], Math.fround(-0.063));
  // A residual of 2^24 + 2: an f32 holds it, but it is beyond the format's 2^24.
  assert.throws(function () {
    call('decodeCodedPositionInterpolator', { key: [0, 1], keyValue: [0, 0, 0, 16777218, 0, 0], pos: 1 });
  });
  // Negative keys with an even-spacing scale.
  r = call('decodeCodedPositionInterpolator', { key: [-1, 0, 0, 0, 1], ks: 4, keyValue: new Array(15).fill(0), pos: 0 });
  assert.ok(sameF32(r.key, [-1, -0.5, 0, 0.5, 1]));
  // -0 stays -0 where values are raw; on a grid the anchor decodes as anchor + 0·pos or
  // (rha(anchor·10^d) + 0) / 10^d, which are +0.
  r = call('decodeCodedPositionInterpolator', { key: [0, 1], keyValue: [-0, 0, 0, 1, 0, 0], pos: 0 });
  assert.ok(Object.is(r.keyValue[0], -0));
  [0.5, -2].forEach(function (pos) {
    r = call('decodeCodedPositionInterpolator', { key: [0, 1], keyValue: [-0, 0, 0, 1, 0, 0], pos: pos });
    assert.ok(Object.is(r.keyValue[0], 0), 'pos ' + pos);
  });
  // A residual -0 is the integer 0: the axis component 0·axs is +0 (the first rotation's
  // projection rounds to -0 here: -0.001 / 0.01).
  r = call('decodeCodedOrientationInterpolator', { key: [0, 1], keyValue: [Math.fround(-0.001), 0, 1, 0, 4, -0, 0, 0], axs: Math.fround(0.01), ang: Math.fround(0.01) });
  assert.ok(Object.is(r.keyValue[4], 0), String(r.keyValue[4]));
  // An anchor beyond 2^53 on the decimal grid decodes (its rha is itself).
  r = call('decodeCodedPositionInterpolator', { key: [0], keyValue: [Math.fround(3e30), 0, 0], pos: -3 });
  assert.strictEqual(r.keyValue[0], Math.fround(3e30));
});

function runDist(type, flavour, fields, opts) {
  var env = new Env(flavour), ctx = env.context();
  if (opts && opts.noConsole) delete ctx.console;
  if (opts && opts.noPrint) ctx.Browser = {};
  var init = new vm.Script('(function () {\n' + fs.readFileSync(path.join(__dirname, '..', 'dist', type + '.js'), 'utf8') + '\n;return initialize;\n})()').runInContext(ctx);
  var kv = type === 'CodedPositionInterpolator' ? 'MFVec3f' : 'MFRotation';
  var d = { version: 1, key: [], ks: 0, keyValue: [], pos: 0, axs: 0, ang: 0, data: '' };
  Object.keys(fields).forEach(function (n) {
    d[n] = fields[n];
  });
  ctx.version = d.version;
  ctx.ks = d.ks;
  ctx.data = d.data;
  // Each Script has the fields of its own PROTO only (the glue tells the types apart by axs).
  if (type === 'CodedPositionInterpolator') ctx.pos = d.pos;
  else {
    ctx.axs = d.axs;
    ctx.ang = d.ang;
  }
  ctx.key = env.mf('MFFloat', d.key);
  ctx.keyValue = env.mf(kv, d.keyValue);
  ctx.interp = env.node(type.slice(5), { key: 'MFFloat', keyValue: kv });
  init();
  return { env: env, key: env.values(ctx.interp, 'key'), keyValue: env.values(ctx.interp, 'keyValue') };
}

test('the Scripts report errors, leave the node empty and never throw', function () {
  ['vrml97', 'xite'].forEach(function (flavour) {
    TYPES.forEach(function (type) {
      [{}, { noConsole: true }, { noPrint: true }].forEach(function (o) {
        var bad = { version: 2, key: [0, 1], keyValue: type === 'CodedPositionInterpolator' ? [0, 0, 1, 0, 0, 0] : [0, 0, 1, 0, 0, 0, 1, 0] };
        var r = runDist(type, flavour, bad, o);
        assert.deepStrictEqual([r.key.length, r.keyValue.length], [0, 0]);
        assert.strictEqual(r.env.problems.length, 0, r.env.problems[0]);
        if (!o.noPrint) {
          assert.strictEqual(r.env.printed.length, 1);
          assert.match(r.env.printed[0], new RegExp('^' + type + ': .*version'));
        }
      });
      var ok = type === 'CodedPositionInterpolator' ? { key: [0, 0, 1], ks: 2, keyValue: [1, 2, 3, 1, 1, 1, 2, 2, 2], pos: 0.5 } : { key: [0, 0, 1], ks: 2, keyValue: [0, 0, 1, 0.5, 4, 0, 0, 10, 4, 0, 0, 10], axs: 0.01, ang: 0.05 };
      var r = runDist(type, flavour, ok);
      assert.strictEqual(r.env.printed.length, 0, r.env.printed[0]);
      assert.strictEqual(r.env.problems.length, 0, r.env.problems[0]);
      var c = call('decode' + type, ok);
      assert.ok(sameF32(r.key, c.key) && sameF32(r.keyValue, c.keyValue), flavour + ' ' + type);
    });
  });
});

// Version 3 interpolators (docs/interpolator-coding.md §10.5): the worked examples decode as
// their version 1 forms, and damaged data gives values or an Error, in time bounded by the text.
var POS_V3 = { version: 3, key: [0, 1], ks: 5, keyValue: [0, 0, 0], pos: 1, data: 'wrMbkZbIAAA' };
var POS_V1 = { version: 1, key: [0, 0, 0, 1, 1], ks: 5, keyValue: [0, 0, 0, 1, 0, 0, 1, 1, 0, 1, 0, 0, 0, -1, 0], pos: 1 };
var ROT_V3 = { version: 3, key: [0, 1], ks: 4, keyValue: [1, 0, 0, 0], axs: 0.014250553, ang: 0.034906585, data: 'qQIqOWHU3t8PURPAAA' };
var ROT_V1 = { version: 1, key: [0, 0, 0, 1], ks: 4, keyValue: [1, 0, 0, 0, 0, 0, 0, 14, 2, 42, 0, 15, 5, -42, 0, 14], axs: 0.014250553, ang: 0.034906585 };

test('version 3 interpolators: the worked examples, and damaged data gives values or an Error', function () {
  [['decodeCodedPositionInterpolator', POS_V3, POS_V1, 3], ['decodeCodedOrientationInterpolator', ROT_V3, ROT_V1, 4]].forEach(function (c) {
    var r3 = call(c[0], c[1]), r1 = call(c[0], c[2]);
    assert.ok(sameF32(r3.key, r1.key) && sameF32(r3.keyValue, r1.keyValue), c[0]);
    var errors = 0;
    for (var n = 0; n < 5000; n++) {
      var d = c[1].data.split(''), op = rint(0, 2), k;
      for (k = rint(1, 3); k-- > 0; ) {
        if (op === 0) d.splice(rint(0, d.length), rint(0, 4));
        else if (op === 1) d[rint(0, d.length - 1)] = BASE64.charAt(rint(0, 63));
        else d.splice(rint(0, d.length), 0, BASE64.charAt(rint(0, 63)).repeat(rint(1, 300)));
      }
      var f = Object.assign({}, c[1], { data: d.join('') }), o = outcome(c[0], f);
      if (o.error) {
        if (!(o.error instanceof CoreError && o.error.message.length)) assert.fail(JSON.stringify(f) + ' threw ' + o.error);
        errors++;
      } else assert.ok(o.out.keyValue.length === o.out.key.length * c[3] && o.out.key.length <= 4 * 8 * f.data.length + 2, JSON.stringify(f));
    }
    assert.ok(errors > 4000, c[0] + ': ' + errors + ' errors of 5000');
  });
});

// CodedPointSet (docs/coded-format.md §15.4): the worked example decodes; damaged data gives
// points or an Error, never more points than the text allows.
var pointContext = vm.createContext({});
var pointCore = new vm.Script(sources.enclosed(sources.coreFiles('CodedPointSet'), ['decodeCodedPointSet']), { filename: 'point-core.js' }).runInContext(pointContext);
var PointError = new vm.Script('Error').runInContext(pointContext);
var STARS = { version: 3, coord: [0, 0, 0], pos: 1, data: 'YhMFEAAAAA' };

test('point sets: the worked example decodes, and damaged data gives points or an Error', function () {
  assert.deepStrictEqual(Array.from(pointCore.decodeCodedPointSet(STARS).coord), [0, 0, 0, 1, 0, 0, 2, 1, 0, 3, 1, 1]);
  var errors = 0;
  for (var n = 0; n < 5000; n++) {
    var d = STARS.data.split(''), op = rint(0, 2), k;
    for (k = rint(1, 3); k-- > 0; ) {
      if (op === 0) d.splice(rint(0, d.length), rint(0, 4));
      else if (op === 1) d[rint(0, d.length - 1)] = BASE64.charAt(rint(0, 63));
      else d.splice(rint(0, d.length), 0, BASE64.charAt(rint(0, 63)).repeat(rint(1, 300)));
    }
    var f = Object.assign({}, STARS, { data: d.join('') });
    try {
      var r = pointCore.decodeCodedPointSet(f);
      assert.ok(r.coord.length % 3 === 0 && r.coord.length <= 3 + 1024 * f.data.length, JSON.stringify(f));
    } catch (e) {
      if (!(e instanceof PointError && typeof e.message === 'string' && e.message.length)) assert.fail(JSON.stringify(f) + ' threw ' + e);
      errors++;
    }
  }
  assert.ok(errors > 3000, errors + ' errors of 5000');
});
