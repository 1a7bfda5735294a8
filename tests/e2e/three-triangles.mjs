// Loads a VRML97 file with three.js's VRMLLoader and prints one JSON line: whether it parsed
// and how many triangles its meshes have (VRMLLoader triangulates polygons itself).
import { readFileSync } from 'node:fs';
import { VRMLLoader } from 'three/examples/jsm/loaders/VRMLLoader.js';

const path = process.argv[2];
const text = readFileSync(path, 'latin1');
const quiet = console.error;
console.error = () => {}; // the loader prints parser internals on failure
try {
  const scene = new VRMLLoader().parse(text, '');
  let triangles = 0;
  scene.traverse((o) => {
    if (o.isMesh && o.geometry) {
      const g = o.geometry;
      triangles += (g.index ? g.index.count : g.attributes.position.count) / 3;
    }
  });
  console.log(JSON.stringify({ ok: true, triangles }));
} catch (e) {
  console.log(JSON.stringify({ ok: false, error: String(e && e.message ? e.message : e).slice(0, 300) }));
} finally {
  console.error = quiet;
}
