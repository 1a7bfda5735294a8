// Corners of the decoded faces (docs/coded-format.md §6; server/codec/src/mesh/rings.rs,
// edges.rs). A corner is an index into the face vertex list fv; its half-edge runs from its
// vertex to the next corner's vertex.
//
// Returns {x: next corner in its face, p: previous corner, s: CSR starts by vertex,
// c: the corners at each vertex in increasing order}.
function meshCorners(m) {
  var x = [], p = [], s = [], c = [], f = [], j, k, b, e;
  for (j = 0; j + 1 < m.fs.length; j++)
    for (b = m.fs[j], e = m.fs[j + 1], k = b; k < e; k++) {
      x.push(k + 1 == e ? b : k + 1);
      p.push(k == b ? e - 1 : k - 1);
    }
  for (j = 0; j <= m.n; j++) s.push(0);
  for (k = 0; k < m.fv.length; k++) {
    s[m.fv[k] + 1]++;
    c.push(0);
  }
  for (j = 0; j < m.n; j++) s[j + 1] += s[j];
  f = s.slice();
  for (k = 0; k < m.fv.length; k++) c[f[m.fv[k]]++] = k;
  return { x: x, p: p, s: s, c: c };
}

// The first corner at vertex a whose half-edge runs to b in a real face, or -1.
function meshEdge(m, A, a, b) {
  for (var k = A.s[a]; k < A.s[a + 1]; k++) if (m.fv[A.x[A.c[k]]] == b) return A.c[k];
  return -1;
}
