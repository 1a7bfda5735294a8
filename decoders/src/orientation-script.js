// The Script of the CodedOrientationInterpolator PROTO body: fields version key ks keyValue axs
// ang, and interp (the OrientationInterpolator to fill). Needs interp-script.js and the decoder.
function initialize() {
  try {
    var r = decodeCodedOrientationInterpolator({ version: version, key: fieldValues(key, 1), ks: ks, keyValue: fieldValues(keyValue, 4), axs: axs, ang: ang });
    sendValues('key', r.key, 1, MFFloat, number);
    sendValues('keyValue', r.keyValue, 4, MFRotation, function (a, i) {
      return new SFRotation(a[i], a[i + 1], a[i + 2], a[i + 3]);
    });
  } catch (e) {
    report('CodedOrientationInterpolator', e);
  }
}
