#!/usr/bin/env node
// The end-to-end comparison that server/cli/tests/browser_xite.rs drives:
//   node tests/browser/run.mjs SPEC.json > REPORT.json
// SPEC: { "out": DIR, "scenes": [ { "name", "times": [s...], "start": [TimeSensor DEF names],
//   "fit": bool, "renders": [ { "label", "file" } ], "comparisons": [ { "a", "b", "threshold" } ] } ] }
// Every render of a scene is a fresh page of one headless Chromium, loaded from a static server on
// 127.0.0.1 and rendered at the scene's times with the controlled clock (page.html). With "fit"
// (scenes without a Viewpoint) the first render points the viewpoint at the whole scene and the
// others take that camera. Frames go to DIR/<scene>/<label>-t<time>.png; each comparison writes
// DIR/<scene>/<a>~<b>-t<time>.png (a | b | diff: grey = same, yellow = within the threshold,
// red = beyond it). The report (stdout) has every render's console, load time and missing files
// and every comparison's pixel counts; the caller asserts.

import fs from "node:fs";
import path from "node:path";
import { startServer } from "./lib/server.mjs";
import { launch, renderScene } from "./lib/render.mjs";
import { compare, sideBySide } from "./lib/compare.mjs";

const spec = JSON.parse(fs.readFileSync(process.argv[2], "utf8"));
const out = path.resolve(spec.out);
const server = await startServer({ fakeTextures: spec.fakeTextures ?? true });
const { browser, close } = await launch();
const report = { scenes: [] };
try {
  for (const scene of spec.scenes) {
    const dir = path.join(out, scene.name);
    fs.mkdirSync(dir, { recursive: true });
    const rs = { name: scene.name, times: scene.times, renders: {}, comparisons: [] };
    const frames = {};
    let camera = scene.fit ? "fit" : null;
    for (const r of scene.renders) {
      const t0 = Date.now();
      server.log.length = 0;
      const res = await renderScene(browser, server, server.fileURL(path.resolve(r.file)), scene.times, { start: scene.start ?? [], camera });
      if (scene.fit && camera === "fit" && res.camera) camera = res.camera;
      frames[r.label] = res.frames;
      res.frames.forEach((png, i) => fs.writeFileSync(path.join(dir, `${r.label}-t${scene.times[i]}.png`), png));
      rs.renders[r.label] = {
        file: r.file,
        error: res.error,
        frames: res.frames.length,
        loadMs: res.loadMs,
        wallMs: Date.now() - t0,
        camera: res.camera,
        viewpoint: res.viewpoint,
        missing: [...new Set(server.log.filter((l) => l.status !== 200).map((l) => l.path.replace(/^\/m\/[^/]+\//, "")))],
        console: res.console,
      };
      process.stderr.write(`${scene.name} ${r.label}: ${res.error ? "ERROR " + res.error.split("\n")[0] : `${res.frames.length} frames`} (${Date.now() - t0} ms)\n`);
    }
    for (const c of scene.comparisons) {
      const fa = frames[c.a] ?? [];
      const fb = frames[c.b] ?? [];
      const cr = { a: c.a, b: c.b, threshold: c.threshold, frames: [] };
      for (let i = 0; i < scene.times.length; i++) {
        if (!fa[i] || !fb[i]) {
          cr.frames.push({ t: scene.times[i], error: "frame missing" });
          continue;
        }
        const { diffPng, ...stats } = compare(fa[i], fb[i], c.threshold);
        const name = `${c.a}~${c.b}-t${scene.times[i]}.png`;
        fs.writeFileSync(path.join(dir, name), sideBySide([fa[i], fb[i], diffPng]));
        cr.frames.push({ t: scene.times[i], image: path.join(dir, name), ...stats });
      }
      rs.comparisons.push(cr);
    }
    report.scenes.push(rs);
  }
} finally {
  await close();
  await server.close();
}
process.stdout.write(JSON.stringify(report, null, 1) + "\n");
