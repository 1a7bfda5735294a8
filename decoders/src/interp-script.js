// The Script of both coded interpolator PROTO bodies (decoders/README.md): fields version, key,
// ks, keyValue, data, and pos (CodedPositionInterpolator) or axs and ang
// (CodedOrientationInterpolator), and interp, the interpolator to fill. Which type it is follows
// from whether the Script has a field axs; one text for both, so that a file with both types
// carries the same text twice, which gzip stores about once. Portable VRML97 Script API first;
// where a field has X_ITE's typed-array getValue/setValue, arrays go through them in one call.

// Sends the flat values a (dims numbers an element) to the field name of the interpolator:
// X_ITE takes a flat array; elsewhere an MF value (constructor MF) is filled element by
// element, make(a, start) making one, and sent to set_name.
function sendValues(name, a, dims, MF, make) {
  var f = interp[name], m, i;
  if (f && f.setValue) return f.setValue(a);
  m = new MF();
  m.length = a.length / dims;
  for (i = 0; i < m.length; i++) m[i] = make(a, dims * i);
  interp['set_' + name] = m;
}

function initialize() {
  var o = typeof axs != 'undefined', r;
  try {
    r = (o ? decodeCodedOrientationInterpolator : decodeCodedPositionInterpolator)({
      version: version, key: fieldValues(key, 1), ks: ks, keyValue: fieldValues(keyValue, o ? 4 : 3),
      pos: o ? 0 : pos, axs: o ? axs : 0, ang: o ? ang : 0, data: data
    });
    sendValues('key', r.key, 1, MFFloat, function (a, i) {
      return a[i];
    });
    sendValues('keyValue', r.keyValue, o ? 4 : 3, o ? MFRotation : MFVec3f, function (a, i) {
      return o ? new SFRotation(a[i], a[i + 1], a[i + 2], a[i + 3]) : new SFVec3f(a[i], a[i + 1], a[i + 2]);
    });
  } catch (e) {
    reportError('Coded' + (o ? 'Orientation' : 'Position') + 'Interpolator', e);
  }
}
