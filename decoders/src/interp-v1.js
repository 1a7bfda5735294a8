// What the interpolator Script for files without version 3 interpolators has in place of
// interp-data.js (sources.js): version 1, whose fields need no unpacking.
function interpUnpack(f) {
  return f;
}
