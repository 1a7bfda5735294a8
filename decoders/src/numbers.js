// Number rules of the coded format (docs/coded-format.md): every decoder works in f64 and
// rounds to f32 only the values it hands back; no 32-bit integer operations anywhere, because
// grid coordinates reach 2^30 and sums of them go past 2^31.

// Round half away from zero. Math.round rounds halves up, which is wrong for negative halves.
function rha(x) {
  return x < 0 ? -Math.round(-x) : Math.round(x);
}

// Floor division of integers held as doubles (exact while |a| < 2^53).
function floorDiv(a, b) {
  return Math.floor(a / b);
}

var f32 = Math.fround;

// Whether x is an integer a float field can hold exactly (what a residual must be).
function isInt(x) {
  return typeof x === 'number' && Math.floor(x) === x && Math.abs(x) <= 16777216;
}
