// Coded interpolators version 3 (docs/interpolator-coding.md §10;
// server/codec/src/interpolators/packed.rs): the key residuals, and the position residuals or
// the rotations' projection codes and residuals, are range coded into the base64 string
// `data`. interpUnpack(f, dims) returns the fields of a version 3 node with them put back
// where version 1 has them, as a version 1 node for the version 1 decoder, and the fields of
// any other node as they are. Needs entropy.js and keys.js (given).
//
// Only the residuals' limit (2^24) is checked here, as in mesh-data.js: a count beyond 1024 a
// byte runs out of bytes ("truncated"), and every other check is the version 1 decoder's.

// A section: a count, then that many vectors of D numbers, each with o a projection code
// first. Number j has the signed model of its coordinate and of the bit length (at most 12)
// of |number j − D| + |number j − 1| (the same coordinate of the previous vector, the number
// before). A code is the previous one again (context cm[p], bit 0), or three bits of a binary
// tree (contexts cm[6 …]), which must give 0 … 5 and not the previous code.
function interpVectors(D, o) {
  var n = rcUint(rcContexts(65), 0), out = [], q = [], m = [], cm = rcContexts(13), p = 6, j, i, k, s, v;
  for (k = 0; k < D * 13; k++) m.push(rcContexts(67));
  for (j = 0; j < n; j++) {
    if (o) {
      if (p > 5 || rcBit(cm, p)) {
        for (k = 1; k < 8; ) k = 2 * k + rcBit(cm, 5 + k);
        if ((k -= 8) > 5 || k == p) rcFail('a projection code of ' + k);
        p = k;
      }
      out.push(p);
    }
    for (i = 0; i < D; i++) {
      k = q.length;
      s = (q[k - D] || 0) + (q[k - 1] || 0);
      for (k = 0; k < 12 && s >= 1 << k; k++);
      q.push((v = rcInt(m[i * 13 + k], 16777216)) < 0 ? -v : v);
      out.push(v);
    }
  }
  return out;
}

function interpUnpack(f, dims) {
  var g = {}, key = given(f.key, []), kv = given(f.keyValue, []), K, V, k;
  if (f.version !== 3) return f;
  if (!f.data) fail('data: a version 3 node needs its data');
  rcStart(f.data);
  K = interpVectors(1);
  V = interpVectors(3, dims > 3);
  rcEnd();
  // The key residuals go between the raw first and last keys, the values after the anchor.
  if (K.length) {
    if (!(given(f.ks, 0) > 0) || key.length != 2) fail('data: key residuals need ks > 0 and only the first and last keys in key');
    K = [key[0]].concat(K, [key[1]]);
  } else K = key;
  if (V.length) {
    if (!(dims > 3 ? f32(given(f.axs, 0)) || f32(given(f.ang, 0)) : f32(given(f.pos, 0))) || kv.length != dims) fail('data: value residuals need a grid and only the first value in keyValue');
    V = Array.prototype.slice.call(kv).concat(V);
  } else V = kv;
  for (k in f) g[k] = f[k];
  g.version = 1;
  g.key = K;
  g.keyValue = V;
  g.data = '';
  return g;
}
