// What both coded interpolators share (docs/interpolator-coding.md): reading entries of float
// fields, the key field's even-spacing prediction, and the checks on running integers.
// Needs numbers.js. The reference is server/codec/src/interpolators/ (keys.rs, errors.rs).

// Every running integer of the interpolator decoders stays below 2^53 in magnitude (Rust's
// INT_LIMIT); below it doubles hold integers exactly.
var LIMIT = 9007199254740992;

// The value of an absent property is the PROTO's default.
function given(v, d) {
  return v == null ? d : v;
}

// A running integer plus a residual, which must stay below 2^53. The sum of two doubles is
// exact when the exact sum is below 2^53, and rounding never brings a larger sum below it.
function addAt(acc, a, i, field) {
  acc += entry(a, i, field, 1);
  if (!(Math.abs(acc) < LIMIT)) badAt(field, i, acc + ' is out of range');
  return acc;
}

// floor(a / g) for an integer |a| < 2^53 and an integer g > 0, exactly (a % g is exact).
function floorBy(a, g) {
  var m = a % g;
  return (a - m) / g - (m < 0 ? 1 : 0);
}

// a mod g in [0, g).
function modBy(a, g) {
  var m = a % g;
  return m < 0 ? m + g : m;
}

// The predicted next key: cur + floor((last - cur) / gaps). last - cur may reach 2^54, where a
// double is no longer exact, so it is split: with cur = qc·g + rc and last = ql·g + rl, the
// prediction is (cur - qc) + ql - (rl < rc), whose partial sums all stay within 2^53.
function predictKey(cur, last, g) {
  return cur - floorBy(cur, g) + floorBy(last, g) - (modBy(last, g) < modBy(cur, g) ? 1 : 0);
}

// The key field: K raw keys when ks is 0 or K <= 2; otherwise raw first and last keys around
// K - 2 residuals of the even-spacing prediction on the integer time scale ks.
function decodeKeys(key, ks) {
  var k = key.length, out = [], j, cur, last;
  if (!(ks >= 0)) fail('ks: ' + ks + ' is out of range');
  for (j = 0; j < k; j++) out.push(j && j < k - 1 && ks ? 0 : entry(key, j, 'key'));
  if (ks && k > 2) {
    cur = endInt(out[0] * ks, 0);
    last = endInt(out[k - 1] * ks, k - 1);
    for (j = 1; j < k - 1; j++) {
      cur = addAt(predictKey(cur, last, k - j), key, j, 'key');
      out[j] = f32(cur / ks);
    }
  }
  return out;
}

// The integer of an end key on the time scale.
function endInt(x, j) {
  if (!(Math.abs(x) < LIMIT)) badAt('key', j, x + ' is out of range');
  return rha(x);
}
