// Texture indices from vertex and corner bits (docs/coded-format.md §6; rings.rs and
// texmap.rs are normative). For each connected vertex in order: its corner ring (counter-
// clockwise, starting at the boundary if there is one), then a vertex bit: 0 gives the whole
// ring one new texture index; 1 is followed by a bit per ring corner, 1 for a new index
// (handed out from the first such corner on) and 0 for the index of the previous ring corner.
//
// Returns {t: texture index of every corner, n: number of texture coordinates}.
function meshTexBits(m, A, bits) {
  var fv = m.fv, x = A.x, tw = [], mk = [], ct = [], t = 0, at = 0, v, k, c, d, e, r, b, g, j, i;
  function bit() {
    if (at >= bits.length) fail('texCoordIndex: the bit stream ends early');
    var b = bits[at++];
    if (b !== 0 && b !== 1) fail('texCoordIndex[' + (at - 1) + ']: ' + b + ' is not a bit');
    return b;
  }
  // No directed edge twice; twins.
  for (v = 0; v < m.n; v++)
    for (k = A.s[v]; k < A.s[v + 1]; k++) {
      d = fv[x[A.c[k]]];
      if (mk[d] === v) fail('coordIndex: the decoded mesh uses the edge ' + v + '→' + d + ' twice');
      mk[d] = v;
    }
  for (c = 0; c < fv.length; c++) {
    tw.push(meshEdge(m, A, fv[x[c]], fv[c]));
    ct.push(-1);
  }
  for (v = 0; v < m.n; v++) {
    // The ring: back to the boundary (or once round), then forwards.
    d = A.s[v + 1] - A.s[v];
    g = c = A.c[A.s[v]];
    for (k = 0; k < d; k++) {
      e = tw[c];
      if (e < 0) {
        g = c;
        break;
      }
      if (x[e] == g) break;
      c = x[e];
    }
    for (r = [], c = g; ; c = e) {
      r.push(c);
      e = tw[A.p[c]];
      if (e < 0 || e == g || r.length > d) break;
    }
    if (r.length != d) fail('coordIndex: decoded vertex ' + v + ' is not manifold');
    if (!bit()) {
      for (k = 0; k < d; k++) ct[r[k]] = t;
      t++;
      continue;
    }
    for (b = [], i = -1, k = 0; k < d; k++) {
      b.push(bit());
      if (b[k] && i < 0) i = k;
    }
    if (i < 0) fail('texCoordIndex: vertex ' + v + ' is marked non-smooth but all its corner bits are 0');
    for (j = 0; j < d; j++, i = (i + 1) % d) ct[r[i]] = b[i] ? t++ : ct[r[(i + d - 1) % d]];
  }
  if (at != bits.length) fail('texCoordIndex: ' + (bits.length - at) + ' bits left over');
  return { t: ct, n: t };
}
