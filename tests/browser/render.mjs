#!/usr/bin/env node
// Renders scenes in X_ITE and saves the frames:
//   node tests/browser/render.mjs [--times 0.25,1,1.75] [--start TIMESENSOR,...] [--fit] [--out DIR] SCENE.wrl...
// Writes DIR/<scene>-t<time>.png and prints one JSON line per scene (console messages, load
// time, viewpoint). Default times: 0.25; default DIR: target/browser-artifacts/render.

import fs from "node:fs";
import path from "node:path";
import { startServer } from "./lib/server.mjs";
import { launch, renderScene } from "./lib/render.mjs";

const args = process.argv.slice(2);
let times = [0.25];
let out = path.resolve(import.meta.dirname, "../../target/browser-artifacts/render");
const files = [];
let start = [];
let fit = false;
for (let i = 0; i < args.length; i++) {
  if (args[i] === "--times") times = args[++i].split(",").map(Number);
  else if (args[i] === "--out") out = path.resolve(args[++i]);
  else if (args[i] === "--start") start = args[++i].split(",");
  else if (args[i] === "--fit") fit = true;
  else files.push(args[i]);
}
fs.mkdirSync(out, { recursive: true });
const server = await startServer();
const { browser, close } = await launch();
try {
  for (const file of files) {
    const r = await renderScene(browser, server, server.fileURL(path.resolve(file)), times, { start, camera: fit ? "fit" : null });
    const base = path.basename(file).replace(/\.[^.]*$/, "");
    r.frames.forEach((png, i) => fs.writeFileSync(path.join(out, `${base}-t${times[i]}.png`), png));
    const missing = [...new Set(server.log.filter((l) => l.status !== 200).map((l) => l.path))];
    server.log.length = 0;
    console.log(JSON.stringify({ file, loadMs: r.loadMs, viewpoint: r.viewpoint, camera: r.camera, error: r.error, missing, console: r.console }));
  }
} finally {
  await close();
  await server.close();
}
