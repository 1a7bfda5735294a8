// Face Fixer connectivity of a CodedIndexedFaceSet (docs/coded-format.md §4; the Rust
// decoder server/codec/src/mesh/facefixer_decode.rs is normative). The stored label stream
// (field coordIndex) is read front to back: E starts a loop of two new vertices, R and L add
// one vertex, F and H close a face or a hole at the gate, S joins the active loop with the one
// on top of the stack, M splits the active loop. Loops are doubly linked lists of slots, at
// most two per token: everything is bounded by the stream length.

// The decoded mesh, shared by the mesh-*.js parts: meshFaceCount faces, their corners in
// order; corner c is at vertex meshVerts[c], its half-edge runs to the vertex of the next
// corner meshNext[c] (which is below c at the last corner of a face); meshPrev[c] is the
// previous corner; meshAt[v] lists the corners at vertex v in increasing order (its length is
// the number of vertices).
var meshFaceCount, meshVerts, meshNext, meshPrev, meshAt;

// Throws the error of a malformed coded node.
function fail(m) {
  throw Error(m);
}

// An array of n copies of x (filled in order: keeps engines' arrays dense).
function meshFill(n, x) {
  for (var a = []; n-- > 0; ) a.push(x);
  return a;
}

function meshConnectivity(s) {
  var V = [], N = [], P = [], st = [], at = 0, g, len, c, n, x, y, q, w, k, d, o;
  function bad(m) {
    fail('coordIndex[' + at + ']: ' + m);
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
    return meshAt.push([]) - 1;
  }
  meshFaceCount = 0;
  meshVerts = [];
  meshNext = [];
  meshPrev = [];
  meshAt = [];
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
    } else if (!at) bad('not E (2)');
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
      if (len < n) bad(n + ' corners in a loop of ' + len);
      q = N[g];
      k = meshVerts.push(0, V[q]) - 2;
      for (x = g, y = 2; y++ < n; x = P[x]) meshVerts.push(V[x]);
      meshVerts[k] = V[x];
      if (c < 0) meshVerts.length = k;
      else
        for (meshFaceCount++, y = k; y < k + n; y++) {
          // The face's corners; a face has no vertex twice.
          w = meshAt[meshVerts[y]];
          if (w[w.length - 1] >= k) bad('a face with a vertex twice');
          w.push(y);
          meshNext.push(y + 1 < k + n ? y + 1 : k);
          meshPrev.push(y > k ? y - 1 : k + n - 1);
        }
      link(x, q);
      len -= n - 2;
      g = x;
    } else if (!c) {
      // S: join with the loop on top of the stack.
      y = st.pop();
      if (!y) bad('S with an empty stack');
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
      if (!(d >= 0 && d <= st.length && k >= 2 && k <= len && o >= 0 && o < k)) bad('M label out of range');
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
  for (k = 0; k < st.length; k++) if (st[k][1] != 2) fail('coordIndex: ends with a loop of ' + st[k][1]);
  // Every vertex is in a face.
  for (k = 0; k < meshAt.length; k++) if (!meshAt[k].length) fail('coordIndex: decoded vertex ' + k + ' is in no face');
}

// The first corner at vertex a whose half-edge runs to b, or -1.
function meshEdge(a, b) {
  for (var c = meshAt[a], k = 0; k < c.length; k++) if (meshVerts[meshNext[c[k]]] == b) return c[k];
  return -1;
}
