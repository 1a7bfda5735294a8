// The Script of the CodedIndexedFaceSet PROTO body (decoders/README.md): it reads the coded
// fields (the PROTO's fields, IS'd into the Script; texCoord, color and normal are those of the
// body's IndexedFaceSet `ifs`, where they are IS'd), decodes them and writes the result in
// place: the points into the coded node's own Coordinate `coord`, which then becomes ifs.coord
// (so that a node that USEs it, or a ROUTE to it, sees the decoded points in their order), each
// decoded attribute into the node ifs holds, and the indices into ifs. The attributes that
// `plain` names are neither read nor written. Portable VRML97 Script API (MF constructors,
// element access); where an MF field has X_ITE's typed-array getValue/setValue, whole arrays go
// through them in one call.

var meshXite, meshPlain;

// The flat numbers of field k of attribute a's node (d a value), or null for a NULL node or a
// plain attribute.
function meshNode(n, a, k, d) {
  return n && meshPlain.indexOf(a) < 0 && n[k] ? fieldValues(n[k], d) : null;
}

// Sets field k of node n to the flat numbers a (d an element): in X_ITE a flat array is taken
// as it is; elsewhere an MF value of SF elements (constructor S; an SFVec2f ignores the third
// number) or numbers (S null).
function meshSend(n, k, a, M, S, d) {
  var m, i;
  if (!meshXite) {
    m = new M();
    m.length = a.length / d;
    for (i = 0; i < m.length; i++) m[i] = S ? new S(a[d * i], a[d * i + 1], a[d * i + 2]) : a[i];
    a = m;
  }
  n[k] = a;
}

// Writes the decoded attribute a (if decoded) into field k of the node ifs holds, and its index.
function meshAttach(r, a, k, M, S, d) {
  if (r[a]) meshSend(ifs[a], k, r[a], M, S, d);
  // (An index without its node is kept, as wrlc decode keeps it; browsers ignore it.)
  if (r[a + 'Index'].length) meshSend(ifs, 'set_' + a + 'Index', r[a + 'Index'], MFInt32, 0, 1);
}

function initialize() {
  var r;
  try {
    meshXite = coordIndex.getValue;
    meshPlain = fieldValues(plain, 1);
    r = decodeCodedIndexedFaceSet({
      version: version, coord: meshNode(coord, 0, 'point', 3), coordIndex: fieldValues(coordIndex, 1), pos: pos, pred: pred,
      texCoord: meshNode(ifs.texCoord, 'texCoord', 'point', 2), texCoordIndex: fieldValues(texCoordIndex, 1), tex: tex, iso: iso,
      dup: fieldValues(dup, 1), order: fieldValues(order, 1), plain: meshPlain,
      color: meshNode(ifs.color, 'color', 'color', 3), colorIndex: fieldValues(colorIndex, 1), colorPerVertex: colorPerVertex,
      normal: meshNode(ifs.normal, 'normal', 'vector', 3), normalIndex: fieldValues(normalIndex, 1),
      normalPerVertex: normalPerVertex, nrm: nrm, data: data
    });
    if (r.coord) meshSend(coord, 'point', r.coord, MFVec3f, SFVec3f, 3);
    ifs.coord = coord;
    meshSend(ifs, 'set_coordIndex', r.coordIndex, MFInt32, 0, 1);
    meshAttach(r, 'texCoord', 'point', MFVec2f, SFVec2f, 2);
    meshAttach(r, 'color', 'color', MFColor, SFColor, 3);
    meshAttach(r, 'normal', 'vector', MFVec3f, SFVec3f, 3);
  } catch (e) {
    reportError('CodedIndexedFaceSet', e);
  }
}
