// Number rules of the coded format (docs/coded-format.md), shared by every decoder Script (the
// same text in each, which gzip stores about once in a file with several): every decoder works
// in f64 and rounds to f32 only the values it hands back; no 32-bit integer operations but in
// the range decoder (entropy.js), because grid coordinates reach 2^30 and sums of them go past
// 2^31. A malformed node is an Error whose message names the field (and the entry) that is
// wrong.

// Round half away from zero. Math.round rounds halves up, which is wrong for negative halves.
function rha(x) {
  return x < 0 ? -Math.round(-x) : Math.round(x);
}

// The f32 nearest to x (a function, not a variable: terser joins the top-level variables of the
// files, which would give the shared text different names in each Script).
function f32(x) {
  return Math.fround(x);
}

function fail(reason) {
  throw Error(reason);
}

// Entry i of field is wrong.
function badAt(field, i, what) {
  fail(field + '[' + i + ']: ' + what);
}

// A step field (pos, tex): 0, positive, or -d for d in 1 ... 9.
function step(st, name) {
  if (st < 0 ? st < -9 || st % 1 : !isFinite(st)) fail(name + ': ' + st + ' is not a step');
  return st;
}

// Entry i of a float field, as the f32 a browser holds: finite, or with int an integer residual
// (integral, |n| <= 2^24). A residual -0 is the integer 0 (+ 0 makes it +0): an integer has no
// sign of its own; a raw value keeps its sign.
function entry(a, i, field, int) {
  var v = f32(a[i]);
  if (int ? v % 1 || !(Math.abs(v) <= 16777216) : !isFinite(v)) badAt(field, i, int ? v + ' is not an integer within 2^24' : v + ' is not finite');
  return int ? v + 0 : v;
}
