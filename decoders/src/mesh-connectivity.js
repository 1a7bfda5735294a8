// Face Fixer connectivity of a CodedIndexedFaceSet (docs/coded-format.md §4; the Rust
// decoder server/codec/src/mesh/facefixer_decode.rs is normative). The stored label stream
// (field coordIndex) is read front to back: E starts a loop of two new vertices, R and L add
// one vertex, F and H close a face or hole at the gate, S joins the active loop with the one
// on top of the stack, M splits the active loop. Loops are doubly linked lists of slots; at
// most two slots per token, so everything is bounded by the stream length.
//
// Returns {n: vertex count, fs: face starts (faces + 1 entries), fv: face vertices}.

// Throws the error of a malformed coded node.
function fail(m) {
  throw Error(m);
}

function meshConnectivity(s) {
  var V = [], N = [], P = [], fs = [0], fv = [], st = [], nv = 0, a = null, at = 0,
    c, n, x, y, q, k, m, d, o;
  function bad(m) {
    fail('coordIndex[' + at + ']: ' + m);
  }
  // A new slot holding vertex v.
  function add(v) {
    V.push(v);
    N.push(-1);
    P.push(-1);
    return V.length - 1;
  }
  function link(a, b) {
    N[a] = b;
    P[b] = a;
  }
  if (!s.length) fail('coordIndex: the label stream is empty');
  for (; at < s.length; at += c == -2 ? 4 : 1) {
    c = s[at];
    if (c == -2) {
      if (at + 4 > s.length) bad('the stream ends inside an M label');
      d = s[at + 1];
      o = s[at + 2];
      k = s[at + 3];
      if (d < 0 || o < 0 || k < 0) bad('negative M parameter');
    }
    if (c == 2) {
      // E: a new loop of two vertices.
      if (a) st.push(a);
      x = add(nv);
      y = add(nv + 1);
      link(x, y);
      link(y, x);
      nv += 2;
      a = { g: x, n: 2 };
      continue;
    }
    if (!at) bad('the stream must start with E (2)');
    if (!a) bad('label with no active loop');
    if (c == 1 || c == -1) {
      // R or L: a new vertex after the gate's successor.
      x = N[a.g];
      y = N[x];
      q = add(nv++);
      add(V[x]);
      link(x, q);
      link(q, q + 1);
      link(q + 1, y);
      a.n += 2;
      a.g = c == 1 ? x : q;
    } else if (c > 2 || c < -2) {
      // F or H of n corners: the gate, n - 3 slots before it, and the gate's successor.
      n = c < 0 ? -c : c;
      if (a.n < n) bad('face of size ' + n + ' but the active loop has ' + a.n + ' slots');
      q = N[a.g];
      k = fv.length;
      fv.push(0, V[q]);
      for (x = a.g, m = 2; m < n; m++) {
        fv.push(V[x]);
        x = P[x];
      }
      fv[k] = V[x];
      if (c < 0) fv.length = k;
      else fs.push(fv.length);
      link(x, q);
      a.n -= n - 2;
      a.g = x;
    } else if (!c) {
      // S: join with the loop on top of the stack.
      y = st.pop();
      if (!y) bad('S label with an empty stack');
      x = N[a.g];
      q = N[y.g];
      m = add(V[q]);
      k = add(V[x]);
      link(m, x);
      link(a.g, k);
      link(k, q);
      link(y.g, m);
      a = { g: m, n: a.n + y.n + 2 };
    } else {
      // M d o k: split off a loop of k slots and insert it d places below the stack's top.
      if (d > st.length) bad('M depth ' + d + ' exceeds the stack size ' + st.length);
      if (k < 2 || k > a.n) bad('M length ' + k + ' is not in [2, ' + a.n + ']');
      if (o >= k) bad('M offset ' + o + ' is not below its length ' + k);
      x = N[a.g];
      for (y = a.g, m = 0; m < k; m++) y = N[y];
      q = P[y];
      m = add(V[x]);
      n = add(V[y]);
      link(a.g, m);
      link(m, y);
      link(n, x);
      link(q, n);
      for (; o > 0; o--) n = P[n];
      st.splice(st.length - d, 0, { g: n, n: k });
      a = { g: m, n: a.n - k + 2 };
    }
  }
  st.push(a);
  for (k = 0; k < st.length; k++)
    if (st[k].n != 2) fail('coordIndex: the stream ends with a loop of ' + st[k].n + ' slots');
  // Every vertex is used by a face, and no face uses a vertex twice.
  for (x = [], k = 0; k < nv; k++) x.push(-1);
  for (k = 0; k + 1 < fs.length; k++)
    for (m = fs[k]; m < fs[k + 1]; m++) {
      if (x[fv[m]] == k) fail('coordIndex: decoded face ' + k + ' uses vertex ' + fv[m] + ' twice');
      x[fv[m]] = k;
    }
  k = x.indexOf(-1);
  if (k >= 0) fail('coordIndex: decoded vertex ' + k + ' is used by no face');
  return { n: nv, fs: fs, fv: fv };
}
