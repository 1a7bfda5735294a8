// CodedPositionInterpolator and CodedOrientationInterpolator (docs/interpolator-coding.md).
// Needs numbers.js, keys.js, and interp-data.js or interp-v1.js. The reference is server/codec/src/interpolators/ (mod.rs,
// positions.rs, rotations.rs). Each function takes the PROTO's fields (absent = default) and
// returns { key, keyValue } (keyValue flat: 3 or 4 numbers a key), every number an f32 value.

// version, the key count from keyValue (dims numbers a key), and the decoded keys; a version 3
// node first unpacked into version 1 fields (interp-data.js, or interp-v1.js in the Script
// without version 3).
function decodeCommon(f, dims) {
  f = interpUnpack(f, dims);
  if (f.data) fail('data: only in version 3');
  var kv = given(f.keyValue, []), key = given(f.key, []), k = kv.length / dims;
  if (given(f.version, 1) != 1) fail('version: ' + f.version + ' is out of range');
  if (kv.length % dims) fail('keyValue: ' + kv.length + ' numbers');
  if (key.length != k) fail('key: ' + key.length + ' entries, expected ' + k);
  return { kv: kv, k: k, key: decodeKeys(key, given(f.ks, 0)) };
}

// The keys and the K * dims raw values of keyValue.
function rawValues(c) {
  for (var out = [], i = 0; i < c.kv.length; i++) out.push(entry(c.kv, i, 'keyValue'));
  return { key: c.key, keyValue: out };
}

// Positions: pos 0 raw; pos > 0 a step, values anchor + q·pos; pos = -d (d = 1..9) the decimal
// grid 10^-d, values (rha(anchor·10^d) + q) / 10^d. q is the running sum of the residuals that
// follow the raw anchor, and 0 for the anchor itself, which decodes by the same formula (a -0
// anchor gives +0).
function decodeCodedPositionInterpolator(f) {
  var c = decodeCommon(f, 3), kv = c.kv, pos = step(f32(given(f.pos, 0)), 'pos'), out = [], unit = 1, q = [0, 0, 0], i, a, x;
  if (!pos || !c.k) return rawValues(c);
  for (i = pos; i < 0; i++) unit *= 10;
  for (i = 0; i < kv.length; i++) {
    a = entry(kv, i % 3, 'keyValue');
    if (i > 2) q[i % 3] = addAt(q[i % 3], kv, i, 'keyValue');
    x = f32(pos < 0 ? (rha(a * unit) + q[i % 3]) / unit : a + q[i % 3] * pos);
    if (!isFinite(x)) badAt('keyValue', i, x + ' is not finite');
    out.push(x);
  }
  return { key: c.key, keyValue: out };
}

// Rotations: axs 0 and ang 0 raw. Otherwise the first rotation is raw and each further one is
// [code, dqa1, dqa2, dqalpha]: code 0..5 names the largest axis component (+x -x +y -y +z -z),
// qa1 and qa2 (running sums) the other two on the grid axs anchored at 0, qalpha the angle on
// the grid ang anchored at the first angle. The largest component is sqrt(1 - a1² - a2²), and
// the axis is normalized. The first rotation's projection gives the starting qa1, qa2.
function decodeCodedOrientationInterpolator(f) {
  var c = decodeCommon(f, 4), kv = c.kv, k = c.k, out = [], q, big, v, n, x, i, j, b, code;
  var axs = f32(given(f.axs, 0)), ang = f32(given(f.ang, 0));
  // (Both 0 mean raw values; only one of them 0 is an error, unless there are no values.)
  if (!(axs >= 0 && ang >= 0 && isFinite(axs) && isFinite(ang)) || k && !axs != !ang) fail('axs, ang: ' + axs + ', ' + ang + ' is not a step');
  if (!k || !axs) return rawValues(c);
  for (i = 0; i < 4; i++) out.push(entry(kv, i, 'keyValue'));
  q = project(out);
  q = [rha(q[0] / axs), rha(q[1] / axs), 0];
  for (j = 1; j < k; j++) {
    b = 4 * j;
    code = entry(kv, b, 'keyValue', 1);
    if (code > 5 || code < 0) badAt('keyValue', b, code + ' is out of range');
    for (i = 0; i < 3; i++) q[i] = addAt(q[i], kv, b + i + 1, 'keyValue');
    v = [q[0] * axs, q[1] * axs];
    if (Math.abs(v[0]) > 1 + 2 * axs || Math.abs(v[1]) > 1 + 2 * axs) badAt('keyValue', b, 'the axis is out of range');
    big = Math.sqrt(Math.max(1 - v[0] * v[0] - v[1] * v[1], 0));
    // The largest component at index code/2, the other two in index order.
    v.splice(code >> 1, 0, code % 2 ? -big : big);
    n = Math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(n > 0)) badAt('keyValue', b, 'the axis is out of range');
    x = f32(out[3] + q[2] * ang);
    if (!isFinite(x)) badAt('keyValue', b + 3, x + ' is not finite');
    out.push(f32(v[0] / n), f32(v[1] / n), f32(v[2] / n), x);
  }
  return { key: c.key, keyValue: out };
}

// The two components of the unit axis of r (x, y, z) other than the largest, in index order; a
// zero (or overflowing) axis is (0, 0, 1). The lowest index wins a tie for the largest.
function project(r) {
  var n = Math.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]), a = 0, i;
  var u = n > 0 && isFinite(n) ? [r[0] / n, r[1] / n, r[2] / n] : [0, 0, 1];
  for (i = 1; i < 3; i++) if (Math.abs(u[i]) > Math.abs(u[a])) a = i;
  u.splice(a, 1);
  return u;
}
