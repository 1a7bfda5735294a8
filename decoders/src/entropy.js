// The entropy decoder of coded format version 3 (docs/coded-format.md §14.1–§14.3; the Rust
// coder is server/codec/src/entropy/): base64 text to bytes, an adaptive binary range decoder
// over them, and the integer codes made of its bits. Its state is unsigned 32-bit by design,
// so here, unlike in the geometry, 32-bit operations (>>>, <<) are exact. Needs numbers.js
// (fail); the mesh and the interpolator Scripts of version 3 both carry it.
//
// rcStart(text) reads the base64 text; then rcBit(m, k) is the next bit with the context m[k]
// (m from rcContexts), which it adapts; rcUint(m, o, max) an unsigned value with the model
// m[o … o + 64]; rcInt(m, max) a signed one with the model m (67 contexts); rcEnd() checks
// that every byte was read. A value beyond max (none: no limit) is an error. Every read takes
// from the stream and a read past its end is an error, so no loop outlives the input.
var rcBytes, rcAt, rcCode, rcRange;

function rcFail(m) {
  fail('data: ' + m);
}

// n fresh contexts: the chance of a 0 is 2048 / 4096.
function rcContexts(n) {
  for (var m = []; n-- > 0; ) m.push(2048);
  return m;
}

function rcStart(text) {
  var n = 0, k = 0, i, v;
  // 6 bits a character, a byte out whenever 8 are in; what is left must be zero bits.
  for (rcBytes = [], i = 0; i < text.length; i++) {
    v = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/'.indexOf(text.charAt(i));
    if (v < 0) rcFail('character ' + i + ' is not base64');
    n = n * 64 + v;
    if ((k += 6) > 7) rcBytes.push(n >> (k -= 8)), (n &= (1 << k) - 1);
  }
  if (n || i % 4 == 1) rcFail('not base64 at its end');
  for (rcAt = rcCode = 0, rcRange = 4294967295, i = 0; i < 4; i++) rcNext();
}

function rcNext() {
  if (rcAt >= rcBytes.length) rcFail('truncated');
  rcCode = (rcCode << 8 | rcBytes[rcAt++]) >>> 0;
}

function rcNormalize() {
  for (; rcRange < 16777216; rcRange *= 256) rcNext();
}

// A context is p + 4096 n: the chance p of a 0 and the n ≤ 30 bits it has seen, which set how
// far it moves: by 1/2^s of the way, s = floor(log2(n + 2)) up to 5.
function rcBit(m, k) {
  var p = m[k] & 4095, n = m[k] >> 12, s = n < 2 ? 1 : n < 6 ? 2 : n < 14 ? 3 : n < 30 ? 4 : 5, b = (rcRange >>> 12) * p;
  n = (n < 30 ? n + 1 : n) * 4096;
  if (rcCode < b) (rcRange = b), (m[k] = n + p + ((4096 - p) >> s)), (b = 0);
  else (rcCode -= b), (rcRange -= b), (m[k] = n + p - (p >> s)), (b = 1);
  rcNormalize();
  return b;
}

// The bit length less one in unary (contexts o + x), then the bit below the leading one
// (context o + 32 + x) and the others direct, at probability one half.
function rcUint(m, o, max) {
  for (var x = 0, v = 1; x < 32 && rcBit(m, o + x); ) x++;
  if (x) for (v = 2 + rcBit(m, o + 32 + x); --x; rcNormalize()) v = v * 2 + (rcCode >= (rcRange = rcRange >>> 1) ? ((rcCode -= rcRange), 1) : 0);
  if (--v > max) rcFail('a value beyond ' + max);
  return v;
}

function rcInt(m, max) {
  return rcBit(m, 0) ? (rcBit(m, 1) ? -1 : 1) * (rcUint(m, 2, max - 1) + 1) : 0;
}

function rcEnd() {
  if (rcAt < rcBytes.length) rcFail('bytes left over');
}
