// CodedIndexedFaceSet, format versions 1 and 2 (docs/coded-format.md; the Rust decoder,
// server/codec/src/mesh/mod.rs decode_mesh, and server/scene/src/decode/meshes.rs are
// normative). f holds the PROTO's fields as plain values: float fields as the f32 values a
// browser holds, the Coordinate, TextureCoordinate, Color and Normal nodes as the flat
// numbers of their point, color or vector field (null for NULL); an absent property takes
// the PROTO default. Returns the fields of the plain IndexedFaceSet: coordIndex, coord,
// texCoord, texCoordIndex, color, colorIndex, normal, normalIndex (flat f32 values; null for
// an absent node).

// A Color or Normal (flat values v, index ix, …PerVertex pv), checked against the decoded
// faces (attributes.rs) and the n points. In version 2 a per-vertex index with one entry per
// face stands for all the face's corners.
function meshAttr(v, ix, pv, name, n, ver) {
  var nf = meshFaces.length - 1, c = v && v.length / 3, e = [], j, k, p = 0;
  function bad(m) {
    fail(name + 'Index[' + p + ']: ' + m);
  }
  if (!v) return v;
  if (c % 1) fail(name + ': ' + v.length + ' numbers, not a multiple of 3');
  if (ver > 1 && pv && ix.length == nf) {
    for (j = 1; j <= nf; j++) {
      for (k = meshFaces[j - 1]; k < meshFaces[j]; k++) e.push(ix[j - 1]);
      e.push(-1);
    }
    ix = e;
  }
  if (!ix.length) {
    if (c != (pv ? n : nf)) fail(name + ': ' + c + ' values, expected ' + (pv ? n : nf));
  } else {
    if (ix.length != (pv ? meshVerts.length + nf : nf)) fail(name + 'Index: ' + ix.length + ' entries, expected ' + (pv ? meshVerts.length + nf : nf));
    for (j = 1; j <= nf; j++) {
      for (k = pv ? meshFaces[j - 1] : j - 1; k < (pv ? meshFaces[j] : j); k++, p++)
        if (!(ix[p] >= 0 && ix[p] < c)) bad(ix[p] + ' is not an index into the ' + c + ' values');
      if (pv && ix[p++] != -1) bad('expected -1 after face ' + (j - 1));
    }
  }
  return { v: v, i: ix, f: pv && !ix.length };
}

function decodeCodedIndexedFaceSet(f) {
  function g(k, d) {
    return f[k] === undefined ? d : f[k];
  }
  var ver = g('version', 1), iso = g('iso', 0), pred = g('pred', 0), tc = g('texCoord', null),
    ti = g('texCoordIndex', []), nrm = g('nrm', 0), dup = g('dup', []), cp = [], rm = [], x = [], w = [],
    n, t, pts, tex, col, nor, j, k, o, c, e;
  function bad(m) {
    fail('dup[' + j + ']: ' + m);
  }
  // The values of the points that are not copies (D numbers a point).
  function keep(a, D) {
    for (var r = [], i = 0; dup.length && i < a.length; i++) if (!cp[(i - (i % D)) / D]) r.push(a[i]);
    return dup.length ? r : a;
  }
  function attr(a) {
    return a && (a.f ? keep(a.v, 3) : a.v);
  }
  if (ver !== 1 && ver !== 2) fail('version: ' + ver + ' is not 1 or 2');
  if (nrm && ver < 2) fail('nrm: normals on a grid need version 2');
  if (!(nrm >= 0 && nrm <= 1048576)) fail('nrm: ' + nrm + ' is not 0 to 2^20');
  if (!g('coord', null)) fail('coord: a Coordinate node is needed');
  if (iso < 0) fail('iso: ' + iso + ' is negative');
  if (pred !== 0 && pred !== 1) fail('pred: ' + pred + ' is not 0 or 1');
  if (ti.length && !tc) fail('texCoordIndex: bits but no texCoord');
  meshConnectivity(g('coordIndex', []));
  n = meshCount + iso;
  if (ti.length || pred) meshCorners();
  pts = meshPoints(f.coord, g('pos', 0), n, 3, pred && meshParallelogram, 'coord.point');
  if (ti.length) t = meshTexture(ti);
  tex = tc && meshPoints(tc, g('tex', 0), t ? t.n : n, 2, null, 'texCoord.point');
  col = meshAttr(g('color', null), g('colorIndex', []), g('colorPerVertex', true), 'color', n, ver);
  nor = meshAttr(g('normal', null), g('normalIndex', []), g('normalPerVertex', true), 'normal', n, ver);
  if (nor && nrm) {
    // Version 2: integer vectors on the grid of scale nrm, made unit length.
    for (o = nor.v, nor.v = [], j = 0; j < o.length; j += 3) {
      for (c = 0, k = j; k < j + 3; k++) {
        e = o[k];
        if (e % 1 || !(Math.abs(e) <= nrm + 1)) fail('normal.vector[' + j / 3 + ']: not an integer vector of the grid of scale ' + nrm);
        c += e * e;
      }
      for (c = Math.sqrt(c), k = j; k < j + 3; k++) nor.v.push(c ? f32((o[k] + 0) / c) : 0);
    }
  }

  // dup: copy and original vertex pairs; a copy takes its original's id and leaves the
  // per-vertex arrays.
  if (dup.length % 2) fail('dup: an odd number of entries');
  if (dup.length) cp = meshFill(n, 0);
  for (j = 0; j < dup.length; j++) {
    o = dup[j];
    if (!(o >= 0 && o < n)) bad(o + ' is not a vertex id (there are ' + n + ')');
    if (j % 2 && o == dup[j - 1]) bad('a vertex is its own copy');
    if (!(j % 2) && cp[o]++) bad('vertex ' + o + ' is a copy twice');
  }
  for (j = 1; j < dup.length; j += 2) if (cp[dup[j]]) bad('the original ' + dup[j] + ' is a copy');
  for (c = 0, j = 0; j < cp.length; j++) rm.push(cp[j] ? 0 : c++);
  for (j = 0; j < dup.length; j += 2) rm[dup[j]] = rm[dup[j + 1]];

  for (j = 1; j < meshFaces.length; j++) {
    for (k = meshFaces[j - 1]; k < meshFaces[j]; k++) {
      x.push(dup.length ? rm[meshVerts[k]] : meshVerts[k]);
      if (t) w.push(t[k]);
    }
    x.push(-1);
    if (t) w.push(-1);
  }
  return {
    coordIndex: x,
    coord: keep(pts, 3),
    texCoord: tex && (t ? tex : keep(tex, 2)),
    texCoordIndex: w,
    color: attr(col),
    colorIndex: col ? col.i : g('colorIndex', []),
    normal: attr(nor),
    normalIndex: nor ? nor.i : g('normalIndex', [])
  };
}
