// CodedIndexedFaceSet, format versions 1, 2 and 3 (docs/coded-format.md; version 3 is unpacked
// into version 2 fields by mesh-data.js; the Rust decoder,
// server/codec/src/mesh/ decode_mesh, and server/scene/src/decode/meshes.rs are normative).
// f holds the PROTO's fields as plain values (float fields are read as the f32 nearest to each
// number), the Coordinate, TextureCoordinate, Color and Normal nodes as the flat numbers of
// their point, color or vector field (null for NULL); an absent property takes the PROTO
// default. Returns the fields of the plain IndexedFaceSet: coordIndex, coord, texCoord,
// texCoordIndex, color, colorIndex, normal, normalIndex (flat f32 values; null for an absent
// node). `order` (§7.1) puts the vertices back in the order of the coded IndexedFaceSet; the
// attributes that `plain` (§7.2) names are not read by the Script and must be absent (null) in
// f: they come back null. Throws Error(reason)
// for a malformed node.
//
// One function with its parts nested: X_ITE runs a Script inside `with (fields)`, where every
// name that is not declared in one of the Script's own functions is looked up at run time,
// through the fields first. Declared in here, the decoder's names (and Math's functions,
// copied below) are plain local variables, and its loops run as fast as anywhere else.
// An array of n copies of x (filled in order: keeps engines' arrays dense); mesh-data.js uses
// it too. Needs numbers.js.
function fill(n, x) {
  for (var a = []; n-- > 0; ) a.push(x);
  return a;
}

