// What the Scripts of all coded PROTO bodies share: reading MF fields, reporting a node that
// does not decode.

// The numbers of an MF field, flat (dims numbers an element).
function fieldValues(m, dims) {
  var v = m.getValue && m.getValue(), out = [], i, j;
  if (v && v.subarray) return v.subarray(0, m.length * dims);
  for (i = 0; i < m.length; i++) for (j = 0; j < dims; j++) out.push(dims > 1 ? m[i][j] : m[i]);
  return out;
}

// Reports why a node did not decode where the author sees it (Browser.print, and the console
// where there is one); nothing is thrown on, and the node stays empty.
function reportError(type, e) {
  var m = type + ': ' + (e && e.message || e);
  try {
    Browser.print(m);
  } catch (x) {}
  try {
    console.error(m);
  } catch (x) {}
}
