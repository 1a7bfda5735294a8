// Texture indices from vertex and corner bits (docs/coded-format.md §6; rings.rs and
// texmap.rs are normative). For each vertex in order: its corner ring (counter-clockwise:
// corner c is followed by the twin of the half-edge coming into c; it starts at the boundary
// if there is one); then a vertex bit: 0 gives the whole ring one new texture index; 1 is
// followed by one bit per ring corner, 1 for a new index (handed out from the first such
// corner on) and 0 for the index of the previous corner of the ring.
// Returns the texture index of every corner, and their number in .n.
function meshTexture(bits) {
  var t = 0, at = 0, ct = meshFill(meshVerts.length, -1), mk = meshFill(meshAt.length, -1), v, k, c, d, e, r, b, g, i, A;
  function bit() {
    var b = bits[at++];
    if (b !== 0 && b !== 1) fail('texCoordIndex[' + (at - 1) + ']: ' + b + ' is not a bit');
    return b;
  }
  function twin(c) {
    return meshEdge(meshVerts[meshNext[c]], meshVerts[c]);
  }
  for (v = 0; v < meshAt.length; v++) {
    A = meshAt[v];
    d = A.length;
    // No directed edge twice (rings need that).
    for (k = 0; k < d; mk[e] = v, k++)
      if (mk[(e = meshVerts[meshNext[A[k]]])] == v) fail('coordIndex: the edge ' + v + '→' + e + ' twice');
    // The ring: back to the boundary (or once round), then forwards.
    for (g = c = A[0], k = 0; k < d; k++) {
      e = twin(c);
      if (e < 0) {
        g = c;
        break;
      }
      if (meshNext[e] == g) break;
      c = meshNext[e];
    }
    for (r = [g]; (e = twin(meshPrev[r[r.length - 1]])) >= 0 && e != g && r.length <= d; ) r.push(e);
    if (r.length != d) fail('coordIndex: decoded vertex ' + v + ' is not manifold');
    // A smooth vertex reads as one crease at the ring's first corner.
    b = [1];
    if (bit()) for (b = [], k = 0; k < d; k++) b.push(bit());
    i = b.indexOf(1);
    if (i < 0) fail('texCoordIndex: vertex ' + v + ' has no corner bit 1');
    for (k = 0; k < d; k++, i = (i + 1) % d) ct[r[i]] = b[i] ? t++ : ct[r[(i + d - 1) % d]];
  }
  if (at != bits.length) fail('texCoordIndex: too many bits');
  ct.n = t;
  return ct;
}
