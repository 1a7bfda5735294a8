// CodedPointSet (docs/coded-format.md §15). Needs numbers.js, keys.js, entropy.js and
// interp-data.js (its vector sections). The reference is server/codec/src/points.rs. Takes the
// fields version, coord (the anchor's numbers, flat, or null), pos and data, and returns
// { coord } (3 numbers a point, every number an f32 value).
//
// data is a version 3 position interpolator's stream with no key residuals; the points are its
// values: the anchor, then each point on the grid of pos (a step, or -d the decimal grid
// 10^-d) at the running sum q of the residuals, by the rule of a position interpolator
// (interpolator-coding.md §3).
function decodeCodedPointSet(f) {
  var a = given(f.coord, []), pos = step(f32(given(f.pos, 0)), 'pos'), out = [], unit = 1, q = [0, 0, 0], kv, i, x;
  if (given(f.version, 3) != 3) fail('version: ' + f.version + ' is out of range');
  if (!f.data) fail('data: a CodedPointSet needs its data');
  if (!pos) fail('pos: a CodedPointSet is on a grid');
  if (a.length != 3) fail('coord: ' + a.length + ' numbers, expected the 3 of the first point');
  rcStart(f.data);
  if (interpVectors(1).length) rcFail('key residuals in a CodedPointSet');
  kv = Array.prototype.slice.call(a).concat(interpVectors(3));
  rcEnd();
  for (i = pos; i < 0; i++) unit *= 10;
  for (i = 0; i < kv.length; i++) {
    x = entry(kv, i % 3, 'coord');
    if (i > 2) q[i % 3] = addAt(q[i % 3], kv, i, 'point');
    x = f32(pos < 0 ? (rha(x * unit) + q[i % 3]) / unit : x + q[i % 3] * pos);
    if (!isFinite(x)) badAt('point', i, x + ' is not finite');
    out.push(x);
  }
  return { coord: out };
}
