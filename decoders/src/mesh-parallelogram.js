// Multi-parallelogram prediction, `pred 1` (docs/coded-format.md §8.2; predict.rs, edges.rs).
// Point i (a connected vertex) is predicted by the average of one candidate n1 + p1 − o per
// corner at i, in increasing corner order, where n1 and p1 are the next and previous vertex of
// the corner's face (a triangle or a quad), o is the quad's opposite vertex or, for a triangle,
// the third vertex of the first face with the half-edge p1 → n1, and all three are known
// (ids above i). The average is floor((2Σ + k) / 2k); no candidate, or an isolated vertex:
// delta.
function meshParallelogram(m, A) {
  var fv = m.fv, x = A.x, p = A.p;
  return function (i, q) {
    var s = [0, 0, 0], k = 0, j, c, t, n1, p1, o, d;
    if (i >= m.n) return null;
    for (j = A.s[i]; j < A.s[i + 1]; j++) {
      c = A.c[j];
      t = x[x[c]];
      n1 = fv[x[c]];
      p1 = fv[p[c]];
      if ((p[c] != t && p[c] != x[t]) || n1 <= i || p1 <= i) continue;
      if (p[c] == t) {
        // A triangle: across p1 → n1.
        o = meshEdge(m, A, p1, n1);
        if (o < 0) continue;
        o = fv[x[x[o]]];
      } else o = fv[t];
      if (o <= i) continue;
      for (d = 0; d < 3; d++) s[d] += q[n1 * 3 + d] + q[p1 * 3 + d] - q[o * 3 + d];
      k++;
    }
    if (!k) return null;
    for (d = 0; d < 3; d++) s[d] = floorDiv(2 * s[d] + k, 2 * k);
    return s;
  };
}
