// The entropy decoder of coded format version 3 (docs/coded-format.md §14.1–§14.3; the Rust
// coder is server/codec/src/entropy/): base64 text to bytes, an adaptive binary range decoder
// over them, and the integer codes made of its bits. Its state is unsigned 32-bit by design,
// so here, unlike in the geometry, 32-bit operations (>>>, <<) are exact.
//
// rangeDecoder(text, fail) reads the base64 text (fail(reason) throws) and returns
//   bit(m, k)        the bit with context m[k], which it adapts (m from contexts(n));
//   uint(m, o, max)  an unsigned value, with the model at m[o] … m[o + 64], at most max;
//   sint(m, max)     a signed value, with the model m (67 contexts), magnitude at most max;
//   end()            fails unless every byte has been read.
// Every read consumes the stream and a read past its end fails, so no loop outlives the input.

// n fresh contexts: the chance of a 0 is 2048 / 4096.
function contexts(n) {
  for (var m = []; n-- > 0; ) m.push(2048);
  return m;
}

function rangeDecoder(text, fail) {
  var B = [], at = 0, code = 0, range = 4294967295, n = 0, k = 0, i, v;
  // Base64 without padding: 6 bits a character, a byte out whenever 8 are in; what is left
  // after the last byte must be zero bits.
  for (i = 0; i < text.length; i++) {
    v = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/'.indexOf(text.charAt(i));
    if (v < 0) fail('character ' + i + ' is not base64 (A-Z a-z 0-9 + /)');
    n = n * 64 + v;
    if ((k += 6) > 7) B.push(n >> (k -= 8)), (n &= (1 << k) - 1);
  }
  if (text.length % 4 == 1) fail('a base64 text cannot end with a single character of a group');
  if (n) fail('the last base64 character has bits beyond the last byte');
  function next() {
    if (at >= B.length) fail('the stream ends too early (truncated?)');
    return B[at++];
  }
  function normalize() {
    for (; range < 16777216; range *= 256) code = (code << 8 | next()) >>> 0;
  }
  function bit(m, k) {
    var p = m[k], b = (range >>> 12) * p;
    if (code < b) (range = b), (m[k] = p + ((4096 - p) >> 5)), (b = 0);
    else (code -= b), (range -= b), (m[k] = p - (p >> 5)), (b = 1);
    normalize();
    return b;
  }
  function direct() {
    var b = code >= (range = range >>> 1);
    if (b) code -= range;
    normalize();
    return +b;
  }
  // The bit length less one in unary (contexts o + x), then the bit below the leading one
  // (context o + 32 + x) and the others direct.
  function uint(m, o, max) {
    for (var x = 0, v = 1; x < 32 && bit(m, o + x); ) x++;
    if (x) for (v = 2 + bit(m, o + 32 + x); --x; ) v = v * 2 + direct();
    if (--v > max) fail('a value of ' + v + ' where at most ' + max + ' is possible');
    return v;
  }
  function sint(m, max) {
    return bit(m, 0) ? (bit(m, 1) ? -1 : 1) * (uint(m, 2, max - 1) + 1) : 0;
  }
  for (i = 0; i < 4; i++) code = (code << 8 | next()) >>> 0;
  return {
    bytes: B.length,
    bit: bit,
    uint: uint,
    sint: sint,
    end: function () {
      if (at < B.length) fail(B.length - at + ' bytes are left over after the end of the stream');
    }
  };
}
