// The Script of the CodedPositionInterpolator PROTO body: fields version key ks keyValue pos,
// and interp (the PositionInterpolator to fill). Needs interp-script.js and the decoder.
function initialize() {
  try {
    var r = decodeCodedPositionInterpolator({ version: version, key: fieldValues(key, 1), ks: ks, keyValue: fieldValues(keyValue, 3), pos: pos });
    sendValues('key', r.key, 1, MFFloat, number);
    sendValues('keyValue', r.keyValue, 3, MFVec3f, function (a, i) {
      return new SFVec3f(a[i], a[i + 1], a[i + 2]);
    });
  } catch (e) {
    report('CodedPositionInterpolator', e);
  }
}
