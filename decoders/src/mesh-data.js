// CodedIndexedFaceSet version 3 (docs/coded-format.md §14.4–§14.6; server/codec/src/mesh/v3.rs):
// the label stream, the position and texture residuals, the texture bits and the grid normals
// are range coded into the base64 string `data`. meshUnpack(f) returns the fields of a version 3
// node with them put back where version 2 has them, for the version 2 decoder to take on, and
// the fields of any other node as they are.
//
// Only the residuals' limit (2^24) is checked here. The other limits of §14.4–§14.5 need no
// check of their own: a count beyond 1024 a byte runs out of bytes ("truncated"), and a label
// or normal out of range fails the version 2 checks of the loops and grids it ends up in. So
// every loop ends with the input, and arrays grow one decoded element at a time.
var meshTop = 3;
function meshUnpack(f) {
  var g = {}, L = [], B = [], m, n, a, b, c, o, v, k;
  // A section: a count, then that many vectors of D numbers. Number j has the signed model of
  // its coordinate and of the bit length (at most 12) of |number j − D| + |number j − 1| as
  // coded (the same coordinate of the previous vector, the number before). With sum, the coded
  // numbers are differences from the previous vector.
  function vectors(D, sum) {
    var n = rcUint(rcContexts(65), 0) * D, out = [], q = [], m = [], j, k, s, v;
    for (k = 0; k < D * 13; k++) m.push(rcContexts(67));
    for (j = 0; j < n; j++) {
      s = (q[j - D] || 0) + (q[j - 1] || 0);
      for (k = 0; k < 12 && s >= 1 << k; k++);
      q.push((v = rcInt(m[(j % D) * 13 + k], 16777216)) < 0 ? -v : v);
      out.push(sum ? (out[j - D] || 0) + v : v);
    }
    return out;
  }
  // A point array a with step st: on a grid it holds only its anchor, and the residuals r go
  // before it; otherwise there are none.
  function anchored(a, st, r, D, name) {
    if (a && f32(st || 0)) {
      if (a.length != D) fail(name + ': not only the anchor in version 3');
      for (var i = 0; i < D; i++) r.push(a[i]);
      return r;
    }
    if (r.length) fail(name + ': not on a grid, but residuals in data');
    return a;
  }

  // (A version 1 or 2 node with data is rejected by mesh.js.)
  if (f.version !== 3) return f;
  if ((f.coordIndex || []).length + (f.texCoordIndex || []).length) fail('coordIndex, texCoordIndex: not empty in version 3');
  rcStart(f.data || '');
  // Labels: the class (R F L E S H M) in up to six decisions, with contexts by the classes of
  // the two labels before (E E at first); then a face's size by the previous face's (3, 4,
  // more), a hole's, and the three numbers of an M. The class decisions are m[0 … 293], the
  // unsigned models m[294 …].
  for (n = rcUint(rcContexts(65), 0), m = rcContexts(749), a = b = 3, o = 0; n--; a = b, b = c) {
    k = (a * 7 + b) * 6;
    for (c = 0; c < 5 && rcBit(m, k + c); ) c++;
    if (c > 4) c += rcBit(m, k + 5);
    if (c == 1) L.push((v = rcUint(m, 294 + 65 * o)) + 3), (o = v < 2 ? v : 2);
    else if (c == 5) L.push(-3 - rcUint(m, 489));
    else if (c > 5) L.push(-2, rcUint(m, 554), rcUint(m, 619), rcUint(m, 684));
    else L.push([1, 0, -1, 2, 0][c]);
  }
  g.coord = anchored(f.coord, f.pos, vectors(3), 3, 'coord.point');
  g.texCoord = anchored(f.texCoord, f.tex, vectors(2), 2, 'texCoord.point');
  // Texture bits, each with the context of the two bits before it.
  for (n = rcUint(rcContexts(65), 0), m = rcContexts(4), k = 0; n--; k = (k * 2 + v) % 4) B.push((v = rcBit(m, k)));
  a = vectors(3, 1);
  rcEnd();
  if (f.nrm && f.normal) {
    if (f.normal.length) fail('normal.vector: not empty in version 3');
    g.normal = a;
  } else if (a.length) fail('data: normals without nrm');
  for (k in f) if (!(k in g)) g[k] = f[k];
  g.coordIndex = L;
  g.texCoordIndex = B;
  return g;
}
