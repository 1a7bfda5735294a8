#!/usr/bin/env node
// Benchmark (not a test): plain against coded scenes in X_ITE, side by side.
//   node tests/browser/bench.mjs [--runs N] [--wrlc PATH] [--encode-args "ARGS"] [--json] SCENE.wrl...
// For each scene: `wrlc encode` (default options, decoders embedded) into a temporary folder,
// then N runs (default 5), alternating plain and coded, each in a fresh page of one headless
// Chromium: the load time to the first frame (X_ITE's loadURL until the first frame after it,
// real clock) and, for the coded scene, the decode time (the sum of every Script's initialize(),
// timed around X_ITE's own call). Prints the gzip -9 sizes and the medians (and the ranges) as
// a Markdown table. docs/browser.md has the figures and the command lines.

import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import zlib from "node:zlib";
import { execFileSync } from "node:child_process";
import { startServer } from "./lib/server.mjs";
import { launch, renderScene } from "./lib/render.mjs";

const args = process.argv.slice(2);
let runs = 5;
let wrlc = path.resolve(import.meta.dirname, "../../target/release/wrlc");
let encodeArgs = [];
let asJson = false;
const files = [];
for (let i = 0; i < args.length; i++) {
  if (args[i] === "--runs") runs = Number(args[++i]);
  else if (args[i] === "--wrlc") wrlc = path.resolve(args[++i]);
  else if (args[i] === "--encode-args") encodeArgs = args[++i].split(/\s+/).filter(Boolean);
  else if (args[i] === "--json") asJson = true;
  else files.push(path.resolve(args[i]));
}
if (!files.length) {
  console.error("usage: node tests/browser/bench.mjs [--runs N] [--wrlc PATH] [--encode-args ARGS] [--json] SCENE.wrl...");
  process.exit(2);
}

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};
const gunzipMaybe = (b) => (b[0] === 0x1f && b[1] === 0x8b ? zlib.gunzipSync(b) : b);
const gz = (b) => zlib.gzipSync(b, { level: 9 }).length;

const work = fs.mkdtempSync(path.join(os.tmpdir(), "wrlc-bench-"));
const server = await startServer({ fakeTextures: false });
const { browser, close } = await launch();
const results = [];
try {
  for (const file of files) {
    const plainText = gunzipMaybe(fs.readFileSync(file));
    const plain = path.join(work, path.basename(file).replace(/(\.gz)?$/, ""));
    fs.writeFileSync(plain, plainText);
    const coded = plain.replace(/(\.[^.]*)?$/, ".coded.wrl");
    const t0 = Date.now();
    execFileSync(wrlc, ["encode", ...encodeArgs, plain, "-o", coded], { stdio: ["ignore", "ignore", "inherit"] });
    const encodeMs = Date.now() - t0;
    const codedText = fs.readFileSync(coded);
    const r = {
      scene: path.basename(file),
      plainBytes: plainText.length,
      codedBytes: codedText.length,
      plainGzip: gz(plainText),
      codedGzip: gz(codedText),
      encodeMs,
      plainLoad: [],
      codedLoad: [],
      codedDecode: [],
      scripts: 0,
      errors: [],
    };
    for (let k = 0; k < runs; k++) {
      for (const [which, f] of [["plain", plain], ["coded", coded]]) {
        const res = await renderScene(browser, server, server.fileURL(f), [0.25], { timeScripts: which === "coded", timeoutMs: 600000 });
        if (res.error) r.errors.push(`${which}: ${res.error.split("\n")[0]}`);
        const bad = res.console.filter((m) => /Coded(IndexedFaceSet|PositionInterpolator|OrientationInterpolator):|JavaScript Error/.test(m.text));
        for (const m of bad) r.errors.push(`${which}: ${m.text.slice(0, 200)}`);
        r[`${which}Load`].push(res.loadMs);
        if (which === "coded") {
          r.codedDecode.push((res.scriptTimes ?? []).reduce((s, x) => s + x.ms, 0));
          r.scripts = (res.scriptTimes ?? []).length;
        }
        process.stderr.write(`${r.scene} ${which} run ${k + 1}: load ${Math.round(res.loadMs)} ms${which === "coded" ? `, decode ${Math.round(r.codedDecode.at(-1))} ms in ${r.scripts} Scripts` : ""}\n`);
      }
    }
    results.push(r);
  }
} finally {
  await close();
  await server.close();
  fs.rmSync(work, { recursive: true, force: true });
}

if (asJson) {
  process.stdout.write(JSON.stringify(results, null, 1) + "\n");
} else {
  const range = (xs) => `${Math.round(Math.min(...xs))}–${Math.round(Math.max(...xs))}`;
  console.log(`X_ITE ${JSON.parse(fs.readFileSync(path.join(import.meta.dirname, "node_modules/x_ite/package.json"))).version}, ${runs} runs, medians [ranges] in ms`);
  console.log("");
  console.log("| scene | bytes plain → coded | gzip -9 plain → coded | load to first frame, plain | coded | decode (Script initialize), coded |");
  console.log("|---|---:|---:|---:|---:|---:|");
  for (const r of results) {
    console.log(
      `| ${r.scene} | ${r.plainBytes.toLocaleString("en")} → ${r.codedBytes.toLocaleString("en")} | ${r.plainGzip.toLocaleString("en")} → ${r.codedGzip.toLocaleString("en")} | ` +
        `${Math.round(median(r.plainLoad))} [${range(r.plainLoad)}] | ${Math.round(median(r.codedLoad))} [${range(r.codedLoad)}] | ` +
        `${Math.round(median(r.codedDecode))} [${range(r.codedDecode)}] (${r.scripts} Scripts) |`,
    );
  }
  for (const r of results) for (const e of [...new Set(r.errors)]) console.log(`\n${r.scene}: ${e}`);
}
