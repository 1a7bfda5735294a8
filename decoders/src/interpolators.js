// CodedPositionInterpolator and CodedOrientationInterpolator (docs/interpolator-coding.md).
// Needs numbers.js and keys.js. The reference is server/codec/src/interpolators/ (mod.rs,
// positions.rs, rotations.rs). Each function takes the PROTO's fields (absent = default) and
// returns { key, keyValue } (keyValue flat: 3 or 4 numbers a key), every number an f32 value.

// version, the key count from keyValue (dims numbers a key), and the decoded keys.
function decodeCommon(f, dims) {
  var kv = given(f.keyValue, []), key = given(f.key, []), k = kv.length / dims;
  if (given(f.version, 1) != 1) fail('version: ' + f.version + ' is out of range');
  if (kv.length % dims) fail('keyValue: ' + kv.length + ' numbers');
  if (key.length != k) fail('key: ' + key.length + ' entries, expected ' + k);
  return { kv: kv, k: k, key: decodeKeys(key, given(f.ks, 0)) };
}

// The K * dims raw values of keyValue.
function rawValues(kv) {
  for (var out = [], i = 0; i < kv.length; i++) out.push(rawAt(kv, i, 'keyValue'));
  return out;
}

// Positions: pos 0 raw; pos > 0 a step, values anchor + q·pos; pos = -d (d = 1..9) the decimal
// grid 10^-d, values (rha(anchor·10^d) + q) / 10^d. q is the running sum of the residuals that
// follow the raw anchor, and 0 for the anchor itself, which decodes by the same formula (a -0
// anchor gives +0).
function decodeCodedPositionInterpolator(f) {
  var c = decodeCommon(f, 3), kv = c.kv, k = c.k, pos = f32(given(f.pos, 0)), out = [];
  var decimal = pos < 0 && pos >= -9 && Math.floor(pos) == pos, unit = 1, anchor = [], q = [0, 0, 0], i, j, x, n;
  if (!(pos >= 0 || decimal) || !isFinite(pos)) fail('pos: ' + pos + ' is not a step');
  if (!pos || !k) return { key: c.key, keyValue: rawValues(kv) };
  for (n = pos; n < 0; n++) unit *= 10;
  for (i = 0; i < 3; i++) anchor[i] = rawAt(kv, i, 'keyValue');
  for (j = 0; j < k; j++) {
    for (i = 0; i < 3; i++) {
      if (j) q[i] = addAt(q[i], kv, 3 * j + i, 'keyValue');
      x = f32(decimal ? (rha(anchor[i] * unit) + q[i]) / unit : anchor[i] + q[i] * pos);
      if (!isFinite(x)) bad('keyValue', 3 * j + i, 'not finite');
      out.push(x);
    }
  }
  return { key: c.key, keyValue: out };
}

// Rotations: axs 0 and ang 0 raw. Otherwise the first rotation is raw and each further one is
// [code, dqa1, dqa2, dqalpha]: code 0..5 names the largest axis component (+x -x +y -y +z -z),
// qa1 and qa2 (running sums) the other two on the grid axs anchored at 0, qalpha the angle on
// the grid ang anchored at the first angle. The largest component is sqrt(1 - a1² - a2²), and
// the axis is normalized. The first rotation's projection gives the starting qa1, qa2.
function decodeCodedOrientationInterpolator(f) {
  var c = decodeCommon(f, 4), kv = c.kv, k = c.k, out = [], first = [], qa, qal = 0;
  var axs = f32(given(f.axs, 0)), ang = f32(given(f.ang, 0)), i, j, b, code, c0, c1, big, v, n, x;
  // (Both 0 mean raw values; only one of them 0 is an error, unless there are no values.)
  if (!(axs >= 0 && ang >= 0 && isFinite(axs) && isFinite(ang)) || k && !axs != !ang) fail('axs, ang: ' + axs + ', ' + ang + ' is not a step');
  if (!k || !axs) return { key: c.key, keyValue: rawValues(kv) };
  for (i = 0; i < 4; i++) out.push(first[i] = rawAt(kv, i, 'keyValue'));
  qa = project(first);
  qa = [rha(qa[0] / axs), rha(qa[1] / axs)];
  for (j = 1; j < k; j++) {
    b = 4 * j;
    code = intAt(kv, b, 'keyValue');
    if (code > 5 || code < 0) bad('keyValue', b, code + ' is out of range');
    qa[0] = addAt(qa[0], kv, b + 1, 'keyValue');
    qa[1] = addAt(qa[1], kv, b + 2, 'keyValue');
    qal = addAt(qal, kv, b + 3, 'keyValue');
    c0 = qa[0] * axs;
    c1 = qa[1] * axs;
    if (Math.abs(c0) > 1 + 2 * axs || Math.abs(c1) > 1 + 2 * axs) bad('keyValue', b, 'out of range');
    big = Math.sqrt(Math.max(1 - c0 * c0 - c1 * c1, 0));
    // The largest component at index code/2, the other two in index order.
    v = code < 2 ? [0, c0, c1] : code < 4 ? [c0, 0, c1] : [c0, c1, 0];
    v[code >> 1] = code % 2 ? -big : big;
    n = Math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(n > 0)) bad('keyValue', b, 'out of range');
    x = f32(first[3] + qal * ang);
    if (!isFinite(x)) bad('keyValue', b + 3, 'not finite');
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