function decodeCodedIndexedFaceSet(f) {
  var od = f.order || [], pl = f.plain || [], ver = f.version === undefined ? 1 : f.version, j, k;
  if (ver !== 1 && ver !== 2 && ver !== meshTop) fail('version: ' + ver + ' is out of range');
  if (od.length && ver < 2) fail('order: needs version 2');
  if (f.data && ver < 3) fail('data: only in version 3');
  // plain: attribute fields passed through (each once, per vertex, with an order); the caller
  // gives them as absent (null).
  for (j = 0; j < pl.length; j++) {
    k = pl[j];
    if (!od.length || !/^(coord|texCoord|color|normal)$/.test(k) || pl.indexOf(k) < j || (k != 'coord' && (f[k + 'Index'] || []).length) || f[k + 'PerVertex'] === false) fail('plain: ' + k + ' is not allowed');
  }
  // A plain coord (§7.3): another node's points, which order maps the vertices into.
  var sc = pl.indexOf('coord') >= 0;
  f = meshUnpack(f);
  var M = Math, abs = M.abs, floor = M.floor, fround = M.fround, finite = isFinite,
    // The decoded mesh: nf faces, their corners in order. Corner c is at vertex fv[c]; its
    // half-edge runs to the vertex of the next corner nx[c] (below c at the last corner of a
    // face); pv[c] is the previous corner; vc[v] lists the corners at vertex v in increasing
    // order (vc.length is the number of vertices).
    fv = [], nx = [], pv = [], vc = [], nf = 0,
    iso = f.iso || 0, pred = f.pred || 0, tc = f.texCoord,
    ti = f.texCoordIndex || [], pos = step(fround(f.pos || 0), 'pos'), ts = step(fround(f.tex || 0), 'tex'), nrm = f.nrm || 0,
    dup = f.dup || [], rm = [], x = [], w = [], p = [], cp, n, t, pts, tex, col, nor, o, c, e;

  // The first corner at vertex a whose half-edge runs to b, or -1.
  function edge(a, b) {
    for (var c = vc[a], k = 0; k < c.length; k++) if (fv[nx[c[k]]] == b) return c[k];
    return -1;
  }

  // Face Fixer connectivity (docs/coded-format.md §4; facefixer_decode.rs). The label stream
  // (coordIndex) is read front to back: E starts a loop of two new vertices, R and L add one
  // vertex, F and H close a face or a hole at the gate, S joins the active loop with the one on
  // top of the stack, M splits the active loop. Loops are doubly linked lists of slots, at most
  // two per token: everything is bounded by the stream length.
  function connectivity(s) {
    var V = [], N = [], P = [], st = [], at = 0, g, len, c, n, x, y, q, w, k, d, o;
    function bad(m) {
      badAt('coordIndex', at, m);
    }
    // A new slot holding vertex v.
    function add(v) {
      N.push(-1);
      P.push(-1);
      return V.push(v) - 1;
    }
    function link(a, b) {
      N[a] = b;
      P[b] = a;
    }
    // A new vertex.
    function vert() {
      return vc.push([]) - 1;
    }
    if (!s.length) fail('coordIndex: empty');
    for (; at < s.length; at += c == -2 ? 4 : 1) {
      c = s[at];
      if (c == 2) {
        // E: a new loop of two vertices; the active loop goes onto the stack.
        if (at) st.push([g, len]);
        g = add(vert());
        link(g, add(vert()));
        link(g + 1, g);
        len = 2;
      } else if (!at) bad('not E');
      else if (c == 1 || c == -1) {
        // R or L: a new vertex after the gate's successor x, then a copy of x.
        x = N[g];
        q = add(vert());
        add(V[x]);
        link(q + 1, N[x]);
        link(x, q);
        link(q, q + 1);
        len += 2;
        g = c < 0 ? q : x;
      } else if (c > 2 || c < -2) {
        // F or H of n corners: the gate's successor, then the gate and n − 3 slots before it.
        n = c < 0 ? -c : c;
        if (len < n) bad('a loop too short');
        q = N[g];
        k = fv.push(0, V[q]) - 2;
        for (x = g, y = 2; y++ < n; x = P[x]) fv.push(V[x]);
        fv[k] = V[x];
        if (c < 0) fv.length = k;
        else
          for (nf++, y = k; y < k + n; y++) {
            // The face's corners; a face has no vertex twice.
            w = vc[fv[y]];
            if (w.length && w[w.length - 1] >= k) bad('a vertex twice');
            w.push(y);
            nx.push(y + 1 < k + n ? y + 1 : k);
            pv.push(y > k ? y - 1 : k + n - 1);
          }
        link(x, q);
        len -= n - 2;
        g = x;
      } else if (!c) {
        // S: join with the loop on top of the stack.
        y = st.pop();
        if (!y) bad('empty stack');
        x = N[g];
        q = N[y[0]];
        n = add(V[q]);
        k = add(V[x]);
        link(n, x);
        link(g, k);
        link(k, q);
        link(y[0], n);
        g = n;
        len += y[1] + 2;
      } else {
        // M d o k: split off the k slots after the gate as a loop with its gate o slots before
        // the end, inserted d places below the top of the stack.
        d = s[at + 1];
        o = s[at + 2];
        k = s[at + 3];
        if (!(d >= 0 && d <= st.length && k >= 2 && k <= len && o >= 0 && o < k)) bad('out of range');
        x = N[g];
        for (y = g, q = k; q--; ) y = N[y];
        q = P[y];
        n = add(V[x]);
        w = add(V[y]);
        link(g, n);
        link(n, y);
        link(w, x);
        link(q, w);
        while (o--) w = P[w];
        st.splice(st.length - d, 0, [w, k]);
        g = n;
        len += 2 - k;
      }
    }
    st.push([g, len]);
    for (k = 0; k < st.length; k++) if (st[k][1] != 2) fail('coordIndex: a loop left open');
    for (k = 0; k < vc.length; k++) if (!vc[k].length) fail('coordIndex: vertex ' + k + ' is in no face');
  }

  // A point array (docs/coded-format.md §6; mod.rs decode_points, quantize.rs, predict.rs):
  // a, the flat numbers (D a point, read as f32); st, the step field; n points. With step 0
  // the numbers are the raw values. Otherwise they are the integer residuals of points
  // 0 … N−2, then the raw anchor, point N−1 at grid coordinate 0; points are rebuilt from
  // N−2 down to 0 as q_i = prediction + r_i, and decode as fround(anchor + q·step) (step > 0) or,
  // on the decimal grid 10^-d (step −d), fround((rha(anchor·10^d) + q) / 10^d). pr(i, q) gives
  // the prediction of point i from the grid coordinates q of the points after it, or 0 for
  // delta (P_i = q_{i+1}).
  function points(a, st, n, D, pr, name) {
    var r = a.length - D, p = 1, out = [], q, i, j, v, e, x;
    function bad(m) {
      fail(name + ': ' + m);
    }
    if (a.length != n * D) bad(a.length / D + ' entries, expected ' + n);
    if (!st) return a.map(fround);
    for (q = fill(n * D, 0), i = st; i < 0; i++) p *= 10;
    for (i = n - 2; i >= 0; i--) {
      e = pr && pr(i, q);
      for (j = 0; j < D; j++) {
        x = fround(a[i * D + j]);
        if (x % 1 || !(abs(x) <= 16777216)) entry(a, i * D + j, name, 1);
        v = q[i * D + j] = (e ? e[j] : q[i * D + D + j]) + x;
        if (abs(v) > 1073741824) bad(v + ' is out of range');
      }
    }
    for (i = 0; i < n * D; i++) {
      e = fround(a[r + (i % D)]);
      out.push((v = fround(st > 0 ? e + q[i] * st : (rha(e * p) + q[i]) / p)));
      if (!finite(v)) bad(v + ' is not finite');
    }
    return out;
  }

  // Multi-parallelogram prediction, pred 1 (docs/coded-format.md §6.5; predict.rs, edges.rs).
  // A connected vertex i is predicted by the average of one candidate n1 + p1 − o per corner
  // at i (in increasing corner order) whose face is a triangle or a quad, where n1 and p1 are
  // the next and previous vertex of that face, o is the quad's fourth vertex or, for a
  // triangle, the third vertex of the first face with the half-edge p1 → n1, and n1, p1 and o
  // are known (ids above i). The average is floor((2Σ + k) / 2k); without a candidate, and for
  // isolated vertices: delta.
  function parallelogram(i, q) {
    var s = [0, 0, 0], k = 0, A = vc[i] || [], j, c, t, n1, p1, o, d;
    for (j = 0; j < A.length; j++) {
      c = A[j];
      t = nx[nx[c]];
      n1 = fv[nx[c]];
      p1 = fv[pv[c]];
      if ((pv[c] == t || pv[c] == nx[t]) && n1 > i && p1 > i) {
        o = pv[c] == t ? edge(p1, n1) : c;
        o = o < 0 ? -1 : fv[nx[nx[o]]];
        if (o > i) {
          for (d = 0; d < 3; d++) s[d] += q[n1 * 3 + d] + q[p1 * 3 + d] - q[o * 3 + d];
          k++;
        }
      }
    }
    for (d = 0; d < 3; d++) s[d] = floor((2 * s[d] + k) / (2 * k));
    return k && s;
  }

  // Texture indices from vertex and corner bits (docs/coded-format.md §5; rings.rs,
  // texmap.rs). For each vertex in order: its corner ring (counter-clockwise: corner c is
  // followed by the twin of the half-edge coming into c; it starts at the boundary if there is
  // one); then a vertex bit: 0 gives the whole ring one new texture index; 1 is followed by one
  // bit per ring corner, 1 for a new index (handed out from the first such corner on) and 0 for
  // the index of the previous corner of the ring. Returns the texture index of every corner,
  // and their number in .n.
  function texture(bits) {
    var t = 0, at = 0, ct = fill(fv.length, -1), mk = fill(vc.length, -1), v, k, c, d, e, r, b, g, i, A;
    function bit() {
      var b = bits[at++];
      if (b !== 0 && b !== 1) badAt('texCoordIndex', at - 1, b + ' is out of range');
      return b;
    }
    function twin(c) {
      return edge(fv[nx[c]], fv[c]);
    }
    for (v = 0; v < vc.length; v++) {
      A = vc[v];
      d = A.length;
      // No directed edge twice (rings need that).
      for (k = 0; k < d; mk[e] = v, k++) if (mk[(e = fv[nx[A[k]]])] == v) fail('coordIndex: vertex ' + v + ' is not manifold');
      // The ring: back to the boundary (or once round), then forwards.
      for (g = c = A[0], k = 0; k < d; k++) {
        e = twin(c);
        if (e < 0) {
          g = c;
          break;
        }
        if (nx[e] == g) break;
        c = nx[e];
      }
      for (r = [g]; (e = twin(pv[r[r.length - 1]])) >= 0 && e != g && r.length <= d; ) r.push(e);
      if (r.length != d) fail('coordIndex: vertex ' + v + ' is not manifold');
      // A smooth vertex reads as one crease at the ring's first corner.
      b = [1];
      if (bit()) for (b = [], k = 0; k < d; k++) b.push(bit());
      i = b.indexOf(1);
      if (i < 0) fail('texCoordIndex: vertex ' + v + ' has no 1');
      for (k = 0; k < d; k++, i = (i + 1) % d) ct[r[i]] = b[i] ? t++ : ct[r[(i + d - 1) % d]];
    }
    if (at != bits.length) fail('texCoordIndex: too many bits');
    ct.n = t;
    return ct;
  }

  // A Color or Normal (flat values v, index ix, …PerVertex per), checked against the decoded
  // faces and the n points (attributes.rs). Without an index there is a value per point or
  // per face; with one, an entry per face or per corner with -1 after each face. In version 2
  // a per-vertex index with one entry per face stands for all the face's corners, and normals
  // may be on a grid of scale g (nrm).
  function attribute(v, ix, per, name, g) {
    var nc = fv.length, c = v && v.length / 3, e = [], j, k;
    function bad(m) {
      badAt(name + 'Index', j, ix[j] + m);
    }
    if (!v) return null;
    v = v.map(fround);
    if (c % 1) fail(name + ': ' + v.length + ' numbers');
    if (ver > 1 && per && ix.length == nf) {
      for (j = k = 0; k < nc; k++) if ((e.push(ix[j]), nx[k] < k)) e.push(-1), j++;
      ix = e;
    }
    k = ix.length;
    e = k ? nf + (per && nc) : per ? n : nf;
    if ((k || c) != e) fail(name + (k ? 'Index: ' : ': ') + (k || c) + ' entries, expected ' + e);
    // Entry j for corner (or face) k, and per corner the -1 after each face.
    for (j = k = 0; j < ix.length; k++, j++) {
      if (!(ix[j] >= 0 && ix[j] < c)) bad(' is out of range');
      if (per && nx[k] < k && ix[++j] != -1) bad(', expected -1');
    }
    if (g)
      // Version 2 normals: integer vectors on the grid of scale g, made unit length.
      for (e = v, v = [], j = 0; j < e.length; j += 3) {
        for (c = 0, k = j; k < j + 3; k++) {
          if (e[k] % 1 || !(abs(e[k]) <= g + 1)) badAt('normal.vector', j / 3, 'out of range');
          c += e[k] * e[k];
        }
        for (c = M.sqrt(c), k = j; k < j + 3; k++) v.push(c ? fround((e[k] + 0) / c) : 0);
      }
    return { v: per && !ix.length ? keep(v, 3) : v, i: ix };
  }
  // The values of the vertices that are not copies (D numbers each), each at its new id.
  function keep(a, D) {
    if (sc) fail('plain coord: per-vertex values must be plain');
    for (var b = fill(a.length - dup.length / 2 * D, 0), i = 0, v; i < a.length; i++) if (!cp[(v = (i - (i % D)) / D)]) b[rm[v] * D + (i % D)] = a[i];
    return b;
  }
  function bad(m, n) {
    badAt(n || 'dup', j, o + m);
  }

  if (nrm && ver < 2) fail('nrm: needs version 2');
  if (!(nrm >= 0 && nrm <= 1048576)) fail('nrm: ' + nrm + ' is out of range');
  if (!f.coord) fail('coord: NULL');
  if (iso < 0) fail('iso: negative');
  if (pred !== 0 && pred !== 1) fail('pred: ' + pred + ' is out of range');
  if (ti.length && !tc) fail('texCoord: NULL');
  connectivity(f.coordIndex || []);
  n = vc.length + iso;
  pts = sc ? 0 : points(f.coord, pos, n, 3, pred && parallelogram, 'coord.point');
  if (ti.length) t = texture(ti);
  tex = tc ? points(tc, ts, t ? t.n : n, 2, 0, 'texCoord.point') : null;
  // dup: copy and original vertex pairs; a copy takes its original's id and leaves the
  // per-vertex arrays.
  if (dup.length % 2) fail('dup: odd length');
  for (cp = fill(n, 0), j = 0; j < dup.length; j++)
    if (!((o = dup[j]) >= 0 && o < n) || (j % 2 ? o == dup[j - 1] : cp[o]++)) bad(' is out of range or repeated');
  for (j = 1; j < dup.length; j += 2) if (cp[(o = dup[j])]) bad(' is out of range or repeated');
  for (c = 0, j = 0; j < n; j++) rm.push(cp[j] ? 0 : c++);
  for (j = 0; j < dup.length; j += 2) rm[dup[j]] = rm[dup[j + 1]];
  // order: vertex i (of the c left) goes to position p[i], a permutation given by its gaps;
  // keep() puts the per-vertex values there.
  if (od.length) {
    if (od.length != c) fail('order: ' + od.length + ' entries, expected ' + c);
    for (k = sc ? f.coord.length / 3 : c, e = fill(k, 0), o = -1, j = 0; j < c; j++) {
      o += 1 + od[j];
      if (!(o >= 0 && o < k) || e[o]++) bad(' is out of range or repeated', 'order');
      p.push(o);
    }
    for (j = 0; j < n; j++) rm[j] = p[rm[j]];
  }

  col = attribute(f.color, f.colorIndex || [], f.colorPerVertex !== false, 'color', 0);
  nor = attribute(f.normal, f.normalIndex || [], f.normalPerVertex !== false, 'normal', nrm);

  for (k = 0; k < fv.length; k++) {
    x.push(rm[fv[k]]);
    if (t) w.push(t[k]);
    if (nx[k] < k) {
      x.push(-1);
      if (t) w.push(-1);
    }
  }
  return {
    coordIndex: x,
    coord: sc ? null : keep(pts, 3),
    texCoord: tex && (t ? tex : keep(tex, 2)),
    texCoordIndex: w,
    color: col && col.v,
    colorIndex: col ? col.i : f.colorIndex || [],
    normal: nor && nor.v,
    normalIndex: nor ? nor.i : f.normalIndex || []
  };
}
