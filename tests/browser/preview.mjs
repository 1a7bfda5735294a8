#!/usr/bin/env node
// The browser half of server/cli/tests/preview_xite.rs: `wrlc preview`'s page in headless
// Chromium against the test page's render of the same file.
//   node tests/browser/preview.mjs SPEC.json > REPORT.json
// SPEC: { "out": DIR, "time": s, "references": [ { "label", "file" } ], "previews": [ { "label",
//   "url", "file", "edit"?: { "find", "replace" }, "broken"? } ], "comparisons": [ { "a", "b",
//   "threshold" } ] }
// Each of "references" is rendered by the test page only ("<label>:reference").
// For each preview (a running `wrlc preview FILE` at "url"): the test page renders FILE
// ("<label>:reference"); the preview's page is opened with the controlled clock and the
// TimeSensor registry (clock.js, preview-hooks.js) and, once X_ITE has loaded the scene, its
// canvas is taken at the same scene time ("<label>:preview"). With "edit", FILE is then changed on disk
// (the first "find" replaced by "replace"), the page must load it again by itself, and both
// are taken again ("<label>:edited-preview", "<label>:edited-reference"); with "broken", the
// file is then replaced by that text and the page's state after its third load is kept.
// Comparisons name
// two of those frames. Frames and a | b | diff images go to DIR; the report (stdout) has the
// figures, the pages' consoles and states; the caller asserts.

import fs from "node:fs";
import path from "node:path";
import { browserDir, startServer } from "./lib/server.mjs";
import { FRAME_BASE, HEIGHT, WIDTH, launch, renderScene } from "./lib/render.mjs";
import { compare, sideBySide } from "./lib/compare.mjs";

const spec = JSON.parse(fs.readFileSync(process.argv[2], "utf8"));
const out = path.resolve(spec.out);
fs.mkdirSync(out, { recursive: true });
const hooks = ["clock.js", "preview-hooks.js"].map((f) => fs.readFileSync(path.join(browserDir, f), "utf8")).join("\n");
/** The preview's status bar, below its canvas: the page is this much taller than the frame. */
const STATUS_HEIGHT = 20;
const LOAD_TIMEOUT_MS = 30000;
/** How many frames the page gets to show the edited scene after its reload. */
const EDITED_ATTEMPTS = 4;

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** Waits until X_ITE loads nothing more, checked four times 100 ms apart, then draws three
 * frames with the clock running (what the last loads changed). */
async function settle(page) {
  const start = Date.now();
  let quiet = 0;
  while (quiet < 4) {
    if (Date.now() - start > LOAD_TIMEOUT_MS) throw new Error("the scene's loading did not settle");
    await sleep(100);
    quiet = (await page.evaluate(() => wrlcLoadCount())) === 0 ? quiet + 1 : 0;
  }
  await page.evaluate(() => wrlcNextFrames(3));
}

/** Waits until the page has finished `loads` loads of the scene; returns its state. */
async function loaded(page, loads) {
  await page.waitForFunction((n) => window.wrlcPreview && wrlcPreview.loads >= n, { timeout: LOAD_TIMEOUT_MS, polling: 100 }, loads);
  return page.evaluate(() => ({ ...wrlcPreview }));
}

/** The canvas at scene time `base` + `time`, after restarting the active TimeSensors at `base`. */
async function frame(page, base, time) {
  await page.evaluate((s) => wrlcFrameAt(s), base);
  const restarted = await page.evaluate(() => wrlcRestartActiveSensors());
  await page.evaluate((s) => wrlcFrameAt(s), base + time);
  const box = await page.evaluate(() => {
    const r = document.querySelector("x3d-canvas").getBoundingClientRect();
    return { x: r.x, y: r.y, width: r.width, height: r.height };
  });
  if (box.width !== WIDTH || box.height !== HEIGHT) throw new Error(`the preview's canvas is ${box.width}x${box.height}, not ${WIDTH}x${HEIGHT}`);
  return { png: await page.screenshot({ type: "png", clip: box }), restarted };
}

