// CodedIndexedFaceSet version 3 (docs/coded-format.md §14.4–§14.6; server/codec/src/mesh/v3.rs):
// the label stream, the position and texture residuals, the texture bits and the grid normals
// are range coded into the base64 string `data`. meshUnpack(f) returns the fields of a version 3
// node with them put back where version 2 has them, for the version 2 decoder to take on, and
// the fields of any other node as they are.
function meshUnpack(f) {
  var g = {}, L = [], B = [], total = 0, d, limit, P, T, N, m, n, a, b, c, o, v, k;
  function fail(m) {
    throw Error(m);
  }
  function bad(m) {
    fail('data: ' + m);
  }
  // The number of elements of a section (per numbers each); all sections together hold at
  // most 1024 numbers a byte (§14.5), so nothing grows beyond the input.
  function count(per) {
    var n = d.uint(contexts(65), 0, limit);
    if ((total += n * per) > limit) bad('its counts exceed what a stream of its length can hold');
    return n;
  }
  // A section of vectors of D numbers. Number j has the signed model of its coordinate and of
  // the bit length (capped at 12) of the magnitudes of numbers j − D and j − 1 as coded (the
  // same coordinate of the previous vector, the coordinate before). With sum, the coded
  // numbers are differences from the previous vector. Magnitudes at most max.
  function vectors(D, max, sum) {
    var n = count(D) * D, out = [], q = [], m = [], j, k, s, v;
    for (k = 0; k < D * 13; k++) m.push(contexts(67));
    for (j = 0; j < n; j++) {
      s = (q[j - D] || 0) + (q[j - 1] || 0);
      for (k = 0; k < 12 && s >> k; k++);
      q.push((v = d.sint(m[(j % D) * 13 + k], max)) < 0 ? -v : v);
      out.push((v += sum ? out[j - D] || 0 : 0));
      if (v > max || v < -max) bad('a normal grid value is out of range');
    }
    return out;
  }
  // A point array a with step st: on a grid it holds only its anchor, and the residuals r go
  // before it; otherwise r must be empty.
  function anchored(a, st, r, D, name) {
    if (a && Math.fround(st || 0)) {
      if (a.length != D) fail(name + ': holds residuals in version 3 (they are in data; the array holds the anchor)');
      for (var i = 0; i < D; i++) r.push(a[i]);
      return r;
    }
    if (r.length) fail(name + ': data holds residuals for an array that is not on a grid');
    return a;
  }

  if (f.version !== 3) {
    if (f.data) bad('only a version 3 node has a data field');
    return f;
  }
  if ((f.coordIndex || []).length || (f.texCoordIndex || []).length) fail('coordIndex, texCoordIndex: must be empty in version 3 (their values are in data)');
  if (!f.data) bad('a version 3 node needs its data field');
  d = rangeDecoder(f.data, bad);
  limit = Math.min(d.bytes * 1024, 4294967295);
  // Labels: the class (R F L E S H M) in up to six decisions, with contexts by the classes of
  // the two labels before; then a face's size by the previous face's (3, 4, more), a hole's,
  // and the three numbers of an M. All models in m: the class decisions at 0 … 293, the
  // unsigned models from 294 on.
  for (n = count(1), m = contexts(749), a = b = 3, o = 0; n--; a = b, b = c) {
    k = (a * 7 + b) * 6;
    for (c = 0; c < 5 && d.bit(m, k + c); ) c++;
    if (c > 4) c += d.bit(m, k + 5);
    if (c == 1) L.push((v = d.uint(m, 294 + 65 * o, 2147483644)) + 3), (o = v < 2 ? v : 2);
    else if (c == 5) L.push(-3 - d.uint(m, 489, 2147483644));
    else if (c > 5) L.push(-2, d.uint(m, 554, 2147483647), d.uint(m, 619, 2147483647), d.uint(m, 684, 2147483647));
    else L.push([1, 0, -1, 2, 0][c]);
  }
  P = vectors(3, 16777216);
  T = vectors(2, 16777216);
  // Texture bits, each with the context of the two bits before it.
  for (n = count(1), m = contexts(4), k = 0; n--; k = (k * 2 + v) % 4) B.push((v = d.bit(m, k)));
  N = vectors(3, 4194304, 1);
  d.end();

  for (k in f) g[k] = f[k];
  g.coordIndex = L;
  g.texCoordIndex = B;
  g.coord = anchored(f.coord, f.pos, P, 3, 'coord.point');
  g.texCoord = anchored(f.texCoord, f.tex, T, 2, 'texCoord.point');
  if (f.nrm && f.normal) {
    if (f.normal.length) fail('normal.vector: must be empty in version 3 with nrm (the grid vectors are in data)');
    g.normal = N;
  } else if (N.length) bad('holds grid normals, but the node has no Normal node with nrm');
  return g;
}
