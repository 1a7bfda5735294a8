// CodedIndexedFaceSet, format versions 1 and 2 (docs/coded-format.md; the Rust decoder,
// server/codec/src/mesh/mod.rs decode_mesh, and server/scene/src/decode/meshes.rs are
// normative). f holds the PROTO's fields as plain values (float fields are read as the f32
// nearest to each number), the Coordinate, TextureCoordinate, Color and Normal nodes as the flat
// numbers of their point, color or vector field (null for NULL); an absent property takes
// the PROTO default. Returns the fields of the plain IndexedFaceSet: coordIndex, coord,
// texCoord, texCoordIndex, color, colorIndex, normal, normalIndex (flat f32 values; null for
// an absent node).

// A Color or Normal (flat values v, index ix, …PerVertex pv), checked against the decoded
// faces and the n points (attributes.rs). Without an index there is a value per point or per
// face; with one, an entry per face or per corner with -1 after each face. In version 2 a
// per-vertex index with one entry per face stands for all the face's corners.
function meshAttr(v, ix, pv, name, n, ver) {
  var nf = meshFaceCount, nc = meshVerts.length, c = v && v.length / 3, e = [], j, k;
  function bad(m) {
    fail(name + 'Index[' + j + ']: ' + ix[j] + m);
  }
  if (!v) return null;
  v = v.map(f32);
  if (c % 1) fail(name + ': ' + v.length + ' numbers, not a multiple of 3');
  if (ver > 1 && pv && ix.length == nf) {
    for (j = k = 0; k < nc; k++) if ((e.push(ix[j]), meshNext[k] < k)) e.push(-1), j++;
    ix = e;
  }
  k = ix.length;
  e = k ? nf + (pv && nc) : pv ? n : nf;
  if ((k || c) != e) fail(name + (k ? 'Index: ' : ': ') + (k || c) + ' entries, expected ' + e);
  // Entry j for corner (or face) k, and per corner the -1 after each face.
  for (j = k = 0; j < ix.length; k++, j++) {
    if (!(ix[j] >= 0 && ix[j] < c)) bad(' is out of range');
    if (pv && meshNext[k] < k && ix[++j] != -1) bad(', expected -1');
  }
  return { v: v, i: ix, f: pv && !ix.length };
}

function decodeCodedIndexedFaceSet(f) {
  var ver = f.version === undefined ? 1 : f.version, iso = f.iso || 0, pred = f.pred || 0, tc = f.texCoord,
    ti = f.texCoordIndex || [], pos = meshStep(f32(f.pos || 0), 'pos'), ts = meshStep(f32(f.tex || 0), 'tex'), nrm = f.nrm || 0,
    dup = f.dup || [], rm = [], x = [], w = [], cp, n, t, pts, tex, col, nor, j, k, o, c, e;
  function bad(m) {
    fail('dup[' + j + ']: ' + o + m);
  }
  // Without the copies' values (D numbers a point).
  function keep(a, D) {
    return dup.length ? a.filter(function (x, i) {
      return !cp[(i - (i % D)) / D];
    }) : a;
  }
  function attr(a) {
    return a && (a.f ? keep(a.v, 3) : a.v);
  }
  if (ver !== 1 && ver !== 2) fail('version: ' + ver + ' is not 1 or 2');
  if (nrm && ver < 2) fail('nrm: needs version 2');
  if (!(nrm >= 0 && nrm <= 1048576)) fail('nrm: ' + nrm + ' is not 0 to 2^20');
  if (!f.coord) fail('coord: NULL');
  if (iso < 0) fail('iso: negative');
  if (pred !== 0 && pred !== 1) fail('pred: ' + pred + ' is not 0 or 1');
  if (ti.length && !tc) fail('texCoordIndex: bits but no texCoord');
  meshConnectivity(f.coordIndex || []);
  n = meshAt.length + iso;
  pts = meshPoints(f.coord, pos, n, 3, pred && meshParallelogram, 'coord.point');
  if (ti.length) t = meshTexture(ti);
  tex = tc ? meshPoints(tc, ts, t ? t.n : n, 2, null, 'texCoord.point') : null;
  col = meshAttr(f.color, f.colorIndex || [], f.colorPerVertex !== false, 'color', n, ver);
  nor = meshAttr(f.normal, f.normalIndex || [], f.normalPerVertex !== false, 'normal', n, ver);
  if (nor && nrm) {
    // Version 2: integer vectors on the grid of scale nrm, made unit length.
    for (o = nor.v, nor.v = [], j = 0; j < o.length; j += 3) {
      for (c = 0, k = j; k < j + 3; k++) {
        e = o[k];
        if (e % 1 || !(Math.abs(e) <= nrm + 1)) fail('normal.vector[' + j / 3 + ']: not on the grid');
        c += e * e;
      }
      for (c = Math.sqrt(c), k = j; k < j + 3; k++) nor.v.push(c ? f32((o[k] + 0) / c) : 0);
    }
  }

  // dup: copy and original vertex pairs; a copy takes its original's id and leaves the
  // per-vertex arrays.
  if (dup.length % 2) fail('dup: an odd number of entries');
  for (cp = meshFill(n, 0), j = 0; j < dup.length; j++)
    if (!((o = dup[j]) >= 0 && o < n) || (j % 2 ? o == dup[j - 1] : cp[o]++)) bad(' is out of range or repeated');
  for (j = 1; j < dup.length; j += 2) if (cp[(o = dup[j])]) bad(' is a copy and an original');
  for (c = 0, j = 0; j < n; j++) rm.push(cp[j] ? 0 : c++);
  for (j = 0; j < dup.length; j += 2) rm[dup[j]] = rm[dup[j + 1]];

  for (k = 0; k < meshVerts.length; k++) {
    x.push(rm[meshVerts[k]]);
    if (t) w.push(t[k]);
    if (meshNext[k] < k) {
      x.push(-1);
      if (t) w.push(-1);
    }
  }
  return {
    coordIndex: x,
    coord: keep(pts, 3),
    texCoord: tex && (t ? tex : keep(tex, 2)),
    texCoordIndex: w,
    color: attr(col),
    colorIndex: col ? col.i : [],
    normal: attr(nor),
    normalIndex: nor ? nor.i : []
  };
}