const server = await startServer({ fakeTextures: false });
const { browser, close } = await launch();
const frames = {};
const report = { errors: [], previews: {}, comparisons: [] };
const keep = (key, png) => {
  frames[key] = png;
  fs.writeFileSync(path.join(out, key.replace(":", "-") + ".png"), png);
};
try {
  for (const ref of spec.references ?? []) {
    const res = await renderScene(browser, server, server.fileURL(path.resolve(ref.file)), [spec.time]);
    if (res.error) report.errors.push(`${ref.label}:reference: ${res.error}`);
    else keep(`${ref.label}:reference`, res.frames[0]);
  }
  for (const p of spec.previews) {
    const t0 = Date.now();
    const r = { states: [], console: [], restarted: [], errors: [] };
    report.previews[p.label] = r;
    const reference = async (kind) => {
      const res = await renderScene(browser, server, server.fileURL(path.resolve(p.file)), [spec.time]);
      if (res.error) r.errors.push(`${kind}: ${res.error}`);
      else keep(`${p.label}:${kind}`, res.frames[0]);
    };
    await reference("reference");

    const page = await browser.newPage();
    page.on("console", (m) => r.console.push({ type: m.type(), text: m.text() }));
    page.on("pageerror", (e) => r.console.push({ type: "pageerror", text: String(e && e.message ? e.message : e) }));
    try {
      await page.setViewport({ width: WIDTH, height: HEIGHT + STATUS_HEIGHT, deviceScaleFactor: 1 });
      await page.evaluateOnNewDocument(hooks);
      await page.goto(p.url, { waitUntil: "load" });
      r.states.push(await loaded(page, 1));
      await settle(page);
      let shot = await frame(page, FRAME_BASE, spec.time);
      r.restarted.push(shot.restarted);
      keep(`${p.label}:preview`, shot.png);

      if (p.edit) {
        // An editor saves the file: the page notices and loads it again, with nothing sent to it.
        await page.evaluate(() => {
          wrlcTimeSensors.length = 0;
          wrlcClock.run();
        });
        const text = fs.readFileSync(p.file, "utf8");
        if (!text.includes(p.edit.find)) throw new Error(`${p.file} has no "${p.edit.find}"`);
        fs.writeFileSync(p.file, text.replace(p.edit.find, p.edit.replace));
        r.states.push(await loaded(page, 2));
        await reference("edited-reference");
        // The first frame after a reload can still be the old world's teardown (seen once in CI:
        // every pixel differed). A user sees the next one, so the page gets a few frames to show
        // the edited scene; each miss is reported, and the last frame taken is the one compared.
        const want = frames[`${p.label}:edited-reference`];
        r.editedAttempts = [];
        for (let attempt = 0; attempt < EDITED_ATTEMPTS; attempt++) {
          if (attempt > 0) {
            await page.evaluate(() => wrlcClock.run());
            await sleep(250);
          }
          await settle(page);
          shot = await frame(page, FRAME_BASE + 3600 + 60 * attempt, spec.time);
          const differing = want ? compare(want, shot.png, 0).changed : null;
          r.editedAttempts.push(differing);
          if (differing === 0) break;
        }
        r.restarted.push(shot.restarted);
        keep(`${p.label}:edited-preview`, shot.png);
        r.states.push(await page.evaluate(() => ({ ...wrlcPreview })));
        if (p.broken) {
          // A save that breaks the file: loaded again, and the status line says it failed.
          const before = r.console.length;
          await page.evaluate(() => wrlcClock.run());
          fs.writeFileSync(p.file, p.broken);
          r.states.push(await loaded(page, 3));
          // X_ITE's complaints about the broken file, kept apart from the console of the others.
          r.brokenConsole = r.console.splice(before);
        }
      }
    } catch (e) {
      r.errors.push(String(e && e.stack ? e.stack : e));
    } finally {
      await page.close();
    }
    process.stderr.write(`${p.label}: ${r.errors.length ? "ERROR " + r.errors[0].split("\n")[0] : "done"} (${Date.now() - t0} ms)\n`);
  }
  for (const c of spec.comparisons) {
    const cr = { a: c.a, b: c.b, threshold: c.threshold };
    if (!frames[c.a] || !frames[c.b]) {
      cr.error = "frame missing";
    } else {
      const { diffPng, ...stats } = compare(frames[c.a], frames[c.b], c.threshold);
      cr.image = path.join(out, `${c.a}~${c.b}.png`.replaceAll(":", "-"));
      fs.writeFileSync(cr.image, sideBySide([frames[c.a], frames[c.b], diffPng]));
      Object.assign(cr, stats);
    }
    report.comparisons.push(cr);
  }
} finally {
  await close();
  await server.close();
}
process.stdout.write(JSON.stringify(report, null, 1) + "\n");
