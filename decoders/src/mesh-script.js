// The Script of the CodedIndexedFaceSet PROTO body (decoders/README.md): it reads the coded
// fields (the PROTO's fields, IS'd into the Script), decodes them and fills the body's
// IndexedFaceSet `ifs`: `outCoord.point`, `set_coordIndex`, and for each attribute present
// its node (outTexCoord, outColor, outNormal), attached to ifs, and its index. Portable VRML97
// Script API (MF constructors, element access); where an MF field has X_ITE's typed-array
// getValue/setValue, whole arrays go through them in one call.

// The flat numbers of field k of node n (d a value), or null for a NULL node.
function meshNode(n, k, d) {
  return n && n[k] ? fieldValues(n[k], d) : null;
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

// Fills node n's field k with the decoded attribute a (if present), attaches n to the
// IndexedFaceSet, and sends the attribute's index.
function meshAttach(r, a, n, k, M, S, d) {
  if (r[a]) {
    meshSend(n, k, r[a], M, S, d);
    ifs[a] = n;
  }
  // (An index without its node is kept, as wrlc decode keeps it; browsers ignore it.)
  if (r[a + 'Index'].length) meshSend(ifs, 'set_' + a + 'Index', r[a + 'Index'], MFInt32, 0, 1);
}

function initialize() {
  var r;
  try {
    meshXite = !!coordIndex.getValue;
    r = decodeCodedIndexedFaceSet({
      version: version, coord: meshNode(coord, 'point', 3), coordIndex: fieldValues(coordIndex, 1), pos: pos, pred: pred,
      texCoord: meshNode(texCoord, 'point', 2), texCoordIndex: fieldValues(texCoordIndex, 1), tex: tex, iso: iso,
      dup: fieldValues(dup, 1), color: meshNode(color, 'color', 3), colorIndex: fieldValues(colorIndex, 1),
      colorPerVertex: colorPerVertex, normal: meshNode(normal, 'vector', 3), normalIndex: fieldValues(normalIndex, 1),
      normalPerVertex: normalPerVertex, nrm: nrm, data: data
    });
    meshSend(outCoord, 'point', r.coord, MFVec3f, SFVec3f, 3);
    meshSend(ifs, 'set_coordIndex', r.coordIndex, MFInt32, 0, 1);
    meshAttach(r, 'texCoord', outTexCoord, 'point', MFVec2f, SFVec2f, 2);
    meshAttach(r, 'color', outColor, 'color', MFColor, SFColor, 3);
    meshAttach(r, 'normal', outNormal, 'vector', MFVec3f, SFVec3f, 3);
  } catch (e) {
    reportError('CodedIndexedFaceSet', e);
  }
}
