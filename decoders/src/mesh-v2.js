// What the Script for files without version 3 nodes has in place of mesh-data.js (sources.js):
// versions up to 2, whose fields need no unpacking.
var meshTop = 2;
function meshUnpack(f) {
  return f;
}
