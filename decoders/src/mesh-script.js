// The Script of the CodedIndexedFaceSet PROTO body (decoders/README.md): it reads the coded
// fields (the PROTO's fields, IS'd into the Script), decodes them and fills the body's
// IndexedFaceSet `ifs`: `outCoord.point`, `set_coordIndex`, and for each attribute present
// its node (outTexCoord, outColor, outNormal), attached to ifs, and its index. Portable VRML97
// Script API (MF constructors, element access); where an MF field has X_ITE's typed-array
// getValue/setValue, whole arrays go through them in one call.

// The numbers of an MF value, flat (d numbers an element), as f32 with F (float fields: a
// browser may hold doubles; X_ITE's typed arrays of MFVec2f, MFVec3f, MFColor are f32).
function meshRead(m, d, F) {
  var v = m.getValue && m.getValue(), o = [], i, j;
  if (v && v.subarray) return v.subarray(0, m.length * d);
  for (i = 0; i < m.length; i++) for (j = 0; j < d; j++) o.push((F || Number)(d > 1 ? m[i][j] : m[i]));
  return o;
}

// The flat numbers of float field k of node n (d a value), or null for a NULL node.
function meshNode(n, k, d) {
  return n && n[k] ? meshRead(n[k], d, f32) : null;
}

// Sets field k of node n to the flat numbers a (d an element): in X_ITE a flat array is taken
// as it is; elsewhere an MF value of SF elements (constructor S) or numbers (S null).
function meshSend(n, k, a, M, S, d) {
  var m, i;
  if (!meshXite) {
    m = new M();
    m.length = a.length / d;
    for (i = 0; i < m.length; i++) m[i] = S ? (d > 2 ? new S(a[d * i], a[d * i + 1], a[d * i + 2]) : new S(a[d * i], a[d * i + 1])) : a[i];
    a = m;
  }
  n[k] = a;
}

var meshXite;

function initialize() {
  var r, p;
  try {
    meshXite = !!coordIndex.getValue;
    r = decodeCodedIndexedFaceSet({
      version: version, coord: meshNode(coord, 'point', 3), coordIndex: meshRead(coordIndex, 1), pos: f32(pos), pred: pred,
      texCoord: meshNode(texCoord, 'point', 2), texCoordIndex: meshRead(texCoordIndex, 1), tex: f32(tex), iso: iso,
      dup: meshRead(dup, 1), color: meshNode(color, 'color', 3), colorIndex: meshRead(colorIndex, 1),
      colorPerVertex: colorPerVertex, normal: meshNode(normal, 'vector', 3), normalIndex: meshRead(normalIndex, 1),
      normalPerVertex: normalPerVertex, nrm: nrm
    });
    meshSend(outCoord, 'point', r.coord, MFVec3f, SFVec3f, 3);
    meshSend(ifs, 'set_coordIndex', r.coordIndex, MFInt32, null, 1);
    p = [['texCoord', outTexCoord, 'point', MFVec2f, SFVec2f, 2], ['color', outColor, 'color', MFColor, SFColor, 3], ['normal', outNormal, 'vector', MFVec3f, SFVec3f, 3]];
    for (var i = 0, a; i < 3; i++) {
      a = p[i];
      if (r[a[0]]) {
        meshSend(a[1], a[2], r[a[0]], a[3], a[4], a[5]);
        ifs[a[0]] = a[1];
        meshSend(ifs, 'set_' + a[0] + 'Index', r[a[0] + 'Index'], MFInt32, null, 1);
      }
    }
  } catch (e) {
    r = 'CodedIndexedFaceSet: ' + (e && e.message || e);
    try {
      Browser.print(r);
    } catch (x) {}
    try {
      console.error(r);
    } catch (x) {}
  }
}
