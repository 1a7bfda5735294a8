// Face Fixer connectivity of a CodedIndexedFaceSet (docs/coded-format.md §4; the Rust
// decoder server/codec/src/mesh/facefixer_decode.rs is normative). The stored label stream
// (field coordIndex) is read front to back: E starts a loop of two new vertices, R and L add
// one vertex, F and H close a face or a hole at the gate, S joins the active loop with the one
// on top of the stack, M splits the active loop. Loops are doubly linked lists of slots, at
// most two per token: everything is bounded by the stream length.

// The decoded mesh, shared by the mesh-*.js parts: the number of vertices, and the faces:
// face j has the vertices meshVerts[meshFaces[j]] … meshVerts[meshFaces[j + 1] - 1]; a
// corner is an index into meshVerts.
var meshCount, meshFaces, meshVerts;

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
  var V = [], N = [], P = [], st = [], nv = 0, g, len, at = 0, c, n, x, y, q, w, k, d, o;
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
  meshFaces = [0];
  meshVerts = [];
  if (!s.length) fail('coordIndex: empty');
  for (; at < s.length; at += c == -2 ? 4 : 1) {
    c = s[at];
    d = s[at + 1];
    o = s[at + 2];
    k = s[at + 3];
    if (c == 2) {
      // E: a new loop of two vertices; the active loop goes onto the stack.
      if (at) st.push([g, len]);
      g = add(nv);
      link(g, add(nv + 1));
      link(g + 1, g);
      nv += 2;
      len = 2;
    } else if (!at) bad('the stream must start with E (2)');
    else if (c == 1 || c == -1) {
      // R or L: a new vertex after the gate's successor x, then a copy of x.
      x = N[g];
      q = add(nv++);
      add(V[x]);
      link(q + 1, N[x]);
      link(x, q);
      link(q, q + 1);
      len += 2;
      if (c < 0) g = q;
      else g = x;
    } else if (c > 2 || c < -2) {
      // F or H of n corners: the gate's successor, then the gate and n − 3 slots before it.
      n = c < 0 ? -c : c;
      if (len < n) bad('a face of ' + n + ' corners in a loop of ' + len);
      q = N[g];
      k = meshVerts.length;
      meshVerts.push(0, V[q]);
      for (x = g, y = 2; y < n; y++) {
        meshVerts.push(V[x]);
        x = P[x];
      }
      meshVerts[k] = V[x];
      if (c < 0) meshVerts.length = k;
      else meshFaces.push(meshVerts.length);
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
      if (!(d >= 0 && d <= st.length && k >= 2 && k <= len && o >= 0 && o < k)) bad('M label (-2 depth offset length) out of range');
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
  for (k = 0; k < st.length; k++) if (st[k][1] != 2) fail('coordIndex: the stream ends with a loop of ' + st[k][1] + ' slots');
  // Every vertex is in a face, and no face has a vertex twice.
  for (x = meshFill(nv, -1), k = 1; k < meshFaces.length; k++)
    for (y = meshFaces[k - 1]; y < meshFaces[k]; y++) {
      if (x[meshVerts[y]] == k) fail('coordIndex: decoded face ' + (k - 1) + ' has a vertex twice');
      x[meshVerts[y]] = k;
    }
  if (x.indexOf(-1) >= 0) fail('coordIndex: decoded vertex ' + x.indexOf(-1) + ' is in no face');
  meshCount = nv;
}
