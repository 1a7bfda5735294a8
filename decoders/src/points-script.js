// The Script of the CodedPointSet PROTO body (decoders/README.md): it reads the coded fields
// (version, coord, pos, data, IS'd into the Script), decodes them and writes the points into
// the coded node's own Coordinate `coord`, which then becomes ps.coord (so that a ROUTE or a
// Script that reaches the Coordinate sees the decoded points). ps's color is IS'd to the
// PROTO's and passes as written. Portable VRML97 Script API; where the MF field has X_ITE's
// typed-array setValue, the flat array goes in one call.
function initialize() {
  var r, m, i;
  try {
    r = decodeCodedPointSet({ version: version, coord: coord ? fieldValues(coord.point, 3) : null, pos: pos, data: data }).coord;
    if (coord.point.setValue) coord.point.setValue(r);
    else {
      m = new MFVec3f();
      m.length = r.length / 3;
      for (i = 0; i < m.length; i++) m[i] = new SFVec3f(r[3 * i], r[3 * i + 1], r[3 * i + 2]);
      coord.point = m;
    }
    ps.coord = coord;
  } catch (e) {
    reportError('CodedPointSet', e);
  }
}
