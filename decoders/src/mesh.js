// CodedIndexedFaceSet, format versions 1 and 2 (docs/coded-format.md; the Rust decoder
// server/codec/src/mesh/mod.rs decode_mesh and server/scene/src/decode/meshes.rs are
// normative). f holds the PROTO's fields as plain values (float fields as the f32 values a
// browser holds, Coordinate/TextureCoordinate/Color/Normal nodes as flat arrays of their
// point/color/vector numbers, null for NULL; an absent property takes the PROTO default).
// Returns the fields of the plain IndexedFaceSet: coordIndex, coord, texCoord, texCoordIndex,
// color, colorIndex, normal, normalIndex (flat f32 values; null for an absent node).

// A Color or Normal with its index, checked against the decoded faces (attributes.rs). In
// version 2 a per-vertex index with one entry per face stands for all the face's corners.
function meshAttr(v, ix, pv, name, n, m, ver) {
  var nf = m.fs.length - 1, c = v && v.length / 3, e = [], j, k, p = 0;
  function bad(m) {
    fail(name + 'Index' + (m ? '[' + p + ']: ' + m : ': wrong number of entries'));
  }
  if (!v) return null;
  if (c % 1) fail(name + ': the number of values is not a multiple of 3');
  if (ver > 1 && pv && nf && ix.length == nf) {
    for (j = 0; j < nf; j++) {
      for (k = m.fs[j]; k < m.fs[j + 1]; k++) e.push(ix[j]);
      e.push(-1);
    }
    ix = e;
  }
  if (!ix.length) {
    if (c != (pv ? n : nf)) fail(name + ': has ' + c + ' values, expected ' + (pv ? n : nf));
  } else {
    if (ix.length != (pv ? m.fv.length + nf : nf)) bad();
    for (j = 0; j < nf; j++) {
      for (k = pv ? m.fs[j] : 0; k < (pv ? m.fs[j + 1] : 1); k++, p++)
        if (!(ix[p] >= 0 && ix[p] < c)) bad(ix[p] + ' is not an index into the ' + c + ' values');
      if (pv) {
        if (ix[p] != -1) bad('expected -1 at the end of face ' + j);
        p++;
      }
    }
  }
  return { v: v, i: ix, f: pv && !ix.length };
}

function decodeCodedIndexedFaceSet(f) {
  function g(k, d) {
    return f[k] === undefined ? d : f[k];
  }
  var ver = g('version', 1), ci = g('coordIndex', []), iso = g('iso', 0), pred = g('pred', 0),
    tc = g('texCoord', null), ti = g('texCoordIndex', []), nrm = g('nrm', 0), dup = g('dup', []),
    m, A, n, x, t, pts, tex = null, col, nor, cp, keep, rm, j, k, o, c, w, e;
  if (ver !== 1 && ver !== 2) fail('version: ' + ver + ' is not supported (only 1 and 2)');
  if (nrm && ver < 2) fail('nrm: normals on a grid need version 2');
  if (nrm < 0 || nrm > 1048576) fail('nrm: ' + nrm + ' is not a grid scale (1 to 2^20)');
  if (!g('coord', null)) fail('coord: a CodedIndexedFaceSet needs a Coordinate node');
  m = meshConnectivity(ci);
  if (iso < 0) fail('iso: ' + iso + ' is negative');
  n = m.n + iso;
  if (ti.length && !tc) fail('texCoordIndex: bits are given but there is no texCoord');
  if (pred !== 0 && pred !== 1) fail('pred: ' + pred + ' is not a known predictor (0 or 1)');
  if (ti.length || pred) A = meshCorners(m);
  pts = meshPoints(f.coord, g('pos', 0), n, 3, pred && meshParallelogram(m, A), 'coord.point');
  if (ti.length) {
    t = meshTexBits(m, A, ti);
    tex = meshPoints(tc, g('tex', 0), t.n, 2, null, 'texCoord.point');
  } else if (tc) tex = meshPoints(tc, g('tex', 0), n, 2, null, 'texCoord.point');
  col = meshAttr(g('color', null), g('colorIndex', []), g('colorPerVertex', true), 'color', n, m, ver);
  nor = meshAttr(g('normal', null), g('normalIndex', []), g('normalPerVertex', true), 'normal', n, m, ver);
  if (nor && nrm) {
    // Version 2: integer vectors on the grid of scale nrm, made unit length.
    for (x = [], j = 0; j < nor.v.length; j += 3) {
      for (w = 0, k = j; k < j + 3; k++) {
        e = nor.v[k] + 0;
        if (e % 1 || !(Math.abs(e) <= nrm + 1)) fail('normal.vector[' + j / 3 + ']: not an integer vector on the grid of scale ' + nrm);
        w += e * e;
      }
      w = Math.sqrt(w);
      for (k = j; k < j + 3; k++) x.push(w ? f32((nor.v[k] + 0) / w) : 0);
    }
    nor.v = x;
  }

  // dup: copy/original pairs; a copy becomes its original and leaves the per-vertex arrays.
  if (dup.length % 2) fail('dup: has an odd number of entries');
  for (cp = [], j = 0; j < n && dup.length; j++) cp.push(0);
  for (j = 0; j < dup.length; j++) {
    o = dup[j];
    if (!(o >= 0 && o < n)) fail('dup[' + j + ']: ' + o + ' is not a vertex id (there are ' + n + ')');
    if (j % 2 && o == dup[j - 1]) fail('dup[' + (j - 1) + ']: a vertex is listed as its own copy');
    if (!(j % 2)) {
      if (cp[o]) fail('dup[' + j + ']: vertex ' + o + ' is listed as a copy twice');
      cp[o] = 1;
    }
  }
  for (j = 1; j < dup.length; j += 2)
    if (cp[dup[j]]) fail('dup[' + j + ']: the original ' + dup[j] + ' is itself a copy');
  for (rm = [], c = 0, j = 0; j < cp.length; j++) rm.push(cp[j] ? -1 : c++);
  for (j = 0; j < dup.length; j += 2) rm[dup[j]] = rm[dup[j + 1]];
  // The values of the points that are not copies (D numbers a point).
  keep = function (a, D) {
    if (!dup.length) return a;
    for (var r = [], i = 0; i < a.length; i++) if (!cp[(i - (i % D)) / D]) r.push(a[i]);
    return r;
  };

  for (x = [], t = t ? t.t : null, w = [], j = 0; j + 1 < m.fs.length; j++) {
    for (k = m.fs[j]; k < m.fs[j + 1]; k++) {
      x.push(dup.length ? rm[m.fv[k]] : m.fv[k]);
      if (t) w.push(t[k]);
    }
    x.push(-1);
    if (t) w.push(-1);
  }
  function attr(a) {
    return a && (a.f ? keep(a.v, 3) : a.v);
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
