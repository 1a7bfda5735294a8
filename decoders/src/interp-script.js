// Script glue shared by the two interpolator decoders (the Script node of the PROTO body, see
// decoders/README.md). Portable VRML97 Script API first; where a field has X_ITE's typed-array
// getValue/setValue, the arrays go through them in one call.

// The numbers of an MF field, flat (dims numbers an element).
function fieldValues(m, dims) {
  var v = m.getValue && m.getValue(), out = [], i, j;
  if (v && v.subarray) return v.subarray(0, m.length * dims);
  for (i = 0; i < m.length; i++) for (j = 0; j < dims; j++) out.push(dims > 1 ? m[i][j] : m[i]);
  return out;
}

// Sends the flat values a (dims numbers an element) to the field name of the interpolator:
// X_ITE takes a flat array; elsewhere an MF value is built with make(a, start) per element.
function sendValues(name, a, dims, MF, make) {
  var f = interp[name], m, i;
  if (f && f.setValue) return f.setValue(a);
  m = new MF();
  m.length = a.length / dims;
  for (i = 0; i < m.length; i++) m[i] = make(a, dims * i);
  interp['set_' + name] = m;
}

function number(a, i) {
  return a[i];
}

// A decode error: the node's type and the reason, where the author sees it; never thrown on.
function report(type, e) {
  var s = type + ': ' + (e && e.message || e);
  try {
    Browser.print(s);
  } catch (x) {}
  try {
    console.error(s);
  } catch (x) {}
}
