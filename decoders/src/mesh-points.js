// Point arrays of a coded mesh (docs/coded-format.md §8; mod.rs decode_points, quantize.rs,
// predict.rs). With the step field 0 the array holds the raw values. Otherwise it holds the
// integer residuals of points 0 … N−2 and then the raw anchor (point N−1, grid coordinate 0);
// points are rebuilt from N−2 down to 0 as q_i = prediction + r_i, and decode as
// f32(anchor + q·step) (step > 0) or, on the decimal grid 10^-d (step −d),
// f32((rha(anchor·10^d) + q) / 10^d).
//
// a: the flat numbers (D a point), st: the step field, n: the number of points expected,
// pr: null for delta prediction (P_i = q_{i+1}), or pr(i, q) giving the prediction of point i
// from the grid coordinates q (flat) of the points after it, or null for delta.
function meshPoints(a, st, n, D, pr, name) {
  var out = [], q = [], r = a.length - D, p = 1, i, j, v, e, x;
  function bad(m) {
    fail(name + ': ' + m);
  }
  if (st < 0 ? st < -9 || st != Math.floor(st) : !isFinite(st)) bad(st + ' is not a step (0, > 0, or -1 to -9)');
  if (!st) {
    if (a.length != n * D) bad('holds ' + a.length / D + ' points, expected ' + n);
    return a.slice();
  }
  for (j = st; j < 0; j++) p *= 10;
  if (r < 0) bad('must end with a raw anchor of ' + D + ' numbers');
  if (r != (n - 1) * D) bad('holds ' + (r / D + 1) + ' points, expected ' + n);
  for (i = 0; i < n * D; i++) q.push(0);
  for (j = 0; j < D; j++) if (!isFinite(a[r + j])) bad('the anchor is not finite');
  for (i = n - 2; i >= 0; i--) {
    e = pr && pr(i, q);
    for (j = 0; j < D; j++) {
      x = a[i * D + j];
      if (!isInt(x)) bad('residual ' + x + ' is not an integer of at most 2^24');
      v = (e ? e[j] : q[i * D + D + j]) + x;
      if (Math.abs(v) > 1073741824) bad('grid coordinate ' + v + ' is outside ±2^30');
      q[i * D + j] = v;
    }
  }
  for (i = 0; i < n * D; i++) {
    e = a[r + i % D];
    v = f32(st > 0 ? e + q[i] * st : (rha(e * p) + q[i]) / p);
    if (!isFinite(v)) bad('the decoded value overflows f32');
    out.push(v);
  }
  return out;
}
