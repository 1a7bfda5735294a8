// Corners of the decoded faces (docs/coded-format.md §6, rings.rs, edges.rs): the next and
// previous corner of each corner in its face, and the corners at each vertex in increasing
// order. A corner's half-edge runs from its vertex to the next corner's vertex.
var meshNext, meshPrev, meshAt;

function meshCorners() {
  var j, k, b, e;
  meshNext = [];
  meshPrev = [];
  meshAt = [];
  for (j = 0; j < meshCount; j++) meshAt.push([]);
  for (j = 1; j < meshFaces.length; j++)
    for (b = meshFaces[j - 1], e = meshFaces[j], k = b; k < e; k++) {
      meshNext.push(k + 1 < e ? k + 1 : b);
      meshPrev.push(k > b ? k - 1 : e - 1);
      meshAt[meshVerts[k]].push(k);
    }
}

// The first corner at vertex a whose half-edge runs to b, or -1.
function meshEdge(a, b) {
  for (var c = meshAt[a], k = 0; k < c.length; k++) if (meshVerts[meshNext[c[k]]] == b) return c[k];
  return -1;
}
