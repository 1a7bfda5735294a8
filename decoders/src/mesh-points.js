// Point arrays of a coded mesh (docs/coded-format.md §8; mod.rs decode_points, quantize.rs,
// predict.rs). With the step field 0 the array holds the raw values. Otherwise it holds the
// integer residuals of points 0 … N−2, then the raw anchor, point N−1 at grid coordinate 0;
// points are rebuilt from N−2 down to 0 as q_i = prediction + r_i and decode as
// f32(anchor + q·step) (step > 0) or, on the decimal grid 10^-d (step −d),
// f32((rha(anchor·10^d) + q) / 10^d).
//
// a: the flat numbers (D a point, each read as an f32); st: the step field (checked by meshStep); n: the number of points expected;
// pr: null, or pr(i, q) giving the prediction of point i from the grid coordinates q (flat)
// of the points after it, null for delta (P_i = q_{i+1}).
function meshPoints(a, st, n, D, pr, name) {
  var r = a.length - D, p = 1, out = [], q, i, j, v, e, x;
  function bad(m) {
    fail(name + ': ' + m);
  }
  if (a.length != n * D) bad('holds ' + a.length / D + ' points, expected ' + n);
  if (!st) return a.map(f32);
  for (q = meshFill(n * D, 0), i = st; i < 0; i++) p *= 10;
  for (i = n - 2; i >= 0; i--) {
    e = pr && pr(i, q);
    for (j = 0; j < D; j++) {
      x = f32(a[i * D + j]);
      if (!isInt(x)) bad(x + ' is not an integer within 2^24');
      v = q[i * D + j] = (e ? e[j] : q[i * D + D + j]) + x;
      if (Math.abs(v) > 1073741824) bad('grid coordinate ' + v + ' beyond 2^30');
    }
  }
  for (i = 0; i < n * D; i++) {
    e = f32(a[r + (i % D)]);
    out.push((v = f32(st > 0 ? e + q[i] * st : (rha(e * p) + q[i]) / p)));
    if (!isFinite(v)) bad('point ' + (i - (i % D)) / D + ' is not finite');
  }
  return out;
}

// A step field (pos, tex): 0, positive, or −d for d in 1 … 9.
function meshStep(st, name) {
  if (st < 0 ? st < -9 || st % 1 : !isFinite(st)) fail(name + ': ' + st + ' is not a step');
  return st;
}
