// Multi-parallelogram prediction, `pred 1` (docs/coded-format.md §8.2; predict.rs, edges.rs).
// A connected vertex i is predicted by the average of one candidate n1 + p1 − o per corner
// at i (in increasing corner order) whose face is a triangle or a quad, where n1 and p1 are
// the next and previous vertex of that face, o is the quad's fourth vertex or, for a
// triangle, the third vertex of the first face with the half-edge p1 → n1, and n1, p1 and o
// are known (ids above i). The average is floor((2Σ + k) / 2k); without a candidate, and for
// isolated vertices: delta.
function meshParallelogram(i, q) {
  var s = [0, 0, 0], k = 0, A = meshAt[i], j, c, t, n1, p1, o, d;
  for (j = 0; i < meshAt.length && j < A.length; j++) {
    c = A[j];
    t = meshNext[meshNext[c]];
    n1 = meshVerts[meshNext[c]];
    p1 = meshVerts[meshPrev[c]];
    if ((meshPrev[c] == t || meshPrev[c] == meshNext[t]) && n1 > i && p1 > i) {
      o = meshPrev[c] == t ? meshEdge(p1, n1) : c;
      o = o < 0 ? -1 : meshVerts[meshNext[meshNext[o]]];
      if (o > i) {
        for (d = 0; d < 3; d++) s[d] += q[n1 * 3 + d] + q[p1 * 3 + d] - q[o * 3 + d];
        k++;
      }
    }
  }
  for (d = 0; d < 3; d++) s[d] = floorDiv(2 * s[d] + k, 2 * k);
  return k && s;
}
